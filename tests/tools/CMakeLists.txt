# SPDX-License-Identifier: MIT
# CLI smoke tests: each script runs a built tool and checks exit codes, messages and JSON keys.
file(GLOB cli_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli_*.sh)
list(FILTER cli_tests EXCLUDE REGEX "cli_lib\\.sh$")  # the helpers every script sources, not a test
foreach(script ${cli_tests})
  get_filename_component(stem ${script} NAME_WE)
  add_test(NAME tools_${stem} COMMAND bash ${script} ${CMAKE_BINARY_DIR}/bin ${CMAKE_CURRENT_BINARY_DIR}/${stem}.work)
  set_tests_properties(tools_${stem} PROPERTIES LABELS "cli" TIMEOUT 600)
endforeach()
