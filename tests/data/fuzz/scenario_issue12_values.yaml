scenario: triaxial
seed: 3
dem:
  density: 2650 kg/m3
  density_scaling: 100
  contact: {law: linear, E: 1e308 GPa, kn_kt: 2.5, friction: 0.5}
  bond: {lambda: 0.5, tensile_strength: 10 MPa, shear_strength: 10 MPa}
sample: {shape: cylinder, diameter: 0.4 mm, height: 0.8 mm, segments_z: -3, segments_theta: 6}
test: {confining_stresses: [0.5 MPa, 3 MPa], strain_rate: 1e-300 /s, strain_limit: 0.03}
output: {snapshots: 2, plot: false}
