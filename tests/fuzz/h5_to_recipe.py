#!/usr/bin/env python3
"""Writes the recipe (tests/fuzz/h5_recipe.hpp) of an HDF5 file to stdout: its groups, numeric
datasets, scalar string datasets, numeric attributes and scalar string attributes, in the order
h5py visits them (each object before its attributes). Arrays of strings are left out: no reader
of roughgas reads one. Usage: h5_to_recipe.py FILE.h5 > RECIPE"""
import sys

import h5py
import numpy as np

TYPES = {"<f8": "f64", "<f4": "f32", "<i8": "i64", "<i4": "i32", "|i1": "i8", "<u8": "u64", "|u1": "u8"}


def shape_word(shape):
    if shape is None:
        return "null"
    return "-" if shape == () else "x".join(str(d) for d in shape)


def escape(text):
    return text.replace("\\", "\\\\").replace("\n", "\\n")


def numbers(array):
    flat = np.asarray(array).ravel()
    if flat.dtype.kind == "f":
        return " ".join(repr(float(x)) for x in flat)
    return " ".join(str(int(x)) for x in flat)


def string_kind(dtype):
    info = h5py.check_string_dtype(dtype)
    if info is None:
        return None
    return "vstr" if info.length is None else "str"


def text_of(value):
    return value.decode() if isinstance(value, bytes) else str(value)


def attributes(path, obj, out):
    for name in obj.attrs:
        attr = obj.attrs.get_id(name)
        kind = string_kind(attr.dtype)
        if kind is not None:
            if attr.shape == ():
                out.append(f"a {path} {name} {kind} {escape(text_of(obj.attrs[name]))}")
        elif attr.dtype.str in TYPES:
            out.append(f"a {path} {name} {TYPES[attr.dtype.str]} {shape_word(attr.shape)} {numbers(obj.attrs[name])}")


def recipe(file_name):
    out = ["h5 recipe"]
    with h5py.File(file_name, "r") as f:
        attributes("/", f, out)

        def visit(name, obj):
            path = "/" + name
            if isinstance(obj, h5py.Group):
                out.append(f"g {path}")
            elif string_kind(obj.dtype) == "str" and obj.shape == ():
                out.append(f"d {path} str {escape(text_of(obj[()]))}")
            elif obj.dtype.str in TYPES:
                values = "" if obj.shape is None else numbers(obj[()])
                out.append(f"d {path} {TYPES[obj.dtype.str]} {shape_word(obj.shape)} {values}".rstrip())
            else:
                return
            attributes(path, obj, out)

        f.visititems(visit)
    return "\n".join(out) + "\n"


if __name__ == "__main__":
    sys.stdout.write(recipe(sys.argv[1]))
