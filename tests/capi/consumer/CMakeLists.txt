# An outside project using an installed magcal, as a user would.
cmake_minimum_required(VERSION 3.16)
project(magcal_consumer C)
find_package(magcal 0.2 REQUIRED)
add_executable(consumer_shared main.c)
target_link_libraries(consumer_shared PRIVATE magcal::magcal)
add_executable(consumer_static main.c)
target_link_libraries(consumer_static PRIVATE magcal::magcal_static)
