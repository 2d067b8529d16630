"""`attain plot FILE -o DIR`: the figures of a results file as PNG files in DIR.

The root attribute `kind` of the file decides which: for a sweep file ("sweep") phi.png,
and (with /sweep/optimal) controls.png, states.png and costates.png; for a parameter
sweep file ("parameter_sweep", /policy) tau_star.png, switching_times.png and (with
/policy/tasks) phi_curves.png; for an identification file ("identify") waterfall.png,
estimates.png and (with /identify/fit) fit.png; for a profile file ("profile", written by
`attain profile`) profiles.png. Sweep and identification files whose per-iteration trace
(/sweep/trace, /identify/trace) has entries get traces.png as well (a sweep file only
with /sweep/optimal); without a trace (older files, `--no-trace` runs) it is left out
silently. A figure whose data are missing is skipped with a note on stdout; the paths
written are printed last.

Exit status: 0 on success; 2 when the input is unreadable or not an attain sweep,
parameter sweep, identification or profile file (one line on stderr starting with
"attain plot: error:"); 3 when the output folder or a figure cannot be written (attain's
I/O code); 1 on any other failure.
"""

import argparse
import os
import sys

import matplotlib

matplotlib.use("Agg")  # files only, never a window

from . import (identify_figures, parameter_sweep_figures, profile_figures,  # noqa: E402
               sweep_figures, trace_figures)
from .readers import Identify, InputError, ParameterSweep, Profile, load  # noqa: E402
from .style import LinkRefused, MissingData, save  # noqa: E402

PREFIX = "attain plot: error:"


def fail(message, code):
    sys.stderr.write("%s %s\n" % (PREFIX, " ".join(str(message).split())))
    sys.exit(code)


class Parser(argparse.ArgumentParser):
    def error(self, message):
        self.print_usage(sys.stderr)
        fail(message, 2)


def note(message):
    print("attain plot: " + message)


def figure_of(drawn):
    """The Figure of what a figure function returned (a Figure, or Axes)."""
    return drawn if hasattr(drawn, "savefig") else drawn.figure


def write_figure(function, result, out_dir, name, written):
    """Draw function(result) and save it as out_dir/name; False when its data are missing."""
    try:
        drawn = function(result)
    except MissingData:
        return False
    written.append(save(figure_of(drawn), out_dir, name))
    return True


def plot_traces(result, out_dir, written):
    """traces.png when the result's trace has entries (silently nothing without)."""
    trace = result.trace
    if trace is None or not trace.entries:
        return
    if not write_figure(trace_figures.traces_figure, result, out_dir, "traces.png",
                        written):
        note("skipped traces.png (%s)" % (
            "no converged start has a trace" if isinstance(result, Identify)
            else "the task at tau* has no trace"))


def plot_sweep(sweep, path, out_dir, written):
    write_figure(sweep_figures.phi_figure, sweep, out_dir, "phi.png", written)
    if sweep.optimal is None:
        note("no /sweep/optimal in %s: only phi.png" % path)
        return
    for name, function in (("controls.png", sweep_figures.controls_figure),
                           ("states.png", sweep_figures.states_figure),
                           ("costates.png", sweep_figures.costates_figure)):
        if not write_figure(function, sweep, out_dir, name, written):
            note("skipped %s (its data are missing)" % name)
    plot_traces(sweep, out_dir, written)


def plot_parameter_sweep(ps, path, out_dir, written):
    figures = parameter_sweep_figures
    if not write_figure(figures.tau_star_figure, ps, out_dir, "tau_star.png", written):
        note("skipped tau_star.png (no grid points in %s)" % path)
    if not write_figure(figures.switching_times_figure, ps, out_dir, "switching_times.png",
                        written):
        note("skipped switching_times.png (no grid point has a policy)")
    if ps.tasks is None:
        note("no /policy/tasks in %s: skipped phi_curves.png" % path)
    elif not write_figure(figures.phi_curves_figure, ps, out_dir, "phi_curves.png",
                          written):
        note("skipped phi_curves.png (no terminal problem has a φ)")
    failed = ps.failed_note()
    if failed:
        note(failed)


def plot_identify(identify, path, out_dir, written):
    write_figure(identify_figures.waterfall, identify, out_dir, "waterfall.png", written)
    if not write_figure(identify_figures.estimates_figure, identify, out_dir,
                        "estimates.png", written):
        note("skipped estimates.png (no start reached the best optimum)")
    if identify.experiments:
        # A study: a fit figure per experiment, named by it.
        for k, e in enumerate(identify.experiments):
            name = "fit_%s.png" % e.name
            if e.fit is None:
                note("no fit of experiment '%s' in %s: skipped %s" % (e.name, path, name))
            elif not write_figure(identify_figures.fit_figure,
                                  identify_figures.experiment_view(identify, k), out_dir, name,
                                  written):
                note("skipped %s (its data are missing)" % name)
    elif identify.fit is None:
        note("no /identify/fit in %s: skipped fit.png" % path)
    elif not write_figure(identify_figures.fit_figure, identify, out_dir, "fit.png",
                          written):
        note("skipped fit.png (its data are missing)")
    plot_traces(identify, out_dir, written)
    failed = identify.failed_note()
    if failed:
        note(failed)


def plot_profile(profile, path, out_dir, written):
    if not write_figure(profile_figures.profiles_figure, profile, out_dir, "profiles.png",
                        written):
        note("skipped profiles.png (no profile points in %s)" % path)
    failed = profile.failed_note()
    if failed:
        note(failed)


def main(argv=None):
    p = Parser(prog="attain plot",
               description="Plot an attain sweep, parameter sweep, identification or "
                           "profile results file (HDF5) as PNG figures.")
    p.add_argument("input", help="results file written by `attain sweep`, "
                                 "`attain identify` or `attain profile` (HDF5)")
    p.add_argument("-o", "--output", required=True, help="directory for the PNG files")
    args = p.parse_args(argv)

    if not os.path.isfile(args.input):
        fail("cannot read %s: no such file" % args.input, 2)
    try:
        result = load(args.input)
    except InputError as e:
        fail(e, 2)
    try:
        os.makedirs(args.output, exist_ok=True)
    except OSError as e:
        fail("cannot create the output directory %s: %s" % (args.output, e.strerror), 3)

    written = []
    try:
        if isinstance(result, Identify):
            plot_identify(result, args.input, args.output, written)
        elif isinstance(result, Profile):
            plot_profile(result, args.input, args.output, written)
        elif isinstance(result, ParameterSweep):
            plot_parameter_sweep(result, args.input, args.output, written)
        else:
            plot_sweep(result, args.input, args.output, written)
    except LinkRefused as e:
        fail(e, 2)
    except OSError as e:  # a figure that cannot be written: a full disk, a folder made read-only
        fail("cannot write a figure into %s: %s" % (args.output, e.strerror or e), 3)
    except Exception as e:  # noqa: BLE001 - report, never a traceback for the user
        fail("plotting failed: %s: %s" % (type(e).__name__, e), 1)
    for path in written:
        print(path)
    return 0
