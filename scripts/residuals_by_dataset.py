#!/usr/bin/env python3
"""Per data set and observable of a diagnosis: the mean absolute relative deviation and the mean
relative deviation (bias) of the baseline, of the named cause fitted on every point (`extended`)
and of the same fitted without the point's fold (`held_out`), from the diagnosis' residuals.csv.

Usage: scripts/residuals_by_dataset.py DIR/residuals.csv [--markdown]

Relative deviations are model/measured - 1, in per cent (meant for molality observables such as
co2_molality; pH is better read as a difference); a point without a held-out value (no
named cause and no candidate shown) leaves that column empty.
"""
import csv
import sys


def main(argv):
    if len(argv) < 2 or argv[1] in ("-h", "--help"):
        print(__doc__.strip())
        return 0 if len(argv) >= 2 else 2
    path, markdown = argv[1], "--markdown" in argv[2:]
    try:
        with open(path, newline="") as f:
            rows = list(csv.DictReader(f))
    except OSError as e:
        print(f"residuals_by_dataset: {path}: {e.strerror}", file=sys.stderr)
        return 2
    need = {"dataset", "observable", "measured", "baseline", "extended", "held_out"}
    if not rows or not need <= set(rows[0]):
        print(f"residuals_by_dataset: {path}: not a diagnosis residuals.csv (needs columns {sorted(need)})",
              file=sys.stderr)
        return 2
    groups = {}
    for r in rows:
        groups.setdefault((r["dataset"], r["observable"]), []).append(r)
    cols = ("baseline", "extended", "held_out")
    out = []
    for (ds, obs), rs in groups.items():
        line = [ds, obs, str(len(rs))]
        for c in cols:
            d = [float(r[c]) / float(r["measured"]) - 1.0 for r in rs if r[c] != "" and float(r["measured"]) != 0.0]
            if len(d) < len(rs):
                line.append("")
                continue
            mad = 100.0 * sum(abs(x) for x in d) / len(d)
            bias = 100.0 * sum(d) / len(d)
            line.append(f"{mad:.2f} % ({bias:+.2f})")
        out.append(line)
    head = ["dataset", "observable", "points", "baseline MAD (bias)", "extended MAD (bias)", "held-out MAD (bias)"]
    if markdown:
        print("| " + " | ".join(head) + " |")
        print("|" + "---|" * len(head))
        for line in out:
            print("| " + " | ".join(line) + " |")
    else:
        print(",".join(head))
        for line in out:
            print(",".join(line))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
