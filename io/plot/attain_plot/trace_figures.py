"""Figures of the per-iteration traces (readers.Trace): traces.png.

    traces_figure(result, fig=None) -> Figure
        an identification (readers.Identify): identify_traces_figure; a sweep
        (readers.Sweep): sweep_traces_figure
    identify_traces_figure(identify, fig=None) -> Figure
        the best, the median and the worst converged start (by final cost; fewer when
        fewer converged), the other converged starts faint behind them
    sweep_traces_figure(sweep, fig=None) -> Figure
        every solve of the task at τ* (or τ0, when the target is not reached): its
        starting controls in order, then the polish
and the panel they are made of:
    trace_axes(lines, name, ax=None) -> Axes
        field `name` of the trace (cost or projected_gradient) against the iteration
        on a log y axis, one line per TraceLine
The upper panel is the cost J, the lower one the projected-gradient inf-norm, both
against the iteration on a log y axis. Values <= 0 (a cost or a gradient of exactly
zero) cannot be drawn there: they are drawn at a floor a decade below the panel's
smallest positive value, as triangles, and the panel says so. A figure whose data the
result lacks (no trace, no entries, no converged start with entries) raises
style.MissingData before drawing anything.
"""

import math
from dataclasses import dataclass
from typing import Optional

import numpy as np
from matplotlib import ticker
from matplotlib.lines import Line2D

from .readers import Identify, Sweep
from .style import (C_BEST, C_OPTIMA, C_TARGET, MissingData, fmt, new_figure,
                    own_axes, suptitle)

FLOOR_FACTOR = 10.0  # values <= 0 are drawn this factor below the smallest positive one
MARKERS_UP_TO = 60   # lines of at most this many entries get a marker at every iterate
MAX_OTHERS = 400     # at most this many other converged starts drawn faint behind
C_MEDIAN = C_OPTIMA[0]
C_WORST = C_OPTIMA[1]
C_FAINT = "#c8c8c8"
SOLVE_COLOURS = list(C_OPTIMA)

LABELS = {"cost": "cost J",
          "projected_gradient": "projected gradient ‖·‖∞"}


@dataclass
class TraceLine:
    """One line of a trace panel: x (the iteration) and the row's values by field."""
    label: Optional[str]
    x: np.ndarray
    values: dict          # field name -> array like x
    colour: str
    lw: float = 1.5
    zorder: float = 3.0
    faint: bool = False
    ls: str = "-"


def row_line(trace, row, label, colour, solve=None, **kw):
    """The TraceLine of a row's entries (only those of `solve` when given), or None.

    x is the iteration; with several solves (solve None), each continues from the x
    where the previous one ended, so that a restart shows as a vertical jump.
    """
    it = trace.field(row, "iteration")
    if it is None or not it.size:
        return None
    keep = np.ones(it.size, dtype=bool)
    solves = trace.field(row, "solve")
    if solve is not None:
        keep = solves == solve
        if not keep.any():
            return None
    x = np.array(it[keep], dtype=float)
    if solve is None and solves is not None:
        offset = 0.0
        for k in trace.solves(row):  # (a solve's entries are consecutive)
            sel = solves == k
            x[sel] += offset
            offset = float(x[sel][-1])
    values = {name: trace.field(row, name)[keep] for name in ("cost", "projected_gradient")
              if trace.has(name)}
    return TraceLine(label, x, values, colour, **kw)


def iterations(trace, row):
    """Iterations of a row over all its solves (entries less one start per solve)."""
    it = trace.field(row, "iteration")
    return int(it.size - len(trace.solves(row))) if it is not None else 0


def log_ticks(ax, lo, hi):
    """Decade ticks on a log y axis, thinned to at most ~8 labels."""
    decades = math.log10(hi / lo) if lo > 0 and hi > lo else 1.0
    if decades > 1.5:
        ax.yaxis.set_major_locator(ticker.LogLocator(base=10, numticks=9))
        ax.yaxis.set_minor_formatter(ticker.NullFormatter())
        if decades > 9:  # minor ticks at every decade only
            ax.yaxis.set_minor_locator(ticker.LogLocator(base=10, subs=(1.0,),
                                                         numticks=60))
    else:
        ax.yaxis.set_minor_formatter(ticker.LogFormatterSciNotation(
            labelOnlyBase=False, minor_thresholds=(2, 1.0)))


def trace_axes(lines, name, ax=None):
    """Field `name` of every line against x on a log y axis -> Axes.

    Values <= 0 are drawn at a floor (the panel's smallest positive value divided by
    FLOOR_FACTOR) as triangles, with a note in the panel; NaN is not drawn.
    """
    ax, _ = own_axes(ax, 10.0, 4.0)
    ys = [ln.values.get(name) for ln in lines]
    pos = np.concatenate([y[np.isfinite(y) & (y > 0)] for y in ys if y is not None] or
                         [np.array([])])
    if not pos.size:
        ax.text(0.5, 0.5, "no positive %s to draw on a log axis" % LABELS.get(name, name),
                transform=ax.transAxes, ha="center", va="center")
        ax.set_ylabel(LABELS.get(name, name))
        return ax
    floor = float(pos.min()) / FLOOR_FACTOR
    clipped = 0
    for ln, y in zip(lines, ys):
        if y is None:
            continue
        y = np.array(y, dtype=float)
        low = np.isfinite(y) & (y <= 0)
        y[low] = floor
        clipped += int(low.sum())
        marker = "o" if y.size <= MARKERS_UP_TO and not ln.faint else ""
        ax.plot(ln.x, y, ls=ln.ls, marker=marker, ms=3.2, color=ln.colour, lw=ln.lw,
                zorder=ln.zorder, label=ln.label if ln.label else "_nolegend_")
        if low.any():
            ax.plot(ln.x[low], y[low], ls="", marker="v", ms=6, color=ln.colour,
                    mec="k", mew=0.5, zorder=ln.zorder + 0.5, label="_nolegend_")
    ax.set_yscale("log")
    hi = float(pos.max())
    lo = floor if clipped else float(pos.min())
    log_ticks(ax, lo, hi)
    ax.set_ylabel(LABELS.get(name, name))
    if clipped:
        ax.text(0.99, 0.02, "%d value%s ≤ 0 drawn at %s (▼)" % (
            clipped, "" if clipped == 1 else "s", fmt(floor, 3)), transform=ax.transAxes,
                ha="right", va="bottom", fontsize=8.5,
                bbox=dict(boxstyle="round,pad=0.25", fc="white", ec="#bbbbbb", alpha=0.9))
    return ax


def two_panels(fig, lines, legend_title=None, extra_handles=()):
    """The cost and projected-gradient panels of `lines` on fig; the legend beside the
    upper one. Returns (cost axes, gradient axes)."""
    ax_cost, ax_grad = fig.subplots(2, 1, sharex=True)
    trace_axes(lines, "cost", ax_cost)
    trace_axes(lines, "projected_gradient", ax_grad)
    ax_grad.set_xlabel("iteration")
    ax_cost.xaxis.set_tick_params(labelbottom=False)
    ax_grad.xaxis.set_major_locator(ticker.MaxNLocator(nbins=12, integer=True,
                                                       min_n_ticks=2))
    xs = np.concatenate([ln.x for ln in lines])
    if xs.size:
        span = float(xs.max() - xs.min()) or 1.0
        ax_grad.set_xlim(float(xs.min()) - 0.02 * span, float(xs.max()) + 0.02 * span)
    handles = [Line2D([], [], color=ln.colour, lw=ln.lw, ls=ln.ls,
                      marker="o" if ln.x.size <= MARKERS_UP_TO and not ln.faint else "",
                      ms=3.2, label=ln.label) for ln in lines if ln.label]
    handles += list(extra_handles)
    if handles:
        ax_cost.legend(handles=handles, loc="upper left", bbox_to_anchor=(1.01, 1.0),
                       borderaxespad=0.0, title=legend_title)
    return ax_cost, ax_grad


# identification -------------------------------------------------------------------------

def picked_starts(identify):
    """[(what, row)] of the best, the median and the worst converged start with a trace
    (by final cost; ties by row), without repeats: fewer than three when fewer
    converged."""
    tr = identify.trace
    if tr is None:
        return []
    ok = identify.converged & np.array([tr.rows[r].shape[0] > 0 if r < len(tr.rows)
                                        else False for r in range(identify.S)])
    rows = np.flatnonzero(ok)
    if not rows.size:
        return []
    rows = rows[np.argsort(identify.cost[rows], kind="stable")]
    out = []
    for what, k in (("best", 0), ("median", (rows.size - 1) // 2), ("worst", rows.size - 1)):
        if all(int(rows[k]) != r for _, r in out):
            out.append((what, int(rows[k])))
    return out


def identify_traces_figure(identify, fig=None):
    """Cost and projected gradient against the iteration of the best, the median and
    the worst converged start (by final cost) -> Figure.

    The other converged starts are drawn faint behind them (at most MAX_OTHERS).
    """
    s = identify
    picks = picked_starts(s)
    if not picks:
        raise MissingData("no converged start has a trace")
    tr = s.trace
    fig = fig if fig is not None else new_figure(11.0, 7.6)
    colours = {"best": C_BEST, "median": C_MEDIAN, "worst": C_WORST}
    picked = [r for _, r in picks]
    converged = [r for r in np.flatnonzero(s.converged)
                 if tr.rows[r].shape[0] > 0 and r not in picked]
    others = []
    for r in converged[:MAX_OTHERS]:
        ln = row_line(tr, r, None, C_FAINT, lw=0.7, zorder=1.0, faint=True)
        if ln is not None:
            others.append(ln)
    lines = []
    for what, r in reversed(picks):  # the best drawn last, on top
        k = iterations(tr, r)
        label = "%s: start %d, J = %s, %d iteration%s" % (
            what, int(s.start_id[r]), fmt(float(s.cost[r]), 4), k, "" if k == 1 else "s")
        lines.append(row_line(tr, r, label, colours[what], lw=1.8,
                              zorder=3.0 + (what == "best")))
    lines = [ln for ln in lines if ln is not None][::-1]  # legend: best first
    extra = []
    if others:
        k = len(converged)
        extra.append(Line2D([], [], color=C_FAINT, lw=1.2,
                            label="the other %d converged start%s%s" % (
                                k, "" if k == 1 else "s",
                                " (%d drawn)" % len(others) if len(others) < k else "")))
    n_conv = int(s.converged.sum())
    two_panels(fig, others + lines, legend_title="by final cost J", extra_handles=extra)
    what = ("best, median and worst" if len(picks) == 3 else
            " and ".join(w for w, _ in picks))
    suptitle(fig, s, "traces: the %s of %d converged start%s (of %d)" % (
        what, n_conv, "" if n_conv == 1 else "s", s.S))
    return fig


# sweep ----------------------------------------------------------------------------------

def polish_solve(sweep, row, solves, firsts, finals):
    """The solve number of the task's polish, or None.

    The polish is the last solve, after the starting controls, and only there when the
    best of them nearly reached the target. The file names it only when it was kept
    (best_start ends "+polish"); else it is recognised by where it starts: at the
    least final cost of the solves before it (it continues from that control).
    """
    if len(solves) < 2:
        return None
    last = solves[-1]
    if sweep.best_start and sweep.best_start[row].endswith("+polish"):
        return last
    before = min(finals[k] for k in solves[:-1])
    if math.isfinite(before) and math.isfinite(firsts[last]) and \
            math.isclose(firsts[last], before, rel_tol=1e-9, abs_tol=0.0):
        return last
    return None


def sweep_traces_figure(sweep, fig=None):
    """Cost and projected gradient against the iteration of every solve of the task at
    τ* (or τ0) -> Figure; the cost panel marks J = φ_tol²/2 (the target reached)."""
    s = sweep
    tr = s.trace
    row = s.optimal_row() if tr is not None else None
    if row is None or row >= len(tr.rows) or not tr.rows[row].shape[0]:
        raise MissingData("the task at tau* has no trace")
    solves = tr.solves(row)
    finals, firsts = {}, {}
    for k in solves:
        c = tr.field(row, "cost")[tr.field(row, "solve") == k]
        firsts[k] = float(c[0]) if c.size else math.nan
        c = c[np.isfinite(c)]
        finals[k] = float(c.min()) if c.size else math.inf
    kept = min(finals, key=lambda k: finals[k]) if finals else None
    polish = polish_solve(s, row, solves, firsts, finals)
    lines = []
    for j, k in enumerate(solves):
        notes = []
        if k == polish:
            notes.append("polish")
        if k == kept and math.isfinite(finals[k]):
            notes.append("kept")
        sel = tr.field(row, "solve") == k
        n_it = int(sel.sum()) - 1
        label = "solve %d%s: %d iteration%s, J = %s" % (
            k, " (%s)" % ", ".join(notes) if notes else "", n_it, "" if n_it == 1 else "s",
            fmt(finals[k], 4))
        ln = row_line(tr, row, label, SOLVE_COLOURS[j % len(SOLVE_COLOURS)], solve=k,
                      lw=1.6, zorder=3.0 + 0.01 * j, ls="--" if "polish" in notes else "-")
        if ln is not None:
            lines.append(ln)
    if not lines:
        raise MissingData("the task at tau* has no trace")
    fig = fig if fig is not None else new_figure(11.0, 7.6)
    j_tol = 0.5 * s.tol ** 2 if math.isfinite(s.tol) and s.tol > 0 else math.nan
    extra = []
    if math.isfinite(j_tol):
        extra.append(Line2D([], [], color=C_TARGET, ls=":", lw=1.3,
                            label="J = φ_tol²/2 = %s (reached at or below)" % fmt(j_tol, 3)))
    ax_cost, _ = two_panels(fig, lines, legend_title="solves of the task",
                            extra_handles=extra)
    if math.isfinite(j_tol):
        lo, hi = ax_cost.get_ylim()
        ax_cost.axhline(j_tol, color=C_TARGET, ls=":", lw=1.3, zorder=2)
        ax_cost.set_ylim(min(lo, j_tol / 3.0), max(hi, j_tol * 3.0))
    tau = float(s.tau[row])
    if s.reached:
        at = "τ* = %s %s" % (fmt(tau), s.time_unit)
    else:
        at = "τ0 = %s %s (the target is not reached)" % (fmt(tau), s.time_unit)
    task = int(s.task_id[row]) if s.task_id is not None else row
    n = s.intervals[row]
    suptitle(fig, s, "traces of the task at %s (task %d%s, round %d)" % (
        at, task, ", N = %d" % int(n) if math.isfinite(n) else "", int(s.round[row])))
    return fig


def traces_figure(result, fig=None):
    """traces.png of an identification or a sweep -> Figure (MissingData otherwise)."""
    if isinstance(result, Identify):
        return identify_traces_figure(result, fig)
    if isinstance(result, Sweep):
        return sweep_traces_figure(result, fig)
    raise MissingData("no trace figure for this kind of file")
