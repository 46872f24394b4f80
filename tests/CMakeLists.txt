find_package(GTest REQUIRED)
include(GoogleTest)

# compacta_test(NAME file.cpp... [LABELS l...]): one GoogleTest executable, each TEST a ctest case.
function(compacta_test name)
  cmake_parse_arguments(T "" "" "LABELS" ${ARGN})
  add_executable(${name} ${T_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE compacta_engine compacta_scenes GTest::gtest_main)
  gtest_discover_tests(${name} DISCOVERY_MODE PRE_TEST PROPERTIES LABELS "unit;${T_LABELS}")
endfunction()

compacta_test(test_statics test_statics.cpp)
