// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// Per-label sizing ("tissue-dependent resolution", Pons, Ségonne, Boissonnat, Rineau, Yvinec &
/// Keriven, "High-quality consistent meshing of multi-label datasets", IPMI 2007; CGAL Mesh_3's
/// cell_size given as a function of the subdomain index): a sizing field whose value at p is
/// the size given for the oracle's label at p. Plug it into refine::CellCriteria::size_field
/// (the type is the same std::function); the refiner evaluates it at cell circumcenters, the
/// point whose label is the cell's label, so a cell of label L is refined to the size of L.

#include <functional>
#include <map>

#include "tessera/oracles/oracle.h"

namespace tessera::oracles {

/// Label -> size (labels >= 1, sizes > 0 and finite).
using LabelSizes = std::map<int, double>;

/// Checks a label -> size map: every label >= 1 (label 0 is the outside, where nothing is
/// meshed) and every size finite and > 0. Throws InvalidInput naming the offending entry.
void validate_label_sizes(const LabelSizes& sizes);

/// The sizing field p -> sizes[oracle.label(p)], or `default_size` for a label not in `sizes`
/// (and for label 0). default_size >= 0 (0 = unbounded, the criteria's convention).
/// Each evaluation costs one oracle.label() query and a table lookup; no allocation.
/// The field keeps a reference to `oracle`, which must outlive it.
/// Throws InvalidInput as validate_label_sizes(), or for a negative or non-finite default.
std::function<double(const Point3&)> label_sizing_field(const Oracle& oracle,
                                                        const LabelSizes& sizes,
                                                        double default_size);

}  // namespace tessera::oracles
