#include "chem/rates.hpp"
#include "common/constants.hpp"

#include <fmt/format.h>

#include <cmath>
#include <limits>

#include "common/error.hpp"
#include "common/text.hpp"

namespace rd::chem {

namespace {

struct PkRow {
  const char* mineral;
  // acid: log k, Ea (kJ/mol), n(H+); neutral: log k, Ea; carbonate: log k, Ea, n(P_CO2). NaN: absent.
  double acid_k, acid_e, acid_n, neu_k, neu_e, carb_k, carb_e, carb_n;
};
// Palandri & Kharaka (2004) Tables 31 and 33 (../shared/reference/published.md).
constexpr double kNo = std::numeric_limits<double>::quiet_NaN();
const PkRow kPk[] = {
    {"calcite", -0.30, 14.4, 1.0, -5.81, 23.5, -3.48, 35.4, 1.0},
    {"dolomite_disordered", -3.19, 36.1, 0.5, -7.53, 52.2, -5.11, 34.8, 0.5},
    {"dolomite_ordered", -3.76, 56.7, 0.5, -8.60, 95.3, -5.37, 45.7, 0.5},
    {"hematite", -9.39, 66.2, 1.0, -14.60, 66.2, kNo, kNo, kNo},
    {"goethite", kNo, kNo, kNo, -7.94, 86.5, kNo, kNo, kNo},
};
}  // namespace

double Mechanism::k(double T) const {
  return std::pow(10.0, log10_k25) * std::exp(-activation_energy / kGasConstant * (1.0 / T - 1.0 / 298.15));
}

double TransitionStateRate::mechanism_rate(const Mechanism& m, const RateInput& in) const {
  double r = m.k(in.temperature);
  if (mod.activation_energy_offset != 0.0)
    r *= std::exp(-mod.activation_energy_offset / kGasConstant * (1.0 / in.temperature - 1.0 / 298.15));
  for (const auto& [i, n] : m.activities) r *= std::pow(10.0, n * in.state->activity_log10(i));
  if (m.water_activity) r *= std::exp(in.state->ln_aw);
  if (m.pco2_exponent != 0.0) {
    const double pc = pco2 == PCO2Convention::kFugacityAtm ? in.f_co2_atm : in.f_co2_atm / in.phi_co2 * 1.01325;
    const double n = std::isnan(mod.pco2_exponent) ? m.pco2_exponent : mod.pco2_exponent;
    r *= std::pow(std::max(pc, 0.0), n);
  }
  return r;
}

double TransitionStateRate::specific_rate(const RateInput& in) const {
  double r = 0.0;
  for (const auto& m : mechanisms) r += mechanism_rate(m, in);
  if (affinity) {
    const double x = 1.0 - std::pow(10.0, p * in.log10_omega);
    r *= q == 1.0 ? x : std::copysign(std::pow(std::abs(x), q), x);
  }
  if (mod.inhibitor >= 0)
    r /= 1.0 + std::pow(10.0, mod.inhibition_order * (in.state->activity_log10(mod.inhibitor) - mod.log10_inhibition_k));
  if (mod.max_rate > 0.0) r /= 1.0 + std::abs(r) / mod.max_rate;
  return r;
}

double PwpRate::k1(double T) { return std::pow(10.0, 0.198 - 444.0 / T); }
double PwpRate::k2(double T) { return std::pow(10.0, 2.84 - 2177.0 / T); }
double PwpRate::k3(double T) {
  return T <= 298.15 ? std::pow(10.0, -5.86 - 317.0 / T) : std::pow(10.0, -1.10 - 1737.0 / T);
}

double PwpRate::specific_rate(const RateInput& in) const {
  const double T = in.temperature;
  const double aH = std::pow(10.0, in.state->activity_log10(0));
  const double aCO2 = co2 >= 0 ? std::pow(10.0, in.state->activity_log10(co2)) : 0.0;
  const double aw = std::exp(in.state->ln_aw);
  const double r = k1(T) * aH + k2(T) * aCO2 + k3(T) * aw;  // mmol cm-2 s-1
  return 10.0 * r * (1.0 - std::pow(10.0, 2.0 / 3.0 * in.log10_omega));
}

std::vector<std::string> rate_models() { return {"transition_state", "pwp"}; }
std::vector<std::string> palandri_kharaka_minerals() {
  std::vector<std::string> out;
  for (const auto& r : kPk) out.push_back(r.mineral);
  return out;
}

std::unique_ptr<TransitionStateRate> palandri_kharaka(const std::string& mineral) {
  for (const auto& row : kPk) {
    if (mineral != row.mineral) continue;
    auto law = std::make_unique<TransitionStateRate>();
    if (!std::isnan(row.acid_k)) {
      Mechanism m{"acid", row.acid_k, row.acid_e * 1e3, {{0, row.acid_n}}, 0.0, false};
      law->mechanisms.push_back(m);
    }
    if (!std::isnan(row.neu_k)) law->mechanisms.push_back({"neutral", row.neu_k, row.neu_e * 1e3, {}, 0.0, false});
    if (!std::isnan(row.carb_k))
      law->mechanisms.push_back({"carbonate", row.carb_k, row.carb_e * 1e3, {}, row.carb_n, false});
    return law;
  }
  throw InputError(fmt::format("no Palandri & Kharaka (2004) preset for '{}' (have: {})", mineral,
                               join(palandri_kharaka_minerals(), ", ")));
}

namespace {
/// The optional factors of RateModifiers, each its own key of `rate:`.
void read_modifiers(ConfigNode& node, const ChemicalSystem& sys, TransitionStateRate& law) {
  RateModifiers& m = law.mod;
  m.activation_energy_offset =
      node.quantity("activation_energy_offset", Dim::molar_energy, m.activation_energy_offset, Range::between(-2e5, 2e5));
  if (node.has("pco2_exponent")) {
    bool any = false;
    for (const auto& mech : law.mechanisms) any = any || mech.pco2_exponent != 0.0;
    if (!any) node.fail("pco2_exponent", "no mechanism of this rate has a P_CO2 term to change");
    m.pco2_exponent = node.number("pco2_exponent", std::nullopt, Range::between(-5, 5));
  }
  if (node.has("inhibition")) {
    ConfigNode inh = node.section("inhibition");
    const std::string sp = inh.string("species", std::nullopt);
    m.inhibitor = sys.species_index(sp);
    if (m.inhibitor < 0)
      inh.fail("species", fmt::format("species '{}' is not in the chemical system{}", sp, did_you_mean(sp, sys.species)));
    m.log10_inhibition_k = inh.number("log10_k", std::nullopt, Range::between(-15, 5));
    m.inhibition_order = inh.number("order", 1.0, Range::between(0.1, 5));
    inh.finish();
  }
  if (node.has("transport_limit")) {
    ConfigNode tl = node.section("transport_limit");
    m.max_rate = std::pow(10.0, tl.number("log10_max_rate", std::nullopt, Range::between(-15, 2)));
    tl.finish();
  }
}
}  // namespace

std::unique_ptr<RateLaw> make_rate_law(ConfigNode node, const ChemicalSystem& sys) {
  const std::string model = node.choice("model", rate_models(), "transition_state");
  if (model == "pwp") {
    auto law = std::make_unique<PwpRate>();
    law->co2 = sys.species_index("CO2");
    if (law->co2 < 0) node.fail("model", "the PWP rate needs the species CO2: add C to chemistry.components");
    node.finish();
    return law;
  }
  std::unique_ptr<TransitionStateRate> law;
  std::vector<std::string> presets;
  for (const auto& m : palandri_kharaka_minerals()) presets.push_back("palandri_kharaka_" + m);
  presets.push_back("none");
  const std::string preset = node.choice("preset", presets, "none");
  if (preset != "none") law = palandri_kharaka(preset.substr(std::string("palandri_kharaka_").size()));
  else law = std::make_unique<TransitionStateRate>();
  const std::string conv = node.choice("pco2", {"fugacity_atm", "partial_pressure_bar"}, "fugacity_atm");
  law->pco2 = conv == "fugacity_atm" ? PCO2Convention::kFugacityAtm : PCO2Convention::kPartialPressureBar;
  auto aff = node.section("affinity");
  law->affinity = !aff.boolean("none", false);
  law->p = aff.number("p", 1.0, Range::positive());
  law->q = aff.number("q", 1.0, Range::positive());
  aff.finish();
  auto mechs = node.list("mechanisms");
  if (!mechs.empty()) law->mechanisms.clear();
  for (auto& m : mechs) {
    Mechanism mech;
    mech.name = m.string("name", "mechanism");
    mech.log10_k25 = m.number("log10_k25", std::nullopt, Range::between(-30, 5));
    mech.activation_energy = m.quantity("activation_energy", Dim::molar_energy, 0.0, Range::between(0, 5e5));
    auto acts = m.section("activities");
    for (const auto& sp : acts.keys()) {
      const int i = sys.species_index(sp);
      if (i < 0) {
        if (sp == "H2O") {
          mech.water_activity = true;
          if (acts.number(sp, std::nullopt) != 1.0) acts.fail(sp, "the water activity enters with exponent 1 only");
          continue;
        }
        acts.fail(sp, fmt::format("species '{}' is not in the chemical system{}", sp, did_you_mean(sp, sys.species)));
      }
      mech.activities.emplace_back(i, acts.number(sp, std::nullopt, Range::between(-5, 5)));
    }
    acts.finish();
    mech.pco2_exponent = m.number("pco2_exponent", 0.0, Range::between(-5, 5));
    m.finish();
    law->mechanisms.push_back(mech);
  }
  if (law->mechanisms.empty())
    node.fail("mechanisms", "a transition_state rate needs a preset or at least one mechanism");
  read_modifiers(node, sys, *law);
  node.finish();
  return law;
}

}  // namespace rd::chem
