# Opens OUT/particles.xdmf and OUT/bonds.xdmf with both of ParaView's XDMF 3 readers (temporal and
# spatial) and checks every time step: particles as one vertex cell each, bonds on the same points,
# never an empty grid (a duplicate time gave one), never the two merged (Xdmf3ReaderS merged the
# collections of one file).
# Usage: pvbatch check_split_xdmf.py OUT NSTEPS NPARTICLES_MIN
import sys
from paraview import simple

out, nsteps, nmin = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
for reader in ("Xdmf3ReaderT", "Xdmf3ReaderS"):
    counts = {}
    for kind in ("particles", "bonds"):
        src = getattr(simple, reader)(FileName=[out + "/" + kind + ".xdmf"])
        times = list(src.TimestepValues) if src.TimestepValues else []
        assert len(times) == nsteps, (reader, kind, len(times), nsteps)
        counts[kind] = []
        for t in times:
            src.UpdatePipeline(t)
            info = src.GetDataInformation()
            counts[kind].append((info.GetNumberOfPoints(), info.GetNumberOfCells()))
    for (pp, pc), (bp, bc) in zip(counts["particles"], counts["bonds"]):
        assert pp >= nmin and pc == pp, (reader, pp, pc)
        assert bp == pp, (reader, "bonds on other points", bp, pp)
    print(reader, "ok:", counts)
