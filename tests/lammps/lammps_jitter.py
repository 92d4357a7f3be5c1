"""The exported deck's g-jitter as LAMMPS ran it: in a periodic box only the field changes the
spheres' total momentum (pair forces cancel), so the centre of mass's velocity at every sample is
v0 + dt (a_0/2 + sum of K_j a_j over the stretches before + (n - S_k) a_k - a_k/2), a_k the jitter
files' line k held from the first step after stretch k's start S_k (run every, pre no). Exits 1
unless LAMMPS's samples give it to 1e-9 of the field's impulse.

usage: lammps_jitter.py DECK_FOLDER
"""
import os
import sys

import numpy as np


def frames(path):
    """(step, velocities) of each frame of the samples' dump."""
    out, lines, k = [], open(path).read().split("\n"), 0
    while k < len(lines) and lines[k] == "ITEM: TIMESTEP":
        step, n = int(lines[k + 1]), int(lines[k + 3])
        rows = np.array([[float(x) for x in line.split()] for line in lines[k + 9:k + 9 + n]])
        out.append((step, rows[:, 4:7]))
        k += 9 + n
    return out


def main(folder):
    read = lambda name: open(os.path.join(folder, name)).read()
    export = dict(line.split() for line in read("export.txt").splitlines())
    dt, first = float(export["time_step"]), int(export["first_step"])
    run = next(line for line in read("in.roughgas").splitlines() if line.startswith("run "))
    steps, stretch = int(run.split()[1]), int(run.split(" every ")[1].split()[0])
    a = np.array([[float(x) for x in read(f"jitter_{c}.txt").split()] for c in "xyz"]).T
    assert len(a) == -(-steps // stretch), (len(a), steps, stretch)
    samples = frames(os.path.join(folder, "samples.dump"))
    v0 = samples[0][1].mean(axis=0)
    worst, impulse = 0.0, 0.0
    for step, v in samples[1:]:
        n = step - first
        k = (n - 1) // stretch
        expected = v0 + dt * (0.5 * a[0] + stretch * a[:k].sum(axis=0) + (n - k * stretch) * a[k] - 0.5 * a[k])
        worst = max(worst, np.abs(v.mean(axis=0) - expected).max())
        impulse = max(impulse, np.abs(expected - v0).max())
    print(f"{len(samples)} samples: the field's impulse up to {impulse:.3g} m/s, LAMMPS's centre of mass off by {worst:.3g} m/s")
    if not (impulse > 1e-3 and worst <= 1e-9 * impulse):
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1]))
