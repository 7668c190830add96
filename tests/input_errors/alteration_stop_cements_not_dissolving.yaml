# expect: alteration.stop_cements
# expect: cement 'hematite' does not dissolve in this scenario (the dissolving cements: calcite)
scenario: alteration
sample: {shape: box, size: [0.5 mm, 0.5 mm, 0.5 mm]}
boundary: {path: oedometric, axial_stress: 2 MPa}
chemistry: {mode: prescribed}
prescribed: {bond_area_rate: 0.01 /s, cements: [calcite]}
alteration: {duration: 10 s, stop_when: cement_gone, stop_cements: [hematite]}
