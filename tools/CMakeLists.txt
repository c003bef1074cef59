# SPDX-License-Identifier: MIT
# The command-line tools: flags -> options structs -> library calls -> files, JSON, progress.
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

add_library(tessera_tool_support STATIC tool_support.cpp quality_json.cpp)
target_link_libraries(tessera_tool_support PUBLIC tessera CLI11::CLI11 nlohmann_json::nlohmann_json)
target_include_directories(tessera_tool_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
tessera_compile_settings(tessera_tool_support)

function(tessera_add_tool name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE tessera_tool_support)
  tessera_compile_settings(${name})
  install(TARGETS ${name} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endfunction()

file(GLOB TESSERA_TOOL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tessera-*.cpp)
foreach(src ${TESSERA_TOOL_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  tessera_add_tool(${name})
endforeach()
