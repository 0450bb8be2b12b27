# drivers: kinect/ (libusb), virtual/, replay/, input/; each a library on core.
add_subdirectory(kinect)
add_subdirectory(virtual)
add_subdirectory(input)
