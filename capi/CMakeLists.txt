# The C ABI over the core: libmagcal.so (magcal_shared) and libmagcal.a
# (magcal_static), one header, install rules and a CMake package.
find_package(nlohmann_json 3.2 REQUIRED)
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

file(GLOB MAGCAL_CAPI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)

# Compiled once, linked into both libraries (and the CLI, through the static one).
add_library(magcal_capi_objects OBJECT ${MAGCAL_CAPI_SOURCES})
target_include_directories(magcal_capi_objects PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/src>)
# nlohmann is a build-only dependency: it never appears in an installed header.
target_link_libraries(magcal_capi_objects PRIVATE magcal_core nlohmann_json::nlohmann_json)
target_compile_definitions(magcal_capi_objects PRIVATE MAGCAL_BUILDING)
target_compile_options(magcal_capi_objects PRIVATE ${MAGCAL_FP_FLAGS} -Wall -Wextra -Wpedantic)
set_target_properties(magcal_capi_objects PROPERTIES
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON POSITION_INDEPENDENT_CODE ON)

set(MAGCAL_PUBLIC_INCLUDE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)

add_library(magcal_shared SHARED $<TARGET_OBJECTS:magcal_capi_objects>)
add_library(magcal::magcal ALIAS magcal_shared)
target_include_directories(magcal_shared PUBLIC ${MAGCAL_PUBLIC_INCLUDE})
target_link_libraries(magcal_shared PRIVATE magcal_core)
target_link_options(magcal_shared PRIVATE
  "LINKER:--version-script=${CMAKE_CURRENT_SOURCE_DIR}/magcal.map"
  "LINKER:--exclude-libs,ALL")
# Every symbol resolved at link time, except under the sanitizers: clang links
# their runtime into executables only, and the library finds it there.
if(NOT MAGCAL_SANITIZE)
  target_link_options(magcal_shared PRIVATE "LINKER:--no-undefined")
endif()
set_target_properties(magcal_shared PROPERTIES
  OUTPUT_NAME magcal EXPORT_NAME magcal LINKER_LANGUAGE CXX
  # From 0.3 the ABI rule holds (capi/include/magcal.h: no struct or
  # signature changes; growth by parameter and field name), so a minor
  # version adds and never breaks: the soname is libmagcal.so.0. (0.2's was
  # libmagcal.so.0.2: a 0.2 binary relinks once, without source changes.)
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}
  LINK_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/magcal.map)

# Self-contained archive: the core's objects go in too, so an installed
# libmagcal.a needs nothing but the C++ runtime.
add_library(magcal_static STATIC
  $<TARGET_OBJECTS:magcal_capi_objects> $<TARGET_OBJECTS:magcal_core>)
add_library(magcal::magcal_static ALIAS magcal_static)
target_include_directories(magcal_static PUBLIC ${MAGCAL_PUBLIC_INCLUDE})
target_compile_definitions(magcal_static INTERFACE MAGCAL_STATIC)
# A C program linking the archive must pull in the C++ runtime itself (and
# the threads calibrate() starts: src/parallel.cpp).
if(NOT MSVC)
  target_link_libraries(magcal_static INTERFACE stdc++ m pthread)
endif()
set_target_properties(magcal_static PROPERTIES OUTPUT_NAME magcal EXPORT_NAME magcal_static LINKER_LANGUAGE CXX)

install(TARGETS magcal_shared magcal_static EXPORT magcalTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT capi
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT capi
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT capi)
install(FILES include/magcal.h include/magcal_compat_0_2.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} COMPONENT capi)
set(MAGCAL_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/magcal)
install(EXPORT magcalTargets NAMESPACE magcal:: DESTINATION ${MAGCAL_CMAKE_DIR} COMPONENT capi)
configure_package_config_file(cmake/magcalConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/magcalConfig.cmake INSTALL_DESTINATION ${MAGCAL_CMAKE_DIR})
# The ABI rule (magcal.h): a minor version adds and never breaks, so any 0.x
# request up to this version is compatible.
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/magcalConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/magcalConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/magcalConfigVersion.cmake
  DESTINATION ${MAGCAL_CMAKE_DIR} COMPONENT capi)

# The header's version macros must follow project(VERSION ...).
file(STRINGS include/magcal.h _magcal_ver REGEX "^#define MAGCAL_VERSION_(MAJOR|MINOR|PATCH) ")
string(REGEX REPLACE ".*MAJOR ([0-9]+).*MINOR ([0-9]+).*PATCH ([0-9]+).*" "\\1.\\2.\\3" _magcal_ver "${_magcal_ver}")
if(NOT _magcal_ver STREQUAL PROJECT_VERSION)
  message(FATAL_ERROR "capi/include/magcal.h says version ${_magcal_ver}, project() says ${PROJECT_VERSION}")
endif()

# pkg-config: lib/pkgconfig/magcal.pc, relocatable (prefix from ${pcfiledir},
# so `cmake --install --prefix ANY` gives a working file).
if(IS_ABSOLUTE "${CMAKE_INSTALL_LIBDIR}")
  set(MAGCAL_PC_PREFIX "${CMAKE_INSTALL_PREFIX}")
  set(MAGCAL_PC_LIBDIR "${CMAKE_INSTALL_LIBDIR}")
else()
  # ${pcfiledir} is <prefix>/<libdir>/pkgconfig: one ".." per component, plus one.
  string(REGEX REPLACE "[^/]+" ".." _magcal_up "${CMAKE_INSTALL_LIBDIR}/pkgconfig")
  set(MAGCAL_PC_PREFIX "\${pcfiledir}/${_magcal_up}")
  set(MAGCAL_PC_LIBDIR "\${prefix}/${CMAKE_INSTALL_LIBDIR}")
endif()
if(IS_ABSOLUTE "${CMAKE_INSTALL_INCLUDEDIR}")
  set(MAGCAL_PC_INCLUDEDIR "${CMAKE_INSTALL_INCLUDEDIR}")
else()
  set(MAGCAL_PC_INCLUDEDIR "\${prefix}/${CMAKE_INSTALL_INCLUDEDIR}")
endif()
configure_file(cmake/magcal.pc.in ${CMAKE_CURRENT_BINARY_DIR}/magcal.pc @ONLY)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/magcal.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig COMPONENT capi)
