#!/usr/bin/env python3
"""Bad PEtab input: each a copy of the test suite's case 0001 with one thing broken (a
missing table, an unknown id, a formula outside the grammar, a 10 MB formula, a bad scale,
broken YAML, an SBML event, ...). `attain petab simulate` and `attain petab check` must exit 2
with the file, row and column (or the SBML element) in the message, compile nothing (the
model cache stays empty) and write no output.

    petab_bad_input_test.py ATTAIN
"""
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
CASE = ROOT / "third_party" / "petab_test_suite" / "cases" / "v1.0.0" / "sbml" / "0001"

EVENT = """    <listOfEvents>
      <event id="dose">
        <trigger>
          <math xmlns="http://www.w3.org/1998/Math/MathML"><apply><gt/><csymbol encoding="text"
            definitionURL="http://www.sbml.org/sbml/symbols/time"> t </csymbol><cn> 1 </cn></apply></math>
        </trigger>
        <listOfEventAssignments><eventAssignment variable="A">
          <math xmlns="http://www.w3.org/1998/Math/MathML"><cn> 2 </cn></math>
        </eventAssignment></listOfEventAssignments>
      </event>
    </listOfEvents>
  </model>"""


def replace(name, old, new):
    def edit(folder):
        path = folder / name
        text = path.read_text()
        assert old in text, (name, old)
        path.write_text(text.replace(old, new, 1))
    return edit


def remove(name):
    return lambda folder: (folder / name).unlink()


# (what, edit, what the message must say)
CASES = [
    ("a missing table", remove("_measurements.tsv"), ["_measurements.tsv", "cannot be read"]),
    ("a missing model", remove("_model.xml"), ["_model.xml", "cannot be read"]),
    ("an unknown id in a formula", replace("_observables.tsv", "obs_a\tA\t0.5", "obs_a\tA + nobody\t0.5"),
     ["_observables.tsv:2: column 'observableFormula'", "unknown id 'nobody'"]),
    ("a formula outside the grammar", replace("_observables.tsv", "obs_a\tA\t0.5", "obs_a\tA +* 2\t0.5"),
     ["_observables.tsv:2: column 'observableFormula'", "A +* 2"]),
    ("a function attain cannot say", replace("_observables.tsv", "obs_a\tA\t0.5", "obs_a\tfactorial(A)\t0.5"),
     ["_observables.tsv:2: column 'observableFormula'", "is not supported"]),
    ("a 10 MB formula", replace("_observables.tsv", "obs_a\tA\t0.5", "obs_a\t" + "A+" * 5_000_000 + "A\t0.5"),
     ["_observables.tsv:2: column 'observableFormula'", "at most 65536"]),
    ("an unknown observable", replace("_measurements.tsv", "obs_a\tc0\t0\t0.7", "obs_b\tc0\t0\t0.7"),
     ["_measurements.tsv:2: column 'observableId'", "'obs_b'"]),
    ("an unknown condition", replace("_measurements.tsv", "obs_a\tc0\t0\t0.7", "obs_a\tc9\t0\t0.7"),
     ["_measurements.tsv:2: column 'simulationConditionId'", "'c9'"]),
    ("a measurement that is not a number", replace("_measurements.tsv", "obs_a\tc0\t10\t0.1", "obs_a\tc0\t10\tlow"),
     ["_measurements.tsv:3: column 'measurement'", "'low' is not a number"]),
    ("a negative time", replace("_measurements.tsv", "obs_a\tc0\t10\t0.1", "obs_a\tc0\t-1\t0.1"),
     ["_measurements.tsv:3: column 'time'"]),
    ("a bad scale", replace("_parameters.tsv", "a0\tlin", "a0\tln"), ["_parameters.tsv:2: column 'parameterScale'", "'ln'"]),
    ("a missing column", replace("_parameters.tsv", "nominalValue", "nominal"),
     ["_parameters.tsv:1", "no column 'nominalValue'"]),
    ("an unknown condition column", replace("_conditions.tsv", "conditionId", "conditionId\tkx"),
     ["_conditions.tsv:1: column 'kx'", "not a species, compartment or parameter"]),
    ("a row wider than the header", replace("_measurements.tsv", "obs_a\tc0\t0\t0.7", "obs_a\tc0\t0\t0.7\textra"),
     ["_measurements.tsv:2", "5 cells but the header 4 columns"]),
    ("broken YAML", replace("_0001.yaml", "problems:", "problems: [\n"), ["_0001.yaml:"]),
    ("format version 2", replace("_0001.yaml", "format_version: 1", "format_version: 2.0.0"),
     ["_0001.yaml", "format_version 2.0.0"]),
    ("an SBML event", replace("_model.xml", "  </model>", EVENT), ["_model.xml", "event 'dose' is not supported"]),
    ("broken SBML", replace("_model.xml", "</listOfSpecies>", ""), ["_model.xml:"]),
    ("wrong placeholders", replace("_observables.tsv", "obs_a\tA\t0.5", "obs_a\tobservableParameter1_obs_a * A\t0.5"),
     ["_measurements.tsv:2: column 'observableParameters'", "0 observable parameters"]),
]


def main():
    attain = str(Path(sys.argv[1]).resolve())
    failures = 0
    with tempfile.TemporaryDirectory() as scratch:
        cache = Path(scratch) / "cache"
        env = {"ATTAIN_CACHE_DIR": str(cache), "PATH": "/usr/bin:/bin"}
        for what, edit, wanted in CASES:
            folder = Path(scratch) / what.replace(" ", "_")
            shutil.copytree(CASE, folder)
            edit(folder)
            output = folder / "simulations.tsv"
            for command in (["petab", "simulate", str(folder / "_0001.yaml"), "--output", str(output)],
                            ["petab", "check", str(folder / "_0001.yaml")]):
                run = subprocess.run([attain] + command, capture_output=True, text=True, env=env, timeout=120)
                problems = []
                if run.returncode != 2:
                    problems.append(f"exit {run.returncode}, not 2")
                for w in wanted:
                    if w not in run.stderr:
                        problems.append(f"the message lacks {w!r}")
                if output.exists():
                    problems.append("an output was written")
                if cache.exists() and any(cache.rglob("*.so")):
                    problems.append("a model was compiled")
                message = run.stderr.strip().splitlines()[-1][:300] if run.stderr.strip() else "(no message)"
                print(f"{'FAIL' if problems else 'ok  '} {what} ({command[1]}): {message}")
                for p in problems:
                    print(f"       {p}")
                failures += bool(problems)
    print(f"{len(CASES)} bad PEtab inputs × 2 commands: {failures} failed")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
