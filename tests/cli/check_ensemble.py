#!/usr/bin/env python3
"""Checks an `roughgas ensemble` file against numpy: the mean and standard error of each observable
recomputed from the realizations' own datasets, the layout (realizations/<k>/observables as
`run` writes observables/, step the sample index) and that the realizations differ.

Usage: check_ensemble.py FILE REALIZATIONS. Exit 0 when it holds, 1 with the reason, 2 without h5py."""
import sys

try:
    import h5py
    import numpy as np
except ImportError:
    sys.exit(2)


def fail(message):
    print(message)
    sys.exit(1)


path, count = sys.argv[1], int(sys.argv[2])
with h5py.File(path, "r") as f:
    means = f["observables"]
    if means.attrs["realizations"] != count:
        fail(f"realizations attribute {means.attrs['realizations']}, expected {count}")
    groups = sorted(f["realizations"].keys(), key=int)
    if groups != [str(k) for k in range(count)]:
        fail(f"realization groups {groups}, expected 0..{count - 1}")
    runs = [f[f"realizations/{k}/observables"] for k in range(count)]
    sampled = sorted(n for n in runs[0] if "histogram" not in n)
    if sorted(means.keys()) != sampled:
        fail(f"mean observables {sorted(means.keys())}, realizations' {sampled}")
    for name in sampled:
        stack = np.array([r[name]["value"][...] for r in runs])
        mean = means[name]["value"][...]
        se = means[name]["standard_error"][...]
        ref_mean = stack.mean(axis=0)
        ref_se = stack.std(axis=0, ddof=1) / np.sqrt(count) if count > 1 else np.zeros_like(ref_mean)
        if mean.shape != ref_mean.shape or not np.allclose(mean, ref_mean, rtol=1e-12, atol=0):
            fail(f"{name}: mean differs from numpy's by {np.max(np.abs(mean - ref_mean))}")
        # The runner's one-pass variance loses about sqrt(eps) of |mean| where the spread vanishes.
        if np.any(np.abs(se - ref_se) > 1e-9 * ref_se + 1e-7 * np.abs(ref_mean)):
            fail(f"{name}: standard error differs from numpy's by {np.max(np.abs(se - ref_se))}")
        if not np.array_equal(means[name]["time"][...], runs[0][name]["time"][...]):
            fail(f"{name}: the mean's times are not the realizations'")
        if not np.array_equal(means[name]["step"][...], np.arange(len(mean))):
            fail(f"{name}: the mean's steps are not the sample index")
    energies = np.array([r["translational_energy/value"][-1] for r in runs])
    if count > 1 and len(set(energies)) < count:
        fail(f"realizations end alike: {energies}")
print(f"{path}: {count} realizations, {len(sampled)} observables' mean and standard error agree with numpy")
