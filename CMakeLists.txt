cmake_minimum_required(VERSION 3.22)
project(depostress VERSION 0.1.0 LANGUAGES C CXX)

# Release by default: the production path is a numerical code, Debug is opt-in.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
include(GNUInstallDirs)

option(DEPOSTRESS_WERROR "Treat warnings in project code as errors" ON)
option(DEPOSTRESS_BUILD_TESTS "Build the GoogleTest suites" ON)
option(DEPOSTRESS_BUILD_BENCH "Build the Google Benchmark targets" ON)
option(DEPOSTRESS_NATIVE "Tune for the build machine (-march=native)" OFF)

# ---- dependencies (all from Debian packages; nothing is downloaded) -------------------------
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(MPI REQUIRED COMPONENTS C)
# Tests launch `mpirun -np 2`; OpenMPI refuses root and more ranks than cores without these flags.
set(DEPOSTRESS_MPIEXEC_FLAGS "")
if(MPIEXEC_EXECUTABLE)
  execute_process(COMMAND ${MPIEXEC_EXECUTABLE} --version OUTPUT_VARIABLE _mpiexec_version ERROR_QUIET)
  if(_mpiexec_version MATCHES "Open MPI|OpenRTE")
    set(DEPOSTRESS_MPIEXEC_FLAGS "--allow-run-as-root --oversubscribe")
  endif()
endif()
# deal.II links the OpenMPI flavour of HDF5; one binary must never load both flavours, so we ask
# for the C API of the parallel build only (the CXX component would drag in the serial library).
set(HDF5_PREFER_PARALLEL ON)
find_package(HDF5 REQUIRED COMPONENTS C)
if(NOT HDF5_IS_PARALLEL)
  message(WARNING "HDF5 found is not the parallel flavour; deal.II's FEM reference may clash")
endif()
find_package(PkgConfig REQUIRED)
pkg_check_modules(FFTW3 REQUIRED IMPORTED_TARGET fftw3)

set(DEPOSTRESS_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor)
# sqrt may set errno, which makes it a branch and stops loops from vectorizing; nothing here
# reads errno (a numerical failure is detected from the values). Nothing enables FP traps
# either, and with -ftrapping-math GCC will not if-convert a guarded multiply or divide, which
# keeps the branch-free contact loops (core/dynamics/contact_loops.h) scalar. Neither flag
# changes a rounding: results stay IEEE.
set(DEPOSTRESS_MATH_FLAGS -fno-math-errno -fno-trapping-math)
# GCC 12 reports -Wrestrict false positives inside libstdc++'s string concatenation (GCC PR 105329).
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  list(APPEND DEPOSTRESS_WARNINGS -Wno-restrict)
endif()
if(DEPOSTRESS_WERROR)
  list(APPEND DEPOSTRESS_WARNINGS -Werror)
endif()

# Project code gets warnings-as-errors; dependencies are included as SYSTEM headers.
function(depostress_target_defaults target)
  target_compile_options(${target} PRIVATE ${DEPOSTRESS_WARNINGS} ${DEPOSTRESS_MATH_FLAGS})
  if(DEPOSTRESS_NATIVE)
    target_compile_options(${target} PRIVATE -march=native)
  endif()
endfunction()

include(cmake/sanitize.cmake)  # DEPOSTRESS_SANITIZE / DEPOSTRESS_FUZZ builds (make test-sanitize, make fuzz)
add_subdirectory(core)

# ---- FEM reference: optional, ON when deal.II is found ---------------------------------------
find_package(deal.II 9.3 QUIET HINTS /usr/share/deal.II/cmake /usr/lib/x86_64-linux-gnu/cmake/deal.II)
if(deal.II_FOUND AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/fem_reference/CMakeLists.txt)
  set(DEPOSTRESS_FEM_DEFAULT ON)
else()
  set(DEPOSTRESS_FEM_DEFAULT OFF)
endif()
option(DEPOSTRESS_FEM "Build the deal.II FEM reference (depostress-fem)" ${DEPOSTRESS_FEM_DEFAULT})
if(DEPOSTRESS_FEM)
  add_subdirectory(fem_reference)
  add_subdirectory(meshes)
endif()

# ---- the installed package: find_package(depostress) with depostress::core (and ::fem) --------
include(CMakePackageConfigHelpers)
set(DEPOSTRESS_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/depostress)
install(EXPORT depostress-targets NAMESPACE depostress:: DESTINATION ${DEPOSTRESS_CMAKE_DIR})
configure_package_config_file(cmake/depostress-config.cmake.in ${PROJECT_BINARY_DIR}/depostress-config.cmake
                              INSTALL_DESTINATION ${DEPOSTRESS_CMAKE_DIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/depostress-config-version.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/depostress-config.cmake ${PROJECT_BINARY_DIR}/depostress-config-version.cmake
        DESTINATION ${DEPOSTRESS_CMAKE_DIR})

# Studies written in Python (Debian's /usr/bin/python3 with numpy, h5py, matplotlib): they drive the
# depostress executable and write $DEPOSTRESS_RESULTS/verification/<name>/ (verification/common/study.py).
function(depostress_python_study name script)
  cmake_parse_arguments(S "" "LABEL;TIMEOUT" "" ${ARGN})
  add_test(NAME ${name} COMMAND /usr/bin/python3 ${script} ${S_UNPARSED_ARGUMENTS})
  set_tests_properties(${name} PROPERTIES LABELS ${S_LABEL} TIMEOUT ${S_TIMEOUT}
                       ENVIRONMENT "DEPOSTRESS_EXE=$<TARGET_FILE:depostress>;OMP_WAIT_POLICY=passive")
endfunction()
if(DEPOSTRESS_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
add_subdirectory(verification/fft_accuracy)
add_subdirectory(verification/kernel_accuracy)
if(DEPOSTRESS_BUILD_TESTS)
  add_subdirectory(verification/stability)
  add_subdirectory(verification/dem_convergence)
  add_subdirectory(verification/runtime_vs_error)
  if(TARGET depostress-fem)
    add_subdirectory(verification/fem_convergence)
  endif()
endif()
if(DEPOSTRESS_BUILD_BENCH)
  find_package(benchmark QUIET)
  if(benchmark_FOUND)
    add_subdirectory(verification/benchmarks)
  else()
    set(DEPOSTRESS_BUILD_BENCH OFF)
  endif()
endif()

# ---- Python module `import depostress` (python/): ON when pybind11 and Python's headers are found --
# Debian's /usr/bin/python3 (with python3-numpy), not whichever python comes first on PATH.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python the module is built for")
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module QUIET)
if(Python3_FOUND)
  find_package(pybind11 2.6 CONFIG QUIET)
endif()
# Not in the sanitizer and fuzzing builds: an instrumented extension cannot load into Debian's
# uninstrumented interpreter (the ASan runtime must come first).
if(Python3_FOUND AND pybind11_FOUND AND NOT DEPOSTRESS_SANITIZE AND NOT DEPOSTRESS_FUZZ)
  set(DEPOSTRESS_PYTHON_DEFAULT ON)
else()
  set(DEPOSTRESS_PYTHON_DEFAULT OFF)
endif()
option(DEPOSTRESS_PYTHON "Build the Python module (python/)" ${DEPOSTRESS_PYTHON_DEFAULT})
if(DEPOSTRESS_PYTHON)
  add_subdirectory(python)
endif()

message(STATUS "depostress ${PROJECT_VERSION} (${CMAKE_BUILD_TYPE})")
message(STATUS "  core library + CLI : ON")
message(STATUS "  FEM reference      : ${DEPOSTRESS_FEM} (deal.II found: ${deal.II_FOUND})")
message(STATUS "  gmsh meshes        : ${GMSH_EXECUTABLE}")
message(STATUS "  mpiexec            : ${MPIEXEC_EXECUTABLE} ${DEPOSTRESS_MPIEXEC_FLAGS}")
message(STATUS "  tests              : ${DEPOSTRESS_BUILD_TESTS}")
message(STATUS "  benchmarks         : ${DEPOSTRESS_BUILD_BENCH}")
message(STATUS "  Python module      : ${DEPOSTRESS_PYTHON} (${Python3_EXECUTABLE}, pybind11 ${pybind11_VERSION})")
