cmake_minimum_required(VERSION 3.25)
project(animcurve VERSION 0.2.0 DESCRIPTION "Keyframe-animation curve engine" LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(ANIMCURVE_WERROR "Treat warnings as errors" OFF)
option(ANIMCURVE_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(ANIMCURVE_TSAN "Build with ThreadSanitizer" OFF)
option(ANIMCURVE_FUZZ "Build the libFuzzer targets (clang only)" OFF)
option(ANIMCURVE_BUILD_TESTS "Build the test suite" ON)
option(ANIMCURVE_BUILD_BENCH "Build the benchmark" ON)
option(ANIMCURVE_BUILD_SAMPLES "Build samples/ inside the main build" ON)

include(GNUInstallDirs)
include(cmake/warnings.cmake)

find_package(glm CONFIG REQUIRED)
find_package(nlohmann_json 3.10 CONFIG REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
# TBB: only animcurve_parallel (Sampler::sample_parallel) links it; the tree builds that
# library, its tests and the benchmark, so it is required here, but not by a consumer of the
# installed package that does not ask for the "parallel" component.
find_package(TBB CONFIG REQUIRED)

add_subdirectory(runtime)
add_subdirectory(engine)
add_subdirectory(channels)
add_subdirectory(io)
add_subdirectory(plot)

# The umbrella target: everything a program linking the runtime needs.
add_library(animcurve INTERFACE)
add_library(animcurve::animcurve ALIAS animcurve)
target_link_libraries(animcurve INTERFACE animcurve_engine animcurve_channels animcurve_io)
target_include_directories(animcurve INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)

add_subdirectory(cli)

if(ANIMCURVE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(ANIMCURVE_FUZZ AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/tests/fuzz/CMakeLists.txt)
  add_subdirectory(tests/fuzz)
endif()
if(ANIMCURVE_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(ANIMCURVE_BUILD_SAMPLES)
  add_subdirectory(samples)
endif()

# The Python module (python/), for Debian's /usr/bin/python3 (whose packages provide pybind11,
# NumPy and pytest) unless Python3_EXECUTABLE says otherwise; on by default when that Python's
# development files and pybind11 are found.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python 3 the module is built for")
endif()
find_package(Python3 3.8 COMPONENTS Interpreter Development.Module QUIET)
if(Python3_FOUND)
  find_package(pybind11 2.6 CONFIG QUIET)
endif()
# Off by default in sanitizer builds: an instrumented module cannot load into an uninstrumented
# interpreter without preloading the sanitizer runtime.
if(Python3_FOUND AND pybind11_FOUND AND NOT ANIMCURVE_SANITIZE AND NOT ANIMCURVE_TSAN)
  option(ANIMCURVE_PYTHON "Build the Python module (python/)" ON)
else()
  option(ANIMCURVE_PYTHON "Build the Python module (python/)" OFF)
endif()
if(ANIMCURVE_PYTHON)
  if(NOT Python3_FOUND OR NOT pybind11_FOUND)
    message(FATAL_ERROR "ANIMCURVE_PYTHON needs Python 3 with its development files and "
                        "pybind11 (Debian: python3-dev pybind11-dev; scripts/setup installs them)")
  endif()
  add_subdirectory(python)
else()
  message(STATUS "python: the module is off (ANIMCURVE_PYTHON; needs Python 3 and pybind11)")
endif()

# Installation and the CMake package config. The component "runtime" (animcurve::runtime: the
# Sampler, its blob reader and kernels, on the standard library alone) has an export of its own,
# which the package config loads without finding any other dependency.
install(TARGETS animcurve_runtime
  EXPORT animcurveRuntimeTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(EXPORT animcurveRuntimeTargets NAMESPACE animcurve::
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/animcurve)
install(TARGETS animcurve_engine animcurve_channels animcurve_io animcurve_plot animcurve
  EXPORT animcurveTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/ runtime/include/ engine/include/ channels/include/ io/include/ plot/include/
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT animcurveTargets NAMESPACE animcurve::
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/animcurve)
# The optional component "parallel" (animcurve::parallel, needs TBB) in an export of its own,
# loaded by the package config only when a consumer asks for it.
install(TARGETS animcurve_parallel
  EXPORT animcurveParallelTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(EXPORT animcurveParallelTargets NAMESPACE animcurve::
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/animcurve)
include(CMakePackageConfigHelpers)
configure_package_config_file(cmake/animcurveConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/animcurveConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/animcurve)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/animcurveConfigVersion.cmake
  COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/animcurveConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/animcurveConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/animcurve)
