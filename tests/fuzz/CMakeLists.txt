# libFuzzer targets (issue 17, "Fuzzing"): built only in the DEPOSTRESS_FUZZ build (cmake/sanitize.cmake,
# clang-14), run by `make fuzz` for about a minute each over the seed corpora in corpus/<target>/.
# The core library they link is compiled with -fsanitize=fuzzer-no-link,address,undefined there.
function(depostress_fuzzer name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE depostress_core)
  depostress_target_defaults(${name})
  target_compile_options(${name} PRIVATE -Werror)  # the fuzz build turns DEPOSTRESS_WERROR off (Makefile)
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
endfunction()

depostress_fuzzer(fuzz_scene fuzz_scene.cpp)
depostress_fuzzer(fuzz_csv fuzz_csv.cpp)
depostress_fuzzer(fuzz_run_reader fuzz_run_reader.cpp)
add_custom_target(fuzzers DEPENDS fuzz_scene fuzz_csv fuzz_run_reader)
