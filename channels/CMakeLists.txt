# animcurve_channels: θ(t) channels (authoring side, double) and the runtime Sampler
# (src/sampler/: compiling, the hot loops, sampling). No TBB: Sampler::sample_parallel is
# animcurve_parallel's, below.
animcurve_library(animcurve_channels DEPS animcurve_engine)
target_sources(animcurve_channels PRIVATE
  src/sampler/accuracy.cpp
  src/sampler/compile.cpp
  src/sampler/kernels.cpp
  src/sampler/runtime.cpp)

# animcurve_parallel (animcurve::parallel): Sampler::sample_parallel, the channels of a frame
# split across threads with TBB; the installed package's optional component "parallel".
add_library(animcurve_parallel src/sampler/parallel.cpp)
add_library(animcurve::parallel ALIAS animcurve_parallel)
target_link_libraries(animcurve_parallel PUBLIC animcurve_channels TBB::tbb
                      PRIVATE $<BUILD_INTERFACE:animcurve_warnings>)
target_compile_features(animcurve_parallel PUBLIC cxx_std_20)
# Installed as animcurve::parallel too (the export's namespace plus this name).
set_target_properties(animcurve_parallel PROPERTIES EXPORT_NAME parallel)
