# GoogleTest suites. Labels: unit, integration (default run); study, bench on demand.
include(GoogleTest)
# ctest environment of every discovered case of a gtest target. gtest_discover_tests' own
# PROPERTIES forward a list value word by word (only its first entry arrived), so a small script
# run after the discovery sets ENVIRONMENT on each case instead.
function(depostress_test_environment target env)
  set(script ${CMAKE_CURRENT_BINARY_DIR}/${target}_environment.cmake)
  file(WRITE ${script} "foreach(t IN LISTS ${target}_TESTS)\n  set_tests_properties(\"\${t}\" PROPERTIES ENVIRONMENT \"${env}\" FIXTURES_REQUIRED tmpdir)\nendforeach()\n")
  set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${script})
endfunction()
# Tests leave nothing in the temp folder: every test requires the fixture `tmpdir` (the discovered
# cases through the script above, the others by name), whose setup lists what $TMPDIR holds
# before the suite and whose cleanup, run after every test that requires it, fails naming what
# the suite left there (tmpdir_check.sh; `make test` gives ctest a fresh TMPDIR).
add_test(NAME tmpdir_snapshot COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/tmpdir_check.sh snapshot
                                      ${CMAKE_CURRENT_BINARY_DIR}/tmpdir_snapshot.txt)
add_test(NAME tmpdir_left_empty COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/tmpdir_check.sh check
                                        ${CMAKE_CURRENT_BINARY_DIR}/tmpdir_snapshot.txt)
set_tests_properties(tmpdir_snapshot PROPERTIES LABELS integration FIXTURES_SETUP tmpdir SKIP_RETURN_CODE 77)
set_tests_properties(tmpdir_left_empty PROPERTIES LABELS integration FIXTURES_CLEANUP tmpdir SKIP_RETURN_CODE 77)
function(depostress_test name label)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE depostress_core GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE DEPOSTRESS_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                             DEPOSTRESS_EXE="$<TARGET_FILE:depostress>")
  depostress_target_defaults(${name})
  # ctest runs suites side by side on 2 cores: one OpenMP thread each, and no spinning.
  set(env "OMP_NUM_THREADS=1;OMP_WAIT_POLICY=passive")
  if(DEPOSTRESS_TEST_EXTRA_ENV)
    list(APPEND env ${DEPOSTRESS_TEST_EXTRA_ENV})
  endif()
  gtest_discover_tests(${name} PROPERTIES LABELS ${label} DISCOVERY_TIMEOUT 60)
  depostress_test_environment(${name} "${env}")
endfunction()

depostress_test(test_point_kernels unit unit/test_point_kernels.cpp)
depostress_test(test_contact_laws unit unit/test_contact_laws.cpp)
depostress_test(test_scene_validation unit unit/test_scene_validation.cpp)
depostress_test(test_hdf5_roundtrip unit unit/test_hdf5_roundtrip.cpp)
depostress_test(test_volume_metric unit unit/test_volume_metric.cpp)
depostress_test(test_fft_plane unit unit/test_fft_plane.cpp)
depostress_test(test_real_fft2d unit unit/test_real_fft2d.cpp)
depostress_test(test_patch_kernels unit unit/test_patch_kernels.cpp)
depostress_test(test_layer_kernels unit unit/test_layer_kernels.cpp ${PROJECT_SOURCE_DIR}/fem_reference/layer_solution.cpp)
depostress_test(test_layer_plane unit unit/test_layer_plane.cpp)
depostress_test(test_layer_stack unit unit/test_layer_stack.cpp)
depostress_test(test_stack_fft_plane unit unit/test_stack_fft_plane.cpp)
depostress_test(test_layered_reference unit unit/test_layered_reference.cpp)
depostress_test(test_fields_and_sources unit unit/test_fields_and_sources.cpp)
depostress_test(test_sweep_spec unit unit/test_sweep_spec.cpp)
depostress_test(test_neighbor_list unit unit/test_neighbor_list.cpp)
depostress_test(test_stall_guard unit unit/test_stall_guard.cpp)
depostress_test(test_deterministic_reduction unit unit/test_deterministic_reduction.cpp)
depostress_test(test_contact_response unit unit/test_contact_response.cpp)
depostress_test(test_contact_history unit unit/test_contact_history.cpp)
depostress_test(test_validity unit unit/test_validity.cpp)
depostress_test(test_ordered_worker unit unit/test_ordered_worker.cpp)
depostress_test(test_dem integration integration/test_dem.cpp)
depostress_test(test_dem_locality integration integration/test_dem_locality.cpp)
depostress_test(test_folded_passes integration integration/test_folded_passes.cpp)
depostress_test(test_cli integration integration/test_cli.cpp)
add_dependencies(test_cli depostress)
# The golden replays' text summaries (tests/golden/README.md: how they are regenerated).
add_executable(golden_summary golden/golden_summary.cpp)
target_include_directories(golden_summary PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(golden_summary PRIVATE depostress_core)
depostress_target_defaults(golden_summary)
depostress_test(test_resume integration integration/test_resume.cpp)
add_dependencies(test_resume depostress)
# Real faults (issue 25): a tmpfs mounted where the test runs as root, file size limits, signals,
# concurrent runs, a scene beyond the machine's memory.
depostress_test(test_faults integration integration/test_faults.cpp)
add_dependencies(test_faults depostress)
# GCC 12 at -O1 with ASan (make test-sanitize) reports std::regex's internal std::function as
# maybe-uninitialized inside libstdc++ (a known false positive); -Werror would stop the build.
target_compile_options(test_faults PRIVATE $<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized>)
# The malformed-input catalogue (issue 17): one ctest case per row; the depostress-fem rows only
# when that target is built.
depostress_test(test_bad_input_catalogue integration integration/test_bad_input_catalogue.cpp)
add_dependencies(test_bad_input_catalogue depostress)
if(TARGET depostress-fem)
  target_compile_definitions(test_bad_input_catalogue PRIVATE DEPOSTRESS_FEM_EXE="$<TARGET_FILE:depostress-fem>")
  add_dependencies(test_bad_input_catalogue depostress-fem)
endif()
# The sweep initializes MPI, whose dlopen'ed components keep allocations to the end, with stacks
# LeakSanitizer cannot attribute (so suppressions by module do not match): under the sanitizers
# these tests keep ASan's memory-error checks and drop the leak check.
if(CMAKE_CXX_FLAGS MATCHES "sanitize=address")
  set(DEPOSTRESS_TEST_EXTRA_ENV "ASAN_OPTIONS=detect_leaks=0")
endif()
depostress_test(test_sweep integration integration/test_sweep.cpp)
unset(DEPOSTRESS_TEST_EXTRA_ENV)
add_dependencies(test_sweep depostress)
target_compile_definitions(test_sweep PRIVATE DEPOSTRESS_MPIEXEC="${MPIEXEC_EXECUTABLE}"
                                              DEPOSTRESS_MPIEXEC_FLAGS="${DEPOSTRESS_MPIEXEC_FLAGS}")


if(TARGET depostress_fem)
  function(depostress_fem_test name)
    add_executable(${name} ${ARGN})
    target_link_libraries(${name} depostress_fem GTest::gtest)  # plain: deal_ii_setup_target
    deal_ii_setup_target(${name})
    target_compile_definitions(${name} PRIVATE DEPOSTRESS_FEM_EXE="$<TARGET_FILE:depostress-fem>"
                               DEPOSTRESS_MPIEXEC="${MPIEXEC_EXECUTABLE}" DEPOSTRESS_MPIEXEC_FLAGS="${DEPOSTRESS_MPIEXEC_FLAGS}"
                               DEPOSTRESS_TEST_MESH="${DEPOSTRESS_TEST_MESH}")
    add_dependencies(${name} depostress-fem)
    if(TARGET fem_meshes)
      add_dependencies(${name} fem_meshes)
    endif()
    gtest_discover_tests(${name} PROPERTIES LABELS fem DISCOVERY_TIMEOUT 120)
    depostress_test_environment(${name} "OMP_NUM_THREADS=1;OMP_WAIT_POLICY=passive")
  endfunction()
  depostress_fem_test(test_fem_single_patch fem/test_fem_single_patch.cpp)
  depostress_fem_test(test_fem_mesh fem/test_fem_mesh.cpp)
  depostress_fem_test(test_fem_layer fem/test_fem_layer.cpp)
  depostress_fem_test(test_fem_layered fem/test_fem_layered.cpp)
  target_compile_definitions(test_fem_layered PRIVATE DEPOSTRESS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")  # tests/reference/layered
  # The stack reader and depostress-fem --substrate-file run as a user would: not an MPI process.
  add_executable(test_fem_substrate_file fem/test_fem_substrate_file.cpp ${PROJECT_SOURCE_DIR}/fem_reference/substrate_file.cpp)
  target_include_directories(test_fem_substrate_file PRIVATE ${PROJECT_SOURCE_DIR}/fem_reference)
  target_link_libraries(test_fem_substrate_file PRIVATE depostress_core GTest::gtest_main)
  target_compile_definitions(test_fem_substrate_file PRIVATE DEPOSTRESS_FEM_EXE="$<TARGET_FILE:depostress-fem>")
  depostress_target_defaults(test_fem_substrate_file)
  add_dependencies(test_fem_substrate_file depostress-fem)
  gtest_discover_tests(test_fem_substrate_file PROPERTIES LABELS fem)
  depostress_test_environment(test_fem_substrate_file "OMP_NUM_THREADS=1;OMP_WAIT_POLICY=passive")
  # Runs depostress-fem itself (as a user would): not an MPI process.
  add_executable(test_fem_estimate fem/test_fem_estimate.cpp)
  target_link_libraries(test_fem_estimate PRIVATE GTest::gtest_main)
  target_compile_definitions(test_fem_estimate PRIVATE DEPOSTRESS_FEM_EXE="$<TARGET_FILE:depostress-fem>")
  add_dependencies(test_fem_estimate depostress-fem)
  gtest_discover_tests(test_fem_estimate PROPERTIES LABELS fem)
  depostress_test_environment(test_fem_estimate "OMP_NUM_THREADS=1;OMP_WAIT_POLICY=passive")
  # Launches mpirun itself, so it must not be an MPI process: no deal.II, no MPI_Init.
  add_executable(test_fem_mpi fem/test_fem_mpi.cpp)
  target_link_libraries(test_fem_mpi PRIVATE GTest::gtest_main)
  target_compile_definitions(test_fem_mpi PRIVATE DEPOSTRESS_FEM_EXE="$<TARGET_FILE:depostress-fem>"
                             DEPOSTRESS_MPIEXEC="${MPIEXEC_EXECUTABLE}" DEPOSTRESS_MPIEXEC_FLAGS="${DEPOSTRESS_MPIEXEC_FLAGS}")
  add_dependencies(test_fem_mpi depostress-fem)
  gtest_discover_tests(test_fem_mpi PROPERTIES LABELS fem)
  depostress_test_environment(test_fem_mpi "OMP_NUM_THREADS=1;OMP_WAIT_POLICY=passive")
  # The FEM checks the run's own model (issue 22, section 3): depostress and depostress-fem run as a
  # user would (not an MPI process). One ctest test per case: their labels differ (run times).
  add_executable(test_fem_compare_model fem/test_fem_compare_model.cpp)
  target_link_libraries(test_fem_compare_model PRIVATE depostress_core GTest::gtest_main)
  target_compile_definitions(test_fem_compare_model PRIVATE DEPOSTRESS_FEM_EXE="$<TARGET_FILE:depostress-fem>"
                             DEPOSTRESS_EXE="$<TARGET_FILE:depostress>" DEPOSTRESS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  depostress_target_defaults(test_fem_compare_model)
  add_dependencies(test_fem_compare_model depostress-fem depostress)
  foreach(case_label "PaperFramesOnALayerAgreeWithTheFemToItsEstimateWhereTheHalfSpaceIsOff:integration"
                     "FilmOnSubstrateSinglePatchAxisStressesWithinOnePercentOfTheFem:study")
    string(REPLACE ":" ";" case_label "${case_label}")
    list(GET case_label 0 case)
    list(GET case_label 1 label)
    add_test(NAME CompareModel.${case} COMMAND test_fem_compare_model --gtest_filter=CompareModel.${case})
    set_tests_properties(CompareModel.${case} PROPERTIES LABELS "${label}" TIMEOUT 900
                         ENVIRONMENT "OMP_NUM_THREADS=1;OMP_WAIT_POLICY=passive")
  endforeach()
  # The validity studies (label study) need the FEM: registered here, built from verification/validity.
  add_subdirectory(${PROJECT_SOURCE_DIR}/verification/validity ${PROJECT_BINARY_DIR}/verification/validity)
  # study_layered (label study): the paper stream on a coating, layered model vs FEM vs half-space.
  add_subdirectory(${PROJECT_SOURCE_DIR}/verification/layered ${PROJECT_BINARY_DIR}/verification/layered)
endif()

# The installed package: cmake --install, then examples/consumer built against it (label
# integration; it installs whatever the build holds, so it runs after the whole build).
add_test(NAME consumer_package COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/package/consumer_test.sh ${PROJECT_BINARY_DIR}
                                       ${PROJECT_SOURCE_DIR})
set_tests_properties(consumer_package PROPERTIES LABELS integration TIMEOUT 600 FIXTURES_REQUIRED tmpdir)
# ParaView's own reader on a run's run.xdmf (only where pvpython and xvfb-run are installed; the
# user guide says how): every grid and array the sidecar promises, read as ParaView reads it.
find_program(DEPOSTRESS_PVPYTHON pvpython)
find_program(DEPOSTRESS_XVFB_RUN xvfb-run)
if(DEPOSTRESS_PVPYTHON AND DEPOSTRESS_XVFB_RUN)
  add_test(NAME paraview_xdmf
           COMMAND ${CMAKE_COMMAND} -E env OMP_NUM_THREADS=1 sh -c
                   "out=${CMAKE_CURRENT_BINARY_DIR}/paraview_xdmf && $<TARGET_FILE:depostress> run ${PROJECT_SOURCE_DIR}/tests/integration/scenes/resume.toml -o $out --overwrite -q --set realizations.count=1 >/dev/null && ${DEPOSTRESS_XVFB_RUN} -a ${DEPOSTRESS_PVPYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/paraview/check_xdmf.py $out/run.xdmf plane:1089,line:8; rc=$?; rm -rf $out; exit $rc")
  set_tests_properties(paraview_xdmf PROPERTIES LABELS integration TIMEOUT 300 FIXTURES_REQUIRED tmpdir)
endif()
# The independent extended-precision reference for layered substrates (issue 22,
# verification/layered_reference/README.md): closed forms for the homogeneous stack, the
# rigid-base limits, Burmister's chart value and the shipped tests/reference/layered/*.csv
# reproduced row by row (label unit); the whole tables regenerated and every setting doubled on
# demand (label study, minutes).
add_test(NAME layered_reference_selfcheck
         COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/verification/layered_reference/layered_reference.py selfcheck)
set_tests_properties(layered_reference_selfcheck PROPERTIES LABELS unit TIMEOUT 300 FIXTURES_REQUIRED tmpdir)
add_test(NAME layered_reference_full
         COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/verification/layered_reference/layered_reference.py selfcheck --full --converge)
set_tests_properties(layered_reference_full PROPERTIES LABELS study TIMEOUT 7200)

# The scene key table (core/scene/scene_keys.cpp) against the parser, and docs/scene-reference.md
# against what the table prints (issue 26: one source of truth for the scene's keys).
depostress_test(test_scene_keys unit unit/test_scene_keys.cpp)
add_test(NAME scene_reference_up_to_date
         COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:depostress> -DDOC=${PROJECT_SOURCE_DIR}/docs/scene-reference.md
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/docs/check_scene_reference.cmake)
set_tests_properties(scene_reference_up_to_date PROPERTIES LABELS unit TIMEOUT 60)
# The rooms' include rules of docs/developer.md, checked on the sources.
add_test(NAME include_rules COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                                    -P ${CMAKE_CURRENT_SOURCE_DIR}/docs/check_include_rules.cmake)
set_tests_properties(include_rules PROPERTIES LABELS unit TIMEOUT 60)
# The docs' file paths, links and anchors, and the developer guide's room table, against the tree.
if(Python3_EXECUTABLE)
  add_test(NAME doc_paths COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider
                                  ${CMAKE_CURRENT_SOURCE_DIR}/docs/test_doc_paths.py)
  set_tests_properties(doc_paths PROPERTIES LABELS unit TIMEOUT 60 FIXTURES_REQUIRED tmpdir
                       ENVIRONMENT "DEPOSTRESS_SOURCE_DIR=${PROJECT_SOURCE_DIR};PYTHONDONTWRITEBYTECODE=1")
endif()
