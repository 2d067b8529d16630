"""Figures of a parameter sweep file (readers.ParameterSweep): the policy over the grid.

Each figure function draws on the figure or axes it is given, or makes its own:
    tau_star_figure(ps, fig=None) -> Figure         τ* against the first swept axis
    switching_times_figure(ps, fig=None) -> Figure  switching times, one panel per control
    phi_curves_figure(ps, fig=None) -> Figure       φ(τ) of (up to 12) grid points
and the single panels they are made of take ax=None and return the Axes:
    tau_star_axes, switching_times_axes, phi_curves_axes.
The grid is drawn as curves along the first axis, one per combination of the other axes'
values (at most MAX_CURVES, evenly chosen). Where the switching structure (the tuple of
every control's arcs string) changes between neighbouring grid points along the first
axis, τ* and the switching times are marked with a dashed vertical line, and the regions
between are labelled with their structure: structure_changes() and change_positions()
find them (pure functions of the structures along one curve). Points without a policy
(failed) are skipped: a change across one is marked at the midpoint of the two points
with a policy on either side (`attain show` lists only changes between direct neighbours).
A figure whose data the file lacks raises style.MissingData before drawing anything.
"""

import math

import matplotlib
import numpy as np
from matplotlib import cm, colors, ticker
from matplotlib.lines import Line2D

from .style import (C_BOUND, C_FAILED, C_MAIN, C_STAR, C_TARGET, MissingData, fmt,
                    new_figure, own_axes, suptitle)
from .sweep_figures import positive_phi

MAX_CURVES = 10      # curves along the first axis (tab10 colours)
MAX_PHI_CURVES = 12  # grid points in phi_curves.png
CURVE_COLOURS = ["#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b",
                 "#e377c2", "#7f7f7f", "#bcbd22", "#17becf"]
SWITCH_MARKERS = ["o", "s", "^", "D", "v", "P", "X", "<", ">", "h"]
PHI_LINESTYLES = ["-", "--", "-.", ":", (0, (5, 1.5, 1, 1.5, 1, 1.5))]
C_CHANGE = "#555555"  # the structure-change lines when every curve shares them
LABEL_FONTSIZE = 8.0


# ---------------------------------------------------------------------------------------
# Structure changes (pure)
# ---------------------------------------------------------------------------------------

def structure_changes(structures):
    """The index pairs (i, j), i < j, of the neighbouring points with a structure between
    which it changes; structures: one per point along a curve, None without a policy.

    j is the next point after i that has a structure (points without one are skipped).
    """
    out = []
    last = None
    for j, s in enumerate(structures):
        if s is None:
            continue
        if last is not None and structures[last] != s:
            out.append((last, j))
        last = j
    return out


def midpoint(a, b, log=False):
    """The middle of a and b (geometric on a log axis)."""
    if log and a > 0 and b > 0:
        return math.sqrt(a * b)
    return 0.5 * (a + b)


def change_positions(x, structures, log=False):
    """Where the structure changes along a curve: the midpoints (geometric with log)
    between the x values of the pairs structure_changes(structures) finds."""
    return [midpoint(float(x[i]), float(x[j]), log) for i, j in structure_changes(structures)]


def structure_regions(x, structures, log=False):
    """[(x_lo, x_hi, structure)]: runs of equal structure along a curve, bounded by the
    change positions (-inf / inf at the ends)."""
    pairs = structure_changes(structures)
    have = [i for i, s in enumerate(structures) if s is not None]
    if not have:
        return []
    bounds = [-math.inf] + [midpoint(float(x[i]), float(x[j]), log) for i, j in pairs] + \
        [math.inf]
    firsts = [have[0]] + [j for _, j in pairs]
    return [(bounds[k], bounds[k + 1], structures[firsts[k]]) for k in range(len(firsts))]


def changed_controls(ps, a, b):
    """The names of the controls whose arcs differ between structures a and b."""
    return [ps.control_names[c] for c in range(len(a)) if a[c] != b[c]]


# ---------------------------------------------------------------------------------------
# Curves and their annotation
# ---------------------------------------------------------------------------------------

def shown_curves(ps):
    """(curves drawn, number of curves): at most MAX_CURVES, evenly chosen."""
    curves = ps.curves()
    if len(curves) <= MAX_CURVES:
        return curves, len(curves)
    pick = np.unique(np.round(np.linspace(0, len(curves) - 1, MAX_CURVES)).astype(int))
    return [curves[i] for i in pick], len(curves)


def curve_colours(curves):
    return [C_MAIN] if len(curves) == 1 else CURVE_COLOURS[:len(curves)]


def curve_structures(ps, curve):
    return [ps.structure(p) for p in curve.rows]


def axis_is_log(ps):
    return ps.axes[0].log


def x_limits(ps, curves):
    """The first axis's range with a margin (multiplicative on a log axis)."""
    xs = np.concatenate([c.x for c in curves]) if curves else np.array([])
    xs = xs[np.isfinite(xs)]
    if not xs.size:
        return None
    lo, hi = float(xs.min()), float(xs.max())
    if axis_is_log(ps) and lo > 0:
        r = (hi / lo) ** 0.04 if hi > lo else 2.0
        return lo / r, hi * r
    pad = 0.04 * (hi - lo) if hi > lo else (0.5 * abs(lo) or 0.5)
    return lo - pad, hi + pad


def set_x_axis(ps, ax, curves):
    if axis_is_log(ps):
        ax.set_xscale("log")
        # Plain numbers; the grid's own values as ticks when there are few of them.
        values = ps.axes[0].values[np.isfinite(ps.axes[0].values)]
        if 0 < values.size <= 12:
            ax.xaxis.set_major_locator(ticker.FixedLocator(values))
        else:
            ax.xaxis.set_major_locator(ticker.LogLocator(base=10, subs=(1.0, 2.0, 5.0)))
        ax.xaxis.set_major_formatter(ticker.FuncFormatter(lambda v, _: "%g" % v))
        ax.xaxis.set_minor_formatter(ticker.NullFormatter())
    lim = x_limits(ps, curves)
    if lim:
        ax.set_xlim(*lim)
    ax.set_xlabel(ps.axis_label(0))


def headroom(ax, lo, hi, top=0.0, bottom=0.0):
    """y limits lo..hi with `top` and `bottom` shares of the span kept free."""
    if not (math.isfinite(lo) and math.isfinite(hi)):
        return
    span = hi - lo if hi > lo else (abs(hi) or 1.0)
    ax.set_ylim(lo - (0.06 + bottom) * span, hi + (0.06 + top) * span)


def text_width_fraction(ax, label, fontsize=LABEL_FONTSIZE):
    """An estimate of label's width as a share of the axes' width."""
    fig = ax.figure
    width_pt = fig.get_figwidth() * ax.get_position().width * 72.0
    return (len(label) * 0.56 * fontsize + 6.0) / max(width_pt, 1.0)


def data_to_axes_x(ax, x):
    lo, hi = ax.get_xlim()
    if ax.get_xscale() == "log":
        return (math.log(x) - math.log(lo)) / (math.log(hi) - math.log(lo))
    return (x - lo) / (hi - lo)


def merge_equal(regions, texts):
    """(regions, texts) with neighbouring regions of the same text merged into one (a
    control's panel: a change of another control's arcs)."""
    out_r, out_t = [], []
    for r, t in zip(regions, texts):
        if out_t and out_t[-1] == t:
            out_r[-1] = (out_r[-1][0], r[1], out_r[-1][2])
        else:
            out_r.append(r)
            out_t.append(t)
    return out_r, out_t


def label_regions(ax, regions, texts, rows=3):
    """The regions' texts at the top of ax, centred on each region's visible part, in as
    many rows as keep them apart (at most `rows`); returns the number of rows used."""
    xlo, xhi = ax.get_xlim()
    used = []  # per row: occupied [a, b] spans in axes fractions
    for (a, b, _), label in zip(regions, texts):
        a, b = max(a, xlo), min(b, xhi)
        if not a < b:
            continue
        fa, fb = data_to_axes_x(ax, a), data_to_axes_x(ax, b)
        w = text_width_fraction(ax, label)
        centre = 0.5 * (fa + fb)
        left = min(max(centre - 0.5 * w, 0.005), 0.995 - w)
        span = (left, left + w)
        row = next((r for r, spans in enumerate(used)
                    if all(span[1] < s[0] or span[0] > s[1] for s in spans)), len(used))
        if row >= rows:
            continue
        if row == len(used):
            used.append([])
        used[row].append(span)
        ax.text(left, 0.975 - 0.075 * row, label, transform=ax.transAxes, ha="left",
                va="top", fontsize=LABEL_FONTSIZE, zorder=7,
                bbox=dict(boxstyle="round,pad=0.2", fc="white", ec="#bbbbbb", lw=0.6,
                          alpha=0.9))
    return len(used)


def structure_marks(ps, ax, curves, colours, control=None):
    """Mark the structure changes of the curves on ax: dashed vertical lines (labelled at
    the bottom with the controls that change) and the regions' structures.

    When every curve has the same changes and regions, the lines are grey and the
    regions are labelled at the top of ax; else each curve's lines are in its colour and
    its regions' structures are appended to its label. control: label the regions with
    that control's arcs only (else every control's). Returns (curve labels, legend
    handles, rows of labels at the top).
    """
    log = axis_is_log(ps)
    controls = None if control is None else [control]
    per_curve = []
    for curve in curves:
        st = curve_structures(ps, curve)
        pairs = structure_changes(st)
        per_curve.append((st, pairs, change_positions(curve.x, st, log),
                          structure_regions(curve.x, st, log)))
    patterns = {(tuple(pos), tuple(r[2] for r in reg))
                for _, _, pos, reg in per_curve if reg}
    labels = [c.label for c in curves]
    handles = []
    top_rows = 0
    shared = len(patterns) <= 1
    any_change = any(pairs for _, pairs, _, _ in per_curve)
    for k, (curve, (st, pairs, positions, regions)) in enumerate(zip(curves, per_curve)):
        if shared and k > 0:
            continue
        colour = C_CHANGE if shared else colours[k]
        for (i, j), pos in zip(pairs, positions):
            ax.axvline(pos, color=colour, ls="--", lw=1.2, zorder=1)
            names = changed_controls(ps, st[i], st[j])
            ax.annotate("%s change%s" % (", ".join(names), "s" if len(names) == 1 else ""),
                        xy=(pos, 0.0), xycoords=("data", "axes fraction"),
                        xytext=(-2, 4), textcoords="offset points", rotation=90,
                        ha="right", va="bottom", fontsize=7.5, color=colour, zorder=7)
        texts = [ps.structure_text(r[2], controls) for r in regions]
        if len(texts) == 1 and shared:
            texts[0] += " at every grid point with a policy"
        if shared:
            if regions:
                top_rows = label_regions(ax, *merge_equal(regions, texts))
        elif regions:
            seq = " │ ".join(texts)
            labels[k] = "%s: %s" % (labels[k], seq) if labels[k] else seq
    if any_change:
        handles.append(Line2D([], [], color=C_CHANGE if shared else C_BOUND, ls="--",
                              lw=1.2, label="switching structure changes"))
    return labels, handles, top_rows


def grid_note(ps, shown, total):
    r, nr, fl = ps.counts()
    parts = ["%d grid point%s" % (ps.P, "" if ps.P == 1 else "s"), "%d reached" % r]
    if nr:
        parts.append("%d not reached" % nr)
    if fl:
        parts.append("%d failed" % fl)
    note = ", ".join(parts)
    if shown < total:
        note += "; %d of %d curves shown (evenly chosen)" % (shown, total)
    return note


def over_what(ps, curves):
    what = "over " + ps.axes[0].name
    if len(curves) > 1 or ps.d > 1:
        what += " (one curve per %s)" % " and ".join(a.name for a in ps.axes[1:])
    return what


# ---------------------------------------------------------------------------------------
# tau_star.png
# ---------------------------------------------------------------------------------------

def tau_star_axes(ps, ax=None):
    """τ* against the first axis, one curve per combination of the other axes; τ0
    (hollow) where the target is not reached, failed points as crosses at the bottom;
    structure changes marked -> Axes."""
    if ps.P == 0:
        raise MissingData("no grid points")
    ax, _ = own_axes(ax, 10.0, 5.8)
    curves, total = shown_curves(ps)
    colours = curve_colours(curves)
    set_x_axis(ps, ax, curves)
    labels, change_handles, top_rows = structure_marks(ps, ax, curves, colours)
    handles = []
    ys = []
    n_not, n_failed = 0, 0
    for curve, colour, label in zip(curves, colours, labels):
        rows, x = curve.rows, curve.x
        # The answer: the polished τ* where certified (files from before: the grid's).
        answer = ps.answer_tau_star if ps.answer_tau_star is not None else ps.tau_star
        ts = np.where(ps.reached, answer, np.nan)[rows]
        polished = ps.polished is not None and bool(np.all(ps.polished[rows] | ~ps.reached[rows]))
        h, = ax.plot(x, ts, "-o", color=colour, ms=4.2, lw=1.4, zorder=3,
                     label=label or ("τ* (polished and certified)" if polished else "τ* (target reached)"))
        handles.append(h)
        ys.append(ts)
        nr = ps.not_reached[rows]
        if nr.any():
            t0 = ps.tau0[rows][nr]
            ax.plot(x[nr], t0, ls="", marker="o", ms=7, mfc="none", mec=colour, mew=1.4,
                    zorder=4)
            ys.append(t0)
            n_not += int(nr.sum())
        fl = ps.failed[rows]
        if fl.any():
            ax.plot(x[fl], np.zeros(int(fl.sum())), ls="", marker="x", color=colour, ms=8,
                    mew=1.8, clip_on=False, zorder=6, transform=ax.get_xaxis_transform())
            n_failed += int(fl.sum())
    if n_not:
        handles.append(Line2D([], [], ls="", marker="o", ms=7, mfc="none", mec=C_STAR,
                              mew=1.4, label="not reached (τ0) (%d)" % n_not))
    if n_failed:
        handles.append(Line2D([], [], ls="", marker="x", color=C_FAILED, ms=8, mew=1.8,
                              label="failed, no policy (%d; at the bottom)" % n_failed))
    handles += change_handles
    y = np.concatenate(ys) if ys else np.array([])
    y = y[np.isfinite(y)]
    if y.size:
        headroom(ax, float(y.min()), float(y.max()), top=0.02 + 0.1 * top_rows,
                 bottom=0.05 if n_failed else 0.0)
    ax.set_ylabel("minimum time τ* [%s]" % ps.time_unit)
    ax.set_title(grid_note(ps, len(curves), total), loc="left")
    if handles:
        ax.legend(handles=handles, loc="upper left", bbox_to_anchor=(1.01, 1.0),
                  borderaxespad=0.0)
    return ax


def tau_star_figure(ps, fig=None):
    """τ* over the grid -> Figure."""
    if ps.P == 0:
        raise MissingData("no grid points")
    curves, _ = shown_curves(ps)
    wide = len(curves) > 1 or ps.not_reached.any() or ps.failed.any()
    if fig is None:
        fig = new_figure(12.5 if wide else 11.5, 6.0)
    tau_star_axes(ps, fig.add_subplot(1, 1, 1))
    suptitle(fig, ps, "minimum time τ* %s" % over_what(ps, curves))
    return fig


# ---------------------------------------------------------------------------------------
# switching_times.png
# ---------------------------------------------------------------------------------------

def runs_of_equal_structure(structures):
    """Index runs [i0..i1] of consecutive points with the same structure (None: none)."""
    runs, start = [], None
    for i, s in enumerate(structures):
        if s is None:
            if start is not None:
                runs.append((start, i - 1))
            start = None
        elif start is None or structures[start] != s:
            if start is not None:
                runs.append((start, i - 1))
            start = i
    if start is not None:
        runs.append((start, len(structures) - 1))
    return runs


def switching_ready(ps):
    if ps.P == 0 or ps.m == 0:
        raise MissingData("no grid points or no controls")
    if not any(ps.has_policy(p) for p in range(ps.P)):
        raise MissingData("no grid point has a policy")


def switching_times_axes(ps, c, ax=None):
    """Control c's switching times against the first axis (each switch index its own
    line, broken where the structure changes), the policy's τ dotted, the structure
    changes and control c's arcs per region -> Axes."""
    switching_ready(ps)
    ax, own = own_axes(ax, 11.0, 3.8)
    curves, total = shown_curves(ps)
    colours = curve_colours(curves)
    set_x_axis(ps, ax, curves)
    labels, change_handles, top_rows = structure_marks(ps, ax, curves, colours, control=c)
    sw = ps.switches[c]
    S = sw.shape[1]
    single = len(curves) == 1
    handles, ys = [], []
    index_handles = {}
    n_not = n_failed = 0
    for curve, colour, label in zip(curves, colours, labels):
        rows, x = curve.rows, curve.x
        st = curve_structures(ps, curve)
        runs = runs_of_equal_structure(st)
        for k in range(S):
            y = sw[rows, k]
            if not np.isfinite(y).any():
                continue
            col = CURVE_COLOURS[k % len(CURVE_COLOURS)] if single else colour
            marker = "o" if single else SWITCH_MARKERS[k % len(SWITCH_MARKERS)]
            for i0, i1 in runs:
                ax.plot(x[i0:i1 + 1], y[i0:i1 + 1], "-", marker=marker, color=col, ms=4.0,
                        lw=1.3, zorder=3)
            nr = ps.not_reached[rows] & np.isfinite(y)
            if nr.any():  # the policy at τ0: not a minimum-time control
                ax.plot(x[nr], y[nr], ls="", marker=marker, ms=7.5, mfc="white", mec=col,
                        mew=1.4, zorder=4)
                n_not += int(nr.sum())
            ys.append(y)
            if k not in index_handles:
                index_handles[k] = Line2D([], [], color=col if single else C_FAILED,
                                          marker=marker, ms=4.5, lw=1.3 if single else 0,
                                          label="switch %d" % (k + 1))
        tau = ps.policy_tau[rows]
        ax.plot(x, tau, ls=":", color=C_BOUND if single else colour, lw=1.3, zorder=2)
        ys.append(tau)
        fl = ps.failed[rows]
        if fl.any():
            ax.plot(x[fl], np.zeros(int(fl.sum())), ls="", marker="x", color=colour, ms=8,
                    mew=1.8, clip_on=False, zorder=6, transform=ax.get_xaxis_transform())
            n_failed += int(fl.sum())
        if not single:
            handles.append(Line2D([], [], color=colour, lw=2.5, label=label))
    handles += [index_handles[k] for k in sorted(index_handles)]
    handles.append(Line2D([], [], ls=":", color=C_BOUND, lw=1.3,
                          label="τ of the policy (τ*, or τ0)"))
    if n_not:
        handles.append(Line2D([], [], ls="", marker="o", ms=7.5, mfc="white", mec=C_STAR,
                              mew=1.4, label="not reached (policy at τ0)"))
    if n_failed:
        handles.append(Line2D([], [], ls="", marker="x", color=C_FAILED, ms=8, mew=1.8,
                              label="failed, no policy (%d)" % n_failed))
    handles += change_handles
    if not index_handles:
        arcs = sorted({ps.arcs[c][p] for p in range(ps.P) if ps.has_policy(p)})
        ax.text(0.5, 0.45, "no switch of %s at any grid point (arcs: %s)"
                % (ps.control_names[c], ", ".join(a or "—" for a in arcs)),
                transform=ax.transAxes, ha="center", va="center", fontsize=9.5,
                color=C_FAILED)
    y = np.concatenate(ys) if ys else np.array([])
    y = y[np.isfinite(y)]
    if y.size:
        headroom(ax, 0.0, float(y.max()), top=0.04 + 0.14 * top_rows,
                 bottom=0.04 if n_failed else 0.0)
    name = ps.control_names[c]
    ax.set_ylabel("switching times [%s]" % ps.time_unit)
    ax.set_title("%s: switching times (arcs: + upper bound, - lower bound, 0 interior)"
                 % name + ("; %d of %d curves" % (len(curves), total)
                           if len(curves) < total else ""), loc="left")
    ax.legend(handles=handles, loc="upper left", bbox_to_anchor=(1.01, 1.0),
              borderaxespad=0.0)
    if not own:
        ax.set_xlabel("")
    return ax


def switching_times_figure(ps, fig=None):
    """The switching times of every control over the grid -> Figure (one panel each)."""
    switching_ready(ps)
    m = ps.m
    curves, _ = shown_curves(ps)
    if fig is None:
        fig = new_figure(12.5 if len(curves) > 1 else 11.5, 1.4 + 3.0 * m)
    axes = fig.subplots(m, 1, sharex=True, squeeze=False)[:, 0]
    for c, ax in enumerate(axes):
        switching_times_axes(ps, c, ax)
    axes[-1].set_xlabel(ps.axis_label(0))
    suptitle(fig, ps, "switching times %s" % over_what(ps, curves))
    return fig


# ---------------------------------------------------------------------------------------
# phi_curves.png
# ---------------------------------------------------------------------------------------

def phi_points(ps):
    """(grid points drawn, grid points with a φ curve): at most MAX_PHI_CURVES, evenly
    chosen in grid order."""
    if ps.tasks is None:
        return [], []
    have = [p for p in range(ps.P) if ps.tasks.of_point(int(ps.point[p]))[0].size]
    if len(have) <= MAX_PHI_CURVES:
        return have, have
    pick = np.unique(np.round(np.linspace(0, len(have) - 1, MAX_PHI_CURVES)).astype(int))
    return [have[i] for i in pick], have


def phi_curves_axes(ps, ax=None):
    """φ(τ) of the grid points (at most MAX_PHI_CURVES) from /policy/tasks, coloured by
    the first axis's value (colour bar), line style by the second axis's; τ* on the
    tolerance line; log y axis -> Axes."""
    points, have = phi_points(ps)
    if not points:
        raise MissingData("no terminal problems with a φ in /policy/tasks")
    ax, _ = own_axes(ax, 10.0, 5.8)
    fig = ax.figure
    first = ps.axes[0]
    xv = first.values[np.isfinite(first.values)]
    lo, hi = (float(xv.min()), float(xv.max())) if xv.size else (0.0, 1.0)
    if hi <= lo:
        lo, hi = lo - 0.5, hi + 0.5
    norm = colors.LogNorm(lo, hi) if first.log and lo > 0 else colors.Normalize(lo, hi)
    cmap = matplotlib.colormaps["viridis"]
    second = sorted({int(ps.coords[p, 1]) for p in points}) if ps.d > 1 else []
    styled = 1 < len(second) <= len(PHI_LINESTYLES)
    handles = []
    ys = []
    n_reached = n_not = 0
    faint = False
    for p in points:
        tau, phi = ps.tasks.of_point(int(ps.point[p]))
        phi = positive_phi(phi)
        colour = cmap(norm(ps.values[p, 0]))
        ls = PHI_LINESTYLES[second.index(int(ps.coords[p, 1]))] if styled else "-"
        marker = "" if styled else "."
        if ps.reached[p] and math.isfinite(ps.tau_star[p]):
            # Beyond τ* φ is below the tolerance, the optimiser's noise: drawn faint.
            before, after = tau <= ps.tau_star[p], tau >= ps.tau_star[p]
            ax.plot(tau[before], phi[before], ls=ls, color=colour, lw=1.3, marker=marker,
                    ms=3.0, zorder=3)
            ax.plot(tau[after], phi[after], ls=ls, color=colour, lw=0.9, alpha=0.3,
                    zorder=2)
            faint = faint or bool(after.any())
        else:
            ax.plot(tau, phi, ls=ls, color=colour, lw=1.3, marker=marker, ms=3.0, zorder=3)
        ys.append(phi)
        if ps.reached[p] and math.isfinite(ps.tol) and ps.tol > 0:
            ax.plot([ps.tau_star[p]], [ps.tol], "o", ms=6, mfc=colour, mec="k", mew=0.9,
                    zorder=5)
            n_reached += 1
        elif ps.not_reached[p] and math.isfinite(ps.phi_min[p]) and ps.phi_min[p] > 0:
            ax.plot([ps.tau0[p]], [ps.phi_min[p]], "o", ms=7, mfc="none", mec=colour,
                    mew=1.5, zorder=5)
            n_not += 1
    if math.isfinite(ps.tol) and ps.tol > 0:
        handles.append(ax.axhline(ps.tol, ls="--", color=C_TARGET, lw=1.2, zorder=2,
                                  label="tolerance φ = %s" % fmt(ps.tol, 3)))
    if n_reached:
        handles.append(Line2D([], [], ls="", marker="o", ms=6, mfc="#bbbbbb", mec="k",
                              mew=0.9, label="τ* (on the tolerance line)"))
    if n_not:
        handles.append(Line2D([], [], ls="", marker="o", ms=7, mfc="none", mec=C_STAR,
                              mew=1.5, label="not reached: m0 at τ0"))
    if faint:
        handles.append(Line2D([], [], color=C_FAILED, lw=0.9, alpha=0.3,
                              label="after τ* (below the tolerance)"))
    if styled:
        for i, s in zip(second, PHI_LINESTYLES):
            handles.append(Line2D([], [], ls=s, color=C_FAILED, lw=1.3,
                                  label=ps.value_text(1, ps.axes[1].values[i])))
    y = np.concatenate(ys)
    y = y[np.isfinite(y) & (y > 0)]
    ax.set_yscale("log")
    if y.size:
        ymin, ymax = float(y.min()), float(y.max())
        if math.isfinite(ps.tol) and ps.tol > 0:
            ymin, ymax = min(ymin, ps.tol), max(ymax, ps.tol)
        ax.set_ylim(ymin / 3.0, ymax * 3.0)
    ax.yaxis.set_major_locator(ticker.LogLocator(base=10, numticks=12))
    ax.yaxis.set_minor_locator(ticker.LogLocator(base=10, subs=np.arange(2, 10) * 0.1,
                                                 numticks=12))
    ax.yaxis.set_minor_formatter(ticker.NullFormatter())
    ax.set_xlabel("final time τ [%s]" % ps.time_unit)
    ax.set_ylabel("φ(τ) = distance to target")
    sm = cm.ScalarMappable(norm=norm, cmap=cmap)
    cb = fig.colorbar(sm, ax=ax, pad=0.01, aspect=30)
    cb.set_label(ps.axis_label(0))
    title = ("all %d grid points" % len(points) if len(points) == len(have) else
             "%d of %d grid points (evenly chosen)" % (len(points), len(have)))
    if ps.d > 1 and not styled:
        title += "; colour: %s only" % first.name
    failed_tasks = int(np.isin(ps.tasks.point, ps.point[points]).sum() -
                       sum(ps.tasks.of_point(int(ps.point[p]))[0].size for p in points))
    if failed_tasks:
        title += "; %d failed terminal problem%s not drawn" % (
            failed_tasks, "" if failed_tasks == 1 else "s")
    ax.set_title(title, loc="left")
    if handles:
        ax.legend(handles=handles, loc="best")
    return ax


def phi_curves_figure(ps, fig=None):
    """φ(τ) per grid point -> Figure."""
    phi_points_drawn, _ = phi_points(ps)
    if not phi_points_drawn:
        raise MissingData("no terminal problems with a φ in /policy/tasks")
    if fig is None:
        fig = new_figure(10.5, 6.0)
    phi_curves_axes(ps, fig.add_subplot(1, 1, 1))
    suptitle(fig, ps, "φ(τ) per grid point, coloured by %s" % ps.axes[0].name)
    return fig
