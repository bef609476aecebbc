# The Embind module: the core and nothing else. The JS package (js/) wraps it.
# Link level: -Oz gives the smallest .wasm for Eigen code, but -O3 makes a fit
# about 1.4x native instead of 2.2x for about 8 KB more gzip (docs/toolchain.md,
# docs/performance.md).
set(MAGCAL_WASM_LINK_OPT "-O3" CACHE STRING "Optimisation level of the wasm link step")
set(MAGCAL_WASM_MAX_MEMORY "1GB" CACHE STRING "Cap on the wasm heap (memory growth stops there)")

add_executable(magcal_wasm
  bind_fit.cpp
  bind_calibrate.cpp
  bind_simulate.cpp
  bind_parser.cpp)
target_link_libraries(magcal_wasm PRIVATE magcal::core)
target_compile_options(magcal_wasm PRIVATE ${MAGCAL_FP_FLAGS} -Wall -Wextra)
set_target_properties(magcal_wasm PROPERTIES OUTPUT_NAME magcal_wasm SUFFIX ".mjs")
# ENVIRONMENT=web: 3.1.6's ES6 glue breaks in Node's ESM scope, so Node gets a
# small entry (js/src/loader.node.js) that hands the .wasm bytes in as wasmBinary.
# No exception machinery: the core returns status codes, the bindings return
# {status, message} objects and the JS layer throws.
target_link_options(magcal_wasm PRIVATE
  --bind
  ${MAGCAL_WASM_LINK_OPT}
  -sMODULARIZE=1
  -sEXPORT_ES6=1
  -sEXPORT_NAME=createMagcalModule
  -sENVIRONMENT=web
  -sFILESYSTEM=0
  -sALLOW_MEMORY_GROWTH=1
  -sMAXIMUM_MEMORY=${MAGCAL_WASM_MAX_MEMORY}
  -sINCOMING_MODULE_JS_API=[wasmBinary,locateFile,instantiateWasm,print,printErr,onAbort]
  -sDISABLE_EXCEPTION_CATCHING=1)
