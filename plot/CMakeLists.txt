# animcurve_plot: pictures of channels: the SVG plot and the interactive HTML view.
# Not part of the runtime: a program that only samples curves does not link it.
animcurve_library(animcurve_plot DEPS animcurve_channels)
