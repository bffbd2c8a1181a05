# libFuzzer targets (host-fuzz preset: clang with -fsanitize=fuzzer-no-link,address,undefined everywhere).
# ctest first writes a seed corpus, then runs the fuzzer for a fixed number of runs from a fixed seed, so the
# result is repeatable; a finding aborts and leaves the crashing input as crash-<sha1> in the build directory.

# irbnav_add_fuzzer(<name> SOURCE <file> LIBS <libs...> SEEDS <command...> ARGS <fuzzer arguments...>): the target
# <name>, a fixture test <name>_seeds that runs SEEDS with the corpus folder as its last argument (after
# emptying it), and the test <name> that fuzzes from that corpus with ARGS.
function(irbnav_add_fuzzer name)
  cmake_parse_arguments(F "" "SOURCE" "LIBS;SEEDS;ARGS" ${ARGN})
  add_executable(${name} ${F_SOURCE})
  target_link_libraries(${name} PRIVATE ${F_LIBS})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  set(corpus ${CMAKE_CURRENT_BINARY_DIR}/${name}_corpus)
  list(JOIN F_SEEDS "' '" seeds)
  add_test(NAME ${name}_seeds
           COMMAND ${CMAKE_COMMAND} -E env sh -c "rm -rf '${corpus}' && mkdir -p '${corpus}' && '${seeds}' '${corpus}'")
  set_tests_properties(${name}_seeds PROPERTIES FIXTURES_SETUP ${name}_corpus LABELS fuzz)
  add_test(NAME ${name} COMMAND ${name} ${corpus} ${F_ARGS} -seed=1 -print_final_stats=1)
  set_tests_properties(${name} PROPERTIES FIXTURES_REQUIRED ${name}_corpus TIMEOUT 600 LABELS fuzz)
endfunction()

# The MIP receive path: seeds are every encoded command, golden replies, packets with every known field.
add_executable(irbnav_mip_fuzz_seeds mip_fuzz_seeds.cpp)
target_link_libraries(irbnav_mip_fuzz_seeds PRIVATE irbnav_drv_gx3)
irbnav_add_fuzzer(irbnav_mip_fuzz SOURCE mip_fuzz.cpp LIBS irbnav_drv_gx3
                  SEEDS $<TARGET_FILE:irbnav_mip_fuzz_seeds>
                  ARGS -runs=1000000 -max_len=1100 -dict=${CMAKE_CURRENT_SOURCE_DIR}/mip.dict)

# The fix link: the datagram codec and the admission policy behind a real HMAC.
add_executable(irbnav_fixlink_fuzz_seeds fixlink_fuzz_seeds.cpp)
target_link_libraries(irbnav_fixlink_fuzz_seeds PRIVATE irbnav_drv_fixlink irbnav_plat_posix)
irbnav_add_fuzzer(irbnav_fixlink_fuzz SOURCE fixlink_fuzz.cpp LIBS irbnav_drv_fixlink irbnav_plat_posix
                  SEEDS $<TARGET_FILE:irbnav_fixlink_fuzz_seeds> ARGS -runs=300000 -max_len=800)

# Every text reader (and the MAT reader) of the input doors: irbnav's CSV files, the IMU input with format
# detection, each phone format, a Tyrex walk and its motion capture, the phone's live lines. Seeds: small valid
# files of irbnav's formats and the first 4 KiB of ../shared/data's recordings.
irbnav_add_fuzzer(irbnav_text_fuzz SOURCE text_fuzz.cpp LIBS irbnav_tool_nav irbnav_plat_phone
                  SEEDS bash ${CMAKE_CURRENT_SOURCE_DIR}/text_fuzz_seeds.sh ${PROJECT_SOURCE_DIR}/../shared/data
                  ARGS -runs=60000 -max_len=4200)
