# SPDX-License-Identifier: MIT
# delaunay/: Triangulation3, Triangulation4 (weighted or not), spatial sort, validate.
file(GLOB TESSERA_DELAUNAY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
tessera_add_library(delaunay SOURCES ${TESSERA_DELAUNAY_SOURCES} DEPS tessera_kernel)
# Triangulation4's batched conflict determinants: an AVX2 build of one file, picked at run time
# (triangulation4_lanes.cpp); no FMA (the filters' error bounds assume separate rounded products
# and sums).
if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$"
   AND CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/src/triangulation4_avx2.cpp
    PROPERTIES COMPILE_OPTIONS "-mavx2;-mno-fma")
  target_compile_definitions(tessera_delaunay PRIVATE TESSERA_T4_AVX2)
  # And an AVX-512 (F + DQ) build of the determinants (four cells per operation), of the gluing
  # arithmetic and of the floating-point walk's orientations (five facets per operation).
  set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/src/triangulation4_avx512.cpp
    PROPERTIES COMPILE_OPTIONS "-mavx512f;-mavx512dq;-mno-fma")
  target_compile_definitions(tessera_delaunay PRIVATE TESSERA_T4_AVX512)
endif()
