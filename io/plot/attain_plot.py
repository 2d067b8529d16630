#!/usr/bin/python3
"""Plot an attain results file (HDF5) as PNG figures.

    /usr/bin/python3 io/plot/attain_plot.py OUT.h5 -o DIR

Run by `attain plot OUT.h5 -o DIR`. Needs Debian's python3 with h5py, numpy and
matplotlib (apt install python3-h5py python3-matplotlib). Handles sweep files (root
attribute kind = "sweep"), parameter sweep files (kind = "parameter_sweep", written by
`attain sweep` on a spec with a [parameter_sweep] section), identification files
(kind = "identify") and profile files (kind = "profile", written by `attain profile`);
their layouts are in docs/results.md.

Writes into DIR (created when missing) only PNG files. For a sweep file:
  phi.png       phi(tau) over the grid and the refinement rounds, tolerance, tau* (or tau0)
  controls.png  the optimal control per control, bounds, switching times
  states.png    the optimal trajectory per state, x0 and the target
  costates.png  the switching function per control (with the control on a twin axis)
                and every costate psi
  traces.png    the per-iteration trace of the task at tau* (or tau0): cost J and the
                projected gradient against the iteration (log axes), one line per
                solve (the starting controls, then the polish)
The last four need /sweep/optimal and are skipped (with a note on stdout) without it;
traces.png also needs the trace (/sweep/trace with entries) and is left out silently
without it (older files, `--no-trace` runs).

For a parameter sweep file (the policy table /policy, one row per grid point):
  tau_star.png         tau* against the first swept axis, one curve per value of the
                       other axes (at most 10); tau0 (hollow) where the target is not
                       reached, failed points as crosses at the bottom
  switching_times.png  every control's switching times against the first axis, one
                       panel per control
  phi_curves.png       phi(tau) of the grid points (at most 12) from /policy/tasks,
                       coloured by the first axis, the tolerance and tau* marked
In the first two, dashed vertical lines mark where the switching structure (every
control's arcs) changes between neighbouring grid points, and the regions between are
labelled with it. phi_curves.png needs /policy/tasks and is skipped (with a note on
stdout) without it; a note on stdout also counts the failed grid points.

For an identification file:
  waterfall.png  the final cost of every start, sorted (log axis), coloured by optimum;
                 failed starts as crosses at the top
  estimates.png  pairs plot of the estimates of the best optimum's starts (histograms on
                 the diagonal), the best estimate and, for synthetic data, the true
                 parameters marked; shows the non-identifiable set
  fit.png        the trajectory at the best estimate (/identify/fit) against the data,
                 one panel per state
  traces.png     the per-iteration traces of the best, the median and the worst
                 converged start (by final cost), the other converged starts faint
                 behind: cost J and the projected gradient against the iteration (log
                 axes)
fit.png needs /identify/fit and is skipped (with a note on stdout) without it; traces.png
needs /identify/trace with entries and is left out silently without it; a note on stdout
also counts the failed starts.

For a profile file (the profile likelihoods of an identification's parameters, /profile):
  profiles.png   one panel per profiled parameter: J - J* along its profile against the
                 parameter in its own units (log axis for a log-scale parameter over a
                 wide range), the best estimate at J - J* = 0, the threshold (dashed,
                 with the level), the interval's ends (solid where crossed, a note
                 "open: bound" where not), the Hessian's interval and quadratic
                 (dotted), failed points as crosses; beneath it the path of the other
                 parameters along the profile, relative to their best estimates (the
                 compensating parameters of a flat, non-identifiable profile)
A note on stdout counts the failed profile points.

Exit status: 0 on success; 2 when the input is unreadable or not an attain sweep,
parameter sweep, identification or profile file (one line on stderr starting with
"attain plot: error:"); 1 on any other failure.

This file is only the entry point (the C++ side runs this path); the code is the package
attain_plot/ next to it: readers, style, sweep_figures, parameter_sweep_figures,
identify_figures, profile_figures, trace_figures, cli.
"""

import os
import sys

# The package sits next to this file; a folder on sys.path wins over this module of the
# same name, so `import attain_plot` finds the package.
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

from attain_plot.cli import main  # noqa: E402

if __name__ == "__main__":
    sys.exit(main())
