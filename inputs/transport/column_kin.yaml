# The PHREEQC TRANSPORT column with kinetic calcite, posed as PHREEQC poses it
# (tests/data/reference/phreeqc/cases/col_kin.pqi): 20 cells x 1 cm, 1 kg
# of water each, 60 s per shift, 100 shifts (5 pore volumes), dispersivity 2 mm, De 1e-9 m2/s,
# -correct_disp true, flux boundaries. CO2-saturated 1 mol/kg NaCl brine at 50 C and 10 MPa flows
# into cells of calcite-equilibrated brine (CO2(g) at SI -1) holding 10 mol of kinetic calcite with
# A = 1e-3 m2 per cell (Palandri & Kharaka 2004, P_CO2 as fugacity in atm, as PHREEQC's SR("CO2(g)")).
# Run: reactdem run inputs/transport/column_kin.yaml --out out/column_kin
scenario: transport
title: PHREEQC kinetic calcite column (col_kin.pqi)
chemistry:
  database: builtin
  components: [Na, Cl, C, Ca]
brine:                       # the inflowing solution (PHREEQC's SOLUTION 0 with GAS_PHASE 99)
  temperature: 50 degC
  pressure: 10 MPa
  molalities: {Na: 1, Cl: 1}
  co2_saturated: true
initial:                     # the solution in the cells (PHREEQC's SOLUTION 100)
  temperature: 50 degC
  pressure: 10 MPa
  molalities: {Na: 1, Cl: 1}
  co2_saturated: true
  co2_fugacity: 0.1 atm      # CO2(g) at SI -1
  equilibrate_with: [Calcite]
kinetics:                    # per cell
  minerals:
    - phase: Calcite
      moles: 10 mol
      area_model: constant
      area: 1e-3 m2
      rate:
        model: transition_state
        preset: palandri_kharaka_calcite
        pco2: fugacity_atm
solver:
  # rtol 1e-5: the effluent history equals rtol 1e-9's to 7e-7 relative in Ca and 3e-7 in pH, at
  # 21.7 instead of 48.2 CVODE steps per cell-step (ReactiveTransport.PhreeqcKineticCalciteColumn,
  # bench/run_pore_bench.sh).
  rtol: 1e-5
  atol: 1e-15
network:
  kind: chain
  cells: 20
  length: 1 cm
  water_per_cell: 1 kg
transport:
  time_per_shift: 60 s
  shifts: 100
  dispersivity: 2 mm
  diffusion_coefficient: 1e-9   # m2/s
  correct_dispersion: true
  # lie: shift (and mix), then react over the shift's time, as PHREEQC's TRANSPORT does; the plateau
  # lies 0.25 % below PHREEQC's, against 0.62 % for strang and 1.12 % for source.
  split: lie
output:
  profiles_at: [10 min, 30 min, 100 min]   # profiles along the column (and at the end)
  plot: true
