# libFuzzer targets (clang only; configure with -DANIMCURVE_FUZZ=ON, see scripts/fuzz).
#
# The fuzzers need the library code itself instrumented for coverage and checked by ASan and
# UBSan, but the project's own libraries must stay as configured (the suite may be built in the
# same tree). So the sources of engine/, channels/ and io/ are compiled a second time here into
# one static library with the fuzzing flags (runtime/ too, the Sampler's data and sampling, with
# sample_parallel's file: TBB is linked below); nothing outside this folder changes.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "ANIMCURVE_FUZZ needs clang (libFuzzer): configure with "
                      "-DCMAKE_CXX_COMPILER=clang++")
endif()

set(animcurve_fuzz_sanitizers -fsanitize=address,undefined -fno-sanitize-recover=all
                              -fno-omit-frame-pointer)

set(runtime_sources)
foreach(folder runtime engine channels io)
  file(GLOB folder_sources CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/${folder}/src/*.cpp)
  list(APPEND runtime_sources ${folder_sources})
endforeach()
# The offline half of the Sampler (compiling channels into pieces).
file(GLOB sampler_sources CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/channels/src/sampler/*.cpp)
list(APPEND runtime_sources ${sampler_sources})

add_library(animcurve_fuzz_runtime STATIC ${runtime_sources})
target_include_directories(animcurve_fuzz_runtime PUBLIC
  ${PROJECT_SOURCE_DIR}/runtime/include
  ${PROJECT_SOURCE_DIR}/engine/include
  ${PROJECT_SOURCE_DIR}/channels/include
  ${PROJECT_SOURCE_DIR}/io/include)
# io/ reads glTF with tinygltf: here its implementation (Debian's header) is compiled into the
# library with the same flags instead of linking Debian's shared library, so that the glTF
# target's coverage and sanitizers reach the parser too. Without the image codecs (io/ never
# decodes images), for every source that includes the header alike.
target_sources(animcurve_fuzz_runtime PRIVATE tinygltf_implementation.cpp)
target_compile_definitions(animcurve_fuzz_runtime PUBLIC TINYGLTF_NO_STB_IMAGE
                           TINYGLTF_NO_STB_IMAGE_WRITE)
# The runtime's and the sampler compiler's detail headers (data.hpp, kernels.hpp, time_map.hpp).
target_include_directories(animcurve_fuzz_runtime PRIVATE ${PROJECT_SOURCE_DIR}/runtime/src)
# io/ reads the formats of other tools through assimp: Debian's library, not instrumented (as
# TBB); what the fuzzers reach of io/ is the code that maps its scenes.
find_package(assimp 5.2 CONFIG REQUIRED)
target_link_libraries(animcurve_fuzz_runtime
  PUBLIC glm::glm nlohmann_json::nlohmann_json TBB::tbb assimp::assimp
  PRIVATE animcurve_warnings)
target_compile_options(animcurve_fuzz_runtime PRIVATE -fsanitize=fuzzer-no-link
                       ${animcurve_fuzz_sanitizers})
# Not the project's code: built without its warnings as errors.
set_source_files_properties(tinygltf_implementation.cpp PROPERTIES COMPILE_OPTIONS -w)
target_link_options(animcurve_fuzz_runtime INTERFACE ${animcurve_fuzz_sanitizers})

function(animcurve_fuzz_target name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE animcurve_fuzz_runtime animcurve_warnings)
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer ${animcurve_fuzz_sanitizers})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  list(APPEND animcurve_fuzz_targets ${name})
  set(animcurve_fuzz_targets ${animcurve_fuzz_targets} PARENT_SCOPE)
endfunction()

# The command (cli/, less main.cpp) and the plot library it draws with, compiled the same way
# for fuzz_cli. The HTML view's page is embedded here as plot/ embeds it.
file(GLOB command_sources CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/cli/src/*.cpp
     ${PROJECT_SOURCE_DIR}/plot/src/*.cpp)
list(REMOVE_ITEM command_sources ${PROJECT_SOURCE_DIR}/cli/src/main.cpp)
set(view_dir ${PROJECT_SOURCE_DIR}/plot/src/view)
if(EXISTS ${view_dir}/embed.cmake)
  set(view_page_files ${view_dir}/page.html ${view_dir}/page.css ${view_dir}/page.js
      ${view_dir}/edit.js)
  string(REPLACE ";" "|" view_page_list "${view_page_files}")
  add_custom_command(
    OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/view_page.cpp
    COMMAND ${CMAKE_COMMAND} -DOUTPUT=${CMAKE_CURRENT_BINARY_DIR}/view_page.cpp
            "-DFILES=${view_page_list}" -P ${view_dir}/embed.cmake
    DEPENDS ${view_page_files} ${view_dir}/embed.cmake VERBATIM)
  list(APPEND command_sources ${CMAKE_CURRENT_BINARY_DIR}/view_page.cpp)
endif()
add_library(animcurve_fuzz_command STATIC ${command_sources})
target_include_directories(animcurve_fuzz_command PUBLIC ${PROJECT_SOURCE_DIR}/cli/src
                           ${PROJECT_SOURCE_DIR}/plot/include)
# The editor's server (cli/src/edit_*.cpp) as cli/CMakeLists.txt finds it.
find_package(PkgConfig REQUIRED)
pkg_check_modules(cpp_httplib REQUIRED IMPORTED_TARGET cpp-httplib)
target_link_libraries(animcurve_fuzz_command PUBLIC animcurve_fuzz_runtime CLI11::CLI11
                      PRIVATE animcurve_warnings PkgConfig::cpp_httplib nlohmann_json::nlohmann_json)
target_compile_definitions(animcurve_fuzz_command PRIVATE ANIMCURVE_VERSION="${PROJECT_VERSION}")
target_compile_options(animcurve_fuzz_command PRIVATE -fsanitize=fuzzer-no-link
                       ${animcurve_fuzz_sanitizers})

set(animcurve_fuzz_targets)
animcurve_fuzz_target(fuzz_load)
animcurve_fuzz_target(fuzz_evaluate)
animcurve_fuzz_target(fuzz_channel)
animcurve_fuzz_target(fuzz_cli)
animcurve_fuzz_target(fuzz_gltf)
animcurve_fuzz_target(fuzz_blob)
animcurve_fuzz_target(fuzz_anim)
# The .anim reader's internal entry point (io/src/maya_anim.hpp), fuzzed without a file.
target_include_directories(fuzz_anim PRIVATE ${PROJECT_SOURCE_DIR}/io/src)
target_link_libraries(fuzz_cli PRIVATE animcurve_fuzz_command)

# `cmake --build build-fuzz --target fuzz` builds every fuzz target and nothing else.
add_custom_target(fuzz DEPENDS ${animcurve_fuzz_targets})
