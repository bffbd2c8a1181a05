# irbnav_drv_fixlink: the rig's link protocols (docs/formats.md): the authenticated fix datagram's codec and
# the admission policy (replay window, capture-time bound, rate limit), the solution and status records' codecs, over irbnav_hal only. The MAC is a
# hal::MessageAuthenticator: HMAC-SHA256 over nettle on the host (platform/posix), the portable one here
# (hmac_sha256.hpp, sha256.hpp) on the firmware.
add_library(irbnav_drv_fixlink STATIC
  src/clock_offset_estimator.cpp
  src/cobs_frame_decoder.cpp
  src/fix_datagram.cpp
  src/fix_ingest.cpp
  src/hmac_sha256.cpp
  src/input_record.cpp
  src/sha256.cpp
  src/solution_record.cpp
  src/status_record.cpp
)
add_library(irbnav::drv_fixlink ALIAS irbnav_drv_fixlink)
target_include_directories(irbnav_drv_fixlink PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(irbnav_drv_fixlink PUBLIC irbnav_hal)
irbnav_strict(irbnav_drv_fixlink)
