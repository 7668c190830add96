# expect: prescribed.zone.to
# expect: from < to
scenario: alteration
sample: {shape: box, size: [0.5 mm, 0.5 mm, 0.5 mm]}
boundary: {path: oedometric, axial_stress: 2 MPa}
chemistry: {mode: prescribed}
prescribed: {bond_area_rate: 0.01 /s, zone: {axis: z, from: 0.6, to: 0.4}}
alteration: {duration: 10 s}
