// reactdem chemistry: thermodynamic data read from PHREEQC-format databases (phreeqc.dat,
// llnl.dat, pitzer.dat; Parkhurst & Appelo 2013, USGS Techniques and Methods 6-A43, "Description
// of Data Blocks"), so that users point reactdem at the database they already trust.
// Read: SOLUTION_MASTER_SPECIES, SOLUTION_SPECIES and PHASES (reaction, log_k, delta_h,
// -analytical_expression, -gamma, -Vm, and the gas critical constants -T_c, -P_c, -Omega), and
// GAS_BINARY_PARAMETERS. Every other keyword block is skipped with one warning naming it; every
// option not understood gives one warning per option name, never a silent misreading.
// SI inside: K, J/mol, Pa, m^3/mol.
#pragma once
#include <array>
#include <optional>
#include <string>
#include <vector>

namespace rd::chem {

/// One term of a reaction: coefficient (> 0 on the left-hand side of the database's equation,
/// < 0 on the right) and species name.
struct ReactionTerm {
  double coef = 0.0;
  std::string species;
};

/// log10 K as a function of temperature.
/// With an analytical expression (PHREEQC manual, -analytical_expression):
///   log K = A1 + A2 T + A3 / T + A4 log10 T + A5 / T^2 + A6 T^2   (T in K);
/// otherwise the van't Hoff equation with constant reaction enthalpy:
///   log K(T) = log K(298.15) - dH / (R ln 10) (1/T - 1/298.15).
struct LogK {
  double log_k25 = 0.0;                ///< log10 K at 25 C (-)
  double delta_h = 0.0;                ///< reaction enthalpy (J/mol)
  std::array<double, 6> analytic{};    ///< A1..A6
  bool has_analytic = false;
  double at(double temperature) const; ///< log10 K at T (K)
};

struct MasterSpecies {
  std::string element;       ///< "Ca", "C(4)", "Fe(+3)"
  std::string species;       ///< master species "Ca+2"
  double alkalinity = 0.0;   ///< contribution to alkalinity (eq/mol)
  std::string gfw_formula;   ///< formula or number for the gram formula weight
  double element_gfw = 0.0;  ///< g/mol of the element (0 if not given)
};

struct AqueousSpecies {
  std::string name;                   ///< "CaHCO3+"
  double charge = 0.0;                ///< from the name's suffix ("+2", "-", ...)
  std::vector<ReactionTerm> reaction; ///< association reaction as written in the database
  bool primary = false;               ///< identity reaction ("Ca+2 = Ca+2"): a master species
  LogK log_k;
  std::optional<std::array<double, 2>> gamma;  ///< WATEQ Debye-Hueckel a (Angstrom) and b (kg/mol)
  std::optional<double> llnl_gamma;   ///< B-dot ion size (Angstrom), llnl.dat -llnl_gamma
  std::vector<double> vm;             ///< -Vm parameters as in the database (Redlich-type, see phreeqc.dat)
  int line = 0;                       ///< line of the reaction in the file
};

struct Phase {
  std::string name;                   ///< "Calcite", "CO2(g)"
  std::string formula;                ///< left-hand side of the dissolution reaction ("CaCO3")
  std::vector<ReactionTerm> reaction; ///< dissolution reaction as written
  LogK log_k;
  double molar_volume = 0.0;          ///< -Vm (m^3/mol), 0 if not given
  double t_c = 0.0, p_c = 0.0, omega = 0.0;  ///< gas critical temperature (K), pressure (Pa), acentric factor
  int line = 0;
};

struct GasBinaryParameter {
  std::string gas1, gas2;
  double k12 = 0.0;  ///< Peng-Robinson binary interaction parameter (-)
};

/// llnl.dat's LLNL_AQUEOUS_MODEL_PARAMETERS: B-dot model tables over temperature.
struct LlnlParameters {
  std::vector<double> temperatures_c;  ///< C
  std::vector<double> dh_a, dh_b, bdot;
  std::vector<double> co2_coefs;       ///< Drummond (1981) polynomial, 5 values
};

/// Kinds of Pitzer interaction parameters (PHREEQC's PITZER data block: -B0 -B1 -B2 -C0 -THETA
/// -LAMDA/-LAMBDA -ZETA -PSI; Parkhurst & Appelo 2013, "PITZER"; Harvie, Moller & Weare 1984,
/// GCA 48:723). C0 is C-phi; THETA pairs ions of like sign, LAMBDA a neutral species with any species
/// (itself included), ZETA neutral-cation-anion, PSI two ions of like sign with one of the other.
enum class PitzerKind { kB0, kB1, kB2, kC0, kTheta, kLambda, kZeta, kPsi };

/// One parameter row. Its value at T (K), with Tr = 298.15 K (PHREEQC 3's temperature function):
///   P(T) = a0 + a1 (1/T - 1/Tr) + a2 ln(T/Tr) + a3 (T - Tr) + a4 (T^2 - Tr^2) + a5 (1/T^2 - 1/Tr^2)
/// (kg/mol for the binary terms, kg^2/mol^2 for C-phi, PSI and ZETA).
struct PitzerParameter {
  PitzerKind kind = PitzerKind::kB0;
  std::vector<std::string> species;  ///< 2 names (B, C0, THETA, LAMBDA) or 3 (ZETA, PSI), as in the file
  std::array<double, 6> a{};
  int line = 0;
};

/// -ALPHAS: alpha1 and alpha2 of one cation-anion pair (defaults: 2 and 12, 1.4 and 12 for 2-2
/// pairs, 2 and 50 for higher-valence pairs; Pitzer & Mayorga 1973, Pitzer & Silvester 1978).
struct PitzerAlpha {
  std::string ion1, ion2;
  double alpha1 = 2.0, alpha2 = 12.0;
};

struct PitzerData {
  std::vector<PitzerParameter> parameters;
  std::vector<PitzerAlpha> alphas;
  bool use_etheta = true;  ///< unsymmetric mixing terms E-theta (Pitzer 1975); -use_etheta false drops them
  bool macinnes = true;    ///< individual-ion activities on the MacInnes scale (PHREEQC's default; pitzer.hpp)
};

struct ThermoDatabase {
  std::string filename;
  std::optional<LlnlParameters> llnl;
  bool pitzer = false;  ///< the file has a PITZER block (pitzer.dat): the Pitzer activity model
  bool sit = false;     ///< the file has a SIT block (sit.dat), which reactdem does not implement
  PitzerData pitzer_data;
  std::vector<MasterSpecies> master;
  std::vector<AqueousSpecies> species;
  std::vector<Phase> phases;
  std::vector<GasBinaryParameter> gas_binary;
  std::vector<std::string> warnings;  ///< one per skipped keyword and per unknown option name

  const Phase* phase(const std::string& name) const;
  const AqueousSpecies* aqueous(const std::string& name) const;
  const MasterSpecies* master_of(const std::string& element) const;
};

/// Reads a PHREEQC-format database. Malformed numbers or reactions: InputError with file:line
/// and what was expected.
ThermoDatabase read_phreeqc_database(const std::string& filename);
/// The same from text (`name` stands for the file name in messages).
/// `balance`: refuse a species or phase reaction out of element or charge balance (InputError with
/// the line); false for a caller that checks the balance itself with its own message.
ThermoDatabase parse_phreeqc_database(const std::string& text, const std::string& name, bool balance = true);
/// Adds the definitions of a second file (e.g. the data blocks of a PHREEQC input) to `db`; a species,
/// phase or master species defined again replaces the earlier one, as in PHREEQC.
void merge_phreeqc_definitions(ThermoDatabase& db, const std::string& filename);

/// Charge of a species from its name: "Ca+2" -> 2, "CO3-2" -> -2, "H+" -> 1, "e-" -> -1, "H2O" -> 0.
double charge_of(const std::string& species);

}  // namespace rd::chem
