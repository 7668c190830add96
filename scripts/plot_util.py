"""Shared by the plot scripts: a reactdem history CSV as columns, and an atomic PNG write."""
import csv
import math
import os


def read_history(path):
    """{column: [float]} from a reactdem CSV (empty cells and nan as NaN); {} when it has no rows."""
    def num(v):
        try:
            return float(v)
        except ValueError:
            return math.nan

    with open(path) as f:
        rows = list(csv.DictReader(f))
    return {k: [num(r[k]) for r in rows] for k in rows[0]} if rows else {}


def save_png(fig, path, dpi=110):
    """Writes the figure to a temporary file beside `path`, then renames it (no half-written PNG)."""
    tmp = os.path.join(os.path.dirname(path), "." + os.path.basename(path) + ".tmp")
    fig.savefig(tmp, dpi=dpi, format="png")
    os.replace(tmp, path)
