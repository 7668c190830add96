// reactdem coupler: what a chemistry model gives the coupler each coupled step. The coupler asks
// for the moles dissolved over [t, t + dt] from the DEM's current geometry; a step it rejects (a
// radius would change too much) is asked again with a smaller dt, so a model changes its state
// only in accept() (a model that cannot redo says so, can_redo()). Moles are per bond slot (of that bond's cement mineral) and per particle slot
// (of that grain's mineral), in the engine's slot order at the time of the call.
#pragma once
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "dem/engine.hpp"

namespace rd::coupler {

struct Dissolution {
  std::vector<double> bond_mol;   ///< per bond slot (mol), >= 0
  std::vector<double> grain_mol;  ///< per particle slot (mol), >= 0
  /// Per bond slot, the fraction (0-1) of its radius loss whose load stays on the remaining
  /// section, as in stress corrosion (Potyondy 2007: the parallel-bond force and moment do not
  /// change as the radius shrinks, so the stress rises); the rest takes its share of the load away
  /// with it, as dissolved cement does. Empty: 0 for every bond.
  std::vector<double> bond_kept_fraction;
};

/// Whether a bond of cement `c` counts for ChemistryModel::exhausted: every cement when `cements`
/// is empty, else the listed ones.
inline bool counts_for_exhaustion(const std::vector<dem::MineralId>& cements, dem::MineralId c) {
  return cements.empty() || std::find(cements.begin(), cements.end(), c) != cements.end();
}

/// Outlet readings of the brine (NaN where the model has no flowing brine).
struct Effluent {
  double pH = std::numeric_limits<double>::quiet_NaN();
  double Ca_molal = std::numeric_limits<double>::quiet_NaN();  ///< mol/kgw
  double Fe_molal = std::numeric_limits<double>::quiet_NaN();  ///< mol/kgw
};

class ChemistryModel {
 public:
  virtual ~ChemistryModel() = default;
  /// The model's name for outputs ("prescribed", "computed").
  virtual std::string name() const = 0;
  /// Moles dissolved over the next `dt` (s) from `engine`'s current state; no state change.
  virtual Dissolution dissolve(const dem::DemEngine& engine, double dt) = 0;
  /// The last dissolve() is taken: advance the model's own state by its dt.
  virtual void accept() {}
  /// false: dissolve() advances the model's state itself and cannot be asked again for the same
  /// interval; the coupler then takes every step and shortens the next one instead.
  virtual bool can_redo() const { return true; }
  /// The DEM has applied the new radii and relaxed: follow its geometry (e.g. the pore network).
  virtual void sync(const dem::DemEngine& /*engine*/) {}
  /// The largest step the model's own dynamics allow (s).
  virtual double max_step() const { return std::numeric_limits<double>::infinity(); }
  virtual Effluent effluent() const { return {}; }
  /// No bond of a dissolving cement is left in `engine` where the model acts; with `cements`
  /// (mineral ids) given, only those cements count (`alteration.stop_cements`: the carbonate cement
  /// gone while slower hematite stays).
  virtual bool exhausted(const dem::DemEngine& /*engine*/, const std::vector<dem::MineralId>& /*cements*/) const {
    return false;
  }
  /// Permeability of the current sample (m^2) along the flow axis, NaN when the model has none.
  virtual double permeability() const { return std::numeric_limits<double>::quiet_NaN(); }
  /// Whether save()/load() hold the model's whole state (a resumed run then equals the
  /// uninterrupted one); a model without them makes its run non-resumable, said, not guessed.
  virtual bool checkpointable() const { return false; }
  virtual std::vector<char> save() const { return {}; }
  virtual void load(const std::vector<char>& /*bytes*/) {}
};

}  // namespace rd::coupler
