"""E_R/E_T against the tangential restitution beta: EDMD ensembles beside the kinetic theory.

A notebook in script form (cells marked `# %%`): drop57's box and spheres with a constant
tangential restitution beta for the pairs and the walls, 10 s of free cooling. Rough spheres
(beta -> 1) store more of the energy in the spin; smooth ones (beta = -1) keep the spin they
started with while the translation cools. Writes beta_sweep.png into the folder given as the first
argument (default: a new temporary folder). Run from the project's root with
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
root = pathlib.Path(__file__).resolve().parents[1]
base = roughgas.Scenario.load(root / "data/scenarios/drop57.toml", set={
    "contact.tangential": "constant", "wall.tangential": "constant",
    "run.duration": 10.0, "run.samples": 20, "run.spacing": "linear", "output.histogram_times": [],
})

# %% E_R/E_T at the end of the run: an EDMD ensemble at a few beta, the theory on a fine grid.
def with_beta(beta):
    return base.copy(set={"contact.tangential_restitution": beta, "wall.tangential_restitution": beta})


betas = np.linspace(-0.9, 0.9, 7)
edmd, edmd_error = [], []
for beta in betas:
    ens = roughgas.ensemble(with_beta(beta), "edmd", realizations=8)
    e_r, e_t = ens.mean["rotational_energy"][-1], ens.mean["translational_energy"][-1]
    # The ratio's error from the two means' standard errors (first order, as if independent).
    rel = np.hypot(ens.standard_error["rotational_energy"][-1] / e_r,
                   ens.standard_error["translational_energy"][-1] / e_t)
    edmd.append(e_r / e_t)
    edmd_error.append(e_r / e_t * rel)
    print(f"beta = {beta:+.2f}: E_R/E_T = {e_r / e_t:.3f} +- {e_r / e_t * rel:.3f} (EDMD)")

fine = np.linspace(-0.95, 0.95, 39)
theory = []
for beta in fine:
    t = roughgas.run(with_beta(beta), model="theory")
    theory.append(t.rotational_energy[-1] / t.translational_energy[-1])

# %% The figure.
fig, ax = plt.subplots(figsize=(5, 3.5))
ax.errorbar(betas, edmd, yerr=edmd_error, fmt="o", label="EDMD (8 realizations)")
ax.plot(fine, theory, "-", label="kinetic theory")
ax.set_xlabel(r"tangential restitution $\beta$")
ax.set_ylabel(r"$E_R/E_T$ at $t$ = 10 s")
ax.set_title("drop57, constant e and beta")
ax.legend()
fig.tight_layout()
fig.savefig(out / "beta_sweep.png", dpi=120)
print(f"wrote {out / 'beta_sweep.png'}")
