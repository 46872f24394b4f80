find_package(CLI11 REQUIRED)

add_executable(compacta compacta.cpp)
target_link_libraries(compacta PRIVATE compacta_run CLI11::CLI11)
target_compile_definitions(compacta PRIVATE COMPACTA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
