# The command line's workhorses, as a library so the tests link them: irbnav's file formats, the replay of a
# recording with late fixes, fix generation, the accuracy statistics, the simulator (docs/formats.md).
add_library(irbnav_tool_nav STATIC
  src/csv_reader.cpp
  src/error_stats.cpp
  src/fix_generator.cpp
  src/imu_denoise.cpp
  src/imu_input.cpp
  src/live_navigator.cpp
  src/nav_files.cpp
  src/noise_analysis.cpp
  src/paper_tables.cpp
  src/replay_runner.cpp
  src/simulated_imu_source.cpp
  src/solution_stream.cpp
  src/stream_lags.cpp
  src/lever_arm.cpp
  src/step_count.cpp
  src/tyrex_import.cpp
  src/svg_plot.cpp
  src/tum_trajectory.cpp
  src/walk_simulator.cpp
)
target_include_directories(irbnav_tool_nav PUBLIC include)
target_link_libraries(irbnav_tool_nav PUBLIC irbnav_core irbnav_drv_gx3 irbnav_drv_fixlink irbnav_drv_phone_mems irbnav_plat_posix_files irbnav_plat_replay
                      irbnav_plat_phone irbnav_gx3_emulator PRIVATE fmt::fmt nlohmann_json::nlohmann_json)
target_compile_definitions(irbnav_tool_nav PRIVATE IRBNAV_VERSION="${PROJECT_VERSION}")
irbnav_warnings(irbnav_tool_nav)
