#include "chem/brine.hpp"
#include "common/constants.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "chem/duan_sun.hpp"
#include "chem/peng_robinson.hpp"
#include "common/error.hpp"
#include "common/text.hpp"

namespace rd::chem {

namespace {

int need_phase(const ChemicalSystem& sys, const std::string& name, const char* why) {
  const int p = sys.phase_index(name);
  if (p < 0)
    throw InputError(fmt::format("phase {} ({}) is not in the chemical system{}: add it to chemistry.phases or its "
                                 "elements to chemistry.components", name, why, did_you_mean(name, sys.phase)));
  return p;
}
}  // namespace

Brine make_brine(const ChemicalSystem& sys, const BrineRecipe& r) {
  if (r.co2_model != "phreeqc" && r.co2_model != "duan_sun")
    throw InputError(fmt::format("CO2 model '{}' is not known (phreeqc, duan_sun)", r.co2_model));
  Brine b;
  SpeciationInput& in = b.input;
  in.temperature = r.temperature;
  in.pressure = r.pressure;
  in.totals = Eigen::VectorXd::Constant(sys.n_basis(), kTraceTotal);
  in.water_moles = r.water_kg / kWaterMolarMass;
  for (const auto& [comp, molal] : r.molalities) {
    int j = sys.basis_index(comp);
    // Redox: a valence ("Fe(3)") adds its element, and the electrons it lacks against the element's
    // basis species (Fe(3) against Fe+2: -1 per mol) to the e- total.
    double electrons = 0.0;
    double v = 0.0;
    if (j <= 0 && sys.electron >= 0 && valence_of(comp, v)) {
      j = sys.basis_index(element_of(comp));
      const double vb = j > 0 ? sys.basis_valence[static_cast<std::size_t>(j)] : std::nan("");
      if (j > 0 && std::isnan(vb))
        throw InputError(fmt::format("brine component '{}': {} has no valence states in this database", comp,
                                     element_of(comp)));
      electrons = -(v - vb);
    }
    if (j <= 0 && molal == 0.0) continue;  // nothing of an element the system does not have
    if (j <= 0) throw InputError(fmt::format("brine component '{}' is not in chemistry.components", comp));
    in.totals[j] += molal * r.water_kg;
    if (electrons != 0.0) in.totals[sys.electron] += electrons * molal * r.water_kg;
  }
  std::vector<PhaseConstraint> cons;
  for (const auto& m : r.equilibrate_with) cons.push_back({need_phase(sys, m, "equilibrate_with"), 0.0});
  int ico2 = -1, ih2o = -1;
  if (r.co2_saturated) {
    ico2 = need_phase(sys, r.co2_gas, "CO2 saturation");
    cons.push_back({ico2, 0.0});
    if (r.water_vapour && r.co2_fugacity_atm <= 0) ih2o = need_phase(sys, r.h2o_gas, "water vapour in the gas");
  }
  SpeciationInput work = in;
  work.constraints = cons;
  work.fixed_ph = r.ph;
  const double P_atm = r.pressure / kAtmosphere;
  double y_h2o = 0.0;
  std::vector<PrComponent> pr;
  std::vector<double> k;
  // Without critical constants in the database (llnl.dat) the gases are ideal (phi = 1), as PHREEQC
  // treats gases without -T_c/-P_c.
  const bool ideal = ico2 >= 0 && (sys.t_c[ico2] <= 0 || sys.p_c_atm[ico2] <= 0 ||
                                   (ih2o >= 0 && (sys.t_c[ih2o] <= 0 || sys.p_c_atm[ih2o] <= 0)));
  b.ideal_gas = ideal;
  if (ico2 >= 0 && r.co2_fugacity_atm <= 0 && !ideal) {
    pr.push_back({sys.t_c[ico2], sys.p_c_atm[ico2], sys.omega[ico2]});
    k = {0.0};
    if (ih2o >= 0) {
      pr.push_back({sys.t_c[ih2o], sys.p_c_atm[ih2o], sys.omega[ih2o]});
      const double k12 = sys.gas_k12_h2o[ico2];
      k = {0.0, k12, k12, 0.0};
    }
  }
  for (int it = 0; it < 50; ++it) {
    if (ico2 >= 0) {
      double lf;
      if (r.co2_fugacity_atm > 0) {
        lf = std::log10(r.co2_fugacity_atm);
      } else {
        if (!ideal) {
          std::vector<double> y{1.0 - y_h2o};
          if (ih2o >= 0) y.push_back(y_h2o);
          const auto lnphi = peng_robinson_ln_phi(pr, y, k, r.temperature, P_atm);
          b.phi_co2 = std::exp(lnphi[0]);
          if (ih2o >= 0) b.phi_h2o = std::exp(lnphi[1]);
        }
        lf = std::log10(b.phi_co2 * (1.0 - y_h2o) * P_atm);
      }
      work.constraints.back().log10_target = lf;
      b.fugacity_co2_atm = std::pow(10.0, lf);
    }
    speciate(sys, work, b.state);
    if (ih2o < 0) break;
    const Eigen::VectorXd si = saturation_indices(sys, b.state);
    const double y_new = std::pow(10.0, si[ih2o]) / (b.phi_h2o * P_atm);
    const bool done = std::abs(y_new - y_h2o) < 1e-12;
    y_h2o = y_new;
    if (done) break;
  }
  if (ico2 >= 0 && r.co2_model == "duan_sun") {
    auto molal = [&](const char* c) {
      for (const auto& [name, v] : r.molalities)
        if (name == c) return v;
      return 0.0;
    };
    // Every ion Duan & Sun (2003) have parameters for (sulfate as S(6) or S in the recipe).
    const DuanSunResult ds = duan_sun_solubility(r.temperature, r.pressure, molal("Na"), molal("Cl"), molal("K"),
                                                 molal("Ca"), molal("Mg"), molal("S(6)") + molal("S"));
    // Their stated range (Duan & Sun 2003, abstract): 273-533 K, 0-2000 bar, ionic strength 0-4.3 mol/kg.
    const double ionic = b.state.ionic_strength;
    if (ionic > 4.3)
      b.warnings.push_back(fmt::format("co2_model duan_sun used at ionic strength {:.2f} mol/kg, above its validated "
                                       "4.3 mol/kg (Duan & Sun 2003)", ionic));
    if (r.temperature < 273.0 || r.temperature > 533.0 || r.pressure > 2e8)
      b.warnings.push_back(fmt::format("co2_model duan_sun used at {:.1f} K and {:.3g} Pa, outside its 273-533 K, "
                                       "0-2000 bar (Duan & Sun 2003)", r.temperature, r.pressure));
    b.duan_sun_m_co2 = ds.m_co2;
    auto co2_of = [&]() { return b.state.molality(sys, "CO2") + 2.0 * b.state.molality(sys, "(CO2)2"); };
    // Secant on log10 f for ln(m_CO2) = ln(m_DS); m is nearly proportional to f.
    double lf0 = work.constraints.back().log10_target, g0 = std::log(co2_of() / ds.m_co2);
    double lf1 = lf0 - g0 / kLn10;
    for (int it = 0; it < 30; ++it) {
      work.constraints.back().log10_target = lf1;
      speciate(sys, work, b.state);
      const double g1 = std::log(co2_of() / ds.m_co2);
      if (std::abs(g1) < 1e-12) break;
      const double lf2 = lf1 - g1 * (lf1 - lf0) / (g1 - g0);
      lf0 = lf1;
      g0 = g1;
      lf1 = lf2;
    }
    b.fugacity_co2_atm = std::pow(10.0, work.constraints.back().log10_target);
    b.phi_co2 = ds.phi_co2;
    y_h2o = 1.0 - ds.y_co2;
  }
  b.y_h2o = y_h2o;
  b.p_co2_atm = (1.0 - y_h2o) * P_atm;
  for (std::size_t c = 0; c < r.equilibrate_with.size(); ++c)
    b.mineral_dissolved.emplace_back(r.equilibrate_with[c], b.state.xi[static_cast<Eigen::Index>(c)]);
  if (ico2 >= 0) b.co2_dissolved = b.state.xi[b.state.xi.size() - 1];
  // The closed system that the equilibrated brine is.
  in.totals = component_totals(sys, b.state);
  in.totals[0] = kTraceTotal;
  floor_totals(sys, in.totals);
  in.water_moles = water_component(sys, b.state);
  in.charge = solution_charge(sys, b.state);
  in.constraints.clear();
  // Re-speciate as a closed system: the same state, now without constraints.
  AqueousState closed = b.state;
  closed.xi.resize(0);
  speciate(sys, in, closed);
  b.state = closed;
  for (auto& w : activity_model_warnings(sys, b.state)) b.warnings.push_back(std::move(w));
  return b;
}

namespace {
struct Salt {
  const char* name;
  std::vector<std::pair<const char*, double>> ions;  // element, moles per mole of salt
};
const std::vector<Salt>& salts() {
  static const std::vector<Salt> s = {{"NaCl", {{"Na", 1}, {"Cl", 1}}},   {"KCl", {{"K", 1}, {"Cl", 1}}},
                                      {"CaCl2", {{"Ca", 1}, {"Cl", 2}}},  {"MgCl2", {{"Mg", 1}, {"Cl", 2}}},
                                      {"Na2SO4", {{"Na", 2}, {"S", 1}}}};
  return s;
}
}  // namespace

const std::vector<std::string>& salt_names() {
  static const std::vector<std::string> n = [] {
    std::vector<std::string> v;
    for (const auto& s : salts()) v.emplace_back(s.name);
    return v;
  }();
  return n;
}

std::vector<std::pair<std::string, double>> salt_ions(const std::vector<std::pair<std::string, double>>& in) {
  std::vector<std::pair<std::string, double>> out;
  for (const auto& [name, m] : in) {
    const auto s = std::find_if(salts().begin(), salts().end(), [&](const Salt& x) { return name == x.name; });
    if (s == salts().end())
      throw InputError(fmt::format("salt '{}' is not known (known: {})", name, join(salt_names(), ", ")));
    for (const auto& [el, nu] : s->ions) {
      auto it = std::find_if(out.begin(), out.end(), [&](const auto& x) { return x.first == el; });
      if (it == out.end()) out.emplace_back(el, nu * m);
      else it->second += nu * m;
    }
  }
  return out;
}

std::vector<std::string> activity_model_warnings(const ChemicalSystem& sys, const AqueousState& st) {
  std::vector<std::string> w;
  const double I = st.ionic_strength, T = st.cond.temperature, P = st.cond.pressure;
  switch (sys.activity) {
    case ActivityModel::kWateq:
    case ActivityModel::kDavies:
    case ActivityModel::kBDot:
      if (I > 1.01)  // 1 mol/kg and what CO2 adds to a 1 mol/kg NaCl brine (I = 1.001) pass
        w.push_back(fmt::format("activity model {} used at ionic strength {:.2f} mol/kg; ion-association models are "
                                "stated up to about seawater's 0.7 mol/kg (Parkhurst & Appelo 2013; Wolery 1992): "
                                "use pitzer.dat for concentrated brines",
                                to_string(sys.activity), I));
      break;
    case ActivityModel::kPitzer:
      if (T < 273.15 || T > 473.15 || P > 1000.0 * kAtmosphere)
        w.push_back(fmt::format("activity model pitzer used at {:.1f} K and {:.3g} Pa, outside pitzer.dat's 0-200 C and "
                                "1-1000 atm (Appelo 2015)", T, P));
      break;
    case ActivityModel::kIdeal:
      break;
  }
  return w;
}

}  // namespace rd::chem
