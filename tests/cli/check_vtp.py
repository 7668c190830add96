# Opens OUT/<specimen>.pvd (the VTK particle dumps of output.vtp) with ParaView and checks its time
# steps (increasing) and, at the first and last, one vertex cell per particle with radius,
# velocity and mineral arrays.
# Usage: pvbatch check_vtp.py OUT SPECIMEN NSTEPS
import sys
from paraview import simple
from paraview import servermanager

out, specimen, nsteps = sys.argv[1], sys.argv[2], int(sys.argv[3])
src = simple.PVDReader(FileName=f"{out}/{specimen}.pvd")
times = list(src.TimestepValues) if src.TimestepValues else []
assert len(times) == nsteps and all(b > a for a, b in zip(times, times[1:])), (times, nsteps)
for t in (times[0], times[-1]):
    src.UpdatePipeline(t)
    d = servermanager.Fetch(src)
    assert d.GetNumberOfPoints() > 0 and d.GetNumberOfCells() == d.GetNumberOfPoints(), (t, d.GetNumberOfPoints())
    pd = d.GetPointData()
    names = [pd.GetArrayName(i) for i in range(pd.GetNumberOfArrays())]
    assert {"radius", "velocity", "mineral"} <= set(names), names
print("vtp ok:", len(times), "time steps")
