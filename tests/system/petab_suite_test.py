#!/usr/bin/env python3
"""PEtab's own test suite: every v1.0.0 SBML case, simulated by `attain petab simulate`
and judged by the suite's own evaluate.py against the case's solution (simulations, chi2
and log-likelihood, within the case's tolerances).

    petab_suite_test.py ATTAIN [SUITE]     SUITE defaults to third_party/petab_test_suite

Prints one line per case and the counts passed / skipped (with the feature attain does not
support) / failed; exits 1 when a case fails. A case is skipped only when attain refuses it
with exit 2 and names what it does not support.
"""
import importlib.util
import json
import os
import subprocess
import sys
import tempfile
import types
from pathlib import Path

import pandas as pd
import yaml

HERE = Path(__file__).resolve().parent
ROOT = HERE.parents[1]


def load_evaluate(suite):
    """The suite's evaluate.py, with the column names it imports from the petab package."""
    v1 = types.ModuleType("petab.v1.C")
    v1.OBSERVABLE_ID = "observableId"
    v1.SIMULATION_CONDITION_ID = "simulationConditionId"
    v1.PREEQUILIBRATION_CONDITION_ID = "preequilibrationConditionId"
    v1.TIME = "time"
    v1.SIMULATION = "simulation"
    v2 = types.ModuleType("petab.v2.C")
    v2.EXPERIMENT_ID = "experimentId"
    for name, module in {"petab": types.ModuleType("petab"), "petab.v1": types.ModuleType("petab.v1"),
                         "petab.v2": types.ModuleType("petab.v2"), "petab.v1.C": v1, "petab.v2.C": v2}.items():
        sys.modules.setdefault(name, module)
    spec = importlib.util.spec_from_file_location("petab_suite_evaluate", suite / "petabtests" / "evaluate.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def main():
    attain = Path(sys.argv[1]).resolve()
    suite = Path(sys.argv[2]).resolve() if len(sys.argv) > 2 else ROOT / "third_party" / "petab_test_suite"
    evaluate = load_evaluate(suite)
    cases = sorted(p for p in (suite / "cases" / "v1.0.0" / "sbml").iterdir() if p.is_dir())
    if len(cases) < 20:
        print(f"expected the suite's 20 v1.0.0 SBML cases, found {len(cases)}")
        return 1
    passed, skipped, failed = [], [], []
    with tempfile.TemporaryDirectory() as scratch:
        env = dict(os.environ, ATTAIN_CACHE_DIR=os.environ.get("ATTAIN_CACHE_DIR", str(Path(scratch) / "cache")))
        for case in cases:
            name = case.name
            problem = case / f"_{name}.yaml"
            solution = yaml.safe_load((case / f"_{name}_solution.yaml").read_text())
            output = Path(scratch) / f"{name}_simulations.tsv"
            run = subprocess.run([str(attain), "petab", "simulate", str(problem), "--json", "--output", str(output)],
                                 capture_output=True, text=True, env=env)
            if run.returncode == 2 and "not supported" in run.stderr:
                skipped.append((name, run.stderr.strip().splitlines()[-1]))
                print(f"{name}  skipped: {skipped[-1][1]}")
                continue
            if run.returncode != 0:
                failed.append(name)
                print(f"{name}  FAILED: exit {run.returncode}: {run.stderr.strip()}")
                continue
            result = json.loads(run.stdout)
            simulations = pd.read_csv(output, sep="\t")
            expected = [pd.read_csv(case / f, sep="\t") for f in solution["simulation_files"]]
            distance = evaluate.absolute_simulations_distance_for_tables([simulations], expected)
            ok_sim = evaluate.evaluate_simulations([simulations], expected, solution["tol_simulations"])
            ok_chi2 = evaluate.evaluate_chi2(result["chi2"], solution["chi2"], solution["tol_chi2"])
            ok_llh = evaluate.evaluate_llh(result["llh"], solution["llh"], solution["tol_llh"])
            line = (f"{name}  simulations {distance:.2e} (tol {solution['tol_simulations']:g})  "
                    f"chi2 {result['chi2']:.10g} vs {solution['chi2']:.10g}  "
                    f"llh {result['llh']:.10g} vs {solution['llh']:.10g}")
            if ok_sim and ok_chi2 and ok_llh:
                passed.append(name)
                print(f"{line}  passed")
            else:
                failed.append(name)
                print(f"{line}  FAILED ({', '.join(w for w, ok in (('simulations', ok_sim), ('chi2', ok_chi2), ('llh', ok_llh)) if not ok)})")
    print(f"PEtab test suite v1.0.0 SBML: {len(passed)} passed, {len(skipped)} skipped, {len(failed)} failed "
          f"of {len(cases)}")
    for name, why in skipped:
        print(f"  skipped {name}: {why}")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
