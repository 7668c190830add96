# Opens OUT/run.xdmf (particle snapshots through time) with ParaView's XDMF 3 temporal reader and
# checks the number of time steps and that each has the particles as points (one vertex cell each)
# with radius.
# Usage: pvbatch check_run_xdmf.py OUT NSTEPS NPARTICLES_MIN
import sys
from paraview import simple
from paraview import servermanager

out, nsteps, nmin = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
src = simple.Xdmf3ReaderT(FileName=[out + "/run.xdmf"])
times = list(src.TimestepValues) if src.TimestepValues else []
assert len(times) == nsteps, (len(times), nsteps, times)
for t in (times[0], times[-1]):
    src.UpdatePipeline(t)
    data = servermanager.Fetch(src)
    while data.IsA("vtkMultiBlockDataSet"):
        data = data.GetBlock(0)
    assert data.GetNumberOfPoints() >= nmin, (t, data.GetNumberOfPoints(), nmin)
    # One vertex cell per particle: without the connectivity the Xdmf3 readers give 0 cells.
    assert data.GetNumberOfCells() == data.GetNumberOfPoints(), (t, data.GetNumberOfCells(), data.GetNumberOfPoints())
    pd = data.GetPointData()
    names = [pd.GetArrayName(i) for i in range(pd.GetNumberOfArrays())]
    assert "radius" in names, names
print("run.xdmf ok:", len(times), "time steps", times)
