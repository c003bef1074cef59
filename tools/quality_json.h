// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// Quality report -> the contract's JSON keys, a one-screen summary, and an SVG histogram.
/// Shared by tessera-quality and tessera-mesh.

#include <string>

#include <nlohmann/json.hpp>

#include "tessera/optimize/quality.h"

namespace tessera::tools {

/// The quality keys of the tool contract: cells, min_dihedral_deg, max_dihedral_deg,
/// cells_below_5deg/10deg/15deg, min_radius_ratio, max_radius_edge_ratio, volume, labels (per
/// label: cells, volume), min_facet_angle_deg, inverted_cells, dihedral_histogram (180 bins).
nlohmann::json quality_json(const optimize::QualityReport& q);

/// Prints a short human summary on stdout.
void print_quality(const optimize::QualityReport& q, std::size_t vertices);

/// Writes an SVG bar chart of the 1-degree dihedral-angle histogram (log-free, linear counts),
/// with the 5/10/15 degree and 165 degree marks, titled with `title`.
void write_histogram_svg(const std::string& path, const optimize::QualityReport& q, const std::string& title);

}  // namespace tessera::tools
