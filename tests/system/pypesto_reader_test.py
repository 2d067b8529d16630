#!/usr/bin/python3
"""pyPESTO reads attain's identification files: its own reader and plots, not a copy of them.

    /usr/bin/python3 tests/system/pypesto_reader_test.py --attain build/attain --specs specs

Runs `attain identify` on every shipped identification spec (specs/identify_*.toml) and
loads each file with pyPESTO's `pypesto.store.read_result`, then draws pyPESTO's
`visualize.waterfall`, `visualize.parameters` and `visualize.optimizer_history` from what
it read (with `--pypesto-history`, the history is each start's trace, read by pyPESTO's
Hdf5History; a file without it is read too). pyPESTO is taken from
PYPESTO_SRC (a checkout: the folder holding `pypesto/`), else an installed pyPESTO, else
the copy of pyPESTO 0.6.0 in third_party/pypesto. When none imports (its dependencies are
Debian packages: scripts/install-deps.sh), the test says so and exits 77, which ctest
reports as skipped.

What pyPESTO reads must be what attain computed: one OptimizerResult per start; the
problem's names, scales ("lin", "log") and bounds on the search scale; for a start that
converged x and x0 on the search scale, fval = the cost, fval0, grad and the Gauss-Newton
hess; for a failed one what pyPESTO itself keeps for a start whose objective raised (x0,
no x, fval = inf, exitflag = -1). Ends with "N passed, N failed"; exit 1 on any failure.
"""
import argparse, glob, importlib, logging, os, subprocess, sys, tempfile

import h5py
import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
SKIP = 77


class Results:
    def __init__(self):
        self.passed = self.failed = 0

    def check(self, ok, what, detail=""):
        if ok:
            self.passed += 1
        else:
            self.failed += 1
            print("  FAIL  " + what + (": " + detail if detail else ""))


def import_pypesto():
    """pyPESTO as the docstring says, or (None, why)."""
    src = os.environ.get("PYPESTO_SRC")
    candidates = [src] if src else [None, os.path.join(HERE, "..", "..", "third_party", "pypesto")]
    errors = []
    for path in candidates:
        if path is not None:
            sys.path.insert(0, os.path.abspath(path))
        try:
            pypesto = importlib.import_module("pypesto")
            importlib.import_module("pypesto.store")
            importlib.import_module("pypesto.visualize")
            return pypesto, None
        except Exception as e:  # ImportError, or a dependency's own error
            errors.append("%s: %s" % (path or "installed", e))
            for name in [m for m in sys.modules if m == "pypesto" or m.startswith("pypesto.")]:
                del sys.modules[name]
            if path is not None:
                sys.path.remove(os.path.abspath(path))
    return None, "; ".join(errors)


def decode(values):
    return [v.decode() if isinstance(v, bytes) else str(v) for v in values]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--attain", required=True)
    ap.add_argument("--specs", required=True)
    a = ap.parse_args()
    pypesto, why = import_pypesto()
    if pypesto is None:
        print("SKIPPED: pyPESTO is not importable (%s); set PYPESTO_SRC to a checkout, or run "
              "scripts/install-deps.sh for its dependencies" % why)
        return SKIP
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from pypesto import store, visualize
    logging.getLogger("pypesto").setLevel(logging.ERROR)  # "no profiling result" is expected
    print("pyPESTO %s from %s" % (pypesto.__version__, os.path.dirname(pypesto.__file__)))

    r = Results()
    d = tempfile.mkdtemp(prefix="attain_pypesto_")
    specs = sorted(glob.glob(os.path.join(a.specs, "identify_*.toml")))
    r.check(len(specs) >= 5, "every shipped identification spec is found", str(specs))
    # A PEtab problem's identification too (its parameter ids are PEtab's).
    boehm = os.path.join(HERE, "..", "..", "third_party", "benchmark_models", "Boehm_JProteomeRes2014",
                         "Boehm_JProteomeRes2014.yaml")
    specs.append(os.path.abspath(boehm))
    failed_starts_seen = 0
    for spec in specs:
        name = os.path.splitext(os.path.basename(spec))[0]
        out = os.path.join(d, name + ".h5")
        extra = ["--starts", "10"] if spec.endswith(".yaml") else []
        p = subprocess.run([a.attain, "identify", spec, "-o", out, "--threads", "2", "--pypesto-history"] + extra,
                           capture_output=True, text=True)
        r.check(p.returncode == 0, name + ": attain identify runs", p.stderr[-300:])
        if p.returncode != 0:
            continue
        try:
            result = store.read_result(out)
        except Exception as e:
            r.check(False, name + ": pypesto.store.read_result reads the file", repr(e))
            continue
        with h5py.File(out) as f:
            g = f["identify"]
            names = decode(g.attrs["parameter_names"])
            scales = decode(g.attrs["parameter_scales"])
            lower, upper = g.attrs["lower"], g.attrs["upper"]
            failed = g["failed"][:]
            cost, cost0 = g["cost"][:], g["cost0"][:]
            starts, estimates = g["starts"][:], g["estimates"][:]
            start_id = g["start_id"][:]
            gradient, hessian = g["gradient"][:], g["hessian"][:]
            offset = g.attrs["cost_offset"]  # fval is -ln L = J + offset with Gaussian noise, J otherwise
            evaluations = g["evaluations"][:]
            fields = decode(g["trace"].attrs["fields"])
            trace, offsets = g["trace"][:], g["trace_offsets"][:]
        log = np.array([s == "log" for s in scales])
        theta = lambda alpha: np.where(log, np.log(np.where(log, alpha, 1.0)), alpha)
        prob = result.problem
        r.check(list(prob.x_names) == names, name + ": the problem's x_names", str(prob.x_names))
        r.check(list(prob.x_scales) == ["log" if s == "log" else "lin" for s in scales],
                name + ": x_scales in pyPESTO's words", str(prob.x_scales))
        r.check(np.allclose(prob.lb, theta(lower)) and np.allclose(prob.ub, theta(upper)) and prob.dim == len(names),
                name + ": bounds on the search scale", "%s %s" % (prob.lb, prob.ub))
        opt = result.optimize_result.list
        r.check(len(opt) == len(start_id), name + ": one OptimizerResult per start", "%d" % len(opt))
        fvals = [o.fval for o in opt]
        r.check(all(fvals[i] <= fvals[i + 1] for i in range(len(fvals) - 1)), name + ": sorted by fval, as pyPESTO sorts")
        row = {int(s): k for k, s in enumerate(start_id)}
        for o in opt:
            k = row[int(o.id)]
            what = "%s start %s" % (name, o.id)
            if failed[k]:
                failed_starts_seen += 1
                r.check(o.fval == np.inf and o.exitflag == -1 and o.x is None, what + ": failed as pyPESTO keeps it",
                        "fval %s exitflag %s x %s" % (o.fval, o.exitflag, o.x))
                r.check(np.allclose(o.x0, theta(starts[k])), what + ": x0 of a failed start")
                continue
            r.check(o.fval == cost[k] + offset and o.fval0 == cost0[k] + offset, what + ": fval and fval0",
                    "%s %s" % (o.fval, o.fval0))
            r.check(np.allclose(o.x, theta(estimates[k]), rtol=1e-12, atol=1e-300) and
                    np.allclose(o.x0, theta(starts[k]), rtol=1e-12, atol=1e-300), what + ": x and x0 on the search scale")
            r.check(o.exitflag in (0, 1, 2), what + ": exitflag in scipy's convention", str(o.exitflag))
            # The start's trace as pyPESTO's history of it (Hdf5History, read lazily from the file).
            mine = trace[offsets[k]:offsets[k + 1]]
            h = o.history
            try:
                ok = h is not None and len(h) == len(mine) > 0
                r.check(ok, what + ": its history has an entry per traced iterate",
                        "%s vs %d" % (None if h is None else len(h), len(mine)))
                if ok:
                    cost_at = fields.index("cost")
                    x = np.array(h.get_x_trace())
                    r.check(np.array_equal(np.array(h.get_fval_trace()), mine[:, cost_at] + offset) and
                            np.allclose(x, theta(mine[:, fields.index("thread_seconds") + 1:]), rtol=1e-12, atol=1e-300),
                            what + ": the history's fval and x are the trace's")
                    r.check(h.n_fval == evaluations[k] and h.get_fval_trace()[-1] == o.fval,
                            what + ": the history's counts, and its end is the result")
            except Exception as e:
                r.check(False, what + ": pyPESTO reads its history", repr(e))
            r.check(o.n_fval >= 1 and 0 <= o.n_grad <= o.n_fval, what + ": evaluation counts", "%s %s" % (o.n_fval, o.n_grad))
            q = len(names)
            ok = o.grad is not None and o.hess is not None and o.grad.shape == (q,) and o.hess.shape == (q, q)
            r.check(ok, what + ": grad and hess", "%s %s" % (o.grad, o.hess))
            if ok:
                r.check(np.array_equal(o.grad, gradient[k]) and np.array_equal(o.hess, hessian[k]),
                        what + ": grad and hess are attain's")
                # The Gauss-Newton Hessian SᵀS is symmetric and positive semidefinite.
                r.check(np.allclose(o.hess, o.hess.T) and np.linalg.eigvalsh(o.hess).min() >= -1e-8 * max(1.0, np.abs(o.hess).max()),
                        what + ": hess symmetric, positive semidefinite")
        # pyPESTO's own plots draw from what its reader read.
        for plot in ("waterfall", "parameters", "optimizer_history"):
            try:
                getattr(visualize, plot)(result)
                png = os.path.join(d, "%s_%s.png" % (name, plot))
                plt.gcf().savefig(png)
                plt.close("all")
                r.check(os.path.getsize(png) > 5000, name + ": pypesto.visualize." + plot + " draws it")
            except Exception as e:
                r.check(False, name + ": pypesto.visualize." + plot + " draws it", repr(e))
    # Without --pypesto-history: no /history, and pyPESTO reads the starts without one.
    plain = os.path.join(d, "plain.h5")
    p = subprocess.run([a.attain, "identify", specs[0], "-o", plain, "--threads", "2"], capture_output=True, text=True)
    if p.returncode == 0:
        with h5py.File(plain) as f:
            r.check("history" not in f and f["identify/trace"].shape[0] > 0,
                    "by default the traces are attain's own (/identify/trace), not pyPESTO's /history")
        try:
            res = store.read_result(plain)
            r.check(all(o.history is None for o in res.optimize_result.list), "pyPESTO reads it, without histories")
        except Exception as e:
            r.check(False, "pyPESTO reads a file without /history", repr(e))
    r.check(failed_starts_seen > 0, "some shipped spec has failed starts (the two-link arm's), so their layout was checked")

    # Profiles: `attain profile` on the noisy budworm, read as pyPESTO's profile result.
    ident = os.path.join(d, "identify_budworm_B_noise.h5")
    prof_file = os.path.join(d, "budworm_profiles.h5")
    p = subprocess.run([a.attain, "profile", ident, "-o", prof_file, "--threads", "2"], capture_output=True, text=True)
    r.check(p.returncode == 0, "attain profile runs", p.stderr[-300:])
    if p.returncode == 0:
        try:
            result = store.read_result(prof_file)
            profiles = result.profile_result.list
        except Exception as e:
            r.check(False, "pypesto.store.read_result reads the profiles", repr(e))
            profiles = None
        if profiles is not None:
            r.check(len(profiles) == 1 and len(profiles[0]) == 3 and all(x is not None for x in profiles[0]),
                    "one profile run with a ProfilerResult per parameter", str(profiles))
            with h5py.File(prof_file) as f:
                points = f["profile/point_id"].shape[0]
                offset = f["profile"].attrs["cost_offset"]
                best = f["profile"].attrs["best_cost"]
            total = 0
            for j, pr in enumerate(profiles[0]):
                n = pr.x_path.shape[1]
                total += n - 1  # the best estimate is in every path
                r.check(pr.x_path.shape[0] == 3 and len(pr.fval_path) == n == len(pr.ratio_path),
                        "profile %d: x_path is q x points" % j)
                r.check(np.all(np.diff(pr.x_path[j]) > 0), "profile %d: ordered along its parameter" % j)
                r.check(abs(pr.ratio_path.max() - 1.0) < 1e-12 and np.allclose(pr.ratio_path, np.exp(best + offset - pr.fval_path)),
                        "profile %d: ratio = exp(fval* - fval), 1 at the optimum" % j)
            r.check(total == points, "every profile point is in pyPESTO's paths", "%d of %d" % (total, points))
            try:
                visualize.profiles(result)
                png = os.path.join(d, "profiles.png")
                plt.gcf().savefig(png)
                plt.close("all")
                r.check(os.path.getsize(png) > 5000, "pypesto.visualize.profiles draws them")
            except Exception as e:
                r.check(False, "pypesto.visualize.profiles draws them", repr(e))
    print("%d passed, %d failed" % (r.passed, r.failed))
    return 1 if r.failed else 0


if __name__ == "__main__":
    sys.exit(main())
