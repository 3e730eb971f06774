# samples/runtime_only: a game's view of animcurve — it loads a baked Sampler (animcurve bake) and
# samples it, linking the runtime component alone (no JSON, glTF or TBB). Builds inside the main
# build, from samples/, and standalone against an installed package:
#   cmake -S samples/runtime_only -B build-runtime-only -DCMAKE_PREFIX_PATH=/path/to/prefix
cmake_minimum_required(VERSION 3.25)
if(NOT TARGET animcurve::runtime)
  project(animcurve_runtime_only LANGUAGES CXX)
  set(CMAKE_CXX_STANDARD 20)
  set(CMAKE_CXX_STANDARD_REQUIRED ON)
  find_package(animcurve CONFIG REQUIRED COMPONENTS runtime)
endif()

add_executable(sample_runtime_only runtime_only.cpp)
target_link_libraries(sample_runtime_only PRIVATE animcurve::runtime)
