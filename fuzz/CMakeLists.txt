# libFuzzer targets, built with clang and ASan+UBSan:
#   CC=clang CXX=clang++ cmake -S . -B build-fuzz -DMAGCAL_BUILD_FUZZ=ON
# Run them with scripts/fuzz.sh (a short run of each). The same targets
# replay fuzz/regressions/ and fuzz/corpus/ under ctest in the normal build
# (fuzz/regression_tests.cmake, no libFuzzer needed).
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "MAGCAL_BUILD_FUZZ needs clang (CC=clang CXX=clang++)")
endif()
include(${CMAKE_CURRENT_SOURCE_DIR}/targets.cmake)
foreach(t ${MAGCAL_FUZZ_TARGETS})
  magcal_fuzz_target(fuzz_${t} ${t})
  target_compile_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
  target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
endforeach()
