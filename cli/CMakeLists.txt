# The native `magcal` command-line tool, over the core and the C API's JSON code.
include(GNUInstallDirs)
file(GLOB MAGCAL_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(FILTER MAGCAL_CLI_SOURCES EXCLUDE REGEX "/main\\.cpp$")
# Everything but main() is compiled once, for the CLI and for the CLI fuzz
# harness (fuzz/targets.cmake), which calls the commands in process.
add_library(magcal_cli_objects OBJECT ${MAGCAL_CLI_SOURCES})
add_executable(magcal_cli main.cpp)
# The capi object library brings report_json (and its include paths) without
# a second copy of the core.
# magcal batch: SHA-256 of each input (OpenSSL's libcrypto), the run's
# record (SQLite), its pool of threads.
find_package(OpenSSL REQUIRED COMPONENTS Crypto)
find_package(SQLite3 REQUIRED)
find_package(Threads REQUIRED)
target_include_directories(magcal_cli_objects INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(magcal_cli_objects PUBLIC magcal_capi_objects magcal_core magcal_eval OpenSSL::Crypto SQLite::SQLite3
  Threads::Threads)
# An object library's objects go only into the targets that link it directly.
target_link_libraries(magcal_cli PRIVATE magcal_cli_objects magcal_capi_objects)
foreach(t magcal_cli_objects magcal_cli)
  target_compile_options(${t} PRIVATE ${MAGCAL_FP_FLAGS} -Wall -Wextra -Wpedantic)
endforeach()
set_target_properties(magcal_cli PROPERTIES OUTPUT_NAME magcal RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
install(TARGETS magcal_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT cli)

include(${CMAKE_CURRENT_SOURCE_DIR}/generate.cmake)
magcal_cli_generate(magcal_cli_objects)
# The installed bash completion is the built CLI's own output (magcal
# completion bash, cli/completion.cpp), so it completes what that binary takes.
set(MAGCAL_COMPLETION ${CMAKE_CURRENT_BINARY_DIR}/magcal.bash)
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/write_completion.cmake [[
execute_process(COMMAND "${CLI}" completion bash OUTPUT_FILE "${OUT}" RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "${CLI} completion bash: ${rc}")
endif()
]])
add_custom_command(OUTPUT ${MAGCAL_COMPLETION}
  COMMAND ${CMAKE_COMMAND} -DCLI=$<TARGET_FILE:magcal_cli> -DOUT=${MAGCAL_COMPLETION}
          -P ${CMAKE_CURRENT_BINARY_DIR}/write_completion.cmake
  DEPENDS magcal_cli VERBATIM)
add_custom_target(magcal_completion ALL DEPENDS ${MAGCAL_COMPLETION})
install(FILES ${MAGCAL_COMPLETION} DESTINATION ${CMAKE_INSTALL_DATADIR}/bash-completion/completions COMPONENT cli)
