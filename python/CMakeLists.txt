# python/: the `animcurve` Python package — a pybind11 extension (animcurve._animcurve) with an
# __init__.py that re-exports it, type stubs and the py.typed marker. The build tree holds the
# package in ${CMAKE_CURRENT_BINARY_DIR}/animcurve, so PYTHONPATH=<build>/python imports it;
# `cmake --install` copies it into the prefix's site-packages (ANIMCURVE_PYTHON_INSTALL_DIR).

# The extension is a shared object linking the static libraries: they must be position
# independent.
set_target_properties(animcurve_runtime animcurve_engine animcurve_channels animcurve_io animcurve_plot PROPERTIES
  POSITION_INDEPENDENT_CODE ON)

file(GLOB python_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
# pybind11's headers come in as SYSTEM includes, so our warning flags apply to our code only.
pybind11_add_module(animcurve_python MODULE NO_EXTRAS ${python_sources})
target_link_libraries(animcurve_python PRIVATE animcurve::animcurve animcurve_plot nlohmann_json::nlohmann_json
                      animcurve_warnings)
set(package_dir ${CMAKE_CURRENT_BINARY_DIR}/animcurve)
set_target_properties(animcurve_python PROPERTIES
  OUTPUT_NAME _animcurve
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON
  LIBRARY_OUTPUT_DIRECTORY ${package_dir})
target_compile_definitions(animcurve_python PRIVATE ANIMCURVE_VERSION="${PROJECT_VERSION}")

set(package_files __init__.py __init__.pyi py.typed)
foreach(f ${package_files})
  configure_file(animcurve/${f} ${package_dir}/${f} COPYONLY)
endforeach()

# The site-packages directory relative to the install prefix, from the interpreter's own
# "posix_prefix" scheme: lib/python3.X/site-packages (with the prefix ~/.local that is the
# user site directory, on sys.path without PYTHONPATH). Debian's own scheme would say
# lib/python3/dist-packages; set ANIMCURVE_PYTHON_INSTALL_DIR to choose.
execute_process(
  COMMAND ${Python3_EXECUTABLE} -c
    "import os, sysconfig; print(os.path.relpath(sysconfig.get_path('platlib', 'posix_prefix', {'base': '/P', 'platbase': '/P'}), '/P'))"
  OUTPUT_VARIABLE site_dir OUTPUT_STRIP_TRAILING_WHITESPACE RESULT_VARIABLE site_status)
if(NOT site_status EQUAL 0 OR site_dir STREQUAL "")
  set(site_dir lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/site-packages)
endif()
set(ANIMCURVE_PYTHON_INSTALL_DIR ${site_dir} CACHE STRING
  "Where `cmake --install` puts the animcurve Python package, relative to the prefix")
install(TARGETS animcurve_python LIBRARY DESTINATION ${ANIMCURVE_PYTHON_INSTALL_DIR}/animcurve)
foreach(f ${package_files})
  install(FILES animcurve/${f} DESTINATION ${ANIMCURVE_PYTHON_INSTALL_DIR}/animcurve)
endforeach()
message(STATUS "python: module for ${Python3_EXECUTABLE} (${Python3_VERSION}), installed into "
               "<prefix>/${ANIMCURVE_PYTHON_INSTALL_DIR}")

# The pytest suites, one ctest test per file, importing the package from the build tree. They
# need the module and the command built (cmake --build).
if(ANIMCURVE_BUILD_TESTS)
  file(GLOB python_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_*.py)
  foreach(test_file ${python_tests})
    get_filename_component(test_name ${test_file} NAME_WE)
    add_test(NAME python.${test_name}
      COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${test_file}
      WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
    set_tests_properties(python.${test_name} PROPERTIES
      LABELS python
      ENVIRONMENT "PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR};PYTHONDONTWRITEBYTECODE=1;ANIMCURVE_CLI=$<TARGET_FILE:animcurve_cli>;ANIMCURVE_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
  endforeach()
endif()
