# SPDX-License-Identifier: MIT
cmake_minimum_required(VERSION 3.20)
project(tessera VERSION 0.1.0 LANGUAGES CXX)

# Release by default: the tools and benchmarks are meant to be run, and the
# predicates' filters are only honest with the flags set below.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(TESSERA_BUILD_TESTS "Build the doctest unit tests" ON)
option(TESSERA_BUILD_TOOLS "Build the command-line tools" ON)
option(TESSERA_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(TESSERA_WITH_CGAL "Build CGAL reference tests and tessera-bench when CGAL is found" ON)

include(GNUInstallDirs)
include(cmake/TesseraHelpers.cmake)

find_package(PkgConfig QUIET)
find_path(GMP_INCLUDE_DIR gmp.h REQUIRED)
find_library(GMP_LIBRARY gmp REQUIRED)
find_path(MPFR_INCLUDE_DIR mpfr.h REQUIRED)
find_library(MPFR_LIBRARY mpfr REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Threads REQUIRED)

if(TESSERA_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined -fno-sanitize-recover=all)
endif()

add_subdirectory(kernel)
add_subdirectory(delaunay)
add_subdirectory(oracles)
add_subdirectory(refine)
add_subdirectory(optimize)
add_subdirectory(io)

# The umbrella target users link.
add_library(tessera INTERFACE)
add_library(tessera::tessera ALIAS tessera)
target_link_libraries(tessera INTERFACE
  tessera_io tessera_optimize tessera_refine tessera_oracles tessera_delaunay tessera_kernel)
install(TARGETS tessera EXPORT tesseraTargets)

if(TESSERA_WITH_CGAL)
  find_package(CGAL QUIET)
  if(CGAL_FOUND)
    # CGAL's d-dimensional triangulations (the 4D reference) need its Eigen support target.
    include(CGAL_Eigen3_support)
  endif()
endif()

if(TESSERA_BUILD_TOOLS)
  add_subdirectory(tools)
endif()
if(TESSERA_WITH_CGAL AND CGAL_FOUND)
  add_subdirectory(bench)
endif()

if(TESSERA_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

# Package config so that find_package(tessera) + tessera::tessera works.
include(CMakePackageConfigHelpers)
install(EXPORT tesseraTargets NAMESPACE tessera:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/tessera)
configure_package_config_file(cmake/tesseraConfig.cmake.in
  ${CMAKE_BINARY_DIR}/tesseraConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/tessera)
write_basic_package_version_file(${CMAKE_BINARY_DIR}/tesseraConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/tesseraConfig.cmake ${CMAKE_BINARY_DIR}/tesseraConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/tessera)
