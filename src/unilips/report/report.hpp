#pragma once
// The visual report of a finished run (`unilips demo`, `unilips run`): pictures a person would
// rather look at than read, and an index page linking them. Reads the run folder (DESIGN.md's
// layout) and its input log, writes into report_dir:
//   birds_eye.png   map/refined.ply coloured by class, the ego trajectory (poses/refined.txt,
//                   else poses/odometry.txt), each track's trail and last box
//                   (boxes/boxes.json); needs map/refined.ply
//   scan_labels.png the shown frame's scan (input log) coloured by labels/<frame>.label next to
//                   the log's ground truth (the prediction alone when the log has none); needs
//                   the input log and labels/<frame>.label
//   depth.png       dense/depth_<camera>/<frame>.png above the raw scan projected into the
//                   camera, over the camera image; needs either of the two
//   class_iou.png   per-class IoU from metrics.json: semantics.iou_final.<class> with ticks at
//                   semantics.iou_lifted.<class> (the lifted values alone when the final ones are
//                   absent); needs one of these key families
//   index.html      title, the headline figures of metrics.json, each written picture with a
//                   caption, and a line per picture left out saying why
// A picture whose inputs are missing is left out (listed in ReportResult::skipped and on the
// page), so runs with stages disabled still get a report; a present but unreadable input throws
// io::InputError naming the file. The folder is built as report_dir.partial and renamed over
// report_dir when complete.
#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "unilips/report/bar_chart.hpp"
#include "unilips/report/birds_eye.hpp"
#include "unilips/report/depth_view.hpp"
#include "unilips/report/scan_view.hpp"

namespace unilips::report {

struct ReportSettings {
  // Frame index (in the input log) of the scan and depth pictures; unset: the middle frame.
  std::optional<std::size_t> frame;
  std::string camera = "image_02";  // whose depth maps are shown
  std::string title = "unilips report";
  BirdsEyeSettings birds_eye;
  ScanViewSettings scan;
  DepthViewSettings depth;
  BarChartSettings bars;
};

struct ReportResult {
  std::filesystem::path index;        // report_dir / "index.html"
  std::vector<std::string> pictures;  // file names in report_dir, in page order
  std::vector<std::string> skipped;   // "<picture>: <why>" per picture left out
  std::string frame;                  // name of the frame shown; empty when none
  double seconds = 0;                 // wall time of writeReport
};

// input_dir: the log the run read; empty = the `input:` path of run_dir/run.yaml (pictures
// needing the log are skipped when that is absent or unreadable). Throws io::InputError when
// run_dir is not a folder, an explicit input_dir cannot be opened, or an input file is present
// but malformed; std::out_of_range when settings.frame is past the log's end.
ReportResult writeReport(const std::filesystem::path& run_dir,
                         const std::filesystem::path& input_dir,
                         const std::filesystem::path& report_dir,
                         const ReportSettings& settings = {});

}  // namespace unilips::report
