# GoogleTest suites. Labels: unit, integration (default run); study, bench on demand.
include(GoogleTest)
function(depostress_test name label)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE depostress_core GTest::gtest_main)
  depostress_target_defaults(${name})
  gtest_discover_tests(${name} PROPERTIES LABELS ${label} DISCOVERY_TIMEOUT 60)
endfunction()
