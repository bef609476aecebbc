# The benchmark: `cmake -DMAGCAL_BUILD_BENCH=ON` then run bench/magcal_bench.
# OpenCV is used only here, to time cv::fitEllipse* on the same points.
add_executable(magcal_bench bench_main.cpp)
target_link_libraries(magcal_bench PRIVATE magcal_core)
target_compile_options(magcal_bench PRIVATE ${MAGCAL_FP_FLAGS})
find_package(OpenCV QUIET COMPONENTS core imgproc)
if(OpenCV_FOUND)
  target_compile_definitions(magcal_bench PRIVATE MAGCAL_BENCH_OPENCV=1)
  target_link_libraries(magcal_bench PRIVATE ${OpenCV_LIBS})
  target_include_directories(magcal_bench PRIVATE ${OpenCV_INCLUDE_DIRS})
else()
  message(STATUS "magcal bench: OpenCV not found; cv::fitEllipse comparison disabled")
endif()
