# Compiles through ccache where it is installed (toolchain/install-deps.sh installs it), so that a
# second build of the same sources, in this checkout or in another clone of it, costs a cache
# look-up per file. The cache keys use paths relative to the source tree (CCACHE_BASEDIR) and
# ignore the build folder (CCACHE_NOHASHDIR), so clones in different folders share one cache.
# TANDEM_CCACHE=OFF compiles without it.
option(TANDEM_CCACHE "Compile through ccache when it is installed" ON)
if(TANDEM_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  find_program(TANDEM_CCACHE_PROGRAM ccache)
  if(TANDEM_CCACHE_PROGRAM)
    set(launcher env CCACHE_BASEDIR=${CMAKE_SOURCE_DIR} CCACHE_NOHASHDIR=1
        CCACHE_SLOPPINESS=pch_defines,time_macros ${TANDEM_CCACHE_PROGRAM})
    set(CMAKE_CXX_COMPILER_LAUNCHER ${launcher})
    set(CMAKE_C_COMPILER_LAUNCHER ${launcher})
    message(STATUS "Compiler cache: ${TANDEM_CCACHE_PROGRAM}")
  endif()
endif()
