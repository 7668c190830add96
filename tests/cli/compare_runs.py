#!/usr/bin/env python3
"""Compares two reactdem run folders bit for bit: every history CSV byte for byte, every dataset
and attribute of run.h5 (the provenance, which names the process, excepted), and summary.json
with its wall times, thread counts, resume count and provenance left out. Exit 0 when equal;
otherwise each difference on stderr and exit 1.
Usage: compare_runs.py DIR_A DIR_B [NAME ...]: NAMEs are further summary keys and run.h5 items
to leave out (e.g. config effective_config sample, for runs whose scenarios differ only there)."""
import json
import sys
from pathlib import Path

import h5py
import numpy as np

SKIP_KEYS = {"wall_time_s", "threads", "resumes", "provenance"}


def strip(obj):
    if isinstance(obj, dict):
        return {k: strip(v) for k, v in obj.items() if k not in SKIP_KEYS}
    if isinstance(obj, list):
        return [strip(v) for v in obj]
    return obj


def h5_items(path):
    out = {}
    with h5py.File(path, "r") as f:
        def visit(name, obj):
            if name == "provenance":
                return
            for k, v in obj.attrs.items():
                out[f"{name}@{k}"] = np.asarray(v).tobytes() if not isinstance(v, (str, bytes)) else v
            if isinstance(obj, h5py.Dataset):
                out[name] = obj[()].tobytes() if obj.dtype.kind != "O" and obj.shape != () else obj[()]
        f.visititems(visit)
        for k, v in f.attrs.items():
            if k != "git_commit":
                out[f"/@{k}"] = v
    return out


def main():
    a, b = Path(sys.argv[1]), Path(sys.argv[2])
    skip = set(sys.argv[3:])
    SKIP_KEYS.update(skip)
    diffs = []
    csv_a = sorted(p.name for p in (a / "histories").glob("*.csv"))
    csv_b = sorted(p.name for p in (b / "histories").glob("*.csv"))
    if csv_a != csv_b:
        diffs.append(f"history files differ: {csv_a} vs {csv_b}")
    for name in csv_a:
        if name in csv_b and (a / "histories" / name).read_bytes() != (b / "histories" / name).read_bytes():
            diffs.append(f"histories/{name} differs")
    ia, ib = h5_items(a / "run.h5"), h5_items(b / "run.h5")
    for k in sorted(set(ia) | set(ib)):
        if k in skip:
            continue
        if k not in ia or k not in ib:
            diffs.append(f"run.h5 {k} only in {'A' if k in ia else 'B'}")
        elif ia[k] != ib[k]:
            diffs.append(f"run.h5 {k} differs")
    sa = strip(json.loads((a / "summary.json").read_text()))
    sb = strip(json.loads((b / "summary.json").read_text()))
    if sa != sb:
        for k in sorted(set(sa) | set(sb)):
            if sa.get(k) != sb.get(k):
                diffs.append(f"summary.json '{k}' differs")
    for d in diffs:
        print(f"compare_runs: {d}", file=sys.stderr)
    print(f"compare_runs: {len(ia)} run.h5 items, {len(csv_a)} histories compared; {len(diffs)} differences")
    return 1 if diffs else 0


if __name__ == "__main__":
    sys.exit(main())
