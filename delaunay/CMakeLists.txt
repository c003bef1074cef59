# SPDX-License-Identifier: MIT
# delaunay/: Triangulation3, Triangulation4 (weighted or not), spatial sort, validate.
file(GLOB TESSERA_DELAUNAY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
tessera_add_library(delaunay SOURCES ${TESSERA_DELAUNAY_SOURCES} DEPS tessera_kernel)
