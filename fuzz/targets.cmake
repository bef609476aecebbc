# What each fuzz target is built from, shared by the libFuzzer build
# (fuzz/CMakeLists.txt, clang) and the regression tests that replay
# fuzz/regressions/ and fuzz/corpus/ through the same targets with the
# normal toolchain (fuzz/regression_tests.cmake, included from tests/).
set(MAGCAL_FUZZ_DIR ${CMAKE_CURRENT_LIST_DIR})
set(MAGCAL_FUZZ_TARGETS parser calibrate json csv tracker apply receiver)
# The CLI harness runs cli/ (all but main.cpp) in process, as it is.
if(EXISTS ${MAGCAL_FUZZ_DIR}/../cli/main.cpp)
  list(APPEND MAGCAL_FUZZ_TARGETS cli)
endif()

# magcal_fuzz_target(<executable> <target name> <extra sources...>)
function(magcal_fuzz_target exe name)
  set(src ${MAGCAL_FUZZ_DIR}/fuzz_${name}.cpp ${ARGN})
  if(name STREQUAL "cli" AND TARGET magcal_cli_objects)
    # The CLI's own objects (cli/CMakeLists.txt: all of cli/ but main.cpp),
    # compiled once for both; the object libraries linked directly, as
    # only those give their objects.
    add_executable(${exe} ${src})
    target_include_directories(${exe} PRIVATE ${MAGCAL_FUZZ_DIR})
    target_link_libraries(${exe} PRIVATE magcal_cli_objects magcal_capi_objects)
  elseif(name STREQUAL "cli")
    file(GLOB cli_src CONFIGURE_DEPENDS ${MAGCAL_FUZZ_DIR}/../cli/*.cpp)
    list(FILTER cli_src EXCLUDE REGEX "/main\\.cpp$")
    add_executable(${exe} ${src} ${cli_src})
    target_include_directories(${exe} PRIVATE ${MAGCAL_FUZZ_DIR} ${MAGCAL_FUZZ_DIR}/../cli)
    include(${MAGCAL_FUZZ_DIR}/../cli/generate.cmake)
    magcal_cli_generate(${exe})
    # As cli/CMakeLists.txt links magcal_cli: the C API's objects (with
    # report_json) over the core, and the evaluation suite.
    # and what magcal batch needs (libcrypto, SQLite, threads).
    find_package(OpenSSL REQUIRED COMPONENTS Crypto)
    find_package(SQLite3 REQUIRED)
    find_package(Threads REQUIRED)
    target_link_libraries(${exe} PRIVATE magcal_capi_objects magcal_core magcal_eval OpenSSL::Crypto SQLite::SQLite3
      Threads::Threads)
  else()
    add_executable(${exe} ${src})
    target_include_directories(${exe} PRIVATE ${MAGCAL_FUZZ_DIR})
    target_link_libraries(${exe} PRIVATE magcal_static magcal_core)
    if(name STREQUAL "receiver")  # the firmware's C receiver, against the core's encoder
      target_sources(${exe} PRIVATE ${MAGCAL_FUZZ_DIR}/../examples/firmware/magcal_receiver.c)
      target_include_directories(${exe} PRIVATE ${MAGCAL_FUZZ_DIR}/../examples/firmware)
    endif()
    if(name STREQUAL "apply")  # also calls the C++ JSON reader the CLI uses
      target_include_directories(${exe} PRIVATE ${MAGCAL_FUZZ_DIR}/../capi/src)
    endif()
  endif()
  target_compile_options(${exe} PRIVATE ${MAGCAL_FP_FLAGS})
endfunction()
