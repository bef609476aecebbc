# magcal_cli_generate(<target>): embeds the command-line definition
# (cli/commands.json) in a target that compiles cli/ (the CLI itself, the
# CLI fuzz harness, the Node CLI's wasm build). Editing the JSON re-runs the
# configuration. The bash completion is not generated here: the CLI writes
# it from the parsed definition (cli/completion.cpp).
set(MAGCAL_CLI_DIR ${CMAKE_CURRENT_LIST_DIR})
function(magcal_cli_generate target)
  set(dir ${CMAKE_CURRENT_BINARY_DIR}/${target}_generated)
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${MAGCAL_CLI_DIR}/commands.json)
  file(READ ${MAGCAL_CLI_DIR}/commands.json definition_text)
  file(WRITE ${dir}/generated/definition_text.hpp
    "// Generated from cli/commands.json by cli/generate.cmake; do not edit.\n#pragma once\n"
    "static const char kDefinitionJson[] = R\"magcal_json(${definition_text})magcal_json\";\n")
  target_include_directories(${target} PRIVATE ${dir})
endfunction()
