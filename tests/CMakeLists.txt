find_package(doctest REQUIRED)

# One doctest binary per area of the core, so a failure names its area.
set(MAGCAL_CORE_TESTS fit compensation calibration parser simulator tracker errors real_data evaluation)
add_library(magcal_doctest_main STATIC core/doctest_main.cpp)
target_link_libraries(magcal_doctest_main PUBLIC doctest::doctest)
target_compile_definitions(magcal_doctest_main PUBLIC DOCTEST_CONFIG_COLORS_NONE)
foreach(t ${MAGCAL_CORE_TESTS})
  add_executable(test_${t} core/test_${t}.cpp)
  target_link_libraries(test_${t} PRIVATE magcal_core magcal_eval magcal_doctest_main)
  target_include_directories(test_${t} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/core)
  target_compile_options(test_${t} PRIVATE ${MAGCAL_FP_FLAGS})
  target_compile_definitions(test_${t} PRIVATE
    MAGCAL_REAL_DATA_DIR="${CMAKE_SOURCE_DIR}/../shared/data/real")
  add_test(NAME core.${t} COMMAND test_${t})
endforeach()

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/capi/CMakeLists.txt AND NOT EMSCRIPTEN)
  add_subdirectory(capi)
endif()
