# The native `magcal` command-line tool, over the core and the C API's JSON code.
include(GNUInstallDirs)
file(GLOB MAGCAL_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(magcal_cli ${MAGCAL_CLI_SOURCES})
# The capi object library brings report_json (and its include paths) without
# a second copy of the core.
# magcal batch: SHA-256 of each input (OpenSSL's libcrypto), the run's
# record (SQLite), its pool of threads.
find_package(OpenSSL REQUIRED COMPONENTS Crypto)
find_package(SQLite3 REQUIRED)
find_package(Threads REQUIRED)
target_link_libraries(magcal_cli PRIVATE magcal_capi_objects magcal_core magcal_eval OpenSSL::Crypto SQLite::SQLite3
  Threads::Threads)
target_compile_options(magcal_cli PRIVATE ${MAGCAL_FP_FLAGS} -Wall -Wextra -Wpedantic)
set_target_properties(magcal_cli PROPERTIES OUTPUT_NAME magcal RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
install(TARGETS magcal_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT cli)

include(${CMAKE_CURRENT_SOURCE_DIR}/generate.cmake)
magcal_cli_generate(magcal_cli)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/magcal_cli_generated/magcal.bash
  DESTINATION ${CMAKE_INSTALL_DATADIR}/bash-completion/completions COMPONENT cli)
