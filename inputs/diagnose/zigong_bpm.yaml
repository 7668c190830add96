# The bonded-particle model of Zigong sandstone for the triaxial diagnosis
# (triaxial_zigong.yaml): a small bonded cylinder (about 170 grains, 0.35 x 0.7 mm, 50-100 um
# grains), stiff quartz-cemented grains, bond strengths calibrated by `reactdem calibrate
# zigong_calibration.yaml` to the mean UCS (108.2 MPa) and the mean peak deviatoric stress at
# sigma_3 = 10 MPa (172.9 MPa) of Zhang, Wu & Zhang (2020, IJRMMS 127, 104204;
# inputs/data/measured/triaxial_peaks_zigong_sandstone.csv). Calibrated 2026-12-17 (20 BOBYQA
# evaluations): UCS 109.9 MPa (+1.5 %), q_peak at 10 MPa 143.1 MPa (-17 %): no pair of strengths
# gives both, the model's envelope is already too flat at the lowest confinement. Nothing else was
# fitted: the grain friction is the usual 0.5 of BPMs (Potyondy & Cundall 2004), no rolling
# resistance. Strain rate 20 /s: the UCS test reaches an inertia number of 1.6e-3, above the
# quasi-static 1e-3 (GDR MiDi 2004); 12 /s would meet it at 1.7 times the cost of a diagnosis.
# The sample is small so that a diagnosis (hundreds of triaxial tests) runs in minutes; the
# paper-size sample would take hours (docs/diagnosis.md).
scenario: triaxial
title: Zigong sandstone BPM (calibrated to UCS and sigma_3 = 10 MPa)
seed: 7
dem:
  density: 2650 kg/m3
  density_scaling: 100
  local_damping: 0.7
  contact: {law: linear, E: 20 GPa, kn_kt: 2.5, friction: 0.5}
  bond: {lambda: 0.7, E: 20 GPa, kn_kt: 2.5, tensile_strength: 178.03 MPa, shear_strength: 240.52 MPa, gap_tolerance: 0.05}
sample:
  shape: cylinder
  diameter: 0.35 mm
  height: 0.7 mm
  segments_z: 3
  segments_theta: 8
  diameter_min: 50 um
  diameter_max: 100 um
  porosity: 0.39
  seating_stress: 0.5 MPa
test:
  confining_stresses: [0 MPa, 10 MPa, 40 MPa, 80 MPa]
  lateral: servo
  strain_rate: 20 /s
  strain_limit: 0.06
  stop_after_peak: 1.3
  history_interval: 200
output:
  snapshots: 2
