#include "pore/conductance.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "common/error.hpp"

namespace rd::pore {

std::vector<std::string> conductance_models() { return {"chareyre2012", "series_conduit"}; }

ConductanceModel conductance_model(const std::string& name) {
  if (name == "chareyre2012") return ConductanceModel::kChareyre2012;
  if (name == "series_conduit") return ConductanceModel::kSeriesConduit;
  throw InputError(fmt::format("unknown conductance model '{}' (known: {})", name, fmt::join(conductance_models(), ", ")));
}

double conductance(ConductanceModel model, const ThroatGeometry& g, double mu) {
  if (g.area <= 0 || g.length <= 0) return 0.0;
  const double pi = std::numbers::pi;
  switch (model) {
    case ConductanceModel::kChareyre2012: {
      const double rh = g.hydraulic_radius;
      return 0.5 * g.area * rh * rh / (mu * g.length);
    }
    case ConductanceModel::kSeriesConduit: {
      auto tube = [&](double r, double l) { return l > 0 && r > 0 ? 8 * mu * l / (pi * std::pow(r, 4)) : 0.0; };
      const double rt = std::sqrt(g.area / pi);
      const double ra = std::max(std::cbrt(3 * g.pore_volume_a / (4 * pi)), rt);
      const double rb = std::max(std::cbrt(3 * g.pore_volume_b / (4 * pi)), rt);
      const double la = std::min(std::abs(g.half_a), g.length), lb = std::min(std::abs(g.half_b), g.length);
      const double lt = std::max(g.length - la - lb, 0.01 * g.length);
      const double res = tube(ra, la) + tube(rb, lb) + tube(rt, lt);
      return res > 0 ? 1.0 / res : 0.0;
    }
  }
  return 0.0;
}

}  // namespace rd::pore
