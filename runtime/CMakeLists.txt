# animcurve_runtime (animcurve::runtime): the Sampler a game links — sampling, its cursor, the hot
# loops, the baked-blob reader and writer — on the C++ standard library alone; the installed
# package's component "runtime". The compiler that builds a Sampler from channels is offline
# (animcurve_channels, which links this library).
add_library(animcurve_runtime
  src/blob.cpp
  src/kernels.cpp
  src/runtime.cpp
  src/seek.cpp)
add_library(animcurve::runtime ALIAS animcurve_runtime)
target_include_directories(animcurve_runtime PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(animcurve_runtime PRIVATE $<BUILD_INTERFACE:animcurve_warnings>)
target_compile_features(animcurve_runtime PUBLIC cxx_std_20)
set_target_properties(animcurve_runtime PROPERTIES EXPORT_NAME runtime)

# animcurve_parallel (animcurve::parallel): sample_parallel, the channels of a frame split across
# threads with TBB; the installed package's optional component "parallel".
add_library(animcurve_parallel src/parallel.cpp)
add_library(animcurve::parallel ALIAS animcurve_parallel)
target_link_libraries(animcurve_parallel PUBLIC animcurve_runtime TBB::tbb
                      PRIVATE $<BUILD_INTERFACE:animcurve_warnings>)
target_compile_features(animcurve_parallel PUBLIC cxx_std_20)
# Installed as animcurve::parallel too (the export's namespace plus this name).
set_target_properties(animcurve_parallel PROPERTIES EXPORT_NAME parallel)
