# SPDX-License-Identifier: MIT
# kernel/: points, Sign, exact predicates, perturbation, constructions. Depends on GMP/MPFR only.
file(GLOB TESSERA_KERNEL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
tessera_add_library(kernel SOURCES ${TESSERA_KERNEL_SOURCES} DEPS ${GMP_LIBRARY} ${MPFR_LIBRARY} Threads::Threads)
target_include_directories(tessera_kernel PUBLIC $<BUILD_INTERFACE:${GMP_INCLUDE_DIR}> $<BUILD_INTERFACE:${MPFR_INCLUDE_DIR}>)
