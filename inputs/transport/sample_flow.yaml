# CO2-saturated brine through the seed paper's sample (the 1.27 x 2.54 mm Entrada cylinder of about
# 7,900 grains built by ../entrada/unaltered_triaxial.yaml, calcite cement on every bond): its pore
# network, permeability along the axis, and 5 pore volumes of reactive flow dissolving the bond
# cement at the rate each pore's brine gives it (Palandri & Kharaka 2004 calcite, P_CO2 as
# fugacity in atm). Inlet: 1 mol/kg NaCl brine saturated with CO2 at 50 C and 10 MPa; the pores
# start with calcite-equilibrated brine (CO2(g) at 0.1 atm). Outputs: summary.json
# (permeability_m2, pores, throats, porosity, dissolved_Calcite_mol, mass balance, costs),
# histories/effluent.csv, run.h5 (/pores fields, /bonds/dissolved_Calcite_mol) with pores.xdmf.
# Run: reactdem run inputs/transport/sample_flow.yaml --out out/sample_flow   (builds the sample first)
scenario: transport
title: CO2-saturated brine through the Entrada sample
chemistry:
  database: builtin
  components: [Na, Cl, C, Ca]
brine:
  temperature: 50 degC
  pressure: 10 MPa
  molalities: {Na: 1, Cl: 1}
  co2_saturated: true
initial:
  temperature: 50 degC
  pressure: 10 MPa
  molalities: {Na: 1, Cl: 1}
  co2_saturated: true
  co2_fugacity: 0.1 atm
  equilibrate_with: [Calcite]
kinetics:                    # the rate law; amounts and areas come from the network's surfaces
  minerals:
    - phase: Calcite
      moles: 1 mol
      area: 1 m2
      rate: {model: transition_state, preset: palandri_kharaka_calcite, pco2: fugacity_atm}
solver:
  # 1e-4: from a saved sample, 5 pore volumes (split source) take 27.6 s of transport instead of
  # 35.2 s at 1e-5 on 2 cores (AMD EPYC, 2026-12-24). Against rtol 1e-8 the dissolved calcite moves
  # by 6.6e-7 of itself (1e-5: 2.1e-7), the effluent Ca by at most 1.3e-5 and the pH by 5.9e-6 over
  # the history (1e-5: 1.7e-6, 7.4e-7), each bond's dissolved calcite by at most 1.2e-4 (1e-5:
  # 1.3e-5; bonds above 1e-3 of the largest). Under split lie: dissolved calcite
  # 4.9e-7, effluent Ca 6.6e-6, pH 3.0e-6, each bond 3.4e-4, at 58.5 CVODE steps per pore-step
  # against 165 at 1e-8. All far below the split's first-order error (3.7 % between lie and source
  # at these half-pore-volume steps, docs/pore_network.md).
  rtol: 1e-4
  atol: 1e-20                # per 1 kg of brine; scaled to each pore's water
network:
  kind: sample
  build: ../entrada/unaltered_triaxial.yaml   # or file: a sample.h5 or a text packing
  axis: z
  surfaces:
    - {phase: Calcite, on: bonds, mineral: calcite}   # molar volume from the database's -Vm
transport:
  pressure_drop: 1 kPa
  pore_volumes: 5
  steps: 10
  dispersivity: 50 um
  diffusion_coefficient: 1e-9   # m2/s
  # source: the step's transport is a source spread over the step while the pores react, so CVODE
  # never resolves the relaxation of a closed pore of fresh inflow (docs/pore_network.md). On a
  # network it converges to Lie's limit (ComputedAlteration.TheSourceSplitConvergesToLiesLimitWith
  # FewerSteps); at these half-pore-volume steps the two differ by 3.7 % in dissolved calcite over
  # 5 pore volumes, and over the first pore volume lie is 17 % and source 21 % below source at 32
  # steps (2026-12-24, rtol 1e-4). Source costs 25 s of transport against lie's 60 s (2 cores).
  # `lie` is PHREEQC's shift-then-react, the posing of the column (column_kin.yaml).
  split: source
output:
  plot: true
