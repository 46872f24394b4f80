# The libFuzzer targets, built by clang++ in a build of their own (the top-level
# CMakeLists.txt runs it as an external project with COMPACTA_FUZZ_ONLY): the engine and the
# parts of run/ they read with, under -fsanitize=fuzzer,address,undefined.
find_package(tomlplusplus REQUIRED)
add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all
                    -fno-omit-frame-pointer)
add_link_options(-fsanitize=fuzzer,address,undefined)
set(run_dir ${PROJECT_SOURCE_DIR}/run)
add_library(compacta_fuzz_run STATIC ${run_dir}/scenario_io.cpp ${run_dir}/scenario_keys.cpp
                                     ${run_dir}/checkpoint.cpp)
target_include_directories(compacta_fuzz_run PUBLIC ${run_dir})
target_link_libraries(compacta_fuzz_run PUBLIC compacta_engine tomlplusplus::tomlplusplus)
foreach(target fuzz_scenario fuzz_checkpoint)
  add_executable(${target} ${target}.cpp)
  target_link_libraries(${target} PRIVATE compacta_fuzz_run)
endforeach()
