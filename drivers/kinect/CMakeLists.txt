# kinect: the Kinect v1 driver. tandem_kinect is the pure protocol (bytes in, values out; no USB,
# no threads) with the pairing rules and the disparity model; tandem_kinect_usb is the libusb
# transport on top of it, one file per role.
add_library(tandem_kinect
  src/protocol.cpp
  src/pairing.cpp
)
add_library(tandem::kinect ALIAS tandem_kinect)
target_include_directories(tandem_kinect PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(tandem_kinect PUBLIC tandem::core)
tandem_warnings(tandem_kinect)

pkg_check_modules(LIBUSB REQUIRED IMPORTED_TARGET libusb-1.0)
add_library(tandem_kinect_usb
  src/usb_common.cpp
  src/usb_context.cpp
  src/enumeration.cpp
  src/control.cpp
  src/transfer_pool.cpp
  src/depth_stream.cpp
  src/motor.cpp
  src/kinect_sensor.cpp
)
add_library(tandem::kinect_usb ALIAS tandem_kinect_usb)
target_link_libraries(tandem_kinect_usb PUBLIC tandem::kinect PRIVATE PkgConfig::LIBUSB)
find_package(Threads REQUIRED)
target_link_libraries(tandem_kinect_usb PUBLIC Threads::Threads)
tandem_warnings(tandem_kinect_usb)
