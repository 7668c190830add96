"""Shared by plot_kinetics.py and plot_effluent.py: dissolved Ca, Fe, Mg (mol/kg water) and pH
against one x column of a reactdem history, written atomically to a PNG."""
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def molalities_and_ph(rows, x, xlabel, title, png, logx=False, logy=False, legend="upper left"):
    """rows: csv.DictReader rows; x: the x values, one per row."""
    fig, ax = plt.subplots(figsize=(7, 4.5))
    for col, style in (("Ca_molal", "-"), ("Fe_molal", "--"), ("Mg_molal", ":")):
        if col in rows[0]:
            y = [float(r[col]) for r in rows]
            if max(y) > 1e-20:
                ax.plot(x, y, style, label=col.replace("_molal", " (mol/kgw)"))
    if logx:
        ax.set_xscale("log")
    if logy:
        ax.set_yscale("log")
    ax.set_xlabel(xlabel)
    ax.set_ylabel("dissolved (mol/kg water)")
    ax2 = ax.twinx()
    ax2.plot(x, [float(r["pH"]) for r in rows], "k-", lw=1, label="pH")
    ax2.set_ylabel("pH")
    h1, l1 = ax.get_legend_handles_labels()
    h2, l2 = ax2.get_legend_handles_labels()
    ax.legend(h1 + h2, l1 + l2, loc=legend)
    ax.set_title(title)
    fig.tight_layout()
    tmp = png + ".tmp.png"
    fig.savefig(tmp, dpi=120)
    os.replace(tmp, png)
