# animcurve_io: JSON scenes (load, validate, save) and SVG plots.
animcurve_library(animcurve_io DEPS animcurve_channels nlohmann_json::nlohmann_json)
