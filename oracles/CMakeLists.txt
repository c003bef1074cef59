# SPDX-License-Identifier: MIT
# oracles/: what a domain is (implicit, labeled image, polyhedral surface). Depends on kernel/.
find_package(muparser QUIET)
file(GLOB TESSERA_ORACLES_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
tessera_add_library(oracles SOURCES ${TESSERA_ORACLES_SOURCES} DEPS tessera_kernel Eigen3::Eigen)
if(muparser_FOUND)
  target_link_libraries(tessera_oracles PRIVATE muparser::muparser)
else()
  find_library(MUPARSER_LIBRARY muparser REQUIRED)
  target_link_libraries(tessera_oracles PRIVATE ${MUPARSER_LIBRARY})
endif()
