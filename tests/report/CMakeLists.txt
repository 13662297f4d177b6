# The report's renderers on synthetic inputs, and writeReport on a short simulated run (the
# pipeline and the simulator are linked here only; the report library does not depend on them).
unilips_test(test_report
  SOURCES test_renderers.cpp test_report.cpp
  DEPS unilips::report unilips::pipeline unilips::sim unilips::io opencv::imgcodecs)
