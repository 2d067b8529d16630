"""Figures of a sweep file (readers.Sweep): φ(τ), controls, states, costates.

Each figure function draws on the figure or axes it is given, or makes its own:
    phi_figure(sweep, fig=None) -> Figure       φ(τ), plus a zoom on the refinement
    controls_figure(sweep, fig=None) -> Figure  one panel per control
    states_figure(sweep, fig=None) -> Figure    one panel per state
    costates_figure(sweep, fig=None) -> Figure  switching functions and costates
and the single panels they are made of take ax=None and return the Axes:
    phi_axes, control_axes, state_axes, switching_axes, costate_axes.
A figure whose data the sweep lacks raises style.MissingData before drawing anything.
"""

import math

import numpy as np
from matplotlib import ticker
from matplotlib.lines import Line2D

from .style import (C_BOUND, C_CONTROL_TWIN, C_CONTROL_TWIN_TEXT, C_COSTATE, C_MAIN,
                    C_REFINE, C_STAR, C_SWITCH, C_TARGET, MissingData, fmt, grid_shape,
                    label_bottom_row, label_with_unit, new_figure, own_axes, padded_limits,
                    panel_grid_size, psi_label, step_values, suptitle)

PHI_FLOOR = 1e-16  # non-positive phi is drawn here on the log axis (never happens in practice)


# ---------------------------------------------------------------------------------------
# phi.png
# ---------------------------------------------------------------------------------------

def positive_phi(phi):
    """phi for a log axis: NaN stays NaN (not drawn), non-positive goes to PHI_FLOOR."""
    p = np.array(phi, dtype=float)
    p[np.isfinite(p) & (p <= 0)] = PHI_FLOOR
    return p


def intervals_note(sweep, mask):
    """", N = 100" when the selected tasks share one control grid, else ""."""
    iv = sweep.intervals[mask]
    iv = iv[np.isfinite(iv)]
    if iv.size and np.all(iv == iv[0]):
        return ", N = %d" % int(iv[0])
    return ""


def sweep_tau_range(sweep):
    """The τ range of all tasks with a 2 % margin (the overview's x range)."""
    fin = sweep.tau[np.isfinite(sweep.tau)]
    lo, hi = (float(fin.min()), float(fin.max())) if fin.size else (sweep.tau_min,
                                                                    sweep.tau_max)
    if not (math.isfinite(lo) and math.isfinite(hi)):
        lo, hi = 0.0, 1.0
    pad = 0.02 * (hi - lo) if hi > lo else 0.5
    return lo - pad, hi + pad


def zoom_range(sweep):
    """The τ range of the refinement rounds (with a margin), or None."""
    ref = (sweep.round > 0) & np.isfinite(sweep.tau)
    if not ref.any():
        return None
    lo, hi = float(sweep.tau[ref].min()), float(sweep.tau[ref].max())
    full = float(np.nanmax(sweep.tau) - np.nanmin(sweep.tau))
    width = hi - lo
    if width <= 0:
        width = max(full * 0.01, abs(lo) * 1e-3, 1e-9)
    if full > 0 and width > 0.5 * full:  # the refinement spans most of the sweep already
        return None
    return lo - 0.08 * width, hi + 0.08 * width


def phi_axes(sweep, ax=None, tau_range=None, zoom=False):
    """φ(τ) on ax for τ in tau_range (default: all tasks) -> Axes.

    zoom: the view of the refinement (rounds coloured, final bracket shaded, linear y
    axis over a narrow range); else the overview (tolerance and m0 always in range).
    """
    ax, _ = own_axes(ax, 9.5, 5.6)
    fig = ax.figure
    lo, hi = tau_range if tau_range is not None else sweep_tau_range(sweep)
    s = sweep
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
        if math.isfinite(s.polished_tau):  # /sweep/polished: independent of N and the tolerance
            handles.append(ax.axvline(s.polished_tau, color=C_STAR, lw=1.1, ls="--", zorder=5,
                                      label="polished τ* = %.9f %s" % (s.polished_tau, unit)))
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
    if zoom:
        ax.xaxis.set_major_locator(ticker.MaxNLocator(nbins=6))
        ax.xaxis.set_major_formatter(ticker.ScalarFormatter(useOffset=False))
    if handles:
        ax.legend(handles=handles, loc="best")
    return ax


def phi_verdict(sweep):
    s = sweep
    if s.reached:
        return "target reached, τ* = %s %s" % (fmt(s.tau_star, 7), s.time_unit)
    if math.isfinite(s.tau0):
        return "target not reached: nearest approach m0 = %s at τ0 = %s %s" % (
            fmt(s.phi_min, 4), fmt(s.tau0, 6), s.time_unit)
    return "target not reached"


def phi_figure(sweep, fig=None):
    """φ(τ) over the grid and the refinement rounds -> Figure (multi-panel).

    One panel of all terminal problems, and a second one zooming on the refinement when
    it covers less than half the sweep (its range shaded yellow in the first).
    """
    zr = zoom_range(sweep)
    if fig is None:
        fig = new_figure(9.5, 5.6) if zr is None else new_figure(13.5, 5.8)
    if zr is None:
        axes = [fig.add_subplot(1, 1, 1)]
    else:
        gs = fig.add_gridspec(1, 2, width_ratios=[1.1, 1.0])
        axes = [fig.add_subplot(gs[0, 0]), fig.add_subplot(gs[0, 1])]

    phi_axes(sweep, axes[0], sweep_tau_range(sweep), zoom=False)
    axes[0].set_title("all %d terminal problems" % sweep.tau.size)
    if zr is not None:
        axes[0].axvspan(zr[0], zr[1], color="#ffcc00", alpha=0.18, lw=0, zorder=0)
        phi_axes(sweep, axes[1], zr, zoom=True)
        nvis = int(((sweep.tau >= zr[0]) & (sweep.tau <= zr[1])).sum())
        axes[1].set_title("zoom on the refinement (%d problems; yellow band on the left)"
                          % nvis)
    if not sweep.tau.size:
        axes[0].set_title("no terminal problems in this file")
    suptitle(fig, sweep, "φ(τ); " + phi_verdict(sweep))
    return fig


# ---------------------------------------------------------------------------------------
# controls.png
# ---------------------------------------------------------------------------------------

def control_summary(sweep, trajectory, c):
    """"2 switches at …; 98.0% of intervals on a bound; sign check 100.0%" for control c."""
    parts = []
    st = trajectory.switches(c)
    if st is not None:
        if st.size == 0:
            parts.append("no switch")
        else:
            shown = ", ".join(fmt(v, 4) for v in st[:6]) + (" …" if st.size > 6 else "")
            parts.append("%d switch%s at %s %s" % (st.size, "" if st.size == 1 else "es",
                                                    shown, sweep.time_unit))
    if c < trajectory.bang_fraction.size and math.isfinite(trajectory.bang_fraction[c]):
        parts.append("%.1f%% of intervals on a bound" % (100 * trajectory.bang_fraction[c]))
    if c < trajectory.sign_agreement.size and math.isfinite(trajectory.sign_agreement[c]):
        parts.append("sign check %.1f%%" % (100 * trajectory.sign_agreement[c]))
    return "; ".join(parts)


def draw_switches(ax, trajectory, c, label=True):
    """Dotted lines at control c's switching times; returns the first (or None)."""
    st = trajectory.switches(c)
    if st is None or st.size == 0:
        return None
    lines = [ax.axvline(v, color=C_SWITCH, ls=":", lw=1.4, zorder=1,
                        label="switching time" if (label and k == 0) else None)
             for k, v in enumerate(st)]
    return lines[0]


def controls_ready(trajectory):
    """(edges, u) of the trajectory's control, or MissingData."""
    edges = trajectory.interval_edges() if trajectory is not None else None
    if trajectory is None or trajectory.u is None or edges is None or \
            trajectory.u.shape[0] != edges.size - 1:
        raise MissingData("no optimal control")
    return edges, trajectory.u


def control_axes(sweep, c, ax=None):
    """The optimal control c as steps, its bounds and switching times -> Axes."""
    edges, u_all = controls_ready(sweep.optimal)
    ax, own = own_axes(ax, 11.0, 3.7)
    name, unit = sweep.control_names[c], sweep.control_units[c]
    u = u_all[:, c]
    ax.step(edges, step_values(edges, u), where="post", color=C_MAIN, lw=1.4,
            label="optimal %s" % name, zorder=3)
    lo, hi = sweep.lower[c], sweep.upper[c]
    # Bounds in front of the control, so that they show where u sits on them.
    if math.isfinite(lo):
        ax.axhline(lo, color=C_BOUND, ls=(0, (4, 3)), lw=1.1, label="bounds", zorder=4)
    if math.isfinite(hi):
        ax.axhline(hi, color=C_BOUND, ls=(0, (4, 3)), lw=1.1,
                   label=None if math.isfinite(lo) else "bounds", zorder=4)
    draw_switches(ax, sweep.optimal, c)
    # The polished switching times (/sweep/polished) against the grid's.
    if sweep.polished_switches is not None and c < len(sweep.polished_switches):
        for k, v in enumerate(sweep.polished_switches[c]):
            ax.axvline(v, color=C_STAR, ls="-", lw=0.9, zorder=2,
                       label="polished switching time" if k == 0 else None)
    lim = padded_limits(lo, hi, u, pad=0.12)
    if lim:
        ax.set_ylim(*lim)
    ax.set_ylabel(label_with_unit(name, unit))
    summary = control_summary(sweep, sweep.optimal, c)
    ax.set_title("%s: %s" % (name, summary) if summary else name, loc="left")
    ax.set_xlim(edges[0], edges[-1])
    ax.legend(loc="upper left", bbox_to_anchor=(1.005, 1.0), borderaxespad=0.0)
    if own:
        ax.set_xlabel(sweep.time_label())
    return ax


def controls_figure(sweep, fig=None):
    """The optimal control, one panel per control -> Figure (multi-panel)."""
    _, u = controls_ready(sweep.optimal)
    m = u.shape[1]
    if fig is None:
        fig = new_figure(11.0, 1.0 + 2.7 * m)
    axes = fig.subplots(m, 1, sharex=True, squeeze=False)[:, 0]
    for c, ax in enumerate(axes):
        control_axes(sweep, c, ax)
    axes[-1].set_xlabel(sweep.time_label())
    suptitle(fig, sweep, "optimal control at τ = %s %s" % (fmt(sweep.tau_opt, 7),
                                                          sweep.time_unit)
             + ("" if sweep.reached else " (τ0: target not reached)")
             + ("; polished τ* = %.9f %s" % (sweep.polished_tau, sweep.time_unit)
                if math.isfinite(sweep.polished_tau) else ""))
    return fig


# ---------------------------------------------------------------------------------------
# states.png
# ---------------------------------------------------------------------------------------

def states_ready(trajectory):
    if trajectory is None or trajectory.x is None or trajectory.t is None or \
            trajectory.x.shape[0] != trajectory.t.size or trajectory.t.size == 0:
        raise MissingData("no optimal trajectory")
    return trajectory.t, trajectory.x


def state_axes(sweep, i, ax=None):
    """State i along the optimal trajectory, x0 and the target -> Axes."""
    t, x = states_ready(sweep.optimal)
    ax, own = own_axes(ax, 10.0, 3.5)
    name, unit = sweep.state_names[i], sweep.state_units[i]
    target, x0 = sweep.target[i], sweep.x0[i]
    ax.plot(t, x[:, i], color=C_MAIN, lw=1.5, label="x(t)", zorder=3)
    if math.isfinite(target):
        ax.axhline(target, color=C_TARGET, ls="--", lw=1.2,
                   label="target %s" % fmt(target, 4), zorder=2)
    if math.isfinite(x0):
        ax.plot([t[0]], [x0], "o", ms=7, mfc="white", mec="k", mew=1.3,
                label="x0 = %s" % fmt(x0, 4), zorder=5, clip_on=False)
    ax.plot([t[-1]], [x[-1, i]], "s", ms=5.5, color=C_MAIN, mec="k", mew=0.8,
            label="x(τ) = %s" % fmt(x[-1, i], 5), zorder=5, clip_on=False)
    ax.set_ylabel(label_with_unit(name, unit))
    ax.set_xlim(t[0], t[-1])
    lim = padded_limits(target, x0, x[:, i], pad=0.1)
    if lim:
        ax.set_ylim(*lim)
    ax.legend(loc="best", fontsize=7.5)
    if own:
        ax.set_xlabel(sweep.time_label())
    return ax


def states_figure(sweep, fig=None):
    """The optimal trajectory, one panel per state -> Figure (multi-panel)."""
    _, x = states_ready(sweep.optimal)
    n = x.shape[1]
    rows, cols = grid_shape(n)
    if fig is None:
        fig = new_figure(*panel_grid_size(n))
    axes = fig.subplots(rows, cols, sharex=True, squeeze=False)
    flat = list(axes.ravel())
    for i in range(n):
        state_axes(sweep, i, flat[i])
    label_bottom_row(axes, n, sweep.time_label())
    suptitle(fig, sweep, "optimal trajectory at τ = %s %s" % (fmt(sweep.tau_opt, 7),
                                                             sweep.time_unit))
    return fig


# ---------------------------------------------------------------------------------------
# costates.png
# ---------------------------------------------------------------------------------------

def mismatch_mask(sweep, trajectory, c):
    """Intervals where u is on a bound but not the one σ selects (u = upper where σ < 0)."""
    u_all, sigma = trajectory.u, trajectory.switching_function
    if u_all is None or sigma is None or u_all.shape != sigma.shape:
        return None
    u, sg = u_all[:, c], sigma[:, c]
    lo, hi = sweep.lower[c], sweep.upper[c]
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


def costate_view(sweep):
    """(trajectory, τ, note, has σ, has ψ) for the costate figure, or MissingData."""
    trajectory, note = sweep.costate_trajectory()
    if trajectory is None:
        raise MissingData("no optimal trajectory")
    tau = sweep.tau_opt if trajectory is sweep.optimal else trajectory.tau
    edges = trajectory.interval_edges()
    sigma, psi, t = trajectory.switching_function, trajectory.psi, trajectory.t
    have_sigma = sigma is not None and edges is not None and sigma.shape[0] == edges.size - 1
    have_psi = psi is not None and t is not None and psi.shape[0] == t.size and t.size > 0
    if not (have_sigma or have_psi):
        raise MissingData("no switching function and no costate")
    return trajectory, tau, note, have_sigma, have_psi


def switching_axes(sweep, c, ax=None):
    """The switching function σ of control c, with the control on a twin axis -> Axes.

    Shaded: intervals on the bound σ does not select. Drawn from /sweep/optimal_below
    when the file has it (see Sweep.costate_trajectory).
    """
    traj, _, _, have_sigma, _ = costate_view(sweep)
    if not have_sigma:
        raise MissingData("no switching function")
    ax, _ = own_axes(ax, 12.0, 3.8)
    edges = traj.interval_edges()
    name, unit = sweep.control_names[c], sweep.control_units[c]
    sg = traj.switching_function[:, c]
    handles = []
    # The control, light, on a twin axis behind σ.
    if traj.u is not None and traj.u.shape[0] == sg.size and c < traj.u.shape[1]:
        tw = ax.twinx()
        tw.grid(False)
        hl, = tw.step(edges, step_values(edges, traj.u[:, c]), where="post",
                      color=C_CONTROL_TWIN, alpha=0.6, lw=1.3,
                      label="control %s (right axis)" % name)
        handles.append(hl)
        lim = padded_limits(sweep.lower[c], sweep.upper[c], traj.u[:, c], pad=0.12)
        if lim:
            tw.set_ylim(*lim)
        tw.set_ylabel(label_with_unit(name, unit), color=C_CONTROL_TWIN_TEXT)
        tw.tick_params(axis="y", colors=C_CONTROL_TWIN_TEXT)
        ax.set_zorder(tw.get_zorder() + 1)  # σ in front of the twin axis
        ax.patch.set_visible(False)
    h, = ax.step(edges, step_values(edges, sg), where="post", color=C_MAIN, lw=1.5,
                 label="σ_%s = ∂H/∂%s" % (name, name), zorder=3)
    handles.insert(0, h)
    handles.append(ax.axhline(0.0, color="k", lw=0.9, label="σ = 0", zorder=2))
    hm = shade_mask(ax, edges, mismatch_mask(sweep, traj, c), color=C_REFINE, alpha=0.16,
                    zorder=1, label="on the bound σ does not select")
    if hm is not None:
        handles.append(hm)
    hs = draw_switches(ax, traj, c)
    if hs is not None:
        handles.append(hs)
    # Symmetric σ limits so that the zero line sits in the middle.
    fin = sg[np.isfinite(sg)]
    if fin.size:
        amax = float(np.max(np.abs(fin))) or 1.0
        ax.set_ylim(-1.12 * amax, 1.12 * amax)
    ax.set_ylabel("σ_%s" % name)
    ax.set_xlim(edges[0], edges[-1])
    agree = traj.sign_agreement[c] if c < traj.sign_agreement.size else float("nan")
    ax.set_title("switching function of %s (u = upper where σ < 0)%s" % (
        name, "; sign check %.1f%%" % (100 * agree) if math.isfinite(agree) else ""),
        loc="left")
    ax.legend(handles=handles, loc="upper left", bbox_to_anchor=(1.07, 1.0),
              borderaxespad=0.0)
    ax.tick_params(labelbottom=True)
    ax.set_xlabel(sweep.time_label())
    return ax


def costate_axes(sweep, i, ax=None):
    """The costate ψ of state i -> Axes (from the same trajectory as switching_axes)."""
    traj, _, _, _, have_psi = costate_view(sweep)
    if not have_psi:
        raise MissingData("no costate")
    ax, own = own_axes(ax, 6.0, 3.2)
    name = sweep.state_names[i]
    psi = traj.psi[:, i]
    ax.plot(traj.t, psi, color=C_COSTATE, lw=1.5)
    ax.axhline(0.0, color="k", lw=0.7)
    ax.set_ylabel(psi_label(name))
    ax.set_title("costate %s (of %s)" % (psi_label(name), name), loc="left")
    ax.set_xlim(traj.t[0], traj.t[-1])
    fin = psi[np.isfinite(psi)]
    if fin.size and np.ptp(fin) < 1e-12 * max(1.0, np.max(np.abs(fin))):
        # A constant costate: centre it so that it does not look like noise.
        v = float(fin[0])
        span = abs(v) if v != 0 else 1.0
        ax.set_ylim(v - span, v + span)
    if own:
        ax.set_xlabel(sweep.time_label())
    return ax


def costates_figure(sweep, fig=None):
    """The switching function per control (control on a twin axis) and every costate ψ
    -> Figure (multi-panel), at /sweep/optimal_below when present, else /sweep/optimal."""
    traj, tau, note, have_sigma, have_psi = costate_view(sweep)
    m = traj.switching_function.shape[1] if have_sigma else 0
    n = traj.psi.shape[1] if have_psi else 0
    prow, pcol = (int(math.ceil(n / 2.0)), 2) if n > 1 else (n, 1)
    heights = [2.8] * m + [2.2] * prow
    if fig is None:
        fig = new_figure(12.0, 1.0 + sum(heights))
    gs = fig.add_gridspec(m + prow, pcol, height_ratios=heights)
    sig_axes = []
    for c in range(m):
        ax = fig.add_subplot(gs[c, :], sharex=sig_axes[0] if sig_axes else None)
        sig_axes.append(ax)
        switching_axes(sweep, c, ax)
    psi_axes = []
    for i in range(n):
        r, col = m + i // pcol, i % pcol
        ax = fig.add_subplot(gs[r, col], sharex=psi_axes[0] if psi_axes else
                             (sig_axes[0] if sig_axes else None))
        psi_axes.append(ax)
        costate_axes(sweep, i, ax)
        if i + pcol >= n:  # the last row
            ax.set_xlabel(sweep.time_label())
    what = "switching functions and costates" if have_sigma and have_psi else (
        "switching functions" if have_sigma else "costates")
    suptitle(fig, sweep, "%s at τ = %s %s%s" % (what, fmt(tau, 7), sweep.time_unit, note))
    return fig
