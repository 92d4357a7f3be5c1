#!/usr/bin/python3
"""Plots of `roughgas fit`: DIR/fit.png and fit.pdf from DIR/curves.json (data, baseline and final
model, and the normalized residuals before and after). Needs Debian's python3-matplotlib."""
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def main():
    directory = sys.argv[1]
    with open(os.path.join(directory, "curves.json")) as f:
        c = json.load(f)
    t = np.array(c["time"])
    data = c["data"]
    final_label = "final: + " + ", ".join(c["selected_effects"]) if c["selected_effects"] else "final (= baseline)"
    fig, ax = plt.subplots(2, 2, figsize=(12, 9))
    energies, collisions = ax[0]
    res_e, res_c = ax[1]
    ok = t > 0
    for name, marker, color in (("translational_energy", "o", "C0"), ("rotational_energy", "s", "C3")):
        if name not in data:
            continue
        y = np.array(data[name])
        s = np.array(data.get(name + "_sigma", np.zeros_like(y)))
        energies.errorbar(t[ok], y[ok], yerr=s[ok], fmt=marker, color=color, ms=4, capsize=2, label=f"data: {name}")
        energies.plot(t[ok], np.array(c["baseline"][name])[ok], "--", color=color, label=f"baseline: {name}")
        energies.plot(t[ok], np.array(c["final"][name])[ok], "-", color=color, label=f"{final_label}: {name}")
        for key, style, ax_r in (("residual_before", "--", res_e), ("residual_after", "-", res_e)):
            ax_r.plot(t, c[key][name], style + marker, color=color, ms=3,
                      label=f"{'before' if key.endswith('before') else 'after'}: {name}")
    for name, marker, color in (("collisions_particle", "o", "C2"), ("collisions_wall", "^", "C4")):
        if name not in data:
            continue
        collisions.plot(t, data[name], marker, color=color, ms=4, label=f"data: {name}")
        collisions.plot(t, c["baseline"][name], "--", color=color, label=f"baseline: {name}")
        collisions.plot(t, c["final"][name], "-", color=color, label=f"final: {name}")
        for key, style in (("residual_before", "--"), ("residual_after", "-")):
            res_c.plot(t, c[key][name], style + marker, color=color, ms=3,
                       label=f"{'before' if key.endswith('before') else 'after'}: {name}")
    energies.set_xscale("log")
    energies.set_yscale("log")
    energies.set_xlabel("time t (s)")
    energies.set_ylabel("energy per particle, observed dof (J)")
    energies.set_title("Energies: data, baseline fit, final fit")
    collisions.set_xlabel("time t (s)")
    collisions.set_ylabel("cumulative collisions per particle")
    collisions.set_title("Collisions")
    for a, title in ((res_e, "Residuals of the energies"), (res_c, "Residuals of the collision counts")):
        a.axhline(0, color="k", linewidth=0.8)
        a.set_xlabel("time t (s)")
        a.set_ylabel("(model - data) / sigma")
        a.set_title(title)
    for a in ax.flat:
        a.grid(True, alpha=0.3)
        if a.lines:
            a.legend(fontsize=7)
    fig.tight_layout()
    for ext in ("png", "pdf"):
        target = os.path.join(directory, f"fit.{ext}")
        fig.savefig(target + ".partial." + ext, dpi=110)
        os.replace(target + ".partial." + ext, target)


if __name__ == "__main__":
    main()
