"""Figures of an identification file (readers.Identify): waterfall, estimates, fit.

Each figure function draws on the axes or figure it is given, or makes its own:
    waterfall(identify, ax=None) -> Axes           final cost of every start, sorted
    estimates_figure(identify, fig=None) -> Figure pairs plot of the best optimum's starts
    fit_figure(identify, fig=None) -> Figure       trajectory at the best estimate vs data
and fit_axes(identify, i, ax=None) -> Axes draws one state's panel of the fit.
A figure whose data the result lacks raises style.MissingData before drawing anything.
"""

import dataclasses
import math
import textwrap

import numpy as np
from matplotlib import ticker
from matplotlib.lines import Line2D

from .style import (C_BEST, C_FAILED, C_MAIN, C_OPTIMA, C_OTHER, MissingData, fmt,
                    grid_shape, label_bottom_row, new_figure, own_axes, panel_grid_size,
                    pretty_unit, suptitle, unit_label)

COST_FLOOR = 1e-300    # non-positive costs are drawn here on the log axis
FIT_MARKERS = 60       # at most this many data markers per panel of fit.png


def optimum_colour(k):
    if k == 0:
        return C_BEST
    return C_OPTIMA[k - 1] if k - 1 < len(C_OPTIMA) else C_OTHER


# waterfall.png -------------------------------------------------------------------------

def waterfall(identify, ax=None):
    """The final cost of every start, sorted (log axis), coloured by optimum -> Axes.

    Hollow markers: stopped starts (a limit was hit); failed starts as crosses at the
    top. With ax=None it makes its own figure, titled.
    """
    s = identify
    ax, own = own_axes(ax, 11.0, 5.8)
    ok = ~s.failed
    order = np.flatnonzero(ok)[np.argsort(s.cost[ok], kind="stable")]
    rank = np.arange(1, order.size + 1)
    cost = s.cost[order].copy()
    pos = cost[cost > 0]
    floor = float(pos.min()) / 10.0 if pos.size else 1.0
    clipped = cost <= 0
    cost[clipped] = max(floor, COST_FLOOR)

    handles = []
    if order.size > 1:
        ax.plot(rank, cost, "-", color="#bbbbbb", lw=0.8, zorder=2)
    opts = s.optimum[order]
    lumped = [k for k in np.unique(opts) if optimum_colour(k) == C_OTHER]
    for k in np.unique(opts):
        sel = opts == k
        c = optimum_colour(k)
        st = s.stopped[order] & sel
        for mask, hollow in ((sel & ~st, False), (st, True)):
            if mask.any():
                ax.scatter(rank[mask], cost[mask], s=30 if order.size <= 60 else 20,
                           facecolors="none" if hollow else c, edgecolors=c if hollow else "k",
                           linewidths=1.0 if hollow else 0.4, zorder=4 if k == 0 else 3)
        if c == C_OTHER and k != lumped[0]:
            continue
        if c == C_OTHER:
            nk = int(np.isin(opts, lumped).sum())
            label = "optima %d–%d: %d start%s" % (lumped[0], lumped[-1], nk,
                                                 "" if nk == 1 else "s")
        else:
            nk = int(sel.sum())
            jk = float(np.min(s.cost[order][sel]))
            label = "%s: %d start%s, J = %s" % ("best optimum" if k == 0 else "optimum %d" % k,
                                                nk, "" if nk == 1 else "s", fmt(jk, 4))
        handles.append(Line2D([], [], ls="", marker="o", ms=6, mfc=c, mec="k", mew=0.4,
                              label=label))
    if s.stopped[ok].any():
        handles.append(Line2D([], [], ls="", marker="o", ms=6, mfc="none", mec="k", mew=1.0,
                              label="hollow: stopped (%d)" % int(s.stopped[ok].sum())))
    if clipped.any():
        handles.append(Line2D([], [], ls="", marker="", label="%d cost%s ≤ 0 drawn at %s"
                              % (clipped.sum(), "" if clipped.sum() == 1 else "s",
                                 fmt(cost[clipped][0], 3))))

    nf = int(s.failed.sum())
    if nf:
        xf = np.arange(order.size + 1, s.S + 1)
        ax.plot(xf, np.full(nf, 0.975), "x", color=C_FAILED, ms=6, mew=1.4, clip_on=False,
                zorder=6, transform=ax.get_xaxis_transform())
        handles.append(Line2D([], [], ls="", marker="x", color=C_FAILED, ms=6, mew=1.4,
                              label="failed: %d (no cost; at the top)" % nf))

    ax.set_yscale("log")
    if cost.size:
        lo, hi = float(cost.min()), float(cost.max())
        decades = math.log10(hi / lo)
        top = hi * (40.0 if nf else 2.5) if decades > 1.5 else hi * (2.0 if nf else 1.25)
        ax.set_ylim(lo / (2.5 if decades > 1.5 else 1.25), top)
        if decades > 12:
            ax.yaxis.set_major_locator(ticker.LogLocator(base=10, numticks=10))
        if decades > 1.5:
            ax.yaxis.set_minor_formatter(ticker.NullFormatter())
        else:  # within a decade or so: label the minor ticks (2, 3, … × 10^k) as well
            ax.yaxis.set_minor_formatter(ticker.LogFormatterSciNotation(
                labelOnlyBase=False, minor_thresholds=(2, 1.0)))
    ax.set_xlim(0.3, s.S + 0.7)
    ax.xaxis.set_major_locator(ticker.MaxNLocator(nbins=12, integer=True, min_n_ticks=2))
    ax.set_xlabel("start (sorted by final cost)")
    ax.set_ylabel("final cost J")
    if handles:
        ax.legend(handles=handles, loc="upper left", bbox_to_anchor=(1.01, 1.0),
                  borderaxespad=0.0, title="colour: optimum")
    if not order.size:
        ax.text(0.5, 0.5, "no start has a finite cost", transform=ax.transAxes,
                ha="center", va="center")
    if own:
        suptitle(ax.figure, s, "waterfall: " + s.headline())
    return ax


# estimates.png -------------------------------------------------------------------------

class Axis:
    """How one parameter is drawn: its values mapped to the axis, scale and label."""

    def __init__(self, name, scale, values, best):
        self.name = name
        fin = values[np.isfinite(values)]
        ref = best if math.isfinite(best) else (float(np.median(fin)) if fin.size else 0.0)
        spread = float(np.ptp(fin)) if fin.size else 0.0
        self.mode = "linear"
        self.ref = ref
        if fin.size and ref != 0 and spread <= 1e-3 * abs(ref):
            # The starts agree to better than 0.1 %: show the relative deviation instead
            # of axis labels that all read the same number.
            self.mode = "relative"
        elif scale == "log" and fin.size and fin.min() > 0 and fin.max() >= 3 * fin.min():
            self.mode = "log"  # (over less than a factor 3 a log axis only hides the ticks)
        digits = 6
        if self.mode == "relative":  # enough digits that the reference is the best estimate
            rel = spread / abs(ref)
            digits = 12 if rel <= 0 else int(min(12, max(6, math.ceil(-math.log10(rel)) + 1)))
        self.label = name if self.mode != "relative" else "%s / %s − 1" % (name,
                                                                             fmt(ref, digits))

    def map(self, v):
        v = np.asarray(v, dtype=float)
        return v / self.ref - 1.0 if self.mode == "relative" else v

    def limits(self, values):
        v = values[np.isfinite(values)]
        if self.mode == "log":
            v = v[v > 0]
        if not v.size:
            return None
        lo, hi = float(v.min()), float(v.max())
        if self.mode == "log":
            if hi <= lo * 1.0000001:
                return lo / 1.5, hi * 1.5
            f = (hi / lo) ** 0.06
            return lo / f, hi * f
        span = hi - lo
        if span <= 0:
            span = abs(lo) * 0.1 if lo != 0 else 1.0
        return lo - 0.06 * span, hi + 0.06 * span

    def bins(self, lim, count):
        """count histogram bins over the axis limits lim (equal widths on the axis)."""
        if lim is None:
            return count
        if self.mode == "log":
            return np.logspace(math.log10(lim[0]), math.log10(lim[1]), count + 1)
        return np.linspace(lim[0], lim[1], count + 1)

    def apply(self, axis, lim):
        """Scale, limits, locator and formatter on an x or y axis (axis = ax.xaxis, …)."""
        setter = axis.axes.set_xscale if axis is axis.axes.xaxis else axis.axes.set_yscale
        setter("log" if self.mode == "log" else "linear")
        if lim is not None:
            (axis.axes.set_xlim if axis is axis.axes.xaxis else axis.axes.set_ylim)(*lim)
        if self.mode == "log":
            if lim is not None and lim[1] < 100 * lim[0]:  # under two decades: 1, 2, 5 × 10^k
                axis.set_major_locator(ticker.LogLocator(base=10, subs=(1.0, 2.0, 5.0),
                                                         numticks=6))
                axis.set_major_formatter(ticker.FuncFormatter(lambda v, _pos: "%.3g" % v))
            else:
                axis.set_major_locator(ticker.LogLocator(base=10, numticks=4))
            axis.set_minor_formatter(ticker.NullFormatter())
        else:
            axis.set_major_locator(ticker.MaxNLocator(nbins=4, min_n_ticks=2))
            axis.set_major_formatter(ticker.FuncFormatter(tick_text(axis)))


def tick_text(axis):
    """A tick formatter with as many digits as the tick spacing needs (no offset text)."""
    def f(v, _pos):
        lo, hi = axis.get_view_interval()
        step = abs(hi - lo) / 4.0 or 1.0
        if v == 0 or abs(v) < 1e-9 * step:
            return "0"
        digits = int(min(12, max(3, math.ceil(math.log10(abs(v) / step)) + 2)))
        return "%.*g" % (digits, v)
    return f


def identifiability_text(identify, width):
    """The summary's identifiability part (not the per-parameter spread), wrapped."""
    lines = []
    for ln in identify.summary.splitlines():
        if ln.startswith("Spread across"):
            break
        if ln.strip():
            lines += textwrap.wrap(ln, width=width, subsequent_indent="   ") or [""]
    return "\n".join(lines)



def estimates_figure(identify, fig=None):
    """Pairs plot of the estimates of the best optimum's starts -> Figure (multi-panel).

    Histograms on the diagonal; the best estimate (star, red line) and, for synthetic
    data, the true parameters (circle, dashed line) marked; the legend and the
    identifiability summary in the empty upper triangle.
    """
    s = identify
    sel = np.flatnonzero(s.optimum == 0)
    if not sel.size:
        raise MissingData("no start reached the best optimum")
    q = s.q
    E = s.estimates[sel]
    best = s.estimates[s.best] if s.best is not None else np.full(q, np.nan)
    truth = s.truth
    axes_info = [Axis(s.names[i], s.scales[i], E[:, i], best[i]) for i in range(q)]
    mapped = np.column_stack([axes_info[i].map(E[:, i]) for i in range(q)])
    mbest = np.array([axes_info[i].map(best[i]) for i in range(q)])
    mtrue = np.array([axes_info[i].map(truth[i]) for i in range(q)]) if truth is not None \
        else None
    # Limits from the estimates (and the best one). The true parameters widen them only
    # when near; far off (the budworm's starts agree to 1e-8, the noise moves them 1e-5
    # from the truth) they would squeeze the starts into one pixel, so they are listed.
    lims, true_off = [], np.zeros(q, dtype=bool)
    for i in range(q):
        v = np.concatenate([mapped[:, i], [mbest[i]]])
        lim = axes_info[i].limits(v)
        if mtrue is not None and math.isfinite(mtrue[i]) and lim is not None:
            log = axes_info[i].mode == "log"
            if log and mtrue[i] <= 0:
                true_off[i] = True
            else:
                tr = math.log10(mtrue[i]) if log else mtrue[i]
                a, b = (math.log10(lim[0]), math.log10(lim[1])) if log else lim
                if a - 0.5 * (b - a) <= tr <= b + 0.5 * (b - a):
                    lim = axes_info[i].limits(np.append(v, mtrue[i]))
                else:
                    true_off[i] = True
        lims.append(lim)
    if mtrue is not None:
        mtrue = np.where(true_off, np.nan, mtrue)
    nb = int(min(25, max(6, round(2 * math.sqrt(sel.size)))))

    small = q >= 6
    tick_size = 6.5 if small else 8
    label_size = 8.5 if small else 10
    ms = 9 if sel.size > 60 else 14
    side = min(15.0, max(8.0, 1.6 * q + 1.4))
    if fig is None:
        fig = new_figure(side if q > 1 else 9.5, side if q > 1 else 4.8)
    gs = fig.add_gridspec(q, q)
    grid = [[None] * q for _ in range(q)]
    for i in range(q):
        for j in range(i + 1):
            ax = fig.add_subplot(gs[i, j], sharex=grid[j][j] if i > j else None,
                                 sharey=grid[i][0] if (j > 0 and i > 0 and j < i) else None)
            grid[i][j] = ax
            ax.tick_params(labelsize=tick_size, length=2.5, pad=1.5)
            if i == j:  # histogram of parameter i
                ax.hist(mapped[:, i], bins=axes_info[i].bins(lims[i], nb), color="#7fa7cf",
                        edgecolor="#2a5d8f", lw=0.6)
                axes_info[i].apply(ax.xaxis, lims[i])
                ax.axvline(mbest[i], color=C_BEST, lw=1.4, zorder=4)
                if mtrue is not None and math.isfinite(mtrue[i]):
                    ax.axvline(mtrue[i], color="k", lw=1.1, ls="--", zorder=5)
                if true_off[i]:
                    ax.text(0.03, 0.97, "true %s = %s\n(off this axis)" % (
                        s.names[i], fmt(truth[i], 6)), transform=ax.transAxes, ha="left",
                        va="top", fontsize=tick_size, zorder=10,
                        bbox=dict(boxstyle="round,pad=0.2", fc="white", ec="#999999",
                                  alpha=0.9))
                ax.set_yticks([])
                ax.grid(False, axis="y")
                ax.set_title(s.names[i] + (" (log)" if axes_info[i].mode == "log" else ""),
                             fontsize=label_size, pad=2)
            else:  # parameter j (x) against parameter i (y)
                ax.scatter(mapped[:, j], mapped[:, i], s=ms, color=C_MAIN, alpha=0.75,
                           edgecolors="none", zorder=3)
                ax.plot([mbest[j]], [mbest[i]], marker="*", ms=11 if not small else 9,
                        color=C_BEST, mec="k", mew=0.6, ls="", zorder=5)
                if mtrue is not None and math.isfinite(mtrue[i]) and math.isfinite(mtrue[j]):
                    ax.plot([mtrue[j]], [mtrue[i]], marker="o", ms=7 if not small else 6,
                            mfc="none", mec="k", mew=1.3, ls="", zorder=6)
                if j == 0:
                    axes_info[i].apply(ax.yaxis, lims[i])
            if i < q - 1:
                ax.tick_params(labelbottom=False)
            else:
                ax.set_xlabel(axes_info[j].label, fontsize=label_size)
                for lab in ax.get_xticklabels():
                    lab.set_rotation(30 if small else 0)
            if j > 0 and i != j:
                ax.tick_params(labelleft=False)
            if j == 0 and i > 0:
                ax.set_ylabel(axes_info[i].label, fontsize=label_size)
    if q > 1:
        for ax in grid[q - 1]:
            for lab in ax.get_xticklabels():
                lab.set_rotation(30 if small else 0)
                lab.set_ha("right" if small else "center")

    # Legend and the identifiability summary in the empty upper triangle.
    handles = [Line2D([], [], ls="", marker="o", ms=5, color=C_MAIN,
                      label="one start's estimate (%d at the best optimum)" % sel.size),
               Line2D([], [], ls="", marker="*", ms=10, color=C_BEST, mec="k", mew=0.6,
                      label="best estimate (start %d)" % (s.start_id[s.best]
                                                          if s.best is not None else -1))]
    if mtrue is not None:
        handles.append(Line2D([], [], ls="", marker="o", ms=7, mfc="none", mec="k", mew=1.3,
                              label="true parameters (histograms: dashed)"))
    if q > 1:
        # Row 0 right of the diagonal holds the legend; below it, the block of rows 1..a
        # and columns a+1..q-1 (all above the diagonal) holds the summary. The legend and
        # the text take no part in the layout, so that the panels keep their grid.
        lbox = fig.add_subplot(gs[0, 1:])
        lbox.axis("off")
        leg = lbox.legend(handles=handles, loc="upper left", fontsize=8 if small else 8.5,
                          borderaxespad=0.0, bbox_to_anchor=(0.04, 1.0))
        leg.set_in_layout(False)
        a = (q - 1) // 2
        if a >= 1:
            tbox = fig.add_subplot(gs[1:a + 1, a + 1:])
            tbox.axis("off")
            tbox.set_in_layout(False)  # (in the layout, it widens the gaps of its cells)
            fs = 8.5 if q > 3 else 7.5
            width_in = 0.85 * side * (q - a - 1) / q  # less the labels and gaps
            chars = max(28, int(width_in * 72 / (0.62 * fs)))
            txt = identifiability_text(s, chars)
            if txt:
                tt = tbox.text(0.02, 1.0, txt, transform=tbox.transAxes, ha="left",
                               va="top", fontsize=fs, linespacing=1.35)
                tt.set_in_layout(False)
    else:
        grid[0][0].legend(handles=handles, loc="upper left", bbox_to_anchor=(1.01, 1.0),
                          borderaxespad=0.0, fontsize=8)
    modes = [a.mode for a in axes_info]
    note = ""
    if "relative" in modes:
        note = "\n(axes “p / p̂ − 1”: relative deviation from the best estimate p̂)"
    suptitle(fig, s, "estimates of the %d start%s at the best optimum (J ≈ %s)%s" % (
        sel.size, "" if sel.size == 1 else "s", fmt(s.best_cost, 3), note))
    return fig


# fit.png -------------------------------------------------------------------------------

def fit_ready(identify):
    """(t, curves) of /identify/fit, or MissingData: the observables h at the best
    estimate when the data observe [observables] (the data's columns), else the states."""
    fit = identify.fit
    t, x = (fit.t, fit.x) if fit is not None else (None, None)
    if identify.observables and fit is not None:
        x = fit.y
    if t is None or x is None or x.ndim != 2 or x.shape[0] != t.size or t.size == 0:
        raise MissingData("no fit at the best estimate")
    return t, x


def fit_column(identify, i):
    """(name, unit) of the data's column i: an observable, or a state."""
    if identify.observables:
        return identify.observables[i], ""
    return identify.state_names[i], identify.state_units[i]


def have_data(identify):
    td, yd = identify.t_data, identify.y_data
    return td is not None and yd is not None and yd.ndim == 2 and yd.shape[0] == td.size


def ordinal(k):
    return {2: "2nd", 3: "3rd"}.get(k, "%dth" % k)


def fit_axes(identify, i, ax=None):
    """Column i (an observable, or a state) of the fit at the best estimate against
    its data -> Axes.

    At most FIT_MARKERS data markers (every k-th sample); the title gives the RMS
    residual when the file has the fit at the data's times.
    """
    s = identify
    t, x = fit_ready(s)
    ax, own = own_axes(ax, 10.0, 3.5)
    td, yd = s.t_data, s.y_data
    xd = s.fit.y_at_data if s.observables else s.fit.x_at_data
    with_data = have_data(s)
    name, unit = fit_column(s, i)
    ax.plot(t, x[:, i], color=C_MAIN, lw=1.5, zorder=3, label="fit at the best estimate")
    title = name
    observed = s.weights is None or i >= len(s.weights) or s.weights[i] != 0.0
    if not observed:
        title = "%s: not observed" % name
    if with_data and observed and i < yd.shape[1]:
        ok = np.isfinite(td) & np.isfinite(yd[:, i])
        idx = np.flatnonzero(ok)
        if idx.size:
            step = int(math.ceil(idx.size / float(FIT_MARKERS)))
            shown = idx[::step]
            label = "data (%d samples)" % idx.size if step == 1 else \
                "data (every %s of %d samples)" % (ordinal(step), idx.size)
            ax.plot(td[shown], yd[shown, i], "o", ms=4.2, mfc="white", mec="#d62728",
                    mew=1.1, zorder=4, label=label)
            if xd is not None and xd.shape == yd.shape:
                r = yd[idx, i] - xd[idx, i]
                r = r[np.isfinite(r)]
                if r.size:
                    title = "%s: RMS residual %s%s" % (
                        name, fmt(float(np.sqrt(np.mean(r * r))), 3),
                        (" " + pretty_unit(unit)) if unit and unit != "1" else "")
    ax.set_title(title, loc="left")
    ax.set_ylabel(unit_label(name, unit))
    ax.set_xlim(min(t[0], td[0]) if with_data and td.size else t[0],
                max(t[-1], td[-1]) if with_data and td.size else t[-1])
    ax.legend(loc="best", fontsize=7.5)
    if own:
        ax.set_xlabel("time t [%s]" % s.time_unit)
    return ax


def fit_figure(identify, fig=None):
    """The trajectory at the best estimate against the data, one panel per column of
    the data (an observable, or a state) -> Figure (multi-panel)."""
    s = identify
    _, x = fit_ready(s)
    n = x.shape[1]
    rows, cols = grid_shape(n)
    if fig is None:
        fig = new_figure(*panel_grid_size(n))
    axes = fig.subplots(rows, cols, sharex=True, squeeze=False)
    flat = list(axes.ravel())
    for i in range(n):
        fit_axes(s, i, flat[i])
    label_bottom_row(axes, n, "time t [%s]" % s.time_unit)
    start = ""
    if s.fit.start is not None:
        start = "start %d, " % s.fit.start
    elif s.best is not None:
        start = "start %d, " % s.start_id[s.best]
    suptitle(fig, s, "fit at the best estimate (%sJ = %s) against the data" % (
        start, fmt(s.best_cost, 4)))
    return fig


def experiment_view(identify, k):
    """The study's experiment k as an Identify whose data and fit are that experiment's
    (for fit_figure and fit_axes); its model line names the experiment."""
    e = identify.experiments[k]
    return dataclasses.replace(identify, t_data=e.t_data, y_data=e.y_data, weights=e.weights,
                               fit=e.fit, experiments=[], observables=e.observables,
                               model="%s, experiment '%s'" % (identify.model, e.name))
