# SPDX-License-Identifier: MIT
# refine/: restricted Delaunay complex, criteria, refiners. Depends on delaunay/ and oracles/.
file(GLOB TESSERA_REFINE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
tessera_add_library(refine SOURCES ${TESSERA_REFINE_SOURCES} DEPS tessera_delaunay tessera_oracles)
