# Validity studies of the half-space model against the FEM reference (issue 13), label `study`.
# Output: $DEPOSTRESS_RESULTS/verification/<name>/ (default results/ in the source tree).
add_executable(depostress_study_finite_depth finite_depth.cpp)
target_link_libraries(depostress_study_finite_depth depostress_fem)  # plain: deal_ii_setup_target
deal_ii_setup_target(depostress_study_finite_depth)
target_compile_definitions(depostress_study_finite_depth PRIVATE DEPOSTRESS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_test(NAME study_finite_depth COMMAND depostress_study_finite_depth)
set_tests_properties(study_finite_depth PROPERTIES LABELS study TIMEOUT 5400
                     ENVIRONMENT "OMP_NUM_THREADS=1;OMP_WAIT_POLICY=passive")
add_executable(depostress_study_near_field near_field.cpp)
target_link_libraries(depostress_study_near_field depostress_fem)
deal_ii_setup_target(depostress_study_near_field)
target_compile_definitions(depostress_study_near_field PRIVATE DEPOSTRESS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_test(NAME study_near_field COMMAND depostress_study_near_field)
set_tests_properties(study_near_field PROPERTIES LABELS study TIMEOUT 3600
                     ENVIRONMENT "OMP_NUM_THREADS=1;OMP_WAIT_POLICY=passive")
add_executable(depostress_study_footprint footprint.cpp)
target_link_libraries(depostress_study_footprint depostress_fem)
deal_ii_setup_target(depostress_study_footprint)
target_compile_definitions(depostress_study_footprint PRIVATE DEPOSTRESS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_test(NAME study_footprint COMMAND depostress_study_footprint)
set_tests_properties(study_footprint PROPERTIES LABELS study TIMEOUT 5400
                     ENVIRONMENT "OMP_NUM_THREADS=1;OMP_WAIT_POLICY=passive")
# study_paper_frames: the paper scene's own frames on blocks of depth T (substrate.thickness), 4T and
# 16T, both bottoms (Python: drives depostress run and depostress-fem compare).
depostress_python_study(study_paper_frames ${CMAKE_CURRENT_SOURCE_DIR}/study_paper_frames.py
                        $<TARGET_FILE:depostress-fem> LABEL study TIMEOUT 7200)
