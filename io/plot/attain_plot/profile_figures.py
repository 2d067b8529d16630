"""Figures of a profile file (readers.Profile): the profile likelihoods of the parameters.

    profiles_figure(profile, fig=None) -> Figure   one panel pair per profiled parameter
and the panels it is made of take ax=None and return the Axes:
    profile_axes(profile, i, ax=None)   ΔJ = J − J* along parameter i's profile, the
                                        threshold, the interval's ends, the Hessian's
    path_axes(profile, i, ax=None)      the other parameters along that profile
x is the parameter held, in its own units (alpha = exp(theta) for a log-scale parameter,
on a log axis when its profile spans at least a factor LOG_X_FACTOR); the best estimate
is the point with ΔJ = 0. The y axis of ΔJ is linear, or symlog (linear below the
threshold, logarithmic above) when the profile rises more than SYMLOG_ABOVE thresholds.
The path shows every other parameter p (own units) relative to its best estimate p̂:
p / p̂ − 1 in % on a linear axis when every ratio stays within [1/RATIO_LINEAR,
RATIO_LINEAR], else p / p̂ on a log axis, so that the compensating parameters of a flat,
non-identifiable profile are seen moving (a path that another one covers, as M_z = M_c
along the robot's m_k profile, is drawn as a wide halo under it and named). The ΔJ panel
also marks the threshold (dashed, with the level), the interval's crossed ends (solid)
and open ends (a note: "open: bound", "failed" or "out of steps"), the Hessian's
interval and the quadratic it stands for (dotted), the region beyond the parameter's
bounds (shaded; the bounds and, for synthetic data, the true value, a triangle on the x
axis, come from the spec in the file). Failed points are crosses at the top of the ΔJ
panel; points where the optimiser hit a limit are hollow.
A figure whose data the result lacks raises style.MissingData before drawing anything.
"""

import math
import textwrap

import numpy as np
from matplotlib import ticker
from matplotlib.lines import Line2D
from matplotlib.patches import Patch
from matplotlib.transforms import blended_transform_factory

from .identify_figures import tick_text
from .style import (C_BEST, C_BOUND, C_FAILED, C_MAIN, C_STAR, C_SWITCH, C_TARGET,
                    MissingData, fmt, new_figure, own_axes, suptitle)

LOG_X_FACTOR = 3.0   # a log-scale parameter's x axis is logarithmic over this factor
SYMLOG_ABOVE = 30.0  # ΔJ rising above this many thresholds: a symlog y axis
RATIO_LINEAR = 2.0   # path: ratios p / p̂ within [1/2, 2] are drawn as a change in %
C_THRESHOLD = C_TARGET
C_THRESHOLD_TEXT = "#1e7a1e"
C_END = C_STAR            # the profile interval's crossed ends
C_HESSIAN = C_SWITCH      # the Hessian's interval
C_OPEN_TEXT = "#555555"
# The other parameters' colours (by index): tab10, the profile's blue and the best
# estimate's red last.
PATH_COLOURS = ["#ff7f0e", "#2ca02c", "#9467bd", "#8c564b", "#e377c2", "#17becf",
                "#bcbd22", "#7f7f7f", "#1f77b4", "#d62728"]
PATH_STYLES = ["-", "--", "-.", (0, (1, 1.2)), (0, (5, 1.5, 1, 1.5, 1, 1.5))]
END_WORDS = {"bound": "bound", "failed": "failed", "steps": "out of steps"}
MAIN_HEIGHT, PATH_HEIGHT, PANEL_WIDTH = 2.9, 1.75, 5.0  # inches


def path_colour(j):
    return PATH_COLOURS[j % len(PATH_COLOURS)]


def path_style(j):
    return PATH_STYLES[j % len(PATH_STYLES)]


def ready(profile):
    """The profiled parameters, or MissingData when the file has no profile points."""
    if not profile.P or not profile.profiled():
        raise MissingData("no profile points")
    return profile.profiled()


def level_text(profile):
    """"95 %" (the intervals' confidence level), or "" when unknown."""
    lv = profile.level
    return "%s %%" % fmt(100.0 * lv, 4) if math.isfinite(lv) else ""


def end_text(iv, side):
    """An interval end as text: the number, or "open (bound)"."""
    kind, value = iv.end(side)
    if kind == "crossed" and math.isfinite(value):
        return fmt(value, 5)
    return "open (%s)" % END_WORDS.get(kind, kind or "?")


def interval_title(profile, i):
    """"name: [lo, hi]" and the Hessian's interval, for a panel's title (two lines)."""
    name = profile.names[i]
    iv = profile.interval(i)
    if iv is None:
        return "%s: no interval in the file" % name
    line = "%s: [%s, %s]" % (name, end_text(iv, "lower"), end_text(iv, "upper"))
    if math.isfinite(iv.hessian_lower) and math.isfinite(iv.hessian_upper):
        hess = "Hessian: [%s, %s]" % (fmt(iv.hessian_lower, 5), fmt(iv.hessian_upper, 5))
    else:
        hess = "Hessian: singular, no interval"
    return line + "\n" + hess


# ---------------------------------------------------------------------------------------
# The points of one profile
# ---------------------------------------------------------------------------------------

def profile_points(profile, i):
    """(x, ΔJ, rows) of parameter i's points with a ΔJ and of the best estimate (row -1,
    ΔJ = 0), sorted by x; x in the parameter's own units."""
    rows = profile.rows(i)
    dj = profile.delta_j
    rows = rows[np.isfinite(dj[rows])]
    x = profile.own(i, profile.value[rows])
    d = dj[rows]
    hat = profile.theta_hat[i]
    if math.isfinite(hat):
        x = np.append(x, float(profile.own(i, hat)))
        d = np.append(d, 0.0)
        rows = np.append(rows, -1)
    order = np.argsort(x, kind="stable")
    return x[order], d[order], rows[order]


def failed_points(profile, i):
    """x (own units) of parameter i's failed points that have a value."""
    rows = profile.rows(i)
    rows = rows[profile.failed[rows] & np.isfinite(profile.value[rows])]
    return profile.own(i, profile.value[rows])


def path_points(profile, i):
    """(x, P x q own-units values, rows) along parameter i's profile: the points that
    did not fail and have a finite theta, and the best estimate (row -1); sorted by x.
    None without /profile/theta."""
    if profile.theta is None:
        return None
    rows = profile.rows(i)
    rows = rows[~profile.failed[rows] & np.all(np.isfinite(profile.theta[rows]), axis=1)]
    theta = profile.theta[rows]
    if np.all(np.isfinite(profile.theta_hat)):
        theta = np.vstack([theta, profile.theta_hat])
        rows = np.append(rows, -1)
    own = np.column_stack([profile.own(j, theta[:, j]) for j in range(profile.q)]) \
        if theta.size else np.zeros((0, profile.q))
    x = own[:, i] if own.size else np.array([])
    order = np.argsort(x, kind="stable")
    return x[order], own[order], rows[order]


# ---------------------------------------------------------------------------------------
# The x axis: the parameter held
# ---------------------------------------------------------------------------------------

class XAxis:
    """How parameter i is drawn along x: log or linear, and the limits.

    The limits hold the points, the best estimate and the crossed ends; the Hessian's
    ends and the true value widen them only when near (within half the span).
    """

    def __init__(self, profile, i):
        x, _, _ = profile_points(profile, i)
        core = list(x) + list(failed_points(profile, i))
        iv = profile.interval(i)
        extra = []
        if iv is not None:
            core += [v for side in ("lower", "upper") if iv.crossed(side)
                     for v in [iv.end(side)[1]]]
            extra += [iv.hessian_lower, iv.hessian_upper]
        if profile.truth is not None:
            extra.append(profile.truth[i])
        core = np.array([v for v in core if math.isfinite(v)])
        extra = np.array([v for v in extra if math.isfinite(v)])
        self.log = bool(profile.log(i) and core.size and core.min() > 0 and
                        core.max() >= LOG_X_FACTOR * core.min())
        if not core.size:
            self.lim = (0.0, 1.0)
            return
        f = np.log10 if self.log else (lambda v: np.asarray(v, dtype=float))
        if self.log:
            extra = extra[extra > 0]
        c = f(core)
        lo, hi = float(c.min()), float(c.max())
        span = hi - lo
        if extra.size and span > 0:
            e = f(extra)
            near = e[(e >= lo - 0.5 * span) & (e <= hi + 0.5 * span)]
            if near.size:
                lo, hi = min(lo, float(near.min())), max(hi, float(near.max()))
        span = hi - lo
        if span <= 0:
            span = (abs(lo) * 0.1 if lo != 0 else 1.0) if not self.log else 0.1
        lo, hi = lo - 0.06 * span, hi + 0.06 * span
        self.lim = (10 ** lo, 10 ** hi) if self.log else (lo, hi)

    def inside(self, v):
        return math.isfinite(v) and self.lim[0] <= v <= self.lim[1]

    def apply(self, ax):
        ax.set_xscale("log" if self.log else "linear")
        ax.set_xlim(*self.lim)
        if self.log:
            if self.lim[1] < 100 * self.lim[0]:  # under two decades: 1, 2, 5 × 10^k
                ax.xaxis.set_major_locator(ticker.LogLocator(base=10, subs=(1.0, 2.0, 5.0),
                                                             numticks=8))
                ax.xaxis.set_major_formatter(ticker.FuncFormatter(lambda v, _p: "%.3g" % v))
            else:
                ax.xaxis.set_major_locator(ticker.LogLocator(base=10, numticks=6))
            ax.xaxis.set_minor_formatter(ticker.NullFormatter())
        else:
            ax.xaxis.set_major_locator(ticker.MaxNLocator(nbins=5, min_n_ticks=3))
            ax.xaxis.set_major_formatter(ticker.FuncFormatter(tick_text(ax.xaxis)))

    def label(self, profile, i):
        name = profile.names[i]
        if self.log:
            return "%s (log axis)" % name
        return "%s (a log-scale parameter)" % name if profile.log(i) else name


# ---------------------------------------------------------------------------------------
# ΔJ panel
# ---------------------------------------------------------------------------------------

def power_text(v, _pos=None):
    """Symlog tick labels: 0, and powers of ten as 10^k (mathtext)."""
    if v == 0:
        return "0"
    k = math.log10(abs(v))
    if abs(k - round(k)) < 1e-9:
        return "%s$10^{%d}$" % ("−" if v < 0 else "", int(round(k)))
    return "%.3g" % v


def delta_j_scale(ax, d, threshold):
    """A linear y axis for ΔJ, or symlog (linear up to the threshold) when the profile
    rises more than SYMLOG_ABOVE thresholds. Returns True for symlog."""
    d = d[np.isfinite(d)]
    dmax = float(d.max()) if d.size else 0.0
    dmin = min(float(d.min()) if d.size else 0.0, 0.0)
    t = threshold if math.isfinite(threshold) and threshold > 0 else float("nan")
    if math.isfinite(t) and dmax > SYMLOG_ABOVE * t:
        ax.set_yscale("symlog", linthresh=t, linscale=1.0)
        top = 10 ** (math.log10(dmax) + 0.35)
        bottom = -0.12 * t if dmin > -t else -10 ** (math.log10(-dmin) + 0.35)
        ax.set_ylim(bottom, top)
        k0, k1 = int(math.ceil(math.log10(t) - 1e-9)), int(math.floor(math.log10(top)))
        every = max(1, int(math.ceil((k1 - k0 + 1) / 5.0)))
        ticks = [0.0] + [10.0 ** k for k in range(k1, k0 - 1, -every)][::-1]
        if dmin <= -t:
            ticks = [-10.0 ** k for k in range(k0, int(math.floor(math.log10(-bottom))) + 1,
                                               every)][::-1] + ticks
        ax.yaxis.set_major_locator(ticker.FixedLocator(ticks))
        ax.yaxis.set_major_formatter(ticker.FuncFormatter(power_text))
        ax.yaxis.set_minor_locator(ticker.NullLocator())
        return True
    top = max(dmax, t if math.isfinite(t) else 0.0)
    top = top * 1.18 if top > 0 else 1.0
    ax.set_ylim(dmin - 0.06 * (top - dmin), top)
    ax.yaxis.set_major_locator(ticker.MaxNLocator(nbins=5, min_n_ticks=3))
    return False


def hessian_quadratic(ax, profile, i, iv, xa):
    """The Hessian's interval: dotted lines at its ends and, dotted as well, the
    quadratic model of the profile it stands for (on the search scale, ΔJ = threshold at
    the ends). True when drawn."""
    lo, hi = iv.hessian_lower, iv.hessian_upper
    drawn = False
    for h in (lo, hi):
        if xa.inside(h):
            ax.axvline(h, color=C_HESSIAN, lw=0.9, ls=":", zorder=4)
            drawn = True
    t = profile.threshold
    log = profile.log(i)
    if not (math.isfinite(lo) and math.isfinite(hi) and hi > lo and math.isfinite(t) and
            t > 0) or (log and lo <= 0):
        return drawn
    a, b = (math.log(lo), math.log(hi)) if log else (lo, hi)
    centre, half = 0.5 * (a + b), 0.5 * (b - a)
    xs = np.geomspace(*xa.lim, 300) if xa.log else np.linspace(*xa.lim, 300)
    if log:
        xs = xs[xs > 0]
    th = np.log(xs) if log else xs
    ax.plot(xs, t * ((th - centre) / half) ** 2, ls=":", color=C_HESSIAN, lw=1.1, zorder=3)
    return True


def bound_shading(ax, profile, i, xa):
    """Shade the x beyond the parameter's bounds (from the spec); True when drawn."""
    drawn = False
    for bound, outward in ((profile.lower_bound, -1), (profile.upper_bound, 1)):
        b = float(bound[i]) if bound is not None else float("nan")
        if not xa.inside(b) or (xa.log and b <= 0):
            continue
        lo, hi = (xa.lim[0], b) if outward < 0 else (b, xa.lim[1])
        ax.axvspan(lo, hi, color=C_BOUND, alpha=0.16, lw=0, zorder=0)
        drawn = True
    return drawn


def profile_axes(profile, i, ax=None, xaxis=None):
    """ΔJ = J − J* along parameter i's profile -> Axes.

    The points (hollow where the optimiser hit a limit), the best estimate (star, ΔJ =
    0), the threshold (dashed, labelled with the level), the interval's crossed ends
    (solid) and a note at an open end ("open: bound"), the Hessian's interval (dotted),
    the bounds (shaded), the true value (triangle on the x axis, synthetic data) and the
    failed points (crosses at the top).
    """
    ready(profile)
    ax, own = own_axes(ax, 6.0, 4.2)
    xa = xaxis or XAxis(profile, i)
    x, d, rows = profile_points(profile, i)
    pts = rows >= 0
    hollow = np.zeros(rows.size, dtype=bool)
    hollow[pts] = profile.stopped[rows[pts]]
    if x.size > 1:
        ax.plot(x, d, "-", color=C_MAIN, lw=1.3, zorder=3)
    full = pts & ~hollow
    ax.plot(x[full], d[full], "o", ms=3.8, color=C_MAIN, ls="", zorder=4)
    if hollow.any():
        ax.plot(x[hollow], d[hollow], "o", ms=4.5, mfc="white", mec=C_MAIN, mew=1.1,
                ls="", zorder=4)
    if (rows == -1).any():
        ax.plot(x[rows == -1], [0.0], marker="*", ms=12, color=C_BEST, mec="k", mew=0.6,
                ls="", zorder=6)
    symlog = delta_j_scale(ax, d, profile.threshold)
    t = profile.threshold
    if math.isfinite(t) and t > 0:
        ax.axhline(t, ls="--", color=C_THRESHOLD, lw=1.2, zorder=2)
        ax.text(0.5, t, "%s threshold (ΔJ = %s)" % (level_text(profile) or "the",
                                                    fmt(t, 3)),
                transform=blended_transform_factory(ax.transAxes, ax.transData),
                ha="center", va="bottom", fontsize=7.5, color=C_THRESHOLD_TEXT, zorder=7,
                bbox=dict(boxstyle="square,pad=0.1", fc="white", ec="none", alpha=0.75))
    iv = profile.interval(i)
    if iv is not None:
        have_t = math.isfinite(t) and t > 0
        for side, xpos, ha, arrow in (("lower", 0.015, "left", "← open: %s"),
                                      ("upper", 0.985, "right", "open: %s →")):
            kind, value = iv.end(side)
            if iv.crossed(side):
                ax.axvline(value, color=C_END, lw=1.3, zorder=5)
            elif kind:  # beside the threshold line, on the side of the open end
                ax.annotate(arrow % END_WORDS.get(kind, kind),
                            (xpos, t if have_t else 0.86), xytext=(0, 3 if have_t else 0),
                            textcoords="offset points",
                            xycoords=blended_transform_factory(
                                ax.transAxes, ax.transData if have_t else ax.transAxes),
                            ha=ha, va="bottom" if have_t else "top", fontsize=8,
                            color=C_OPEN_TEXT, zorder=7,
                            bbox=dict(boxstyle="round,pad=0.2", fc="white", ec="#bbbbbb",
                                      alpha=0.9))
        hessian_quadratic(ax, profile, i, iv, xa)
    bound_shading(ax, profile, i, xa)
    if profile.truth is not None and xa.inside(profile.truth[i]):
        ax.plot([profile.truth[i]], [0.0], marker="^", ms=7.5, mfc="white", mec="k",
                mew=1.2, ls="", clip_on=False, zorder=8, transform=ax.get_xaxis_transform())
    xf = failed_points(profile, i)
    if xf.size:
        ax.plot(xf, np.full(xf.size, 0.965), "x", color=C_FAILED, ms=7, mew=1.6,
                clip_on=False, zorder=8, transform=ax.get_xaxis_transform())
    neg = d[pts] < -1e-9 * max(1.0, abs(profile.best_cost))
    if neg.any():
        ax.text(0.5, 0.04, "J < J* at %d point%s: a lower optimum than the best estimate"
                % (neg.sum(), "" if neg.sum() == 1 else "s"), transform=ax.transAxes,
                ha="center", va="bottom", fontsize=7.5, color=C_BEST, zorder=7)
    if not pts.any():
        ax.text(0.5, 0.5, "no profile point with a cost", transform=ax.transAxes,
                ha="center", va="center", fontsize=9, color=C_FAILED)
    xa.apply(ax)
    ax.set_ylabel("ΔJ = J − J*" + (" (symlog)" if symlog else ""))
    ax.set_title(interval_title(profile, i), loc="left", fontsize=9.5)
    if own:
        ax.set_xlabel(xa.label(profile, i))
        ax.legend(handles=legend_handles(profile, [i]), loc="upper left",
                  bbox_to_anchor=(1.01, 1.0), borderaxespad=0.0, fontsize=7.5)
    return ax


# ---------------------------------------------------------------------------------------
# Path panel
# ---------------------------------------------------------------------------------------

def path_values(profile, i):
    """(x, {j: y}, log_mode, skipped names): the others along parameter i's profile,
    relative to their best estimates; None without /profile/theta."""
    pp = path_points(profile, i)
    if pp is None:
        return None
    x, own, _ = pp
    hat = [float(profile.own(j, profile.theta_hat[j])) for j in range(profile.q)]
    ratios, skipped = {}, []
    for j in range(profile.q):
        if j == i:
            continue
        if not math.isfinite(hat[j]) or hat[j] == 0:
            skipped.append(profile.names[j])
            continue
        ratios[j] = own[:, j] / hat[j]
    allr = np.concatenate(list(ratios.values())) if ratios else np.array([])
    allr = allr[np.isfinite(allr)]
    log_mode = bool(allr.size and allr.min() > 0 and (
        allr.max() > RATIO_LINEAR or allr.min() < 1.0 / RATIO_LINEAR))
    ys = {j: (r if log_mode else 100.0 * (r - 1.0)) for j, r in ratios.items()}
    return x, ys, log_mode, skipped


def free_corner(ax, x, ys, box=(0.4, 0.22)):
    """(x, y, ha, va) in axes fractions of the corner of ax that the curves (x, y) for y
    in ys cross least (the curves sampled along their segments); the limits and scales
    must be set."""
    to_axes = ax.transScale + ax.transLimits
    samples = []
    for y in ys:
        ok = np.isfinite(x) & np.isfinite(y)
        if ax.get_yscale() == "log":
            ok &= y > 0
        if ax.get_xscale() == "log":
            ok &= x > 0
        if not ok.any():
            continue
        pts = to_axes.transform(np.column_stack([x[ok], y[ok]]))
        if len(pts) > 1:
            t = np.linspace(0.0, 1.0, 12)[:, None, None]
            pts = (pts[:-1][None] * (1 - t) + pts[1:][None] * t).reshape(-1, 2)
        samples.append(pts)
    pts = np.vstack(samples) if samples else np.zeros((0, 2))
    corners = [(0.99, 0.03, "right", "bottom"), (0.01, 0.03, "left", "bottom"),
               (0.99, 0.97, "right", "top"), (0.01, 0.97, "left", "top")]

    def crossings(c):
        cx, cy, ha, va = c
        xs = (cx - box[0], cx) if ha == "right" else (cx, cx + box[0])
        ys_ = (cy, cy + box[1]) if va == "bottom" else (cy - box[1], cy)
        return int(np.sum((pts[:, 0] >= xs[0]) & (pts[:, 0] <= xs[1]) &
                          (pts[:, 1] >= ys_[0]) & (pts[:, 1] <= ys_[1])))

    return min(corners, key=crossings)


def coinciding(ys, log_mode):
    """[(j, k)]: paths j drawn under an equal path k (drawn later), each j once. Paths
    that hardly move (log mode: by less than 5 %) are not counted: they lie on the line
    of no change together."""
    keys = list(ys)
    out = []
    for n, j in enumerate(keys):
        for k in keys[n + 1:]:
            a, b = ys[j], ys[k]
            ok = np.isfinite(a) & np.isfinite(b)
            if log_mode:
                ok &= (a > 0) & (b > 0)
            if not ok.any():
                continue
            a, b = a[ok], b[ok]
            if log_mode:
                a, b = np.log(a), np.log(b)
                if np.ptp(a) < math.log(1.05):
                    continue
            scale = float(np.max(np.abs(a)))
            if scale > 0 and np.allclose(a, b, rtol=1e-3, atol=1e-3 * scale):
                out.append((j, k))
                break
    return out


def path_axes(profile, i, ax=None, xaxis=None):
    """The other parameters along parameter i's profile (own units, relative to their
    best estimates: a change in % or, for large moves, the ratio on a log axis) -> Axes.

    The interval's crossed ends are repeated as thin grey lines.
    """
    ready(profile)
    ax, own = own_axes(ax, 6.0, 2.6)
    xa = xaxis or XAxis(profile, i)
    pv = path_values(profile, i)
    if pv is None or not pv[1]:
        ax.text(0.5, 0.5, "no profile path in the file" if pv is None else
                "no other parameter", transform=ax.transAxes, ha="center", va="center",
                fontsize=8.5, color=C_FAILED)
        ax.set_yticks([])
        xa.apply(ax)
        if own:
            ax.set_xlabel(xa.label(profile, i))
        return ax
    x, ys, log_mode, skipped = pv
    ax.axhline(1.0 if log_mode else 0.0, color="#999999", lw=0.8, zorder=1)
    order = list(ys)
    pairs = coinciding(ys, log_mode)
    covered = {j for j, _ in pairs}
    for j in order:
        y = ys[j]
        if j in covered:  # under a path drawn later and equal to it: a wide halo
            ax.plot(x, y, ls="-", color=path_colour(j), lw=4.0, alpha=0.45, zorder=2,
                    solid_capstyle="butt")
        ax.plot(x, y, ls=path_style(j), color=path_colour(j), marker=".", ms=3.5, lw=1.4,
                zorder=3, label=profile.names[j])

    iv = profile.interval(i)
    if iv is not None:
        for side in ("lower", "upper"):
            if iv.crossed(side):
                ax.axvline(iv.end(side)[1], color=C_END, lw=0.8, alpha=0.45, zorder=2)
    if log_mode:
        ax.set_yscale("log")
        y = np.concatenate(list(ys.values()))
        y = y[np.isfinite(y) & (y > 0)]
        lo, hi = min(float(y.min()), 1.0), max(float(y.max()), 1.0)
        f = (hi / lo) ** 0.08
        ax.set_ylim(lo / f, hi * f)
        if hi < 100 * lo:
            ax.yaxis.set_major_locator(ticker.LogLocator(base=10, subs=(1.0, 2.0, 5.0),
                                                         numticks=8))
        else:
            ax.yaxis.set_major_locator(ticker.LogLocator(base=10, numticks=5))
        ax.yaxis.set_major_formatter(ticker.FuncFormatter(lambda v, _p: "%.3g" % v))
        ax.yaxis.set_minor_formatter(ticker.NullFormatter())
        ax.set_ylabel("others: p / p̂")
    else:
        ax.yaxis.set_major_locator(ticker.MaxNLocator(nbins=4, min_n_ticks=3))
        ax.set_ylabel("others: p / p̂ − 1 [%]")
    xa.apply(ax)
    notes = []
    if pairs:
        notes.append("; ".join("%s = %s" % (profile.names[j], profile.names[k])
                               for j, k in pairs) + " along this path")
    if skipped:
        notes.append("not drawn (estimate 0): " + ", ".join(skipped))
    if notes:
        cx, cy, ha, va = free_corner(ax, x, list(ys.values()))
        ax.text(cx, cy, "\n".join(notes), transform=ax.transAxes, ha=ha, va=va,
                fontsize=7, color=C_OPEN_TEXT, zorder=7,
                bbox=dict(boxstyle="square,pad=0.1", fc="white", ec="none", alpha=0.8))
    if own:
        ax.set_xlabel(xa.label(profile, i))
        ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0.0,
                  fontsize=7.5)
    return ax


# ---------------------------------------------------------------------------------------
# profiles.png
# ---------------------------------------------------------------------------------------

def legend_handles(profile, shown):
    """The legend of the ΔJ panels of the parameters `shown` (what they draw only)."""
    level = level_text(profile)
    h = [Line2D([], [], color=C_MAIN, lw=1.3, marker="o", ms=3.8,
                label="J − J*, the others re-optimised"),
         Line2D([], [], ls="", marker="*", ms=11, color=C_BEST, mec="k", mew=0.6,
                label="best estimate (ΔJ = 0)")]
    if math.isfinite(profile.threshold) and profile.threshold > 0:
        h.append(Line2D([], [], ls="--", color=C_THRESHOLD, lw=1.2,
                        label="%s threshold" % level if level else "threshold"))
    ivs = [iv for iv in (profile.interval(i) for i in shown) if iv is not None]
    if any(iv.crossed(side) for iv in ivs for side in ("lower", "upper")):
        h.append(Line2D([], [], color=C_END, lw=1.3, label="interval end (crossed)"))
    if any(math.isfinite(iv.hessian_lower) or math.isfinite(iv.hessian_upper)
           for iv in ivs):
        h.append(Line2D([], [], color=C_HESSIAN, lw=1.1, ls=":",
                        label="Hessian's interval and quadratic"))
    rows = np.flatnonzero(np.isin(profile.parameter, shown))
    if profile.stopped[rows].any():
        h.append(Line2D([], [], ls="", marker="o", ms=4.5, mfc="white", mec=C_MAIN,
                        mew=1.1, label="stopped (a limit hit)"))
    nf = int(profile.failed[rows].sum())
    if nf:
        h.append(Line2D([], [], ls="", marker="x", color=C_FAILED, ms=7, mew=1.6,
                        label="failed point (%d; at the top)" % nf))
    axes = [XAxis(profile, i) for i in shown]
    if any(xa.inside(float(b[i])) for b in (profile.lower_bound, profile.upper_bound)
           if b is not None for i, xa in zip(shown, axes)):
        h.append(Patch(color=C_BOUND, alpha=0.16, lw=0, label="outside the bounds"))
    if profile.truth is not None and any(xa.inside(float(profile.truth[i]))
                                         for i, xa in zip(shown, axes)):
        h.append(Line2D([], [], ls="", marker="^", ms=7, mfc="white", mec="k", mew=1.2,
                        label="true value (synthetic data)"))
    return h


def grid_layout(k):
    """(rows, columns) of the k panel pairs: side by side up to 3, 2 x 2 for 4, else 3
    columns."""
    if k <= 3:
        return 1, k
    if k == 4:
        return 2, 2
    return int(math.ceil(k / 3.0)), 3


def pretty_meaning(profile):
    """The threshold's meaning (the /profile attribute) in the figures' notation."""
    s = profile.threshold_meaning
    if not s:
        return ""
    level = "%g" % profile.level if math.isfinite(profile.level) else "level"
    for a, b in (("<=", "≤"), (">=", "≥"), ("chi2_1(level)", "χ²₁(%s)" % level),
                 ("s^2", "s²"), (" - ", " − ")):
        s = s.replace(a, b)
    return s


def title_text(profile, k, width_in):
    noise = {"gaussian": "Gaussian noise", "laplace": "Laplace noise",
             "least_squares": "least squares"}.get(
        profile.noise_model, profile.noise_model)
    level = level_text(profile)
    head = "profile likelihoods of %d parameter%s" % (k, "" if k == 1 else "s")
    if math.isfinite(profile.threshold):
        head += ": %sintervals where J − J* ≤ %s" % (level + " " if level else "",
                                                    fmt(profile.threshold, 4))
    if noise:
        head += " (%s)" % noise
    tail = pretty_meaning(profile)
    if math.isfinite(profile.best_cost):
        tail += ("; " if tail else "") + "J* = %s" % fmt(profile.best_cost, 6)
    chars = max(40, int(width_in * 10))
    return head + ("\n" + "\n".join(textwrap.wrap(tail, chars)) if tail else "")


def profiles_figure(profile, fig=None):
    """Every profiled parameter's profile (ΔJ) above the path of the others -> Figure.

    The panel pairs sit in a grid (grid_layout); the legend takes the first empty cell,
    or a row of its own.
    """
    shown = ready(profile)
    k = len(shown)
    rows, cols = grid_layout(k)
    spare = rows * cols > k
    others = sorted({j for i in shown for j in range(profile.q) if j != i})
    handles = legend_handles(profile, shown)
    path_handles = [Line2D([], [], ls=path_style(j), color=path_colour(j), lw=1.4,
                           marker=".", ms=3.5, label=profile.names[j]) for j in others]
    n_entries = len(handles) + len(path_handles) + 1
    width = max(7.0, PANEL_WIDTH * cols + 0.8)
    # A legend row below the panels: as many columns as the longest entry lets fit.
    longest = max(len(h.get_label()) for h in handles + path_handles)
    entry_in = 0.75 + 0.068 * longest
    legend_cols = 1 if spare else max(1, min(n_entries, int((width - 0.4) // entry_in)))
    legend_h = 0.0 if spare else 0.2 * int(math.ceil(n_entries / float(legend_cols))) + 0.3
    height = 1.2 + rows * (MAIN_HEIGHT + PATH_HEIGHT) + legend_h
    if fig is None:
        fig = new_figure(width, height)
    ratios = [MAIN_HEIGHT, PATH_HEIGHT] * rows + ([legend_h] if legend_h else [])
    gs = fig.add_gridspec(len(ratios), cols, height_ratios=ratios)
    for n, i in enumerate(shown):
        r, c = divmod(n, cols)
        xa = XAxis(profile, i)
        main = fig.add_subplot(gs[2 * r, c])
        path = fig.add_subplot(gs[2 * r + 1, c], sharex=main)
        profile_axes(profile, i, main, xaxis=xa)
        path_axes(profile, i, path, xaxis=xa)
        main.tick_params(labelbottom=False)
        path.set_xlabel(xa.label(profile, i))
    if spare:
        n = k
        r, c = divmod(n, cols)
        box = fig.add_subplot(gs[2 * r:2 * r + 2, c:])
    else:
        box = fig.add_subplot(gs[-1, :])
    box.axis("off")
    leg = box.legend(handles=handles + [Line2D([], [], ls="", label="path of the others:")]
                     + path_handles, loc="upper left" if spare else "center",
                     ncol=legend_cols, fontsize=8.5, frameon=False,
                     borderaxespad=0.0 if spare else 0.2,
                     bbox_to_anchor=(0.05, 1.0) if spare else None)
    leg.set_in_layout(False)
    suptitle(fig, profile, title_text(profile, k, width))
    return fig
