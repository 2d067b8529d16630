#!/usr/bin/env python3
"""`attain identify` on PEtab problems, checked by what does not share its code:

- Boehm_JProteomeRes2014 (third_party/benchmark_models), whose nominal parameters are the
  published maximum-likelihood estimate: the best -ln L of 20 starts is at most the nominal
  parameters' (from `attain petab simulate`) + 1e-3;
- at every fit's best estimate, the -ln L the identification reports (its cost + offset)
  equals `attain petab simulate --parameters` at that estimate: the identification's
  residuals (its observables per override and replicate, its noise levels, its unknowns of
  several places) are PEtab's likelihood;
- test-suite cases with replicates, log10 observables, noise and observable overrides,
  condition-specific and initial-value parameters, fitted the same way;
- `attain profile` on a PEtab identification; a problem attain identify does not support
  (pre-equilibration) refused with exit 2, naming it.

    petab_identify_test.py ATTAIN
"""
import json
import os
import subprocess
import sys
import tempfile
from pathlib import Path

import h5py

ROOT = Path(__file__).resolve().parents[2]
SUITE = ROOT / "third_party" / "petab_test_suite" / "cases" / "v1.0.0" / "sbml"
BOEHM = ROOT / "third_party" / "benchmark_models" / "Boehm_JProteomeRes2014" / "Boehm_JProteomeRes2014.yaml"

failures = []


def check(ok, what, detail=""):
    print(("ok    " if ok else "FAIL  ") + what + ("" if ok else ": " + detail))
    if not ok:
        failures.append(what)


def run(attain, env, *args):
    return subprocess.run([attain] + [str(a) for a in args], capture_output=True, text=True, env=env, timeout=1200)


def best_of(path):
    with h5py.File(path, "r") as f:
        g = f["identify"]
        names = [n.decode() if isinstance(n, bytes) else str(n) for n in g.attrs["parameter_names"]]
        best = int(g.attrs["best_start"])
        row = list(g["start_id"][:]).index(best)
        return names, g["estimates"][row], float(g["cost"][row]) + float(g.attrs["cost_offset"])


def fit_and_compare(attain, env, scratch, problem, starts, name):
    out = Path(scratch) / f"{name}.h5"
    p = run(attain, env, "identify", problem, "-o", out, "--starts", starts, "--threads", "2")
    check(p.returncode == 0, f"{name}: attain identify runs", p.stderr[-400:])
    if p.returncode != 0:
        return None
    names, alpha, nllh = best_of(out)
    values = Path(scratch) / f"{name}_best.tsv"
    values.write_text("parameterId\tvalue\n" + "".join(f"{n}\t{a!r}\n" for n, a in zip(names, alpha)))
    s = run(attain, env, "petab", "simulate", problem, "--parameters", values, "--json")
    check(s.returncode == 0, f"{name}: attain petab simulate at the best estimate", s.stderr[-300:])
    if s.returncode != 0:
        return None
    simulated = -json.loads(s.stdout)["llh"]
    check(abs(simulated - nllh) <= 1e-6 * max(1.0, abs(nllh)),
          f"{name}: -ln L of the fit {nllh:.10g} is PEtab's at its estimate {simulated:.10g}",
          f"differ by {simulated - nllh:.3g}")
    return out, nllh


def main():
    attain = str(Path(sys.argv[1]).resolve())
    with tempfile.TemporaryDirectory() as scratch:
        env = dict(os.environ, ATTAIN_CACHE_DIR=os.environ.get("ATTAIN_CACHE_DIR", str(Path(scratch) / "cache")))
        # Boehm: the published optimum, reached.
        nominal = run(attain, env, "petab", "simulate", BOEHM, "--json")
        check(nominal.returncode == 0, "Boehm: simulated at the nominal parameters", nominal.stderr[-300:])
        nominal_nllh = -json.loads(nominal.stdout)["llh"]
        fitted = fit_and_compare(attain, env, scratch, BOEHM, 20, "Boehm")
        if fitted:
            out, nllh = fitted
            check(nllh <= nominal_nllh + 1e-3,
                  f"Boehm: best -ln L {nllh:.8f} of 20 starts is at most the nominal {nominal_nllh:.8f} + 1e-3")
            prof = Path(scratch) / "Boehm_profile.h5"
            p = run(attain, env, "profile", out, "-o", prof, "--parameters", "Epo_degradation_BaF3", "--threads", "2")
            check(p.returncode == 0 and "Epo_degradation_BaF3 estimate" in p.stdout,
                  "Boehm: attain profile of a PEtab identification", p.stderr[-300:])
        # Test-suite cases, each a feature of the mapping. (0015, an estimated noise level of two
        # measurements, fits them exactly: its sigma goes to its bound and -ln L to -inf. Boehm's
        # three estimated noise levels, set by noise overrides, are the case of that.)
        for case, what in [("0001", "initial values that are estimated parameters"),
                           ("0003", "numeric observable overrides"),
                           ("0004", "observable parameters of the parameter table"),
                           ("0005", "condition-specific parameters"),
                           ("0006", "time-point specific overrides"),
                           ("0007", "a log10 observable"),
                           ("0008", "replicates"),
                           ("0014", "noise overrides"),
                           ("0016", "a log observable"),
                           ("0019", "an initial value from the condition table")]:
            fit_and_compare(attain, env, scratch, SUITE / case / f"_{case}.yaml", 8, f"{case} ({what})")
        # Not supported yet: refused, named.
        p = run(attain, env, "identify", SUITE / "0009" / "_0009.yaml", "-o", Path(scratch) / "pre.h5")
        check(p.returncode == 2 and "pre-equilibration" in p.stderr,
              "0009: pre-equilibration is refused by attain identify, naming it", p.stderr[-300:])
    print(f"{len(failures)} failed")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
