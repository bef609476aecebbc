file(GLOB_RECURSE MAGCAL_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(magcal_core STATIC ${MAGCAL_CORE_SOURCES})
add_library(magcal::core ALIAS magcal_core)
target_include_directories(magcal_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
# The stage folders include each other's private headers by path from src/
# ("util/parallel.hpp"); docs/architecture.md draws which may include which.
target_include_directories(magcal_core PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(magcal_core PUBLIC Eigen3::Eigen)
target_compile_options(magcal_core PRIVATE ${MAGCAL_FP_FLAGS} -Wall -Wextra -Wpedantic)
# Eigen's own asserts are off (NDEBUG) in Release builds, the tests' too; the
# core checks its inputs itself.
# No Eigen SIMD: wasm has none, and the same scalar code natively gives the
# same digits as the wasm build (the hot loops are hand-written anyway).
target_compile_definitions(magcal_core PUBLIC EIGEN_MPL2_ONLY EIGEN_DONT_VECTORIZE)
set_target_properties(magcal_core PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
# calibrate() spreads its per-azimuth stages over the cores natively
# (src/util/parallel.cpp); the wasm build has no threads and runs them in order.
if(EMSCRIPTEN)
  target_compile_definitions(magcal_core PRIVATE MAGCAL_NO_THREADS)
else()
  find_package(Threads REQUIRED)
  target_link_libraries(magcal_core PUBLIC Threads::Threads)
endif()
# The moment sums are written in pairs of doubles (moments.cpp): f64x2 in
# wasm. Only this file: auto-vectorised wasm elsewhere is slower in Node
# (docs/performance.md, "Measurements behind the code"). Needs wasm SIMD (every current
# browser engine and Node >= 16).
if(EMSCRIPTEN)
  set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/src/fit/moments.cpp PROPERTIES COMPILE_OPTIONS -msimd128)
endif()
# The loops of fast_atan2 (src/util/fast_atan2.hpp, selects only: apply's and
# the phase pass of coverage and turn detection) vectorise only where the
# compiler may evaluate both sides of a select: no trapping math (the library
# never reads the FP exception flags; the values are the same IEEE
# operations, so native and wasm agree bit for bit). In wasm, f64x2.
set(MAGCAL_SELECT_LOOP_OPTIONS -fno-trapping-math)
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/src/apply/coverage.cpp PROPERTIES COMPILE_OPTIONS "${MAGCAL_SELECT_LOOP_OPTIONS}")
if(EMSCRIPTEN)
  list(APPEND MAGCAL_SELECT_LOOP_OPTIONS -msimd128)
endif()
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/src/apply/apply.cpp PROPERTIES COMPILE_OPTIONS "${MAGCAL_SELECT_LOOP_OPTIONS}")

# fast_float (Debian's libfast-float-dev, header-only) reads the numbers.
# Only its own folder goes on the include path: under Emscripten the whole
# of /usr/include would shadow the wasm sysroot's C library.
find_path(MAGCAL_FAST_FLOAT_ROOT fast_float/fast_float.h PATHS /usr/include /usr/local/include NO_CMAKE_FIND_ROOT_PATH REQUIRED)
set(MAGCAL_FAST_FLOAT_INCLUDE ${CMAKE_BINARY_DIR}/third_party/include)
file(MAKE_DIRECTORY ${MAGCAL_FAST_FLOAT_INCLUDE})
file(CREATE_LINK ${MAGCAL_FAST_FLOAT_ROOT}/fast_float ${MAGCAL_FAST_FLOAT_INCLUDE}/fast_float SYMBOLIC)
target_include_directories(magcal_core PRIVATE ${MAGCAL_FAST_FLOAT_INCLUDE})
