# Google Benchmark programs (host-release). They print figures; nothing here is a pass/fail test.
add_executable(irbnav_bench strapdown_bench.cpp navigator_bench.cpp)
target_link_libraries(irbnav_bench PRIVATE irbnav_core benchmark::benchmark_main)
irbnav_warnings(irbnav_bench)
