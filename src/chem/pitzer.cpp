#include "chem/pitzer.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "common/constants.hpp"
#include "common/error.hpp"

namespace rd::chem {

namespace {
constexpr double kB = kPitzerB;    // Pitzer's b (kg^1/2 mol^-1/2), HMW 1984
constexpr double kTr = 298.15;     // K, reference temperature of the parameters' function

double at_temperature(const std::array<double, 6>& a, double T) {
  return a[0] + a[1] * (1.0 / T - 1.0 / kTr) + a[2] * std::log(T / kTr) + a[3] * (T - kTr) +
         a[4] * (T * T - kTr * kTr) + a[5] * (1.0 / (T * T) - 1.0 / (kTr * kTr));
}

// g(x) = 2 (1 - (1 + x) e^-x)/x^2 and g'(x) = -2 (1 - (1 + x + x^2/2) e^-x)/x^2 (HMW 1984 eq. 6-7),
// by their series below x = 1e-4 where the closed forms cancel (error < x^3 ~ 1e-12).
void g_functions(double x, double& g, double& gp) {
  if (x < 1e-4) {
    g = 1.0 - 2.0 * x / 3.0 + 0.25 * x * x;
    gp = -x / 3.0 + 0.25 * x * x;
    return;
  }
  const double e = std::exp(-x), x2 = x * x;
  g = 2.0 * (1.0 - (1.0 + x) * e) / x2;
  gp = -2.0 * (1.0 - (1.0 + x + 0.5 * x2) * e) / x2;
}

// B = beta0 + beta1 g(alpha1 sqrt I) + beta2 g(alpha2 sqrt I) and B' = dB/dI (HMW 1984 eq. 5, 7),
// at s = sqrt(I); B' is 0 at I = 0, where m_c m_a B' vanishes anyway.
void b_terms(double b0, double b1, double b2, double alpha1, double alpha2, double s, double& B, double& Bp) {
  double g1, gp1, g2, gp2;
  g_functions(alpha1 * s, g1, gp1);
  g_functions(alpha2 * s, g2, gp2);
  B = b0 + b1 * g1 + b2 * g2;
  Bp = s > 0.0 ? (b1 * gp1 + b2 * gp2) / (s * s) : 0.0;
}

// Sign class of a charge: +1 cation, -1 anion, 0 neutral.
int sign_of(double z) { return z > 0 ? 1 : (z < 0 ? -1 : 0); }
}  // namespace

// --- J(x) -------------------------------------------------------------------------------------------

void etheta_j_quadrature(double x, double& j, double& jp) {
  // K(x) = int_0^inf (1 - exp(-q)) y^2 dy and K'(x) = int_0^inf exp(-q) y e^-y dy, q = (x/y) e^-y,
  // with y = e^t (the integrands live where y ~ x for small x and y ~ 1..40 otherwise), composite
  // 8-point Gauss-Legendre on panels of 0.25 in t from ln(min(x,1)) - 12 (the part below holds
  // y^3 < 1e-15 x^3) to ln 80 (above: x y^2 e^-y < 1e-30 x).
  static constexpr double kNode[4] = {0.1834346424956498, 0.5255324099163290, 0.7966664774136267, 0.9602898564975363};
  static constexpr double kWeight[4] = {0.3626837833783620, 0.3137066458778873, 0.2223810344533745,
                                        0.1012285362903763};
  const double t0 = std::log(std::min(x, 1.0)) - 12.0, t1 = std::log(80.0);
  const int panels = static_cast<int>(std::ceil((t1 - t0) / 0.25));
  const double h = (t1 - t0) / panels;
  double K = 0.0, Kp = 0.0;
  for (int p = 0; p < panels; ++p) {
    const double mid = t0 + (p + 0.5) * h;
    for (int k = 0; k < 4; ++k)
      for (int s = -1; s <= 1; s += 2) {
        const double t = mid + s * 0.5 * h * kNode[k];
        const double y = std::exp(t), ey = std::exp(-y);
        const double q = x / y * ey;
        const double w = 0.5 * h * kWeight[k];
        K += w * (-std::expm1(-q)) * y * y * y;
        Kp += w * std::exp(-q) * ey * y * y;
      }
  }
  j = 0.25 * x - 1.0 + K / x;
  jp = 0.25 - K / (x * x) + Kp / x;
}

namespace {
// J and dJ/du (u = ln x) on a grid in u, for cubic Hermite interpolation: step 0.0125 gives a
// relative error below 1e-9 in J and 1e-7 in x J'(x) (checked against the quadrature in
// tests/unit/test_pitzer.cpp); building it costs about 2,200 quadratures (~25 ms), once per process.
struct JTable {
  static constexpr double kU0 = -18.420680743952367;  // ln 1e-8
  static constexpr double kU1 = 9.210340371976184;    // ln 1e4
  static constexpr double kH = 0.0125;
  std::vector<double> j, dj;
  JTable() {
    const int n = static_cast<int>(std::ceil((kU1 - kU0) / kH)) + 1;
    j.resize(n);
    dj.resize(n);
    for (int i = 0; i < n; ++i) {
      const double x = std::exp(kU0 + i * kH);
      double a, b;
      etheta_j_quadrature(x, a, b);
      j[i] = a;
      dj[i] = x * b;
    }
  }
};
const JTable& j_table() {
  static const JTable t;  // built once (thread-safe initialisation), read-only afterwards
  return t;
}
}  // namespace

void etheta_j(double x, double& j, double& jp) {
  const JTable& tb = j_table();
  const double u = std::log(x);
  const double s = (u - JTable::kU0) / JTable::kH;
  const int i = static_cast<int>(std::floor(s));
  if (!(x > 0) || i < 0 || i + 1 >= static_cast<int>(tb.j.size())) {
    etheta_j_quadrature(x, j, jp);  // outside the table (I below 1e-17 or above 1e6 mol/kg): rare
    return;
  }
  const double t = s - i, h = JTable::kH;
  const double t2 = t * t, t3 = t2 * t;
  const double h00 = 2 * t3 - 3 * t2 + 1, h10 = t3 - 2 * t2 + t, h01 = -2 * t3 + 3 * t2, h11 = t3 - t2;
  j = h00 * tb.j[i] + h10 * h * tb.dj[i] + h01 * tb.j[i + 1] + h11 * h * tb.dj[i + 1];
  const double d00 = 6 * t2 - 6 * t, d10 = 3 * t2 - 4 * t + 1, d01 = -6 * t2 + 6 * t, d11 = 3 * t2 - 2 * t;
  const double dju = (d00 * tb.j[i] + d01 * tb.j[i + 1]) / h + d10 * tb.dj[i] + d11 * tb.dj[i + 1];
  jp = dju / x;
}

// --- the model ----------------------------------------------------------------------------------------

PitzerModel build_pitzer_model(const PitzerData& data, const std::vector<std::string>& species,
                               const std::vector<double>& charge, const std::string& file) {
  PitzerModel m;
  m.etheta = data.use_etheta;
  m.z = charge;
  const int ns = static_cast<int>(species.size());
  std::map<std::string, int> index;
  for (int i = 0; i < ns; ++i) index[species[i]] = i;
  std::map<std::pair<int, int>, int> ca, like;
  auto ca_entry = [&](int c, int a) {
    const auto key = std::make_pair(c, a);
    if (auto it = ca.find(key); it != ca.end()) return it->second;
    const int k = static_cast<int>(m.ca_c.size());
    ca[key] = k;
    m.ca_c.push_back(c);
    m.ca_a.push_back(a);
    m.b0.push_back({});
    m.b1.push_back({});
    m.b2.push_back({});
    m.cphi.push_back({});
    const double zc = std::abs(charge[c]), za = std::abs(charge[a]);
    // Pitzer & Mayorga (1973): 2 (and 12 where beta2 is given); 2-2 pairs 1.4 and 12 (Pitzer &
    // Mayorga 1974); higher-valence pairs 2 and 50 (Pitzer & Silvester 1978).
    double a1 = 2.0, a2 = 12.0;
    if (zc == 2.0 && za == 2.0) a1 = 1.4;
    else if (zc >= 2.0 && za >= 2.0) a2 = 50.0;
    m.alpha1.push_back(a1);
    m.alpha2.push_back(a2);
    return k;
  };
  auto like_entry = [&](int i, int j) {
    const auto key = std::make_pair(std::min(i, j), std::max(i, j));
    if (auto it = like.find(key); it != like.end()) return it->second;
    const int k = static_cast<int>(m.th_i.size());
    like[key] = k;
    m.th_i.push_back(key.first);
    m.th_j.push_back(key.second);
    m.theta.push_back({});
    return k;
  };
  auto bad = [&](const PitzerParameter& p, const char* what) {
    std::string names;
    for (const auto& s : p.species) names += (names.empty() ? "" : " ") + s;
    return InputError(fmt::format("{}:{}: PITZER row '{}': {}", file, p.line, names, what));
  };
  for (const auto& p : data.parameters) {
    std::array<int, 3> ids{-1, -1, -1}, sg{0, 0, 0};  // fixed arrays (GCC 12 misreports vectors here)
    std::size_t found = 0;
    for (const auto& s : p.species) {
      const auto it = index.find(s);
      if (it == index.end() || found == 3) break;
      ids[found] = it->second;
      sg[found] = sign_of(charge[static_cast<std::size_t>(it->second)]);
      ++found;
    }
    if (found != p.species.size()) continue;  // a species not in this system
    switch (p.kind) {
      case PitzerKind::kB0:
      case PitzerKind::kB1:
      case PitzerKind::kB2:
      case PitzerKind::kC0: {
        if (sg[0] * sg[1] != -1) throw bad(p, "a B0, B1, B2 or C0 row needs one cation and one anion");
        const int c = sg[0] > 0 ? ids[0] : ids[1], a = sg[0] > 0 ? ids[1] : ids[0];
        const int k = ca_entry(c, a);
        (p.kind == PitzerKind::kB0   ? m.b0
         : p.kind == PitzerKind::kB1 ? m.b1
         : p.kind == PitzerKind::kB2 ? m.b2
                                     : m.cphi)[k] = p.a;
        break;
      }
      case PitzerKind::kTheta:
        if (sg[0] != sg[1] || sg[0] == 0 || ids[0] == ids[1])
          throw bad(p, "a THETA row needs two different ions of like sign");
        m.theta[like_entry(ids[0], ids[1])] = p.a;
        break;
      case PitzerKind::kLambda: {
        if (sg[0] != 0 && sg[1] != 0) throw bad(p, "a LAMDA row needs a neutral species");
        const int n = sg[0] == 0 ? ids[0] : ids[1], i = sg[0] == 0 ? ids[1] : ids[0];
        m.la_n.push_back(n);
        m.la_i.push_back(i);
        m.lambda.push_back(p.a);
        break;
      }
      case PitzerKind::kZeta: {
        int n = -1, c = -1, a = -1;
        for (std::size_t q = 0; q < 3; ++q) (sg[q] == 0 ? n : (sg[q] > 0 ? c : a)) = ids[q];
        if (n < 0 || c < 0 || a < 0) throw bad(p, "a ZETA row needs a neutral species, a cation and an anion");
        m.ze_n.push_back(n);
        m.ze_c.push_back(c);
        m.ze_a.push_back(a);
        m.zeta.push_back(p.a);
        break;
      }
      case PitzerKind::kPsi: {
        const int total = sg[0] + sg[1] + sg[2];
        if (sg[0] * sg[1] * sg[2] == 0 || std::abs(total) != 1)
          throw bad(p, "a PSI row needs two ions of like sign and one of the other sign");
        const int odd = total > 0 ? -1 : 1;  // the sign that appears once
        std::array<int, 2> pair{-1, -1};
        int k = -1, np = 0;
        for (std::size_t q = 0; q < 3; ++q) {
          if (sg[q] == odd) k = ids[q];
          else if (np < 2) pair[static_cast<std::size_t>(np++)] = ids[q];
        }
        if (np != 2 || pair[0] == pair[1]) throw bad(p, "a PSI row needs two different ions of like sign");
        m.ps_i.push_back(pair[0]);
        m.ps_j.push_back(pair[1]);
        m.ps_k.push_back(k);
        m.psi.push_back(p.a);
        break;
      }
    }
  }
  for (const auto& al : data.alphas) {
    const auto i = index.find(al.ion1), j = index.find(al.ion2);
    if (i == index.end() || j == index.end()) continue;
    const int si = sign_of(charge[i->second]);
    const int c = si > 0 ? i->second : j->second, a = si > 0 ? j->second : i->second;
    const auto it = ca.find({c, a});
    if (it == ca.end()) continue;
    m.alpha1[it->second] = al.alpha1;
    m.alpha2[it->second] = al.alpha2;
  }
  // MacInnes scaling needs Cl- in the system and the database's K+ Cl- parameters (which need not
  // be in the system); without either the activities stay unscaled.
  if (data.macinnes) {
    bool have_kcl = false;
    for (const auto& p : data.parameters) {
      if (p.species.size() != 2 || p.kind > PitzerKind::kC0) continue;
      const bool kcl = (p.species[0] == "K+" && p.species[1] == "Cl-") || (p.species[0] == "Cl-" && p.species[1] == "K+");
      if (!kcl) continue;
      m.kcl[static_cast<std::size_t>(p.kind)] = p.a;
      have_kcl = true;
    }
    const auto cl = index.find("Cl-");
    if (have_kcl && cl != index.end()) m.macinnes_cl = cl->second;
  }
  // E-theta acts between every two ions of like sign and unequal charge, theta given or not
  // (PHREEQC adds such pairs too).
  if (m.etheta)
    for (int i = 0; i < ns; ++i)
      for (int j = i + 1; j < ns; ++j)
        if (sign_of(charge[i]) != 0 && sign_of(charge[i]) == sign_of(charge[j]) && charge[i] != charge[j])
          like_entry(i, j);
  return m;
}

void pitzer_coefficients(const PitzerModel& m, double T, PitzerCoefficients& c) {
  auto fill = [T](const std::vector<std::array<double, 6>>& a, std::vector<double>& out) {
    out.resize(a.size());
    for (std::size_t k = 0; k < a.size(); ++k) out[k] = at_temperature(a[k], T);
  };
  c.temperature = T;
  fill(m.b0, c.b0);
  fill(m.b1, c.b1);
  fill(m.b2, c.b2);
  fill(m.cphi, c.cphi);
  fill(m.theta, c.theta);
  fill(m.lambda, c.lambda);
  fill(m.zeta, c.zeta);
  fill(m.psi, c.psi);
  for (std::size_t k = 0; k < 4; ++k) c.kcl[k] = at_temperature(m.kcl[k], T);
}

void pitzer_pressure_terms(double T, double P, PitzerCoefficients& c) {
  const double patm = P / kAtmosphere;
  c.b_charge1 = c.b_charge2 = kB;
  if (!(patm > 1.0)) return;
  const double d1 = (7e-5 + 1.93e-9 * (T - 250.0) * (T - 250.0)) * patm;
  const double d2 = T > 263.0 ? 9.65e-10 * std::pow(T - 263.0, 2.773) * std::pow(patm, 0.623) : d1;
  c.b_charge1 = kB - std::min(d1, 0.2);
  c.b_charge2 = kB - std::min(d2, 0.2);
}

namespace {
// The Debye-Hueckel part of ln gamma per unit z^2, -A_phi (sqrt I/(1 + b sqrt I) + (2/b) ln(1 + b sqrt I))
// (= f'(I)/2 of the header's f at b).
double debye_hueckel_ln_gamma(double a_phi, double s, double b) {
  return -a_phi * (s / (1.0 + b * s) + 2.0 / b * std::log1p(b * s));
}
}  // namespace

double pitzer_activity(const PitzerModel& m, const PitzerCoefficients& c, double a_phi, const double* mol,
                       double* lng) {
  const int ns = static_cast<int>(m.z.size());
  double I = 0.0, Z = 0.0, sum_m = 0.0;
  for (int i = 0; i < ns; ++i) {
    lng[i] = 0.0;
    I += 0.5 * m.z[i] * m.z[i] * mol[i];
    Z += std::abs(m.z[i]) * mol[i];
    sum_m += mol[i];
  }
  const double s = std::sqrt(I);
  const bool charged = I > 1e-300;
  // Debye-Hueckel term f(I) and df/dI.
  double g = -a_phi * 4.0 * I / kB * std::log1p(kB * s);
  const double f_prime = -a_phi * 4.0 / kB * (std::log1p(kB * s) + 0.5 * kB * s / (1.0 + kB * s));
  double dg_di = f_prime;
  double dg_dz = 0.0;
  // Cation-anion: 2 B + Z C.
  for (std::size_t p = 0; p < m.ca_c.size(); ++p) {
    const int ic = m.ca_c[p], ia = m.ca_a[p];
    double B, Bp;
    b_terms(c.b0[p], c.b1[p], c.b2[p], m.alpha1[p], m.alpha2[p], s, B, Bp);
    const double C = c.cphi[p] / (2.0 * std::sqrt(std::abs(m.z[ic] * m.z[ia])));
    const double mm = mol[ic] * mol[ia], t = 2.0 * B + Z * C;
    g += mm * t;
    dg_di += 2.0 * mm * Bp;
    dg_dz += mm * C;
    lng[ic] += mol[ia] * t;
    lng[ia] += mol[ic] * t;
  }
  // Like-sign pairs: 2 Phi, Phi = theta + E-theta(I).
  for (std::size_t p = 0; p < m.th_i.size(); ++p) {
    const int i = m.th_i[p], j = m.th_j[p];
    double phi = c.theta[p], dphi = 0.0;
    if (m.etheta && charged && m.z[i] != m.z[j]) {
      const double zz = m.z[i] * m.z[j];
      const double xij = 6.0 * zz * a_phi * s, xii = 6.0 * m.z[i] * m.z[i] * a_phi * s,
                   xjj = 6.0 * m.z[j] * m.z[j] * a_phi * s;
      double jij, jpij, jii, jpii, jjj, jpjj;
      etheta_j(xij, jij, jpij);
      etheta_j(xii, jii, jpii);
      etheta_j(xjj, jjj, jpjj);
      const double et = zz / (4.0 * I) * (jij - 0.5 * jii - 0.5 * jjj);
      const double etp = -et / I + zz / (8.0 * I * I) * (xij * jpij - 0.5 * xii * jpii - 0.5 * xjj * jpjj);
      phi += et;
      dphi = etp;
    }
    const double mm = mol[i] * mol[j];
    g += 2.0 * mm * phi;
    dg_di += 2.0 * mm * dphi;
    lng[i] += 2.0 * mol[j] * phi;
    lng[j] += 2.0 * mol[i] * phi;
  }
  // Triples: psi (like, like, other) and zeta (neutral, cation, anion).
  auto triple = [&](int i, int j, int k, double v) {
    g += mol[i] * mol[j] * mol[k] * v;
    lng[i] += mol[j] * mol[k] * v;
    lng[j] += mol[i] * mol[k] * v;
    lng[k] += mol[i] * mol[j] * v;
  };
  for (std::size_t p = 0; p < m.ps_i.size(); ++p) triple(m.ps_i[p], m.ps_j[p], m.ps_k[p], c.psi[p]);
  for (std::size_t p = 0; p < m.ze_n.size(); ++p) triple(m.ze_n[p], m.ze_c[p], m.ze_a[p], c.zeta[p]);
  // Neutral species: 2 lambda m_n m_i, lambda m_n^2 for the species itself.
  for (std::size_t p = 0; p < m.la_n.size(); ++p) {
    const int n = m.la_n[p], i = m.la_i[p];
    const double v = c.lambda[p];
    if (n == i) {
      g += v * mol[n] * mol[n];
      lng[n] += 2.0 * v * mol[n];
    } else {
      g += 2.0 * v * mol[n] * mol[i];
      lng[n] += 2.0 * v * mol[i];
      lng[i] += 2.0 * v * mol[n];
    }
  }
  // Chain rule through I and Z, then the water activity from Gibbs-Duhem.
  double sum_ml = 0.0;
  for (int i = 0; i < ns; ++i) {
    lng[i] += 0.5 * m.z[i] * m.z[i] * dg_di + std::abs(m.z[i]) * dg_dz;
    sum_ml += mol[i] * lng[i];
  }
  const double ln_aw = -kWaterMolarMass * (sum_m - g + sum_ml);
  // PHREEQC's pressure term (pitzer_pressure_terms): the ions' Debye-Hueckel part at their b, after
  // a_w (which keeps b = 1.2). The KCl mean of the MacInnes scale takes b1 as Cl- does, so the
  // scale's shift does not move with it.
  double kcl_pressure = 0.0;
  if (charged && (c.b_charge1 != kB || c.b_charge2 != kB)) {
    const double f0 = 0.5 * f_prime;  // the Debye-Hueckel part at b = 1.2, already in every ln gamma
    const double d1 = debye_hueckel_ln_gamma(a_phi, s, c.b_charge1) - f0;
    const double d2 = debye_hueckel_ln_gamma(a_phi, s, c.b_charge2) - f0;
    for (int i = 0; i < ns; ++i) {
      const double az = std::abs(m.z[i]);
      if (az == 1.0) lng[i] += d1;
      else if (az == 2.0) lng[i] += 4.0 * d2;
    }
    kcl_pressure = d1;
  }
  if (m.macinnes_cl >= 0 && charged) {
    // ln gamma+-KCl in pure KCl at this ionic strength (alpha1 = 2: a 1-1 salt), then the shift.
    const double mk = I;
    double B, Bp;
    b_terms(c.kcl[0], c.kcl[1], c.kcl[2], 2.0, 12.0, s, B, Bp);
    const double ln_kcl = 0.5 * f_prime + kcl_pressure + 2.0 * mk * B + mk * mk * Bp + 1.5 * mk * mk * c.kcl[3];
    const double shift = lng[m.macinnes_cl] - ln_kcl;
    for (int i = 0; i < ns; ++i) lng[i] += m.z[i] * shift;
  }
  return ln_aw;
}

}  // namespace rd::chem
