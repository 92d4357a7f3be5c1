#!/usr/bin/python3
"""Plots of a roughgas comparison: DIR/<scenario>.png and .pdf from DIR/results.h5 and summary.json.

Usage: plots.py DIR. Called by `roughgas compare`; needs Debian's python3-matplotlib and python3-h5py.
Each model is a line (theory dashed), measured data are points with error bars, Haff fits thin dotted.
"""
import json
import os
import sys

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

COLORS = {"edmd": "C0", "dem": "C1", "theory": "C2", "lammps": "C4"}
LABELS = {"edmd": "EDMD", "dem": "DEM", "theory": "kinetic theory", "lammps": "LAMMPS"}
MAX_DATA_MARKERS = 200


def style(model):
    return {"color": COLORS.get(model, "C3"), "linestyle": "--" if model == "theory" else "-", "linewidth": 1.6}


def survival(intervals, grid):
    x = np.sort(intervals)
    return 1.0 - np.searchsorted(x, grid, side="left") / len(x)


def theory_survival(time, n_total, grid):
    """P(dt >= t) of a Poisson process with the theory's rate r(s) = dN/ds, averaged over collisions."""
    s = np.linspace(time[0], time[-1], 4000)
    n = np.interp(s, time, n_total)
    rate = np.gradient(n, s)
    out = []
    for t in grid:
        n_later = np.interp(s + t, time, n_total, right=np.nan)
        ok = np.isfinite(n_later)
        weight = rate[ok]
        out.append(np.trapz(weight * np.exp(-(n_later[ok] - n[ok])), s[ok]) / np.trapz(weight, s[ok]))
    return np.array(out)


def intervals_compared(summary):
    """Whether compare reported the intervals against the theory (compare.interval_* given)."""
    return any(fit.get("collision_intervals") for fit in summary["models"].values())


def plot_intervals(a_dt, m, group, info):
    """P(dt >= t) of compare's intervals: a particle model's from its collision log on a fine grid to
    the summary's last t, the DEM's sensor-detected ones dashed, the theory's speed mixture and the
    single-speed exponential of the same rate."""
    if not info:
        return
    st = style(m)
    top = info["t_s"][-1]
    grid = np.linspace(0, top, 200)
    if "collision_interval_survival" in group:
        th = group["collision_interval_survival"]
        source = "driven steady state" if info["temperature_source"] == "steady_state" else "mean T over the window"
        a_dt.semilogy(th["t"][:], th["mixture"][:], label=f"{LABELS[m]}: speed mixture ({source})", **st)
        a_dt.semilogy(th["t"][:], th["exponential"][:], color="0.4", linestyle=":", linewidth=1.2,
                      label="exponential for a single speed")
    if "collision_intervals" in group and len(group["collision_intervals"]) > 10:
        a_dt.semilogy(grid, survival(group["collision_intervals"][:], grid), label=LABELS.get(m, m), **st)
    if "sensor_collision_intervals" in group and len(group["sensor_collision_intervals"]) > 10:
        a_dt.semilogy(grid, survival(group["sensor_collision_intervals"][:], grid), label=f"{LABELS.get(m, m)} (sensors)",
                      **{**st, "linestyle": "--"})
    window = info["window_s"]
    a_dt.set_title(f"Intervals between collisions, {window[0]:g}-{window[1]:g} s, particles: {info['particles']}")


def has_haff(fit):
    """A heated gas (g-jitter) or one whose restitution rises as it cools has no Haff fit: null."""
    return bool(fit) and fit.get("E0") is not None and fit.get("tau") is not None


def common_collision_time(summary):
    """The one Haff time of the collisions' log axis for every curve: the data's, else (a model
    without a Haff fit would have no axis of its own) the first model's that has one, 1 s if none
    has; None where each model, without data, has its own."""
    data, fits = summary.get("data"), summary["models"]
    if has_haff(data):
        return data["tau"]
    if data is None and all(has_haff(fit) for fit in fits.values()):
        return None
    return next((fit["tau"] for fit in fits.values() if has_haff(fit)), 1.0)


def plot_steady_state(group, summary, a_approach, a_profile):
    """E_T(t), E_R(t) on a linear clock with the steady window shaded and each model's steady
    levels, and the density profiles along the drive axis with their standard errors."""
    window = None
    for m, fit in summary["models"].items():
        steady = fit.get("steady_state")
        if steady is None:
            continue
        window = steady["window_s"]
        obs = group["models"][m]["observables"]
        t = obs["translational_energy"]["time"][:]
        st = style(m)
        for key, label, alpha in (("translational_energy", "E_T", 1.0), ("rotational_energy", "E_R", 0.6)):
            a_approach.plot(t, obs[key]["value"][:], label=f"{LABELS.get(m, m)}: {label}", alpha=alpha, **st)
            level = steady[key + "_J"]["mean"]
            if level is not None:
                a_approach.hlines(level, window[0], window[1], color=st["color"], linewidth=0.8, linestyle=":")
        profile = steady["density_profile"]
        edges = np.array(profile["bin_edges_m"])
        centres = 0.5 * (edges[1:] + edges[:-1])
        value = np.array(profile["density_over_mean"], dtype=float)
        error = np.array([np.nan if e is None else e for e in profile["standard_error"]], dtype=float)
        a_profile.errorbar(centres, value, yerr=error, label=LABELS.get(m, m), capsize=2, **st)
        axis = steady["drive_axis"]
    if window is not None:
        a_approach.axvspan(window[0], window[1], color="0.9", zorder=0, label="steady window")
    a_approach.set_xlabel("time t (s)")
    a_approach.set_ylabel("energy per particle (J)")
    a_approach.set_title("Approach to the driven steady state (dotted: window averages)")
    a_approach.legend(fontsize=7, ncol=2)
    a_profile.axhline(1.0, color="0.5", linewidth=0.8)
    a_profile.set_xlabel(f"{axis} (m), along the drive axis")
    a_profile.set_ylabel("number density / mean")
    a_profile.set_title("Density profile in the steady window (theory: uniform)")
    a_profile.legend(fontsize=8)


def plot_scenario(directory, name, group, summary):
    models = list(group["models"].keys())
    has_data = "data" in group
    common_tau = common_collision_time(summary)
    suffix = "_observed" if has_data else ""
    steady = any("steady_state" in fit for fit in summary["models"].values())
    fig, ax = plt.subplots(3 if steady else 2, 2, figsize=(12, 13.5 if steady else 9))
    (a_energy, a_ratio), (a_coll, a_dt) = ax[:2]
    if steady:
        plot_steady_state(group, summary, *ax[2])
    data_sum = summary.get("data")

    for m in models:
        obs = group["models"][m]["observables"]
        t = obs["translational_energy" + suffix]["time"][:]
        et = obs["translational_energy" + suffix]["value"][:]
        er = obs["rotational_energy" + suffix]["value"][:]
        st = style(m)
        ok = t > 0
        a_energy.plot(t[ok], et[ok], label=f"{LABELS.get(m, m)}: E_T", **st)
        a_energy.plot(t[ok], er[ok], label=f"{LABELS.get(m, m)}: E_R", alpha=0.6, **st)
        fit = summary["models"][m]
        if has_haff(fit):
            a_energy.plot(t[ok], fit["E0"] / (1 + t[ok] / fit["tau"]) ** 2, color=st["color"], linestyle=":", linewidth=0.8)
        a_ratio.plot(t[ok], er[ok] / et[ok], label=LABELS.get(m, m), **st)
        npp = obs["collisions_particle"]["value"][:]
        nw = obs["collisions_wall"]["value"][:]
        x = np.log1p(t / (common_tau or summary["models"][m]["tau"]))
        a_coll.plot(x, npp, label=f"{LABELS.get(m, m)}: particle", **st)
        a_coll.plot(x, nw, label=f"{LABELS.get(m, m)}: wall", alpha=0.6, **{**st, "linewidth": 1.0})
        if intervals_compared(summary):
            plot_intervals(a_dt, m, group["models"][m], summary["models"][m].get("collision_intervals"))
        elif "collision_intervals" in group["models"][m]:
            iv = group["models"][m]["collision_intervals"][:]
            if len(iv) > 10:
                grid = np.linspace(0, np.quantile(iv, 0.995), 200)
                a_dt.semilogy(grid, survival(iv, grid), label=LABELS.get(m, m), **st)
        elif m == "theory":
            iv_max = None
            for other in models:
                if "collision_intervals" in group["models"][other]:
                    iv_max = np.quantile(group["models"][other]["collision_intervals"][:], 0.995)
            if iv_max is not None:
                grid = np.linspace(0, iv_max, 120)
                a_dt.semilogy(grid, theory_survival(t, npp + nw, grid), label=LABELS[m] + " (Poisson, its rate)", **st)

    if has_data:
        d = group["data"]
        t = d["time"][:]
        # Markers of every row of a long file hide one another and take minutes to draw: every
        # step-th row is shown, the label says which.
        step = max(1, len(t) // MAX_DATA_MARKERS)
        shown = "" if step == 1 else f", every {step}th of {len(t)} rows"
        every = np.arange(len(t)) % step == 0
        ok = (t > 0) & every  # the energies' axes are logarithmic
        if "translational_energy" in d:
            et = d["translational_energy"][:]
            se = d["translational_energy_sigma"][:] if "translational_energy_sigma" in d else None
            a_energy.errorbar(t[ok], et[ok], yerr=None if se is None else se[ok], fmt="o", color="k", ms=4, capsize=2,
                              label="data: E_T" + shown)
            if has_haff(data_sum):
                a_energy.plot(t[ok], data_sum["E0"] / (1 + t[ok] / data_sum["tau"]) ** 2, "k:", linewidth=0.8,
                              label=f"Haff fits (data: tau = {data_sum['tau']:.2f} s)")
        if "rotational_energy" in d:
            er = d["rotational_energy"][:]
            sr = d["rotational_energy_sigma"][:] if "rotational_energy_sigma" in d else None
            a_energy.errorbar(t[ok], er[ok], yerr=None if sr is None else sr[ok], fmt="s", color="0.4", ms=4,
                              capsize=2, label="data: E_R" + shown)
            if "translational_energy" in d:
                r = er / et
                rel = np.zeros_like(r)
                if se is not None and sr is not None:
                    rel = np.hypot(se / et, sr / er)
                a_ratio.errorbar(t[ok], r[ok], yerr=(r * rel)[ok], fmt="o", color="k", ms=4, capsize=2, label="data")
        x = np.log1p(t / common_tau)
        if "collisions_particle" in d:
            a_coll.plot(x[every], d["collisions_particle"][:][every], "ko", ms=4, label="data: particle" + shown)
        if "collisions_wall" in d:
            a_coll.plot(x[every], d["collisions_wall"][:][every], "k^", ms=4, label="data: wall" + shown)

    a_energy.set_xscale("log")
    a_energy.set_yscale("log")
    a_energy.set_xlabel("time t (s)")
    a_energy.set_ylabel("energy per particle (J)" + (", observed components" if has_data else ""))
    a_energy.set_title("Translational and rotational energy")
    a_energy.legend(fontsize=7, ncol=2)
    a_ratio.set_xscale("log")
    a_ratio.set_xlabel("time t (s)")
    a_ratio.set_ylabel("E_R / E_T")
    a_ratio.set_title("Share of rotational energy")
    a_ratio.legend(fontsize=8)
    if common_tau is None:
        a_coll.set_xlabel("ln(1 + t/tau), each model's own Haff time")
    elif has_haff(data_sum):
        a_coll.set_xlabel(f"ln(1 + t/tau), tau = {common_tau:.2f} s (data)")
    else:
        a_coll.set_xlabel(f"ln(1 + t/tau), tau = {common_tau:.3g} s")
    a_coll.set_ylabel("cumulative collisions per particle")
    a_coll.set_title("Collisions with particles and walls")
    a_coll.legend(fontsize=7, ncol=2)
    a_dt.set_xlabel("interval between collisions of a particle, t (s)")
    a_dt.set_ylabel("P(dt >= t)")
    if not intervals_compared(summary):
        a_dt.set_title("Intervals between collisions")
    if a_dt.lines:
        a_dt.legend(fontsize=8)
    for a in ax.flat:
        a.grid(True, which="both", alpha=0.25)
    fig.suptitle(f"{name}: models and measured data" if has_data else f"{name}: models")
    fig.tight_layout()
    for ext in ("png", "pdf"):
        target = os.path.join(directory, f"{name}.{ext}")
        temp = target + ".partial." + ext
        fig.savefig(temp, dpi=110)
        os.replace(temp, target)
    plt.close(fig)


def main():
    directory = sys.argv[1]
    with open(os.path.join(directory, "summary.json")) as f:
        summary = json.load(f)
    with h5py.File(os.path.join(directory, "results.h5"), "r") as h:
        for name, group in h["scenarios"].items():
            plot_scenario(directory, name, group, summary["scenarios"][name])


if __name__ == "__main__":
    main()
