#!/usr/bin/env python3
"""The PEtab benchmark collection (Benchmarking-Initiative/Benchmark-Models-PEtab) through attain:
every model checked (`attain petab check`); for the supported ones the simulations at the nominal
parameters (`attain petab simulate`) against the collection's simulatedData, and -ln L.

    petab_benchmarks.py ATTAIN COLLECTION [--models A,B] [--markdown FILE]

COLLECTION is the folder that holds Benchmark-Models/. Prints one row per model; --markdown
writes the table docs/petab.md shows.
"""
import argparse
import json
import math
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import pandas as pd


def first_line(text, root=""):
    """The error of attain's stderr, without the collection's folder and the parenthesised hints."""
    lines = [l for l in text.strip().splitlines() if l.strip() and not l.startswith("attain: compil")]
    line = lines[-1] if lines else ""
    line = line.replace("attain: error: ", "").replace(str(root) + "/", "")
    for hint in (" (attain reads SBML", " (its compile takes", " (stiff, or"):
        line = line.split(hint)[0]
    return line


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("attain")
    ap.add_argument("collection")
    ap.add_argument("--models", default="")
    ap.add_argument("--markdown", default="")
    args = ap.parse_args()
    root = Path(args.collection) / "Benchmark-Models"
    wanted = [m for m in args.models.split(",") if m]
    models = sorted(p for p in root.iterdir() if p.is_dir() and (not wanted or p.name in wanted))
    rows = []
    with tempfile.TemporaryDirectory() as scratch:
        for model in models:
            yamls = sorted(model.glob("*.yaml"))
            problem = next((y for y in yamls if y.stem == model.name), yamls[0] if yamls else None)
            row = {"model": model.name}
            if problem is None:
                row["status"] = "no YAML file"
                rows.append(row)
                continue
            check = subprocess.run([args.attain, "petab", "check", str(problem), "--json"], capture_output=True,
                                   text=True)
            if check.returncode != 0:
                row["status"] = "refused: " + first_line(check.stderr, root)
                rows.append(row)
                print(f"{model.name:36s} {row['status'][:200]}", flush=True)
                continue
            summary = json.loads(check.stdout)
            row.update(states=summary["model"]["states"], estimated=summary["estimated"],
                       conditions=summary["conditions"], measurements=summary["measurements"])
            output = Path(scratch) / f"{model.name}.tsv"
            start = time.perf_counter()
            sim = subprocess.run([args.attain, "petab", "simulate", str(problem), "--json", "--output", str(output)],
                                 capture_output=True, text=True)
            row["seconds"] = time.perf_counter() - start
            if sim.returncode != 0:
                row["status"] = f"simulation failed (exit {sim.returncode}): " + first_line(sim.stderr, root)
                rows.append(row)
                print(f"{model.name:36s} {row['status'][:200]}", flush=True)
                continue
            result = json.loads(sim.stdout)
            row["nllh"] = -result["llh"]
            ours = pd.read_csv(output, sep="\t")
            reference = sorted(model.glob("simulatedData*.tsv"))
            if reference:
                theirs = pd.read_csv(reference[0], sep="\t")
                if len(theirs) == len(ours):
                    # Matched as the test suite's evaluate.py matches them: sorted by observable,
                    # conditions and time, then by the simulation itself (replicates).
                    keys = [c for c in ("observableId", "simulationConditionId", "preequilibrationConditionId",
                                        "time") if c in ours.columns and c in theirs.columns]
                    ours = ours.fillna("").sort_values(by=keys + ["simulation"])
                    theirs = theirs.fillna("").sort_values(by=keys + ["simulation"])
                    # A simulatedData written for another version of the problem shows it in
                    # the columns that should be the measurement table's.
                    differ = [c for c in ("observableId", "simulationConditionId", "preequilibrationConditionId")
                              if c in keys and list(ours[c].astype(str)) != list(theirs[c].astype(str))]
                    if differ:
                        row["note"] = "simulatedData's rows differ from the measurement table in " + ", ".join(differ)
                    a = ours["simulation"].to_numpy(float)
                    b = theirs["simulation"].to_numpy(float)
                    row["max_abs"] = float(abs(a - b).max())
                    row["max_rel"] = float((abs(a - b) / (abs(b) + 1e-12)).max())
                else:
                    row["note"] = f"simulatedData has {len(theirs)} rows, the measurement table {len(ours)}"
            else:
                row["note"] = "no simulatedData"
            row["status"] = "supported"
            rows.append(row)
            print(f"{model.name:36s} supported  -lnL {row['nllh']:.6f}  max |Δsim| {row.get('max_abs', math.nan):.2e}"
                  f"  rel {row.get('max_rel', math.nan):.2e}  {row['seconds']:.1f} s  {row.get('note', '')}", flush=True)
    if args.markdown:
        with open(args.markdown, "w") as out:
            out.write("| model | supported | states | estimated | conditions | measurements | "
                      "max abs Δ simulation | max rel Δ | −ln L at nominal |\n|---|---|---|---|---|---|---|---|---|\n")
            for r in rows:
                if r["status"] == "supported":
                    note = f" ({r['note']})" if r.get("note") else ""
                    out.write(f"| {r['model']} | yes | {r['states']} | {r['estimated']} | {r['conditions']} | "
                              f"{r['measurements']} | {r.get('max_abs', math.nan):.1e} | "
                              f"{r.get('max_rel', math.nan):.1e}{note} | {r['nllh']:.4f} |\n")
                else:
                    out.write(f"| {r['model']} | no: {r['status']} | | | | | | | |\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
