add_executable(compacta-demo demo.cpp)
target_link_libraries(compacta-demo PRIVATE compacta_engine compacta_scenes)
