# dlc_plot: figures (lines against x on linear or log axes, one or more panels) drawn in-process
# as SVG, or rasterized to PNG by rsvg-convert.
dlc_add_library(dlc_plot LAYER plot
  SOURCES axis_ticks.cc column_extremes.cc figure_file.cc svg_figure.cc
  DEPS dlc_common)
