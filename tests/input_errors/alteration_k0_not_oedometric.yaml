# expect: boundary.initial_k0
# expect: applies to the oedometric path only
scenario: alteration
sample: {shape: box, size: [0.5 mm, 0.5 mm, 0.5 mm]}
boundary: {path: isotropic, axial_stress: 2 MPa, initial_k0: 0.2}
chemistry: {mode: prescribed}
prescribed: {bond_area_rate: 0.01 /s}
alteration: {duration: 10 s}
