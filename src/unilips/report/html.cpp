#include "unilips/report/html.hpp"

#include <cmath>
#include <cstdio>

namespace unilips::report {
namespace {

struct Headline {
  const char* section;
  const char* key;
  const char* name;
  const char* format;  // printf format of the value with its unit
};

constexpr Headline kHeadlines[] = {
    {"3D semantics", "semantics.miou_final", "mIoU, final labels (camera view)", "%.1f %%"},
    {"3D semantics", "semantics.miou_propagated", "mIoU after propagation", "%.1f %%"},
    {"3D semantics", "semantics.miou_lifted", "mIoU of the lifted 2D labels", "%.1f %%"},
    {"3D semantics", "semantics.classes11_miou_final", "mIoU, 11 classes", "%.1f %%"},
    {"3D semantics", "semantics.cat_miou_final", "mIoU, 6 categories", "%.1f %%"},
    {"3D semantics", "semantics.miou_final_all", "mIoU, final labels (all points)", "%.1f %%"},
    {"moving objects", "mos.iou", "moving-object IoU, final", "%.1f %%"},
    {"moving objects", "mos_init.iou", "moving-object IoU, initial (f_mos)", "%.1f %%"},
    {"static map", "map.sa", "static accuracy (SA)", "%.2f %%"},
    {"static map", "map.da", "dynamic accuracy (DA)", "%.2f %%"},
    {"static map", "map.aa", "associated accuracy (AA)", "%.2f %%"},
    {"static map", "map.sa_parked", "parked vehicles kept", "%.2f %%"},
    {"static map", "map_refined.points", "refined map points", "%.0f"},
    {"3D boxes", "boxes.map", "mAP", "%.1f %%"},
    {"3D boxes", "boxes.nds", "NDS", "%.1f %%"},
    {"3D boxes", "boxes.map_6m", "mAP, 6 m threshold", "%.1f %%"},
    {"3D boxes", "boxes.ate_m", "translation error (mATE)", "%.3f m"},
    {"3D boxes", "boxes.aoe_rad", "orientation error (mAOE)", "%.3f rad"},
    {"3D boxes", "boxes.tracks", "tracks", "%.0f"},
    {"poses", "odometry.t_rel_pct", "odometry relative translation error", "%.3f %%"},
    {"poses", "odometry.ate_m", "odometry ATE", "%.3f m"},
    {"poses", "mapping.t_rel_pct", "refined relative translation error", "%.3f %%"},
    {"poses", "mapping.ate_m", "refined ATE", "%.3f m"},
    {"poses", "odometry.path_length_m", "path length", "%.1f m"},
    {"dense depth", "depth.mae_0_80", "MAE 0-80 m", "%.3f m"},
    {"dense depth", "depth.raw_mae_0_80", "raw scan MAE 0-80 m", "%.3f m"},
    {"dense depth", "depth.coverage_pct_0_80", "pixels with depth 0-80 m", "%.1f %%"},
    {"dense depth", "depth.raw_coverage_pct_0_80", "raw scan pixels with depth 0-80 m", "%.1f %%"},
    {"dense depth", "depth.density_ratio", "density ratio dense / raw", "%.2f x"},
    {"runtime", "runtime.odometry_s", "odometry", "%.2f s"},
    {"runtime", "runtime.mos_init_s", "initial moving objects, after the odometry", "%.2f s"},
    {"runtime", "runtime.mapping_s", "mapping", "%.2f s"},
    {"runtime", "runtime.static_map_s", "static map", "%.2f s"},
    {"runtime", "runtime.lifting_s", "lifting", "%.2f s"},
    {"runtime", "runtime.fusion_s", "accumulation, propagation, IWU", "%.2f s"},
    {"runtime", "runtime.boxes_s", "boxes", "%.2f s"},
    {"runtime", "runtime.densify_s", "densify", "%.2f s"},
};

constexpr const char* kStyle = R"(body{font-family:sans-serif;margin:24px auto;max-width:1560px;
color:#222;background:#fafafa}h1{margin-bottom:4px}.sub{color:#666;margin-top:0}
.metrics{display:flex;flex-wrap:wrap;gap:8px 28px;align-items:flex-start;margin-bottom:28px}
table{border-collapse:collapse}td,th{padding:3px 14px;text-align:left;
border-bottom:1px solid #e4e4e4}th{background:#eee}td.v{text-align:right;
font-variant-numeric:tabular-nums}td.k{color:#999;font-family:monospace;font-size:12px}
figure{margin:0 0 36px}figure img{max-width:100%;border:1px solid #ccc}
figcaption{color:#444;margin-top:6px;max-width:1100px}.skipped{color:#a33})";

}  // namespace

std::string escapeHtml(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::vector<MetricRow> headlineMetrics(const std::map<std::string, double>& metrics) {
  std::vector<MetricRow> rows;
  for (const Headline& h : kHeadlines) {
    const auto it = metrics.find(h.key);
    if (it == metrics.end() || !std::isfinite(it->second)) continue;
    char value[64];
    std::snprintf(value, sizeof value, h.format, it->second);
    rows.push_back({h.section, h.name, h.key, value});
  }
  return rows;
}

std::string indexHtml(const std::string& title, const std::string& subtitle,
                      const std::vector<MetricRow>& metrics, const std::vector<Figure>& figures,
                      const std::vector<std::string>& skipped) {
  std::string h = "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>" +
                  escapeHtml(title) + "</title>\n<style>" + kStyle + "</style>\n</head>\n<body>\n";
  h += "<h1>" + escapeHtml(title) + "</h1>\n<p class=\"sub\">" + escapeHtml(subtitle) + "</p>\n";
  if (!metrics.empty()) {
    // One small table per section, side by side where the page is wide enough.
    h += "<h2>Headline figures</h2>\n<div class=\"metrics\">\n";
    std::string section;
    for (const MetricRow& r : metrics) {
      if (r.section != section) {
        if (!section.empty()) h += "</table>\n";
        section = r.section;
        h += "<table>\n<tr><th colspan=\"3\">" + escapeHtml(section) + "</th></tr>\n";
      }
      h += "<tr><td>" + escapeHtml(r.name) + "</td><td class=\"v\">" + escapeHtml(r.value) +
           "</td><td class=\"k\">" + escapeHtml(r.key) + "</td></tr>\n";
    }
    h += "</table>\n</div>\n";
  } else {
    h += "<p>No headline figures (no metrics.json, or the log has no ground truth).</p>\n";
  }
  for (const Figure& f : figures) {
    h += "<h2>" + escapeHtml(f.title) + "</h2>\n<figure>\n<a href=\"" + escapeHtml(f.file) +
         "\"><img src=\"" + escapeHtml(f.file) + "\" alt=\"" + escapeHtml(f.title) +
         "\"></a>\n<figcaption>" + escapeHtml(f.caption) + "</figcaption>\n</figure>\n";
  }
  if (!skipped.empty()) {
    h += "<h2>Pictures left out</h2>\n<ul class=\"skipped\">\n";
    for (const std::string& s : skipped) h += "<li>" + escapeHtml(s) + "</li>\n";
    h += "</ul>\n";
  }
  h += "</body>\n</html>\n";
  return h;
}

}  // namespace unilips::report
