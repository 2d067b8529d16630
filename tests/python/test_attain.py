"""The Python module `attain` (python/attain), installed by `pip install .` into a fresh
virtual environment (tests/system/python_test.sh). ATTAIN_CLI: the attain program of the
same commit; ATTAIN_SPECS: the repository's specs/."""

import os
import pathlib
import signal
import subprocess
import sys
import threading
import time
import tomllib

import h5py
import numpy as np
import pytest
from matplotlib.figure import Figure

import attain

CLI = os.environ["ATTAIN_CLI"]
SPECS = os.environ["ATTAIN_SPECS"]
ROBOT = os.path.join(SPECS, "cylindrical_robot.toml")
IDENTIFY_ROBOT = os.path.join(SPECS, "identify_cylindrical_robot.toml")


def cli(*args, cwd=None):
    return subprocess.run([CLI] + [str(a) for a in args], cwd=cwd, check=True, capture_output=True, text=True)


def same_datasets(a, b, group, names):
    with h5py.File(a, "r") as fa, h5py.File(b, "r") as fb:
        for name in names:
            x, y = fa[group][name][()], fb[group][name][()]
            assert x.dtype == y.dtype and x.shape == y.shape, name
            if x.dtype.kind == "f":
                assert np.array_equal(x.view(np.uint64), y.view(np.uint64)), name  # to the bit, NaNs too
            else:
                assert np.array_equal(x, y), name


def attribute(path, group, name):
    with h5py.File(path, "r") as f:
        return f[group].attrs[name]


def test_sweep_is_the_command_lines_to_the_bit(tmp_path):
    py, cl = tmp_path / "py.h5", tmp_path / "cli.h5"
    sweep = attain.sweep(ROBOT, py, threads=2)
    cli("sweep", ROBOT, "-o", cl, "--threads", "1")
    same_datasets(py, cl, "/sweep", ["tau", "phi", "round", "task_id", "final_state", "status"])
    same_datasets(py, cl, "/sweep/optimal", ["t", "x", "u"])
    for name in ("answer_tau_star", "tau_star"):
        assert attribute(py, "/sweep", name) == attribute(cl, "/sweep", name)
    assert isinstance(sweep, attain.Sweep)
    assert sweep.answer == "polished and certified"
    assert sweep.answer_tau_star == pytest.approx(1.163058290, abs=1e-8)
    assert sweep.tau_star != sweep.answer_tau_star  # the grid's, beside it
    assert sweep.polished_tau == sweep.answer_tau_star
    assert sweep.phi.shape == sweep.tau.shape and np.all(np.isfinite(sweep.phi))
    assert sweep.optimal.u.shape[1] == 2 and len(sweep.polished_switches) == 2
    assert "tau*" in sweep.report  # the summary attain printed
    loaded = attain.load(py)
    assert np.array_equal(loaded.phi, sweep.phi)


def test_calls_from_two_threads_take_turns(tmp_path):
    results = {}

    def one(k):
        results[k] = attain.sweep(ROBOT, tmp_path / ("t%d.h5" % k), polish=False)

    threads = [threading.Thread(target=one, args=(k,)) for k in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert np.array_equal(results[0].phi, results[1].phi)
    assert "t0.h5" in results[0].report and "t1.h5" in results[1].report


def test_spec_as_dict_and_text(tmp_path):
    with open(ROBOT, "rb") as f:
        spec = tomllib.load(f)
    spec["sweep"]["points"] = 9
    from_dict = attain.sweep(spec, tmp_path / "d.h5", polish=False)
    assert (tmp_path / "d.spec.toml").exists()  # saved beside the output
    with open(tmp_path / "d.spec.toml") as f:
        text = f.read()
    from_text = attain.sweep(text, tmp_path / "t.h5", polish=False)
    assert np.array_equal(from_dict.phi, from_text.phi)
    assert from_dict.tau.size >= 9


def test_identify_progress_and_objects(tmp_path, capfd):
    seen = []

    def progress(p):
        seen.append(p)
        if p["finished"]:
            print("finished-%d" % p["done"])

    fit = attain.identify(IDENTIFY_ROBOT, tmp_path / "id.h5", progress=progress)
    assert isinstance(fit, attain.Identify)
    printed = capfd.readouterr().out
    assert ("finished-%d" % seen[-1]["done"]) in printed  # the callback's print reaches the user
    assert "finished-" not in fit.report and "best" in fit.report
    assert seen and seen[-1]["finished"] and seen[-1]["done"] == seen[-1]["expected"]
    assert all(a["done"] <= b["done"] for a, b in zip(seen, seen[1:]))
    assert fit.estimates.shape == (seen[-1]["done"], len(fit.names))
    assert len(fit.start_id) == fit.estimates.shape[0] and fit.best is not None
    assert fit.cost[fit.best] == np.nanmin(fit.cost) and fit.optimum[fit.best] == 0


def test_errors_name_the_input(tmp_path):
    with pytest.raises(attain.Error) as e:
        attain.sweep(tmp_path / "missing.toml", tmp_path / "x.h5")
    assert e.value.code == attain.INPUT_ERROR and "missing.toml" in e.value.message
    with open(ROBOT, "rb") as f:
        spec = tomllib.load(f)
    spec["sweep"]["pointz"] = 3
    with pytest.raises(attain.Error) as e:
        attain.sweep(spec, tmp_path / "y.h5")
    assert e.value.code == attain.INPUT_ERROR and "pointz" in e.value.message
    assert not (tmp_path / "y.h5").exists() and not (tmp_path / "y.h5.partial").exists()


def test_descriptors_are_put_back(tmp_path, capfd):
    attain.sweep(ROBOT, tmp_path / "d.h5", polish=False)  # a journaled run: the Fortran guard moves fd 1
    with pytest.raises(attain.Error):
        attain.sweep(tmp_path / "missing.toml", tmp_path / "x.h5")
    os.write(1, b"fd-1-after\n")
    os.write(2, b"fd-2-after\n")
    out, err = capfd.readouterr()
    assert "fd-1-after" in out and "fd-2-after" in err
    before = len(os.listdir("/proc/self/fd"))
    for k in range(5):
        attain.sweep(ROBOT, tmp_path / ("e%d.h5" % k), polish=False)
    assert len(os.listdir("/proc/self/fd")) <= before  # no descriptor left behind per command


def test_importing_attain_keeps_rcparams():
    code = ("import matplotlib; before = dict(matplotlib.rcParams); import attain; "
            "assert dict(matplotlib.rcParams) == before, 'rcParams changed'")
    subprocess.run([sys.executable, "-c", code], check=True)


def test_an_inline_model_compiles_against_the_packages_headers(tmp_path):
    examples = os.path.join(os.path.dirname(SPECS), "examples")
    sweep = attain.sweep(os.path.join(examples, "rayleigh.toml"), tmp_path / "r.h5")
    assert sweep.answer == "polished and certified"
    assert sweep.answer_tau_star == pytest.approx(3.66817, abs=2e-4)  # the literature's value
    assert attain.__file__.startswith(sys.prefix)  # the installed package, not the tree


def test_attain_plot_runs_from_the_package(tmp_path):
    attain.sweep(ROBOT, tmp_path / "p.h5", polish=False)
    written = attain.run(["plot", tmp_path / "p.h5", "-o", tmp_path / "figures"])
    assert "p_phi.png" in written and (tmp_path / "figures" / "p_phi.png").exists()


def test_ctrl_c_from_a_thread_keeps_the_journal_and_resume_completes(tmp_path, capfd):
    with open(IDENTIFY_ROBOT, "rb") as f:
        spec = tomllib.load(f)
    spec["multistart"]["starts"] = 400  # long enough to be stopped on 1 thread
    out = tmp_path / "stopped.h5"
    sent = []

    def progress(p):
        if p["done"] >= 5 and not sent:
            sent.append(True)
            threading.Thread(target=os.kill, args=(os.getpid(), signal.SIGINT)).start()

    with pytest.raises(attain.Interrupted) as e:
        attain.identify(spec, out, threads=1, progress=progress)
    assert sent
    assert e.value.signal == signal.SIGINT
    assert os.path.exists(str(out) + ".partial") and not out.exists()
    assert "--resume" in e.value.message
    resumed = attain.identify(spec, out, resume=True)
    whole = attain.identify(spec, tmp_path / "whole.h5")
    assert np.array_equal(resumed.estimates, whole.estimates)
    assert np.array_equal(resumed.cost, whole.cost)
    # Python's own SIGINT handler is back at the OS level (signal.getsignal would only show
    # Python's record): a SIGINT now is a KeyboardInterrupt, not attain's stop flag.
    with pytest.raises(KeyboardInterrupt):
        os.kill(os.getpid(), signal.SIGINT)
        for _ in range(100):
            time.sleep(0.01)


def test_a_raising_callback_stops_the_run(tmp_path):
    def progress(p):
        raise ValueError("enough")

    with pytest.raises(ValueError, match="enough"):
        attain.identify(IDENTIFY_ROBOT, tmp_path / "cb.h5", progress=progress)
    assert os.path.exists(str(tmp_path / "cb.h5") + ".partial")


def test_figures_draw_into_given_axes(tmp_path):
    import matplotlib

    before = dict(matplotlib.rcParams)
    sweep = attain.sweep(ROBOT, tmp_path / "s.h5", polish=False)
    fit = attain.identify(IDENTIFY_ROBOT, tmp_path / "i.h5")
    fig = Figure()
    ax_phi, ax_u, ax_fall = fig.subplots(1, 3)
    assert attain.plot.phi_axes(sweep, ax=ax_phi) is not None
    attain.plot.control_axes(sweep, 0, ax=ax_u)
    attain.plot.waterfall(fit, ax=ax_fall)
    for ax in (ax_phi, ax_u, ax_fall):
        assert ax.figure is fig and (ax.lines or ax.collections)
    assert len(fig.axes) >= 3
    fig.savefig(tmp_path / "three.png")
    assert (tmp_path / "three.png").stat().st_size > 0
    whole = attain.plot.phi_figure(sweep)
    assert isinstance(whole, Figure) or isinstance(getattr(whole, "figure", None), Figure)
    assert dict(matplotlib.rcParams) == before  # the house style only while drawing


def test_the_docs_walk_runs(tmp_path):
    walk = os.path.join(os.path.dirname(SPECS), "docs", "python_walk.py")
    env = dict(os.environ, SPECS=SPECS)
    p = subprocess.run([sys.executable, walk, str(tmp_path)], cwd=tmp_path, env=env, capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    assert "answer τ* = 1.163058290 (polished and certified)" in p.stdout
    assert "starts in" in p.stdout  # the progress callback's print
    assert (tmp_path / "python_sweep.png").stat().st_size > 10000
    assert (tmp_path / "python_identify.png").stat().st_size > 10000


def test_parameter_sweep_and_policy(tmp_path):
    with open(os.path.join(SPECS, "cylindrical_robot_load.toml"), "rb") as f:
        spec = tomllib.load(f)
    spec["parameter_sweep"]["m_l"] = {"from": 2.0, "to": 3.0, "points": 3}
    table = attain.parameter_sweep(spec, tmp_path / "load.h5")
    assert isinstance(table, attain.ParameterSweep)
    assert table.values[:, 0].tolist() == [2.0, 2.5, 3.0]
    assert table.polished.all() and np.all(table.answer_tau_star != table.tau_star)
    recalled = attain.policy(tmp_path / "load.h5", at={"m_l": 2.25})
    assert recalled["method"] == "interpolated" and recalled["polished_here"]
    assert recalled["simulated"]["phi"] < table.tol
    assert table.answer_tau_star[0] < recalled["tau"] < table.answer_tau_star[1]
    with pytest.raises(attain.Error):
        attain.parameter_sweep(ROBOT, tmp_path / "not_a_grid.h5")  # no [parameter_sweep]


def test_a_callback_cannot_run_a_command(tmp_path):
    def progress(p):
        attain.run(["--version"])

    with pytest.raises(RuntimeError, match="progress callback"):
        attain.identify(IDENTIFY_ROBOT, tmp_path / "re.h5", progress=progress)


def test_policy_and_run(tmp_path):
    assert attain.run(["--version"]).strip() == attain.__version__
    models = attain.run(["models"])
    assert "cylindrical_robot" in models


def test_petab_check_and_simulate(tmp_path):
    """A PEtab test-suite case: the check's summary, and the simulation at the nominal and
    at given parameters against the case's solution (chi2, llh, the simulation table)."""
    root = pathlib.Path(SPECS).parent
    case = root / "third_party" / "petab_test_suite" / "cases" / "v1.0.0" / "sbml" / "0009"
    summary = attain.petab_check(case / "_0009.yaml")
    assert summary["supported"] and summary["preequilibration"] and summary["measurements"] == 2
    solution = {}
    for line in (case / "_0009_solution.yaml").read_text().splitlines():
        if ":" in line and not line.startswith(" ") and not line.startswith("-"):
            key, value = line.split(":", 1)
            solution[key.strip()] = value.strip()
    result = attain.petab_simulate(case / "_0009.yaml", output=tmp_path / "sim.tsv")
    assert abs(result["chi2"] - float(solution["chi2"])) < 1e-6
    assert abs(result["llh"] - float(solution["llh"])) < 1e-6
    assert (tmp_path / "sim.tsv").read_text().splitlines()[0].split("\t")[-1] == "simulation"
    # k2 at another value changes the simulation at t = 10, and a dict names the parameter.
    other = attain.petab_simulate(case / "_0009.yaml", parameters={"k2": 0.9})
    assert other["simulations"][1]["simulation"] != result["simulations"][1]["simulation"]
    assert other["simulations"][0]["sigma"] == result["simulations"][0]["sigma"]
    with pytest.raises(attain.Error) as error:
        attain.petab_simulate(case / "_0009.yaml", parameters={"nobody": 1.0})
    assert error.value.code == 2 and "'nobody' is not a parameter" in str(error.value)
