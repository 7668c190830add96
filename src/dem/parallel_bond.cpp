// reactdem DEM: the parallel-bond law (Potyondy & Cundall 2004, section 2.2, eqs. 5-14); see
// parallel_bond.hpp for the equations.
#include "dem/parallel_bond.hpp"

#include <cmath>

#include "common/constants.hpp"

namespace rd::dem {

using Vec3 = Eigen::Vector3d;

double ParallelBondLaw::energy(const BondStore& b, Eigen::Index k, double Ri, double Rj) const {
  const BondSection s = section(b.radius[k]);
  const double knb = kn(Ri, Rj), ksb = knb / kn_kt;
  return b.fn[k] * b.fn[k] / (2.0 * knb * s.A) + b.fs.col(k).squaredNorm() / (2.0 * ksb * s.A) +
         b.mt[k] * b.mt[k] / (2.0 * ksb * s.J) + b.mb.col(k).squaredNorm() / (2.0 * knb * s.I);
}

void ParallelBondLaw::rescale(BondStore& b, Eigen::Index k, double radius) {
  const double s = radius / b.radius[k];
  b.fn[k] *= s * s;
  b.fs.col(k) *= s * s;
  b.mt[k] *= s * s * s * s;
  b.mb.col(k) *= s * s * s * s;
  b.radius[k] = radius;
}

std::pair<double, double> ParallelBondLaw::time_step_stiffness(double R, double Ri, double Rj, double r) const {
  const BondSection s = section(R);
  const double knb = kn(Ri, Rj);
  return {knb * s.A, knb * s.I + knb / kn_kt * s.A * r * r};
}

}  // namespace rd::dem
