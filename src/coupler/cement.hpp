// reactdem coupler: solid volumes of cement and grains, and their inverses, for turning moles
// dissolved into new radii (DESIGN.md section 3, "Cement and grain geometry for dissolution").
// Bond cement is the contact-cement ring of radius Rb between the two spheres; its volume V(Rb)
// is the exact ring integral of pore::cement_ring (for small Rb, V = pi Rb^4 / (4 R*),
// 1/R* = 1/Ri + 1/Rj). dV/dRb = 2 pi Rb gap(Rb) >= 0 beyond the overlap circle, so V is monotone
// and the inverse is a bracketed root. Grains are spheres, V = 4/3 pi r^3.
#pragma once

namespace rd::coupler {

/// Ring volume (m^3) of cement radius `rb` (m) between spheres `ri`, `rj` (m) at centre distance `d` (m).
double cement_volume(double ri, double rj, double d, double rb);

/// The ring radius (m) in [overlap radius, rb_hi] whose volume is `volume` (m^3), at the same
/// geometry, by safeguarded Newton to 1e-15 relative in volume (or the last representable radius);
/// `volume` <= 0 gives the overlap-circle radius (no cement left), `volume` >= V(rb_hi) gives rb_hi.
double cement_radius_for_volume(double ri, double rj, double d, double volume, double rb_hi);

/// 4/3 pi r^3 (m^3).
double sphere_volume(double r);
/// Inverse of sphere_volume (m); 0 for volume <= 0.
double sphere_radius(double volume);

}  // namespace rd::coupler
