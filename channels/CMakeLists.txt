# animcurve_channels: θ(t) channels (authoring side, double) and the runtime Sampler.
animcurve_library(animcurve_channels DEPS animcurve_engine TBB::tbb)
