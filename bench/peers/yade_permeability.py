# YADE FlowEngine (Chareyre et al. 2012) on a text packing: pore count, permeability and the time
# of the triangulation + flow solve, to run beside `reactdem permeability` on the same packing.
# Run: yade -n -x -j1 bench/peers/yade_permeability.py PACKDIR RESULT.json
# The walls are six boxes of zero thickness at the box.txt planes (FlowEngine's boundary ids
# 0..5 = xmin xmax ymin ymax zmin zmax); boundaryUseMaxMin off so the walls, not the grains'
# extremes, bound the sample; clampKValues off (its bounds suit metre-sized grains); pressure 1 kPa
# at zmin, 0 at zmax; viscosity 1e-3 Pa s; k = Q mu L / (A dP) with L and A of the box.
import json, os, sys, time

pack, result = sys.argv[1], sys.argv[2]
pts = [tuple(map(float, l.split())) for l in open(os.path.join(pack, 'packing.txt')) if l.strip() and not l.startswith('#')]
xlo, xhi, ylo, yhi, zlo, zhi = map(float, open(os.path.join(pack, 'box.txt')).read().split())
walls = aabbWalls([Vector3(xlo, ylo, zlo), Vector3(xhi, yhi, zhi)], thickness=0)
wallIds = O.bodies.append(walls)
O.bodies.append([sphere((x, y, z), r) for (x, y, z, r) in pts])
dp, mu = 1e3, 1e-3
flow = FlowEngine(dead=0, wallIds=wallIds, boundaryUseMaxMin=[0, 0, 0, 0, 0, 0], clampKValues=False,
                  bndCondIsPressure=[0, 0, 0, 0, 1, 1], bndCondValue=[0, 0, 0, 0, dp, 0], viscosity=mu,
                  permeabilityFactor=1.0, meshUpdateInterval=-1, defTolerance=-1, useSolver=3)
O.engines = [ForceResetter(), InsertionSortCollider([Bo1_Sphere_Aabb(), Bo1_Box_Aabb()]), flow, NewtonIntegrator(damping=0)]
O.dt = 1e-9
t0 = time.time()
O.step()
t1 = time.time()
q_in, q_out = flow.getBoundaryFlux(4), flow.getBoundaryFlux(5)
L, A = zhi - zlo, (xhi - xlo) * (yhi - ylo)
k = abs(q_in) * mu * L / (A * dp)
out = {"code": "YADE FlowEngine", "cells": flow.nCells(), "permeability_m2": k, "flux_in_m3_s": q_in, "flux_out_m3_s": q_out,
       "time_triangulation_and_solve_s": t1 - t0, "solver": "CHOLMOD (useSolver=3)"}
json.dump(out, open(result, 'w'), indent=2)
print(json.dumps(out, indent=2))
