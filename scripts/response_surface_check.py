#!/usr/bin/env python3
"""How well a polynomial response surface through a coarse scan recovers a hidden mechanics
parameter from four noisy triaxial peaks (docs/diagnosis.md, "Response surface").

The model is the 15-value sweep of docs/studies/data/triaxial_mechanics_sweep.csv (the peaks of
the triaxial diagnosis test sample, linear between the swept values). For each mechanism, scan
size and degree: 300 hidden parameters drawn uniformly in the inner 90 % of the unit cube, the
four peaks there times (1 + 0.05 N(0, 1)) (5 % noise, the scatter of rock-strength replicates),
sigma = 5 % of the measured value; the parameter is the minimum of the surface's chi2 on a grid
of 2001 points, its sigma the Gauss-Newton one from the surface's slope. Prints the fraction of
draws off by more than 4 and by more than 2 sigma (a Gaussian: 6e-5 and 0.046) and the median
|error|/sigma (a Gaussian: 0.674).

Usage: python3 scripts/response_surface_check.py [docs/studies/data/triaxial_mechanics_sweep.csv]
"""
import sys

import numpy as np

BOUNDS = {"friction": (0.1, 1.0), "rolling_resistance": (0.0, 0.5), "cement_weakening": (0.2, 1.0)}


def read_sweep(path):
    sweep = {}
    with open(path) as f:
        lines = [l for l in f if not l.startswith("#")]
    for line in lines[1:]:
        cells = line.strip().split(",")
        sweep.setdefault(cells[0], []).append([float(c) for c in cells[1:]])
    return {m: np.array(v) for m, v in sweep.items()}


def main():
    path = sys.argv[1] if len(sys.argv) > 1 else "docs/studies/data/triaxial_mechanics_sweep.csv"
    sweep = read_sweep(path)
    rng = np.random.default_rng(1)
    print("mechanism            scan degree  beyond_4_sigma  beyond_2_sigma  median_z")
    for mech, rows in sweep.items():
        lo, hi = BOUNDS[mech]
        u_swept = (rows[:, 0] - lo) / (hi - lo)
        peaks = rows[:, 1:]

        def model(u):
            return np.array([np.interp(u, u_swept, peaks[:, j]) for j in range(peaks.shape[1])])

        for scan in (5, 7, 9):
            for degree in (1, 2, 3):
                if degree + 2 > scan:
                    continue
                design = (np.arange(scan) + 0.5) / scan
                values = np.array([model(u) for u in design])
                coef = [np.polyfit(design - 0.5, values[:, j], degree) for j in range(values.shape[1])]

                def surface(u):
                    return np.array([np.polyval(c, u - 0.5) for c in coef])

                grid = np.linspace(0.0, 1.0, 2001)
                table = np.array([surface(u) for u in grid])
                z = []
                for _ in range(300):
                    hidden = rng.uniform(0.05, 0.95)
                    measured = model(hidden) * (1.0 + 0.05 * rng.standard_normal(values.shape[1]))
                    sigma = 0.05 * measured
                    chi2 = (((table - measured) / sigma) ** 2).sum(axis=1)
                    best = grid[int(np.argmin(chi2))]
                    h = 1e-4
                    a, b = max(best - h, 0.0), min(best + h, 1.0)
                    slope = (surface(b) - surface(a)) / (b - a) / sigma
                    s = 1.0 / np.sqrt((slope**2).sum()) if (slope**2).sum() > 0 else np.inf
                    z.append(abs(best - hidden) / s)
                z = np.array(z)
                print(f"{mech:20s} {scan:4d} {degree:6d}  {np.mean(z > 4):14.3f}  {np.mean(z > 2):14.3f}  {np.median(z):8.2f}")


if __name__ == "__main__":
    main()
