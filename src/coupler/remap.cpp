#include "coupler/remap.hpp"

#include <cmath>

#include "common/error.hpp"

namespace rd::coupler {

Remapped remap_solutions(const std::vector<PoreContent>& old_content, const std::vector<double>& old_free_water_kg,
                         const std::vector<std::int32_t>& nearest_old, const std::vector<std::int32_t>& nearest_new,
                         const std::vector<double>& new_water_kg) {
  const std::size_t no = old_content.size(), nn = new_water_kg.size();
  if (old_free_water_kg.size() != no || nearest_new.size() != no || nearest_old.size() != nn || no == 0 || nn == 0)
    throw ModelError("remap_solutions: inconsistent sizes");
  const Eigen::Index nb = old_content[0].totals.size();
  // Each old pore's receivers' water: the new pores that picked it, else its own nearest new pore.
  std::vector<double> share(no, 0.0);
  std::vector<char> picked(no, 0);
  for (std::size_t j = 0; j < nn; ++j) {
    const auto i = static_cast<std::size_t>(nearest_old[j]);
    share[i] += new_water_kg[j];
    picked[i] = 1;
  }
  Remapped r;
  r.content.resize(nn);
  for (auto& c : r.content) c.totals.setZero(nb);
  r.received_water_kg.assign(nn, 0.0);
  // A whole pore is handed over with phi = w / w = 1 exactly, and 1 x a is a: an unchanged network
  // maps bit for bit.
  auto give = [&](std::size_t i, std::size_t j, double phi) {
    PoreContent& c = r.content[j];
    const PoreContent& s = old_content[i];
    c.totals += phi * s.totals;
    c.water_moles += phi * s.water_moles;
    c.charge += phi * s.charge;
    r.received_water_kg[j] += phi * old_free_water_kg[i];
  };
  for (std::size_t j = 0; j < nn; ++j) {
    const auto i = static_cast<std::size_t>(nearest_old[j]);
    give(i, j, new_water_kg[j] / share[i]);
  }
  for (std::size_t i = 0; i < no; ++i)
    if (!picked[i]) give(i, static_cast<std::size_t>(nearest_new[i]), 1.0);
  // Scale each new pore to its own water; book the exchange.
  Eigen::VectorXd before = Eigen::VectorXd::Zero(nb), after = Eigen::VectorXd::Zero(nb);
  for (const auto& s : old_content) before += s.totals;
  for (std::size_t j = 0; j < nn; ++j) {
    PoreContent& c = r.content[j];
    const double F = r.received_water_kg[j], w = new_water_kg[j];
    const double f = w / F;
    c.totals = f * c.totals;
    c.water_moles *= f;
    c.charge *= f;
    after += c.totals;
    r.water_change_kg += w - F;
    r.gross_exchange_kg += std::fabs(w - F);
  }
  r.solute_change_mol = after - before;
  return r;
}

}  // namespace rd::coupler
