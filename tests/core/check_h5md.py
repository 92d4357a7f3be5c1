#!/usr/bin/python3
"""Checks that an HDF5 file follows the H5MD 1.1 layout roughgas writes.

Usage: check_h5md.py FILE [--observable NAME ...] [--parameters]

Generic on purpose: every observable and particle element present is checked, so the same
script validates unit-test files and full engine output. --observable / --parameters make the
named parts mandatory. Exits 1 with one line per problem on failure.
"""
import argparse
import sys

try:
    import h5py
    import numpy as np
except ImportError as exc:  # the caller decides whether this is a skip or a failure
    print(f"check_h5md: {exc}", file=sys.stderr)
    sys.exit(2)

problems = []


def fail(msg):
    problems.append(msg)


def as_str(v):
    """Fixed-length strings come back as bytes (numpy.bytes_), variable-length as str."""
    if isinstance(v, np.ndarray) and v.shape == ():
        v = v[()]
    if isinstance(v, (bytes, np.bytes_)):
        return v.decode("utf-8")
    if isinstance(v, str):
        return v
    return None


def string_attr(obj, name):
    if name not in obj.attrs:
        fail(f"{obj.name}: missing attribute '{name}'")
        return None
    s = as_str(obj.attrs[name])
    if s is None:
        fail(f"{obj.name}: attribute '{name}' is not a scalar string ({obj.attrs[name]!r})")
    return s


def check_h5md_group(f):
    if "h5md" not in f:
        fail("missing group /h5md")
        return
    g = f["h5md"]
    version = g.attrs.get("version")
    if version is None or list(np.asarray(version).ravel()) != [1, 1]:
        fail(f"/h5md: version is {version!r}, expected [1, 1]")
    elif np.asarray(version).dtype.kind != "i":
        fail(f"/h5md: version has dtype {np.asarray(version).dtype}, expected integers")
    for sub in ("author", "creator"):
        if sub not in g or not isinstance(g[sub], h5py.Group):
            fail(f"missing group /h5md/{sub}")
    if "author" in g:
        string_attr(g["author"], "name")
    if "creator" in g:
        name = string_attr(g["creator"], "name")
        if name is not None and name != "roughgas":
            fail(f"/h5md/creator: name is '{name}', expected 'roughgas'")
        version = string_attr(g["creator"], "version")
        if version is not None and not version:
            fail("/h5md/creator: empty version")


def check_time_series(g, value_rank_check):
    """A time-dependent H5MD element: step (T) integer, time (T) float, value (T, ...)."""
    for key in ("step", "time", "value"):
        if key not in g or not isinstance(g[key], h5py.Dataset):
            fail(f"{g.name}: missing dataset '{key}'")
            return
    step, time, value = g["step"], g["time"], g["value"]
    if step.ndim != 1 or step.dtype.kind not in "iu":
        fail(f"{step.name}: expected 1-D integer, got shape {step.shape} dtype {step.dtype}")
        return
    t = step.shape[0]
    if time.shape != (t,) or time.dtype.kind != "f":
        fail(f"{time.name}: expected float shape ({t},), got {time.shape} {time.dtype}")
    if value.ndim < 1 or value.shape[0] != t or value.dtype.kind not in "fiu":
        fail(f"{value.name}: expected numeric with leading dimension {t}, got {value.shape} {value.dtype}")
        return
    value_rank_check(value)
    s = step[()]
    if t > 1 and np.any(np.diff(s) < 0):
        fail(f"{step.name}: steps decrease")
    tm = time[()]
    if t > 1 and time.dtype.kind == "f" and np.any(np.diff(tm) < 0):
        fail(f"{time.name}: times decrease")
    for ds in (time, value):
        if "unit" in ds.attrs:
            string_attr(ds, "unit")


def check_observables(f, required):
    found = set()
    if "observables" not in f:
        for name in required:
            fail(f"missing observable '{name}' (no /observables group)")
        return

    def observable_rank(value):
        if value.ndim not in (1, 2):
            fail(f"{value.name}: expected shape (T) or (T, components), got {value.shape}")

    def walk(g, prefix):
        for key, obj in g.items():
            name = f"{prefix}{key}"
            if isinstance(obj, h5py.Dataset):
                found.add(name)  # H5MD time-independent observable
            elif "value" in obj:
                found.add(name)
                check_time_series(obj, observable_rank)
            else:
                walk(obj, name + "/")

    walk(f["observables"], "")
    for name in required:
        if name not in found:
            fail(f"missing observable '{name}' (have: {sorted(found)})")


def check_particles(f):
    if "particles" not in f:
        return
    for gname, group in f["particles"].items():
        if not isinstance(group, h5py.Group):
            fail(f"/particles/{gname}: not a group")
            continue
        if "box" not in group:
            fail(f"{group.name}: missing box (H5MD requires one per particle group)")
        else:
            box = group["box"]
            dim = box.attrs.get("dimension")
            if dim is None or int(np.asarray(dim)) != 3:
                fail(f"{box.name}: dimension is {dim!r}, expected 3")
            boundary = box.attrs.get("boundary")
            values = [] if boundary is None else [as_str(b) for b in np.asarray(boundary).ravel()]
            if len(values) != 3 or any(v not in ("none", "periodic") for v in values):
                fail(f"{box.name}: boundary is {boundary!r}, expected 3 of 'none'/'periodic'")
            if "edges" not in box:
                fail(f"{box.name}: missing edges")
            else:
                edges = box["edges"]
                if isinstance(edges, h5py.Group):
                    check_time_series(edges, lambda v: None)
                elif edges.shape != (3,) or edges.dtype.kind != "f":
                    fail(f"{edges.name}: expected float shape (3,), got {edges.shape} {edges.dtype}")
                elif not np.all(np.asarray(edges[()]) > 0):
                    fail(f"{edges.name}: non-positive edge length {edges[()]}")

        def particle_rank(value):
            if value.ndim != 3 or value.shape[2] != 3:
                fail(f"{value.name}: expected shape (T, N, 3), got {value.shape}")

        for key, obj in group.items():
            if key == "box":
                continue
            if isinstance(obj, h5py.Group) and "value" in obj:
                check_time_series(obj, particle_rank)


def toml_leaves(table, prefix=""):
    for key, val in table.items():
        if isinstance(val, dict):
            yield from toml_leaves(val, f"{prefix}{key}/")
        else:
            yield prefix, key, val


def check_parameters(f, required):
    if "parameters" not in f:
        if required:
            fail("missing group /parameters")
        return
    p = f["parameters"]
    text = string_attr(p, "scenario_toml")
    if text is None:
        return
    try:
        import tomllib
    except ImportError:
        return
    try:
        table = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        fail(f"/parameters: scenario_toml does not parse: {exc}")
        return
    for group_path, key, val in toml_leaves(table):
        grp = p.get(group_path.rstrip("/")) if group_path else p
        if grp is None or key not in grp.attrs:
            fail(f"/parameters/{group_path}: missing attribute '{key}' from scenario_toml")
            continue
        stored = grp.attrs[key]
        if isinstance(val, bool):
            ok = int(np.asarray(stored)) == int(val)
        elif isinstance(val, (int, float)):
            ok = np.asarray(stored).shape == () and float(np.asarray(stored)) == float(val)
        elif isinstance(val, str):
            ok = as_str(stored) == val
        elif isinstance(val, list) and val and all(isinstance(x, (int, float)) and not isinstance(x, bool) for x in val):
            ok = list(np.asarray(stored).astype(float)) == [float(x) for x in val]
        else:
            ok = True  # other arrays/dates: stored as text or typed arrays, not compared
        if not ok:
            fail(f"/parameters/{group_path}{key}: stored {stored!r} differs from scenario_toml {val!r}")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("file")
    ap.add_argument("--observable", action="append", default=[], help="require this observable")
    ap.add_argument("--parameters", action="store_true", help="require /parameters")
    args = ap.parse_args()
    try:
        f = h5py.File(args.file, "r")
    except OSError as exc:
        print(f"check_h5md: cannot open '{args.file}': {exc}", file=sys.stderr)
        return 1
    with f:
        check_h5md_group(f)
        check_observables(f, args.observable)
        check_particles(f)
        check_parameters(f, args.parameters)
    if problems:
        for msg in problems:
            print(f"check_h5md: {args.file}: {msg}", file=sys.stderr)
        return 1
    print(f"check_h5md: {args.file}: OK")
    return 0


if __name__ == "__main__":
    sys.exit(main())
