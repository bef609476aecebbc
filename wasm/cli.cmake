# magcal_cli_wasm: the native CLI (cli/) compiled for Node, which
# js/bin/magcal.js runs for every command the C++ implements, so that the
# two CLIs are one program. Not part of the page: neither the browser nor
# createMagcal() loads it, and the main module's flags are not touched.
#   NODERAWFS: files, stdin, stdout and stderr are Node's own, by path and
#     descriptor, synchronously (the CLI's fopen/fread/fwrite work as is).
#   MODULARIZE without EXPORT_ES6, as CommonJS (.cjs): 3.1.6's ES6 glue
#     assumes CommonJS in Node (docs/toolchain.md); js/bin requires it.
#   EXIT_RUNTIME: exit() and the end of main flush stdio and report the
#     status to the caller (onExit) instead of leaving the runtime alive.
#   Exception catching: the C API's JSON reader reports a malformed document
#     by catching nlohmann's parse_error, and main() turns bad_alloc into
#     OUT_OF_MEMORY. Only the CLI's and the C API's code is compiled with
#     -fexceptions; the core's hot loops have no landing pads.
#   batch runs one unit at a time (no threads here) and hashes with Node's
#     node:crypto (cli_sha256_node.cpp) instead of OpenSSL's libcrypto;
#     SQLite is not in Debian's Emscripten sysroot: --db and history use
#     SQLite from npm (sql.js) through JS instead (cli_db_node.cpp,
#     js/src/cli/sqlite-db.js), loaded only by the commands that need it.
# nlohmann's CMake target adds -isystem /usr/include, which puts the host's C
# headers before the sysroot's ('bits/libc-header-start.h' file not found):
# the header comes in through a folder holding only a link to it.
find_path(MAGCAL_NLOHMANN_DIR nlohmann/json.hpp PATHS /usr/include /usr/local/include NO_CMAKE_FIND_ROOT_PATH REQUIRED)
set(nlohmann_link_dir ${CMAKE_CURRENT_BINARY_DIR}/nlohmann_include)
file(MAKE_DIRECTORY ${nlohmann_link_dir})
file(CREATE_LINK ${MAGCAL_NLOHMANN_DIR}/nlohmann ${nlohmann_link_dir}/nlohmann SYMBOLIC)
set(MAGCAL_CLI_WASM_LINK_OPT "-O3" CACHE STRING "Optimisation level of the wasm CLI's link step")
set(cli_dir ${PROJECT_SOURCE_DIR}/cli)
file(GLOB cli_sources CONFIGURE_DEPENDS ${cli_dir}/*.cpp)
list(FILTER cli_sources EXCLUDE REGEX "/(batch_record_sqlite|sha256|send)\.cpp$")
file(GLOB capi_sources CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/capi/src/*.cpp)
set(eval_sources ${PROJECT_SOURCE_DIR}/eval/scenarios.cpp ${PROJECT_SOURCE_DIR}/eval/runner.cpp
  ${PROJECT_SOURCE_DIR}/eval/tables.cpp ${PROJECT_SOURCE_DIR}/eval/cramer_rao.cpp)

add_executable(magcal_cli_wasm ${cli_sources} ${capi_sources} ${eval_sources} ${CMAKE_CURRENT_LIST_DIR}/cli_native_only.cpp ${CMAKE_CURRENT_LIST_DIR}/cli_db_node.cpp
  ${CMAKE_CURRENT_LIST_DIR}/cli_sha256_node.cpp)
target_include_directories(magcal_cli_wasm PRIVATE ${cli_dir} ${PROJECT_SOURCE_DIR}/capi/include
  ${PROJECT_SOURCE_DIR}/capi/src ${PROJECT_SOURCE_DIR}/eval ${nlohmann_link_dir})
target_link_libraries(magcal_cli_wasm PRIVATE magcal::core)
target_compile_definitions(magcal_cli_wasm PRIVATE MAGCAL_BUILDING MAGCAL_STATIC MAGCAL_CLI_VIEW="node")
target_compile_options(magcal_cli_wasm PRIVATE ${MAGCAL_FP_FLAGS} ${MAGCAL_WASM_LTO_FLAGS} -fexceptions -Wall -Wextra)
# The definition (cli/commands.json, embedded) is parsed by every command:
# without exceptions its JSON parser makes plain calls instead of one JS
# round trip (invoke_*) per call that could throw, which cost most of the
# start-up; the text is the build's own, so a parse error is a build bug.
set_source_files_properties(${cli_dir}/definition.cpp PROPERTIES COMPILE_OPTIONS -fno-exceptions)
# A unity build (batches of 8 sources): each batch parses Eigen, nlohmann and
# the CLI's headers once; with -flto the compile is mostly that parse, and
# this is the largest target of the wasm build. The page's modules stay one
# file per translation unit: their bytes, and so their size budgets, are
# what the size tests measure.
set_target_properties(magcal_cli_wasm PROPERTIES OUTPUT_NAME magcal_cli SUFFIX ".cjs" UNITY_BUILD ON)
target_link_options(magcal_cli_wasm PRIVATE
  ${MAGCAL_WASM_LTO_FLAGS} ${MAGCAL_CLI_WASM_LINK_OPT}
  -fexceptions -sDISABLE_EXCEPTION_CATCHING=0
  -sENVIRONMENT=node -sNODERAWFS=1 -sEXIT_RUNTIME=1
  -sMODULARIZE=1 -sEXPORT_NAME=createMagcalCli -sINVOKE_RUN=0
  -sEXPORTED_FUNCTIONS=[_main,_malloc,_free] -sEXPORTED_RUNTIME_METHODS=[callMain,FS]
  -sALLOW_MEMORY_GROWTH=1 -sMAXIMUM_MEMORY=${MAGCAL_WASM_MAX_MEMORY}
  -sINCOMING_MODULE_JS_API=[wasmBinary,thisProgram,onExit,quit,print,printErr])
include(${cli_dir}/generate.cmake)
magcal_cli_generate(magcal_cli_wasm)
