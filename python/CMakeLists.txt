# The Python module `compacta` for Debian's /usr/bin/python3 (docs/python.md): the package
# python/compacta (pure Python) with the extension compacta._core (pybind11 from Debian), laid
# out in ${PROJECT_BINARY_DIR}/python, the one directory to put on PYTHONPATH:
#   PYTHONPATH=build/release/python /usr/bin/python3 -c 'import compacta'
set(PYBIND11_FINDPYTHON ON)
find_package(Python 3 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 2.10 CONFIG REQUIRED)

set(package_dir ${PROJECT_BINARY_DIR}/python/compacta)
# NO_EXTRAS: no LTO and no stripping, the engine's code as the command line has it.
# One file per concern (bindings.hpp lists them); compacta_module.cpp puts them together.
pybind11_add_module(compacta_python NO_EXTRAS compacta_module.cpp settings_bindings.cpp
                    world_bindings.cpp world3_bindings.cpp arrays.cpp run_bindings.cpp)
set_target_properties(compacta_python PROPERTIES
  OUTPUT_NAME _core
  LIBRARY_OUTPUT_DIRECTORY ${package_dir}
  CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON)
target_link_libraries(compacta_python PRIVATE compacta_run compacta_scenes compacta_engine)

# The pure-Python part of the package, copied beside the extension on every build.
file(GLOB package_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/compacta/*.py)
set(package_copies)
foreach(src ${package_sources})
  get_filename_component(name ${src} NAME)
  add_custom_command(OUTPUT ${package_dir}/${name}
                     COMMAND ${CMAKE_COMMAND} -E copy_if_different ${src} ${package_dir}/${name}
                     DEPENDS ${src})
  list(APPEND package_copies ${package_dir}/${name})
endforeach()
add_custom_target(compacta_python_package ALL DEPENDS ${package_copies})
add_dependencies(compacta_python compacta_python_package)

if(COMPACTA_BUILD_TESTS)
  # Python tests (unittest, Debian's stdlib) and the examples, labelled `python`. They need
  # the command line too (the same-bits test runs both).
  set(python_env "PYTHONPATH=${PROJECT_BINARY_DIR}/python"
                 "COMPACTA_EXE=$<TARGET_FILE:compacta>"
                 "COMPACTA_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
                 "MPLBACKEND=Agg" "PYTHONDONTWRITEBYTECODE=1")
  file(GLOB python_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_*.py)
  foreach(t ${python_tests})
    get_filename_component(name ${t} NAME_WE)
    add_test(NAME python_${name}
             COMMAND ${Python_EXECUTABLE} -m unittest -v ${name}
             WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/tests)
    set_tests_properties(python_${name} PROPERTIES ENVIRONMENT "${python_env}" LABELS python
                                                   TIMEOUT 120)
  endforeach()
  file(GLOB python_examples CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/examples/python/*.py)
  foreach(e ${python_examples})
    get_filename_component(name ${e} NAME_WE)
    set(example_out ${PROJECT_BINARY_DIR}/python-examples/${name})
    add_test(NAME python_example_${name}
             COMMAND ${CMAKE_COMMAND} -E env ${python_env}
                     ${Python_EXECUTABLE} ${e} --out ${example_out})
    set_tests_properties(python_example_${name} PROPERTIES LABELS python TIMEOUT 120)
  endforeach()
endif()
