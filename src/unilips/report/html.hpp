#pragma once
// The report's index page: a plain self-contained HTML file (inline CSS, no scripts) linking
// the pictures beside it by relative file name.
#include <map>
#include <string>
#include <vector>

namespace unilips::report {

struct Figure {
  std::string file;  // file name beside index.html
  std::string title;
  std::string caption;  // plain text
};

struct MetricRow {
  std::string section;  // "3D semantics", "moving objects", ...
  std::string name;     // "semantics mIoU (final)"
  std::string key;      // "semantics.miou_final"
  std::string value;    // formatted with its unit
};

// The headline figures present in metrics (finite values only), in a fixed reading order.
std::vector<MetricRow> headlineMetrics(const std::map<std::string, double>& metrics);

// Text is HTML-escaped.
std::string indexHtml(const std::string& title, const std::string& subtitle,
                      const std::vector<MetricRow>& metrics, const std::vector<Figure>& figures,
                      const std::vector<std::string>& skipped);

std::string escapeHtml(const std::string& text);

}  // namespace unilips::report
