#!/usr/bin/python3
"""Checks that an identification file carries pyPESTO's result layout.

    /usr/bin/python3 tests/pypesto_layout_test.py --attain build/attain --specs specs

Runs `attain identify` on specs/identify_budworm_B.toml and reads the file as
pypesto.store.read_result does (pyPESTO itself is not packaged for Debian 12): for
every group /optimization/results/{id}, each OptimizerResult key is a dataset or an
attribute; /problem holds lb, ub and x_names (bytes, which pyPESTO decodes). The
values must agree with /identify: one group per start, x = the estimate and x0 =
the start on the search scale (ln for log-scale parameters), fval = the cost.
Ends with "N passed, N failed" and exits non-zero on any failure.
"""

import argparse
import os
import subprocess
import sys
import tempfile

import h5py
import numpy as np

# pypesto.optimize.result.OptimizerResult's keys, as its HDF5 reader looks them up.
OPTIMIZER_RESULT_KEYS = ["id", "x", "fval", "grad", "hess", "res", "sres", "n_fval", "n_grad",
                         "n_hess", "n_res", "n_sres", "x0", "fval0", "history", "exitflag",
                         "time", "message", "optimizer"]


def read_like_pypesto(f, opt_id):
    group = f["/optimization/results/%s" % opt_id]
    result = {}
    for key in OPTIMIZER_RESULT_KEYS:
        if key in group:
            result[key] = group[key][:]
        elif key in group.attrs:
            result[key] = group.attrs[key]
    return result


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--attain", required=True)
    ap.add_argument("--specs", required=True)
    args = ap.parse_args()
    passed = failed = 0

    def check(ok, what):
        nonlocal passed, failed
        print(("  ok    " if ok else "  FAIL  ") + what)
        passed += ok
        failed += not ok

    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "budworm_B.h5")
        subprocess.run([args.attain, "identify", os.path.join(args.specs, "identify_budworm_B.toml"),
                        "-o", out, "--threads", "2"], check=True, stdout=subprocess.DEVNULL, timeout=300)
        with h5py.File(out, "r") as f:
            ident = f["/identify"]
            names = [n.decode() if isinstance(n, bytes) else n for n in ident.attrs["parameter_names"]]
            scales = [s.decode() if isinstance(s, bytes) else s for s in ident.attrs["parameter_scales"]]
            ids = list(ident["start_id"][:])
            cost = ident["cost"][:]
            estimates = ident["estimates"][:]
            starts = ident["starts"][:]

            def to_theta(alpha):
                return np.array([np.log(a) if s == "log" else a for a, s in zip(alpha, scales)])

            check("/optimization/results" in f, "/optimization/results exists")
            groups = sorted(f["/optimization/results"].keys(), key=int)
            check(groups == [str(i) for i in ids], "one group per start, named by its id (%d)" % len(groups))
            problem = f["/problem"]
            x_names = [n.decode() for n in problem["x_names"][:]]
            check(x_names == names, "/problem/x_names decode to the estimated parameters %s" % x_names)
            lower = np.array(ident.attrs["lower"])
            upper = np.array(ident.attrs["upper"])
            check(np.allclose(problem["lb"][:], to_theta(lower)) and np.allclose(problem["ub"][:], to_theta(upper)),
                  "/problem lb, ub are the bounds on the search scale")
            all_match = True
            for row, opt_id in enumerate(ids):
                r = read_like_pypesto(f, opt_id)
                needed = {"id", "x", "x0", "fval", "n_fval", "exitflag", "time", "message", "optimizer"}
                if not needed <= set(r):
                    all_match = False
                    print("    start %d lacks %s" % (opt_id, sorted(needed - set(r))))
                    continue
                same = (r["id"] == str(opt_id) and r["fval"] == cost[row]
                        and np.allclose(r["x"], to_theta(estimates[row]), rtol=1e-14, atol=0)
                        and np.allclose(r["x0"], to_theta(starts[row]), rtol=1e-14, atol=0))
                if not same:
                    all_match = False
                    print("    start %d: %s" % (opt_id, r))
            check(all_match, "every start's id, x, x0 and fval agree with /identify")
            best = min(ids, key=lambda i: read_like_pypesto(f, i)["fval"])
            check(best == ident.attrs["best_start"], "the least fval is the best start (%d)" % best)
    print("%d passed, %d failed" % (passed, failed))
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
