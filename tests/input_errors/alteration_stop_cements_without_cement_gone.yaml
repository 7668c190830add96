# expect: alteration.stop_cements
# expect: set stop_when: cement_gone
scenario: alteration
sample: {shape: box, size: [0.5 mm, 0.5 mm, 0.5 mm]}
boundary: {path: oedometric, axial_stress: 2 MPa}
chemistry: {mode: prescribed}
prescribed: {bond_area_rate: 0.01 /s}
alteration: {duration: 10 s, stop_cements: [calcite]}
