#!/usr/bin/env python3
"""kinetics.png of a reactdem batch run: Ca (and Fe) molality and pH against log time.
Usage: plot_kinetics.py OUT_DIR   (reads OUT_DIR/histories/kinetics.csv)"""
import csv
import os
import sys

from plot_chem import molalities_and_ph

out = sys.argv[1]
rows = list(csv.DictReader(open(os.path.join(out, "histories", "kinetics.csv"))))
sel = [r for r in rows if float(r["t_s"]) > 0]
molalities_and_ph(sel, [float(r["t_s"]) for r in sel], "time (s)", "batch kinetics", os.path.join(out, "kinetics.png"),
                  logx=True, logy=True)
