"""The figures' common look: sizes, colours, number and unit labels, saving.

Importing this module sets matplotlib's rcParams to the house style (as the single
script did), so that every figure of the package looks the same however it is made.
"""

import errno
import math
import os
import re

import matplotlib
import numpy as np
from matplotlib.figure import Figure

DPI = 110

# Colours (matplotlib's tab10) used consistently across the figures.
C_MAIN = "#1f77b4"
C_REFINE = "#d62728"
C_TARGET = "#2ca02c"
C_BOUND = "#7f7f7f"
C_SWITCH = "#9467bd"
C_STAR = "#000000"
C_CONTROL_TWIN = "#ff7f0e"   # the control behind a switching function
C_CONTROL_TWIN_TEXT = "#c05a00"
C_COSTATE = "#8c564b"
# Identification figures.
C_BEST = "#d62728"     # the best optimum (and the best estimate)
C_FAILED = "#444444"
# Colours of the other optima (1, 2, …): tab10 without red; later optima share grey.
C_OPTIMA = ["#1f77b4", "#ff7f0e", "#2ca02c", "#9467bd", "#8c564b", "#e377c2", "#17becf",
            "#bcbd22"]
C_OTHER = "#9a9a9a"

HOUSE_STYLE = {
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
}
matplotlib.rcParams.update(HOUSE_STYLE)


class MissingData(Exception):
    """A figure's data are not in the result (the figure is skipped, not an error)."""


# ---------------------------------------------------------------------------------------
# Figures
# ---------------------------------------------------------------------------------------

def new_figure(width, height):
    """A figure (inches) with the constrained layout and the house's gaps."""
    fig = Figure(figsize=(width, height), layout="constrained")
    fig.get_layout_engine().set(h_pad=0.06, w_pad=0.06, hspace=0.04, wspace=0.04)
    return fig


def own_axes(ax, width, height):
    """ax, or the single axes of a new figure of width x height when ax is None."""
    if ax is not None:
        return ax, False
    return new_figure(width, height).add_subplot(1, 1, 1), True


def suptitle(fig, result, what):
    """The figure's title: "model — what"."""
    fig.suptitle("%s — %s" % (result.model, what), fontsize=12, fontweight="bold")


def grid_shape(k):
    """(rows, columns) for k panels: one column up to 3, else two."""
    if k <= 3:
        return k, 1
    return int(math.ceil(k / 2.0)), 2


def panel_grid_size(k):
    """Figure size (inches) for k time-series panels laid out by grid_shape."""
    rows, cols = grid_shape(k)
    return (6.2 * cols if cols > 1 else 10.0), 0.9 + 2.6 * rows


def label_bottom_row(axes, count, xlabel):
    """x labels (and tick labels) under the last panel of every column of a shared grid."""
    rows, cols = axes.shape
    flat = list(axes.ravel())
    for j in range(count, rows * cols):
        flat[j].set_visible(False)
    for ax in axes[-1, :]:
        ax.set_xlabel(xlabel)
        ax.xaxis.set_tick_params(labelbottom=True)
    if rows * cols > count and rows > 1:  # the hidden cell's column: label the axis above
        axes[-2, -1].set_xlabel(xlabel)
        axes[-2, -1].xaxis.set_tick_params(labelbottom=True)


class LinkRefused(Exception):
    """A figure's path is a symbolic link: no figure is written through one."""


def save(fig, out_dir, name, format="png", dpi=None):
    """Write fig as out_dir/name (PNG, SVG or PDF; dpi for a PNG, default DPI); returns
    the path. A symbolic link there is
    refused (LinkRefused), its target untouched; O_NOFOLLOW, so a link planted after
    the check is not followed either."""
    path = os.path.join(out_dir, name)
    if os.path.islink(path):
        raise LinkRefused("%s is a symbolic link: attain writes no figure through a link (its target "
                          "is left as it is); remove the link, or plot elsewhere" % path)
    try:
        fd = os.open(path, os.O_WRONLY | os.O_CREAT | os.O_TRUNC | os.O_NOFOLLOW | os.O_CLOEXEC, 0o644)
    except OSError as e:
        if e.errno == errno.ELOOP:
            raise LinkRefused("%s is a symbolic link: attain writes no figure through a link" % path) from e
        raise
    with os.fdopen(fd, "wb") as f:
        fig.savefig(f, dpi=dpi or DPI, format=format)
    return path


# ---------------------------------------------------------------------------------------
# Numbers and labels
# ---------------------------------------------------------------------------------------

def fmt(v, digits=6):
    return ("%%.%dg" % digits) % v


def pretty_unit(unit):
    return unit.replace("^-1", "⁻¹").replace("^2", "²").replace("^3", "³")


def label_with_unit(name, unit):
    return "%s [%s]" % (name, pretty_unit(unit)) if unit else name


def unit_label(name, unit):
    """Like label_with_unit, but a dimensionless unit ("1", "-") is left out."""
    return label_with_unit(name, "" if unit.strip() in ("1", "-", "—") else unit)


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
