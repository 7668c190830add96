#include "analysis/measured.hpp"

#include <cctype>
#include <fmt/format.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <set>

#include "common/error.hpp"
#include "common/text.hpp"

namespace rd::analysis {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
using R = ColumnRole;
// Ranges: the validity of reactdem's models (water properties 0-300 C, Peng-Robinson and the
// database pressure terms to 100 MPa, NaCl to 6 mol/kg) for conditions; physical bounds for
// observables.
const std::vector<ColumnSpec> kColumns = {
    {"t_s", "s", R::kTime, 0.0, 1e12, false, "time since the start of the experiment"},
    {"temperature_K", "K", R::kCondition, 273.15, 573.15, false, "temperature"},
    {"pressure_Pa", "Pa", R::kCondition, 1e3, 1e8, false, "total pressure"},
    {"nacl_molal", "mol/kg", R::kCondition, 0.0, 6.0, false, "NaCl molality of the brine", "NaCl"},
    // Bounds near the salts' solubility: KCl about 4.8 mol/kg at 25 C (more when hot), Na2SO4 about
    // 3.5 mol/kg above 32 C (CRC Handbook, aqueous solubility of inorganic compounds).
    {"kcl_molal", "mol/kg", R::kCondition, 0.0, 6.0, false, "KCl molality of the brine (added to nacl_molal's Cl)", "KCl"},
    {"na2so4_molal", "mol/kg", R::kCondition, 0.0, 4.0, false,
     "Na2SO4 molality of the brine (2 Na and 1 SO4 per mole, added to nacl_molal's Na)", "Na2SO4"},
    {"confining_stress_Pa", "Pa", R::kCondition, 0.0, 1e9, false, "confining stress sigma_3 of a triaxial test"},
    {"axial_stress_Pa", "Pa", R::kCondition, 0.0, 1e9, false, "axial (vertical) stress held during an alteration"},
    // Column experiments run at 1e-7 (field) to 1e-3 m/s (fast laboratory floods).
    {"pore_velocity_m_s", "m/s", R::kCondition, 1e-9, 1.0, false,
     "mean pore-water velocity of a column experiment (the chain's network.length over its time per shift)"},
    {"co2_molality", "mol/kg", R::kObservable, 0.0, 10.0, true, "dissolved CO2 (total C(4)) per kg water"},
    {"pH", "-", R::kObservable, -2.0, 16.0, false, "pH on the activity scale of the model"},
    {"Ca_molal", "mol/kg", R::kObservable, 0.0, 10.0, true, "total dissolved Ca per kg water"},
    {"Mg_molal", "mol/kg", R::kObservable, 0.0, 10.0, true, "total dissolved Mg per kg water"},
    {"Fe_molal", "mol/kg", R::kObservable, 0.0, 10.0, true, "total dissolved Fe (all valences) per kg water"},
    {"C_molal", "mol/kg", R::kObservable, 0.0, 10.0, true, "total dissolved inorganic carbon C(4) per kg water"},
    {"Fe(2)_molal", "mol/kg", R::kObservable, 0.0, 10.0, true, "total dissolved Fe(2) per kg water"},
    {"Fe(3)_molal", "mol/kg", R::kObservable, 0.0, 10.0, true, "total dissolved Fe(3) per kg water"},
    {"Na_molal", "mol/kg", R::kObservable, 0.0, 10.0, true, "total dissolved Na per kg water"},
    {"Cl_molal", "mol/kg", R::kObservable, 0.0, 10.0, true, "total dissolved Cl per kg water"},
    {"peak_deviatoric_stress_Pa", "Pa", R::kObservable, 0.0, 1e10, true, "peak deviatoric stress of a triaxial test"},
    {"peak_axial_stress_Pa", "Pa", R::kObservable, 0.0, 1e10, true, "peak axial stress of a triaxial test"},
    {"axial_strain", "-", R::kObservable, -1.0, 1.0, false,
     "axial strain, compression positive: of an alteration history (from its start) or along a triaxial curve"},
    {"lateral_strain", "-", R::kObservable, -1.0, 1.0, false, "lateral strain of an alteration history, compression positive"},
    {"volumetric_strain", "-", R::kObservable, -1.0, 1.0, false, "volumetric strain of an alteration history, compression positive"},
    {"porosity", "-", R::kObservable, 0.0, 1.0, false, "porosity of the sample"},
    {"permeability_m2", "m2", R::kObservable, 0.0, 1e-6, true, "permeability along the flow axis"},
    {"bonds_intact", "-", R::kObservable, 0.0, 1e9, true, "intact cement bonds of a DEM sample (synthetic data)"},
    {"grains_removed", "-", R::kObservable, 0.0, 1e9, false, "pore-filling grains dissolved away (synthetic data)"},
    {"deviatoric_stress_Pa", "Pa", R::kObservable, -1e10, 1e10, false, "deviatoric stress along a triaxial curve"},
    {"k0", "-", R::kObservable, 0.0, 5.0, false, "lateral / vertical stress ratio of an oedometric test or alteration"},
};
const std::vector<std::string> kKinds = {"batch", "column", "solubility", "triaxial", "alteration"};

std::vector<std::string> column_names() {
  std::vector<std::string> v;
  for (const auto& c : kColumns) v.emplace_back(c.name);
  return v;
}

[[noreturn]] void fail(const std::string& file, int line, const std::string& what) {
  throw InputError(fmt::format("{}:{}: {}", file, line, what));
}

std::string unit_hint(const std::string& name) {
  // A valence state in the former spelling ("Fe3_molal", "C-4_molal"): the one spelling is
  // PHREEQC's, Fe(3) (chem::valence_label).
  const auto u = name.find("_molal");
  if (u != std::string::npos && u + 6 == name.size() && u > 1) {
    std::size_t e = 1;
    while (e < u && std::islower(static_cast<unsigned char>(name[e]))) ++e;
    const std::string el = name.substr(0, e), v = name.substr(e, u - e);
    const bool valence = !v.empty() && v.find_first_not_of("+-0123456789") == std::string::npos &&
                         std::isdigit(static_cast<unsigned char>(v.back()));
    if (std::isupper(static_cast<unsigned char>(name[0])) && valence)
      return fmt::format(" (valence states are written as PHREEQC writes them: '{}({})_molal')", el,
                         v[0] == '+' ? v.substr(1) : v);
  }
  // A known quantity without its unit suffix ("temperature" for "temperature_K").
  for (const auto& c : kColumns) {
    const std::string n = c.name;
    if (n.rfind(name + "_", 0) == 0)
      return fmt::format(" (the name carries the unit: '{}' in {})", n, c.unit);
  }
  return did_you_mean(name, column_names());
}

/// The spec of a header name: a known column, or sigma_<observable>.
const ColumnSpec* spec_of(const std::string& name, bool& is_sigma) {
  is_sigma = name.rfind("sigma_", 0) == 0;
  return find_column(is_sigma ? name.substr(6) : name);
}

double parse_value(const std::string& file, int line, const std::string& col, const std::string& text) {
  const std::string t = trim(text);
  if (t.empty()) fail(file, line, fmt::format("column '{}': empty value (every row needs every column)", col));
  double v = 0.0;
  std::size_t used = 0;
  try {
    v = std::stod(t, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != t.size()) fail(file, line, fmt::format("column '{}': '{}' is not a number", col, t));
  if (!std::isfinite(v)) fail(file, line, fmt::format("column '{}': '{}' is not a finite number", col, t));
  return v;
}

void check_range(const std::string& file, int line, const ColumnSpec& c, bool sigma, double v) {
  if (sigma) {
    if (!(v > 0.0)) fail(file, line, fmt::format("column 'sigma_{}': {:g} is not a positive uncertainty", c.name, v));
    return;
  }
  if (v < c.lo || v > c.hi)
    fail(file, line,
         fmt::format("column '{}': {:g} {} is outside {:g}-{:g} {} ({}: the range reactdem's models hold for)", c.name,
                     v, c.unit, c.lo, c.hi, c.unit, c.doc));
}
}  // namespace

const std::vector<ColumnSpec>& measured_columns() { return kColumns; }
const std::vector<std::string>& condition_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> v;
    for (const auto& c : kColumns)
      if (c.role == ColumnRole::kCondition) v.emplace_back(c.name);
    return v;
  }();
  return names;
}
const std::vector<std::string>& measured_kinds() { return kKinds; }

const ColumnSpec* find_column(const std::string& name) {
  for (const auto& c : kColumns)
    if (name == c.name) return &c;
  return nullptr;
}

int MeasuredData::column(const std::string& name) const {
  for (std::size_t i = 0; i < columns.size(); ++i)
    if (columns[i] == name) return static_cast<int>(i);
  return -1;
}

std::optional<double> MeasuredData::condition(const std::string& name, std::size_t row) const {
  const int c = column(name);
  if (c >= 0) return values[static_cast<std::size_t>(c)][row];
  const auto it = constants.find(name);
  if (it != constants.end()) return it->second;
  return std::nullopt;
}

std::string MeasuredData::source() const {
  for (const auto& [k, v] : metadata)
    if (k == "source") return v;
  return "";
}

MeasuredData read_measured(const std::string& file, const std::string& kind) {
  std::ifstream in(file);
  if (!in) throw InputError(fmt::format("{}: cannot open the measured data file", file));
  MeasuredData d;
  d.file = file;
  std::string text;
  int line = 0, header_line = 0;
  std::vector<const ColumnSpec*> specs;
  std::vector<char> sigma;
  while (std::getline(in, text)) {
    ++line;
    if (!text.empty() && text.back() == '\r') text.pop_back();
    const std::string t = trim(text);
    if (t.empty()) continue;
    if (t[0] == '#') {
      const std::string body = trim(t.substr(1));
      const auto colon = body.find(':');
      if (colon == std::string::npos || header_line > 0) continue;  // a plain comment
      const std::string key = trim(body.substr(0, colon)), value = trim(body.substr(colon + 1));
      d.metadata.emplace_back(key, value);
      if (const ColumnSpec* c = find_column(key); c && c->role == ColumnRole::kCondition) {
        const double v = parse_value(file, line, key, value);
        check_range(file, line, *c, false, v);
        d.constants[key] = v;
      }
      continue;
    }
    if (header_line == 0) {
      header_line = line;
      std::set<std::string> seen;
      for (const auto& raw : split(t, ',')) {
        const std::string name = trim(raw);
        bool is_sigma = false;
        const ColumnSpec* c = spec_of(name, is_sigma);
        if (name.empty()) fail(file, line, "the header has an empty column name");
        if (!c)
          fail(file, line,
               fmt::format("column '{}': not a column reactdem knows{} (known: {}; sigma_<observable> for "
                           "uncertainties)",
                           name, unit_hint(is_sigma ? name.substr(6) : name), join(column_names(), ", ")));
        if (is_sigma && c->role != ColumnRole::kObservable)
          fail(file, line, fmt::format("column '{}': uncertainties are for observables, '{}' is a {}", name, c->name,
                                       c->role == ColumnRole::kTime ? "time axis" : "condition"));
        if (!seen.insert(name).second) fail(file, line, fmt::format("column '{}' appears twice", name));
        if (d.constants.count(name))
          fail(file, line, fmt::format("column '{}' is also given as '# {}:' metadata; keep one", name, name));
        d.columns.push_back(name);
        specs.push_back(c);
        sigma.push_back(is_sigma ? 1 : 0);
      }
      d.values.assign(d.columns.size(), {});
      continue;
    }
    const auto cells = split(t, ',');
    if (cells.size() != d.columns.size())
      fail(file, line, fmt::format("{} values for {} columns ({})", cells.size(), d.columns.size(), join(d.columns, ",")));
    for (std::size_t c = 0; c < cells.size(); ++c) {
      const double v = parse_value(file, line, d.columns[c], cells[c]);
      check_range(file, line, *specs[c], sigma[c] != 0, v);
      d.values[c].push_back(v);
    }
    d.lines.push_back(line);
  }
  if (header_line == 0) throw InputError(fmt::format("{}: no header line (a CSV header of column names)", file));
  if (d.lines.empty()) fail(file, header_line, "the file has a header but no data rows");
  for (std::size_t c = 0; c < d.columns.size(); ++c)
    if (sigma[c] && d.column(d.columns[c].substr(6)) < 0)
      fail(file, header_line, fmt::format("column '{}': its observable '{}' is not in the file", d.columns[c],
                                          d.columns[c].substr(6)));
  std::string meta_kind;
  for (const auto& [k, v] : d.metadata)
    if (k == "kind") meta_kind = v;
  d.kind = kind.empty() ? meta_kind : kind;
  if (d.kind.empty())
    throw InputError(fmt::format("{}: no data kind: give `kind:` in the study or a `# kind:` line (one of {})", file,
                                 join(kKinds, ", ")));
  if (!kind.empty() && !meta_kind.empty() && kind != meta_kind)
    throw InputError(fmt::format("{}: the study says kind '{}' but the file says '# kind: {}'", file, kind, meta_kind));
  bool known = false;
  for (const auto& k : kKinds) known = known || k == d.kind;
  if (!known)
    throw InputError(fmt::format("{}: kind '{}' is not a data kind{} (one of {})", file, d.kind,
                                 did_you_mean(d.kind, kKinds), join(kKinds, ", ")));
  return d;
}

}  // namespace rd::analysis
