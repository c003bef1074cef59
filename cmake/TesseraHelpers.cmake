# SPDX-License-Identifier: MIT
# Helpers shared by the layer folders.

# Warnings and floating-point settings for the project's own code. The
# predicates' floating-point filters are derived assuming IEEE double with
# round-to-nearest and no contraction: -ffp-contract=off, never -ffast-math.
function(tessera_compile_settings target)
  target_compile_features(${target} PUBLIC cxx_std_20)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic)
  target_compile_options(${target} PUBLIC -ffp-contract=off -fno-fast-math)
endfunction()

# tessera_add_library(<layer> SOURCES ... DEPS ...)
# Creates static library tessera_<layer> with headers in <layer>/include and
# installs it; alias tessera::<layer>.
function(tessera_add_library layer)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS;PRIVATE_DEPS" ${ARGN})
  set(target tessera_${layer})
  add_library(${target} STATIC ${ARG_SOURCES})
  add_library(tessera::${layer} ALIAS ${target})
  target_include_directories(${target} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(${target} PUBLIC ${ARG_DEPS} PRIVATE ${ARG_PRIVATE_DEPS})
  tessera_compile_settings(${target})
  install(TARGETS ${target} EXPORT tesseraTargets
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endfunction()

# tessera_add_test(<name> SOURCES ... LIBS ... [LABELS ...])
# One doctest executable registered with CTest (one CTest test per
# executable, labelled; doctest prints its own per-case summary).
function(tessera_add_test name)
  cmake_parse_arguments(ARG "" "TIMEOUT" "SOURCES;LIBS;LABELS" ${ARGN})
  # doctest's main is compiled once per build (tessera_doctest_main), not once per test: it is
  # the heaviest translation unit of most tests (about 5 s each, 60 tests).
  if(NOT TARGET tessera_doctest_main)
    add_library(tessera_doctest_main OBJECT ${PROJECT_SOURCE_DIR}/tests/doctest_main.cpp)
    target_link_libraries(tessera_doctest_main PRIVATE doctest::doctest)
    tessera_compile_settings(tessera_doctest_main)
  endif()
  add_executable(${name} ${ARG_SOURCES} $<TARGET_OBJECTS:tessera_doctest_main>)
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} doctest::doctest)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_compile_definitions(${name} PRIVATE
    TESSERA_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    TESSERA_SHARED_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data")
  tessera_compile_settings(${name})
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  add_test(NAME ${name} COMMAND ${name})
  if(NOT ARG_LABELS)
    set(ARG_LABELS unit)
  endif()
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 600)
  endif()
  set_tests_properties(${name} PROPERTIES LABELS "${ARG_LABELS}" TIMEOUT ${ARG_TIMEOUT})
endfunction()
