# Small programs showing the two native ways in: the C API and the C++ core.
# (examples/browser is served, not built.)
add_executable(example_c_calibrate c/calibrate.c)
target_link_libraries(example_c_calibrate PRIVATE magcal_shared m)
set_target_properties(example_c_calibrate PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON)

add_executable(example_c_track c/track.c)
target_link_libraries(example_c_track PRIVATE magcal_shared m)
set_target_properties(example_c_track PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON)

add_executable(example_cpp_calibrate cpp/calibrate.cpp)
target_link_libraries(example_cpp_calibrate PRIVATE magcal_core)
target_compile_options(example_cpp_calibrate PRIVATE ${MAGCAL_FP_FLAGS})

# Their ctest entries (capi.example_c, capi.example_cpp) live in tests/capi,
# because add_test before the top level's enable_testing() is dropped.

# A rig session against its reference (the C API's verify, the fitted
# correction, the calibration saved as JSON v2); its ctest (capi.example_c_rig)
# compares it with magcal verify --fit-correction on the same file.
add_executable(example_c_rig c/rig.c)
target_link_libraries(example_c_rig PRIVATE magcal_shared m)
set_target_properties(example_c_rig PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON)
