# Google Benchmark programs (host-release). They print figures; nothing here is a pass/fail test.
add_executable(irbnav_bench strapdown_bench.cpp navigator_bench.cpp mip_decode_bench.cpp)
target_link_libraries(irbnav_bench PRIVATE irbnav_core irbnav_drv_gx3 benchmark::benchmark_main)
if(IRBNAV_BUILD_TOOLS)
  target_sources(irbnav_bench PRIVATE replay_bench.cpp)
  target_link_libraries(irbnav_bench PRIVATE irbnav_tool_nav)
endif()
# The decode benchmark reads the real capture in place (never copied into the repository).
target_compile_definitions(irbnav_bench PRIVATE IRBNAV_SHARED_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data")
irbnav_warnings(irbnav_bench)
# One hot path per run, for callgrind's instruction counts (scripts/perf.sh): deterministic where time is not.
add_executable(irbnav_instruction_counts instruction_counts.cpp)
target_link_libraries(irbnav_instruction_counts PRIVATE irbnav_core irbnav_drv_gx3)
target_compile_definitions(irbnav_instruction_counts PRIVATE IRBNAV_SHARED_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data")
irbnav_warnings(irbnav_instruction_counts)
