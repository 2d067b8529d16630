#!/usr/bin/python3
"""The attribute layouts, as a results file carries them, against the files and the docs:

    /usr/bin/python3 tests/system/layout_test.py --attain build/attain --specs specs [--docs docs/results.md]
    /usr/bin/python3 tests/system/layout_test.py --attain build/attain --specs specs --print-docs

Makes one results file of each kind (a sweep, a parameter sweep, an identification and
its profiles), and for every group with an `attributes` table checks that
- every attribute the group carries is listed there, with its type;
- docs/results.md has a table "Attributes of `GROUP`" listing exactly the table's
  attributes with the same types (the root's table is the union over the kinds).
--print-docs prints those tables from the files, for the docs.
Ends with "N passed, N failed"; exit 1 on any failure.
"""
import argparse, os, re, subprocess, sys, tempfile

import h5py
import numpy as np


def kind_of(value):
    """The layout's type word for an attribute's value as h5py reads it."""
    if isinstance(value, (bytes, str)):
        return "string"
    a = np.asarray(value)
    if a.ndim == 0:
        return "int" if a.dtype.kind in "iu" else "double"
    if a.dtype.kind in "SOU":
        return "strings"
    return "doubles"


def text(v):
    return v.decode() if isinstance(v, bytes) else str(v)


def layouts(path):
    """{group: [(name, type, description)]} for every group with an `attributes` table."""
    out = {}
    with h5py.File(path, "r") as f:
        def visit(name, obj):
            if isinstance(obj, h5py.Group) and "attributes" in obj and isinstance(obj["attributes"], h5py.Dataset):
                out["/" + name] = [(text(e["name"]), text(e["type"]), text(e["description"])) for e in obj["attributes"][()]]
        if "attributes" in f:
            out["/"] = [(text(e["name"]), text(e["type"]), text(e["description"])) for e in f["attributes"][()]]
        f.visititems(visit)
    return out


def carried(path, group):
    with h5py.File(path, "r") as f:
        return {k: kind_of(v) for k, v in f[group].attrs.items()}


def docs_tables(path):
    """{group: {name: type}} from the "Attributes of `G`" tables of the docs."""
    tables, group = {}, None
    for line in open(path, encoding="utf-8"):
        m = re.match(r"^#+ Attributes of (.*)$", line)
        if m:
            groups = re.findall(r"`([^`]+)`", m.group(1))
            group = groups
            for g in groups:
                tables[g] = {}
            continue
        if group and line.startswith("| `"):
            cells = [c.strip() for c in line.strip().strip("|").split("|")]
            for name in re.findall(r"`([^`]+)`", cells[0]):
                for g in group:
                    tables[g][name] = cells[1]
        elif group and not line.startswith("|") and line.strip():
            group = None
    return tables


OBSERVABLES_SPEC = """model = "budworm"
[observables]
larvae = "B / S"
greenness = "scale * E + offset"
[observable_parameters]
scale = 0.8
offset = 0.1
[problem]
x0 = [10000.0, 0.2, 3000.0]
[input]
kind = "constant"
value = [0.2]
[data]
t_end = 5.0
samples = 20
[estimate]
names = ["a", "scale"]
lower = [0.05, 0.1]
upper = [5.0, 10.0]
[multistart]
starts = 4
"""


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--attain", required=True)
    ap.add_argument("--specs", required=True)
    ap.add_argument("--docs", default=os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "docs", "results.md"))
    ap.add_argument("--print-docs", action="store_true")
    args = ap.parse_args()
    tmp = tempfile.mkdtemp(prefix="attain_layout_")
    runs = [
        ("sweep", ["sweep", os.path.join(args.specs, "double_integrator.toml")]),
        ("parameter_sweep", ["sweep", os.path.join(args.specs, "double_integrator_x0_grid.toml")]),
        ("identify", ["identify", os.path.join(args.specs, "identify_budworm_B_noise.toml")]),
        ("study", ["identify", os.path.join(args.specs, "identify_robot_two_experiments.toml")]),
        ("observables study", ["identify", os.path.join(args.specs, "identify_budworm_observables.toml")]),
        ("observables", ["identify", os.path.join(tmp, "observables.toml")]),
    ]
    # One experiment seen through [observables], as the study above is in two.
    with open(os.path.join(tmp, "observables.toml"), "w") as f:
        f.write(OBSERVABLES_SPEC)
    files = {}
    for kind, cmd in runs:
        files[kind] = os.path.join(tmp, kind + ".h5")
        subprocess.run([args.attain] + cmd + ["-o", files[kind]], check=True, capture_output=True)
    files["profile"] = os.path.join(tmp, "profile.h5")
    subprocess.run([args.attain, "profile", files["identify"], "-o", files["profile"], "--combination", "a+beta"],
                   check=True, capture_output=True)

    passed = failed = 0

    def check(ok, what, detail=""):
        nonlocal passed, failed
        if ok:
            passed += 1
            print("  ok    " + what)
        else:
            failed += 1
            print("  FAIL  " + what + (": " + detail if detail else ""))

    merged = {}  # group -> {name: (type, description)}, the root's over the kinds
    for kind, path in files.items():
        for group, entries in layouts(path).items():
            declared = {n: t for n, t, _ in entries}
            attrs = carried(path, group)
            extra = {n: t for n, t in attrs.items() if n not in declared}
            wrong = {n: (t, declared[n]) for n, t in attrs.items() if n in declared and declared[n] != t}
            check(not extra and not wrong, f"{kind} {group}: every attribute is in its layout, with its type",
                  f"not in the layout {extra}, of another type {wrong}")
            # A study's experiment groups share a layout whatever the experiment's name.
            generic = re.sub(r"^/identify/experiments/[^/]+/", "/identify/experiments/<name>/", group)
            for n, t, d in entries:
                merged.setdefault(generic, {}).setdefault(n, (t, d))
    check(set(merged) >= {"/", "/sweep", "/sweep/optimal", "/sweep/polished", "/policy", "/identify", "/profile"},
          "the layouts cover the groups of every kind", str(sorted(merged)))
    if args.print_docs:
        for group in sorted(merged):
            print(f"\n### Attributes of `{group}`\n| attribute | type | meaning |\n|---|---|---|")
            for n, (t, d) in merged[group].items():
                print(f"| `{n}` | {t} | {d} |")
        return 0
    documented = docs_tables(args.docs)
    for group, entries in sorted(merged.items()):
        in_docs = documented.get(group)
        if in_docs is None:
            check(False, f"docs/results.md has a table 'Attributes of `{group}`'")
            continue
        want = {n: t for n, (t, _) in entries.items()}
        missing = sorted(set(want) - set(in_docs))
        unknown = sorted(set(in_docs) - set(want))
        typed = sorted(n for n in want if n in in_docs and in_docs[n] != want[n])
        check(not missing and not unknown and not typed, f"docs/results.md lists the attributes of {group} as the file does",
              f"missing {missing}, not in the layout {unknown}, of another type {typed}")
    print(f"{passed} passed, {failed} failed")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
