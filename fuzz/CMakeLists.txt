# libFuzzer targets, built with clang and ASan+UBSan:
#   CC=clang CXX=clang++ cmake -S . -B build-fuzz -DMAGCAL_BUILD_FUZZ=ON
# Run them with scripts/fuzz.sh (a short run of each).
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "MAGCAL_BUILD_FUZZ needs clang (CC=clang CXX=clang++)")
endif()
foreach(t parser calibrate json csv)
  add_executable(fuzz_${t} fuzz_${t}.cpp)
  target_link_libraries(fuzz_${t} PRIVATE magcal_static magcal_core)
  target_compile_options(fuzz_${t} PRIVATE -fsanitize=fuzzer ${MAGCAL_FP_FLAGS})
  target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
endforeach()
