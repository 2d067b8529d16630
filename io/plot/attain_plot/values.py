"""HDF5 values as plain Python/numpy values (bytes or numpy scalars as str, NaN-padded
arrays, datasets that may be missing)."""

import h5py
import numpy as np


def text(value):
    """An HDF5 string attribute or element as str (h5py may give bytes or numpy scalars)."""
    if isinstance(value, (bytes, np.bytes_)):
        return value.decode("utf-8", "replace")
    if isinstance(value, np.ndarray) and value.shape == ():
        return text(value[()])
    return str(value)


def texts(value, count, default):
    """A string-array attribute as a list of `count` str, padded with default(i)."""
    out = []
    if value is not None:
        arr = np.atleast_1d(np.asarray(value, dtype=object))
        out = [text(v) for v in arr]
    out = out[:count]
    while len(out) < count:
        out.append(default(len(out)))
    return out


def floats(value, count):
    """A numeric attribute as a float array of length count (NaN-padded)."""
    out = np.full(count, np.nan)
    if value is not None:
        try:
            arr = np.atleast_1d(np.asarray(value, dtype=float)).ravel()
        except (TypeError, ValueError):
            arr = np.array([])
        k = min(count, arr.size)
        out[:k] = arr[:k]
    return out


def dataset(group, path, ndim=None):
    """group[path][()] as a numpy array, or None when missing or not a dataset."""
    if group is None:
        return None
    try:
        obj = group.get(path)
    except (KeyError, ValueError, OSError):
        return None
    if not isinstance(obj, h5py.Dataset):
        return None
    try:
        arr = obj[()]
    except (OSError, ValueError, TypeError):
        return None
    arr = np.asarray(arr)
    if ndim == 1:
        arr = arr.ravel()
    elif ndim == 2 and arr.ndim == 1:
        arr = arr.reshape(-1, 1)
    return arr


def numeric(arr):
    if arr is None:
        return None
    try:
        return np.asarray(arr, dtype=float)
    except (TypeError, ValueError):
        return None


def subgroup(group, name):
    obj = group.get(name) if group is not None else None
    return obj if isinstance(obj, h5py.Group) else None
