# irbnav_drv_phone_mems: decoding of phone sensor recordings (the apps' CSV formats) and the merge of the
# accelerometer and gyroscope streams, over irbnav_hal only; files are read by platform/.
add_library(irbnav_drv_phone_mems STATIC
  src/imu_stream_merger.cpp
  src/phone_format.cpp
  src/phone_row.cpp
  src/phone_stream_decoder.cpp
  src/text_fields.cpp
)
add_library(irbnav::drv_phone_mems ALIAS irbnav_drv_phone_mems)
target_include_directories(irbnav_drv_phone_mems PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(irbnav_drv_phone_mems PUBLIC irbnav_hal)
irbnav_strict(irbnav_drv_phone_mems)
