# SPDX-License-Identifier: MIT
# optimize/: quality measures, ODT, Lloyd/CVT, sliver perturbation and exudation.
file(GLOB TESSERA_OPTIMIZE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
tessera_add_library(optimize SOURCES ${TESSERA_OPTIMIZE_SOURCES} DEPS tessera_refine tessera_delaunay Eigen3::Eigen)
