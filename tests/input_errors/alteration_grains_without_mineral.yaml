# expect: prescribed.remove_grains
# expect: needs grain_mineral
scenario: alteration
sample: {shape: box, size: [0.5 mm, 0.5 mm, 0.5 mm]}
boundary: {path: oedometric, axial_stress: 2 MPa}
chemistry: {mode: prescribed}
prescribed: {remove_grains: true}
alteration: {duration: 10 s}
