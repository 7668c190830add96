# Opens the XDMF files of a multi-specimen run (a triaxial series) with both of ParaView's XDMF 3
# readers and checks, per specimen: its own time series (<specimen>_particles.xdmf) with strictly
# increasing times (two specimens never share one collection), one vertex cell per particle, and
# the boundary in <specimen>_walls.xdmf as quadrilaterals (4 points each) with a stress array.
# Usage: pvbatch check_series_xdmf.py OUT SPECIMEN [SPECIMEN ...]
import sys
from paraview import simple
from paraview import servermanager


def leaf(data):
    while data.IsA("vtkMultiBlockDataSet"):
        data = data.GetBlock(0)
    return data


out, specimens = sys.argv[1], sys.argv[2:]
for sp in specimens:
    for reader in ("Xdmf3ReaderT", "Xdmf3ReaderS"):
        src = getattr(simple, reader)(FileName=[f"{out}/{sp}_particles.xdmf"])
        times = list(src.TimestepValues) if src.TimestepValues else []
        assert len(times) >= 2, (sp, reader, times)
        assert all(b > a for a, b in zip(times, times[1:])), (sp, reader, "times not increasing", times)
        walls = getattr(simple, reader)(FileName=[f"{out}/{sp}_walls.xdmf"])
        assert list(walls.TimestepValues) == times, (sp, reader, "walls at other times")
        for t in (times[0], times[-1]):
            src.UpdatePipeline(t)
            p = leaf(servermanager.Fetch(src))
            assert p.GetNumberOfPoints() > 0 and p.GetNumberOfCells() == p.GetNumberOfPoints(), (sp, reader, t)
            walls.UpdatePipeline(t)
            w = leaf(servermanager.Fetch(walls))
            assert w.GetNumberOfCells() >= 3 and w.GetNumberOfPoints() == 4 * w.GetNumberOfCells(), (
                sp, reader, t, w.GetNumberOfCells(), w.GetNumberOfPoints())
            cd = w.GetCellData()
            names = [cd.GetArrayName(i) for i in range(cd.GetNumberOfArrays())]
            assert "stress" in names and "kind" in names, names
        print(sp, reader, "ok:", len(times), "times", times[0], "..", times[-1])
print("series xdmf ok")
