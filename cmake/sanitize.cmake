# Sanitizer and fuzzing builds (issue 17, "Sanitizers" and "Fuzzing"). Included from the top
# CMakeLists.txt before core/ so that every target of the build (the core library, the CLI, the
# tests) is compiled with the same instrumentation. Each lives in its own build folder:
#   make test-sanitize  ->  build-sanitize: -DDEPOSTRESS_SANITIZE=ON (GCC, ASan + UBSan)
#   make fuzz           ->  build-fuzz:     -DDEPOSTRESS_FUZZ=ON (clang-14, libFuzzer + ASan + UBSan)
option(DEPOSTRESS_SANITIZE "Build everything with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(DEPOSTRESS_FUZZ "Build the libFuzzer targets of tests/fuzz (needs clang)" OFF)

# -O1: ASan's documented recommendation (usable speed with exact stack traces); asserts stay on
# (no NDEBUG) because the build type of these folders is Debug. Any UB report aborts the
# process (-fno-sanitize-recover) so that a test cannot pass over it.
set(_depostress_sanitize_flags "-O1 -fno-omit-frame-pointer -fsanitize=address,undefined -fno-sanitize-recover=undefined")

if(DEPOSTRESS_SANITIZE AND DEPOSTRESS_FUZZ)
  message(FATAL_ERROR "DEPOSTRESS_SANITIZE and DEPOSTRESS_FUZZ are separate builds: choose one per build folder")
endif()

if(DEPOSTRESS_SANITIZE)
  # CMAKE_CXX_FLAGS (not per-target options): tests/CMakeLists.txt looks for sanitize=address there.
  string(APPEND CMAKE_C_FLAGS " ${_depostress_sanitize_flags}")
  string(APPEND CMAKE_CXX_FLAGS " ${_depostress_sanitize_flags}")
  string(APPEND CMAKE_EXE_LINKER_FLAGS " -fsanitize=address,undefined")
  string(APPEND CMAKE_SHARED_LINKER_FLAGS " -fsanitize=address,undefined")
endif()

if(DEPOSTRESS_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "DEPOSTRESS_FUZZ needs clang (libFuzzer): configure with CC=clang-14 CXX=clang++-14")
  endif()
  # Libraries get the coverage instrumentation without libFuzzer's main (fuzzer-no-link); the fuzz
  # executables add -fsanitize=fuzzer at their link (tests/fuzz/CMakeLists.txt).
  string(APPEND CMAKE_C_FLAGS " ${_depostress_sanitize_flags} -fsanitize=fuzzer-no-link")
  string(APPEND CMAKE_CXX_FLAGS " ${_depostress_sanitize_flags} -fsanitize=fuzzer-no-link")
  string(APPEND CMAKE_EXE_LINKER_FLAGS " -fsanitize=address,undefined")
  add_subdirectory(${PROJECT_SOURCE_DIR}/tests/fuzz ${PROJECT_BINARY_DIR}/tests/fuzz)
endif()
