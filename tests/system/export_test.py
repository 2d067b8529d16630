#!/usr/bin/python3
"""`attain export` round trip, for a results file of each kind (a sweep, a parameter
sweep, an identification, a study of two experiments, a profile): every exported CSV
column equals the file's dataset it names (read with h5py: its `sources` in --json), bit
for bit (17 digits), a trace row by row with its task's id; the CSV files equal the JSON;
every dataset of at most two dimensions outside pyPESTO's groups and the layout tables is
exported; --csv into the folder that holds the results file is fine (no table is named
like it), and neither --csv nor --json, or a file that is not there, is refused.

    /usr/bin/python3 tests/system/export_test.py --attain build/attain --specs specs
"""

import argparse
import csv
import json
import math
import os
import re
import shutil
import subprocess
import sys
import tempfile

import h5py
import numpy as np

SKIPPED_GROUPS = ("optimization", "problem", "profiling")


def same(a, b):
    return (isinstance(a, float) and isinstance(b, float) and math.isnan(a) and math.isnan(b)) or a == b


def dataset_column(f, source):
    """The values `source` names: "/g/x", "/g/x[:, 2]"."""
    m = re.fullmatch(r"(.*?)(?:\[:, (\d+)\])?", source)
    d = f[m.group(1)][()]
    if m.group(2) is not None:
        d = d[:, int(m.group(2))]
    return [v.decode() if isinstance(v, bytes) else (float(v) if not isinstance(v, str) else v) for v in d]


def trace_ids(f, group, id_name):
    offsets = f[group + "/trace_offsets"][()]
    ids = f[group + "/" + id_name][()]
    return [float(ids[r]) for r in range(len(offsets) - 1) for _ in range(offsets[r], offsets[r + 1])]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--attain", required=True)
    ap.add_argument("--specs", required=True)
    a = ap.parse_args()
    a.attain, a.specs = os.path.abspath(a.attain), os.path.abspath(a.specs)
    work = tempfile.mkdtemp(prefix="attain_export_")
    passed = failed = 0

    def check(ok, what, detail=""):
        nonlocal passed, failed
        passed, failed = passed + bool(ok), failed + (not ok)
        print(("  ok    " if ok else "  FAIL  ") + what + ("" if ok or not detail else ": " + detail))

    def attain(*args):
        return subprocess.run([a.attain] + list(args), capture_output=True, text=True, cwd=work)

    files = {}
    for kind, args in [("sweep", ["sweep", os.path.join(a.specs, "double_integrator.toml")]),
                       ("parameter_sweep", ["sweep", os.path.join(a.specs, "double_integrator_x0_grid.toml")]),
                       ("identify", ["identify", os.path.join(a.specs, "identify_budworm_B_noise.toml")]),
                       ("study", ["identify", os.path.join(a.specs, "identify_robot_two_experiments.toml")])]:
        files[kind] = os.path.join(work, kind + ".h5")
        assert attain(*args, "-o", files[kind], "--threads", "2").returncode == 0, kind
    files["profile"] = os.path.join(work, "profile.h5")
    assert attain("profile", files["identify"], "-o", files["profile"], "--threads", "2").returncode == 0

    for kind, path in files.items():
        print(kind)
        j = attain("export", path, "--json")
        check(j.returncode == 0, "export --json exits 0", j.stderr[-300:])
        tables = json.loads(j.stdout)["tables"]
        out = os.path.join(work, "csv_" + kind)
        c = attain("export", path, "--csv", out)
        check(c.returncode == 0, "export --csv exits 0", c.stderr[-300:])
        listed = c.stdout.split()
        stem = os.path.basename(path)[:-3]
        check(sorted(os.path.basename(p) for p in listed) == sorted("%s_%s.csv" % (stem, t) for t in tables),
              "one CSV per table, listed, named <file>_<table>.csv")
        with h5py.File(path, "r") as f:
            sources = set()
            bad = []
            for name, t in tables.items():
                with open(os.path.join(out, "%s_%s.csv" % (stem, name)), newline="") as g:
                    rows = list(csv.reader(g))
                header, body = rows[0], rows[1:]
                if header != list(t["columns"]) or len(body) != t["rows"]:
                    bad.append("%s: the CSV's header or rows differ from the JSON's" % name)
                    continue
                for k, col in enumerate(header):
                    src = t["sources"][col]
                    values = t["columns"][col]
                    if " (by " in src:  # a trace's task id
                        want = trace_ids(f, t["group"], col)
                    else:
                        want = dataset_column(f, src)
                        sources.add(src.split("[")[0])
                    got_json = [float("nan") if v is None else v for v in values]
                    got_csv = [r[k] if isinstance(want[0] if want else "", str) else float(r[k]) for r in body]
                    if len(want) != len(got_json) or not all(same(x, y) for x, y in zip(want, got_json)):
                        bad.append("%s.%s differs from %s" % (name, col, src))
                    elif not all(same(x, y) for x, y in zip(want, got_csv)):
                        bad.append("%s.%s in the CSV differs from %s" % (name, col, src))
            check(not bad, "every column equals the dataset it names (%d tables)" % len(tables), "; ".join(bad[:5]))
            expected = set()

            def visit(name, obj):
                if name.split("/")[0] in SKIPPED_GROUPS or not isinstance(obj, h5py.Dataset):
                    return
                base = name.split("/")[-1]
                if base in ("attributes", "columns") or obj.ndim < 1 or obj.ndim > 2 or obj.size == 0:
                    return
                if base in ("trace", "trace_offsets"):
                    return
                if obj.dtype.kind == "O" and obj.ndim != 1:
                    return
                expected.add("/" + name)
            f.visititems(visit)
            check(expected <= sources, "every dataset of at most two dimensions is exported",
                  "missing %s" % sorted(expected - sources)[:5])
    r = attain("export", files["sweep"], "--csv", work)
    check(r.returncode == 0, "a folder that holds the results file is fine", r.stderr[-200:])
    r = attain("export", files["sweep"])
    check(r.returncode == 2 and "--csv DIR or --json" in r.stderr, "neither --csv nor --json is refused", r.stderr)
    r = attain("export", files["sweep"] + ".partial", "--json")
    check(r.returncode == 2, "a missing file is refused", r.stderr)
    shutil.rmtree(work, ignore_errors=True)
    print("%d passed, %d failed" % (passed, failed))
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
