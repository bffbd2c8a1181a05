add_executable(irbnav
  capture_command.cpp
  decode_command.cpp
  demo_command.cpp
  denoise_command.cpp
  device_commands.cpp
  emulate_command.cpp
  eval_command.cpp
  import_tyrex_command.cpp
  fixes_command.cpp
  listen_command.cpp
  live_sources.cpp
  main.cpp
  noise_command.cpp
  phone_command.cpp
  replay_command.cpp
  run_command.cpp
  send_fix_command.cpp
  send_imu_command.cpp
  selfcheck_command.cpp
  sim_command.cpp
  stream_lags_command.cpp
  lever_arm_command.cpp
  steps_command.cpp
  table_command.cpp
)
target_link_libraries(irbnav PRIVATE irbnav_core irbnav_drv_gx3 irbnav_drv_fixlink irbnav_plat_posix irbnav_plat_replay irbnav_plat_phone irbnav_gx3_emulator irbnav_tool_nav CLI11::CLI11 fmt::fmt
                      nlohmann_json::nlohmann_json)
target_compile_definitions(irbnav PRIVATE IRBNAV_VERSION="${PROJECT_VERSION}")
irbnav_warnings(irbnav)
if(IRBNAV_EIGEN_ASSERT_HOOK)
  target_sources(irbnav PRIVATE eigen_assert_failed.cpp)
endif()
