# irbnav_drv_gx3: MicroStrain 3DM-GX3-35 (MIP protocol). Framing, decode and device layers land with
# docs/gx3-35.md: framing, decode (AHRS, GPS, replies), command encoding, time mapping.
add_library(irbnav_drv_gx3 STATIC
  src/gx3_device.cpp
  src/gx3_device_model.cpp
  src/gx3_device_model_commands.cpp
  src/gx3_imu_source.cpp
  src/gx3_stream_decoder.cpp
  src/mip_ahrs_decode.cpp
  src/mip_commands.cpp
  src/mip_data_encode.cpp
  src/mip_gps_decode.cpp
  src/mip_packet_builder.cpp
  src/mip_reply_decode.cpp
  src/mip_parser.cpp
  src/tick_unwrapper.cpp
)
add_library(irbnav::drv_gx3 ALIAS irbnav_drv_gx3)
target_include_directories(irbnav_drv_gx3 PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(irbnav_drv_gx3 PUBLIC irbnav_hal)
irbnav_strict(irbnav_drv_gx3)
