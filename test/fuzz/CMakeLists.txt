# libFuzzer targets (host-fuzz preset: clang with -fsanitize=fuzzer-no-link,address,undefined everywhere).
# ctest first writes a seed corpus (every encoded command, golden replies, packets with every known field),
# then runs the fuzzer for a fixed number of runs from a fixed seed, so the result is repeatable; a finding
# aborts and leaves the crashing input as crash-<sha1> in the build directory.
add_executable(irbnav_mip_fuzz mip_fuzz.cpp)
target_link_libraries(irbnav_mip_fuzz PRIVATE irbnav_drv_gx3)
target_link_options(irbnav_mip_fuzz PRIVATE -fsanitize=fuzzer)
add_executable(irbnav_mip_fuzz_seeds mip_fuzz_seeds.cpp)
target_link_libraries(irbnav_mip_fuzz_seeds PRIVATE irbnav_drv_gx3)

set(corpus ${CMAKE_CURRENT_BINARY_DIR}/corpus)
add_test(NAME irbnav_mip_fuzz_seeds
         COMMAND ${CMAKE_COMMAND} -E env sh -c "rm -rf '${corpus}' && mkdir -p '${corpus}' && '$<TARGET_FILE:irbnav_mip_fuzz_seeds>' '${corpus}'")
set_tests_properties(irbnav_mip_fuzz_seeds PROPERTIES FIXTURES_SETUP mip_corpus LABELS fuzz)
add_test(NAME irbnav_mip_fuzz
         COMMAND irbnav_mip_fuzz ${corpus} -runs=1000000 -seed=1 -max_len=1100
                 -dict=${CMAKE_CURRENT_SOURCE_DIR}/mip.dict -print_final_stats=1)
set_tests_properties(irbnav_mip_fuzz PROPERTIES FIXTURES_REQUIRED mip_corpus TIMEOUT 600 LABELS fuzz)

# The fix link (issue 9 §2): the datagram codec and the admission policy behind a real HMAC.
add_executable(irbnav_fixlink_fuzz fixlink_fuzz.cpp)
target_link_libraries(irbnav_fixlink_fuzz PRIVATE irbnav_drv_fixlink irbnav_plat_posix)
target_link_options(irbnav_fixlink_fuzz PRIVATE -fsanitize=fuzzer)
add_executable(irbnav_fixlink_fuzz_seeds fixlink_fuzz_seeds.cpp)
target_link_libraries(irbnav_fixlink_fuzz_seeds PRIVATE irbnav_drv_fixlink irbnav_plat_posix)
set(fixlink_corpus ${CMAKE_CURRENT_BINARY_DIR}/fixlink_corpus)
add_test(NAME irbnav_fixlink_fuzz_seeds
         COMMAND ${CMAKE_COMMAND} -E env sh -c "rm -rf '${fixlink_corpus}' && mkdir -p '${fixlink_corpus}' && '$<TARGET_FILE:irbnav_fixlink_fuzz_seeds>' '${fixlink_corpus}'")
set_tests_properties(irbnav_fixlink_fuzz_seeds PROPERTIES FIXTURES_SETUP fixlink_corpus LABELS fuzz)
add_test(NAME irbnav_fixlink_fuzz
         COMMAND irbnav_fixlink_fuzz ${fixlink_corpus} -runs=300000 -seed=1 -max_len=800 -print_final_stats=1)
set_tests_properties(irbnav_fixlink_fuzz PROPERTIES FIXTURES_REQUIRED fixlink_corpus TIMEOUT 600 LABELS fuzz)

# Every text reader (and the MAT reader) of the input doors: irbnav's CSV files, the IMU input with format
# detection, each phone format, a Tyrex walk and its motion capture, the phone's live lines.
add_executable(irbnav_text_fuzz text_fuzz.cpp)
target_link_libraries(irbnav_text_fuzz PRIVATE irbnav_tool_nav irbnav_plat_phone)
target_link_options(irbnav_text_fuzz PRIVATE -fsanitize=fuzzer)
set(text_corpus ${CMAKE_CURRENT_BINARY_DIR}/text_corpus)
add_test(NAME irbnav_text_fuzz_seeds
         COMMAND ${CMAKE_COMMAND} -E env sh -c "rm -rf '${text_corpus}' && bash '${CMAKE_CURRENT_SOURCE_DIR}/text_fuzz_seeds.sh' '${text_corpus}' '${PROJECT_SOURCE_DIR}/../shared/data'")
set_tests_properties(irbnav_text_fuzz_seeds PROPERTIES FIXTURES_SETUP text_corpus LABELS fuzz)
add_test(NAME irbnav_text_fuzz
         COMMAND irbnav_text_fuzz ${text_corpus} -runs=60000 -seed=1 -max_len=4200 -print_final_stats=1)
set_tests_properties(irbnav_text_fuzz PROPERTIES FIXTURES_REQUIRED text_corpus TIMEOUT 600 LABELS fuzz)
