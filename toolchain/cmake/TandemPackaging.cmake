# The Debian package of the firmware: `cpack -G DEB` in a build folder (the aarch64 workflow preset
# ends with it) gives tandem_<version>_<arch>.deb with what install() puts under /usr: the binary,
# the systemd units and the udev rules.
#
# Depends: on a native build dpkg-shlibdeps computes them. A cross build cannot use it (the arm64
# libraries are in no dpkg database here), so TandemDebDepends.cmake does the same from the
# sysroot's records of each package's shlibs, over every ELF file staged for the package.
set(CPACK_PACKAGE_NAME tandem)
set(CPACK_PACKAGE_VENDOR "Tandem")
set(CPACK_PACKAGE_CONTACT "Tandem firmware <firmware@tandem.invalid>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "Tandem coaching box firmware")
set(CPACK_PACKAGE_DESCRIPTION
  "Firmware of the Tandem coaching box: two Kinect v1 depth sensors, skeleton fusion, limb-by-limb\
 grading against an expert recording by incremental DTW, shown on the attached screen.")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_STRIP_FILES ON)
set(CPACK_GENERATOR DEB)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION misc)
set(CPACK_DEBIAN_PACKAGE_PRIORITY optional)
# What the firmware loads at run time that no ELF dependency names: the screen's font, and Mesa's
# EGL vendor and drivers behind libglvnd's libEGL.
set(CPACK_DEBIAN_PACKAGE_DEPENDS "fonts-dejavu-core, libegl-mesa0, libgl1-mesa-dri")

if(CMAKE_CROSSCOMPILING)
  if(CMAKE_SYSTEM_PROCESSOR STREQUAL "aarch64")
    set(CPACK_DEBIAN_PACKAGE_ARCHITECTURE arm64)
  else()
    message(FATAL_ERROR "No Debian architecture known for ${CMAKE_SYSTEM_PROCESSOR}")
  endif()
  # Read by TandemDebDepends.cmake when cpack runs (CPACK_* variables reach CPackConfig.cmake).
  set(CPACK_TANDEM_SYSROOT "${CMAKE_SYSROOT}")
  set(CPACK_TANDEM_READELF "${CMAKE_READELF}")
  set(CPACK_PRE_BUILD_SCRIPTS "${CMAKE_CURRENT_LIST_DIR}/TandemDebDepends.cmake")
else()
  set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
endif()

# The service's user, state folders and udev rules take effect at installation.
set(CPACK_DEBIAN_PACKAGE_CONTROL_EXTRA "${PROJECT_SOURCE_DIR}/systemd/debian/postinst")

include(CPack)
