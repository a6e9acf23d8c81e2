# Benchmarks (Google Benchmark). `make bench` runs them through ctest label `bench`.
add_executable(depostress_bench_dem bench_dem.cpp)
target_link_libraries(depostress_bench_dem PRIVATE depostress_core benchmark::benchmark)
target_compile_definitions(depostress_bench_dem PRIVATE DEPOSTRESS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
depostress_target_defaults(depostress_bench_dem)
add_test(NAME bench_dem COMMAND depostress_bench_dem --benchmark_min_time=0.5)
set_tests_properties(bench_dem PROPERTIES LABELS bench)
