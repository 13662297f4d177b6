# report module: the pictures and index page of a finished run (bird's-eye map, scan labels vs
# ground truth, dense vs raw depth, per-class IoU). Namespace unilips::report.
unilips_module(report
  SOURCES draw.cpp birds_eye.cpp scan_view.cpp depth_view.cpp bar_chart.cpp html.cpp report.cpp
  DEPS unilips::io unilips::core opencv::core
  PRIVATE_DEPS unilips::densify opencv::imgproc nlohmann_json::nlohmann_json)
