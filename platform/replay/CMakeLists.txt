# irbnav_plat_replay: capture files (raw and timestamped, docs/formats.md), their replay as a hal::ByteStream,
# and the recording decorator. Standard C++ only, so it builds wherever the host tools build.
add_library(irbnav_plat_replay STATIC
  src/capture_reader.cpp
  src/capture_writer.cpp
  src/recording_byte_stream.cpp
)
add_library(irbnav::plat_replay ALIAS irbnav_plat_replay)
target_include_directories(irbnav_plat_replay PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(irbnav_plat_replay PUBLIC irbnav_hal irbnav_plat_posix_files)
irbnav_warnings(irbnav_plat_replay)
