find_package(GTest CONFIG REQUIRED)
include(GoogleTest)

# One test executable per library folder; every *.cpp below the folder is part of it.
function(animcurve_test_suite folder)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*.cpp)
  if(NOT sources)
    return()
  endif()
  set(target test_${folder})
  add_executable(${target} ${sources})
  target_link_libraries(${target} PRIVATE animcurve::animcurve animcurve::animcurve_plot
                        nlohmann_json::nlohmann_json GTest::gtest GTest::gtest_main
                        animcurve_warnings ${ARGN})
  target_include_directories(${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support)
  target_compile_definitions(${target} PRIVATE
    ANIMCURVE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    ANIMCURVE_CLI="$<TARGET_FILE:animcurve_cli>")
  # Under the sanitizers, leaks inside libassimp are its own (tests/lsan.supp).
  set(environment)
  if(ANIMCURVE_SANITIZE)
    set(environment ENVIRONMENT "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp")
  endif()
  gtest_discover_tests(${target} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${folder} ${environment})
endfunction()

animcurve_test_suite(engine)
# channels: the concurrency tests call Sampler::sample_parallel.
animcurve_test_suite(channels animcurve::parallel)
# …and the sampler's hot loops through its detail headers (runtime/src/kernels.hpp).
target_include_directories(test_channels PRIVATE ${PROJECT_SOURCE_DIR}/channels/src
                           ${PROJECT_SOURCE_DIR}/runtime/src)
# runtime: the baked blob (save, load, refusals) against freshly compiled samplers.
animcurve_test_suite(runtime)
# The runtime component from an installed package, built by a consumer that finds nothing else
# (not under the sanitizers: the installed libraries would need their runtimes).
if(NOT ANIMCURVE_SANITIZE AND NOT ANIMCURVE_TSAN)
  add_test(NAME runtime_only_install
           COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                   -DCLI=$<TARGET_FILE:animcurve_cli>
                   -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/runtime_only_install
                   -DCXX=${CMAKE_CXX_COMPILER} -DGENERATOR=${CMAKE_GENERATOR}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/runtime/runtime_only_install.cmake)
  set_tests_properties(runtime_only_install PROPERTIES LABELS runtime TIMEOUT 600)
endif()
animcurve_test_suite(io)
# …and the assimp reader's mapping on aiScenes built in code (io/src/assimp.hpp).
find_package(assimp 5.2 CONFIG REQUIRED)
target_link_libraries(test_io PRIVATE assimp::assimp)
animcurve_test_suite(plot)
# cli: the editor's server is spoken to over HTTP with cpp-httplib's client.
find_package(PkgConfig REQUIRED)
pkg_check_modules(cpp_httplib REQUIRED IMPORTED_TARGET cpp-httplib)
# …and the editor's server's connection settings through the command's library.
animcurve_test_suite(cli PkgConfig::cpp_httplib animcurve_command)
if(TARGET test_cli)
  add_dependencies(test_cli animcurve_cli)
endif()
# The HTML view in a real browser (label "browser").
add_subdirectory(browser)
# The files `animcurve export` writes, checked by the Khronos glTF-Validator (label "gltf").
add_subdirectory(gltf)
