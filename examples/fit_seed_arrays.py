"""A fit of the seed case from NumPy arrays: the drop-tower data of drop57 loaded with NumPy, its
header as a dict, fitted by the kinetic theory (as `roughgas fit --model theory`), the fitted
contact law run again and laid over the data.

A notebook in script form (cells marked `# %%`). Writes fit_seed.png into the folder given as the
first argument (default: a new temporary folder). Run from the project's root with
PYTHONPATH=build/python.
"""
# %%
import pathlib
import sys
import tempfile

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import roughgas  # noqa: E402

out = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else tempfile.mkdtemp(prefix="roughgas-"))
out.mkdir(parents=True, exist_ok=True)
csv = pathlib.Path(__file__).resolve().parents[1] / "data/measured/drop57.csv"

# %% The measured data as arrays, and the header lines ('# key: value') as a dict.
lines = csv.read_text().splitlines()
skip = sum(line.startswith("#") for line in lines)
columns = dict(zip(lines[skip].split(","), np.loadtxt(csv, delimiter=",", skiprows=skip + 1).T))
header = dict(line[2:].strip().split(": ", 1) for line in open(csv) if line.startswith("# ") and ": " in line)

# %% The fit: the baseline contact law, one candidate effect on top.
d = roughgas.fit(columns, header=header, model="theory", candidates=["rolling_resistance"], max_effects=1)
fits = {"baseline": d["baseline"]["fitted"]}
for c in d["candidates"]:
    if c["effect"] in d["selected_effects"]:
        fits["+ " + c["effect"]] = c["fitted"]
print(f"baseline rms relative error {d['error_before']['rms_relative_error']:.3f}, "
      f"after {d['error_after']['rms_relative_error']:.3f}; selected: {d['selected_effects'] or 'none'}")


# %% Each fit's values through the theory, on the data's gas (the header's N, box and spheres) with
# the fit's default law (the paper's rubber spheres; walls of the spheres' material).
def fitted_scenario(fitted):
    tables = {
        "box": {"size": [float(x) for x in header["box"].strip("[]").split(",")]},
        "particles": {"count": int(header["N"]), "diameter": float(header["diameter"]),
                      "mass": float(header["mass"]), "moment_of_inertia": float(header["moment_of_inertia"])},
        "contact": {"tangential": "coulomb", "tangential_restitution": 0.4},
        "run": {"duration": float(columns["time"][-1]), "samples": 100, "spacing": "linear"},
    }
    for key, p in fitted.items():
        print(f"  {key} = {p['value']:.4g} +- {p['sigma']:.2g}")
        table, name = key.split(".", 1)
        tables.setdefault(table, {})[name] = p["value"]
    return roughgas.Scenario.from_dict(tables, name="seed")


# %% The figure: the data's observed components (the header's observed_axes, x and z) beside each fit's.
axes = ["xyz".index(a) for a in header.get("observed_axes", "xyz")]
fig, ax = plt.subplots(figsize=(5.5, 3.8))
for name, colour in [("translational_energy", "C0"), ("rotational_energy", "C1")]:
    ax.errorbar(columns["time"], columns[name], yerr=columns[name + "_sigma"], fmt="o", ms=3, color=colour,
                label=f"data, {name.split('_')[0]}")
for (label, fitted), style in zip(fits.items(), ["--", "-"]):
    print(label)
    model = roughgas.run(fitted_scenario(fitted), model="theory")
    for name, colour in [("translational_energy", "C0"), ("rotational_energy", "C1")]:
        observed = getattr(model, name + "_components")[:, axes].sum(axis=1)
        ax.plot(model.time, observed, style, color=colour, label=f"theory {label}, {name.split('_')[0]}")
ax.set_yscale("log")
ax.set_xlabel("t / s")
ax.set_ylabel(f"energy per particle, {'+'.join(header.get('observed_axes', 'xyz'))} / J")
ax.set_title("seed case (drop57): the fit from arrays")
ax.legend(fontsize=7)
fig.tight_layout()
fig.savefig(out / "fit_seed.png", dpi=120)
print(f"wrote {out / 'fit_seed.png'}")
