# SPDX-License-Identifier: MIT
# tessera-bench: our code and CGAL's on the same input in one process run. Built only when CGAL
# is found; CGAL is never linked into the library.
find_package(nlohmann_json 3 REQUIRED)
file(GLOB TESSERA_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(tessera-bench ${TESSERA_BENCH_SOURCES})
target_link_libraries(tessera-bench PRIVATE tessera CGAL::CGAL CGAL::Eigen3_support nlohmann_json::nlohmann_json)
target_include_directories(tessera-bench PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
tessera_compile_settings(tessera-bench)
# CGAL's headers are not ours to keep warning-free.
target_compile_options(tessera-bench PRIVATE -Wno-pedantic)
