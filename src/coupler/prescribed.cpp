#include "coupler/prescribed.hpp"

#include <algorithm>
#include <cmath>

#include "common/archive.hpp"
#include "common/error.hpp"
#include "coupler/cement.hpp"
#include "dem/parallel_bond.hpp"

namespace rd::coupler {

PrescribedChemistry::PrescribedChemistry(const PrescribedSpec& spec, const std::array<double, dem::kMaxMinerals>& molar_volume,
                                         const dem::DemEngine& engine)
    : spec_(spec), vm_(molar_volume) {
  if (spec.bond_area_rate > 0.0 && spec.bond_radius_rate > 0.0)
    throw InputError("prescribed dissolution: give bond_area_rate or bond_radius_rate, not both");
  const auto ext = engine.extent(spec.zone.axis);
  const double lo = ext.first + spec.zone.from * (ext.second - ext.first);
  const double hi = ext.first + spec.zone.to * (ext.second - ext.first);
  auto inside = [&](double c) { return c >= lo && c <= hi; };
  const auto& P = engine.particles();
  const auto& B = engine.bonds();
  const int ax = spec.zone.axis;
  for (std::size_t i = 0; i < P.size(); ++i) {
    if (static_cast<int>(P.mineral[i]) == spec.grain_mineral) r0_[P.id[i]] = P.radius[static_cast<Eigen::Index>(i)];
    if (inside(P.x(ax, static_cast<Eigen::Index>(i)))) grains_in_zone_.insert(P.id[i]);
  }
  for (std::size_t b = 0; b < B.size(); ++b)
    if (inside(0.5 * (P.x(ax, B.i[b]) + P.x(ax, B.j[b])))) bonds_in_zone_.insert(B.id[b]);
  // In slot order (one summation order on every thread count and after a resume: it is saved).
  double sum = 0.0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < P.size(); ++i)
    if (static_cast<int>(P.mineral[i]) == spec.grain_mineral && grains_in_zone_.count(P.id[i])) {
      sum += P.radius[static_cast<Eigen::Index>(i)];
      ++n;
    }
  r_ref_ = n > 0 ? sum / static_cast<double>(n) : 0.0;
}

namespace {
template <class T> std::vector<T> sorted(const std::unordered_set<T>& s) {
  std::vector<T> v(s.begin(), s.end());
  std::sort(v.begin(), v.end());
  return v;
}
}  // namespace

std::vector<char> PrescribedChemistry::save() const {
  const std::vector<std::int64_t> bonds = sorted(bonds_in_zone_), grains = sorted(grains_in_zone_);
  return archive_bytes("RDPRESCRIBED2", [&](ArchiveWriter& w) {
    w.io("bonds_in_zone", bonds);
    w.io("grains_in_zone", grains);
    io_id_map(w, "r0", r0_);
    w.io("r_ref", r_ref_);
    w.io("first", first_);
  });
}

void PrescribedChemistry::load(const std::vector<char>& bytes) {
  std::vector<std::int64_t> bonds, grains;
  std::unordered_map<std::int64_t, double> r0;
  bool first = true;
  double r_ref = 0.0;
  read_archive(bytes, "RDPRESCRIBED2", "reactdem prescribed-chemistry checkpoint of format 2",
               "start the run again with --overwrite", [&](ArchiveReader& r) {
                 r.io("bonds_in_zone", bonds);
                 r.io("grains_in_zone", grains);
                 io_id_map(r, "r0", r0);
                 r.io("r_ref", r_ref);
                 r.io("first", first);
               });
  r_ref_ = r_ref;
  bonds_in_zone_ = {bonds.begin(), bonds.end()};
  grains_in_zone_ = {grains.begin(), grains.end()};
  r0_ = std::move(r0);
  first_ = first;
}

bool PrescribedChemistry::exhausted(const dem::DemEngine& engine, const std::vector<dem::MineralId>& cements) const {
  const auto& B = engine.bonds();
  for (std::size_t b = 0; b < B.size(); ++b)
    if (spec_.cement_dissolves[static_cast<std::size_t>(B.cement[b])] && counts_for_exhaustion(cements, B.cement[b]) &&
        bonds_in_zone_.count(B.id[b]))
      return false;
  return true;
}

Dissolution PrescribedChemistry::dissolve(const dem::DemEngine& engine, double dt) {
  const auto& P = engine.particles();
  const auto& B = engine.bonds();
  Dissolution d;
  d.bond_mol.assign(B.size(), 0.0);
  if (spec_.stress_corrosion.rate > 0.0) d.bond_kept_fraction.assign(B.size(), 0.0);
  d.grain_mol.assign(P.size(), 0.0);
  const double removal = engine.params().bond.removal_fraction;
  const StressCorrosion& sc = spec_.stress_corrosion;
  const bool bonds = spec_.bond_area_rate > 0.0 || spec_.bond_radius_rate > 0.0 || sc.rate > 0.0;
  for (std::size_t b = 0; bonds && b < B.size(); ++b) {
    const auto m = static_cast<std::size_t>(B.cement[b]);
    if (!spec_.cement_dissolves[m]) continue;
    if (!bonds_in_zone_.count(B.id[b])) continue;
    const auto i = static_cast<Eigen::Index>(B.i[b]), j = static_cast<Eigen::Index>(B.j[b]);
    const double rb = B.radius[static_cast<Eigen::Index>(b)], rb0 = B.radius0[static_cast<Eigen::Index>(b)];
    double rb_new;
    if (spec_.bond_area_rate > 0.0) rb_new = std::sqrt(std::fmax(rb * rb - spec_.bond_area_rate * rb0 * rb0 * dt, 0.0));
    else rb_new = std::fmax(rb - spec_.bond_radius_rate * rb0 * dt, 0.0);
    if (sc.rate > 0.0 && rb > 0.0) {
      // Potyondy 2007 eq. 2, with beta1 = rate R0 exp(-beta2): the stress at the step's start.
      const double ratio = dem::ParallelBondLaw::peak_stresses(B, static_cast<Eigen::Index>(b)).first /
                           B.sigma_c[static_cast<Eigen::Index>(b)];
      if (ratio >= sc.activation) {
        const double uniform = rb_new;
        rb_new = std::fmax(rb_new - sc.rate * rb0 * std::exp(sc.sensitivity * (ratio - 1.0)) * dt, 0.0);
        if (rb > rb_new) d.bond_kept_fraction[b] = (uniform - rb_new) / (rb - rb_new);  // the corroded part keeps its load
      }
    }
    if (rb_new < removal * rb0) rb_new = 0.0;  // the bond leaves: all its cement dissolves
    const double ri = P.radius[i], rj = P.radius[j], dist = (P.x.col(j) - P.x.col(i)).norm();
    d.bond_mol[b] = (cement_volume(ri, rj, dist, rb) - cement_volume(ri, rj, dist, rb_new)) / vm_[m];
  }
  for (std::size_t i = 0; spec_.grain_mineral >= 0 && i < P.size(); ++i) {
    if (static_cast<int>(P.mineral[i]) != spec_.grain_mineral) continue;
    const auto ii = static_cast<Eigen::Index>(i);
    if (!grains_in_zone_.count(P.id[i])) continue;
    const double r = P.radius[ii];
    double r_new = r;
    if (spec_.remove_grains) r_new = first_ ? 0.0 : r;
    else if (spec_.grain_radius_rate > 0.0) {
      const double r0 = r0_.at(P.id[i]);
      const double rate = spec_.grain_size_exponent == 0.0 ? spec_.grain_radius_rate
                                                          : spec_.grain_radius_rate * std::pow(r_ref_ / r0, spec_.grain_size_exponent);
      r_new = std::fmax(r - rate * r0 * dt, 0.0);
    }
    d.grain_mol[i] = (sphere_volume(r) - sphere_volume(r_new)) / vm_[static_cast<std::size_t>(P.mineral[i])];
  }
  return d;
}

}  // namespace rd::coupler
