# Benchmarks (Google Benchmark). `make bench` runs them through ctest label `bench`.
add_executable(depostress_bench_dem bench_dem.cpp)
target_link_libraries(depostress_bench_dem PRIVATE depostress_core depostress_huge_pages benchmark::benchmark)
target_compile_definitions(depostress_bench_dem PRIVATE DEPOSTRESS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
depostress_target_defaults(depostress_bench_dem)
add_test(NAME bench_dem COMMAND depostress_bench_dem --benchmark_min_time=0.5)
set_tests_properties(bench_dem PROPERTIES LABELS bench)
# End-to-end table (paper scene, O(N) at 100 000 particles) and, with deal.II, the FEM cost at
# 1e5 / 1e6 DoFs: shell drivers printing markdown tables for RESULTS.md.
add_test(NAME bench_pipeline COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/bench_pipeline.sh ${CMAKE_BINARY_DIR})
set_tests_properties(bench_pipeline PROPERTIES LABELS bench TIMEOUT 3600)
if(TARGET depostress-fem)
  add_test(NAME bench_fem_dofs COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/fem_dofs.sh ${CMAKE_BINARY_DIR})
  set_tests_properties(bench_fem_dofs PROPERTIES LABELS bench TIMEOUT 3600)
endif()
# The peer (LAMMPS) on the same stream, in the same `make bench` run; skipped without lmp.
add_test(NAME bench_peer_lammps COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/peers/run_peer.sh
         ${CMAKE_BINARY_DIR}/peer_work ${CMAKE_BINARY_DIR})
set_tests_properties(bench_peer_lammps PROPERTIES LABELS bench SKIP_RETURN_CODE 77 TIMEOUT 1800)
# Issue 14: the layer model's speed targets (kernel table, and the paper scene end to end).
add_executable(depostress_bench_layer bench_layer.cpp)
target_link_libraries(depostress_bench_layer PRIVATE depostress_core)
depostress_target_defaults(depostress_bench_layer)
add_test(NAME bench_layer COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/bench_layer.sh ${CMAKE_BINARY_DIR})
set_tests_properties(bench_layer PROPERTIES LABELS bench TIMEOUT 1800)
# Issue 22: the stacks' speed targets (kernels here; the coated paper scene in bench_stack.sh).
add_executable(depostress_bench_stack bench_stack.cpp)
target_link_libraries(depostress_bench_stack PRIVATE depostress_core)
depostress_target_defaults(depostress_bench_stack)
add_test(NAME bench_stack COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/bench_stack.sh ${CMAKE_BINARY_DIR})
set_tests_properties(bench_stack PROPERTIES LABELS bench TIMEOUT 1800)
# Issue 23: per-core O(N) of the DEM, ns per particle-step over a window of the landing stream
# (bench_scale.sh prints the table: 2 000 / 100 000 / 1 000 000 particles, 1 and 2 threads).
add_executable(depostress_bench_scale bench_scale.cpp)
target_link_libraries(depostress_bench_scale PRIVATE depostress_core depostress_huge_pages)
target_compile_definitions(depostress_bench_scale PRIVATE DEPOSTRESS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
depostress_target_defaults(depostress_bench_scale)
add_test(NAME bench_scale COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/bench_scale.sh ${CMAKE_BINARY_DIR})
set_tests_properties(bench_scale PROPERTIES LABELS bench TIMEOUT 3600)
