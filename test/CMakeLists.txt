# CppUTest suites, run through ctest. Every test binary force-includes support/cpputest_prelude.hpp (the
# Eigen/STL-before-TestHarness order) and links the support library (main, heap guard, eigen_assert hook).

set(IRBNAV_TEST_PRELUDE ${CMAKE_CURRENT_SOURCE_DIR}/support/cpputest_prelude.hpp)

if(IRBNAV_HEAP_GUARD)
  set(IRBNAV_HEAP_COUNTERS support/heap_interposer.cpp)
else()
  set(IRBNAV_HEAP_COUNTERS support/heap_counters_off.cpp)
endif()
# OBJECT library: the interposer's malloc must land in every test executable, not in an archive member.
add_library(irbnav_test_support OBJECT
  support/all_tests.cpp
  support/eigen_assert_hook.cpp
  support/heap_guard.cpp
  ${IRBNAV_HEAP_COUNTERS}
)
target_include_directories(irbnav_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_link_libraries(irbnav_test_support PUBLIC PkgConfig::CPPUTEST irbnav_core)
target_compile_options(irbnav_test_support PUBLIC -include ${IRBNAV_TEST_PRELUDE})
if(IRBNAV_HEAP_GUARD)
  target_compile_definitions(irbnav_test_support PUBLIC IRBNAV_HEAP_GUARD=1)
endif()
irbnav_warnings(irbnav_test_support)

# irbnav_add_test_binary(<name> SOURCES ... LIBS ...): one executable, one ctest entry per CppUTest group
# would be finer but slower under qemu; one entry per binary with -v keeps the log readable.
function(irbnav_add_test_binary name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE irbnav_test_support ${ARG_LIBS})
  irbnav_warnings(${name})
  add_test(NAME ${name} COMMAND ${name})
  set_tests_properties(${name} PROPERTIES TIMEOUT 300 LABELS unit)
endfunction()

irbnav_add_test_binary(irbnav_support_tests
  SOURCES unit/support/heap_guard_test.cpp unit/support/eigen_assert_hook_test.cpp
          unit/support/scripted_byte_stream_test.cpp unit/support/emulated_gx3_port_test.cpp
  LIBS irbnav_core irbnav_drv_gx3)
irbnav_add_test_binary(irbnav_core_tests
  SOURCES unit/hal/plausibility_test.cpp unit/hal/time_test.cpp unit/core/so3_test.cpp unit/core/gravity_test.cpp unit/core/synthetic_motion_test.cpp
          unit/core/strapdown_test.cpp unit/core/strapdown_outputs_test.cpp unit/core/error_state_filter_test.cpp unit/core/fix_lever_arm_test.cpp unit/core/measurement_update_test.cpp unit/core/aid_sources_test.cpp unit/core/horizontal_radius_test.cpp unit/core/fix_noise_test.cpp unit/core/carrying_mode_test.cpp unit/core/step_detector_test.cpp unit/core/filter_navigator_test.cpp unit/core/shared_sample_feed_test.cpp
          unit/core/strapdown_status_test.cpp unit/core/strapdown_heap_test.cpp
          unit/core/navigator_test.cpp unit/core/navigator_heap_test.cpp unit/core/drift_estimator_test.cpp
          unit/core/fix_queue_test.cpp unit/core/integrity_test.cpp unit/core/sample_history_test.cpp unit/core/nav_loop_test.cpp unit/core/loop_schedule_test.cpp
          unit/core/silence_monitor_test.cpp
          unit/core/sensor_error_model_test.cpp unit/core/dsp/wavelet_test.cpp
          unit/core/dsp/block_denoiser_test.cpp unit/core/dsp/allan_deviation_test.cpp
  LIBS irbnav_core)
if(CMAKE_BUILD_TYPE STREQUAL "Release" OR CMAKE_BUILD_TYPE STREQUAL "RelWithDebInfo")
  target_compile_definitions(irbnav_core_tests PRIVATE IRBNAV_FULL_HOUR_TEST=1)
endif()
irbnav_add_test_binary(irbnav_drivers_tests
  SOURCES unit/drivers/gx3/tick_unwrapper_test.cpp unit/drivers/gx3/mip_parser_test.cpp
          unit/drivers/gx3/mip_ahrs_decode_test.cpp unit/drivers/gx3/mip_gps_decode_test.cpp
          unit/drivers/gx3/mip_reply_decode_test.cpp unit/drivers/gx3/mip_commands_test.cpp
          unit/drivers/gx3/gx3_stream_decoder_test.cpp unit/drivers/gx3/gx3_device_model_test.cpp
          unit/drivers/gx3/gx3_device_test.cpp unit/drivers/gx3/gx3_imu_source_test.cpp
          unit/drivers/gx3/mip_golden_test.cpp
  LIBS irbnav_drv_gx3)
# Real recordings are read in place from ../shared/data beside the checkout (never copied into the repo);
# a test that needs one says SKIPPED when the folder is absent.
target_compile_definitions(irbnav_drivers_tests PRIVATE
  IRBNAV_SHARED_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data")
irbnav_add_test_binary(irbnav_fixlink_tests
  SOURCES unit/drivers/fixlink/fix_datagram_test.cpp unit/drivers/fixlink/fix_ingest_test.cpp
          unit/drivers/fixlink/clock_offset_estimator_test.cpp unit/drivers/fixlink/hmac_sha256_test.cpp
          unit/drivers/fixlink/cobs_frame_decoder_test.cpp unit/drivers/fixlink/serial_fix_link_test.cpp
          unit/drivers/fixlink/solution_record_test.cpp unit/drivers/fixlink/status_record_test.cpp
          unit/drivers/fixlink/input_record_test.cpp
  LIBS irbnav_drv_fixlink irbnav_plat_posix)
irbnav_add_test_binary(irbnav_platform_tests
  SOURCES unit/platform/posix_clock_test.cpp unit/platform/capture_test.cpp unit/platform/phone_recording_test.cpp
          unit/platform/tyrex_test.cpp unit/platform/hmac_sha256_authenticator_test.cpp
          unit/platform/datagram_socket_test.cpp unit/platform/input_file_test.cpp
  LIBS irbnav_plat_posix irbnav_plat_replay irbnav_plat_phone irbnav_drv_gx3)
target_compile_definitions(irbnav_platform_tests PRIVATE
  IRBNAV_SHARED_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data")
if(IRBNAV_BUILD_TOOLS)
  irbnav_add_test_binary(irbnav_tools_tests
    SOURCES unit/tools/nav_files_test.cpp unit/tools/error_stats_test.cpp unit/tools/fix_generator_test.cpp
            unit/tools/replay_runner_test.cpp unit/tools/imu_denoise_test.cpp unit/tools/noise_analysis_test.cpp
            unit/tools/live_navigator_test.cpp unit/tools/solution_stream_test.cpp unit/tools/stream_lags_test.cpp
            unit/tools/lever_arm_test.cpp unit/tools/step_count_test.cpp unit/tools/tum_trajectory_test.cpp
    LIBS irbnav_tool_nav irbnav_plat_posix nlohmann_json::nlohmann_json)
  target_compile_definitions(irbnav_tools_tests PRIVATE IRBNAV_SHARED_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data")
endif()
if(IRBNAV_BUILD_TOOLS AND NOT CMAKE_CROSSCOMPILING AND CMAKE_BUILD_TYPE STREQUAL "Release")
  # The real walks end to end (docs/accuracy.md): optimised builds only, where they take seconds.
  irbnav_add_test_binary(irbnav_accuracy_tests SOURCES accuracy/tyrex_accuracy_test.cpp LIBS irbnav_tool_nav)
  target_compile_definitions(irbnav_accuracy_tests PRIVATE
    IRBNAV_SHARED_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data")
  set_tests_properties(irbnav_accuracy_tests PROPERTIES LABELS "accuracy")
endif()
irbnav_add_test_binary(irbnav_phone_mems_tests
  SOURCES unit/drivers/phone_mems/phone_decode_test.cpp unit/drivers/phone_mems/phone_stream_decoder_test.cpp
  LIBS irbnav_drv_phone_mems)

if(IRBNAV_BUILD_TOOLS)
  # The command line's own behaviour: its exit codes and error messages.
  add_test(NAME irbnav_cli_selfcheck COMMAND irbnav selfcheck)
  add_test(NAME irbnav_cli_bad_option COMMAND irbnav selfcheck --no-such-option)
  set_tests_properties(irbnav_cli_bad_option PROPERTIES WILL_FAIL TRUE)
  add_test(NAME irbnav_cli_bad_value COMMAND irbnav selfcheck --rate-hz banana)
  set_tests_properties(irbnav_cli_bad_value PROPERTIES WILL_FAIL TRUE)
  add_test(NAME irbnav_cli_help COMMAND irbnav --help)
  set_tests_properties(irbnav_cli_help PROPERTIES PASS_REGULAR_EXPRESSION "selfcheck")
  set_tests_properties(irbnav_cli_selfcheck irbnav_cli_bad_option irbnav_cli_bad_value irbnav_cli_help
                       PROPERTIES TIMEOUT 120 LABELS cli)

  # irbnav_cli_expect(<name> [REQUIRE <file>] <exit code> <regex> <args...>): exit code and message are both
  # checked; with REQUIRE the test is reported as skipped (not passed) when the file is absent.
  function(irbnav_cli_expect name)
    set(require)
    if(ARGV1 STREQUAL "REQUIRE")
      set(require --require ${ARGV2})
      list(REMOVE_AT ARGN 0 1)
    endif()
    list(POP_FRONT ARGN rc regex)
    add_test(NAME ${name} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/expect.sh ${require} ${rc} ${regex}
                                  ${CMAKE_CROSSCOMPILING_EMULATOR} $<TARGET_FILE:irbnav> ${ARGN})
    set_tests_properties(${name} PROPERTIES TIMEOUT 120 LABELS cli SKIP_RETURN_CODE 77)
  endfunction()
  set(mip_capture ${PROJECT_SOURCE_DIR}/../shared/data/microstrain/mip_data.bin)
  irbnav_cli_expect(irbnav_cli_decode_capture REQUIRE ${mip_capture} 0 "8384 packets, 0 checksum failures"
                    decode ${mip_capture} --csv ${CMAKE_CURRENT_BINARY_DIR}/mip_data.csv)
  irbnav_cli_expect(irbnav_cli_decode_missing_file 1 "/no/such/capture.bin: cannot open: No such file"
                    decode /no/such/capture.bin)
  irbnav_cli_expect(irbnav_cli_decode_not_mip 1 "not a MIP capture: no valid packet in [0-9]+ bytes"
                    decode ${PROJECT_SOURCE_DIR}/README.md)
  irbnav_cli_expect(irbnav_cli_decode_no_file 2 "file is required" decode)
  set(phone_formats ${PROJECT_SOURCE_DIR}/../shared/data/phone-formats)
  set(sensorlog ${phone_formats}/sensorlog/2023-06-16_18_48_38_my_iOS_device.head201.csv)
  irbnav_cli_expect(irbnav_cli_phone_sensorlog REQUIRE ${sensorlog} 0 "merged: 199 IMU samples"
                    phone ${sensorlog} --csv ${CMAKE_CURRENT_BINARY_DIR}/sensorlog_imu.csv)
  irbnav_cli_expect(irbnav_cli_phone_linear REQUIRE ${phone_formats}/phyphox 1 "gravity removed \\(linear acceleration\\)"
                    phone "${phone_formats}/phyphox/Raw Data.head201.csv")
  irbnav_cli_expect(irbnav_cli_phone_not_a_recording 1 "not a recognised phone recording \\(tried irbnav, androsensor"
                    phone ${PROJECT_SOURCE_DIR}/README.md)
  # The live rig's refusals (docs/live.md): each with its reason and exit code.
  irbnav_cli_expect(irbnav_cli_run_key_too_open 1 "its group or others may access it"
                    run --port /dev/null --fix-listen 127.0.0.1:0 --key ${PROJECT_SOURCE_DIR}/README.md)
  irbnav_cli_expect(irbnav_cli_run_lags_on_port 2 "--accel-lag-ms and --gyro-lag-ms apply to a phone's samples"
                    run --port /dev/null --key ${PROJECT_SOURCE_DIR}/README.md --gyro-lag-ms 5)
  irbnav_cli_expect(irbnav_cli_run_remote_refused 1 "not a loopback address.+accepted only when asked \\(--allow-remote\\)"
                    run --port /dev/null --key /no/such.key --fix-listen 0.0.0.0:5600)
  irbnav_cli_expect(irbnav_cli_run_no_name_lookup 1 "'localhost': expected a numeric IPv4 or IPv6 address"
                    run --port /dev/null --key /no/such.key --fix-listen localhost:5600)
  irbnav_cli_expect(irbnav_cli_run_nmea_needs_origin 2 "--solution-format nmea needs --nmea-origin"
                    run --port /dev/null --key /no/such.key --solution-to 127.0.0.1:9 --solution-format nmea)
  irbnav_cli_expect(irbnav_cli_send_fix_missing 1 "/no/such.csv: cannot open: No such file or directory"
                    send-fix --fixes /no/such.csv --key /no/such.key)
  irbnav_cli_expect(irbnav_cli_listen_truth_needs_t0 2 "--truth needs --t0-mono-us"
                    listen --truth ${PROJECT_SOURCE_DIR}/README.md)
  irbnav_cli_expect(irbnav_cli_listen_serial_port_missing 1 "irbnav listen: .*/no/such/uart2"
                    listen --from serial:/no/such/uart2 --duration 1)
  irbnav_cli_expect(irbnav_cli_listen_t0_beyond_any_clock 2 "--t0-mono-us 9223372036854775807: beyond"
                    listen --truth ${PROJECT_SOURCE_DIR}/README.md --t0-mono-us 9223372036854775807)
  # The live run with a recording as its IMU source, its record replayed bit for bit, SIGTERM (docs/live.md).
  add_test(NAME irbnav_cli_run_recording COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/run_recording.sh
                                              ${CMAKE_CROSSCOMPILING_EMULATOR} $<TARGET_FILE:irbnav>)
  # It paces real time (a live run), so it runs alone.
  set_tests_properties(irbnav_cli_run_recording PROPERTIES TIMEOUT 180 LABELS cli RUN_SERIAL TRUE)
  # The replay path end to end (sim, fixes, replay, eval, table) and its errors.
  add_test(NAME irbnav_cli_pipeline COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/pipeline.sh
                                          ${CMAKE_CROSSCOMPILING_EMULATOR} $<TARGET_FILE:irbnav>)
  set_tests_properties(irbnav_cli_pipeline PROPERTIES TIMEOUT 600 LABELS cli)
  irbnav_cli_expect(irbnav_cli_demo 0 "table-4: drift from the fixes" demo --duration 30
                    --out ${CMAKE_CURRENT_BINARY_DIR}/demo)
  set(tyrex ${PROJECT_SOURCE_DIR}/../shared/data/tyrex)
  irbnav_cli_expect(irbnav_cli_import_tyrex REQUIRE ${tyrex} 0 "7175 frames of 'Nexus5-Handler' \\(25 dropouts"
                    import-tyrex ${tyrex}/ios/Thibaud_iPhone5_NoDist_Texting
                    ${tyrex}/qualisys/Thibaud_iPhone5_NoDist_Texting.mat --out ${CMAKE_CURRENT_BINARY_DIR}/tyrex-texting)
  irbnav_cli_expect(irbnav_cli_import_tyrex_stream_lags REQUIRE ${tyrex} 0
                    "stream lags taken off: accelerometer 1[0-9][.][0-9] ms \\(r 0[.]9.+gyroscope 2[0-9][.][0-9] ms"
                    import-tyrex ${tyrex}/ios/Thibaud_iPhone5_NoDist_Texting
                    ${tyrex}/qualisys/Thibaud_iPhone5_NoDist_Texting.mat --stream-lags estimate
                    --out ${CMAKE_CURRENT_BINARY_DIR}/tyrex-texting-lags)
  # The lever arm of the walk imported above (-0.6, 6.8, 1.8 cm; its phone's other walks give -1.6 to 1.0,
  # 6.6 to 11.3 and 0.1 to 1.9 cm: docs/eskf.md).
  irbnav_cli_expect(irbnav_cli_lever_arm REQUIRE ${tyrex} 0
                    "to use it: --lever-arm-m -?0[.]0[0-9]+,0[.]06[0-9]+,0[.]01[0-9]+"
                    lever-arm --imu ${CMAKE_CURRENT_BINARY_DIR}/tyrex-texting/imu.csv
                    --truth ${CMAKE_CURRENT_BINARY_DIR}/tyrex-texting/truth.csv)
  # The steps of the same walk against its motion capture's bounces (153 and 158: docs/accuracy.md, "Steps").
  irbnav_cli_expect(irbnav_cli_steps REQUIRE ${tyrex} 0
                    ": 1[5-6][0-9] steps detected, 1[5-6][0-9] in the reference"
                    steps --imu ${CMAKE_CURRENT_BINARY_DIR}/tyrex-texting/imu.csv
                    --truth ${CMAKE_CURRENT_BINARY_DIR}/tyrex-texting/truth.csv
                    --out ${CMAKE_CURRENT_BINARY_DIR}/tyrex-texting/steps.csv)
  set_tests_properties(irbnav_cli_import_tyrex PROPERTIES FIXTURES_SETUP tyrex_texting)
  set_tests_properties(irbnav_cli_lever_arm irbnav_cli_steps PROPERTIES FIXTURES_REQUIRED tyrex_texting)
  irbnav_cli_expect(irbnav_cli_steps_full_disk REQUIRE ${sensorlog} 1 "/dev/full: writing failed"
                    steps --imu ${sensorlog} --out /dev/full)
  irbnav_cli_expect(irbnav_cli_lever_arm_no_truth REQUIRE ${sensorlog} 1 "/no/such/truth.csv: cannot open"
                    lever-arm --imu ${sensorlog} --truth /no/such/truth.csv)
  irbnav_cli_expect(irbnav_cli_stream_lags_no_truth REQUIRE ${sensorlog} 1 "/no/such/truth.csv: cannot open"
                    stream-lags --imu ${sensorlog} --truth /no/such/truth.csv)
  irbnav_cli_expect(irbnav_cli_stream_lags_on_mip REQUIRE ${mip_capture} 1
                    "stream lags apply to a phone's recording: a GX3-35 capture's streams share one device clock"
                    stream-lags --imu ${mip_capture} --truth ${PROJECT_SOURCE_DIR}/README.md --gyro-lag-ms 20)
  irbnav_cli_expect(irbnav_cli_import_tyrex_not_mocap REQUIRE ${tyrex} 1 "README.md:[0-9]+: expected the header 't_s,x_mm"
                    import-tyrex ${tyrex}/ios/Thibaud_iPhone5_NoDist_Texting ${PROJECT_SOURCE_DIR}/README.md
                    --out ${CMAKE_CURRENT_BINARY_DIR}/tyrex-bad)
  irbnav_cli_expect(irbnav_cli_info_missing_port 1 "/dev/irbnav-no-such-port: does not exist"
                    info --port /dev/irbnav-no-such-port)
  irbnav_cli_expect(irbnav_cli_capture_no_out 2 "--out is required" capture --port /dev/null)
  irbnav_cli_expect(irbnav_cli_emulate_relative_link 2 "must be an absolute path" emulate --link gx3)
  irbnav_cli_expect(irbnav_cli_emulate_two_sources 2 "--imu and --capture are two sources: give one"
                    emulate --link /tmp/irbnav-cli-gx3 --imu ${PROJECT_SOURCE_DIR}/README.md
                    --capture ${PROJECT_SOURCE_DIR}/README.md)
  irbnav_cli_expect(irbnav_cli_emulate_walk_truth_missing 2 "--truth-out with --imu needs the walk's --truth"
                    emulate --link /tmp/irbnav-cli-gx3 --imu ${PROJECT_SOURCE_DIR}/README.md --duration 1
                    --truth-out ${CMAKE_CURRENT_BINARY_DIR}/never.csv)
  irbnav_cli_expect(irbnav_cli_emulate_walk_not_imu 1 "README.md"
                    emulate --link /tmp/irbnav-cli-gx3 --imu ${PROJECT_SOURCE_DIR}/README.md --duration 1)
  if(NOT CMAKE_CROSSCOMPILING)
    add_test(NAME irbnav_cli_info_permission_denied
             COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/permission_denied.sh $<TARGET_FILE:irbnav>)
    set_tests_properties(irbnav_cli_info_permission_denied PROPERTIES TIMEOUT 60 LABELS cli SKIP_RETURN_CODE 77)
    add_test(NAME irbnav_cli_devices_fake_bus COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/usb/devices.sh $<TARGET_FILE:irbnav>)
    set_tests_properties(irbnav_cli_devices_fake_bus PROPERTIES TIMEOUT 60 LABELS cli SKIP_RETURN_CODE 77
                         ENVIRONMENT "ASAN_OPTIONS=verify_asan_link_order=0")
    # libusb_init hangs under qemu-aarch64 user mode (docs/presets.md, "Why some tests are excluded"): host only.
    irbnav_cli_expect(irbnav_cli_devices 0 "(no MicroStrain USB device found|[0-9a-f]{4}:[0-9a-f]{4})" devices)
  endif()
endif()

if(IRBNAV_BUILD_TOOLS)
  # The bench tests need the emulated GX3-35 (tools/gx3_emulator); the robustness suite, the command line.
  add_subdirectory(hil)
  add_subdirectory(robustness)
endif()

if(IRBNAV_CHECK_SOURCES)
  add_subdirectory(layering)
endif()
