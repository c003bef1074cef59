// SPDX-License-Identifier: MIT
#include "tessera/optimize/optimizer.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>
#include <sstream>

#include "tessera/common/error.h"

namespace tessera::optimize {

std::vector<Optimizer> parse_optimizers(const std::string& list) {
  std::vector<Optimizer> out;
  std::stringstream ss(list);
  std::string item;
  while (std::getline(ss, item, ',')) {
    Optimizer o;
    if (item == "odt") o = Optimizer::odt;
    else if (item == "lloyd") o = Optimizer::lloyd;
    else if (item == "perturb") o = Optimizer::perturb;
    else if (item == "exude") o = Optimizer::exude;
    else
      throw InvalidInput("--optimize: unknown optimizer '" + item +
                         "' (expected odt, lloyd, perturb, exude)");
    if (std::find(out.begin(), out.end(), o) != out.end())
      throw InvalidInput("--optimize: '" + item + "' given twice");
    out.push_back(o);
  }
  if (out.empty()) throw InvalidInput("--optimize: empty list");
  std::sort(out.begin(), out.end());
  return out;
}

bool needs_regular(const std::vector<Optimizer>& list) {
  return std::find(list.begin(), list.end(), Optimizer::exude) != list.end();
}

OptimizeReport optimize_mesh(refine::MeshComplex& complex, const OptimizeOptions& options) {
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  auto elapsed = [&] { return std::chrono::duration<double>(Clock::now() - t0).count(); };
  std::vector<Optimizer> seq = options.sequence;
  std::sort(seq.begin(), seq.end());
  if (needs_regular(seq) && !complex.triangulation().is_regular())
    throw InvalidInput("optimize: exude needs a regular mesh complex");
  if (!(std::isfinite(options.max_seconds) && options.max_seconds >= 0))
    throw InvalidInput("optimize: time limit = " + std::to_string(options.max_seconds) +
                       ": must be finite and >= 0 seconds (0 = no limit)");
  Relocator r(complex);
  r.min_facet_angle_deg = options.facet_angle_deg;
  r.allow_surface_flips = options.allow_surface_flips;
  OptimizeReport rep;
  rep.min_dihedral_before = r.global_min_dihedral();
  rep.min_dihedral_after = rep.min_dihedral_before;
  // Each pass gets what is left of the total time limit (and its own limit, if smaller).
  auto limit = [&](double own) {
    if (options.max_seconds <= 0) return own;
    const double left = std::max(1e-3, options.max_seconds - elapsed());
    return own > 0 ? std::min(own, left) : left;
  };
  for (Optimizer o : seq) {
    if (options.max_seconds > 0 && elapsed() >= options.max_seconds) break;
    switch (o) {
      case Optimizer::odt: {
        OdtOptions op = options.odt;
        op.sweep.max_seconds = limit(op.sweep.max_seconds);
        rep.passes.push_back(odt(r, op));
        break;
      }
      case Optimizer::lloyd: {
        LloydOptions op = options.lloyd;
        op.sweep.max_seconds = limit(op.sweep.max_seconds);
        rep.passes.push_back(lloyd(r, op));
        break;
      }
      case Optimizer::perturb: {
        PerturbOptions op = options.perturb;
        op.max_seconds = limit(op.max_seconds);
        rep.passes.push_back(perturb(r, op));
        break;
      }
      case Optimizer::exude: {
        ExudeOptions op = options.exude;
        op.max_seconds = limit(op.max_seconds);
        rep.passes.push_back(exude(r, op));
        break;
      }
    }
    rep.min_dihedral_after = rep.passes.back().min_dihedral_after;
  }
  rep.seconds = elapsed();
  return rep;
}

}  // namespace tessera::optimize
