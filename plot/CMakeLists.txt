# dlc_plot: figures (lines against x on linear or log axes, one or more panels) drawn in-process
# as SVG, or rasterized to PNG by rsvg-convert. A model room: no LCM, no run record.
dlc_add_library(dlc_plot SOURCES axis_ticks.cc column_extremes.cc svg_figure.cc figure_file.cc
                DEPS dlc_core)
