#!/usr/bin/python3
"""Plot an attain results file (HDF5) as PNG figures.

    /usr/bin/python3 io/plot/attain_plot.py OUT.h5 -o DIR

Run by `attain plot OUT.h5 -o DIR`. Needs Debian's python3 with h5py, numpy and
matplotlib (apt install python3-h5py python3-matplotlib). Handles sweep files (root
attribute kind = "sweep") and identification files (kind = "identify"); their layouts
are in docs/results.md.

Writes into DIR (created when missing) only PNG files. For a sweep file:
  phi.png       phi(tau) over the grid and the refinement rounds, tolerance, tau* (or tau0)
  controls.png  the optimal control per control, bounds, switching times
  states.png    the optimal trajectory per state, x0 and the target
  costates.png  the switching function per control (with the control on a twin axis)
                and every costate psi
The last three need /sweep/optimal and are skipped (with a note on stdout) without it.

For an identification file:
  waterfall.png  the final cost of every start, sorted (log axis), coloured by optimum;
                 failed starts as crosses at the top
  estimates.png  pairs plot of the estimates of the best optimum's starts (histograms on
                 the diagonal), the best estimate and, for synthetic data, the true
                 parameters marked; shows the non-identifiable set
  fit.png        the trajectory at the best estimate (/identify/fit) against the data,
                 one panel per state
fit.png needs /identify/fit and is skipped (with a note on stdout) without it; a note
on stdout also counts the failed starts.

Exit status: 0 on success; 2 when the input is unreadable or not an attain sweep or
identification file (one line on stderr starting with "attain plot: error:"); 1 on any
other failure.
"""

import argparse
import copy
import math
import os
import re
import sys

import matplotlib

matplotlib.use("Agg")

import h5py  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib import ticker  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402

PREFIX = "attain plot: error:"
DPI = 110
PHI_FLOOR = 1e-16  # non-positive phi is drawn here on the log axis (never happens in practice)

# Colours (matplotlib's tab10) used consistently across the figures.
C_MAIN = "#1f77b4"
C_REFINE = "#d62728"
C_TARGET = "#2ca02c"
C_BOUND = "#7f7f7f"
C_SWITCH = "#9467bd"
C_STAR = "#000000"

matplotlib.rcParams.update({
    "font.size": 10,
    "axes.titlesize": 10.5,
    "axes.labelsize": 10,
    "xtick.labelsize": 9,
    "ytick.labelsize": 9,
    "legend.fontsize": 8.5,
    "legend.framealpha": 0.9,
    "axes.grid": True,
    "grid.alpha": 0.3,
    "grid.linewidth": 0.6,
    "axes.formatter.limits": (-3, 4),
    "axes.formatter.use_mathtext": True,
})


class InputError(Exception):
    """The input file is unreadable or is not an attain sweep/identify file (exit 2)."""


def fail(message, code):
    sys.stderr.write("%s %s\n" % (PREFIX, " ".join(str(message).split())))
    sys.exit(code)


class Parser(argparse.ArgumentParser):
    def error(self, message):
        self.print_usage(sys.stderr)
        fail(message, 2)


# ---------------------------------------------------------------------------------------
# Reading
# ---------------------------------------------------------------------------------------

def text(value):
    """An HDF5 string attribute or element as str (h5py may give bytes or numpy scalars)."""
    if isinstance(value, (bytes, np.bytes_)):
        return value.decode("utf-8", "replace")
    if isinstance(value, np.ndarray) and value.shape == ():
        return text(value[()])
    return str(value)


def texts(value, count, default):
    """A string-array attribute as a list of `count` str, padded with default(i)."""
    out = []
    if value is not None:
        arr = np.atleast_1d(np.asarray(value, dtype=object))
        out = [text(v) for v in arr]
    out = out[:count]
    while len(out) < count:
        out.append(default(len(out)))
    return out


def floats(value, count):
    """A numeric attribute as a float array of length count (NaN-padded)."""
    out = np.full(count, np.nan)
    if value is not None:
        try:
            arr = np.atleast_1d(np.asarray(value, dtype=float)).ravel()
        except (TypeError, ValueError):
            arr = np.array([])
        k = min(count, arr.size)
        out[:k] = arr[:k]
    return out


def scalar(attrs, name, default=float("nan")):
    if name not in attrs:
        return default
    try:
        return float(np.asarray(attrs[name]).ravel()[0])
    except (TypeError, ValueError, IndexError):
        return default


def dataset(group, path, ndim=None):
    """group[path][()] as a numpy array, or None when missing or not a dataset."""
    if group is None:
        return None
    try:
        obj = group.get(path)
    except (KeyError, ValueError, OSError):
        return None
    if not isinstance(obj, h5py.Dataset):
        return None
    try:
        arr = obj[()]
    except (OSError, ValueError, TypeError):
        return None
    arr = np.asarray(arr)
    if ndim == 1:
        arr = arr.ravel()
    elif ndim == 2 and arr.ndim == 1:
        arr = arr.reshape(-1, 1)
    return arr


def numeric(arr):
    if arr is None:
        return None
    try:
        return np.asarray(arr, dtype=float)
    except (TypeError, ValueError):
        return None


class Sweep:
    """Everything the figures need from a sweep file, with defaults for what is missing."""

    def __init__(self, f):
        a = f.attrs
        self.model = text(a["model"]) if "model" in a else "(unknown model)"
        self.version = text(a["attain_version"]) if "attain_version" in a else ""
        self.time_unit = "yr" if self.model == "budworm" else "s"

        s = f.get("sweep")
        if not isinstance(s, h5py.Group):
            raise InputError("no /sweep group: not a complete attain sweep file")
        sa = s.attrs
        self.tau = numeric(dataset(s, "tau", 1))
        self.phi = numeric(dataset(s, "phi", 1))
        if self.tau is None or self.phi is None or self.tau.size != self.phi.size:
            raise InputError("/sweep/tau or /sweep/phi is missing or malformed")
        T = self.tau.size
        rnd = numeric(dataset(s, "round", 1))
        self.round = (rnd if rnd is not None and rnd.size == T else np.zeros(T)).astype(int)
        status = dataset(s, "status", 1)
        self.status = [text(v) for v in status] if status is not None and status.size == T \
            else ["ok"] * T
        self.failed = np.array([st.startswith("failed") for st in self.status], dtype=bool)
        iv = numeric(dataset(s, "intervals", 1))
        self.intervals = iv if iv is not None and iv.size == T else np.full(T, np.nan)

        self.tau_star = scalar(sa, "tau_star")
        self.reached = bool(scalar(sa, "reached", 0.0) == 1.0) and math.isfinite(self.tau_star)
        self.phi_min = scalar(sa, "phi_min")
        self.tau0 = scalar(sa, "tau_at_phi_min")
        self.tol = scalar(sa, "phi_tolerance")
        self.bracket = (scalar(sa, "bracket_lo"), scalar(sa, "bracket_hi"))
        self.tau_min = scalar(sa, "tau_min")
        self.tau_max = scalar(sa, "tau_max")

        # Problem description (root attributes).
        xs = dataset(s, "final_state", 2)
        n_guess = xs.shape[1] if xs is not None and xs.ndim == 2 else 0
        n = len(np.atleast_1d(a["state_names"])) if "state_names" in a else n_guess
        m = len(np.atleast_1d(a["control_names"])) if "control_names" in a else 0

        o = s.get("optimal")
        self.optimal = o if isinstance(o, h5py.Group) else None
        below = s.get("optimal_below")
        self.optimal_below = below if isinstance(below, h5py.Group) else None
        self.costate_note = ""
        self.t = self.x = self.psi = self.t_start = self.u = self.sigma = None
        self.tau_opt = float("nan")
        if self.optimal is not None:
            o = self.optimal
            self.t = numeric(dataset(o, "t", 1))
            self.x = numeric(dataset(o, "x", 2))
            self.psi = numeric(dataset(o, "psi", 2))
            self.t_start = numeric(dataset(o, "t_interval_start", 1))
            self.u = numeric(dataset(o, "u", 2))
            self.sigma = numeric(dataset(o, "switching_function", 2))
            self.tau_opt = scalar(o.attrs, "tau")
            if self.x is not None:
                n = max(n, self.x.shape[1])
            if self.u is not None:
                m = max(m, self.u.shape[1])
        self.n, self.m = n, m
        self.state_names = texts(a.get("state_names"), n, lambda i: "x%d" % (i + 1))
        self.state_units = texts(a.get("state_units"), n, lambda i: "")
        self.control_names = texts(a.get("control_names"), m, lambda i: "u%d" % (i + 1))
        self.control_units = texts(a.get("control_units"), m, lambda i: "")
        self.lower = floats(a.get("control_lower"), m)
        self.upper = floats(a.get("control_upper"), m)
        self.x0 = floats(a.get("x0"), n)
        self.target = floats(a.get("target"), n)

        self.switching_times = []
        self.bang_fraction = np.full(m, np.nan)
        self.sign_agreement = np.full(m, np.nan)
        if self.optimal is not None:
            o = self.optimal
            sw = o.get("switching_times")
            for name in self.control_names:
                st = numeric(dataset(sw, name, 1)) if isinstance(sw, h5py.Group) else None
                self.switching_times.append(st[np.isfinite(st)] if st is not None else None)
            self.bang_fraction = floats(o.attrs.get("bang_fraction"), m)
            self.sign_agreement = floats(o.attrs.get("sign_agreement"), m)
        if not math.isfinite(self.tau_opt):
            self.tau_opt = self.tau_star if self.reached else self.tau0

    def costate_view(self):
        """The view for the costate figure: /sweep/optimal_below when the file has it.

        At τ* the terminal problem is solved (J ≈ 0), so its costate ψ(τ) = W²(x(τ) − x_d)
        vanishes and the switching function is noise; at the unreached end of the final
        bracket J* > 0 and the minimum principle (eqs. 3.2–3.3) can be read off.
        """
        o = self.optimal_below
        if o is None:
            return self
        v = copy.copy(self)
        v.t = numeric(dataset(o, "t", 1))
        v.psi = numeric(dataset(o, "psi", 2))
        v.t_start = numeric(dataset(o, "t_interval_start", 1))
        v.u = numeric(dataset(o, "u", 2))
        v.sigma = numeric(dataset(o, "switching_function", 2))
        v.tau_opt = scalar(o.attrs, "tau")
        sw = o.get("switching_times")
        v.switching_times = []
        for name in self.control_names:
            st = numeric(dataset(sw, name, 1)) if isinstance(sw, h5py.Group) else None
            v.switching_times.append(st[np.isfinite(st)] if st is not None else None)
        v.bang_fraction = floats(o.attrs.get("bang_fraction"), self.m)
        v.sign_agreement = floats(o.attrs.get("sign_agreement"), self.m)
        v.costate_note = " (nearest unreached τ: there J* > 0 and ψ ≠ 0)"
        return v

    # Derived ------------------------------------------------------------------------
    def interval_edges(self):
        """Interval start times plus the end time τ (for step plots), or None."""
        ts = self.t_start
        if ts is None or ts.size == 0:
            return None
        end = self.tau_opt
        if not math.isfinite(end) or end <= ts[-1]:
            end = self.t[-1] if self.t is not None and self.t.size else ts[-1] + (
                ts[-1] - ts[-2] if ts.size > 1 else 1.0)
        return np.append(ts, end)

    def time_label(self):
        return "time t [%s]" % self.time_unit


def load(path):
    try:
        f = h5py.File(path, "r")
    except (OSError, ValueError) as e:
        raise InputError("cannot read %s as HDF5: %s" % (path, e))
    try:
        if "kind" not in f.attrs:
            raise InputError("%s is not an attain results file (no root attribute 'kind')" % path)
        kind = text(f.attrs["kind"])
        if kind not in ("sweep", "identify"):
            raise InputError("%s has kind '%s'; only sweep and identify files can be plotted"
                             % (path, kind))
        try:
            return (Sweep(f) if kind == "sweep" else Identify(f)), f
        except InputError:
            raise
        except (KeyError, OSError, ValueError, TypeError) as e:
            raise InputError("cannot read %s: %s" % (path, e))
    except InputError:
        f.close()
        raise


# ---------------------------------------------------------------------------------------
# Helpers
# ---------------------------------------------------------------------------------------

def fmt(v, digits=6):
    return ("%%.%dg" % digits) % v


def pretty_unit(unit):
    return unit.replace("^-1", "⁻¹").replace("^2", "²").replace("^3", "³")


def label_with_unit(name, unit):
    return "%s [%s]" % (name, pretty_unit(unit)) if unit else name


def psi_label(name):
    """ψ with the state name as subscript (mathtext); plain "ψ_name" for odd names."""
    if re.fullmatch(r"[A-Za-z0-9_]+", name):
        return r"$\psi_{\mathrm{%s}}$" % name.replace("_", r"\_")
    return "ψ_" + name


def step_values(edges, values):
    """Values for ax.step(edges, ..., where='post'): the last value repeated at τ."""
    return np.append(values, values[-1])


def padded_limits(lo, hi, data, pad=0.08):
    """Y limits that show the bounds lo..hi (when finite) and the data, with a margin."""
    vals = [v for v in (lo, hi) if math.isfinite(v)]
    d = data[np.isfinite(data)] if data is not None else np.array([])
    if d.size:
        vals += [float(d.min()), float(d.max())]
    if not vals:
        return None
    a, b = min(vals), max(vals)
    span = b - a if b > a else (abs(a) if a != 0 else 1.0)
    return a - pad * span, b + pad * span


def save(fig, out_dir, name, written):
    path = os.path.join(out_dir, name)
    fig.savefig(path, dpi=DPI, format="png")
    written.append(path)


def new_figure(width, height):
    fig = Figure(figsize=(width, height), layout="constrained")
    fig.get_layout_engine().set(h_pad=0.06, w_pad=0.06, hspace=0.04, wspace=0.04)
    return fig


def suptitle(fig, s, what):
    fig.suptitle("%s — %s" % (s.model, what), fontsize=12, fontweight="bold")


# ---------------------------------------------------------------------------------------
# phi.png
# ---------------------------------------------------------------------------------------

def positive_phi(phi):
    """phi for a log axis: NaN stays NaN (not drawn), non-positive goes to PHI_FLOOR."""
    p = np.array(phi, dtype=float)
    p[np.isfinite(p) & (p <= 0)] = PHI_FLOOR
    return p


def intervals_note(s, mask):
    """", N = 100" when the selected tasks share one control grid, else ""."""
    iv = s.intervals[mask]
    iv = iv[np.isfinite(iv)]
    if iv.size and np.all(iv == iv[0]):
        return ", N = %d" % int(iv[0])
    return ""


def draw_phi(fig, ax, s, lo, hi, zoom):
    """φ(τ) on ax for τ in [lo, hi]; returns the legend handles."""
    tau, phi, rnd = s.tau, positive_phi(s.phi), s.round
    unit = s.time_unit
    handles = []
    ok = np.isfinite(phi) & ~s.failed
    inside = (tau >= lo) & (tau <= hi)

    grid = (rnd == 0) & ok
    order = np.argsort(tau[grid])
    if grid.any():
        h, = ax.plot(tau[grid][order], phi[grid][order], "-o", color=C_MAIN, ms=3.8, lw=1.3,
                     label="grid (round 0%s)" % intervals_note(s, grid), zorder=3)
        handles.append(h)

    ref = (rnd > 0) & ok
    if ref.any():
        rounds = rnd[ref]
        rmax = int(rounds.max())
        label = ("refinement (round 1%s)" if rmax == 1 else "refinement (rounds 1–%d%%s)"
                 % rmax) % intervals_note(s, ref)
        if zoom and rmax > 1:
            # Colour by round, latest on top, so that the k-section's narrowing shows.
            o = np.argsort(rounds, kind="stable")
            sc = ax.scatter(tau[ref][o], phi[ref][o], c=rounds[o], cmap="viridis", vmin=1,
                            vmax=rmax, marker="D", s=32, edgecolors="k", linewidths=0.6,
                            zorder=4)
            handles.append(Line2D([], [], ls="", marker="D", ms=5.5, mfc="#21918c", mec="k",
                                  mew=0.6, label=label + " (colour: round)"))
            cb = fig.colorbar(sc, ax=ax, pad=0.01, aspect=30)
            cb.set_label("refinement round")
            cb.locator = ticker.MaxNLocator(nbins=min(rmax, 8), integer=True)
            cb.update_ticks()
        else:
            h = ax.scatter(tau[ref], phi[ref], marker="D", s=26, facecolors="none",
                           edgecolors=C_REFINE, linewidths=1.1, zorder=4, label=label)
            handles.append(h)

    tol_line = None
    if math.isfinite(s.tol) and s.tol > 0:
        tol_line = ax.axhline(s.tol, ls="--", color=C_TARGET, lw=1.2, zorder=2,
                              label="tolerance φ = %s" % fmt(s.tol, 3))
        handles.append(tol_line)

    if s.reached:
        label = "τ* = %s %s" % (fmt(s.tau_star, 7), unit)
        lo_b, hi_b = s.bracket
        if zoom and math.isfinite(lo_b) and math.isfinite(hi_b) and hi_b > lo_b:
            if hi_b - lo_b > 0.004 * (hi - lo):
                handles.append(ax.axvspan(lo_b, hi_b, color=C_TARGET, alpha=0.18, lw=0,
                                          zorder=1, label="final bracket"))
            label += "\n(final bracket [%s, %s])" % (fmt(lo_b, 7), fmt(hi_b, 7))
        handles.append(ax.axvline(s.tau_star, color=C_STAR, lw=1.3, zorder=5, label=label))
    elif math.isfinite(s.tau0):
        handles.append(ax.axvline(s.tau0, color=C_STAR, lw=1.3, ls="-.", zorder=5,
                                  label="τ0 = %s %s (nearest approach)"
                                  % (fmt(s.tau0, 6), unit)))
        if math.isfinite(s.phi_min) and s.phi_min > 0:
            h, = ax.plot([s.tau0], [s.phi_min], marker="*", ms=14, color="gold", mec="k",
                         mew=0.8, ls="", zorder=6, label="m0 = %s" % fmt(s.phi_min, 4))
            handles.append(h)

    # Y range: what is visible, plus (overview only) the tolerance and m0.
    vis = phi[inside & ok]
    extra = [] if zoom else [v for v in (s.tol, s.phi_min) if math.isfinite(v) and v > 0]
    ys = np.concatenate([vis, extra]) if (vis.size or extra) else np.array([1e-8, 1.0])
    ymin, ymax = float(ys.min()), float(ys.max())
    if zoom and ymax < 30 * ymin:
        # A narrow range (e.g. around a minimum that is not reached): linear reads better.
        span = (ymax - ymin) or abs(ymax) or 1.0
        ax.set_ylim(ymin - 0.12 * span, ymax + 0.12 * span)
        ax.yaxis.set_major_formatter(ticker.ScalarFormatter(useOffset=False))
    else:
        ax.set_yscale("log")
        ax.set_ylim(ymin / 3.0, ymax * 3.0)
        ax.yaxis.set_major_locator(ticker.LogLocator(base=10, numticks=12))
        ax.yaxis.set_minor_locator(ticker.LogLocator(base=10, subs=np.arange(2, 10) * 0.1,
                                                     numticks=12))
        ax.yaxis.set_minor_formatter(ticker.NullFormatter())
    ax.set_xlim(lo, hi)
    if tol_line is not None and not (ax.get_ylim()[0] <= s.tol <= ax.get_ylim()[1]):
        handles.remove(tol_line)  # off this axis (a zoom far above the target)

    # Failed tasks (no φ) as crosses on the bottom edge.
    bad = ~ok & inside
    if bad.any():
        ax.plot(tau[bad], np.zeros(bad.sum()), "x", color="k", ms=7, mew=1.5, clip_on=False,
                zorder=6, transform=ax.get_xaxis_transform())
        handles.append(Line2D([], [], ls="", marker="x", color="k", ms=7, mew=1.5,
                              label="failed / no φ (%d)" % bad.sum()))

    mark = s.tau_star if s.reached else s.tau0
    if not zoom and math.isfinite(mark) and lo <= mark <= hi:
        ax.annotate("τ*" if s.reached else "τ0", xy=(mark, 1.0),
                    xycoords=("data", "axes fraction"), xytext=(3, -13),
                    textcoords="offset points", fontsize=10, fontweight="bold")
    ax.set_xlabel("final time τ [%s]" % unit)
    ax.set_ylabel("φ(τ) = distance to target")
    return handles


def zoom_range(s):
    """The τ range of the refinement rounds (with a margin), or None."""
    ref = (s.round > 0) & np.isfinite(s.tau)
    if not ref.any():
        return None
    lo, hi = float(s.tau[ref].min()), float(s.tau[ref].max())
    full = float(np.nanmax(s.tau) - np.nanmin(s.tau))
    width = hi - lo
    if width <= 0:
        width = max(full * 0.01, abs(lo) * 1e-3, 1e-9)
    if full > 0 and width > 0.5 * full:  # the refinement spans most of the sweep already
        return None
    return lo - 0.08 * width, hi + 0.08 * width


def plot_phi(s, out_dir, written):
    zr = zoom_range(s)
    if zr is None:
        fig = new_figure(9.5, 5.6)
        axes = [fig.add_subplot(1, 1, 1)]
    else:
        fig = new_figure(13.5, 5.8)
        gs = fig.add_gridspec(1, 2, width_ratios=[1.1, 1.0])
        axes = [fig.add_subplot(gs[0, 0]), fig.add_subplot(gs[0, 1])]

    fin = s.tau[np.isfinite(s.tau)]
    lo, hi = (float(fin.min()), float(fin.max())) if fin.size else (s.tau_min, s.tau_max)
    if not (math.isfinite(lo) and math.isfinite(hi)):
        lo, hi = 0.0, 1.0
    pad = 0.02 * (hi - lo) if hi > lo else 0.5
    handles = draw_phi(fig, axes[0], s, lo - pad, hi + pad, zoom=False)
    axes[0].set_title("all %d terminal problems" % s.tau.size)
    if zr is not None:
        axes[0].axvspan(zr[0], zr[1], color="#ffcc00", alpha=0.18, lw=0, zorder=0)
        zh = draw_phi(fig, axes[1], s, zr[0], zr[1], zoom=True)
        nvis = int(((s.tau >= zr[0]) & (s.tau <= zr[1])).sum())
        axes[1].set_title("zoom on the refinement (%d problems; yellow band on the left)"
                          % nvis)
        axes[1].xaxis.set_major_locator(ticker.MaxNLocator(nbins=6))
        axes[1].xaxis.set_major_formatter(ticker.ScalarFormatter(useOffset=False))
        axes[1].legend(handles=zh, loc="best")
    if handles:
        axes[0].legend(handles=handles, loc="best")
    if not s.tau.size:
        axes[0].set_title("no terminal problems in this file")

    if s.reached:
        verdict = "target reached, τ* = %s %s" % (fmt(s.tau_star, 7), s.time_unit)
    elif math.isfinite(s.tau0):
        verdict = "target not reached: nearest approach m0 = %s at τ0 = %s %s" % (
            fmt(s.phi_min, 4), fmt(s.tau0, 6), s.time_unit)
    else:
        verdict = "target not reached"
    suptitle(fig, s, "φ(τ); " + verdict)
    save(fig, out_dir, "phi.png", written)


# ---------------------------------------------------------------------------------------
# controls.png
# ---------------------------------------------------------------------------------------

def control_summary(s, c):
    parts = []
    st = s.switching_times[c] if c < len(s.switching_times) else None
    if st is not None:
        if st.size == 0:
            parts.append("no switch")
        else:
            shown = ", ".join(fmt(v, 4) for v in st[:6]) + (" …" if st.size > 6 else "")
            parts.append("%d switch%s at %s %s" % (st.size, "" if st.size == 1 else "es",
                                                    shown, s.time_unit))
    if math.isfinite(s.bang_fraction[c]):
        parts.append("%.1f%% of intervals on a bound" % (100 * s.bang_fraction[c]))
    if math.isfinite(s.sign_agreement[c]):
        parts.append("sign check %.1f%%" % (100 * s.sign_agreement[c]))
    return "; ".join(parts)


def draw_switches(ax, s, c, label=True):
    st = s.switching_times[c] if c < len(s.switching_times) else None
    if st is None or st.size == 0:
        return None
    lines = [ax.axvline(v, color=C_SWITCH, ls=":", lw=1.4, zorder=1,
                        label="switching time" if (label and k == 0) else None)
             for k, v in enumerate(st)]
    return lines[0]


def plot_controls(s, out_dir, written):
    edges = s.interval_edges()
    if s.u is None or edges is None or s.u.shape[0] != edges.size - 1:
        return False
    m = s.u.shape[1]
    fig = new_figure(11.0, 1.0 + 2.7 * m)
    axes = fig.subplots(m, 1, sharex=True, squeeze=False)[:, 0]
    for c, ax in enumerate(axes):
        name, unit = s.control_names[c], s.control_units[c]
        u = s.u[:, c]
        ax.step(edges, step_values(edges, u), where="post", color=C_MAIN, lw=1.4,
                label="optimal %s" % name, zorder=3)
        lo, hi = s.lower[c], s.upper[c]
        # Bounds in front of the control, so that they show where u sits on them.
        if math.isfinite(lo):
            ax.axhline(lo, color=C_BOUND, ls=(0, (4, 3)), lw=1.1, label="bounds", zorder=4)
        if math.isfinite(hi):
            ax.axhline(hi, color=C_BOUND, ls=(0, (4, 3)), lw=1.1,
                       label=None if math.isfinite(lo) else "bounds", zorder=4)
        draw_switches(ax, s, c)
        lim = padded_limits(lo, hi, u, pad=0.12)
        if lim:
            ax.set_ylim(*lim)
        ax.set_ylabel(label_with_unit(name, unit))
        summary = control_summary(s, c)
        ax.set_title("%s: %s" % (name, summary) if summary else name, loc="left")
        ax.set_xlim(edges[0], edges[-1])
        ax.legend(loc="upper left", bbox_to_anchor=(1.005, 1.0), borderaxespad=0.0)
    axes[-1].set_xlabel(s.time_label())
    suptitle(fig, s, "optimal control at τ = %s %s" % (fmt(s.tau_opt, 7), s.time_unit)
             + ("" if s.reached else " (τ0: target not reached)"))
    save(fig, out_dir, "controls.png", written)
    return True


# ---------------------------------------------------------------------------------------
# states.png
# ---------------------------------------------------------------------------------------

def grid_shape(k):
    if k <= 3:
        return k, 1
    return int(math.ceil(k / 2.0)), 2


def plot_states(s, out_dir, written):
    if s.x is None or s.t is None or s.x.shape[0] != s.t.size or s.t.size == 0:
        return False
    n = s.x.shape[1]
    rows, cols = grid_shape(n)
    fig = new_figure(6.2 * cols if cols > 1 else 10.0, 0.9 + 2.6 * rows)
    axes = fig.subplots(rows, cols, sharex=True, squeeze=False)
    flat = list(axes.ravel())
    for i in range(n):
        ax = flat[i]
        name, unit = s.state_names[i], s.state_units[i]
        ax.plot(s.t, s.x[:, i], color=C_MAIN, lw=1.5, label="x(t)", zorder=3)
        if math.isfinite(s.target[i]):
            ax.axhline(s.target[i], color=C_TARGET, ls="--", lw=1.2,
                       label="target %s" % fmt(s.target[i], 4), zorder=2)
        if math.isfinite(s.x0[i]):
            ax.plot([s.t[0]], [s.x0[i]], "o", ms=7, mfc="white", mec="k", mew=1.3,
                    label="x0 = %s" % fmt(s.x0[i], 4), zorder=5, clip_on=False)
        ax.plot([s.t[-1]], [s.x[-1, i]], "s", ms=5.5, color=C_MAIN, mec="k", mew=0.8,
                label="x(τ) = %s" % fmt(s.x[-1, i], 5), zorder=5, clip_on=False)
        ax.set_ylabel(label_with_unit(name, unit))
        ax.set_xlim(s.t[0], s.t[-1])
        lim = padded_limits(s.target[i], s.x0[i], s.x[:, i], pad=0.1)
        if lim:
            ax.set_ylim(*lim)
        ax.legend(loc="best", fontsize=7.5)
    for j in range(n, rows * cols):
        flat[j].set_visible(False)
    for ax in axes[-1, :]:
        ax.set_xlabel(s.time_label())
        ax.xaxis.set_tick_params(labelbottom=True)
    if rows * cols > n and rows > 1:  # the hidden cell's column: label the axis above it
        axes[-2, -1].set_xlabel(s.time_label())
        axes[-2, -1].xaxis.set_tick_params(labelbottom=True)
    suptitle(fig, s, "optimal trajectory at τ = %s %s" % (fmt(s.tau_opt, 7), s.time_unit))
    save(fig, out_dir, "states.png", written)
    return True


# ---------------------------------------------------------------------------------------
# costates.png
# ---------------------------------------------------------------------------------------

def mismatch_mask(s, c):
    """Intervals where u is on a bound but not the one σ selects (u = upper where σ < 0)."""
    if s.u is None or s.sigma is None or s.u.shape != s.sigma.shape:
        return None
    u, sg = s.u[:, c], s.sigma[:, c]
    lo, hi = s.lower[c], s.upper[c]
    if not (math.isfinite(lo) and math.isfinite(hi)) or hi <= lo:
        return None
    # The same rule as the engine's sign check (sweeps/optimal_trajectory.cpp): on a bound
    # within 1% of the range, judged where |σ| > 1e-3 max|σ|.
    rng = hi - lo
    at_hi, at_lo = u >= hi - 0.01 * rng, u <= lo + 0.01 * rng
    fin = np.abs(sg[np.isfinite(sg)])
    judged = np.abs(sg) > 1e-3 * (fin.max() if fin.size else 0.0)
    return judged & ((at_hi & (sg > 0)) | (at_lo & (sg < 0)))


def shade_mask(ax, edges, mask, **kw):
    """axvspan over runs of True in mask (one span per run); returns a handle or None."""
    h = None
    if mask is None or not mask.any():
        return None
    idx = np.flatnonzero(np.diff(np.concatenate([[0], mask.astype(int), [0]])))
    for a, b in zip(idx[0::2], idx[1::2]):
        span = ax.axvspan(edges[a], edges[b], lw=0, **kw)
        if h is None:
            h = span
            kw.pop("label", None)
    return h


def plot_costates(s, out_dir, written):
    edges = s.interval_edges()
    have_sigma = (s.sigma is not None and edges is not None
                  and s.sigma.shape[0] == edges.size - 1)
    have_psi = (s.psi is not None and s.t is not None and s.psi.shape[0] == s.t.size
                and s.t.size > 0)
    if not (have_sigma or have_psi):
        return False
    m = s.sigma.shape[1] if have_sigma else 0
    n = s.psi.shape[1] if have_psi else 0
    prow, pcol = (int(math.ceil(n / 2.0)), 2) if n > 1 else (n, 1)
    heights = [2.8] * m + [2.2] * prow
    fig = new_figure(12.0, 1.0 + sum(heights))
    gs = fig.add_gridspec(m + prow, pcol, height_ratios=heights)
    sig_axes = []
    for c in range(m):
        ax = fig.add_subplot(gs[c, :], sharex=sig_axes[0] if sig_axes else None)
        sig_axes.append(ax)
        name, unit = s.control_names[c], s.control_units[c]
        sg = s.sigma[:, c]
        handles = []
        # The control, light, on a twin axis behind σ.
        if s.u is not None and s.u.shape[0] == sg.size and c < s.u.shape[1]:
            tw = ax.twinx()
            tw.grid(False)
            hl, = tw.step(edges, step_values(edges, s.u[:, c]), where="post",
                          color="#ff7f0e", alpha=0.6, lw=1.3, label="control %s (right axis)"
                          % name)
            handles.append(hl)
            lim = padded_limits(s.lower[c], s.upper[c], s.u[:, c], pad=0.12)
            if lim:
                tw.set_ylim(*lim)
            tw.set_ylabel(label_with_unit(name, unit), color="#c05a00")
            tw.tick_params(axis="y", colors="#c05a00")
            ax.set_zorder(tw.get_zorder() + 1)  # σ in front of the twin axis
            ax.patch.set_visible(False)
        h, = ax.step(edges, step_values(edges, sg), where="post", color=C_MAIN, lw=1.5,
                     label="σ_%s = ∂H/∂%s" % (name, name), zorder=3)
        handles.insert(0, h)
        handles.append(ax.axhline(0.0, color="k", lw=0.9, label="σ = 0", zorder=2))
        mm = mismatch_mask(s, c)
        hm = shade_mask(ax, edges, mm, color=C_REFINE, alpha=0.16, zorder=1,
                        label="on the bound σ does not select")
        if hm is not None:
            handles.append(hm)
        hs = draw_switches(ax, s, c)
        if hs is not None:
            handles.append(hs)
        # Symmetric σ limits so that the zero line sits in the middle.
        fin = sg[np.isfinite(sg)]
        if fin.size:
            amax = float(np.max(np.abs(fin))) or 1.0
            ax.set_ylim(-1.12 * amax, 1.12 * amax)
        ax.set_ylabel("σ_%s" % name)
        ax.set_xlim(edges[0], edges[-1])
        agree = s.sign_agreement[c] if c < s.sign_agreement.size else float("nan")
        ax.set_title("switching function of %s (u = upper where σ < 0)%s" % (
            name, "; sign check %.1f%%" % (100 * agree) if math.isfinite(agree) else ""),
            loc="left")
        ax.legend(handles=handles, loc="upper left", bbox_to_anchor=(1.07, 1.0),
                  borderaxespad=0.0)
        ax.tick_params(labelbottom=True)
        ax.set_xlabel(s.time_label())

    psi_axes = []
    for i in range(n):
        r, col = m + i // pcol, i % pcol
        ax = fig.add_subplot(gs[r, col], sharex=psi_axes[0] if psi_axes else
                             (sig_axes[0] if sig_axes else None))
        psi_axes.append(ax)
        name = s.state_names[i]
        ax.plot(s.t, s.psi[:, i], color="#8c564b", lw=1.5)
        ax.axhline(0.0, color="k", lw=0.7)
        ax.set_ylabel(psi_label(name))
        ax.set_title("costate %s (of %s)" % (psi_label(name), name), loc="left")
        ax.set_xlim(s.t[0], s.t[-1])
        fin = s.psi[:, i][np.isfinite(s.psi[:, i])]
        if fin.size and np.ptp(fin) < 1e-12 * max(1.0, np.max(np.abs(fin))):
            # A constant costate: centre it so that it does not look like noise.
            v = float(fin[0])
            span = abs(v) if v != 0 else 1.0
            ax.set_ylim(v - span, v + span)
        last_row = (i + pcol >= n)
        if last_row:
            ax.set_xlabel(s.time_label())
    what = "switching functions and costates" if have_sigma and have_psi else (
        "switching functions" if have_sigma else "costates")
    suptitle(fig, s, "%s at τ = %s %s%s" % (what, fmt(s.tau_opt, 7), s.time_unit, s.costate_note))
    save(fig, out_dir, "costates.png", written)
    return True


# ---------------------------------------------------------------------------------------
# Identification files (kind = "identify")
# ---------------------------------------------------------------------------------------

C_BEST = "#d62728"     # the best optimum (and the best estimate)
C_FAILED = "#444444"
# Colours of the other optima (1, 2, …): tab10 without red; later optima share grey.
C_OPTIMA = ["#1f77b4", "#ff7f0e", "#2ca02c", "#9467bd", "#8c564b", "#e377c2", "#17becf",
            "#bcbd22"]
C_OTHER = "#9a9a9a"
COST_FLOOR = 1e-300    # non-positive costs are drawn here on the log axis
FIT_MARKERS = 60       # at most this many data markers per panel of fit.png


def true_parameters(spec, names):
    """The spec's [data.true_parameters] for `names` (NaN where not given), or None.

    Only files whose data were synthesised from known parameters have them; the spec is
    the TOML text in the root attribute `spec`.
    """
    if not spec:
        return None
    try:
        import tomllib
        doc = tomllib.loads(spec)
    except Exception:  # noqa: BLE001 - no tomllib (Python < 3.11) or odd text: no marks
        return None
    tp = doc.get("data", {}).get("true_parameters") if isinstance(doc, dict) else None
    if not isinstance(tp, dict):
        return None
    out = np.array([float(tp[n]) if isinstance(tp.get(n), (int, float)) else np.nan
                    for n in names])
    return out if np.isfinite(out).any() else None


class Identify:
    """Everything the identification figures need, with defaults for what is missing."""

    def __init__(self, f):
        a = f.attrs
        self.model = text(a["model"]) if "model" in a else "(unknown model)"
        self.time_unit = "yr" if self.model == "budworm" else "s"
        g = f.get("identify")
        if not isinstance(g, h5py.Group):
            raise InputError("no /identify group: not a complete attain identification file")
        ga = g.attrs
        self.cost = numeric(dataset(g, "cost", 1))
        self.estimates = numeric(dataset(g, "estimates", 2))
        if self.cost is None or self.estimates is None or \
                self.estimates.shape[0] != self.cost.size:
            raise InputError("/identify/cost or /identify/estimates is missing or malformed")
        S, q = self.estimates.shape
        self.S, self.q = S, q
        sid = numeric(dataset(g, "start_id", 1))
        self.start_id = sid.astype(int) if sid is not None and sid.size == S else np.arange(S)
        status = dataset(g, "status", 1)
        self.status = [text(v) for v in status] if status is not None and status.size == S \
            else ["ok"] * S
        opt = numeric(dataset(g, "optimum", 1))
        self.failed = np.array([st.startswith("failed") for st in self.status], dtype=bool)
        self.failed |= ~np.isfinite(self.cost)  # the engine writes inf (or NaN) for these
        if opt is not None and opt.size == S:
            opt = np.where(np.isfinite(opt), opt, -1).astype(int)
            self.failed |= opt < 0
        else:  # no optimum column: one optimum per distinct cost is too fine; best only
            fin = self.cost[~self.failed]
            best = fin.min() if fin.size else np.nan
            opt = np.where(self.cost <= best * (1 + 1e-3) + 1e-300, 0, 1)
        opt[self.failed] = -1
        self.optimum = opt
        self.stopped = np.array([st.startswith("stopped") for st in self.status], dtype=bool)

        self.names = texts(ga.get("parameter_names"), q, lambda i: "p%d" % (i + 1))
        self.scales = texts(ga.get("parameter_scales"), q, lambda i: "linear")
        self.lower = floats(ga.get("lower"), q)
        self.upper = floats(ga.get("upper"), q)
        self.rank = int(scalar(ga, "rank", -1))
        self.best_cost = scalar(ga, "best_cost")
        ok_cost = self.cost[~self.failed]
        if not math.isfinite(self.best_cost) and ok_cost.size:
            self.best_cost = float(ok_cost.min())
        bs = scalar(ga, "best_start")
        self.best = None  # row index of the best start
        if math.isfinite(bs):
            rows = np.flatnonzero(self.start_id == int(bs))
            self.best = int(rows[0]) if rows.size else None
        if self.best is None and ok_cost.size:
            self.best = int(np.flatnonzero(~self.failed)[np.argmin(ok_cost)])
        self.at_best = int((self.optimum == 0).sum())
        self.summary = text(ga["summary"]) if "summary" in ga else ""
        self.truth = true_parameters(text(a["spec"]) if "spec" in a else "", self.names)

        d = g.get("data")
        self.t_data = numeric(dataset(d, "t", 1)) if isinstance(d, h5py.Group) else None
        self.y_data = numeric(dataset(d, "y", 2)) if isinstance(d, h5py.Group) else None
        fit = g.get("fit")
        self.fit = fit if isinstance(fit, h5py.Group) else None
        self.t_fit = self.x_fit = self.x_at_data = None
        if self.fit is not None:
            self.t_fit = numeric(dataset(fit, "t", 1))
            self.x_fit = numeric(dataset(fit, "x", 2))
            self.x_at_data = numeric(dataset(fit, "x_at_data", 2))
        n = len(np.atleast_1d(a["state_names"])) if "state_names" in a else 0
        for arr in (self.y_data, self.x_fit):
            if arr is not None and arr.ndim == 2:
                n = max(n, arr.shape[1])
        self.n = n
        self.state_names = texts(a.get("state_names"), n, lambda i: "x%d" % (i + 1))
        self.state_units = texts(a.get("state_units"), n, lambda i: "")

    def headline(self):
        """'N starts, k at the best cost, rank r of q' (for the titles)."""
        parts = ["%d start%s" % (self.S, "" if self.S == 1 else "s"),
                 "%d at the best cost" % self.at_best]
        if self.rank >= 0:
            parts.append("rank %d of %d" % (self.rank, self.q))
        return ", ".join(parts)

    def failed_note(self):
        """One line about the failed starts (with the most common reason), or ""."""
        k = int(self.failed.sum())
        if not k:
            return ""
        reasons = {}
        for st, bad in zip(self.status, self.failed):
            if bad:
                # "failed: CVODES: CV_TOO_MUCH_WORK at t = 0.53" -> "CVODES: CV_TOO_MUCH_WORK"
                r = re.sub(r"\s+at t = \S+$", "", st.split(":", 1)[1].strip()
                           if st.startswith("failed") else "no finite cost")
                reasons[r] = reasons.get(r, 0) + 1
        top = sorted(reasons.items(), key=lambda kv: -kv[1])[0]
        more = "" if len(reasons) == 1 else "; %d other reason%s" % (
            len(reasons) - 1, "" if len(reasons) == 2 else "s")
        return "%d of %d starts failed (%d× %s%s)" % (k, self.S, top[1], top[0], more)


def id_suptitle(fig, s, what):
    fig.suptitle("%s — %s" % (s.model, what), fontsize=12, fontweight="bold")


def unit_label(name, unit):
    """Like label_with_unit, but a dimensionless unit ("1", "-") is left out."""
    return label_with_unit(name, "" if unit.strip() in ("1", "-", "—") else unit)


def optimum_colour(k):
    if k == 0:
        return C_BEST
    return C_OPTIMA[k - 1] if k - 1 < len(C_OPTIMA) else C_OTHER


# waterfall.png -------------------------------------------------------------------------

def plot_waterfall(s, out_dir, written):
    fig = new_figure(11.0, 5.8)
    ax = fig.add_subplot(1, 1, 1)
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
    id_suptitle(fig, s, "waterfall: " + s.headline())
    save(fig, out_dir, "waterfall.png", written)
    return True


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


def identifiability_text(s, width):
    """The summary's identifiability part (not the per-parameter spread), wrapped."""
    import textwrap
    lines = []
    for ln in s.summary.splitlines():
        if ln.startswith("Spread across"):
            break
        if ln.strip():
            lines += textwrap.wrap(ln, width=width, subsequent_indent="   ") or [""]
    return "\n".join(lines)


def plot_estimates(s, out_dir, written):
    sel = np.flatnonzero(s.optimum == 0)
    if not sel.size:
        return False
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
    id_suptitle(fig, s, "estimates of the %d start%s at the best optimum (J ≈ %s)%s" % (
        sel.size, "" if sel.size == 1 else "s", fmt(s.best_cost, 3), note))
    save(fig, out_dir, "estimates.png", written)
    return True


# fit.png -------------------------------------------------------------------------------

def plot_fit(s, out_dir, written):
    t, x = s.t_fit, s.x_fit
    if t is None or x is None or x.ndim != 2 or x.shape[0] != t.size or t.size == 0:
        return False
    n = x.shape[1]
    td, yd = s.t_data, s.y_data
    have_data = td is not None and yd is not None and yd.ndim == 2 and yd.shape[0] == td.size
    xd = s.x_at_data
    rows, cols = grid_shape(n)
    fig = new_figure(6.2 * cols if cols > 1 else 10.0, 0.9 + 2.6 * rows)
    axes = fig.subplots(rows, cols, sharex=True, squeeze=False)
    flat = list(axes.ravel())
    for i in range(n):
        ax = flat[i]
        name, unit = s.state_names[i], s.state_units[i]
        ax.plot(t, x[:, i], color=C_MAIN, lw=1.5, zorder=3, label="fit at the best estimate")
        title = name
        if have_data and i < yd.shape[1]:
            ok = np.isfinite(td) & np.isfinite(yd[:, i])
            idx = np.flatnonzero(ok)
            if idx.size:
                step = int(math.ceil(idx.size / float(FIT_MARKERS)))
                shown = idx[::step]
                label = "data (%d samples)" % idx.size if step == 1 else \
                    "data (every %s of %d samples)" % (
                        {2: "2nd", 3: "3rd"}.get(step, "%dth" % step), idx.size)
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
        ax.set_xlim(min(t[0], td[0]) if have_data and td.size else t[0],
                    max(t[-1], td[-1]) if have_data and td.size else t[-1])
        ax.legend(loc="best", fontsize=7.5)
    for j in range(n, rows * cols):
        flat[j].set_visible(False)
    xlabel = "time t [%s]" % s.time_unit
    for ax in axes[-1, :]:
        ax.set_xlabel(xlabel)
        ax.xaxis.set_tick_params(labelbottom=True)
    if rows * cols > n and rows > 1:
        axes[-2, -1].set_xlabel(xlabel)
        axes[-2, -1].xaxis.set_tick_params(labelbottom=True)
    start = ""
    if s.fit is not None and "start" in s.fit.attrs:
        start = "start %d, " % int(scalar(s.fit.attrs, "start"))
    elif s.best is not None:
        start = "start %d, " % s.start_id[s.best]
    id_suptitle(fig, s, "fit at the best estimate (%sJ = %s) against the data" % (
        start, fmt(s.best_cost, 4)))
    save(fig, out_dir, "fit.png", written)
    return True


def plot_identify(s, path, out_dir, written):
    plot_waterfall(s, out_dir, written)
    if not plot_estimates(s, out_dir, written):
        print("attain plot: skipped estimates.png (no start reached the best optimum)")
    if s.fit is None:
        print("attain plot: no /identify/fit in %s: skipped fit.png" % path)
    elif not plot_fit(s, out_dir, written):
        print("attain plot: skipped fit.png (its data are missing)")
    note = s.failed_note()
    if note:
        print("attain plot: " + note)


# ---------------------------------------------------------------------------------------

def main(argv=None):
    p = Parser(prog="attain plot",
               description="Plot an attain sweep or identification results file (HDF5) "
                           "as PNG figures.")
    p.add_argument("input", help="results file written by `attain sweep` or "
                                 "`attain identify` (HDF5)")
    p.add_argument("-o", "--output", required=True, help="directory for the PNG files")
    args = p.parse_args(argv)

    if not os.path.isfile(args.input):
        fail("cannot read %s: no such file" % args.input, 2)
    try:
        s, f = load(args.input)
    except InputError as e:
        fail(e, 2)
    try:
        os.makedirs(args.output, exist_ok=True)
    except OSError as e:
        f.close()
        fail("cannot create the output directory %s: %s" % (args.output, e.strerror), 1)

    written = []
    try:
        with f:
            if isinstance(s, Identify):
                plot_identify(s, args.input, args.output, written)
            else:
                plot_sweep(s, args, written)
    except Exception as e:  # noqa: BLE001 - report, never a traceback for the user
        fail("plotting failed: %s: %s" % (type(e).__name__, e), 1)
    for path in written:
        print(path)
    return 0


def plot_sweep(s, args, written):
    plot_phi(s, args.output, written)
    if s.optimal is None:
        print("attain plot: no /sweep/optimal in %s: only phi.png" % args.input)
        return
    for name, fn, view in (("controls.png", plot_controls, s),
                           ("states.png", plot_states, s),
                           ("costates.png", plot_costates, s.costate_view())):
        if not fn(view, args.output, written):
            print("attain plot: skipped %s (its data are missing)" % name)


if __name__ == "__main__":
    sys.exit(main())
