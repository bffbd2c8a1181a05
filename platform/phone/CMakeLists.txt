# irbnav_plat_phone: phone recordings read from files as a hal::ImuSource (decoding in drivers/phone_mems).
add_library(irbnav_plat_phone STATIC src/mat_v5_reader.cpp src/phone_recording_source.cpp
            src/tyrex_recording.cpp)
add_library(irbnav::plat_phone ALIAS irbnav_plat_phone)
target_include_directories(irbnav_plat_phone PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(irbnav_plat_phone PUBLIC irbnav_hal irbnav_drv_phone_mems irbnav_plat_posix_files)
irbnav_warnings(irbnav_plat_phone)
