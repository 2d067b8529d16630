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
from .style import DPI, LinkRefused, MissingData, save  # noqa: E402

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


class Output:
    """Where and how the figures go: out_dir/<stem>_<name>.<format>, the stem being the
    results file's (so that figures of several files share a folder without one
    replacing another's), at `dpi` for raster formats."""
    folder = "."
    stem = ""
    format = "png"
    dpi = None

    @classmethod
    def named(cls, name):
        """The file name of figure `name` (given as "phi.png")."""
        base = name[:-4] if name.endswith(".png") else name
        return "%s_%s.%s" % (cls.stem, base, cls.format) if cls.stem else "%s.%s" % (base, cls.format)


def write_figure(function, result, out_dir, name, written):
    """Draw function(result) and save it as out_dir/name; False when its data are missing."""
    try:
        drawn = function(result)
    except MissingData:
        return False
    written.append(save(figure_of(drawn), out_dir, Output.named(name), Output.format, Output.dpi))
    return True


def plot_traces(result, out_dir, written):
    """traces.png when the result's trace has entries (silently nothing without)."""
    trace = result.trace
    if trace is None or not trace.entries:
        return
    if not write_figure(trace_figures.traces_figure, result, out_dir, "traces.png",
                        written):
        note("skipped %s (%s)" % (Output.named("traces.png"),
            "no converged start has a trace" if isinstance(result, Identify)
            else "the task at tau* has no trace"))


def plot_sweep(sweep, path, out_dir, written):
    write_figure(sweep_figures.phi_figure, sweep, out_dir, "phi.png", written)
    if sweep.optimal is None:
        note("no /sweep/optimal in %s: only %s" % (path, Output.named("phi.png")))
        return
    for name, function in (("controls.png", sweep_figures.controls_figure),
                           ("states.png", sweep_figures.states_figure),
                           ("costates.png", sweep_figures.costates_figure)):
        if not write_figure(function, sweep, out_dir, name, written):
            note("skipped %s (its data are missing)" % Output.named(name))
    plot_traces(sweep, out_dir, written)


def plot_parameter_sweep(ps, path, out_dir, written):
    figures = parameter_sweep_figures
    if not write_figure(figures.tau_star_figure, ps, out_dir, "tau_star.png", written):
        note("skipped %s (no grid points in %s)" % (Output.named("tau_star.png"), path))
    if not write_figure(figures.switching_times_figure, ps, out_dir, "switching_times.png",
                        written):
        note("skipped %s (no grid point has a policy)" % Output.named("switching_times.png"))
    if ps.tasks is None:
        note("no /policy/tasks in %s: skipped %s" % (path, Output.named("phi_curves.png")))
    elif not write_figure(figures.phi_curves_figure, ps, out_dir, "phi_curves.png",
                          written):
        note("skipped %s (no terminal problem has a φ)" % Output.named("phi_curves.png"))
    failed = ps.failed_note()
    if failed:
        note(failed)


def plot_identify(identify, path, out_dir, written):
    write_figure(identify_figures.waterfall, identify, out_dir, "waterfall.png", written)
    if not write_figure(identify_figures.estimates_figure, identify, out_dir,
                        "estimates.png", written):
        note("skipped %s (no start reached the best optimum)" % Output.named("estimates.png"))
    if identify.experiments:
        # A study: a fit figure per experiment, named by it.
        for k, e in enumerate(identify.experiments):
            name = "fit_%s.png" % e.name
            if e.fit is None:
                note("no fit of experiment '%s' in %s: skipped %s" % (e.name, path, Output.named(name)))
            elif not write_figure(identify_figures.fit_figure,
                                  identify_figures.experiment_view(identify, k), out_dir, name,
                                  written):
                note("skipped %s (its data are missing)" % Output.named(name))
    elif identify.fit is None:
        note("no /identify/fit in %s: skipped %s" % (path, Output.named("fit.png")))
    elif not write_figure(identify_figures.fit_figure, identify, out_dir, "fit.png",
                          written):
        note("skipped %s (its data are missing)" % Output.named("fit.png"))
    plot_traces(identify, out_dir, written)
    failed = identify.failed_note()
    if failed:
        note(failed)


def plot_profile(profile, path, out_dir, written):
    if not write_figure(profile_figures.profiles_figure, profile, out_dir, "profiles.png",
                        written):
        note("skipped %s (no profile points in %s)" % (Output.named("profiles.png"), path))
    failed = profile.failed_note()
    if failed:
        note(failed)


def main(argv=None):
    p = Parser(prog="attain plot",
               description="Plot an attain sweep, parameter sweep, identification or "
                           "profile results file (HDF5) as figures (PNG, SVG or PDF), named "
                           "<prefix>_<figure>.<format>; prints the files it wrote.")
    p.add_argument("input", help="results file written by `attain sweep`, "
                                 "`attain identify` or `attain profile` (HDF5)")
    p.add_argument("-o", "--output", required=True, help="directory for the figures")
    p.add_argument("--format", default="png", choices=("png", "svg", "pdf"),
                   help="the figures' file format (default png)")
    p.add_argument("--dpi", type=int, default=None,
                   help="resolution of a PNG in dots per inch, 30 to 1200 (default %d)" % DPI)
    p.add_argument("--prefix", default=None,
                   help="start of every figure's file name (default: the results file's name "
                        "without .h5, so that several files can share a folder)")
    args = p.parse_args(argv)
    if args.dpi is not None and not 30 <= args.dpi <= 1200:
        fail("--dpi: %d is not between 30 and 1200" % args.dpi, 2)
    stem = os.path.basename(args.input)
    stem = stem[:-3] if stem.endswith(".h5") else stem
    Output.stem = args.prefix if args.prefix is not None else stem
    if "/" in Output.stem or Output.stem in (".", ".."):
        fail("--prefix: %r cannot start a file name" % Output.stem, 2)
    Output.format, Output.dpi = args.format, args.dpi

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
