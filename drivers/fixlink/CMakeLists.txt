# irbnav_drv_fixlink: the IRB fix link's protocol (docs/formats.md, "Fix datagrams"): the authenticated fix datagram's codec and
# the admission policy (replay window, capture-time bound, rate limit), over irbnav_hal only. The MAC is a
# hal::MessageAuthenticator implemented in platform/ (HMAC-SHA256 over nettle on the rig).
add_library(irbnav_drv_fixlink STATIC
  src/clock_offset_estimator.cpp
  src/fix_datagram.cpp
  src/fix_ingest.cpp
)
add_library(irbnav::drv_fixlink ALIAS irbnav_drv_fixlink)
target_include_directories(irbnav_drv_fixlink PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(irbnav_drv_fixlink PUBLIC irbnav_hal)
irbnav_strict(irbnav_drv_fixlink)
