# The bare-metal Cortex-M4F board: startup, linker script, SysTick clock, the UARTs' driver and byte stream (board/),
# and its composition root (app/): the firmware image, the semihosting self-test image, and an image with
# a planted malloc that proves the heap-symbol check can fail.
set(IRBNAV_M4_LINKER_SCRIPT ${CMAKE_CURRENT_SOURCE_DIR}/mps2_an386.ld)
set(IRBNAV_M4_FLASH_BUDGET 131072 CACHE STRING "Flash budget of the firmware image, bytes")
set(IRBNAV_M4_RAM_BUDGET 65536 CACHE STRING "RAM budget of the firmware image (data + bss + stack reserve), bytes")
# The stack the image reserves (the linker checks RAM holds it; check_image.sh counts it in the budget),
# and the bound the self-test holds its measured peak to (docs/firmware.md).
set(IRBNAV_M4_STACK_RESERVE 5632 CACHE STRING "Stack reserve of the firmware image, bytes")

# OBJECT: every board object (vector table, startup) lands in each image exactly once, and the weak
# hooks of startup.c are overridden by an image's strong definitions.
add_library(irbnav_plat_cortex_m4f OBJECT
  board/startup.c
  board/cxx_runtime.cpp
  board/systick_clock.cpp
  board/uart_byte_stream.cpp
  board/cmsdk_uart.cpp
  board/cmsdk_uart_tx.cpp
)
target_link_libraries(irbnav_plat_cortex_m4f PUBLIC irbnav_hal)
irbnav_strict(irbnav_plat_cortex_m4f)

function(irbnav_m4_image name)
  cmake_parse_arguments(ARG "" "SPECS" "SOURCES" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  set_target_properties(${name} PROPERTIES SUFFIX ".elf")
  target_link_libraries(${name} PRIVATE irbnav_plat_cortex_m4f irbnav_core irbnav_drv_gx3)
  target_link_options(${name} PRIVATE -nostartfiles --specs=${ARG_SPECS}
                      -Wl,--defsym=__StackSize=${IRBNAV_M4_STACK_RESERVE} -T${IRBNAV_M4_LINKER_SCRIPT}
                      -Wl,-Map=${CMAKE_CURRENT_BINARY_DIR}/${name}.map -Wl,--print-memory-usage)
  set_target_properties(${name} PROPERTIES LINK_DEPENDS ${IRBNAV_M4_LINKER_SCRIPT})
  add_custom_command(TARGET ${name} POST_BUILD COMMAND ${CMAKE_SIZE} $<TARGET_FILE:${name}> VERBATIM)
endfunction()

find_program(CMAKE_SIZE arm-none-eabi-size REQUIRED)
find_program(IRBNAV_M4_NM arm-none-eabi-nm REQUIRED)
find_program(IRBNAV_QEMU_SYSTEM_ARM qemu-system-arm)

# The fix link's pre-shared key, compiled into the images that take fixes on UART1 (docs/firmware.md, "The fix
# link on UART1"). The default is the bench's key, published in this file: give a rig its own.
set(IRBNAV_M4_FIX_KEY_HEX "8f1c2a7d4e5b6c3d9a0b1c2d3e4f5a6b7c8d9e0f1a2b3c4d5e6f708192a3b4c5" CACHE STRING
    "The fix link's key for the firmware, 32-128 hex digits")
irbnav_m4_image(irbnav_firmware SPECS nosys.specs SOURCES app/firmware_main.cpp)
irbnav_strict(irbnav_firmware)
irbnav_m4_image(irbnav_selftest SPECS rdimon.specs SOURCES app/selftest_main.cpp app/fix_link_check.cpp)
target_link_libraries(irbnav_selftest PRIVATE irbnav_drv_fixlink)
target_compile_definitions(irbnav_selftest PRIVATE IRBNAV_M4_STACK_RESERVE=${IRBNAV_M4_STACK_RESERVE}u)
irbnav_m4_image(irbnav_uart_bench SPECS rdimon.specs SOURCES app/uart_bench_main.cpp)
irbnav_m4_image(irbnav_cost_bench SPECS rdimon.specs SOURCES app/cost_bench_main.cpp)
irbnav_m4_image(irbnav_planted_heap SPECS nosys.specs SOURCES app/firmware_main.cpp app/planted_heap.cpp)
# The recording image: the firmware sending its inputs on UART2 too, for the whole-rig bench's host replay.
irbnav_m4_image(irbnav_firmware_recording SPECS nosys.specs SOURCES app/firmware_main.cpp)
irbnav_strict(irbnav_firmware_recording)
target_compile_definitions(irbnav_firmware_recording PRIVATE IRBNAV_M4_RECORD_INPUTS=1)
foreach(image irbnav_firmware irbnav_firmware_recording irbnav_planted_heap irbnav_uart_bench)
  target_link_libraries(${image} PRIVATE irbnav_drv_fixlink)
  target_compile_definitions(${image} PRIVATE IRBNAV_M4_FIX_KEY_HEX="${IRBNAV_M4_FIX_KEY_HEX}")
endforeach()
# Keep the planted allocation even though nothing calls it.
target_link_options(irbnav_planted_heap PRIVATE -Wl,--undefined=irbnavPlantedAllocation)

set(check ${CMAKE_CURRENT_SOURCE_DIR}/check_image.sh)
add_test(NAME firmware_image_no_heap_within_budget
         COMMAND ${CMAKE_COMMAND} -E env NM=${IRBNAV_M4_NM} SIZE=${CMAKE_SIZE}
                 ${check} $<TARGET_FILE:irbnav_firmware> ${IRBNAV_M4_FLASH_BUDGET} ${IRBNAV_M4_RAM_BUDGET}
                 ${IRBNAV_M4_STACK_RESERVE})
add_test(NAME firmware_image_check_detects_planted_malloc
         COMMAND ${CMAKE_COMMAND} -E env NM=${IRBNAV_M4_NM} SIZE=${CMAKE_SIZE}
                 ${check} $<TARGET_FILE:irbnav_planted_heap> ${IRBNAV_M4_FLASH_BUDGET} ${IRBNAV_M4_RAM_BUDGET}
                 ${IRBNAV_M4_STACK_RESERVE})
set_tests_properties(firmware_image_check_detects_planted_malloc PROPERTIES
                     PASS_REGULAR_EXPRESSION "heap symbols linked into irbnav_planted_heap.elf:.*malloc")
if(IRBNAV_QEMU_SYSTEM_ARM)
  add_test(NAME firmware_selftest_qemu_mps2_an386
           COMMAND ${IRBNAV_QEMU_SYSTEM_ARM} -M mps2-an386 -cpu cortex-m4 -nographic -monitor none -serial none
                   -semihosting-config enable=on,target=native -kernel $<TARGET_FILE:irbnav_selftest>)
  set_tests_properties(firmware_selftest_qemu_mps2_an386 PROPERTIES TIMEOUT 300 RUN_SERIAL TRUE
                       PASS_REGULAR_EXPRESSION "10 passed, 0 failed")
  # The receive path on the board: the real capture's bytes into UART0, through the RX interrupt and the
  # GX3-35 driver (app/uart_bench_main.cpp), its figures the capture's (docs/mip-protocol.md §5.1); and the fix
  # link's frames into UART1, each verdict counted as fix_frames.py, which wrote them, says it must be.
  add_test(NAME firmware_uarts_receive_the_capture_and_the_fixes_qemu
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/uart_bench.sh ${IRBNAV_QEMU_SYSTEM_ARM} $<TARGET_FILE:irbnav_uart_bench>
                   ${PROJECT_SOURCE_DIR}/../shared/data/microstrain/mip_data.bin ${IRBNAV_M4_FIX_KEY_HEX})
  set_tests_properties(firmware_uarts_receive_the_capture_and_the_fixes_qemu PROPERTIES TIMEOUT 300 RUN_SERIAL TRUE
                       SKIP_RETURN_CODE 77
                       PASS_REGULAR_EXPRESSION "uart0: 368940 bytes received, [1-9][0-9]* times held \\(ring full\\), 0 overruns, 0 ring overruns\nframing: 8384 packets, 0 checksum failures, 0 bytes skipped[^\n]*\ndecoder: 7157 AHRS packets, 4473 IMU samples, 4473 polled, 0 dropped \\(source ring full\\), [0-9]+ arrival times out of order.*uart bench: 0 failed
expected fix link")
  # The whole rig (rig_bench.sh, docs/firmware.md "The whole-rig bench"): the firmware image with a GX3-35
  # emulator on UART0, signed and hostile fixes on UART1 and `irbnav listen` measuring UART2 against the truth.
  # The host tools come from a host build (test-all.sh builds host-release first); skipped without them.
  set(IRBNAV_HOST_TOOLS_DIR "${PROJECT_SOURCE_DIR}/build/host-release" CACHE PATH
      "A host build whose irbnav and pseudo-terminal shim the whole-rig bench runs")
  add_test(NAME firmware_whole_rig_emulate_send_fix_listen_qemu
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/rig_bench.sh ${IRBNAV_QEMU_SYSTEM_ARM} $<TARGET_FILE:irbnav_firmware>
                   ${IRBNAV_HOST_TOOLS_DIR}/tools/irbnav/irbnav ${IRBNAV_HOST_TOOLS_DIR}/test/hil/irbnav_pty_modem_shim.so
                   ${IRBNAV_M4_FIX_KEY_HEX} 40)
  set_tests_properties(firmware_whole_rig_emulate_send_fix_listen_qemu PROPERTIES TIMEOUT 300 RUN_SERIAL TRUE
                       SKIP_RETURN_CODE 77 LABELS hil-emulated
                       PASS_REGULAR_EXPRESSION "rig_bench.sh: the rig navigated [0-9]+ samples")
  # The same with the recording image: a host replay of the inputs it sends must give its solution.
  add_test(NAME firmware_whole_rig_matches_a_host_replay_of_its_inputs_qemu
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/rig_bench.sh ${IRBNAV_QEMU_SYSTEM_ARM}
                   $<TARGET_FILE:irbnav_firmware_recording> ${IRBNAV_HOST_TOOLS_DIR}/tools/irbnav/irbnav
                   ${IRBNAV_HOST_TOOLS_DIR}/test/hil/irbnav_pty_modem_shim.so ${IRBNAV_M4_FIX_KEY_HEX} 40 replay)
  set_tests_properties(firmware_whole_rig_matches_a_host_replay_of_its_inputs_qemu PROPERTIES TIMEOUT 300
                       RUN_SERIAL TRUE SKIP_RETURN_CODE 77 LABELS hil-emulated
                       PASS_REGULAR_EXPRESSION "firmware against the host replay of its inputs: [0-9]+ corrected.*rig_bench.sh: the rig navigated")
  # The cost per loop step and per late fix, in instructions: -icount shift=0 makes the board clock count them
  # (app/cost_bench_main.cpp; the figures in docs/firmware.md, "Cost on the MCU").
  add_test(NAME firmware_cost_per_step_icount_qemu
           COMMAND ${IRBNAV_QEMU_SYSTEM_ARM} -M mps2-an386 -cpu cortex-m4 -nographic -monitor none -serial none
                   -icount shift=0 -semihosting-config enable=on,target=native -kernel $<TARGET_FILE:irbnav_cost_bench>)
  set_tests_properties(firmware_cost_per_step_icount_qemu PROPERTIES TIMEOUT 300 RUN_SERIAL TRUE
                       PASS_REGULAR_EXPRESSION "cost bench: 0 failed")
else()
  message(WARNING "qemu-system-arm not found: the firmware self-test will not run (scripts/install-deps.sh)")
endif()
