#!/usr/bin/python3
"""Compares two attain results files bit for bit, except timing and provenance
(a trace's thread_seconds field included):
every dataset and attribute of the first must be in the second with the same
value (the second may hold more: an MPI run's /mpi provenance).

    /usr/bin/python3 tests/system/compare_results.py A.h5 B.h5     # prints "identical" or the differences
"""
import sys, h5py, numpy as np
SKIP = {"wall_seconds", "cpu_seconds", "created_utc", "command", "threads", "host_cores", "attain_version", "spec_path",
        "time", "mpi", "mpi_ranks", "mpi_threads", "mpi_hosts", "seconds",
        # a profile's: the identification it started from (a path, as spec_path) and
        # pyPESTO's profile timings
        "identification_file", "time_total", "time_path"}
TIMING_FIELDS = {"thread_seconds"}
def cmp(a, b, path, out):
    for k, v in a.attrs.items():
        if k in SKIP: continue
        if k not in b.attrs: out.append(f"{path}@{k}: missing"); continue
        w = b.attrs[k]
        if not eq(v, w): out.append(f"{path}@{k}: {v!r} != {w!r}")
    if isinstance(a, h5py.Dataset):
        if a.name.split('/')[-1] in SKIP: return
        x, y = a[()], b[()]
        # A ragged table with named fields (a task's trace): its timing field is skipped too.
        fields = [f.decode() if isinstance(f, bytes) else str(f) for f in a.attrs.get("fields", [])]
        if fields and x.ndim == 2 and x.shape[1] == len(fields) and np.shape(y) == x.shape:
            keep = [i for i, f in enumerate(fields) if f not in TIMING_FIELDS]
            x, y = x[:, keep], y[:, keep]
        if not eq(x, y): out.append(f"{path}: data differ")
        return
    for k in a:
        if k in SKIP: continue
        if k not in b: out.append(f"{path}/{k}: missing"); continue
        cmp(a[k], b[k], f"{path}/{k}", out)
def eq(x, y):
    x = np.asarray(x); y = np.asarray(y)
    if x.shape != y.shape: return False
    if x.dtype.kind in "fc": return np.array_equal(x, y, equal_nan=True)
    return np.array_equal(x, y)
out = []
with h5py.File(sys.argv[1]) as a, h5py.File(sys.argv[2]) as b:
    cmp(a, b, "", out)
print("\n".join(out) if out else "identical")
sys.exit(1 if out else 0)
