# Calibrates the bond strengths of zigong_bpm.yaml to the mean UCS and the mean peak deviatoric
# stress at sigma_3 = 10 MPa of Zigong sandstone (Zhang, Wu & Zhang 2020; the means of the 5 and
# 2 specimens of inputs/data/measured/triaxial_peaks_zigong_sandstone.csv).
#   reactdem calibrate inputs/diagnose/zigong_calibration.yaml --out out/zigong_calibration
scenario: zigong_bpm.yaml
set:
  test.confining_stresses: [0 MPa, 10 MPa]
parameters:
  - {key: dem.bond.tensile_strength, unit: MPa, min: 50, max: 600, start: 200}
  - {key: dem.bond.shear_strength, unit: MPa, min: 50, max: 600, start: 200}
targets:
  peak_deviatoric_stress: [108.2 MPa, 172.85 MPa]
optimizer: {algorithm: bobyqa, max_evaluations: 20, relative_tolerance: 1e-3}
