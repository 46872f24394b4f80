cmake_minimum_required(VERSION 3.25)
project(compacta VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(COMPACTA_SANITIZE "Build with address and undefined-behaviour sanitizers" OFF)
option(COMPACTA_BUILD_TESTS "Build the tests" ON)
option(COMPACTA_BUILD_BENCH "Build the benchmarks (bench/)" ON)
# The Python module `compacta` (python/, pybind11 from Debian, for Debian's /usr/bin/python3):
# built by the optimised build, not by the sanitizer build (a sanitized extension would need
# the sanitizer runtime preloaded into the interpreter).
option(COMPACTA_BUILD_PYTHON "Build the Python module (python/)" ON)
if(COMPACTA_SANITIZE)
  set(COMPACTA_BUILD_PYTHON OFF)
endif()

add_compile_options(-Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion -Werror)

# The fuzz build (fuzz/): only the engine and the fuzz targets, with clang++. Internal: the
# option below configures it as an external project.
option(COMPACTA_FUZZ_ONLY "Internal: build only the libFuzzer targets (clang++)" OFF)
if(COMPACTA_FUZZ_ONLY)
  add_subdirectory(src)
  add_subdirectory(fuzz)
  return()
endif()
if(COMPACTA_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

if(COMPACTA_BUILD_PYTHON)
  # The module links the engine and run libraries into a shared object.
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
endif()
add_subdirectory(src)
add_subdirectory(scenes)
add_subdirectory(run)
add_subdirectory(apps)

if(COMPACTA_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(COMPACTA_BUILD_PYTHON)
  add_subdirectory(python)  # after enable_testing(): it adds the Python tests
endif()

# libFuzzer targets for the scenario parser and the checkpoint reader (fuzz/), built by
# clang++ beside this build and run for a bounded time by ctest. On by default where clang++
# links -fsanitize=fuzzer (scripts/install-deps.sh installs clang and libclang-rt-14-dev),
# except in the sanitizer build (the fuzz build has its own sanitizers).
find_program(COMPACTA_CLANGXX NAMES clang++ clang++-14)
set(fuzz_default OFF)
if(COMPACTA_CLANGXX AND NOT COMPACTA_SANITIZE AND COMPACTA_BUILD_TESTS)
  set(probe ${CMAKE_BINARY_DIR}/fuzz_probe)
  file(WRITE ${probe}/probe.cpp
       "#include <cstddef>\n#include <cstdint>\nextern \"C\" int LLVMFuzzerTestOneInput(const std::uint8_t*, std::size_t) { return 0; }\n")
  execute_process(COMMAND ${COMPACTA_CLANGXX} -fsanitize=fuzzer ${probe}/probe.cpp -o ${probe}/probe
                  RESULT_VARIABLE probe_rc OUTPUT_QUIET ERROR_QUIET)
  if(probe_rc EQUAL 0)
    set(fuzz_default ON)
  endif()
endif()
option(COMPACTA_FUZZ "Build the libFuzzer targets with clang++ and run them in ctest" ${fuzz_default})
if(COMPACTA_FUZZ)
  include(ExternalProject)
  set(fuzz_bin ${PROJECT_BINARY_DIR}/fuzz-build)
  ExternalProject_Add(compacta_fuzz
    SOURCE_DIR ${PROJECT_SOURCE_DIR}
    BINARY_DIR ${fuzz_bin}
    CMAKE_ARGS -DCMAKE_CXX_COMPILER=${COMPACTA_CLANGXX} -DCMAKE_BUILD_TYPE=RelWithDebInfo
               -DCOMPACTA_FUZZ_ONLY=ON
    CMAKE_GENERATOR Ninja
    BUILD_ALWAYS ON
    INSTALL_COMMAND "")
  # Seconds each target runs in ctest (label `fuzz`); longer runs: run the binaries by hand.
  set(COMPACTA_FUZZ_SECONDS 20 CACHE STRING "Seconds each fuzz target runs under ctest")
  set(corpus ${PROJECT_BINARY_DIR}/fuzz-corpus)
  add_test(NAME fuzz_checkpoint_seed
           COMMAND sh -c "rm -rf '${corpus}/seed_run' && mkdir -p '${corpus}/checkpoint_seed' && \
'$<TARGET_FILE:compacta>' run '${PROJECT_SOURCE_DIR}/fuzz/seed_checkpoint.toml' \
--out '${corpus}/seed_run' >/dev/null && \
cp '${corpus}/seed_run/checkpoint.bin' '${corpus}/checkpoint_seed/'")
  set_tests_properties(fuzz_checkpoint_seed PROPERTIES FIXTURES_SETUP checkpoint_seed LABELS fuzz)
  foreach(target scenario checkpoint)
    file(MAKE_DIRECTORY ${corpus}/${target})
  endforeach()
  set(fuzz_args -max_total_time=${COMPACTA_FUZZ_SECONDS} -timeout=10 -rss_limit_mb=2048
                -print_final_stats=1)
  add_test(NAME fuzz_scenario
           COMMAND ${fuzz_bin}/fuzz/fuzz_scenario ${fuzz_args} ${corpus}/scenario
                   ${PROJECT_SOURCE_DIR}/examples)
  add_test(NAME fuzz_checkpoint
           COMMAND ${fuzz_bin}/fuzz/fuzz_checkpoint ${fuzz_args} ${corpus}/checkpoint
                   ${corpus}/checkpoint_seed)
  set_tests_properties(fuzz_scenario fuzz_checkpoint PROPERTIES LABELS fuzz TIMEOUT 300)
  set_tests_properties(fuzz_checkpoint PROPERTIES FIXTURES_REQUIRED checkpoint_seed)
endif()
if(COMPACTA_BUILD_BENCH)
  add_subdirectory(bench)
endif()
