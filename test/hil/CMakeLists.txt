# Bench tests. hil-emulated: the real driver and serial backend against the emulated GX3-35 on a pseudo-
# terminal, part of every host test run. Each paces real time, so each runs alone (RUN_SERIAL: test-all.sh
# runs the other tests two at a time, and a loaded core could miss deadlines that an idle one meets).
# hil-device: the same against a real device, only when IRBNAV_GX3_PORT
# names its port (reported as skipped otherwise). Decision: docs/decisions/0005-bench-tests-on-pseudo-terminals.md.
# The libserialport pty workaround, for the bench only: never linked into irbnav.
add_library(irbnav_pty_modem_shim MODULE pty_modem_shim.c)
target_link_libraries(irbnav_pty_modem_shim PRIVATE ${CMAKE_DL_LIBS})
set_target_properties(irbnav_pty_modem_shim PROPERTIES PREFIX "")

if(CMAKE_CROSSCOMPILING)
  # Under qemu-user the whole rig runs (the aarch64 irbnav against the emulator on a pty), at 115200 baud;
  # the driver-level bench tests stay on the build host (rig_emulated.sh says why).
  message(STATUS "hil-emulated under ${CMAKE_CROSSCOMPILING_EMULATOR}: the whole-rig test only, at 115200 baud")
  if(IRBNAV_BUILD_TOOLS)
    add_test(NAME irbnav_hil_rig_emulated
             COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/rig_emulated.sh $<TARGET_FILE:irbnav>
                     $<TARGET_FILE:irbnav_pty_modem_shim> ${CMAKE_CROSSCOMPILING_EMULATOR})
    set_tests_properties(irbnav_hil_rig_emulated PROPERTIES TIMEOUT 240 LABELS hil-emulated RUN_SERIAL TRUE)
  endif()
  return()
endif()

add_executable(irbnav_hil_emulated_tests hil_emulated_test.cpp)
target_link_libraries(irbnav_hil_emulated_tests PRIVATE irbnav_test_support irbnav_gx3_emulator)
irbnav_warnings(irbnav_hil_emulated_tests)
add_dependencies(irbnav_hil_emulated_tests irbnav_pty_modem_shim)
add_test(NAME irbnav_hil_emulated_tests COMMAND irbnav_hil_emulated_tests -v)
# ASan must come first among the loaded libraries unless told otherwise; the shim only wraps ioctl().
set_tests_properties(irbnav_hil_emulated_tests PROPERTIES TIMEOUT 300 LABELS hil-emulated RUN_SERIAL TRUE
  ENVIRONMENT "LD_PRELOAD=$<TARGET_FILE:irbnav_pty_modem_shim>;ASAN_OPTIONS=verify_asan_link_order=0")

if(IRBNAV_BUILD_TOOLS)
  add_test(NAME irbnav_hil_cli_emulated
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_emulated.sh $<TARGET_FILE:irbnav> $<TARGET_FILE:irbnav_pty_modem_shim>
                   ${PROJECT_SOURCE_DIR}/../shared/data/microstrain/mip_data.bin)
  set_tests_properties(irbnav_hil_cli_emulated PROPERTIES TIMEOUT 120 LABELS hil-emulated RUN_SERIAL TRUE
                       ENVIRONMENT "ASAN_OPTIONS=verify_asan_link_order=0")
  # The whole rig (docs/live.md): emulator, send-fix with attacks, run, listen against the truth, record replayed.
  add_test(NAME irbnav_hil_rig_emulated
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/rig_emulated.sh $<TARGET_FILE:irbnav> $<TARGET_FILE:irbnav_pty_modem_shim>)
  set_tests_properties(irbnav_hil_rig_emulated PROPERTIES TIMEOUT 180 LABELS hil-emulated RUN_SERIAL TRUE
                       ENVIRONMENT "ASAN_OPTIONS=verify_asan_link_order=0")
  # send-fix on a serial line (the firmware's UART1): its COBS frames read back at a pty's master and judged by
  # an implementation of their own.
  add_test(NAME irbnav_hil_send_fix_serial
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/send_fix_serial.py
                   $<TARGET_FILE:irbnav_pty_modem_shim> $<TARGET_FILE:irbnav> ${CMAKE_CROSSCOMPILING_EMULATOR})
  set_tests_properties(irbnav_hil_send_fix_serial PROPERTIES TIMEOUT 60 LABELS hil-emulated RUN_SERIAL TRUE
                       PASS_REGULAR_EXPRESSION "send_fix_serial: ok"
                       ENVIRONMENT "ASAN_OPTIONS=verify_asan_link_order=0")
  add_test(NAME irbnav_hil_device COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/hil_device.sh $<TARGET_FILE:irbnav>)
  set_tests_properties(irbnav_hil_device PROPERTIES TIMEOUT 300 LABELS hil-device SKIP_RETURN_CODE 77)
endif()
