# Scenes defined once and used by the tests, the benchmarks and the demo.
add_library(compacta_scenes packings.cpp packings_3d.cpp scenes.cpp)
target_include_directories(compacta_scenes PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(compacta_scenes PUBLIC compacta_engine)
