# The reporting library: what every report, table and plot of the testbed is written with (CSV, number
# formats, Markdown tables, the one gnuplot runner, all-or-nothing output files). The standard library
# only: no simulator, no OpenCV, so the campaign data library and the tools that only read results link it.
tb_add_library(tb_reporting
  SOURCES format.cc csv.cc markdown.cc gnuplot.cc output_files.cc)
