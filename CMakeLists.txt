cmake_minimum_required(VERSION 3.16)
project(magcal VERSION 0.3.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
# Built on its own, or pulled into another project (add_subdirectory,
# FetchContent)? A parent gets the libraries only, unless it asks for more.
# (PROJECT_IS_TOP_LEVEL needs CMake 3.21; this works from 3.16.)
if(CMAKE_SOURCE_DIR STREQUAL PROJECT_SOURCE_DIR)
  set(MAGCAL_TOP_LEVEL ON)
else()
  set(MAGCAL_TOP_LEVEL OFF)
endif()
# The default build type is ours to choose only when we are the build.
if(MAGCAL_TOP_LEVEL AND NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "" FORCE)
endif()

option(MAGCAL_BUILD_TESTS "Build the doctest suites" ${MAGCAL_TOP_LEVEL})
option(MAGCAL_BUILD_CLI "Build the magcal command-line tool" ${MAGCAL_TOP_LEVEL})
option(MAGCAL_BUILD_EXAMPLES "Build the C and C++ examples" ${MAGCAL_TOP_LEVEL})
option(MAGCAL_BUILD_EVAL "Build the evaluation tool (magcal_evaluate)" ${MAGCAL_TOP_LEVEL})
option(MAGCAL_BUILD_BENCH "Build the benchmark (needs libbenchmark-dev; OpenCV optional)" OFF)
option(MAGCAL_BUILD_FUZZ "Build libFuzzer targets (clang only)" OFF)
option(MAGCAL_SANITIZE "Build everything with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
if(EMSCRIPTEN)
  option(MAGCAL_BUILD_WASM "Build the Embind WebAssembly module" ON)
endif()

# The same floating-point contract everywhere, so native and wasm give the
# same digits: no FMA contraction, no fast-math.
set(MAGCAL_FP_FLAGS -ffp-contract=off -fno-fast-math)

if(MAGCAL_BUILD_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined -g)
  add_link_options(-fsanitize=address,undefined)
  if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    # C programs that link the C++ library need UBSan's C++ part (the vptr
    # checks) and the C++ runtime it calls; clang's C driver links neither.
    add_link_options(-fsanitize-link-c++-runtime $<$<LINK_LANGUAGE:C>:-lstdc++>)
  endif()
endif()
if(MAGCAL_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
  if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    # C programs that link the C++ library need UBSan's C++ part (the vptr
    # checks) and the C++ runtime it calls; clang's C driver links neither.
    add_link_options(-fsanitize-link-c++-runtime $<$<LINK_LANGUAGE:C>:-lstdc++>)
  endif()
endif()

if(EMSCRIPTEN)
  find_package(Eigen3 3.3 REQUIRED NO_MODULE NO_CMAKE_FIND_ROOT_PATH)
else()
  find_package(Eigen3 3.3 REQUIRED NO_MODULE)
endif()

add_subdirectory(core)

if(EMSCRIPTEN)
  if(MAGCAL_BUILD_WASM)
    add_subdirectory(wasm)
  endif()
  if(MAGCAL_BUILD_TESTS AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/tests/CMakeLists.txt)
    enable_testing()
    add_subdirectory(tests)
  endif()
  return()
endif()

# The evaluation library is also what the tests and the CLI link; without
# MAGCAL_BUILD_EVAL it is built only for them (not as part of `all`).
if(MAGCAL_BUILD_EVAL)
  add_subdirectory(eval)
elseif(MAGCAL_BUILD_TESTS OR MAGCAL_BUILD_CLI)
  add_subdirectory(eval EXCLUDE_FROM_ALL)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/capi/CMakeLists.txt)
  add_subdirectory(capi)
endif()
if(MAGCAL_BUILD_CLI AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/cli/CMakeLists.txt)
  add_subdirectory(cli)
endif()
if(MAGCAL_BUILD_EXAMPLES AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/examples/CMakeLists.txt)
  add_subdirectory(examples)
endif()
if(MAGCAL_BUILD_TESTS AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/tests/CMakeLists.txt)
  enable_testing()
  add_subdirectory(tests)
endif()
if(MAGCAL_BUILD_BENCH AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench/CMakeLists.txt)
  add_subdirectory(bench)
endif()
if(MAGCAL_BUILD_FUZZ AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/CMakeLists.txt)
  add_subdirectory(fuzz)
endif()
