# samples/: programs that link the animcurve runtime. Builds inside the main build and
# standalone against an installed package:
#   cmake -S samples -B build-samples -DCMAKE_PREFIX_PATH=/path/to/prefix
cmake_minimum_required(VERSION 3.25)
if(NOT TARGET animcurve::animcurve)
  project(animcurve_samples LANGUAGES CXX)
  set(CMAKE_CXX_STANDARD 20)
  set(CMAKE_CXX_STANDARD_REQUIRED ON)
  find_package(animcurve CONFIG REQUIRED)
endif()

foreach(sample playback build_in_code)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${sample}.cpp)
    add_executable(sample_${sample} ${sample}.cpp)
    target_link_libraries(sample_${sample} PRIVATE animcurve::animcurve)
    target_compile_definitions(sample_${sample} PRIVATE
      ANIMCURVE_SAMPLES_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
  endif()
endforeach()
# A game's view: a baked Sampler loaded and sampled with the runtime component alone.
add_subdirectory(runtime_only)
