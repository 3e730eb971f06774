# animcurve_engine: the curve mathematics of the lecture, double precision, GLM types.
animcurve_library(animcurve_engine DEPS glm::glm)
