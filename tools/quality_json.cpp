// SPDX-License-Identifier: MIT
#include "quality_json.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "tessera/common/error.h"

namespace tessera::tools {

nlohmann::json quality_json(const optimize::QualityReport& q) {
  nlohmann::json j;
  j["cells"] = q.cells;
  j["inverted_cells"] = q.inverted_cells;
  j["min_dihedral_deg"] = q.min_dihedral_deg;
  j["max_dihedral_deg"] = q.max_dihedral_deg;
  j["cells_below_5deg"] = q.cells_below_5deg;
  j["cells_below_10deg"] = q.cells_below_10deg;
  j["cells_below_15deg"] = q.cells_below_15deg;
  j["min_radius_ratio"] = q.min_radius_ratio;
  j["max_radius_edge_ratio"] = std::isfinite(q.max_radius_edge_ratio) ? nlohmann::json(q.max_radius_edge_ratio) : nlohmann::json("inf");
  j["volume"] = q.volume;
  j["min_facet_angle_deg"] = q.min_facet_angle_deg;
  nlohmann::json labels = nlohmann::json::object();
  for (const auto& [label, lq] : q.labels)
    labels[std::to_string(label)] = {{"cells", lq.cells}, {"volume", lq.volume}};
  j["labels"] = labels;
  j["dihedral_histogram"] = q.dihedral_histogram;
  return j;
}

void print_quality(const optimize::QualityReport& q, std::size_t vertices) {
  std::printf("%zu vertices, %zu cells (%zu inverted), volume %.6g\n", vertices, q.cells,
              q.inverted_cells, q.volume);
  std::printf("dihedral angles: min %.2f deg, max %.2f deg; cells below 5/10/15 deg: %zu/%zu/%zu\n",
              q.min_dihedral_deg, q.max_dihedral_deg, q.cells_below_5deg, q.cells_below_10deg,
              q.cells_below_15deg);
  std::printf("min radius ratio %.4f, max radius-edge ratio %.4f, min facet angle %.2f deg\n",
              q.min_radius_ratio, q.max_radius_edge_ratio, q.min_facet_angle_deg);
  for (const auto& [label, lq] : q.labels)
    std::printf("  label %d: %zu cells, volume %.6g\n", label, lq.cells, lq.volume);
}

void write_histogram_svg(const std::string& path, const optimize::QualityReport& q, const std::string& title) {
  const double W = 900, H = 360, left = 60, right = 20, top = 40, bottom = 50;
  const double pw = W - left - right, ph = H - top - bottom;
  const std::size_t peak = std::max<std::size_t>(1, *std::max_element(q.dihedral_histogram.begin(), q.dihedral_histogram.end()));
  std::ostringstream s;
  s << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << W << "\" height=\"" << H
    << "\" font-family=\"sans-serif\" font-size=\"12\">\n"
    << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
    << "<text x=\"" << left << "\" y=\"22\" font-size=\"14\">Dihedral angles: " << title << " — "
    << q.cells << " cells, min " << q.min_dihedral_deg << "°, max " << q.max_dihedral_deg << "°</text>\n";
  for (int b = 0; b < 180; ++b) {
    const double h = ph * double(q.dihedral_histogram[b]) / double(peak);
    const bool bad = b < 15 || b >= 165;
    s << "<rect x=\"" << left + pw * b / 180.0 << "\" y=\"" << top + ph - h << "\" width=\""
      << pw / 180.0 * 0.9 << "\" height=\"" << h << "\" fill=\"" << (bad ? "#c0392b" : "#2c7fb8")
      << "\"><title>" << b << "-" << b + 1 << "°: " << q.dihedral_histogram[b] << "</title></rect>\n";
  }
  s << "<line x1=\"" << left << "\" y1=\"" << top + ph << "\" x2=\"" << left + pw << "\" y2=\"" << top + ph
    << "\" stroke=\"black\"/>\n";
  for (int t = 0; t <= 180; t += 15) {
    const double x = left + pw * t / 180.0;
    s << "<line x1=\"" << x << "\" y1=\"" << top + ph << "\" x2=\"" << x << "\" y2=\"" << top + ph + 5
      << "\" stroke=\"black\"/><text x=\"" << x - 8 << "\" y=\"" << top + ph + 20 << "\">" << t << "</text>\n";
  }
  s << "<text x=\"" << left + pw / 2 - 60 << "\" y=\"" << H - 10 << "\">dihedral angle (degrees)</text>\n"
    << "<text x=\"10\" y=\"" << top + 10 << "\">" << peak << "</text>\n"
    << "<text x=\"10\" y=\"" << top + ph << "\">0</text>\n</svg>\n";
  std::ofstream out(path);
  if (!out) throw InvalidInput("--histogram " + path + ": cannot open for writing");
  out << s.str();
  if (!out) throw InvalidInput("--histogram " + path + ": write failed");
}

}  // namespace tessera::tools
