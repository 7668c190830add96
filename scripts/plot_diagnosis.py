#!/usr/bin/env python3
"""diagnosis.png of `reactdem diagnose`: every observable against its x axis (time for batch
data, column effluents and alteration histories, pressure for solubility data, the confining stress for triaxial
peaks), measured points with their sigma, the baseline and the model
extended by the named cause (or the best candidate); below each, the residuals in units of sigma
before and after. Usage: plot_diagnosis.py OUT_DIR"""
import json
import math
import os
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt

from plot_util import read_history, save_png


def plot_triaxial(out, h, d, obs_col):
    """Peak stress against the confining stress: measured (with sigma), baseline, extended."""
    observables = sorted(set(obs_col))
    cause = d["named_cause"] or "best candidate (not significant)"
    fig, axes = plt.subplots(2, len(observables), figsize=(5.6 * len(observables), 7.2), squeeze=False,
                             gridspec_kw={"height_ratios": [3, 1.4]})
    for j, ob in enumerate(observables):
        top, bottom = axes[0][j], axes[1][j]
        idx = sorted((i for i in range(len(obs_col)) if obs_col[i] == ob), key=lambda i: h["confining_stress_Pa"][i])
        x = [h["confining_stress_Pa"][i] / 1e6 for i in idx]
        top.errorbar(x, [h["measured"][i] / 1e6 for i in idx], yerr=[h["sigma"][i] / 1e6 for i in idx], fmt="o",
                     ms=3.5, color="k", alpha=0.8, label="measured")
        # One model value per confining stress.
        xs = sorted(set(x))
        first = [next(i for i in idx if h["confining_stress_Pa"][i] / 1e6 == v) for v in xs]
        top.plot(xs, [h["baseline"][i] / 1e6 for i in first], "--", color="C0", lw=1.4, label="baseline")
        ext = [h["extended"][i] for i in first]
        if not all(math.isnan(v) for v in ext):
            top.plot(xs, [v / 1e6 for v in ext], "-", color="C3", lw=1.6, label="extended: " + cause)
        bottom.plot(x, [(h["baseline"][i] - h["measured"][i]) / h["sigma"][i] for i in idx], "x", color="C0",
                    ms=4, label="baseline")
        if not all(math.isnan(h["extended"][i]) for i in idx):
            bottom.plot(x, [(h["extended"][i] - h["measured"][i]) / h["sigma"][i] for i in idx], "o", color="C3",
                        ms=3, mfc="none", label="extended")
        for ax in (top, bottom):
            ax.grid(alpha=0.3)
        top.set_ylabel(ob.replace("_Pa", " (MPa)").replace("_", " "))
        top.set_title(ob)
        top.legend(fontsize=7, loc="best")
        bottom.axhline(0, color="k", lw=0.8)
        bottom.set_xlabel("confining stress sigma_3 (MPa)")
        bottom.set_ylabel("(model - measured) / sigma")
        bottom.legend(fontsize=7, loc="best")
    fig.suptitle("{}: {}".format(os.path.basename(d["study"]), d["verdict"]), fontsize=9, wrap=True)
    fig.tight_layout()
    save_png(fig, os.path.join(out, "diagnosis.png"))


def main(out):
    h = read_history(os.path.join(out, "residuals.csv"))
    with open(os.path.join(out, "diagnosis.json")) as f:
        d = json.load(f)
    if not h:
        return
    with open(os.path.join(out, "residuals.csv")) as f:
        obs_col = [line.split(",")[2] for line in f.read().splitlines()[1:]]
    if d["kind"] == "triaxial":
        plot_triaxial(out, h, d, obs_col)
        return
    batch = d["kind"] in ("batch", "column", "alteration")  # time series
    xname = "t_s" if batch else "pressure_Pa"

    def temp_of(i):  # None where the data hold no temperature (NaN cells would never compare equal)
        v = h["temperature_K"][i]
        return None if math.isnan(v) else v
    observables = sorted(set(obs_col))
    cause = d["named_cause"] or "best candidate (not significant)"
    # One colour per data set (batch) or per brine (solubility: its salt columns, e.g. "3 m NaCl + 1 m Na2SO4").
    salts = [(c, name) for c, name in (("nacl_molal", "NaCl"), ("kcl_molal", "KCl"), ("na2so4_molal", "Na2SO4"))
             if c in h]

    def brine_of(i):
        parts = ["{:g} m {}".format(h[c][i], name) for c, name in salts if not math.isnan(h[c][i]) and h[c][i] > 0]
        return " + ".join(parts) if parts else "water"

    def group_of(i):  # a column measured at several flow rates: one curve per rate
        if not batch:
            return brine_of(i)
        v = h["pore_velocity_m_s"][i] if "pore_velocity_m_s" in h else float("nan")
        return "set {:g}".format(h["dataset"][i]) + ("" if math.isnan(v) else ", v = {:.3g} m/s".format(v))
    groups = sorted(set(group_of(i) for i in range(len(obs_col))))
    fig, axes = plt.subplots(2, len(observables), figsize=(5.2 * len(observables) + (4.6 if len(groups) > 8 else 0), 7.2),
                             squeeze=False,
                             gridspec_kw={"height_ratios": [3, 1.4]})
    colours = plt.cm.viridis([i / max(len(groups) - 1, 1) for i in range(len(groups))])
    for j, ob in enumerate(observables):
        top, bottom = axes[0][j], axes[1][j]
        for g, col in zip(groups, colours):
          members = [i for i in range(len(obs_col)) if obs_col[i] == ob and group_of(i) == g]
          # One curve per temperature (a solubility data set holds isotherms).
          temps = set(temp_of(i) for i in members)
          for k, temp in enumerate(sorted(temps, key=lambda t: -1.0 if t is None else t)):
            idx = sorted((i for i in members if temp_of(i) == temp), key=lambda i: h[xname][i])
            x = [h[xname][i] if batch else h[xname][i] / 1e6 for i in idx]
            if batch:
                label = "measured" if temp is None else "measured, T = {:.0f} C".format(temp - 273.15)
                if len(groups) > 1:
                    label += ", " + g
            else:
                label = "measured, {}".format(g) if k == 0 else None
                top.annotate("{:.0f} C".format(temp - 273.15), (x[-1], h["measured"][idx[-1]]), fontsize=6,
                             color=col, xytext=(3, 0), textcoords="offset points")
            top.errorbar(x, [h["measured"][i] for i in idx], yerr=[h["sigma"][i] for i in idx], fmt="o", ms=3.5,
                         color=col, label=label, alpha=0.8)
            top.plot(x, [h["baseline"][i] for i in idx], "--", color=col, lw=1.2)
            ext = [h["extended"][i] for i in idx]
            if not all(math.isnan(v) for v in ext):
                top.plot(x, ext, "-", color=col, lw=1.6)
            bottom.plot(x, [(h["baseline"][i] - h["measured"][i]) / h["sigma"][i] for i in idx], "x", color=col, ms=4)
            if not all(math.isnan(v) for v in ext):
                bottom.plot(x, [(h["extended"][i] - h["measured"][i]) / h["sigma"][i] for i in idx], "o", color=col,
                            ms=3, mfc="none")
        xl = "time (s)" if batch else "pressure (MPa)"
        for ax in (top, bottom):
            if batch:
                ax.set_xscale("log")
            ax.grid(alpha=0.3)
        top.set_ylabel({"co2_molality": "CO2 (mol/kg)", "pH": "pH"}.get(ob, ob.replace("_molal", " (mol/kg)")))
        top.set_title(ob)
        bottom.axhline(0, color="k", lw=0.8)
        bottom.set_xlabel(xl)
        bottom.set_ylabel("(model - measured) / sigma")
        if j == 0:
            top.plot([], [], "k--", label="baseline")
            top.plot([], [], "k-", label="extended: " + cause)
            if len(groups) > 8:  # many brines: the legend beside the axes, in two columns
                top.legend(fontsize=6, loc="upper left", bbox_to_anchor=(1.01, 1.0), ncol=2, borderaxespad=0.0)
            else:
                top.legend(fontsize=7, loc="best")
            bottom.plot([], [], "kx", label="baseline")
            bottom.plot([], [], "ko", mfc="none", label="extended")
            bottom.legend(fontsize=7, loc="best")
    fig.suptitle("{}: {}".format(os.path.basename(d["study"]), d["verdict"]), fontsize=9, wrap=True)
    fig.tight_layout()
    save_png(fig, os.path.join(out, "diagnosis.png"))


if __name__ == "__main__":
    main(sys.argv[1])
