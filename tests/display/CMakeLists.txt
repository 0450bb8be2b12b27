# The renderer off-screen on Mesa's software rasteriser: pixels read back (SPEC §7, §10).
tandem_test(test_display display
  SOURCES renderer_test.cpp kms_backend_test.cpp font_atlas_test.cpp png_writer_test.cpp
    figure_test.cpp skeleton_view_test.cpp view_angle_test.cpp
  LIBS tandem::display tandem_tier_skip
  ENVIRONMENT "LIBGL_ALWAYS_SOFTWARE=1")

# The session's and result's figures inside their panels and off their labels (session_figures.hpp).
tandem_test(test_display_bounds display
  SOURCES screen_bounds_test.cpp
  LIBS tandem::display tandem_tier_skip
  ENVIRONMENT "LIBGL_ALWAYS_SOFTWARE=1")
target_include_directories(test_display_bounds PRIVATE ${PROJECT_SOURCE_DIR}/display/src)

# Its own binary: the allocation hook replaces malloc for the whole executable.
tandem_test(test_display_alloc display
  SOURCES alloc_test.cpp
  LIBS tandem::display tandem_alloc_counter tandem_tier_skip
  ENVIRONMENT "LIBGL_ALWAYS_SOFTWARE=1")

# `tandem screens` (firmware/src/cli/cmd_screens.cpp), run in-process.
tandem_test(test_display_command display
  SOURCES screens_command_test.cpp
  LIBS tandem_firmware tandem_tier_skip
  ENVIRONMENT "LIBGL_ALWAYS_SOFTWARE=1")

# The KMS flip path against a fake kernel behind the DrmIoctl seam (display/src/kms_drm.hpp),
# with the allocation hook: no DRM device or vkms is needed.
pkg_check_modules(TANDEM_TEST_DRM REQUIRED IMPORTED_TARGET libdrm gbm)
tandem_test(test_display_kms display
  SOURCES kms_flip_test.cpp
  LIBS tandem::display tandem_alloc_counter PkgConfig::TANDEM_TEST_DRM)
target_include_directories(test_display_kms PRIVATE ${PROJECT_SOURCE_DIR}/display/src)

# The glyph atlas is the renderer's own (display/src/font_atlas.hpp), tested without GL.
target_include_directories(test_display PRIVATE ${PROJECT_SOURCE_DIR}/display/src)
target_compile_definitions(test_display PRIVATE TANDEM_FONT_DIR="${TANDEM_FONT_DIR}")
find_package(PNG REQUIRED)
target_link_libraries(test_display PRIVATE PNG::PNG)
