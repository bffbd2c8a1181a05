# The robustness suite: each hostile or careless input of the hardening review (robustness.sh, one ctest per
# case) with its expected exit code and message, and every output it writes checked to be clean text with a
# finite value in every numeric field (robustness_tool check). A setup fixture writes the inputs first.
add_executable(irbnav_robustness_tool robustness_tool.cpp)
target_link_libraries(irbnav_robustness_tool PRIVATE irbnav_drv_gx3 irbnav_plat_replay)
irbnav_warnings(irbnav_robustness_tool)

set(robustness_dir ${CMAKE_CURRENT_BINARY_DIR}/work)
set(robustness_cmd bash ${CMAKE_CURRENT_SOURCE_DIR}/robustness.sh ${robustness_dir})
set(robustness_bins ${CMAKE_CROSSCOMPILING_EMULATOR} $<TARGET_FILE:irbnav_robustness_tool> --
                    ${CMAKE_CROSSCOMPILING_EMULATOR} $<TARGET_FILE:irbnav>)
add_test(NAME irbnav_robustness_setup COMMAND ${robustness_cmd} setup ${robustness_bins})
set_tests_properties(irbnav_robustness_setup PROPERTIES FIXTURES_SETUP robustness TIMEOUT 300 LABELS robustness)
foreach(c imu_spike_skipped imu_spike_eskf fix_far fix_sigma_huge fix_sigma_float fix_quaternion mip_beyond_range
          key_130_digits decode_pipe replay_pipe write_full stdout_data_only broken_pipe irbcap_extreme_times
          mip_tick_jump imu_not_a_file imu_fifo cr_line_ends wide_line mip_junk escape_in_message extra_field
          limits_options)
  add_test(NAME irbnav_robustness_${c} COMMAND ${robustness_cmd} ${c} ${robustness_bins})
  set_tests_properties(irbnav_robustness_${c} PROPERTIES FIXTURES_REQUIRED robustness TIMEOUT 300 LABELS robustness
                       SKIP_RETURN_CODE 77)
endforeach()
