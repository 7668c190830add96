// Shared helpers for the chemistry tests: the shipped database and systems built on it.
#pragma once
#include <string>
#include <vector>

#include "chem/system.hpp"
#include "chem/thermo_db.hpp"

namespace rd::test {

/// data/reactdem_co2brine.dat (the phreeqc.dat subset the project ships).
inline const std::string kBuiltinDatabase = std::string(REACTDEM_SOURCE_DIR_FOR_TESTS) + "/data/reactdem_co2brine.dat";

/// A chemical system on the shipped database with the given element valences (default: the
/// calcite-brine system Na, Cl, C, Ca).
inline chem::ChemicalSystem builtin_system(const std::vector<std::string>& components = {"Na", "Cl", "C", "Ca"}) {
  chem::SystemOptions o;
  o.components = components;
  return chem::build_system(chem::read_phreeqc_database(kBuiltinDatabase), o);
}

}  // namespace rd::test
