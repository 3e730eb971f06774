# animcurve_channels: θ(t) channels (authoring side, double) and the offline half of the Sampler
# (src/sampler/: compiling channels into pieces, the accuracy bound). The Sampler itself — its data,
# hot loops and sampling — is animcurve_runtime (runtime/), whose detail headers the compiler fills.
animcurve_library(animcurve_channels DEPS animcurve_engine animcurve_runtime)
target_sources(animcurve_channels PRIVATE
  src/sampler/accuracy.cpp
  src/sampler/compile.cpp)
target_include_directories(animcurve_channels PRIVATE ${PROJECT_SOURCE_DIR}/runtime/src)
