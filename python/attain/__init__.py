"""attain from Python: run sweeps, identifications, profiles and parameter sweeps, and read
any results file into objects of numpy arrays.

    import attain
    sweep = attain.sweep("specs/cylindrical_robot.toml", "robot.h5", overwrite=True)
    sweep.answer_tau_star, sweep.tau_star     # the certified answer, the grid's
    sweep.tau, sweep.phi                      # φ(τ) on every τ solved
    fit = attain.identify(spec_dict, "fit.h5", progress=print)
    attain.plot.phi_figure(sweep, ax=ax)      # every figure draws into a given Axes

The runs are attain's own commands (the `attain` program's code, compiled into
attain._core), so their numbers are the command line's to the bit, and every results file
is the one `attain sweep|identify|profile -o FILE` writes: `attain show`, `attain plot`,
pyPESTO and h5py read it. While the engine runs the GIL is released; Ctrl-C stops the run
cleanly (raising Interrupted), its journal kept, and the same call with resume=True
finishes it. The objects are those of the plot package's readers (attain.plot.readers):
Sweep, ParameterSweep, Identify and Profile, documented there and in docs/python.md.
"""

import os
import pathlib
import sys
import tempfile

# Loaded as every extension is (RTLD_LOCAL); the engine makes itself visible to the model
# libraries it loads (inline models, models=) when it loads the first one
# (models/plugin_loader.cpp).
from . import _core

from . import plot  # noqa: E402  (the figures; plot.readers reads results files)

Sweep = plot.readers.Sweep
ParameterSweep = plot.readers.ParameterSweep
Identify = plot.readers.Identify
Profile = plot.readers.Profile

__version__ = _core.version
__all__ = ["sweep", "parameter_sweep", "identify", "profile", "policy", "petab_check", "petab_simulate", "load",
           "run", "Error",
           "Interrupted", "Sweep", "ParameterSweep", "Identify", "Profile", "plot", "__version__"]

# attain's exit codes (io/cli/commands.hpp).
NUMERICAL_ERROR, INPUT_ERROR, IO_ERROR, INTERNAL_ERROR = 1, 2, 3, 4


class Error(Exception):
    """A command attain refused or could not finish.

    code: attain's exit code (1 a computation without its result, 2 bad input, 3 an I/O
    failure, 4 a bug in attain); message: what attain said (its error lines)."""

    def __init__(self, code, message):
        super().__init__(message)
        self.code = code
        self.message = message


class Interrupted(KeyboardInterrupt):
    """A run stopped by SIGINT or SIGTERM (Ctrl-C), or by a progress callback that raised.

    The tasks it finished are in its journal (journal: OUTPUT.partial); the same call with
    resume=True solves only the rest. message: what attain said, with the command line
    that continues it."""

    def __init__(self, message, journal, signal_number):
        super().__init__(message)
        self.message = message
        self.journal = journal
        self.signal = signal_number


def run(args, progress=None, echo=False):
    """Run `attain ARGS...` in this process; returns what it printed on stdout (str).

    progress: None, or a callable given a dict (done, expected, failed, best, elapsed,
    finished) at most every 0.1 s while a journaled run goes on (called with the GIL, from
    the thread that writes the results). echo: let the command print to this process's
    stdout and stderr as it runs, instead of returning its stdout (its stderr is then
    not in an Error's message). Error when attain exits non-zero; Interrupted when the
    run was stopped. One command runs at a time in a process: a call from another thread
    waits for the one under way."""
    args = [os.fspath(a) if isinstance(a, os.PathLike) else str(a) for a in args]
    code, out, err, callback_error, hdf5_unsafe = _core.run(args, progress, not echo)
    out = out.decode("utf-8", "replace")
    err = err.decode("utf-8", "replace")
    if err and code == 0:
        sys.stderr.write(err)  # warnings, and what a compile of an inline model said
    if callback_error is not None:
        raise callback_error
    if code > 128:
        output = _option(args, "-o")
        journal = output + ".partial" if output else None
        raise Interrupted(err.strip() or "attain: stopped by a signal", journal, code - 128)
    if code != 0:
        message = err.strip() or "attain exited with code %d" % code
        if hdf5_unsafe:  # the attain program leaves without HDF5's teardown here (io/cli/main.cpp)
            message += ("\n(after this failure HDF5's own teardown may crash at exit: restart the Python "
                        "process before relying on it)")
        raise Error(code, message)
    return out


def load(path):
    """The results file at path: a Sweep, ParameterSweep, Identify or Profile (numpy
    arrays; the file is closed again). Error (code 2) when it is not an attain file."""
    try:
        return plot.readers.load(os.fspath(path))
    except plot.readers.InputError as e:
        raise Error(INPUT_ERROR, str(e)) from None


def sweep(spec, output, *, threads=None, overwrite=False, resume=False, trace=True, polish=True,
          strategy=None, method=None, models=(), allow_large=False, progress=None, echo=False):
    """`attain sweep SPEC -o OUTPUT`: φ(τ) over the spec's grid, τ* located and polished.

    spec: a path to a TOML spec, TOML text, or a dict of the same tables (text and dicts
    are saved as OUTPUT's stem + .spec.toml beside it, so that relative paths in them are
    relative to OUTPUT's folder and the printed --resume command works). Returns the
    Sweep read from OUTPUT (a ParameterSweep for a spec with [parameter_sweep]), with
    .report the summary attain printed."""
    args = ["sweep", _spec_path(spec, output)] + _run_options(output, threads, overwrite, resume, trace, models)
    if not polish:
        args.append("--no-polish")
    if strategy is not None:
        args += ["--strategy", strategy]
    if method is not None:
        args += ["--method", method]
    if allow_large:
        args.append("--allow-large")
    return _run_and_load(args, output, progress, echo)


def parameter_sweep(spec, output, **options):
    """A sweep at every point of the spec's [parameter_sweep] grid (the same command as
    sweep): the ParameterSweep, with its policy table."""
    if not _has_parameter_sweep(spec):
        raise Error(INPUT_ERROR, "the spec has no [parameter_sweep] table: use attain.sweep")
    return sweep(spec, output, **options)


def identify(spec, output, *, threads=None, overwrite=False, resume=False, trace=True, models=(),
             allow_large=False, progress=None, echo=False, extra_args=()):
    """`attain identify SPEC -o OUTPUT`: the multi-start identification; the Identify
    read from OUTPUT (starts, estimates, optima, identifiability), with .report."""
    args = ["identify", _spec_path(spec, output)] + _run_options(output, threads, overwrite, resume, trace,
                                                                 models)
    if allow_large:
        args.append("--allow-large")
    args += [str(a) for a in extra_args]
    return _run_and_load(args, output, progress, echo)


def profile(identification, output, *, parameters=None, combinations=(), level=None, step=None, max_steps=None,
            threads=None, overwrite=False, resume=False, trace=True, models=(), progress=None, echo=False):
    """`attain profile IDENTIFICATION -o OUTPUT`: profile likelihoods from an
    identification's best estimate; the Profile (its intervals) with .report."""
    args = ["profile", os.fspath(identification)] + _run_options(output, threads, overwrite, resume, trace, models)
    if parameters:
        args += ["--parameters"] + _names(parameters)
    for c in _names(combinations):
        args += ["--combination", c]
    for flag, value in (("--level", level), ("--step", step), ("--max-steps", max_steps)):
        if value is not None:
            args += [flag, repr(value) if isinstance(value, float) else str(value)]
    return _run_and_load(args, output, progress, echo)


def policy(results, at, *, nearest=False, extrapolate=False, models=()):
    """`attain policy RESULTS --at AXIS=VALUE... --json`: the recalled time-optimal policy
    at the given parameter values ({axis: value}), as the dict attain prints."""
    import json

    args = ["policy", os.fspath(results), "--json"]
    for axis, value in at.items():
        args += ["--at", "%s=%r" % (axis, float(value))]
    if nearest:
        args.append("--nearest")
    if extrapolate:
        args.append("--extrapolate")
    for m in _paths(models):
        args += ["--models", m]
    return json.loads(run(args))


def petab_check(problem):
    """`attain petab check PROBLEM --json`: what a PEtab v1 problem is made of (a dict), or
    Error (code 2) naming the first thing attain does not support."""
    import json
    return json.loads(run(["petab", "check", os.fspath(problem), "--json"]))


def petab_simulate(problem, *, parameters=None, output=None, rtol=None, atol=None):
    """`attain petab simulate PROBLEM --json`: every measurement of a PEtab v1 problem
    simulated, as the dict attain prints (chi2, llh, and per row its simulation and sigma).

    parameters: None (the nominal values), a path to a TSV of parameterId and value, or a
    dict {parameterId: value} (linear scale; the ids it leaves out keep their nominal
    values). output: also write PEtab's simulation table (TSV) there."""
    import json
    args = ["petab", "simulate", os.fspath(problem), "--json"]
    scratch = None
    if isinstance(parameters, dict):
        scratch = tempfile.NamedTemporaryFile("w", suffix=".tsv", delete=False)
        with scratch:
            scratch.write("parameterId\tvalue\n")
            for name, value in parameters.items():
                scratch.write(f"{name}\t{float(value)!r}\n")
        args += ["--parameters", scratch.name]
    elif parameters is not None:
        args += ["--parameters", os.fspath(parameters)]
    if output is not None:
        args += ["--output", os.fspath(output)]
    if rtol is not None:
        args += ["--rtol", repr(float(rtol))]
    if atol is not None:
        args += ["--atol", repr(float(atol))]
    try:
        return json.loads(run(args))
    finally:
        if scratch is not None:
            os.unlink(scratch.name)


# ---------------------------------------------------------------------------------------


def _option(args, name):
    for k, a in enumerate(args[:-1]):
        if a == name:
            return args[k + 1]
    return None


def _run_options(output, threads, overwrite, resume, trace, models):
    args = ["-o", os.fspath(output)]
    if threads is not None:
        args += ["--threads", str(int(threads))]
    if overwrite:
        args.append("--overwrite")
    if resume:
        args.append("--resume")
    if not trace:
        args.append("--no-trace")
    for m in _paths(models):
        args += ["--models", m]
    return args


def _paths(paths):
    """One path or several, as a list of str."""
    if isinstance(paths, (str, os.PathLike)):
        paths = [paths]
    return [os.fspath(p) for p in paths]


def _names(names):
    """One name or several, as a list of str."""
    return [names] if isinstance(names, str) else [str(n) for n in names]


def _run_and_load(args, output, progress, echo):
    report = run(args, progress=progress, echo=echo)
    result = load(output)
    result.report = report
    return result


def _has_parameter_sweep(spec):
    """Whether the spec (a path, TOML text or a dict) has a [parameter_sweep] table; True when
    it cannot be read here (attain then says what is wrong with it)."""
    import tomllib

    try:
        if isinstance(spec, dict):
            return "parameter_sweep" in spec
        if isinstance(spec, str) and _looks_like_toml_text(spec):
            return "parameter_sweep" in tomllib.loads(spec)
        with open(os.fspath(spec), "rb") as f:
            return "parameter_sweep" in tomllib.load(f)
    except (OSError, ValueError, TypeError):
        return True


def _looks_like_toml_text(text):
    return "\n" in text or "=" in text


def _spec_path(spec, output):
    """A spec's path: the one given, or where its text (or dict) was saved."""
    if isinstance(spec, os.PathLike):
        return os.fspath(spec)
    if isinstance(spec, dict):
        import toml  # Debian's python3-toml

        text = toml.dumps(spec)
    elif isinstance(spec, str):
        if not _looks_like_toml_text(spec):
            return spec  # a path (attain says so when there is no such file)
        text = spec
    else:
        raise TypeError("spec: a path, TOML text or a dict, not %s" % type(spec).__name__)
    out = pathlib.Path(os.fspath(output))
    path = out.with_name(out.stem + ".spec.toml")
    folder = path.parent if str(path.parent) else pathlib.Path(".")
    fd, tmp = tempfile.mkstemp(prefix=path.name + ".", dir=folder)
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as f:
            f.write(text)
        os.replace(tmp, path)
    except BaseException:
        os.unlink(tmp)
        raise
    return str(path)

