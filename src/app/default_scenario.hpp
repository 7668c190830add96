// reactdem: the embedded default scenario (`reactdem run` without a file): a small bonded
// cylinder (0.5 mm x 1.0 mm, grains 50-100 um, about 500 grains) consolidated to 1 MPa and
// compressed between platens at constant strain rate with the lateral servo holding 1 MPa.
#pragma once

namespace rd::app {

inline constexpr const char* kDefaultScenario = R"(# reactdem embedded default scenario
scenario: compression
title: small bonded sample compressed between platens
seed: 20261212
dem:
  density: 2650 kg/m3
  local_damping: 0.7
  density_scaling: 100     # quasi-static: inertia number is reported in the summary
  time_step_safety: 0.5
  contact: {law: linear, E: 1 GPa, kn_kt: 2.5, friction: 0.5}
  bond:
    lambda: 0.5
    radius_rule: mean
    E: 1 GPa
    kn_kt: 2.5
    tensile_strength: 10 MPa
    shear_strength: 10 MPa
    gap_tolerance: 0.05
sample:
  shape: cylinder
  diameter: 0.5 mm
  height: 1.0 mm
  segments_z: 4
  segments_theta: 8
  diameter_min: 50 um
  diameter_max: 100 um
  porosity: 0.39
  seating_stress: 0.5 MPa
test:
  confining_stress: 1 MPa
  lateral: servo
  strain_rate: 20 /s
  strain_limit: 0.03
  history_interval: 200
output:
  snapshots: 4
)";

}  // namespace rd::app
