#!/usr/bin/env python3
"""effluent.png of a reactdem transport run: effluent Ca (and Fe) molality and pH against pore volumes.
Usage: plot_effluent.py OUT_DIR   (reads OUT_DIR/histories/effluent.csv)"""
import csv
import os
import sys

from plot_chem import molalities_and_ph

out = sys.argv[1]
rows = list(csv.DictReader(open(os.path.join(out, "histories", "effluent.csv"))))
molalities_and_ph(rows, [float(r["pore_volumes"]) for r in rows], "pore volumes injected", "effluent of the column",
                  os.path.join(out, "effluent.png"), legend="center right")
