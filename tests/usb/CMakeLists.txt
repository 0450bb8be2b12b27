# The whole kiosk on the real Kinect path (label usb): the frame loop on the libusb driver against
# the umockdev fake Kinects of tests/drivers, streaming the virtual person's depth. Skipped under
# qemu-user like the rest of the tier (tests/CMakeLists.txt, the aarch64 preset).
pkg_check_modules(UMOCKDEV REQUIRED IMPORTED_TARGET umockdev-1.0)
kinect_usb_test(test_kiosk_on_emulated_kinect SOURCES kiosk_on_emulated_kinect_test.cpp
  LIBS tandem_firmware TIMEOUT 240)
target_include_directories(test_kiosk_on_emulated_kinect PRIVATE
  ${PROJECT_SOURCE_DIR}/firmware/src ${PROJECT_SOURCE_DIR}/tests/drivers
  ${PROJECT_SOURCE_DIR}/tests/firmware ${PROJECT_SOURCE_DIR}/tests/support)
