// SPDX-License-Identifier: MIT
#include "tessera/oracles/label_sizing.h"

#include <cmath>
#include <string>
#include <vector>

#include "tessera/common/error.h"

namespace tessera::oracles {

void validate_label_sizes(const LabelSizes& sizes) {
  for (const auto& [label, size] : sizes) {
    if (label < 1)
      throw InvalidInput("label size " + std::to_string(label) + ":" + std::to_string(size) +
                         ": the label must be >= 1 (label 0 is the outside)");
    if (!(std::isfinite(size) && size > 0))
      throw InvalidInput("label size " + std::to_string(label) + ":" + std::to_string(size) +
                         ": the size must be finite and > 0");
  }
}

std::function<double(const Point3&)> label_sizing_field(const Oracle& oracle,
                                                        const LabelSizes& sizes,
                                                        double default_size) {
  validate_label_sizes(sizes);
  if (!(std::isfinite(default_size) && default_size >= 0))
    throw InvalidInput("label sizing: default size " + std::to_string(default_size) +
                       " must be finite and >= 0");
  // A dense table indexed by label (labels are small: images cap them at 46340); labels past
  // the table get the default.
  const int max_label = sizes.empty() ? 0 : sizes.rbegin()->first;
  std::vector<double> table(std::size_t(max_label) + 1, default_size);
  for (const auto& [label, size] : sizes) table[std::size_t(label)] = size;
  const Oracle* o = &oracle;
  return [o, table = std::move(table), default_size](const Point3& p) {
    const int l = o->label(p);
    return l >= 0 && std::size_t(l) < table.size() ? table[std::size_t(l)] : default_size;
  };
}

}  // namespace tessera::oracles
