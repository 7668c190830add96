# The seed paper's sample (the 1.27 x 2.54 mm Entrada cylinder of about 7,900 grains, as
# unaltered_triaxial.yaml builds it) altered under oedometric load at reservoir conditions by
# computed chemistry: CO2-saturated 1 mol/kg NaCl brine with 0.01 mol/kg CH4 (50 C, 10 MPa) flows
# along the axis through the sample's pore network, dissolving the calcite cement (90 % of the
# bonds), the hematite cement (10 %; acid mechanism of Palandri & Kharaka 2004 and the reductive
# CH4 mechanism of inputs/chem/batch_mixed.yaml) and the pore-filling calcite grains (5 % of the
# grains, in the largest pores). Vertical stress 20 MPa, rigid lateral wall (zero lateral strain).
# Cost (bench/run_alteration_bench.sh --paper, 2 cores, bench/results/alteration_2026-12-18_7026bc4622ef.md):
# 48,515 pores, 33 s of chemistry per coupled step of 1-2.25 s (127 s before the Jacobian fix of
# docs/alteration.md): far beyond the 5-min target; not run in tests.
#   reactdem run inputs/entrada/alteration_oedometric.yaml --out out/entrada_alteration
scenario: alteration
title: Entrada sample, CO2 brine dissolving calcite and hematite cement and pore-filling calcite, oedometric
seed: 1
dem:
  density: 2650 kg/m3
  density_scaling: 1000
  local_damping: 0.7
  contact: {law: linear, E: 3 GPa, kn_kt: 2.5, friction: 0.5}
  bond:
    lambda: 0.5
    radius_rule: mean
    E: 3 GPa
    kn_kt: 2.5
    tensile_strength: 25 MPa
    shear_strength: 25 MPa
    gap_tolerance: 0.05
    cement_fractions: {calcite: 0.9, hematite: 0.1}
sample:
  shape: cylinder
  diameter: 1.27 mm
  height: 2.54 mm
  segments_z: 10
  segments_theta: 12
  distribution: uniform
  diameter_min: 50 um
  diameter_max: 100 um
  porosity: 0.39
  seating_stress: 0.5 MPa
  calcite_grain_fraction: 0.05
  calcite_placement: largest_pores
boundary:
  path: oedometric
  axial_stress: 20 MPa
chemistry:
  mode: computed
  database: builtin
  components: [Na, Cl, C, Ca, Fe(3), Fe(2), C(-4)]
brine:
  temperature: 50 degC
  pressure: 10 MPa
  molalities: {Na: 1, Cl: 1, C(-4): 0.01}
  co2_saturated: true
initial:
  temperature: 50 degC
  pressure: 10 MPa
  molalities: {Na: 1, Cl: 1, C(-4): 0.01}
  co2_saturated: true
  co2_fugacity: 0.1 atm
  equilibrate_with: [Calcite]
kinetics:
  minerals:
    - phase: Calcite
      moles: 1 mol
      area: 1 m2
      rate: {model: transition_state, preset: palandri_kharaka_calcite, pco2: fugacity_atm}
    - phase: Hematite
      moles: 1 mol
      area: 1 m2
      reactions:
        - name: acid_neutral
          rate: {preset: palandri_kharaka_hematite}
        - name: reductive
          reaction: "Fe2O3 + 0.25 CH4 + 3.5 H+ = 2 Fe+2 + 0.25 CO3-2 + 2.25 H2O"
          rate:
            model: transition_state
            affinity: {none: true}
            mechanisms:
              - {name: reductive_CH4, log10_k25: -9.0, activation_energy: 66.2 kJ/mol, activities: {CH4: 1}}
solver:
  # 1e-6: on computed_oedometric.yaml (30 s) the dissolved calcite moves by 4e-9 of itself from
  # rtol 1e-8, far below the split's ~7 % per coupled step, for 1.6x less chemistry time.
  rtol: 1e-6
  atol: 1e-20
network:
  axis: z
  surfaces:
    - {phase: Calcite, on: bonds, mineral: calcite}
    - {phase: Hematite, on: bonds, mineral: hematite}
    - {phase: Calcite, on: grains, mineral: calcite}
transport:
  pressure_drop: 2.5 Pa        # about 1 kPa/m along the 2.54 mm axis
  dispersivity: 50 um
  diffusion_coefficient: 1e-9
alteration:
  duration: 30 d
  stop_when: cement_gone
  stop_cements: [calcite]  # the carbonate cement; the hematite bonds (reductive rate ~1e-4 of calcite's) stay
  dt: 1 s
  max_radius_change: 0.02
output:
  snapshots: 6
