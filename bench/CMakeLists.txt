# Benchmarks (docs/performance.md): Google Benchmark micro-benchmarks of the stages, and the
# end-to-end programs that scripts/bench-side-by-side.sh runs beside the peers.
find_package(benchmark REQUIRED)

add_library(compacta_bench STATIC pile_scene.cpp shock_scene.cpp)
target_include_directories(compacta_bench PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(compacta_bench PUBLIC compacta_run compacta_scenes compacta_engine)

add_executable(compacta-bench-micro micro.cpp)
target_link_libraries(compacta-bench-micro PRIVATE compacta_bench benchmark::benchmark)

add_executable(compacta-bench-pile pile.cpp)
target_link_libraries(compacta-bench-pile PRIVATE compacta_bench)

add_executable(compacta-bench-shock shock.cpp)
target_link_libraries(compacta-bench-shock PRIVATE compacta_bench)

add_executable(compacta-bench-solvers solve_variants.cpp)
target_link_libraries(compacta-bench-solvers PRIVATE compacta_bench)

add_executable(compacta-bench-error error_curve.cpp)
target_link_libraries(compacta-bench-error PRIVATE compacta_bench)

add_executable(compacta-bench-micro3d micro3d.cpp)
target_link_libraries(compacta-bench-micro3d PRIVATE compacta_bench)
