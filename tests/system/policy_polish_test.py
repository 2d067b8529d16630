#!/usr/bin/env python3
"""The policy table's points are polished as single sweeps are (ctest policy_polish).

On the robot-load parameter sweep (specs/cylindrical_robot_load.toml, m_l from 0 to 10 kg):
  - every grid point's answer τ* (/policy/answer_tau_star) is polished and certified, and
    equals the polished τ* of a single sweep at that load to 1e-9 (every 5th point is run
    as a single sweep; its switching times agree to 1e-9 too);
  - a recall inside a cell whose corners share a switching structure (`attain policy --at`,
    the cell's midpoint, for every cell) interpolates the corners' polished τ* and switching
    times, polishes them at the asked load and certifies them, and then misses the target
    by less than the sweep's tolerance (interpolation alone, --no-polish, misses by up to
    1.6e-3 at m_l = 0.1: it is exact to second order in the grid's step only); its τ* is a
    single sweep's polished τ* at that load to 1e-9;
  - with --no-polish the table keeps the grid's τ* and says so.
"""

import argparse
import json
import os
import re
import subprocess
import sys
import tempfile

import h5py
import numpy as np

from checks import check, finish  # noqa: E402 (tests/system/checks.py, beside this script)


def text(v):
    return v.decode() if isinstance(v, bytes) else str(v)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--attain", required=True)
    ap.add_argument("--specs", required=True)
    args = ap.parse_args()
    spec_path = os.path.join(args.specs, "cylindrical_robot_load.toml")
    with open(spec_path) as f:
        spec_text = f.read()
    with tempfile.TemporaryDirectory() as work:
        table = os.path.join(work, "load.h5")
        subprocess.run([args.attain, "sweep", spec_path, "-o", table, "--threads", "2"], check=True,
                       capture_output=True)
        with h5py.File(table, "r") as f:
            g = f["policy"]
            values = g["values"][:, 0]
            answer = g["answer_tau_star"][:]
            grid = g["tau_star"][:]
            polished = g["polished"][:]
            polish = [text(v) for v in g["polish"][:]]
            switches = {c: g["switches_" + c][:] for c in ("F", "T")}
            tol = float(g.attrs["phi_tolerance"])
        check(bool(np.all(polished == 1)), "every one of the %d points is polished and certified (%s)"
              % (len(values), sorted(set(polish))))
        check(bool(np.all(np.abs(answer - grid) < 1e-3)) and bool(np.any(answer != grid)),
              "the answers are the polished τ*, beside the grid's")

        # Single sweeps at every 5th load: the base spec without [parameter_sweep], m_l set.
        base = re.sub(r"\n\[parameter_sweep\][^\[]*", "\n", spec_text)
        worst_tau, worst_switch = 0.0, 0.0
        for p in range(0, len(values), 5):
            single = os.path.join(work, "single_%d.toml" % p)
            with open(single, "w") as f:
                f.write(base + "\n[parameters]\nm_l = %r\n" % float(values[p]))
            out = os.path.join(work, "single_%d.h5" % p)
            subprocess.run([args.attain, "sweep", single, "-o", out, "--threads", "2"], check=True,
                           capture_output=True)
            with h5py.File(out, "r") as f:
                s = f["sweep"]
                tau = float(s.attrs["answer_tau_star"])
                certified = text(s.attrs["answer"]) == "polished and certified"
                single_switches = {c: f["sweep/polished/switching_times/" + c][()] for c in ("F", "T")}
            check(certified, "the single sweep at m_l = %g is polished and certified" % values[p])
            worst_tau = max(worst_tau, abs(tau - answer[p]))
            for c in ("F", "T"):
                row = switches[c][p][np.isfinite(switches[c][p])]
                sw = np.atleast_1d(single_switches[c])
                if row.size == sw.size:
                    worst_switch = max(worst_switch, float(np.max(np.abs(row - sw))) if sw.size else 0.0)
                else:
                    check(False, "m_l = %g: %s switches %d times in the table, %d in the single sweep"
                          % (values[p], c, row.size, sw.size))
        check(worst_tau <= 1e-9, "each point's τ* equals the single sweep's polish: worst |Δτ*| = %.2e"
              % worst_tau)
        check(worst_switch <= 1e-9, "and its switching times: worst |Δs| = %.2e" % worst_switch)

        # A recall at every cell's midpoint.
        worst_phi, worst_interpolated, recalled, recall_tau = 0.0, 0.0, 0, {}
        for k in range(len(values) - 1):
            mid = 0.5 * (values[k] + values[k + 1])
            p = subprocess.run([args.attain, "policy", table, "--at", "m_l=%r" % mid, "--json"],
                               capture_output=True, text=True)
            if not check(p.returncode == 0, "policy --at m_l=%g" % mid):
                continue
            r = json.loads(p.stdout)
            if r["method"] != "interpolated":
                continue  # a change of structure: the nearest point's policy, said so
            recalled += 1
            check(r["polished"] and r["polished_here"],
                  "m_l = %g: interpolated from polished corners, polished there (%s)" % (mid, r["polish"]))
            worst_phi = max(worst_phi, r["simulated"]["phi"])
            recall_tau[round(mid, 6)] = r["tau"]
            if k % 10 == 0:  # interpolation alone, for the record
                q = subprocess.run([args.attain, "policy", table, "--at", "m_l=%r" % mid, "--json", "--no-polish"],
                                   capture_output=True, text=True, check=True)
                worst_interpolated = max(worst_interpolated, json.loads(q.stdout)["simulated"]["phi"])
        check(recalled >= len(values) - 3, "%d of %d cells interpolated" % (recalled, len(values) - 1))
        check(worst_phi < tol, "every interpolated recall reaches the target: worst φ = %.3g (tolerance %g)"
              % (worst_phi, tol))
        print("     interpolation alone (--no-polish) at every 10th cell: worst φ = %.3g" % worst_interpolated)
        # The polished recall is the single sweep's polished τ* at those loads.
        for mid in (0.1, 5.1):
            single = os.path.join(work, "single_mid.toml")
            with open(single, "w") as f:
                f.write(base + "\n[parameters]\nm_l = %r\n" % mid)
            out = os.path.join(work, "single_mid.h5")
            subprocess.run([args.attain, "sweep", single, "-o", out, "--overwrite"], check=True, capture_output=True)
            with h5py.File(out, "r") as f:
                tau = float(f["sweep"].attrs["answer_tau_star"])
            got = recall_tau.get(round(mid, 6), float("nan"))
            check(abs(got - tau) <= 1e-9, "the recall at m_l = %g is the single sweep's τ* %.10f: |Δ| = %.2e"
                  % (mid, tau, abs(got - tau)))

        # A file from before the polish of every point (no answer_tau_star, polished, polish)
        # is still read: not polished, the grid's τ* its answer.
        old = os.path.join(work, "old.h5")
        with open(table, "rb") as src, open(old, "wb") as dst:
            dst.write(src.read())
        added = {"answer_tau_star", "polished", "polish"}
        with h5py.File(old, "r+") as f:
            g = f["policy"]
            for name in added:
                del g[name]
            listed = g["columns"][()]
            kept = np.array([r for r in listed if text(r["name"]) not in added], dtype=listed.dtype)
            del g["columns"]
            g.create_dataset("columns", data=kept)
        p = subprocess.run([args.attain, "policy", old, "--at", "m_l=5.1", "--json", "--ignore-checksum"],
                           capture_output=True, text=True)
        if check(p.returncode == 0, "a table from before the polish is read (%s)" % p.stderr.strip()[:200]):
            r = json.loads(p.stdout)
            check(not r["polished"] and r["polished_here"],
                  "its recall interpolates the grid's switching times, then polishes them at m_l = 5.1")
        p = subprocess.run([args.attain, "show", old, "--json", "--ignore-checksum"], capture_output=True, text=True)
        if check(p.returncode == 0, "and shown"):
            shown = json.loads(p.stdout)
            points = shown.get("points") or shown.get("policy", {}).get("points", [])
            check(bool(points) and all(q["tau_star_source"] == "the grid's" for q in points),
                  "its points' answer is the grid's τ*")

        # --no-polish keeps the grid's τ*.
        unpolished = os.path.join(work, "load_grid.h5")
        subprocess.run([args.attain, "sweep", spec_path, "-o", unpolished, "--no-polish"], check=True,
                       capture_output=True)
        with h5py.File(unpolished, "r") as f:
            g = f["policy"]
            check(bool(np.all(g["polished"][:] == 0)) and
                  bool(np.array_equal(g["answer_tau_star"][:], g["tau_star"][:], equal_nan=True)),
                  "--no-polish: the grid's τ* is the answer, polished = 0")
            check(all(text(v) == "not polished (--no-polish)" for v in g["polish"][:]), "and says so")
    return finish()


if __name__ == "__main__":
    sys.exit(main())
