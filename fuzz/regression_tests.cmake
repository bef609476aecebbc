# Every reproducer in fuzz/regressions/<target>/ and every seed in
# fuzz/corpus/<target>/ replayed through its fuzz target as a ctest, built
# with the normal toolchain: fuzz/regress_main.cpp stands in for libFuzzer's
# main and calls LLVMFuzzerTestOneInput on each file (an invariant broken
# aborts, so the test fails). Included from tests/CMakeLists.txt.
include(${CMAKE_CURRENT_LIST_DIR}/targets.cmake)
foreach(t ${MAGCAL_FUZZ_TARGETS})
  magcal_fuzz_target(fuzz_regress_${t} ${t} ${MAGCAL_FUZZ_DIR}/regress_main.cpp)
  add_test(NAME fuzz_regress.${t}
    COMMAND fuzz_regress_${t} ${MAGCAL_FUZZ_DIR}/regressions/${t} ${MAGCAL_FUZZ_DIR}/corpus/${t})
endforeach()
