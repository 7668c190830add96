# Diagnose the envelope of reactdem's bonded-particle model against the conventional triaxial
# peak strengths of Zigong sandstone (Zhang, Wu & Zhang 2020, IJRMMS 127, 104204; 22 tests,
# sigma_3 = 0-80 MPa; inputs/data/measured/README.md). The baseline zigong_bpm.yaml is calibrated
# to the UCS and the lowest confinement (zigong_calibration.yaml); the diagnosis shows what it gets
# wrong at higher confinement and which mechanism explains it, fitted on every other confining
# stress and scored on the others.
#   reactdem diagnose inputs/diagnose/triaxial_zigong.yaml --out out/diagnose_zigong
study: diagnose
baseline: zigong_bpm.yaml
measured:
  - {file: ../data/measured/triaxial_peaks_zigong_sandstone.csv, kind: triaxial, observables: [peak_deviatoric_stress_Pa]}
mechanisms: [friction, rolling_resistance, cement_weakening]
split: {method: alternate, by: [confining_stress_Pa]}
