#!/usr/bin/python3
"""Unit tests of the plot package io/plot/attain_plot/ on small synthetic results files.

    /usr/bin/python3 tests/system/plot_unit_test.py [-v]

The files are written with h5py into a temporary folder, in the layout with the row
groups' `columns` table, the `failed` and `stop_reason` columns and the root attribute
`time_unit`, and in the older layout without them. Checks the readers (failed rows by
the `failed` column, not the status text; stopped rows by stop_reason; the time unit
from the attribute; older files) and that every figure function draws on the Axes or
Figure it is given. Parameter sweep files (kind "parameter_sweep", /policy): a 1-axis
grid on a log axis with a failed point, a point that is not reached and two changes of
the switching structure (one across the failed point), a 2-axis grid whose structure
changes along one curve only, and a grid with more curves than are drawn; checks the
reader, the structure changes found, the marks and legends of tau_star.png,
switching_times.png and phi_curves.png, and that `attain plot` writes them as PNGs that
open and are not blank. Profile files (kind "profile", /profile): two profiled parameters
of three, a log-scale one whose profile crosses the threshold on both sides (log x axis,
the Hessian's interval), and a linear one open at its bound below (the file's garbage
end dropped), with a failed and a stopped point, the unprofiled parameter compensating
along its path; checks the reader (table, intervals, bounds and true values from the
spec, a clear error without /profile), the marks of profiles.png (threshold, crossed
ends, the open end's note, the Hessian's lines, the failed point, the symlog axis of a
tiny threshold, the path's scales) and that `attain plot` writes it. Traces (the ragged
column `trace` with `trace_offsets`, in the new-layout sweep and identification files):
the reader (every row's entries, a row without entries, and None for offsets that are
not rows + 1, not monotone, negative or beyond the data, for a missing dataset, missing
or miscounted `fields`, a width other than the table's, a trace the table leaves out or
types otherwise; older files), the sweep's τ* task by optimal_task or by τ, and
traces.png: the best, median and worst converged start (fewer when fewer converged, a
zero gradient drawn at a floor with a note), every solve of the sweep's τ* task with the
polish named (by best_start, or by where it starts), and that `attain plot` writes it
only when the trace has entries (silently not for --no-trace files or broken offsets).
Needs Debian's python3 (h5py, numpy, matplotlib).
"""

import contextlib
import io
import math
import os
import shutil
import sys
import tempfile
import unittest

import matplotlib

matplotlib.use("Agg")

import h5py  # noqa: E402
import matplotlib.image as mpimg  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.axes import Axes  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402
from matplotlib.text import Annotation  # noqa: E402

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "io",
                                "plot"))

from attain_plot import cli, identify_figures, readers, sweep_figures  # noqa: E402
from attain_plot import trace_figures  # noqa: E402
from attain_plot import parameter_sweep_figures as psf  # noqa: E402
from attain_plot import profile_figures as pf  # noqa: E402
from attain_plot.style import MissingData  # noqa: E402

STRING = h5py.string_dtype()
COLUMN_TABLE = np.dtype([("name", STRING), ("type", STRING), ("width", np.int32),
                         ("description", STRING)])

# Sweep: 8 tasks, 2 states, 1 control on N = 10 intervals.
T, N, N_STATES = 8, 10, 2
SWEEP_STATUS = ["ok: cost_change", "ok: cost_change",
                "ok: cost_change",           # row 2: failed = 1 although the text says ok
                "ok: cost_floor", "ok: cost_floor",
                "failed: not really",        # row 5: failed = 0 although the text says so
                "ok: cost_floor", "ok: cost_floor"]
SWEEP_FAILED = [0, 0, 1, 0, 0, 0, 0, 0]
SWEEP_STOP_REASON = [0, 0, -1, 2, 2, 3, 2, 2]

# The sweep's traces: task 7 (τ = 1.51, round 2) is /sweep's optimal_task, with two
# starting controls and the polish that was kept; failed row 2 has no entries.
SWEEP_OPTIMAL_TASK = 7
SWEEP_BEST_START = ["zero"] * T
SWEEP_BEST_START[SWEEP_OPTIMAL_TASK] = "warm:tau=1.49+polish"

# Identification: 10 starts, 2 parameters, 2 states.
S, Q = 10, 2
ID_STATUS = ["ok: cost_floor", "ok: cost_floor", "ok: cost_change",
             "ok: cost_change",      # row 3: stop_reason 3 (iteration limit): stopped
             "ok: cost_change",      # row 4: stop_reason 5 (line-search failure): stopped
             "stopped: by the text",  # row 5: stop_reason 0: converged, not stopped
             "ok: cost_change",      # row 6: stop_reason 6 (numerical failure)
             "ok: cost_change",      # row 7: failed = 1 although the text says ok
             "failed: not really",   # row 8: failed = 0 although the text says so
             "failed: CVODES: CV_TOO_MUCH_WORK at t = 0.5"]  # row 9: failed
ID_FAILED = [0, 0, 0, 0, 0, 0, 0, 1, 0, 1]
ID_STOP_REASON = [2, 2, 0, 3, 5, 0, 6, 0, 1, -1]
ID_COST = [1e-3, 1.1e-3, 1.2e-3, 0.5, 0.6, 0.7, 2.0, 3.0, 4.0, np.inf]
# Row 7's optimum (2) disagrees with its failed flag on purpose: the flag decides.
ID_OPTIMUM = [0, 0, 0, 1, 1, 1, 2, 2, 2, -1]
# Converged (not failed, no limit, stop reason 0-2): rows 0, 1, 2, 5, 8; by final cost
# the best is row 0, the median row 2, the worst row 8. Row 0's last projected gradient
# is exactly 0 (drawn at a floor on the log axis); failed row 9 has no entries.
ID_CONVERGED = [0, 1, 2, 5, 8]
ID_TRACE_PICKS = [("best", 0), ("median", 2), ("worst", 8)]

TRACE_FIELDS = ["solve", "iteration", "cost", "projected_gradient", "step", "evaluations",
                "thread_seconds"]


def solve_entries(solve, iterations, cost0, cost, evaluations0=0, seconds0=0.0):
    """One solve's trace entries (its start included): the cost falling geometrically
    from cost0 to cost, the gradient with it, two evaluations per iteration."""
    k = np.arange(iterations + 1, dtype=float)
    c = cost0 * (cost / cost0) ** (k / max(iterations, 1))
    return np.column_stack([np.full(k.size, solve), k, c, 10.0 * np.sqrt(c),
                            np.where(k == 0, 0.0, 0.1 / (k + 1.0)),
                            evaluations0 + 1 + 2 * k, seconds0 + 1e-3 * (k + 1)])


def write_trace(group, per_row, fields):
    """/group/trace (entries x F, attribute fields), trace_offsets (rows + 1) and the
    trace's row of the columns table (type "ragged", width F)."""
    F = len(fields)
    data = np.concatenate([r.reshape(-1, F) for r in per_row]) if per_row else \
        np.zeros((0, F))
    offsets = np.concatenate([[0], np.cumsum([r.shape[0] for r in per_row])])
    group["trace"] = data
    group["trace"].attrs["fields"] = np.array(fields, dtype=object)
    group["trace_offsets"] = offsets.astype(np.int64)
    group.attrs["trace"] = "on" if data.shape[0] else "off"
    rows = [(text_of(r["name"]), text_of(r["type"]), int(r["width"]),
             text_of(r["description"])) for r in group["columns"][()]]
    rows.append(("trace", "ragged", F, "per accepted iterate of every solve"))
    del group["columns"]
    group["columns"] = np.array(rows, dtype=COLUMN_TABLE)


def sweep_traces(phi):
    out = []
    for i in range(T):
        J = 0.5 * phi[i] ** 2
        if SWEEP_FAILED[i]:
            out.append(np.zeros((0, len(TRACE_FIELDS))))
        elif i == SWEEP_OPTIMAL_TASK:
            a = solve_entries(0, 6, 1e-2, 1.2 * J)
            b = solve_entries(1, 4, 3e-3, 1.1 * J, a[-1, 5], a[-1, 6])
            c = solve_entries(2, 2, 1.1 * J, J, b[-1, 5], b[-1, 6])
            out.append(np.concatenate([a, b, c]))
        else:
            out.append(solve_entries(0, 3, 1e-2, J))
    return out


def identify_traces():
    out = []
    for i in range(S):
        if not np.isfinite(ID_COST[i]):
            out.append(np.zeros((0, len(TRACE_FIELDS) + Q)))
            continue
        e = solve_entries(0, 3 + i, 50.0, ID_COST[i])
        if i == 0:
            e[-1, 3] = 0.0
        alpha = np.column_stack([np.linspace(1.0, 2.0, e.shape[0]),
                                 np.linspace(4.0, 5.0, e.shape[0])])
        out.append(np.column_stack([e, alpha]))
    return out


def write_columns(group, columns):
    """Write each (name, type, values, description) as a dataset, and the table."""
    rows = []
    for name, kind, values, description in columns:
        group[name] = values
        arr = np.asarray(group[name].shape)
        width = int(np.prod(arr[1:])) if arr.size > 1 else 1
        rows.append((name, kind, width, description))
    group["columns"] = np.array(rows, dtype=COLUMN_TABLE)


def trajectory_group(g, tau, with_switch=True):
    t = np.linspace(0.0, tau, N + 1)
    g["t"] = t
    g["x"] = np.column_stack([np.sin(t), np.cos(t)])
    g["psi"] = np.column_stack([t - tau, 0.5 * (t - tau)])
    g["t_interval_start"] = t[:-1]
    u = np.where(t[:-1] < 0.5 * tau, 1.0, -1.0).reshape(-1, 1)
    g["u"] = u
    g["switching_function"] = -(u * 0.7 + 0.05)  # σ < 0 where u = upper
    if with_switch:
        g.create_group("switching_times")["u1"] = np.array([0.5 * tau])
    g.attrs["tau"] = tau
    g.attrs["bang_fraction"] = np.array([1.0])
    g.attrs["sign_agreement"] = np.array([1.0])


def problem_attributes(f, model):
    f.attrs["model"] = model
    f.attrs["state_names"] = np.array(["p", "v"], dtype=object)
    f.attrs["state_units"] = np.array(["m", "m/s"], dtype=object)


def write_sweep(path, new_layout, model="budworm", time_unit="min"):
    tau = np.linspace(1.0, 2.0, T)
    tau[6:] = [1.49, 1.51]  # two refinement tasks around τ* = 1.5
    phi = np.abs(tau - 1.5) + 1e-4
    rnd = np.array([0, 0, 0, 0, 0, 0, 1, 2], dtype=np.int32)
    with h5py.File(path, "w") as f:
        f.attrs["kind"] = "sweep"
        problem_attributes(f, model)
        if time_unit is not None:
            f.attrs["time_unit"] = time_unit
        f.attrs["control_names"] = np.array(["u1"], dtype=object)
        f.attrs["control_units"] = np.array(["N"], dtype=object)
        f.attrs["control_lower"] = np.array([-1.0])
        f.attrs["control_upper"] = np.array([1.0])
        f.attrs["x0"] = np.array([0.0, 1.0])
        f.attrs["target"] = np.array([1.0, 0.0])
        s = f.create_group("sweep")
        columns = [
            ("task_id", "int", np.arange(T, dtype=np.int32), "stable id"),
            ("round", "int", rnd, "0 = the grid"),
            ("tau", "double", tau, "final time"),
            ("intervals", "int", np.full(T, N, dtype=np.int32), "N used"),
            ("phi", "double", phi, "distance to the target"),
            ("status", "string", np.array(SWEEP_STATUS, dtype=object), "why it stopped"),
            ("final_state", "double", np.zeros((T, N_STATES)), "x(tau)"),
            ("controls", "double", np.zeros((T, N, 1)), "the kept control"),
        ]
        if new_layout:
            columns += [
                ("failed", "int", np.array(SWEEP_FAILED, dtype=np.int32), "1 = failed"),
                ("stop_reason", "int", np.array(SWEEP_STOP_REASON, dtype=np.int32),
                 "the optimiser's stop reason"),
                ("best_start", "string", np.array(SWEEP_BEST_START, dtype=object),
                 "the starting control kept"),
            ]
            write_columns(s, columns)
            write_trace(s, sweep_traces(phi), TRACE_FIELDS)
            s.attrs["optimal_task"] = SWEEP_OPTIMAL_TASK
        else:
            for name, _, values, _ in columns:
                s[name] = values
        s.attrs["tau_star"] = 1.5
        s.attrs["reached"] = 1
        s.attrs["phi_tolerance"] = 1e-3
        s.attrs["bracket_lo"] = 1.49
        s.attrs["bracket_hi"] = 1.51
        s.attrs["phi_min"] = 1e-4
        s.attrs["tau_at_phi_min"] = 1.5
        trajectory_group(s.create_group("optimal"), 1.5)
        trajectory_group(s.create_group("optimal_below"), 1.49)
        if new_layout:
            p = s.create_group("polished")
            p.attrs["status"] = "polished"
            p.attrs["polished"] = 1
            p.attrs["tau_star"] = 1.5003
            p.attrs["verdict"] = "certified: (synthetic)"
            p.create_group("switching_times")["u1"] = np.array([0.7501])


def write_identify(path, new_layout, model="robot", time_unit="ms"):
    rng = np.random.default_rng(1)
    estimates = np.column_stack([2.0 + 0.01 * rng.standard_normal(S),
                                 5.0 + 0.1 * rng.standard_normal(S)])
    with h5py.File(path, "w") as f:
        f.attrs["kind"] = "identify"
        problem_attributes(f, model)
        if time_unit is not None:
            f.attrs["time_unit"] = time_unit
        f.attrs["spec"] = "[data.true_parameters]\na = 2.0\nb = 5.0\n"
        g = f.create_group("identify")
        columns = [
            ("start_id", "int", np.arange(S, dtype=np.int32), "start index"),
            ("estimates", "double", estimates, "estimate"),
            ("cost", "double", np.array(ID_COST), "J"),
            ("status", "string", np.array(ID_STATUS, dtype=object), "why it stopped"),
            ("optimum", "int", np.array(ID_OPTIMUM, dtype=np.int32), "0 = best"),
        ]
        if new_layout:
            columns += [
                ("failed", "int", np.array(ID_FAILED, dtype=np.int32), "1 = failed"),
                ("stop_reason", "int", np.array(ID_STOP_REASON, dtype=np.int32),
                 "the optimiser's stop reason"),
            ]
            write_columns(g, columns)
            write_trace(g, identify_traces(), TRACE_FIELDS + ["alpha_1", "alpha_2"])
        else:
            for name, _, values, _ in columns:
                g[name] = values
        g.attrs["parameter_names"] = np.array(["a", "b"], dtype=object)
        g.attrs["parameter_scales"] = np.array(["linear", "log"], dtype=object)
        g.attrs["lower"] = np.array([0.1, 0.1])
        g.attrs["upper"] = np.array([10.0, 10.0])
        g.attrs["rank"] = 2
        g.attrs["best_cost"] = 1e-3
        g.attrs["best_start"] = 0
        g.attrs["summary"] = "Both parameters are identifiable.\nSpread across ...\n"
        d = g.create_group("data")
        td = np.linspace(0.0, 1.0, 20)
        d["t"] = td
        d["y"] = np.column_stack([np.sin(td), np.cos(td)]) + 0.01
        fit = g.create_group("fit")
        t = np.linspace(0.0, 1.0, 41)
        fit["t"] = t
        fit["x"] = np.column_stack([np.sin(t), np.cos(t)])
        fit["x_at_data"] = np.column_stack([np.sin(td), np.cos(td)])
        fit.attrs["start"] = 0

# Parameter sweep, 1 axis: load on a log axis, controls F and T. Point 3 failed (no
# policy); point 6 not reached (its policy is at tau0). The structure changes between
# points 2 and 4 (across the failed point: F -+ -> -0+) and between 5 and 6 (T +- -> +-+).
PS_LOAD = np.array([0.5, 1.0, 2.0, 4.0, 8.0, 16.0, 32.0])
PS_ARCS_F = ["-+", "-+", "-+", "", "-0+", "-0+", "-0+"]
PS_ARCS_T = ["+-", "+-", "+-", "", "+-", "+-", "+-+"]
PS_FAILED = [0, 0, 0, 1, 0, 0, 0]
PS_REACHED = [1, 1, 1, 0, 1, 1, 0]
PS_CHANGES = [(2, 4), (5, 6)]
PS_CHANGE_X = [4.0, float(np.sqrt(16.0 * 32.0))]  # geometric midpoints (log axis)
# Parameter sweep, 2 axes: x0.x1 (3 values) x x0.x2 (2 values), control u; along x0.x1
# the structure changes (+ -> -+ between x0.x1 = 0.5 and 1) at x0.x2 = 0.5 only.
PS2_X1 = np.array([0.5, 1.0, 1.5])
PS2_X2 = np.array([-0.5, 0.5])


def policy_tasks(g, values, tau_star, failed, tol):
    """/policy/tasks: 12 terminal problems per point on [0.2, 4]; phi reaches tol at
    tau_star (never, where it is NaN: a least distance of 10 tol)."""
    tau = np.linspace(0.2, 4.0, 12)
    rows = []
    for p, (v, ts, fl) in enumerate(zip(values, tau_star, failed)):
        for k, t in enumerate(tau):
            if fl:
                phi = np.nan
            elif np.isfinite(ts):
                phi = tol * 10.0 ** (2.0 * (ts - t)) if t < ts else 0.1 * tol
            else:
                phi = 10 * tol + (t - 2.0) ** 2
            rows.append((p, k, v, t, phi, int(fl)))
    T = len(rows)
    write_columns(g, [
        ("task_id", "int", np.arange(T, dtype=np.int32), "stable id"),
        ("point", "int", np.array([r[0] for r in rows], dtype=np.int32), "grid point"),
        ("point_task", "int", np.array([r[1] for r in rows], dtype=np.int32), "id"),
        ("values", "double", np.array([r[2] for r in rows]), "swept values"),
        ("round", "int", np.zeros(T, dtype=np.int32), "0 = the grid"),
        ("intervals", "int", np.full(T, N, dtype=np.int32), "N"),
        ("tau", "double", np.array([r[3] for r in rows]), "final time"),
        ("phi", "double", np.array([r[4] for r in rows]), "distance"),
        ("J", "double", 0.5 * np.array([r[4] for r in rows]) ** 2, "cost"),
        ("reached", "int", np.array([int(r[4] <= tol) for r in rows], dtype=np.int32),
         "phi <= tol"),
        ("failed", "int", np.array([r[5] for r in rows], dtype=np.int32), "failed"),
        ("status", "string", np.array(["failed: x" if r[5] else "ok: cost_floor"
                                       for r in rows], dtype=object), "why"),
    ])


def arcs_switches(arcs, tau):
    """Switching times for arcs strings: evenly spaced in (0, tau), NaN-padded."""
    S = max(max(len(a) - 1 for a in arcs), 1)
    out = np.full((len(arcs), S), np.nan)
    for p, (a, t) in enumerate(zip(arcs, tau)):
        k = len(a) - 1
        if k > 0 and np.isfinite(t):
            out[p, :k] = t * np.arange(1, k + 1) / (k + 1)
    return out


def write_parameter_sweep(path, axes, controls, arcs, failed, reached, tau_star,
                          tau0=None, tasks=True, tol=1e-4, spacing=None, units=None):
    """A kind = "parameter_sweep" file. axes: [(name, values)] (row-major, last axis
    fastest); arcs: per control, per point; tau_star: per point (ignored where not
    reached)."""
    sizes = [len(v) for _, v in axes]
    P = int(np.prod(sizes))
    coords = np.array(np.unravel_index(np.arange(P), sizes)).T
    values = np.column_stack([np.asarray(v)[coords[:, k]] for k, (_, v) in enumerate(axes)])
    failed = np.asarray(failed, dtype=np.int32)
    reached = np.asarray(reached, dtype=np.int32)
    tau_star = np.where(reached == 1, tau_star, np.nan)
    tau0 = np.asarray(tau0 if tau0 is not None else np.where(reached == 1, tau_star + 0.1,
                                                             3.0), dtype=float)
    tau0[failed == 1] = np.nan
    policy_tau = np.where(reached == 1, tau_star, tau0)
    m = len(controls)
    with h5py.File(path, "w") as f:
        f.attrs["kind"] = "parameter_sweep"
        f.attrs["model"] = "toy"
        f.attrs["time_unit"] = "s"
        f.attrs["state_names"] = np.array(["p", "v"], dtype=object)
        f.attrs["control_names"] = np.array(controls, dtype=object)
        f.attrs["control_units"] = np.array(["N"] * m, dtype=object)
        g = f.create_group("policy")
        g.attrs["axes"] = np.array([name for name, _ in axes], dtype=object)
        g.attrs["points"] = P
        g.attrs["phi_tolerance"] = tol
        g.attrs["full_intervals"] = N
        ag = g.create_group("axes")
        for k, (name, v) in enumerate(axes):
            ag[name] = np.asarray(v, dtype=float)
            ag[name].attrs["quantity"] = "parameter"
            ag[name].attrs["index"] = k
            ag[name].attrs["spacing"] = (spacing or ["listed"] * len(axes))[k]
            ag[name].attrs["unit"] = (units or ["kg"] * len(axes))[k]
        columns = [
            ("point", "int", np.arange(P, dtype=np.int32), "the grid point"),
            ("values", "double", values, "the swept values"),
            ("failed", "int", failed, "1: no policy"),
            ("reached", "int", reached, "1: reached"),
            ("tau_star", "double", tau_star, "the minimum time"),
            ("bracket_lo", "double", tau_star - 1e-3, "phi > tol here"),
            ("bracket_hi", "double", tau_star, "phi <= tol here"),
            ("phi_min", "double", np.where(failed == 1, np.nan,
                                           np.where(reached == 1, 1e-6, 10 * tol)), "m0"),
            ("tau_at_phi_min", "double", tau0, "tau0"),
            ("task_count", "int", np.full(P, 12, dtype=np.int32), "tasks"),
            ("message", "string", np.array(["..."] * P, dtype=object), "outcome"),
            ("policy_tau", "double", policy_tau, "tau* or tau0"),
            ("policy_phi", "double", np.full(P, 1e-6), "phi of the policy"),
            ("final_state", "double", np.zeros((P, 2)), "x(tau)"),
            ("controls", "double", np.zeros((P, N, m)), "the control"),
        ]
        for c, name in enumerate(controls):
            columns.append(("arcs_" + name, "string", np.array(arcs[c], dtype=object),
                            "arcs"))
            columns.append(("switches_" + name, "double", arcs_switches(arcs[c], policy_tau),
                            "switching times"))
        columns += [
            ("bang_fraction", "double", np.ones((P, m)), "on a bound"),
            ("sign_agreement", "double", np.ones((P, m)), "sign check"),
        ]
        write_columns(g, columns)
        if tasks:
            policy_tasks(g.create_group("tasks"), values[:, 0], tau_star, failed, tol)


def write_parameter_sweep_1d(path, tasks=True):
    tau_star = 1.0 + 0.1 * np.arange(PS_LOAD.size)
    write_parameter_sweep(path, [("load", PS_LOAD)], ["F", "T"], [PS_ARCS_F, PS_ARCS_T],
                          PS_FAILED, PS_REACHED, tau_star, tasks=tasks, spacing=["log"])


def write_parameter_sweep_2d(path, x2=PS2_X2):
    P = PS2_X1.size * len(x2)
    arcs = ["-+"] * P
    arcs[1] = "+"  # x0.x1 = 0.5, x0.x2 = PS2_X2[1]
    tau_star = 1.0 + 0.2 * np.arange(P)
    write_parameter_sweep(path, [("x0.x1", PS2_X1), ("x0.x2", x2)], ["u"], [arcs],
                          [0] * P, [1] * P, tau_star, spacing=["linear", "listed"],
                          units=["m", "m/s"])



# Profile: parameters k (log scale), c and d (linear); k and c profiled (the intervals
# list c first), d not. J* = 10, threshold 1.92 (95 %, Gaussian noise).
PR_NAMES = ["k", "c", "d"]
PR_SCALES = ["log", "linear", "linear"]
PR_HAT = np.array([np.log(2.0), 1.0, 0.5])   # search scale: k = 2
PR_BEST, PR_T = 10.0, 1.92
PR_K_STEPS = np.array([-1.6, -1.2, -0.8, -0.4, 0.4, 0.8, 1.2, 1.6])  # ln k − ln 2
PR_K_END = float(np.sqrt(PR_T / 1.5))        # ΔJ = 1.5 (ln k − ln 2)²: crossed there
PR_C_DOWN = np.array([0.8, 0.6, 0.4, 0.2, 0.1])  # flat to c's lower bound 0.1
PR_C_UP = np.array([1.3, 1.6, 1.9, 2.2])     # 1.6 stopped (iteration limit), 1.9 failed
PR_C_UP_DJ = np.array([0.5, 1.6, np.inf, 3.5])
PR_C_UPPER = 1.7


def write_profile(path):
    """A profile file: k's profile crossed both ways, c's open at its bound below."""
    value, cost, parameter, direction, step, theta = [], [], [], [], [], []
    status, failed, stop_reason = [], [], []
    for n, dk in enumerate(PR_K_STEPS):
        value.append(PR_HAT[0] + dk)
        cost.append(PR_BEST + 1.5 * dk * dk)
        parameter.append(0)
        direction.append(1 if dk > 0 else -1)
        step.append(int(round(abs(dk) / 0.4)))
        theta.append([PR_HAT[0] + dk, 1.0 + 0.1 * dk, 0.5])  # c moves by 10 % per unit
        status.append("ok: cost_change")
        failed.append(0)
        stop_reason.append(0)
    for n, c in enumerate(PR_C_DOWN):
        value.append(c)
        cost.append(PR_BEST + 0.01 * (1.0 - c))
        parameter.append(1)
        direction.append(-1)
        step.append(n + 1)
        theta.append([PR_HAT[0], c, 0.5 / c])  # d compensates: c d = 0.5
        status.append("ok: cost_floor")
        failed.append(0)
        stop_reason.append(2)
    for n, (c, dj) in enumerate(zip(PR_C_UP, PR_C_UP_DJ)):
        bad = not np.isfinite(dj)
        value.append(c)
        cost.append(np.inf if bad else PR_BEST + dj)
        parameter.append(1)
        direction.append(1)
        step.append(n + 1)
        theta.append([np.nan] * 3 if bad else [PR_HAT[0], c, 0.5 / c])
        status.append("failed: CVODES: CV_TOO_MUCH_WORK at t = 0.5" if bad else
                      "ok: cost_change")
        failed.append(1 if bad else 0)
        stop_reason.append(-1 if bad else (3 if c == 1.6 else 0))
    P = len(value)
    with h5py.File(path, "w") as f:
        f.attrs["kind"] = "profile"
        problem_attributes(f, "toy")
        f.attrs["time_unit"] = "s"
        f.attrs["spec"] = ('model = "toy"\n[data.true_parameters]\nk = 2.5\nc = 0.9\n'
                           'd = 0.6\n[estimate]\nnames = ["k", "c", "d"]\n'
                           'lower = [0.1, 0.1, 0.0]\nupper = [20.0, 5.0, 2.0]\n'
                           'scale = ["log", "linear", "linear"]\n')
        f.attrs["identification_file"] = "toy_id.h5"
        g = f.create_group("profile")
        write_columns(g, [
            ("point_id", "int", np.arange(P, dtype=np.int32), "stable id"),
            ("parameter", "int", np.array(parameter, dtype=np.int32), "the one held"),
            ("direction", "int", np.array(direction, dtype=np.int32), "-1 down, +1 up"),
            ("step", "int", np.array(step, dtype=np.int32), "step number"),
            ("value", "double", np.array(value), "theta held, search scale"),
            ("failed", "int", np.array(failed, dtype=np.int32), "1: no result"),
            ("stop_reason", "int", np.array(stop_reason, dtype=np.int32), "stop"),
            ("status", "string", np.array(status, dtype=object), "why it stopped"),
            ("cost", "double", np.array(cost), "J at the point"),
            ("iterations", "int", np.full(P, 5, dtype=np.int32), "iterations"),
            ("evaluations", "int", np.full(P, 9, dtype=np.int32), "evaluations"),
            ("wall_seconds", "double", np.full(P, 0.01), "wall time"),
            ("cpu_seconds", "double", np.full(P, 0.01), "CPU time"),
            ("theta", "double", np.array(theta), "the profile path"),
        ])
        a = g.attrs
        a["parameter_names"] = np.array(PR_NAMES, dtype=object)
        a["parameter_scales"] = np.array(PR_SCALES, dtype=object)
        a["theta_hat"] = PR_HAT
        a["best_cost"] = PR_BEST
        a["cost_offset"] = 3.0
        a["level"] = 0.95
        a["chi2"] = 2 * PR_T
        a["threshold"] = PR_T
        a["noise_model"] = "gaussian"
        a["threshold_meaning"] = "likelihood ratio: J - J* <= chi2_1(level)/2"
        a["step"] = 0.02
        a["max_steps"] = 100
        a["rounds"] = 5
        iv = g.create_group("intervals")
        k_lo, k_hi = 2.0 * np.exp(-PR_K_END), 2.0 * np.exp(PR_K_END)
        iv["parameter"] = np.array([1, 0], dtype=np.int32)
        iv["name"] = np.array(["c", "k"], dtype=object)
        iv["theta_lower"] = np.array([np.nan, np.log(k_lo)])
        iv["theta_upper"] = np.array([PR_C_UPPER, np.log(k_hi)])
        iv["lower"] = np.array([123.0, k_lo])  # c's open end: garbage, not an end
        iv["upper"] = np.array([PR_C_UPPER, k_hi])
        iv["lower_end"] = np.array(["bound", "crossed"], dtype=object)
        iv["upper_end"] = np.array(["crossed", "crossed"], dtype=object)
        iv["hessian_lower"] = np.array([np.nan, 0.7])
        iv["hessian_upper"] = np.array([np.nan, 5.7])
        # pyPESTO's groups, which the reader leaves alone.
        f.create_group("profiling").create_group("0")
        f.create_group("problem").attrs["dim_full"] = 3


def vertical_lines(ax, ls):
    """x of the axes' vertical lines (axvline) of line style ls ("-", ":", "--")."""
    out = []
    for ln in ax.lines:
        x = np.asarray(ln.get_xdata(), dtype=float)
        if ln.get_linestyle() == ls and x.size == 2 and x[0] == x[1] and \
                list(ln.get_ydata()) == [0, 1]:
            out.append(float(x[0]))
    return sorted(out)


def horizontal_lines(ax, ls):
    out = []
    for ln in ax.lines:
        y = np.asarray(ln.get_ydata(), dtype=float)
        if ln.get_linestyle() == ls and y.size == 2 and y[0] == y[1] and \
                list(ln.get_xdata()) == [0, 1]:
            out.append(float(y[0]))
    return sorted(out)


def marker_points(ax, marker):
    """[(x, y)] of the points drawn with `marker` (data or blended coordinates)."""
    out = []
    for ln in ax.lines:
        if ln.get_marker() == marker and ln.get_linestyle() in ("None", ""):
            out += list(zip(np.asarray(ln.get_xdata(), dtype=float),
                            np.asarray(ln.get_ydata(), dtype=float)))
    return out


def labelled_lines(ax):
    """{label: Line2D} of the axes' lines with a label (not matplotlib's "_child...")."""
    return {ln.get_label(): ln for ln in ax.lines if not ln.get_label().startswith("_")}


def all_texts(ax):
    return [t.get_text() for t in ax.texts]


def draws_something(ax):
    return bool(ax.lines or ax.collections or ax.patches)


class PlotTestCase(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="attain_plot_unit.")
        cls.sweep_new = os.path.join(cls.tmp, "sweep_new.h5")
        cls.sweep_old = os.path.join(cls.tmp, "sweep_old.h5")
        cls.identify_new = os.path.join(cls.tmp, "identify_new.h5")
        cls.identify_old = os.path.join(cls.tmp, "identify_old.h5")
        write_sweep(cls.sweep_new, new_layout=True)
        write_sweep(cls.sweep_old, new_layout=False, time_unit=None)
        write_identify(cls.identify_new, new_layout=True)
        write_identify(cls.identify_old, new_layout=False, time_unit=None)
        cls.policy_1d = os.path.join(cls.tmp, "policy_1d.h5")
        cls.policy_2d = os.path.join(cls.tmp, "policy_2d.h5")
        write_parameter_sweep_1d(cls.policy_1d)
        write_parameter_sweep_2d(cls.policy_2d)
        cls.profile = os.path.join(cls.tmp, "profile.h5")
        write_profile(cls.profile)

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)


class ReaderTest(PlotTestCase):
    def test_sweep_failed_rows_come_from_the_failed_column(self):
        sweep = readers.load(self.sweep_new)
        self.assertIsInstance(sweep, readers.Sweep)
        np.testing.assert_array_equal(sweep.failed, np.array(SWEEP_FAILED, dtype=bool))
        np.testing.assert_array_equal(sweep.stop_reason, SWEEP_STOP_REASON)
        # Row 5 is failed by its text, not by its flag: not failed, but a limit was hit.
        np.testing.assert_array_equal(np.flatnonzero(sweep.stopped), [5])

    def test_stop_reasons_are_read_by_the_names_the_file_gives_them(self):
        # The same file with /enumerations/stop_reason in another order and its codes
        # written in that order: the reader maps them back by name.
        path = os.path.join(self.tmp, "sweep_enum.h5")
        shutil.copy(self.sweep_new, path)
        names = ("cost_change", "projected_gradient", "cost_floor", "iteration_limit", "evaluation_limit",
                 "line_search_failure", "numerical_failure")  # attain's, by the codes of older files
        order = list(reversed(names))
        with h5py.File(path, "r+") as f:
            codes = f["sweep/stop_reason"][()]
            f["sweep/stop_reason"][...] = [order.index(names[c]) if c >= 0 else c for c in codes]
            f.create_dataset("enumerations/stop_reason", data=np.array(order, dtype=object),
                             dtype=h5py.string_dtype())
        sweep = readers.load(path)
        np.testing.assert_array_equal(sweep.stop_reason, SWEEP_STOP_REASON)
        np.testing.assert_array_equal(np.flatnonzero(sweep.stopped), [5])

    def test_attributes_are_read_by_the_names_of_the_files_layout(self):
        # A group with an `attributes` table: a listed attribute reads, a listed one the
        # group does not carry gives the default, and a name the table does not list is
        # the reader's mistake (LayoutError), not a default.
        path = os.path.join(self.tmp, "layout.h5")
        entry = np.dtype([("name", h5py.string_dtype()), ("type", h5py.string_dtype()),
                          ("width", "i4"), ("description", h5py.string_dtype())])
        with h5py.File(path, "w") as f:
            g = f.create_group("sweep")
            g.attrs["tau_star"] = 1.5
            g.create_dataset("attributes", data=np.array(
                [("tau_star", "double", 1, "τ*"), ("phi_min", "double", 1, "least φ")], dtype=entry))
        with h5py.File(path, "r") as f:
            attrs = readers.Attributes(f["sweep"])
            self.assertEqual(attrs.number("tau_star"), 1.5)
            self.assertTrue(math.isnan(attrs.number("phi_min")))
            self.assertFalse(attrs.has("phi_min"))
            with self.assertRaises(readers.LayoutError) as e:
                attrs.number("tau_stat")
            self.assertIn("tau_stat", str(e.exception))
            self.assertIn("phi_min, tau_star", str(e.exception))
            # Without the table (files before the layouts): by name, defaults for the rest.
            with h5py.File(self.sweep_old, "r") as old:
                self.assertIsNone(readers.Attributes(old["sweep"]).layout)
                self.assertTrue(math.isnan(readers.Attributes(old["sweep"]).number("no_such")))

    def test_identify_failed_and_stopped_rows_come_from_the_columns(self):
        ident = readers.load(self.identify_new)
        self.assertIsInstance(ident, readers.Identify)
        # Row 7 (flag 1, text ok) is failed; row 8 (flag 0, text "failed") is not; row 9
        # is failed by flag (and has no finite cost).
        np.testing.assert_array_equal(np.flatnonzero(ident.failed), [7, 9])
        self.assertEqual(ident.optimum[7], -1)
        self.assertEqual(ident.optimum[8], 2)
        # Stopped: stop_reason 3, 4 or 5, whatever the text; row 5's "stopped:" is not.
        np.testing.assert_array_equal(np.flatnonzero(ident.stopped), [3, 4])
        self.assertIn("2 of 10 starts failed", ident.failed_note())

    def test_old_layout_falls_back_to_the_status_text(self):
        sweep = readers.load(self.sweep_old)
        self.assertIsNone(sweep.stop_reason)
        np.testing.assert_array_equal(np.flatnonzero(sweep.failed), [5])
        self.assertEqual(sweep.tau.size, T)
        self.assertEqual(sweep.n, N_STATES)
        self.assertEqual(sweep.m, 1)
        self.assertIsNotNone(sweep.optimal)
        ident = readers.load(self.identify_old)
        self.assertIsNone(ident.stop_reason)
        # Text "failed" (rows 8, 9), plus row 9's infinite cost; row 5's "stopped:" text.
        np.testing.assert_array_equal(np.flatnonzero(ident.failed), [8, 9])
        np.testing.assert_array_equal(np.flatnonzero(ident.stopped), [5])
        self.assertEqual(ident.q, Q)
        self.assertEqual(ident.best, 0)
        np.testing.assert_allclose(ident.truth, [2.0, 5.0])

    def test_time_unit_comes_from_the_attribute(self):
        # model "budworm" would give "yr" by the old rule; the attribute says "min".
        self.assertEqual(readers.load(self.sweep_new).time_unit, "min")
        self.assertEqual(readers.load(self.identify_new).time_unit, "ms")

    def test_time_unit_without_the_attribute_follows_the_old_rule(self):
        self.assertEqual(readers.load(self.sweep_old).time_unit, "yr")  # model budworm
        self.assertEqual(readers.load(self.identify_old).time_unit, "s")

    def test_time_unit_reaches_the_labels(self):
        ax = sweep_figures.phi_axes(readers.load(self.sweep_new), Figure().add_subplot())
        self.assertIn("[min]", ax.get_xlabel())

    def test_column_table_is_read(self):
        with h5py.File(self.sweep_new, "r") as f:
            columns = readers.RowColumns(f["sweep"])
            self.assertEqual(columns.table["status"].type, "string")
            self.assertEqual(columns.table["final_state"].width, N_STATES)
            self.assertEqual(columns.table["controls"].width, N)
            self.assertEqual(columns.numbers("controls", T, per_row=True).shape, (T, N))
            self.assertEqual(columns.table["phi"].description, "distance to the target")
            # The table's type is checked: a string column does not read as numbers.
            self.assertIsNone(columns.numbers("status", T))
        with h5py.File(self.sweep_old, "r") as f:
            columns = readers.RowColumns(f["sweep"])
            self.assertIsNone(columns.table)
            self.assertEqual(len(columns.strings("status", T)), T)

    def test_with_a_table_only_listed_columns_are_read(self):
        path = os.path.join(self.tmp, "unlisted.h5")
        shutil.copyfile(self.sweep_new, path)
        with h5py.File(path, "a") as f:
            s = f["sweep"]
            table = s["columns"][()]
            del s["columns"]
            s["columns"] = table[[text_of(r["name"]) != "status" for r in table]]
        sweep = readers.load(path)
        self.assertEqual(sweep.status, ["ok"] * T)
        np.testing.assert_array_equal(sweep.failed, np.array(SWEEP_FAILED, dtype=bool))

    def test_not_an_attain_file(self):
        path = os.path.join(self.tmp, "plain.h5")
        with h5py.File(path, "w") as f:
            f["data"] = np.arange(3.0)
        with self.assertRaises(readers.InputError):
            readers.load(path)


def text_of(value):
    return value.decode() if isinstance(value, bytes) else str(value)


class SweepFigureTest(PlotTestCase):
    def setUp(self):
        self.sweep = readers.load(self.sweep_new)

    def test_axes_functions_draw_on_the_given_axes(self):
        for name, draw in (
                ("phi_axes", lambda s, ax: sweep_figures.phi_axes(s, ax)),
                ("phi_axes zoom", lambda s, ax: sweep_figures.phi_axes(
                    s, ax, sweep_figures.zoom_range(s), zoom=True)),
                ("control_axes", lambda s, ax: sweep_figures.control_axes(s, 0, ax)),
                ("state_axes", lambda s, ax: sweep_figures.state_axes(s, 1, ax)),
                ("switching_axes", lambda s, ax: sweep_figures.switching_axes(s, 0, ax)),
                ("costate_axes", lambda s, ax: sweep_figures.costate_axes(s, 0, ax))):
            with self.subTest(name):
                ax = Figure().add_subplot()
                out = draw(self.sweep, ax)
                self.assertIs(out, ax)
                self.assertTrue(draws_something(ax), "nothing drawn")

    def test_axes_functions_make_their_own_axes(self):
        ax = sweep_figures.state_axes(self.sweep, 0)
        self.assertIsInstance(ax, Axes)
        self.assertTrue(draws_something(ax))

    def test_figure_functions_draw_on_the_given_figure(self):
        for draw in (sweep_figures.phi_figure, sweep_figures.controls_figure,
                     sweep_figures.states_figure, sweep_figures.costates_figure):
            with self.subTest(draw.__name__):
                fig = Figure()
                out = draw(self.sweep, fig=fig)
                self.assertIs(out, fig)
                self.assertTrue(fig.axes)
                self.assertTrue(any(draws_something(ax) for ax in fig.axes))
                self.assertIsInstance(draw(self.sweep), Figure)

    def test_phi_marks_the_rows_the_failed_column_flags(self):
        ax = sweep_figures.phi_axes(self.sweep, Figure().add_subplot())
        labels = [t.get_text() for t in ax.get_legend().get_texts()]
        self.assertIn("failed / no φ (1)", labels)
        crosses = [ln for ln in ax.lines if ln.get_marker() == "x"]
        self.assertEqual(len(crosses), 1)
        # At row 2 (flagged, text "ok"), not at row 5 (text "failed", not flagged).
        np.testing.assert_array_equal(crosses[0].get_xdata(), [self.sweep.tau[2]])

    def test_phi_zooms_on_the_refinement(self):
        # The overview, the zoom and the zoom's colour bar of the refinement rounds.
        fig = sweep_figures.phi_figure(self.sweep)
        self.assertEqual(len(fig.axes), 3)
        self.assertIn("zoom", fig.axes[1].get_title())

    def test_polished_tau_star_and_switches_are_drawn(self):
        self.assertAlmostEqual(self.sweep.polished_tau, 1.5003)
        np.testing.assert_array_equal(self.sweep.polished_switches[0], [0.7501])
        ax = sweep_figures.phi_axes(self.sweep, Figure().add_subplot())
        labels = [t.get_text() for t in ax.get_legend().get_texts()]
        self.assertTrue(any(l.startswith("polished τ* = 1.500300000") for l in labels), labels)
        ax = sweep_figures.control_axes(self.sweep, 0, Figure().add_subplot())
        polished = [ln for ln in ax.lines if ln.get_label() == "polished switching time"]
        self.assertEqual(len(polished), 1)
        self.assertEqual(polished[0].get_xdata()[0], 0.7501)

    def test_old_files_have_no_polish(self):
        old = readers.load(self.sweep_old)
        self.assertTrue(math.isnan(old.polished_tau))
        self.assertIsNone(old.polished_switches)

    def test_costates_use_optimal_below(self):
        traj, note = self.sweep.costate_trajectory()
        self.assertIs(traj, self.sweep.optimal_below)
        self.assertIn("unreached", note)

    def test_missing_optimal_is_missing_data(self):
        self.sweep.optimal = None
        self.sweep.optimal_below = None
        for draw in (sweep_figures.controls_figure, sweep_figures.states_figure,
                     sweep_figures.costates_figure):
            with self.assertRaises(MissingData):
                draw(self.sweep)


class IdentifyFigureTest(PlotTestCase):
    def setUp(self):
        self.ident = readers.load(self.identify_new)

    def test_waterfall_draws_on_the_given_axes(self):
        ax = Figure().add_subplot()
        self.assertIs(identify_figures.waterfall(self.ident, ax), ax)
        self.assertTrue(ax.collections and ax.lines)
        labels = [t.get_text() for t in ax.get_legend().get_texts()]
        self.assertIn("hollow: stopped (2)", labels)
        self.assertIn("failed: 2 (no cost; at the top)", labels)
        self.assertIsInstance(identify_figures.waterfall(self.ident), Axes)

    def test_fit_axes_draws_on_the_given_axes(self):
        ax = Figure().add_subplot()
        self.assertIs(identify_figures.fit_axes(self.ident, 1, ax), ax)
        self.assertEqual(len(ax.lines), 2)  # the fit and the data

    def test_figure_functions_draw_on_the_given_figure(self):
        for draw in (identify_figures.estimates_figure, identify_figures.fit_figure):
            with self.subTest(draw.__name__):
                fig = Figure()
                self.assertIs(draw(self.ident, fig=fig), fig)
                self.assertTrue(any(draws_something(ax) for ax in fig.axes))
                self.assertIsInstance(draw(self.ident), Figure)

    def test_observables_are_the_panels_when_the_data_observe_them(self):
        # The data observe one observable (a ratio of the states), not the two states: the
        # fit figure has its one panel, drawn from fit/y against data/y, named after it.
        path = os.path.join(self.tmp, "observables.h5")
        shutil.copyfile(self.identify_new, path)
        with h5py.File(path, "a") as f:
            d, fit = f["identify/data"], f["identify/fit"]
            td, t = d["t"][()], fit["t"][()]
            del d["y"]
            d["y"] = (np.sin(td) / 2.0 + 0.01)[:, None]
            d.attrs["observables"] = np.array(["ratio"], dtype=object)
            d.attrs["formulas"] = np.array(["x1 / 2"], dtype=object)
            fit["y"] = (np.sin(t) / 2.0)[:, None]
            fit["y_at_data"] = (np.sin(td) / 2.0)[:, None]
        ident = readers.load(path)
        self.assertEqual(ident.observables, ["ratio"])
        fig = identify_figures.fit_figure(ident)
        drawn = [ax for ax in fig.axes if draws_something(ax)]
        self.assertEqual(len(drawn), 1)
        self.assertEqual(drawn[0].get_title(loc="left"), "ratio: RMS residual 0.01")
        self.assertTrue(np.allclose(drawn[0].lines[0].get_ydata(), np.sin(t) / 2.0))

    def test_old_layout_draws_too(self):
        ident = readers.load(self.identify_old)
        self.assertTrue(draws_something(identify_figures.waterfall(ident)))
        self.assertIsInstance(identify_figures.estimates_figure(ident), Figure)
        fig = identify_figures.fit_figure(ident)
        self.assertIn("[s]", fig.axes[-1].get_xlabel())


def dashed_vertical_lines(ax):
    """x of the axes' dashed vertical lines (axvline: constant x, axes-fraction y)."""
    out = []
    for ln in ax.lines:
        x = np.asarray(ln.get_xdata(), dtype=float)
        if ln.get_linestyle() == "--" and x.size == 2 and x[0] == x[1] and \
                list(ln.get_ydata()) == [0, 1]:
            out.append(float(x[0]))
    return sorted(out)


def region_and_line_labels(ax):
    """(the regions' structure labels in x order, the change lines' labels in x order)."""
    lines = sorted((t for t in ax.texts if isinstance(t, Annotation)), key=lambda t: t.xy[0])
    regions = sorted((t for t in ax.texts if not isinstance(t, Annotation)),
                     key=lambda t: t.get_position()[0])  # axes fractions
    return [t.get_text() for t in regions], [t.get_text() for t in lines]


def legend_texts(ax):
    legend = ax.get_legend()
    return [t.get_text() for t in legend.get_texts()] if legend is not None else []


def check_png(test, path):
    """path is a PNG that opens, is at least 300 px a side and is not blank."""
    with open(path, "rb") as fh:
        test.assertEqual(fh.read(8), b"\x89PNG\r\n\x1a\n", path)
    img = np.asarray(mpimg.imread(path), dtype=float)
    test.assertGreaterEqual(min(img.shape[:2]), 300, path)
    rgb = img[:, :, :3] if img.ndim == 3 else img
    test.assertGreater(float(rgb.std()), 0.02, "%s looks blank" % path)


class ParameterSweepReaderTest(PlotTestCase):
    def test_reads_the_policy_table(self):
        ps = readers.load(self.policy_1d)
        self.assertIsInstance(ps, readers.ParameterSweep)
        self.assertEqual((ps.P, ps.d, ps.m), (PS_LOAD.size, 1, 2))
        self.assertEqual(ps.axes[0].name, "load")
        self.assertEqual(ps.axes[0].unit, "kg")
        self.assertTrue(ps.axes[0].log)
        np.testing.assert_array_equal(ps.axes[0].values, PS_LOAD)
        np.testing.assert_array_equal(ps.coords[:, 0], np.arange(PS_LOAD.size))
        np.testing.assert_array_equal(ps.failed, np.array(PS_FAILED, dtype=bool))
        np.testing.assert_array_equal(ps.reached, np.array(PS_REACHED, dtype=bool))
        np.testing.assert_array_equal(np.flatnonzero(ps.not_reached), [6])
        self.assertTrue(np.isnan(ps.tau_star[[3, 6]]).all())
        self.assertEqual(ps.counts(), (5, 1, 1))
        self.assertEqual(ps.arcs[0], PS_ARCS_F)
        self.assertEqual(ps.switches[1].shape, (PS_LOAD.size, 2))
        self.assertIsNone(ps.structure(3))
        self.assertEqual(ps.structure(6), ("-0+", "+-+"))
        self.assertEqual(ps.structure_text(ps.structure(0)), "F -+, T +-")
        self.assertEqual(ps.tol, 1e-4)
        self.assertIn("1 of 7 grid points failed", ps.failed_note())
        tau, phi = ps.tasks.of_point(0)
        self.assertEqual(tau.size, 12)
        self.assertTrue(np.all(np.diff(tau) > 0))
        self.assertEqual(ps.tasks.of_point(3)[0].size, 0)  # the failed point's tasks

    def test_two_axes_are_curves_along_the_first(self):
        ps = readers.load(self.policy_2d)
        self.assertEqual([a.name for a in ps.axes], ["x0.x1", "x0.x2"])
        np.testing.assert_array_equal(ps.coords[1], [0, 1])  # row-major, last axis fastest
        curves = ps.curves()
        self.assertEqual([c.label for c in curves],
                         ["x0.x2 = -0.5 m/s", "x0.x2 = 0.5 m/s"])
        np.testing.assert_array_equal(curves[0].rows, [0, 2, 4])
        np.testing.assert_array_equal(curves[1].rows, [1, 3, 5])
        np.testing.assert_array_equal(curves[1].x, PS2_X1)

    def test_without_policy_is_an_input_error(self):
        path = os.path.join(self.tmp, "no_policy.h5")
        with h5py.File(path, "w") as f:
            f.attrs["kind"] = "parameter_sweep"
        with self.assertRaisesRegex(readers.InputError, "no /policy group"):
            readers.load(path)


class StructureChangeTest(PlotTestCase):
    def test_structure_changes_skip_points_without_a_policy(self):
        a, b, c = ("-+",), ("-0+",), ("+",)
        self.assertEqual(psf.structure_changes([a, a, None, b, b, c]), [(1, 3), (4, 5)])
        self.assertEqual(psf.structure_changes([a, a, a]), [])
        self.assertEqual(psf.structure_changes([None, a, None]), [])
        self.assertEqual(psf.structure_changes([]), [])
        self.assertEqual(psf.change_positions([0.0, 1.0, 2.0, 3.0], [a, b, None, c]),
                         [0.5, 2.0])
        self.assertEqual(psf.change_positions([1.0, 4.0], [a, b], log=True), [2.0])
        regions = psf.structure_regions([0.0, 1.0, 2.0], [a, a, b])
        self.assertEqual(regions, [(-np.inf, 1.5, a), (1.5, np.inf, b)])

    def test_changes_of_the_synthetic_grids(self):
        ps = readers.load(self.policy_1d)
        curve, = ps.curves()
        st = psf.curve_structures(ps, curve)
        self.assertEqual(psf.structure_changes(st), PS_CHANGES)
        np.testing.assert_allclose(psf.change_positions(curve.x, st, log=True), PS_CHANGE_X)
        self.assertEqual(psf.changed_controls(ps, st[2], st[4]), ["F"])
        self.assertEqual(psf.changed_controls(ps, st[5], st[6]), ["T"])
        ps2 = readers.load(self.policy_2d)
        found = [psf.change_positions(c.x, psf.curve_structures(ps2, c))
                 for c in ps2.curves()]
        self.assertEqual(found, [[], [0.75]])


class ParameterSweepFigureTest(PlotTestCase):
    def setUp(self):
        self.ps = readers.load(self.policy_1d)
        self.ps2 = readers.load(self.policy_2d)

    def test_figure_functions_draw_on_the_given_figure(self):
        for ps in (self.ps, self.ps2):
            for draw in (psf.tau_star_figure, psf.switching_times_figure,
                         psf.phi_curves_figure):
                with self.subTest(draw.__name__, d=ps.d):
                    fig = Figure()
                    self.assertIs(draw(ps, fig=fig), fig)
                    self.assertTrue(any(draws_something(ax) for ax in fig.axes))
                    self.assertIsInstance(draw(ps), Figure)

    def test_axes_functions_draw_on_the_given_axes(self):
        for name, draw in (("tau_star_axes", psf.tau_star_axes),
                           ("switching_times_axes",
                            lambda ps, ax: psf.switching_times_axes(ps, 1, ax)),
                           ("phi_curves_axes", psf.phi_curves_axes)):
            with self.subTest(name):
                ax = Figure().add_subplot()
                self.assertIs(draw(self.ps, ax), ax)
                self.assertTrue(draws_something(ax))

    def test_tau_star_marks_failed_not_reached_and_the_changes(self):
        ax = psf.tau_star_axes(self.ps, Figure().add_subplot())
        self.assertEqual(ax.get_xscale(), "log")
        self.assertIn("load [kg]", ax.get_xlabel())
        np.testing.assert_allclose(dashed_vertical_lines(ax), PS_CHANGE_X)
        labels = legend_texts(ax)
        self.assertIn("not reached (τ0) (1)", labels)
        self.assertIn("failed, no policy (1; at the bottom)", labels)
        self.assertIn("switching structure changes", labels)
        self.assertIn("1 failed", ax.get_title(loc="left"))
        # The failed point as a cross at the bottom, the unreached one hollow at tau0.
        crosses = [ln for ln in ax.lines if ln.get_marker() == "x"]
        self.assertEqual(len(crosses), 1)
        np.testing.assert_array_equal(crosses[0].get_xdata(), [PS_LOAD[3]])
        hollow = [ln for ln in ax.lines if ln.get_marker() == "o" and
                  ln.get_linestyle() == "None" and ln.get_markerfacecolor() == "none"]
        self.assertEqual(len(hollow), 1)
        np.testing.assert_array_equal(hollow[0].get_xdata(), [PS_LOAD[6]])
        np.testing.assert_allclose(hollow[0].get_ydata(), [self.ps.tau0[6]])
        # The regions' structures at the top (one label each), the lines' labels.
        regions, lines = region_and_line_labels(ax)
        self.assertEqual(regions, ["F -+, T +-", "F -0+, T +-", "F -0+, T +-+"])
        self.assertEqual(lines, ["F changes", "T changes"])

    def test_switching_times_panels_per_control(self):
        fig = psf.switching_times_figure(self.ps)
        axes = [ax for ax in fig.axes if ax.get_visible()]
        self.assertEqual(len(axes), 2)
        for ax, name in zip(axes, ("F", "T")):
            np.testing.assert_allclose(dashed_vertical_lines(ax), PS_CHANGE_X)
            self.assertTrue(ax.get_title(loc="left").startswith(name + ":"))
        # Each panel's regions are labelled with its own control's arcs (neighbouring
        # regions where only another control changes are one); every line is labelled.
        self.assertEqual(region_and_line_labels(axes[0]),
                         (["F -+", "F -0+"], ["F changes", "T changes"]))
        self.assertEqual(region_and_line_labels(axes[1]),
                         (["T +-", "T +-+"], ["F changes", "T changes"]))
        self.assertIn("switch 2", legend_texts(axes[0]))
        # Lines broken where the structure changes: F's switch 1 in two pieces (points
        # 0-2 and 4-5) plus point 6 alone; nothing at the failed point.
        pieces = [ln for ln in axes[0].lines if ln.get_marker() == "o"]
        xs = [list(ln.get_xdata()) for ln in pieces]
        self.assertIn(list(PS_LOAD[:3]), xs)
        self.assertIn(list(PS_LOAD[4:6]), xs)
        self.assertNotIn(PS_LOAD[3], np.concatenate(xs))

    def test_two_axes_curves_carry_their_structure(self):
        ax = psf.tau_star_axes(self.ps2, Figure().add_subplot())
        labels = legend_texts(ax)
        self.assertIn("x0.x2 = -0.5 m/s: u -+", labels)
        self.assertIn("x0.x2 = 0.5 m/s: u + │ u -+", labels)
        self.assertEqual(dashed_vertical_lines(ax), [0.75])
        self.assertEqual(ax.get_xscale(), "linear")
        ax = psf.switching_times_axes(self.ps2, 0, Figure().add_subplot())
        self.assertEqual(dashed_vertical_lines(ax), [0.75])

    def test_phi_curves(self):
        ax = psf.phi_curves_axes(self.ps, Figure().add_subplot())
        self.assertEqual(ax.get_yscale(), "log")
        self.assertIn("tolerance φ = 0.0001", legend_texts(ax))
        self.assertIn("not reached: m0 at τ0", legend_texts(ax))
        self.assertIn("all 6 grid points", ax.get_title(loc="left"))  # not the failed one
        self.assertTrue(any(a.get_ylabel() == "load [kg]" for a in ax.figure.axes))
        ax = psf.phi_curves_axes(self.ps2, Figure().add_subplot())
        self.assertIn("x0.x2 = 0.5 m/s", legend_texts(ax))  # line style per x0.x2

    def test_many_curves_are_capped(self):
        path = os.path.join(self.tmp, "policy_many.h5")
        write_parameter_sweep_2d(path, x2=np.linspace(-1.0, 1.0, 12))
        ps = readers.load(path)
        self.assertEqual(len(ps.curves()), 12)
        ax = psf.tau_star_axes(ps, Figure().add_subplot())
        self.assertIn("10 of 12 curves shown", ax.get_title(loc="left"))
        self.assertEqual(len([t for t in legend_texts(ax) if t.startswith("x0.x2")]), 10)
        fig = psf.phi_curves_figure(ps)
        self.assertIn("12 of 36 grid points", fig.axes[0].get_title(loc="left"))

    def test_no_policy_anywhere_is_missing_data(self):
        self.ps.failed[:] = True
        self.ps.reached[:] = False
        with self.assertRaises(MissingData):
            psf.switching_times_figure(self.ps)
        self.ps.tasks = None
        with self.assertRaises(MissingData):
            psf.phi_curves_figure(self.ps)
        self.assertIsInstance(psf.tau_star_figure(self.ps), Figure)  # crosses only



class ProfileReaderTest(PlotTestCase):
    def test_reads_the_profile_table(self):
        pr = readers.load(self.profile)
        self.assertIsInstance(pr, readers.Profile)
        self.assertEqual((pr.P, pr.q), (17, 3))
        self.assertEqual(pr.model, "toy")
        self.assertEqual(pr.names, PR_NAMES)
        self.assertEqual(pr.scales, PR_SCALES)
        np.testing.assert_allclose(pr.theta_hat, PR_HAT)
        self.assertEqual((pr.best_cost, pr.threshold, pr.level), (PR_BEST, PR_T, 0.95))
        self.assertEqual(pr.noise_model, "gaussian")
        self.assertEqual(pr.profiled(), [1, 0])  # the intervals' order; d not profiled
        np.testing.assert_array_equal(np.flatnonzero(pr.failed), [15])
        np.testing.assert_array_equal(np.flatnonzero(pr.stopped), [14])
        dj = pr.delta_j
        self.assertTrue(np.isnan(dj[15]))
        np.testing.assert_allclose(dj[:8], 1.5 * PR_K_STEPS ** 2)
        self.assertEqual(pr.theta.shape, (17, 3))
        np.testing.assert_allclose(pr.own(0, pr.value[pr.rows(0)]),
                                   2.0 * np.exp(PR_K_STEPS))  # k in its own units
        np.testing.assert_allclose(pr.own(1, [0.5]), [0.5])
        np.testing.assert_allclose(pr.lower_bound, [0.1, 0.1, 0.0])
        np.testing.assert_allclose(pr.upper_bound, [20.0, 5.0, 2.0])
        np.testing.assert_allclose(pr.truth, [2.5, 0.9, 0.6])
        self.assertIn("1 of 17 profile points failed (1× CVODES: CV_TOO_MUCH_WORK)",
                      pr.failed_note())

    def test_reads_the_intervals(self):
        pr = readers.load(self.profile)
        k, c = pr.interval(0), pr.interval(1)
        self.assertTrue(k.crossed("lower") and k.crossed("upper"))
        np.testing.assert_allclose([k.lower, k.upper],
                                   [2.0 * np.exp(-PR_K_END), 2.0 * np.exp(PR_K_END)])
        self.assertEqual((k.hessian_lower, k.hessian_upper), (0.7, 5.7))
        self.assertEqual((c.lower_end, c.upper_end), ("bound", "crossed"))
        self.assertFalse(c.crossed("lower"))
        self.assertTrue(np.isnan(c.lower))  # the file's 123 at the open end is dropped
        self.assertEqual(c.upper, PR_C_UPPER)
        self.assertTrue(np.isnan(c.hessian_lower) and np.isnan(c.hessian_upper))
        self.assertIsNone(pr.interval(2))

    def test_interval_ends_are_read_by_the_names_the_file_gives_their_codes(self):
        # The codes through /enumerations/interval_end, listed here in another order
        # than the words' file had: the names come from the file, not from the reader.
        path = os.path.join(self.tmp, "profile_codes.h5")
        shutil.copy(self.profile, path)
        order = ["steps", "failed", "crossed", "bound"]
        with h5py.File(path, "r+") as f:
            iv = f["profile/intervals"]
            iv["lower_end_code"] = np.array([order.index("bound"), order.index("crossed")], dtype=np.int32)
            iv["upper_end_code"] = np.array([order.index("steps"), order.index("crossed")], dtype=np.int32)
            f.create_dataset("enumerations/interval_end", data=np.array(order, dtype=object),
                             dtype=h5py.string_dtype())
        c = readers.load(path).interval(1)
        self.assertEqual((c.lower_end, c.upper_end), ("bound", "steps"))  # the words said "crossed"
        self.assertFalse(c.crossed("upper"))
        self.assertEqual(pf.end_text(c, "lower"), "open (bound)")

    def test_without_profile_is_an_input_error(self):
        path = os.path.join(self.tmp, "profile_missing.h5")
        with h5py.File(path, "w") as f:
            f.attrs["kind"] = "profile"
            f.create_group("profiling")  # pyPESTO's group alone is not enough
        with self.assertRaises(readers.InputError) as cm:
            readers.load(path)
        self.assertIn("no /profile group", str(cm.exception))


class ProfileFigureTest(PlotTestCase):
    def setUp(self):
        self.pr = readers.load(self.profile)

    def test_log_scale_profile_crossed_both_ways(self):
        ax = pf.profile_axes(self.pr, 0, Figure().add_subplot(1, 1, 1))
        self.assertEqual(ax.get_xscale(), "log")  # k spans a factor 25
        self.assertEqual(ax.get_yscale(), "linear")
        self.assertEqual(horizontal_lines(ax, "--"), [PR_T])
        self.assertTrue(any("95 % threshold" in t for t in all_texts(ax)), all_texts(ax))
        np.testing.assert_allclose(vertical_lines(ax, "-"),
                                   [2.0 * np.exp(-PR_K_END), 2.0 * np.exp(PR_K_END)])
        np.testing.assert_allclose(vertical_lines(ax, ":"), [0.7, 5.7])  # the Hessian's
        self.assertFalse(any("open" in t for t in all_texts(ax)))
        self.assertEqual(marker_points(ax, "*"), [(2.0, 0.0)])  # the best estimate
        # The curve: every point in k's own units and the best estimate, sorted.
        curve = [ln for ln in ax.lines if ln.get_linestyle() == "-" and
                 len(ln.get_xdata()) > 2 and ln.get_marker() in ("None", "")][0]
        np.testing.assert_allclose(curve.get_xdata(),
                                   2.0 * np.exp(np.insert(PR_K_STEPS, 4, 0.0)))
        np.testing.assert_allclose(curve.get_ydata(),
                                   1.5 * np.insert(PR_K_STEPS, 4, 0.0) ** 2)
        # The true value (synthetic data) on the x axis.
        self.assertEqual([x for x, _ in marker_points(ax, "^")], [2.5])
        self.assertEqual(ax.get_title(loc="left"), "k: [%.5g, %.5g]\nHessian: [0.7, 5.7]"
                         % (2.0 * np.exp(-PR_K_END), 2.0 * np.exp(PR_K_END)))

    def test_open_end_failed_and_stopped_points(self):
        ax = pf.profile_axes(self.pr, 1, Figure().add_subplot(1, 1, 1))
        self.assertEqual(ax.get_xscale(), "linear")
        self.assertEqual(vertical_lines(ax, "-"), [PR_C_UPPER])  # the crossed end only
        self.assertEqual(vertical_lines(ax, ":"), [])  # the Hessian is singular
        self.assertIn("← open: bound", all_texts(ax))
        self.assertIn("Hessian: singular", ax.get_title(loc="left"))
        self.assertIn("[open (bound), 1.7]", ax.get_title(loc="left"))
        crosses = marker_points(ax, "x")
        self.assertEqual([x for x, _ in crosses], [1.9])  # the failed point, at the top
        self.assertGreater(crosses[0][1], 0.9)
        hollow = [ln for ln in ax.lines if ln.get_marker() == "o" and
                  ln.get_markerfacecolor() == "white"]
        self.assertEqual([list(ln.get_xdata()) for ln in hollow], [[1.6]])
        self.assertTrue(ax.patches, "c's lower bound 0.1 is shaded")
        x0, x1 = ax.get_xlim()
        self.assertLess(x0, 0.1)
        self.assertGreater(x1, 2.2)

    def test_tiny_threshold_gets_a_symlog_axis(self):
        import dataclasses
        pr = dataclasses.replace(self.pr, threshold=1e-3)
        ax = pf.profile_axes(pr, 1, Figure().add_subplot(1, 1, 1))
        self.assertEqual(ax.get_yscale(), "symlog")
        self.assertEqual(horizontal_lines(ax, "--"), [1e-3])
        self.assertGreater(ax.get_ylim()[1], 3.5)

    def test_path_of_the_others(self):
        # c's profile: d compensates (c d = 0.5, up to 10 times its estimate): log axis
        # of the ratio; k stays put. The failed point is left out.
        ax = pf.path_axes(self.pr, 1, Figure().add_subplot(1, 1, 1))
        self.assertEqual(ax.get_yscale(), "log")
        lines = labelled_lines(ax)
        self.assertEqual(sorted(lines), ["d", "k"])
        x = np.asarray(lines["d"].get_xdata())
        np.testing.assert_allclose(x, [0.1, 0.2, 0.4, 0.6, 0.8, 1.0, 1.3, 1.6, 2.2])
        np.testing.assert_allclose(lines["d"].get_ydata(), 1.0 / x)
        np.testing.assert_allclose(lines["k"].get_ydata(), np.ones(x.size))
        self.assertEqual(vertical_lines(ax, "-"), [PR_C_UPPER])
        # k's profile: c moves by 10 % per unit of ln k, within [1/2, 2]: a change in %.
        ax = pf.path_axes(self.pr, 0, Figure().add_subplot(1, 1, 1))
        self.assertEqual(ax.get_yscale(), "linear")
        self.assertIn("[%]", ax.get_ylabel())
        lines = labelled_lines(ax)
        np.testing.assert_allclose(lines["c"].get_ydata(),
                                   10.0 * np.insert(PR_K_STEPS, 4, 0.0), atol=1e-9)
        np.testing.assert_allclose(lines["d"].get_ydata(), 0.0, atol=1e-12)

    def test_coinciding_paths_are_named(self):
        ys = {0: np.array([1.0, 2.0, 4.0]), 1: np.array([1.0, 2.0, 4.0]),
              2: np.array([1.0, 1.001, 1.002])}
        self.assertEqual(pf.coinciding(ys, True), [(0, 1)])
        ys[2] = ys[0].copy()  # 0 under 1 already; 1 under 2
        self.assertEqual(pf.coinciding(ys, True), [(0, 1), (1, 2)])
        # Unmoved paths lie on the line of no change together: not named.
        flat = {0: np.ones(3), 1: np.ones(3) * 1.0001}
        self.assertEqual(pf.coinciding(flat, True), [])

    def test_figure(self):
        fig = pf.profiles_figure(self.pr)
        self.assertIsInstance(fig, Figure)
        # c's then k's panel pair (the intervals' order), and the legend's row.
        self.assertEqual(len(fig.axes), 5)
        self.assertIn("c: [open (bound)", fig.axes[0].get_title(loc="left"))
        self.assertTrue(fig.axes[2].get_title(loc="left").startswith("k: ["))
        self.assertIs(fig.axes[1].get_shared_x_axes().joined(fig.axes[0], fig.axes[1]),
                      True)
        title = fig._suptitle.get_text()
        self.assertIn("toy — profile likelihoods of 2 parameters", title)
        self.assertIn("95 % intervals where J − J* ≤ 1.92", title)
        self.assertIn("likelihood ratio: J − J* ≤ χ²₁(0.95)/2", title)
        legend = fig.axes[-1].get_legend()
        texts = [t.get_text() for t in legend.get_texts()]
        for want in ("95 % threshold", "interval end (crossed)", "failed point (1; at "
                     "the top)", "stopped (a limit hit)", "outside the bounds",
                     "true value (synthetic data)", "k", "c", "d"):
            self.assertIn(want, texts)
        own = Figure()
        self.assertIs(pf.profiles_figure(self.pr, own), own)

    def test_axes_functions_make_their_own_axes(self):
        for f in (pf.profile_axes, pf.path_axes):
            ax = f(self.pr, 0)
            self.assertIsInstance(ax, Axes)
            self.assertTrue(draws_something(ax))

    def test_no_points_is_missing_data(self):
        empty = readers.Profile(parameter=np.array([], dtype=int), value=np.array([]),
                                cost=np.array([]), failed=np.array([], dtype=bool),
                                theta_hat=np.array([0.0, 1.0]))
        with self.assertRaises(MissingData):
            pf.profiles_figure(empty)


def copy_with(test, source, name, change):
    """A copy of source (in the test's folder) changed by change(h5py.File)."""
    path = os.path.join(test.tmp, name)
    shutil.copyfile(source, path)
    with h5py.File(path, "a") as f:
        change(f)
    return path


def replace_dataset(group, name, values, attrs=None):
    old = dict(group[name].attrs) if attrs is None else attrs
    del group[name]
    group[name] = values
    for k, v in old.items():
        group[name].attrs[k] = v


class TraceReaderTest(PlotTestCase):
    def test_ragged_reads_every_row(self):
        expected = sweep_traces(np.abs(np.r_[np.linspace(1.0, 2.0, T)[:6], 1.49, 1.51]
                                       - 1.5) + 1e-4)
        with h5py.File(self.sweep_new, "r") as f:
            columns = readers.RowColumns(f["sweep"])
            self.assertEqual(columns.table["trace"].type, "ragged")
            self.assertIsNone(columns.numbers("trace", T))  # not a numeric column
            fields, rows = columns.ragged("trace", T)
        self.assertEqual(fields, TRACE_FIELDS)
        self.assertEqual(len(rows), T)
        for i in range(T):
            np.testing.assert_allclose(rows[i], expected[i])
        self.assertEqual(rows[2].shape, (0, len(TRACE_FIELDS)))  # the failed row

    def test_traces_reach_the_results(self):
        sweep = readers.load(self.sweep_new)
        self.assertIsInstance(sweep.trace, readers.Trace)
        self.assertTrue(sweep.trace.on)
        self.assertEqual(sweep.optimal_task, SWEEP_OPTIMAL_TASK)
        self.assertEqual(sweep.optimal_row(), SWEEP_OPTIMAL_TASK)
        self.assertEqual(sweep.trace.solves(SWEEP_OPTIMAL_TASK), [0, 1, 2])
        np.testing.assert_array_equal(
            sweep.trace.field(SWEEP_OPTIMAL_TASK, "iteration"),
            [0, 1, 2, 3, 4, 5, 6, 0, 1, 2, 3, 4, 0, 1, 2])
        self.assertIsNone(sweep.trace.field(0, "alpha_1"))
        ident = readers.load(self.identify_new)
        self.assertEqual(ident.trace.fields, TRACE_FIELDS + ["alpha_1", "alpha_2"])
        self.assertEqual(len(ident.trace.rows), S)
        self.assertEqual(ident.trace.entries,
                         sum(4 + i for i in range(S) if np.isfinite(ID_COST[i])))
        np.testing.assert_array_equal(np.flatnonzero(ident.converged), ID_CONVERGED)

    def test_without_a_trace_it_is_none(self):
        # Older files: no trace dataset at all.
        self.assertIsNone(readers.load(self.sweep_old).trace)
        self.assertIsNone(readers.load(self.identify_old).trace)
        self.assertIsNone(readers.load(self.profile).trace)

    def test_inconsistent_or_missing_parts_read_as_none(self):
        def offsets(values):
            return lambda f: replace_dataset(f["identify"], "trace_offsets",
                                             np.array(values, dtype=np.int64))
        with h5py.File(self.identify_new, "r") as f:
            good = f["identify/trace_offsets"][()]
        entries = int(good[-1])
        self.assertLess(good[2], good[3])  # row 2's entries, to swap for "not monotone"

        def unlisted(f):  # the table leaves the trace out: not a column
            g = f["identify"]
            table = g["columns"][()]
            del g["columns"]
            g["columns"] = table[[text_of(r["name"]) != "trace" for r in table]]

        def retyped(f):  # the table says "double"
            g = f["identify"]
            table = g["columns"][()]
            for r in table:
                if text_of(r["name"]) == "trace":
                    r["type"] = "double"
            del g["columns"]
            g["columns"] = table

        cases = {
            "one offset too few (rows, not rows + 1)": offsets(good[:-1]),
            "one offset too many": offsets(np.append(good, entries)),
            "not monotone": offsets(np.r_[good[:2], good[3], good[2], good[4:]]),
            "beyond the data": offsets(np.r_[good[:-1], entries + 1]),
            "negative first": offsets(np.r_[-1, good[1:]]),
            "no offsets": lambda f: f["identify"].__delitem__("trace_offsets"),
            "no trace": lambda f: f["identify"].__delitem__("trace"),
            "no fields": lambda f: f["identify/trace"].attrs.__delitem__("fields"),
            "fields of the wrong length": lambda f: f["identify/trace"].attrs.__setitem__(
                "fields", np.array(TRACE_FIELDS, dtype=object)),
            "width other than the table's": lambda f: replace_dataset(
                f["identify"], "trace", np.zeros((entries, 3)),
                {"fields": np.array(["solve", "iteration", "cost"], dtype=object)}),
            "not listed in the table": unlisted,
            "listed as double": retyped,
        }
        for k, (what, change) in enumerate(cases.items()):
            with self.subTest(what):
                path = copy_with(self, self.identify_new, "trace_bad_%d.h5" % k, change)
                with h5py.File(path, "r") as f:
                    self.assertIsNone(readers.RowColumns(f["identify"]).ragged("trace", S))
                ident = readers.load(path)  # the rest of the file still reads
                self.assertIsNone(ident.trace)
                self.assertEqual(ident.S, S)
                with self.assertRaises(MissingData):
                    trace_figures.traces_figure(ident)

    def test_offsets_checked_against_the_rows_only_when_given(self):
        with h5py.File(self.identify_new, "r") as f:
            columns = readers.RowColumns(f["identify"])
            self.assertIsNone(columns.ragged("trace", S - 1))
            fields, rows = columns.ragged("trace")
        self.assertEqual(len(rows), S)

    def test_sweep_optimal_row_without_the_attribute(self):
        sweep = readers.load(self.sweep_new)
        sweep.optimal_task = -1
        sweep.optimal.tau = 1.51  # the task at τ = 1.51, by τ
        self.assertEqual(sweep.optimal_row(), 7)
        sweep.optimal.tau = 1.5   # no task there
        self.assertIsNone(sweep.optimal_row())
        with self.assertRaises(MissingData):
            trace_figures.traces_figure(sweep)


class TraceFigureTest(PlotTestCase):
    def test_identification_best_median_worst(self):
        ident = readers.load(self.identify_new)
        fig = Figure()
        self.assertIs(trace_figures.traces_figure(ident, fig=fig), fig)
        ax_cost, ax_grad = fig.axes
        for ax in (ax_cost, ax_grad):
            self.assertEqual(ax.get_yscale(), "log")
        self.assertEqual(ax_grad.get_xlabel(), "iteration")
        labels = legend_texts(ax_cost)
        for (what, row), label in zip(ID_TRACE_PICKS, labels):
            self.assertTrue(label.startswith("%s: start %d, J = " % (what, row)), label)
        self.assertIn("best: start 0, J = 0.001, 3 iterations", labels)
        self.assertIn("the other 2 converged starts", labels)
        self.assertEqual(len(labelled_lines(ax_cost)), 3)
        # The other converged starts (1 and 5) drawn faint; 3 + 2 lines per panel, and
        # row 0's zero gradient as a triangle at the floor with a note.
        self.assertEqual(len([ln for ln in ax_cost.lines if ln.get_marker() != "v"]), 5)
        self.assertTrue(any("≤ 0 drawn at" in t for t in all_texts(ax_grad)))
        self.assertFalse(all_texts(ax_cost))
        floor = [ln for ln in ax_grad.lines if ln.get_marker() == "v"]
        self.assertEqual(len(floor), 1)
        self.assertGreater(float(floor[0].get_ydata()[0]), 0.0)
        self.assertIn("best, median and worst of 5 converged starts (of 10)",
                      fig._suptitle.get_text())
        self.assertIsInstance(trace_figures.identify_traces_figure(ident), Figure)

    def test_identification_with_fewer_converged_starts(self):
        ident = readers.load(self.identify_new)
        ident.stopped[[2, 5, 8]] = True  # only rows 0 and 1 converged
        ax_cost = trace_figures.traces_figure(ident).axes[0]
        labels = legend_texts(ax_cost)
        self.assertEqual([lb.split(":")[0] for lb in labels], ["best", "worst"])
        ident.stopped[[0, 1]] = True      # none
        with self.assertRaises(MissingData):
            trace_figures.traces_figure(ident)

    def test_sweep_solves_of_the_optimal_task(self):
        sweep = readers.load(self.sweep_new)
        fig = Figure()
        self.assertIs(trace_figures.traces_figure(sweep, fig=fig), fig)
        ax_cost, ax_grad = fig.axes
        self.assertEqual(ax_cost.get_yscale(), "log")
        self.assertEqual(ax_grad.get_yscale(), "log")
        labels = legend_texts(ax_cost)
        self.assertTrue(labels[0].startswith("solve 0: 6 iterations"), labels)
        self.assertTrue(labels[1].startswith("solve 1: 4 iterations"), labels)
        self.assertTrue(labels[2].startswith("solve 2 (polish, kept): 2 iterations"), labels)
        self.assertTrue(labels[3].startswith("J = φ_tol²/2 = 5e-07"), labels)
        # One line per solve (x restarting at 0), and the tolerance's horizontal line.
        lines = labelled_lines(ax_cost)
        self.assertEqual(len(lines), 3)
        self.assertEqual([float(ln.get_xdata()[0]) for ln in lines.values()], [0.0] * 3)
        self.assertEqual(len(labelled_lines(ax_grad)), 3)
        tol = [ln for ln in ax_cost.lines if ln.get_linestyle() == ":"]
        self.assertEqual(len(tol), 1)
        self.assertAlmostEqual(float(tol[0].get_ydata()[0]), 0.5e-6)
        title = fig._suptitle.get_text()
        self.assertIn("τ* = 1.51 min", title)
        self.assertIn("task 7", title)

    def test_sweep_polish_known_by_where_it_starts(self):
        # Without "+polish" in best_start (a polish not kept): the last solve starts at
        # the least final cost of the solves before it.
        sweep = readers.load(self.sweep_new)
        sweep.best_start[SWEEP_OPTIMAL_TASK] = "warm:tau=1.49"
        labels = legend_texts(trace_figures.traces_figure(sweep).axes[0])
        self.assertTrue(labels[2].startswith("solve 2 (polish, kept)"), labels)
        entries = sweep.trace.rows[SWEEP_OPTIMAL_TASK]
        entries[np.flatnonzero(entries[:, 0] == 2)[0], 2] *= 1.5  # starts elsewhere
        labels = legend_texts(trace_figures.traces_figure(sweep).axes[0])
        self.assertTrue(labels[2].startswith("solve 2 (kept)"), labels)

    def test_no_trace_is_missing_data(self):
        for path in (self.sweep_old, self.identify_old):
            with self.subTest(os.path.basename(path)):
                with self.assertRaises(MissingData):
                    trace_figures.traces_figure(readers.load(path))
        with self.assertRaises(MissingData):
            trace_figures.traces_figure(readers.load(self.profile))

    def test_trace_axes_of_only_nonpositive_values(self):
        line = trace_figures.TraceLine("zero", np.arange(3.0),
                                       {"cost": np.zeros(3)}, "k")
        ax = trace_figures.trace_axes([line], "cost")
        self.assertIsInstance(ax, Axes)
        self.assertTrue(any("no positive" in t for t in all_texts(ax)))


class CommandLineTest(PlotTestCase):
    def run_main(self, *argv):
        out, err = io.StringIO(), io.StringIO()
        code = 0
        with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
            try:
                code = cli.main(list(argv))
            except SystemExit as e:
                code = e.code
        return code, out.getvalue(), err.getvalue()

    def test_writes_the_figures(self):
        for path, names in ((self.sweep_new, ["controls.png", "costates.png", "phi.png",
                                              "states.png", "traces.png"]),
                            (self.sweep_old, ["controls.png", "costates.png", "phi.png",
                                              "states.png"]),
                            (self.identify_new, ["estimates.png", "fit.png",
                                                 "traces.png", "waterfall.png"]),
                            (self.identify_old, ["estimates.png", "fit.png",
                                                 "waterfall.png"]),
                            (self.policy_1d, ["phi_curves.png", "switching_times.png",
                                              "tau_star.png"]),
                            (self.policy_2d, ["phi_curves.png", "switching_times.png",
                                              "tau_star.png"]),
                            (self.profile, ["profiles.png"])):
            with self.subTest(os.path.basename(path)):
                out_dir = os.path.join(self.tmp, "fig_" + os.path.basename(path))
                code, out, err = self.run_main(path, "-o", out_dir)
                self.assertEqual(code, 0, err)
                stem = os.path.basename(path)[:-3]
                names = [stem + "_" + n for n in names]
                self.assertEqual(sorted(os.listdir(out_dir)), names)
                listed = [os.path.basename(l) for l in out.splitlines() if l.endswith(".png")]
                self.assertEqual(sorted(listed), names)  # and lists them
                for name in names:
                    check_png(self, os.path.join(out_dir, name))

    def test_figures_of_several_files_share_a_folder(self):
        # A sweep and an identification into one folder: both traces figures stay.
        out_dir = os.path.join(self.tmp, "shared")
        for path in (self.sweep_new, self.identify_new):
            code, out, err = self.run_main(path, "-o", out_dir)
            self.assertEqual(code, 0, err)
        written = os.listdir(out_dir)
        for path in (self.sweep_new, self.identify_new):
            self.assertIn(os.path.basename(path)[:-3] + "_traces.png", written)

    def test_format_dpi_and_prefix(self):
        out_dir = os.path.join(self.tmp, "formats")
        code, out, err = self.run_main(self.profile, "-o", out_dir, "--format", "svg", "--prefix", "bud")
        self.assertEqual(code, 0, err)
        with open(os.path.join(out_dir, "bud_profiles.svg"), "rb") as f:
            self.assertIn(b"<svg", f.read(2000))
        code, out, err = self.run_main(self.profile, "-o", out_dir, "--format", "pdf", "--prefix", "bud")
        self.assertEqual(code, 0, err)
        with open(os.path.join(out_dir, "bud_profiles.pdf"), "rb") as f:
            self.assertEqual(f.read(5), b"%PDF-")
        sizes = {}
        for dpi in ("55", "220"):
            code, out, err = self.run_main(self.profile, "-o", out_dir, "--dpi", dpi, "--prefix", "d" + dpi)
            self.assertEqual(code, 0, err)
            sizes[dpi] = mpimg.imread(os.path.join(out_dir, "d%s_profiles.png" % dpi)).shape[:2]
        self.assertLessEqual(abs(sizes["220"][0] - 4 * sizes["55"][0]), 4)
        code, out, err = self.run_main(self.profile, "-o", out_dir, "--dpi", "5")
        self.assertEqual(code, 2)
        self.assertIn("--dpi", err)

    def test_traces_left_out_silently_without_entries(self):
        def off(f):  # a --no-trace run: zero entries, attribute trace "off"
            for name in ("sweep", ):
                g = f[name]
                replace_dataset(g, "trace", np.zeros((0, len(TRACE_FIELDS))))
                replace_dataset(g, "trace_offsets", np.zeros(T + 1, dtype=np.int64))
                g.attrs["trace"] = "off"

        def bad(f):  # offsets beyond the data
            g = f["identify"]
            o = g["trace_offsets"][()]
            o[-1] += 5
            replace_dataset(g, "trace_offsets", o)

        for path, names in (
                (copy_with(self, self.sweep_new, "sweep_no_trace.h5", off),
                 ["controls.png", "costates.png", "phi.png", "states.png"]),
                (copy_with(self, self.identify_new, "identify_bad_trace.h5", bad),
                 ["estimates.png", "fit.png", "waterfall.png"])):
            with self.subTest(os.path.basename(path)):
                if "no_trace" in path:
                    trace = readers.load(path).trace
                    self.assertFalse(trace.on)
                    self.assertEqual(trace.entries, 0)
                out_dir = os.path.join(self.tmp, "fig_" + os.path.basename(path))
                code, out, err = self.run_main(path, "-o", out_dir)
                self.assertEqual(code, 0, err)
                stem = os.path.basename(path)[:-3]
                self.assertEqual(sorted(os.listdir(out_dir)), [stem + "_" + n for n in names])
                self.assertNotIn("_traces", out)

    def test_traces_skipped_with_a_note_without_converged_starts(self):
        def stop_all(f):
            replace_dataset(f["identify"], "stop_reason", np.full(S, 3, dtype=np.int32))
        path = copy_with(self, self.identify_new, "identify_all_stopped.h5", stop_all)
        out_dir = os.path.join(self.tmp, "fig_identify_all_stopped")
        code, out, err = self.run_main(path, "-o", out_dir)
        self.assertEqual(code, 0, err)
        self.assertNotIn("identify_all_stopped_traces.png", os.listdir(out_dir))
        self.assertIn("skipped identify_all_stopped_traces.png (no converged start has a trace)", out)

    def test_parameter_sweep_notes(self):
        out_dir = os.path.join(self.tmp, "fig_policy_1d_notes")
        code, out, err = self.run_main(self.policy_1d, "-o", out_dir)
        self.assertEqual(code, 0, err)
        self.assertIn("attain plot: 1 of 7 grid points failed (no policy)", out)
        path = os.path.join(self.tmp, "policy_no_tasks.h5")
        write_parameter_sweep_1d(path, tasks=False)
        out_dir = os.path.join(self.tmp, "fig_policy_no_tasks")
        code, out, err = self.run_main(path, "-o", out_dir)
        self.assertEqual(code, 0, err)
        self.assertEqual(sorted(os.listdir(out_dir)),
                         ["policy_no_tasks_switching_times.png", "policy_no_tasks_tau_star.png"])
        self.assertIn("no /policy/tasks", out)

    def test_parameter_sweep_without_policy_exits_2(self):
        path = os.path.join(self.tmp, "policy_missing.h5")
        with h5py.File(path, "w") as f:
            f.attrs["kind"] = "parameter_sweep"
        out_dir = os.path.join(self.tmp, "fig_policy_missing")
        code, _, err = self.run_main(path, "-o", out_dir)
        self.assertEqual(code, 2)
        self.assertTrue(err.startswith("attain plot: error:"), err)
        self.assertIn("no /policy group", err)
        self.assertFalse(os.path.isdir(out_dir) and os.listdir(out_dir))

    def test_profile_notes_and_missing_group(self):
        out_dir = os.path.join(self.tmp, "fig_profile_notes")
        code, out, err = self.run_main(self.profile, "-o", out_dir)
        self.assertEqual(code, 0, err)
        self.assertIn("attain plot: 1 of 17 profile points failed", out)
        path = os.path.join(self.tmp, "profile_no_group.h5")
        with h5py.File(path, "w") as f:
            f.attrs["kind"] = "profile"
        out_dir = os.path.join(self.tmp, "fig_profile_no_group")
        code, _, err = self.run_main(path, "-o", out_dir)
        self.assertEqual(code, 2)
        self.assertTrue(err.startswith("attain plot: error:"), err)
        self.assertIn("no /profile group", err)
        self.assertFalse(os.path.isdir(out_dir) and os.listdir(out_dir))

    def test_rejects_a_file_that_is_not_an_attain_result(self):
        path = os.path.join(self.tmp, "bogus.h5")
        with h5py.File(path, "w") as f:
            f.attrs["kind"] = "bogus"
        code, _, err = self.run_main(path, "-o", os.path.join(self.tmp, "fig_bogus"))
        self.assertEqual(code, 2)
        self.assertTrue(err.startswith("attain plot: error:"), err)


if __name__ == "__main__":
    unittest.main()
