"""granlc.load: any granlc HDF5 file as nested dicts (docs/python.md "load").

A group is a dict of its members; a dataset is a numpy array, or a Python number or str
when it holds one value; a group's attributes are the dict under its "attrs" key (the root's
under result["attrs"], /config's under result["config"]["attrs"]); a dataset's attributes,
when it has any, are under "<name>.attrs" beside it.
"""
import os

import h5py
import numpy as np


def _value(v):
    if isinstance(v, bytes):
        return v.decode("utf-8", "replace")
    if isinstance(v, np.ndarray):
        if v.dtype.kind in "SO" and v.ndim == 0:
            return _value(v.item())
        if v.dtype.kind in "SO":
            return [_value(x) for x in v.ravel()]
        return v.item() if v.ndim == 0 else v
    if isinstance(v, np.generic):
        return v.item()
    return v


def _attributes(obj):
    return {k: _value(obj.attrs[k]) for k in obj.attrs}


def _group(g):
    out = {}
    for name, member in g.items():
        if isinstance(member, h5py.Group):
            out[name] = _group(member)
            continue
        out[name] = _value(member[()])
        if len(member.attrs):
            out[name + ".attrs"] = _attributes(member)
    if len(g.attrs):
        out["attrs"] = _attributes(g)
    return out


def load(path):
    """Read the granlc HDF5 file at `path` into nested dicts of numpy arrays and scalars."""
    path = os.fspath(path)
    if not os.path.exists(path):
        raise FileNotFoundError(f"{path}: no such file")
    try:
        f = h5py.File(path, "r")
    except OSError as e:
        raise ValueError(f"{path}: not an HDF5 file ({e})") from None
    with f:
        return _group(f)
