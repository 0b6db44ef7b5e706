# The generated controller C as libraries for C and C++ projects.
#
#   wmr_asmc::controller         double build (generated/double/)
#   wmr_asmc::controller_float   float build  (generated/float/), float math only
#
# Each holds the typed controller API (wmr_asmc_controller.h, wmr_smc_controller.h,
# wmr_controller.h: status codes, presets) and every model Function's raw CasADi
# entry point (wmr_plant_rk4, wmr_reference_line, ...).  Both use the same C
# symbol names, so a program links one of them.
#
# Use from another CMake project either way:
#   add_subdirectory(path/to/wmr-asmc)            then link wmr_asmc::controller
#   cmake --install build --prefix PREFIX, then   find_package(wmr_asmc REQUIRED)
#
# In this checkout `cmake -S . -B build && cmake --build build && ctest --test-dir build`
# builds both libraries and the examples (examples/c, examples/cpp) and runs them.
cmake_minimum_required(VERSION 3.16)

# One version: pyproject.toml -> python -m codegen -> generated/wmr_version.h -> here.
file(STRINGS "${CMAKE_CURRENT_LIST_DIR}/generated/wmr_version.h" _wmr_asmc_version_lines
     REGEX "^#define WMR_ASMC_VERSION_(MAJOR|MINOR|PATCH) ")
foreach(_wmr_asmc_line IN LISTS _wmr_asmc_version_lines)
  string(REGEX MATCH "VERSION_([A-Z]+) ([0-9]+)" _ "${_wmr_asmc_line}")
  set(_wmr_asmc_version_${CMAKE_MATCH_1} "${CMAKE_MATCH_2}")
endforeach()

project(wmr_asmc
  VERSION ${_wmr_asmc_version_MAJOR}.${_wmr_asmc_version_MINOR}.${_wmr_asmc_version_PATCH}
  DESCRIPTION "Adaptive PI sliding-mode controller of a differential-drive robot, generated C"
  LANGUAGES C)

include(CheckLibraryExists)
include(CMakePackageConfigHelpers)
include(GNUInstallDirs)

if(CMAKE_SOURCE_DIR STREQUAL PROJECT_SOURCE_DIR)
  set(_wmr_asmc_top_level ON)
else()
  set(_wmr_asmc_top_level OFF)
endif()
option(WMR_ASMC_BUILD_EXAMPLES "Build examples/c and examples/cpp and register them with CTest"
       ${_wmr_asmc_top_level})
option(WMR_ASMC_STRICT "Compile the library with the project's strict warnings, as errors"
       ${_wmr_asmc_top_level})
option(WMR_ASMC_INSTALL "Install the libraries, headers and CMake package files" ON)

# libm where the platform has a separate one (not MSVC, not macOS).
check_library_exists(m sin "" WMR_ASMC_HAVE_LIBM)

set(WMR_ASMC_GENERATED "${CMAKE_CURRENT_SOURCE_DIR}/generated")

function(wmr_asmc_add_controller target precision)
  # Every C file of the precision: new model Functions join without an edit here.
  file(GLOB sources CONFIGURE_DEPENDS "${WMR_ASMC_GENERATED}/${precision}/*.c")
  add_library(wmr_asmc_${target} ${sources})
  add_library(wmr_asmc::${target} ALIAS wmr_asmc_${target})
  set_target_properties(wmr_asmc_${target} PROPERTIES
    EXPORT_NAME ${target}
    OUTPUT_NAME wmr_asmc_${target}
    C_STANDARD 99
    C_STANDARD_REQUIRED ON
    C_EXTENSIONS OFF
    POSITION_INDEPENDENT_CODE ON)
  # The headers include ../wmr_dimensions.h and ../wmr_version.h: keep the layout.
  target_include_directories(wmr_asmc_${target} PUBLIC
    $<BUILD_INTERFACE:${WMR_ASMC_GENERATED}/${precision}>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/wmr_asmc/${precision}>)
  if(WMR_ASMC_HAVE_LIBM)
    target_link_libraries(wmr_asmc_${target} PUBLIC m)
  endif()
  if(WMR_ASMC_STRICT AND CMAKE_C_COMPILER_ID MATCHES "GNU|Clang")
    target_compile_options(wmr_asmc_${target} PRIVATE
      -Wall -Wextra -Werror -pedantic -Wmissing-prototypes -Wstrict-prototypes
      $<$<STREQUAL:${precision},float>:-Wdouble-promotion>)
  endif()
endfunction()

wmr_asmc_add_controller(controller double)
wmr_asmc_add_controller(controller_float float)

if(WMR_ASMC_INSTALL)
  set(_wmr_asmc_cmake_dir "${CMAKE_INSTALL_LIBDIR}/cmake/wmr_asmc")
  install(TARGETS wmr_asmc_controller wmr_asmc_controller_float
    EXPORT wmr_asmcTargets
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
    RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  install(FILES "${WMR_ASMC_GENERATED}/wmr_dimensions.h" "${WMR_ASMC_GENERATED}/wmr_version.h"
    DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/wmr_asmc)
  install(DIRECTORY "${WMR_ASMC_GENERATED}/double" "${WMR_ASMC_GENERATED}/float"
    DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/wmr_asmc
    FILES_MATCHING PATTERN "*.h" PATTERN "wmr_input_guard.h" EXCLUDE)
  install(EXPORT wmr_asmcTargets NAMESPACE wmr_asmc:: DESTINATION ${_wmr_asmc_cmake_dir})
  configure_package_config_file(cmake/wmr_asmcConfig.cmake.in
    "${CMAKE_CURRENT_BINARY_DIR}/wmr_asmcConfig.cmake"
    INSTALL_DESTINATION ${_wmr_asmc_cmake_dir})
  # 0.x: a minor version may change the C API.
  write_basic_package_version_file("${CMAKE_CURRENT_BINARY_DIR}/wmr_asmcConfigVersion.cmake"
    COMPATIBILITY SameMinorVersion)
  install(FILES "${CMAKE_CURRENT_BINARY_DIR}/wmr_asmcConfig.cmake"
                "${CMAKE_CURRENT_BINARY_DIR}/wmr_asmcConfigVersion.cmake"
    DESTINATION ${_wmr_asmc_cmake_dir})
endif()

if(WMR_ASMC_BUILD_EXAMPLES)
  enable_testing()
  add_subdirectory(examples/c)
  add_subdirectory(examples/cpp)
endif()
