# irbnav_plat_posix: the host's and the rig's Linux platform: the monotonic clock, serial ports over
# libserialport, pseudo-terminals for the emulator, signals, USB discovery over libusb, and the fix link's
# HMAC-SHA256 over nettle (linked PRIVATE,
# as the dependency rules say: nothing above this layer sees a vendor header).
add_library(irbnav_plat_posix STATIC
  src/clock.cpp
  src/datagram_socket.cpp
  src/hmac_sha256_authenticator.cpp
  src/process_stats.cpp
  src/standard_streams.cpp
  src/realtime.cpp
  src/pseudo_terminal.cpp
  src/serial_port.cpp
  src/usb_discovery.cpp
)
add_library(irbnav::plat_posix ALIAS irbnav_plat_posix)
target_include_directories(irbnav_plat_posix PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(irbnav_plat_posix PUBLIC irbnav_hal PRIVATE PkgConfig::SERIALPORT PkgConfig::LIBUSB PkgConfig::NETTLE)
irbnav_warnings(irbnav_plat_posix)

# irbnav_plat_posix_files: reading an input once (a file, a pipe, standard input), for every reader of the
# replay and phone platforms and the tools; plain POSIX, none of the vendor libraries above.
add_library(irbnav_plat_posix_files STATIC src/input_file.cpp)
target_include_directories(irbnav_plat_posix_files PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(irbnav_plat_posix_files PUBLIC irbnav_hal)
irbnav_warnings(irbnav_plat_posix_files)
