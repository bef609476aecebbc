# Two Embind modules over the core; the JS package (js/) wraps them.
#   magcal_wasm: everything a page needs at start (fits, live fit, coverage,
#     calibration, apply, tracker, parser).
#   magcal_sim: the seeded simulator, verify() (magcal::verify with its text
#     and JSON: 26.6 KB gzip at -O3 in the main module, which a page needs
#     only for a live check against a reference) and describe() for the build
#     (js/scripts/describe.mjs), loaded on demand (js/src/simulate.js),
#     so that a page that never simulates does not download it: it is 10.5 KB
#     gzip of the main module (docs/performance.md, "Size of the web payload").
# Link level: -Oz gives the smallest .wasm for Eigen code, but -O3 makes a fit
# about 1.4x native instead of 2.2x for about 9 KB more gzip (docs/toolchain.md,
# docs/performance.md), so the main module links at -O3. The simulator is not
# a hot path in a page and links at -Oz.
set(MAGCAL_WASM_LINK_OPT "-O3" CACHE STRING "Optimisation level of the main wasm module's link step")
set(MAGCAL_WASM_SIM_LINK_OPT "-Oz" CACHE STRING "Optimisation level of the simulator module's link step")
set(MAGCAL_WASM_MAX_MEMORY "1GB" CACHE STRING "Cap on the wasm heap (memory growth stops there)")
# Link-time optimisation of the core and the bindings together: the main
# module 9.2 KB gzip smaller (230,028 -> 220,805 B) with the same bits and
# no slower (docs/performance.md). The core library of a wasm build is only
# linked by emcc, which reads the LLVM bitcode objects -flto leaves.
option(MAGCAL_WASM_LTO "Compile the core and the bindings with -flto in the wasm build" ON)
if(MAGCAL_WASM_LTO)
  set(MAGCAL_WASM_LTO_FLAGS -flto)
  target_compile_options(magcal_core PRIVATE ${MAGCAL_WASM_LTO_FLAGS})
else()
  set(MAGCAL_WASM_LTO_FLAGS)
endif()
# No RTTI in the core and the Embind modules: nothing there uses typeid or
# dynamic_cast, and with RTTI every std::function's lambda kept a type_info
# and its mangled name (7.3 KB of the data section) and the main module
# linked libc++abi's __dynamic_cast. Embind then names types by address
# (EMSCRIPTEN_HAS_UNBOUND_TYPE_NAMES=0): a binding that uses an unregistered
# type fails to compile instead of naming it at run time. The wasm CLI
# (cli.cmake) keeps RTTI for its own code: it catches by type; libc++
# places std::function's target()/target_type() after operator() in the
# vtable, so its calls into the core's std::functions are the same either way.
option(MAGCAL_WASM_RTTI "Compile the core and the Embind modules of the wasm build with RTTI" OFF)
if(MAGCAL_WASM_RTTI)
  set(MAGCAL_WASM_RTTI_FLAGS)
else()
  set(MAGCAL_WASM_RTTI_FLAGS -fno-rtti -DEMSCRIPTEN_HAS_UNBOUND_TYPE_NAMES=0)
  target_compile_options(magcal_core PRIVATE -fno-rtti)
  # At the link too: emcc then takes the embind library built without RTTI
  # (libembind.a, not libembind-rtti.a). With the RTTI one, its type ids of
  # val and std::string (typeid addresses) differ from the bindings' and
  # every binding fails at its first call ("due to unbound types").
  set(MAGCAL_WASM_RTTI_LINK_FLAGS -fno-rtti)
endif()
# The core's files that run once per call, not per sample (the report's
# fields and text, the tables, the grade, the number text, the parser's
# option checks and counts, calibrate_many's frame) and the bindings, which
# only move values between JS and the core: compiled -Oz (minsize), which
# LTO keeps per function, so they are smaller while the fits, the parser's
# per-line code and the tracker stay at -O3 (docs/performance.md).
option(MAGCAL_WASM_COLD_OZ "Compile the cold parts of the core and the bindings at -Oz in the wasm build" ON)
set(MAGCAL_WASM_COLD_SOURCES
  report/report_fields.cpp report/report_text.cpp
  tables/batch_summary.cpp tables/enum_names.cpp tables/option_table.cpp tables/status.cpp
  calibrate/calibrate_many.cpp calibrate/calibration.cpp calibrate/calibration_options.cpp calibrate/diagnostics.cpp
  util/number_text.cpp util/shortest_decimal.cpp util/set_label.cpp
  parse/stream_parser_options.cpp parse/stream_parser_accounting.cpp
  track/tracker_options.cpp)
if(MAGCAL_WASM_COLD_OZ)
  list(TRANSFORM MAGCAL_WASM_COLD_SOURCES PREPEND ${PROJECT_SOURCE_DIR}/core/src/)
  set_property(SOURCE ${MAGCAL_WASM_COLD_SOURCES} TARGET_DIRECTORY magcal_core APPEND PROPERTY COMPILE_OPTIONS -Oz)
  set(MAGCAL_WASM_BIND_OPT -Oz)
else()
  set(MAGCAL_WASM_BIND_OPT)
endif()

# The core as a unity build (batches of 8 sources): with -flto its compile
# is mostly parsing Eigen, once per batch instead of once per file. The
# device protocol stays a file of its own: in a batch, the other files'
# static initialisers came with it into the device module (1.5 KB gzip).
set_target_properties(magcal_core PROPERTIES UNITY_BUILD ON)
set_source_files_properties(${PROJECT_SOURCE_DIR}/core/src/device/device_protocol.cpp
  TARGET_DIRECTORY magcal_core PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)

# ENVIRONMENT=web: 3.1.6's ES6 glue breaks in Node's ESM scope, so Node gets a
# small entry (js/src/loader.node.js) that hands the .wasm bytes in as wasmBinary.
# No exception machinery: the core returns status codes, the bindings return
# {status, message} objects and the JS layer throws.
set(MAGCAL_WASM_COMMON_LINK_OPTIONS
  --bind
  ${MAGCAL_WASM_LTO_FLAGS}
  -sMODULARIZE=1
  -sEXPORT_ES6=1
  -sENVIRONMENT=web
  -sFILESYSTEM=0
  -sALLOW_MEMORY_GROWTH=1
  -sMAXIMUM_MEMORY=${MAGCAL_WASM_MAX_MEMORY}
  -sDISABLE_EXCEPTION_CATCHING=1)

# One Embind module NAME.mjs over the core: its sources, link level and
# link options of its own besides the common ones.
function(magcal_wasm_module name)
  cmake_parse_arguments(PARSE_ARGV 1 M "" "LINK_OPT" "SOURCES;LINK_OPTIONS")
  add_executable(${name} ${M_SOURCES})
  target_link_libraries(${name} PRIVATE magcal::core)
  target_compile_options(${name} PRIVATE ${MAGCAL_FP_FLAGS} ${MAGCAL_WASM_LTO_FLAGS} ${MAGCAL_WASM_RTTI_FLAGS} ${MAGCAL_WASM_BIND_OPT} -Wall -Wextra)
  set_target_properties(${name} PROPERTIES OUTPUT_NAME ${name} SUFFIX ".mjs")
  target_link_options(${name} PRIVATE ${MAGCAL_WASM_COMMON_LINK_OPTIONS} ${MAGCAL_WASM_RTTI_LINK_FLAGS} ${M_LINK_OPT} ${M_LINK_OPTIONS})
endfunction()

magcal_wasm_module(magcal_wasm
  SOURCES bind_fit.cpp bind_calibrate.cpp bind_parser.cpp bind_sets.cpp
  LINK_OPT ${MAGCAL_WASM_LINK_OPT}
  LINK_OPTIONS -sEXPORT_NAME=createMagcalModule
               -sINCOMING_MODULE_JS_API=[wasmBinary,locateFile,instantiateWasm,print,printErr,onAbort]
               --emit-symbol-map
               -sMALLOC=emmalloc)

# emmalloc: 2,789 B gzip smaller than dlmalloc, the same results (parity,
# apply-bits, memory-cap tests); the main module needs no calloc, which
# Debian's emmalloc lacks (see magcal_sim below).
# --emit-symbol-map: the function names (index:name per line) in a file of
# their own, magcal_wasm.symbols, that the package ships beside the .wasm: a
# trace's wasm-function[N] is line N+1's name there. A name section inside
# the .wasm would cost every page about 60 KB gzip; the separate file leaves
# the .wasm's bytes as they were.

# SINGLE_FILE (the .wasm inlined as base64 in the glue, about 8 KB gzip more
# than two files): the module on demand is one ES module, found by whatever
# resolves the package's dynamic import (Node, a browser, Vite, esbuild)
# without a second wasm URL for the caller to pass. dlmalloc: emmalloc was
# 1.6 KB gzip smaller but Debian's 3.1.6 build of it has no calloc, which
# verify's code (Eigen's zero-filled matrices) needs.
magcal_wasm_module(magcal_sim
  SOURCES bind_simulate.cpp bind_describe.cpp bind_verify.cpp
  LINK_OPT ${MAGCAL_WASM_SIM_LINK_OPT}
  LINK_OPTIONS -sEXPORT_NAME=createMagcalSimModule -sSINGLE_FILE=1
               -sINCOMING_MODULE_JS_API=[print,printErr,onAbort])

# The device protocol (bind_device.cpp) for the page's Send to device and the
# Node CLI's `magcal send`: its own small module, on demand like the
# simulator's, so the main module (at its size budget) carries none of it.
magcal_wasm_module(magcal_device
  SOURCES bind_device.cpp
  LINK_OPT -Oz
  LINK_OPTIONS -sEXPORT_NAME=createMagcalDeviceModule -sSINGLE_FILE=1 -sMALLOC=emmalloc
               -sINCOMING_MODULE_JS_API=[print,printErr,onAbort])

# describe() names the library's version (what magcal_version() returns;
# capi/CMakeLists.txt checks magcal.h against the same project version).
target_compile_definitions(magcal_sim PRIVATE MAGCAL_LIBRARY_VERSION="${PROJECT_VERSION}")
include(${CMAKE_CURRENT_SOURCE_DIR}/cli.cmake)
