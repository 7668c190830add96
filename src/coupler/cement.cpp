#include "coupler/cement.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "pore/geometry.hpp"

namespace rd::coupler {

double cement_volume(double ri, double rj, double d, double rb) { return pore::cement_ring(ri, rj, d, rb).volume; }

double cement_radius_for_volume(double ri, double rj, double d, double volume, double rb_hi) {
  double lo = std::min(pore::sphere_overlap(ri, rj, d).radius, rb_hi);
  double hi = std::min(rb_hi, std::min(ri, rj));
  if (volume <= 0.0 || hi <= lo) return lo;
  if (volume >= cement_volume(ri, rj, d, hi)) return rb_hi;
  // Safeguarded Newton: dV/dRb is the ring's free surface 2 pi Rb gap(Rb) (its wetted area); a
  // step leaving the bracket bisects instead. Stops at the last representable bracket or when V
  // matches to 1e-15 relative.
  double x = hi;
  for (int it = 0; it < 200; ++it) {
    const pore::CementRing c = pore::cement_ring(ri, rj, d, x);
    const double f = c.volume - volume;
    if (std::fabs(f) <= 1e-15 * volume) return x;
    (f < 0.0 ? lo : hi) = x;
    double next = c.wetted_area > 0.0 ? x - f / c.wetted_area : 0.5 * (lo + hi);
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    if (next == x || next <= lo || next >= hi) break;
    x = next;
  }
  return x;
}

double sphere_volume(double r) { return 4.0 / 3.0 * std::numbers::pi * r * r * r; }

double sphere_radius(double volume) { return volume > 0.0 ? std::cbrt(volume * 3.0 / (4.0 * std::numbers::pi)) : 0.0; }

}  // namespace rd::coupler
