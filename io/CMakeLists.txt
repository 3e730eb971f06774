# animcurve_io: JSON scenes (load, validate, save).
animcurve_library(animcurve_io DEPS animcurve_channels PRIVATE_DEPS nlohmann_json::nlohmann_json)
