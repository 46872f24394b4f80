# The application layer over the engine: scenarios, packings, protocols, observables, outputs,
# checkpoints. Every run/*.cpp belongs to the library.
find_package(tomlplusplus REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)

file(GLOB run_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(compacta_run ${run_sources})
target_include_directories(compacta_run PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(compacta_run PUBLIC compacta_scenes compacta_engine
                      tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json PkgConfig::CAIRO)
