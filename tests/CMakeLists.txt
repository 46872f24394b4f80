find_package(GTest REQUIRED)
include(GoogleTest)

# Every tests/test_*.cpp is one GoogleTest executable; each TEST becomes a ctest case labelled
# `unit`. Files named tests/slow_*.cpp are labelled `slow` (not run by `make test`).
file(GLOB unit_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
file(GLOB slow_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/slow_*.cpp)

function(compacta_test source label)
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE compacta_run compacta_scenes compacta_engine
                                        GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    COMPACTA_BINARY_DIR="${PROJECT_BINARY_DIR}" COMPACTA_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    COMPACTA_PYTHON="/usr/bin/python3")
  add_dependencies(${name} compacta)  # tests that run the command line need it built
  target_compile_definitions(${name} PRIVATE COMPACTA_EXE="$<TARGET_FILE:compacta>")
  gtest_discover_tests(${name} DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60
                       PROPERTIES LABELS ${label})
endfunction()

foreach(t ${unit_tests})
  compacta_test(${t} unit)
endforeach()
foreach(t ${slow_tests})
  compacta_test(${t} slow)
endforeach()
