# SPDX-License-Identifier: MIT
# io/: readers and writers of points, surfaces, volume meshes and images (plain structs only).
find_package(ZLIB REQUIRED)
file(GLOB TESSERA_IO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
tessera_add_library(io SOURCES ${TESSERA_IO_SOURCES} DEPS tessera_kernel PRIVATE_DEPS ZLIB::ZLIB)
