# irbnav_plat_posix: the host's and the rig's Linux platform. The monotonic clock is here now; the
# libserialport byte stream and libusb discovery land with issue 4 (linked PRIVATE, as the rules say).
add_library(irbnav_plat_posix STATIC
  src/clock.cpp
)
add_library(irbnav::plat_posix ALIAS irbnav_plat_posix)
target_link_libraries(irbnav_plat_posix PUBLIC irbnav_hal)
irbnav_warnings(irbnav_plat_posix)
