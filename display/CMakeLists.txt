# display: the GLES2 renderer and its KMS and off-screen backends, on core.
# May use core, EGL, GLES2, GBM, DRM, FreeType and libpng; never drivers/ or firmware/ (DESIGN.md).
pkg_check_modules(TANDEM_GL REQUIRED IMPORTED_TARGET egl glesv2 gbm libdrm)
find_package(Freetype REQUIRED)
find_package(PNG REQUIRED)

add_library(tandem_display
  src/egl_util.cpp
  src/figure.cpp
  src/font_atlas.cpp
  src/kms_backend.cpp
  src/kms_connector_watch.cpp
  src/kms_atomic.cpp
  src/kms_device.cpp
  src/kms_flip_tracker.cpp
  src/kms_legacy.cpp
  src/kms_scanout.cpp
  src/layout.cpp
  src/offscreen_backend.cpp
  src/png_writer.cpp
  src/renderer.cpp
  src/samples.cpp
  src/screen.cpp
  src/screens.cpp
  src/session_figures.cpp
  src/skeleton_view.cpp
  src/view_angle.cpp
)
add_library(tandem::display ALIAS tandem_display)
target_include_directories(tandem_display PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(tandem_display PUBLIC tandem::core
  PRIVATE PkgConfig::TANDEM_GL Freetype::Freetype PNG::PNG)
# The font the screens use; Debian's fonts-dejavu-core (toolchain/install-deps.sh).
set(TANDEM_FONT_DIR "/usr/share/fonts/truetype/dejavu" CACHE PATH "Directory holding DejaVuSans.ttf")
target_compile_definitions(tandem_display PRIVATE TANDEM_FONT_DIR="${TANDEM_FONT_DIR}")
tandem_warnings(tandem_display)
