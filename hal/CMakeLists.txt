# irbnav_hal: contracts only (time and sample types, byte-stream, clock and IMU-source interfaces).
# INTERFACE: no sources, no link dependencies, no Eigen, no OS headers (checked by the `layering` test).
add_library(irbnav_hal INTERFACE)
add_library(irbnav::hal ALIAS irbnav_hal)
target_include_directories(irbnav_hal INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_features(irbnav_hal INTERFACE cxx_std_20)
