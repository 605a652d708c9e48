# The reporting library (reporting/): CSV, number formats, Markdown tables, the gnuplot runner and
# all-or-nothing output files. No simulator; the gnuplot cases put a stand-in gnuplot on PATH, and the
# one that runs the real gnuplot passes with a warning where it is not installed.
tb_add_test(test_reporting
  SOURCES test_format.cc test_csv.cc test_markdown.cc test_output_files.cc test_gnuplot.cc
  DEPS tb_reporting
  LABELS reporting)
