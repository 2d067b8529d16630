"""Read an attain results file (HDF5) into plain objects: Sweep, ParameterSweep, Identify,
Profile.

Everything the figures use is read while the file is open, and the file is closed again:
the objects hold numpy arrays, lists of str and numbers only, so that a figure can be
drawn from a result read from any file (or built in memory) without HDF5 at hand. The
layouts are in docs/results.md.

A group's attributes are read through layout.Attributes, by the names the group's
`attributes` table lists (a name it does not list raises LayoutError); enumerations
(stop reasons, interval ends) through the names the file gives their codes. What a file
from an older attain lacks, and what the readers take instead, is in legacy.py.

The per-row columns of /sweep, /identify, /policy, /policy/tasks and /profile are read by
the group's `columns` table when the file has one (fields name, type, width, description;
every listed name is a dataset of that group with one row per task, grid point or profile
point), else by the datasets' names (files written before the table). The table's one
"ragged" column, `trace` (one entry per iterate of every task, with `trace_offsets`
saying which entries are whose), is read into a Trace, or None for files without it.
"""

import math
import re
from dataclasses import dataclass, field
from typing import List, Optional

import h5py
import numpy as np

from . import legacy
from .layout import Attributes, LayoutError, enumeration  # noqa: F401 (LayoutError: for callers)
from .legacy import INTERVAL_ENDS, STOP_REASON_NAMES  # noqa: F401 (the names callers know)
from .values import dataset, floats, numeric, subgroup, text, texts  # noqa: F401

KINDS = ("sweep", "parameter_sweep", "identify", "profile")

# The optimiser's stop reasons (the `stop_reason` column, pyPESTO's `exitflag`).
STOP_REASONS = {
    0: "cost change",
    1: "projected gradient",
    2: "cost floor",
    3: "iteration limit",
    4: "evaluation limit",
    5: "line-search failure",
    6: "numerical failure",
}
CONVERGED_STOP_REASONS = (0, 1, 2)
LIMIT_STOP_REASONS = (3, 4, 5)  # "stopped": a limit was hit before convergence
# The same reasons by attain's names are legacy.STOP_REASON_NAMES, in the order of the
# codes above. A file lists its own names by code (/enumerations/stop_reason), and its
# codes are read through them; a file from before that table has those codes.


def reader_stop_reasons(group, codes):
    """A stop_reason column's codes as this reader's (STOP_REASON_NAMES' order), through
    the file's own names; a name this reader does not know reads as -1."""
    names = enumeration(group, "stop_reason")
    if names is None or codes is None:
        return codes
    index = {n: i for i, n in enumerate(STOP_REASON_NAMES)}
    table = np.array([index.get(n, -1) for n in names], dtype=int)
    codes = np.asarray(codes)
    inside = (codes >= 0) & (codes < len(table))
    out = np.full(codes.shape, -1, dtype=int)
    out[inside] = table[codes[inside]]
    return out


class InputError(Exception):
    """The input file is unreadable or is not an attain results file of a kind in KINDS
    (exit 2)."""


# ---------------------------------------------------------------------------------------
# Row columns, by the `columns` table or (older files) by name
# ---------------------------------------------------------------------------------------

@dataclass(frozen=True)
class Column:
    """One entry of a row group's `columns` table."""
    name: str
    type: str    # "int", "double", "string" or "ragged"
    width: int   # values per row; for "ragged", values per entry
    description: str = ""


def column_table(group):
    """The group's `columns` table as {name: Column}, or None when it has none (older
    files) or it is not a compound dataset with at least name, type and width."""
    obj = group.get("columns")
    if not isinstance(obj, h5py.Dataset) or obj.dtype.names is None:
        return None
    fields = obj.dtype.names
    if not all(k in fields for k in ("name", "type", "width")):
        return None
    table = {}
    for row in np.atleast_1d(obj[()]):
        name = text(row["name"])
        table[name] = Column(name, text(row["type"]), int(row["width"]),
                             text(row["description"]) if "description" in fields else "")
    return table


class RowColumns:
    """The per-row columns of /sweep or /identify.

    With a `columns` table, a column is a dataset the table lists, decoded by its type
    and checked against its width (a column the table leaves out is absent). Without
    one, a column is the dataset of that name. A column that is missing or does not fit
    (wrong type, row count or width) reads as None, and the reader uses its default.
    A "ragged" column (the per-iteration `trace`) is read by ragged(), not numbers().
    """

    def __init__(self, group):
        self.group = group
        self.table = column_table(group)

    def has(self, name):
        if self.table is not None and name not in self.table:
            return False
        return isinstance(self.group.get(name), h5py.Dataset)

    def _declared(self, name):
        return self.table.get(name) if self.table is not None else None

    def _raw(self, name):
        if self.table is not None and name not in self.table:
            return None
        return dataset(self.group, name)

    def numbers(self, name, rows=None, per_row=False):
        """A numeric column as floats: shape (rows,), or (rows, width) with per_row."""
        col = self._declared(name)
        if col is not None and col.type not in ("int", "double"):
            return None
        arr = numeric(self._raw(name))
        if arr is None or arr.ndim == 0:
            return None
        if arr.ndim == 1:
            arr = arr.reshape(-1, 1)
        else:
            arr = arr.reshape(arr.shape[0], -1)  # (rows, N, m) -> (rows, N*m)
        if rows is not None and arr.shape[0] != rows:
            return None
        if col is not None and arr.shape[0] and arr.shape[1] != col.width:
            return None
        if per_row:
            return arr
        return arr[:, 0] if arr.shape[1] == 1 else None

    def ints(self, name, rows=None):
        """An integer column (rows,) as int, NaN read as -1; None when missing."""
        arr = self.numbers(name, rows)
        if arr is None:
            return None
        return np.where(np.isfinite(arr), arr, -1).astype(int)

    def strings(self, name, rows=None):
        """A string column as a list of str; None when missing."""
        col = self._declared(name)
        if col is not None and col.type != "string":
            return None
        arr = self._raw(name)
        if arr is None:
            return None
        arr = arr.ravel()
        if rows is not None and arr.size != rows:
            return None
        return [text(v) for v in arr]

    def ragged(self, name, rows=None):
        """A ragged column as (fields, per-row arrays), or None when missing or
        inconsistent.

        The column is the dataset `name`, entries x F (F = the table's width), whose
        attribute `fields` names its F values, and `name`_offsets, rows + 1 integers:
        row i's entries are name[offsets[i]:offsets[i + 1]]. fields is a list of F str;
        the arrays are float, entries_i x F (0 x F for a row without entries). None when
        the table lists the column with another type or width, when `fields` is missing
        or not F names, or when the offsets are not rows + 1 (rows: given, else however
        many there are), not integers, not non-decreasing from >= 0, or end beyond the
        entries.
        """
        col = self._declared(name)
        if self.table is not None and (col is None or col.type != "ragged"):
            return None
        obj = self.group.get(name)
        if not isinstance(obj, h5py.Dataset):
            return None
        data = numeric(dataset(self.group, name))
        if data is None or data.ndim not in (1, 2):
            return None
        if data.ndim == 1:
            data = data.reshape(-1, 1)
        width = data.shape[1]
        if col is not None and width != col.width:
            return None
        names = obj.attrs.get("fields")
        if names is None:
            return None
        fields = [text(v).strip() for v in np.atleast_1d(np.asarray(names, dtype=object))]
        if len(fields) != width:
            return None
        offsets = numeric(dataset(self.group, name + "_offsets"))
        if offsets is None or offsets.ndim != 1 or offsets.size < 1:
            return None
        if rows is not None and offsets.size != rows + 1:
            return None
        if not np.all(np.isfinite(offsets)) or np.any(offsets != np.round(offsets)):
            return None
        offsets = offsets.astype(np.int64)
        if offsets[0] < 0 or np.any(np.diff(offsets) < 0) or offsets[-1] > data.shape[0]:
            return None
        return fields, [data[offsets[i]:offsets[i + 1]] for i in range(offsets.size - 1)]


@dataclass
class Trace:
    """The per-iteration trace of a row group's tasks (the ragged column `trace`).

    rows[i] is row i's entries (one per accepted iterate of every solve the task
    counts, each solve's start included), entries x len(fields); fields names the
    values: solve, iteration, cost, projected_gradient, step, evaluations,
    thread_seconds and, for identification and profile files, alpha_1 .. alpha_q (the
    parameters at the iterate, natural units). `iteration` restarts at 0 with every
    solve; evaluations and thread_seconds count from the task's first solve.
    """
    fields: List[str]
    rows: List[np.ndarray]
    on: bool = True  # the group's attribute trace ("off": a --no-trace run)

    @property
    def entries(self):
        """The number of entries over all rows."""
        return int(sum(r.shape[0] for r in self.rows))

    def has(self, name):
        return name in self.fields

    def field(self, row, name):
        """The values of field `name` over row's entries (float array), or None."""
        if name not in self.fields or not 0 <= row < len(self.rows):
            return None
        return self.rows[row][:, self.fields.index(name)]

    def solves(self, row):
        """The solve numbers of row's entries, in the order they appear."""
        s = self.field(row, "solve")
        if s is None or not s.size:
            return []
        out = []
        for v in s:
            if math.isfinite(v) and int(v) not in out:
                out.append(int(v))
        return out


def read_trace(group, columns, rows):
    """The group's trace as a Trace, or None when it has none or it is inconsistent
    (RowColumns.ragged)."""
    got = columns.ragged("trace", rows)
    if got is None:
        return None
    fields, per_row = got
    on = Attributes(group).text("trace", "on").strip() != "off"
    return Trace(fields=fields, rows=per_row, on=on)


def classify_rows(columns, rows, status):
    """(failed, stopped, stop_reason) masks/values for the rows of a row group.

    failed: the `failed` column when the file has it, else the status text's "failed"
    prefix (older files). stopped (a limit was hit): not failed, and stop_reason in
    LIMIT_STOP_REASONS when the file has that column, else a status starting "stopped".
    stop_reason is the int column or None.
    """
    flag = columns.ints("failed", rows)
    if flag is not None:
        failed = flag != 0
    else:
        failed = legacy.failed_from_status(status)
    stop_reason = reader_stop_reasons(columns.group, columns.ints("stop_reason", rows))
    if stop_reason is not None:
        stopped = np.isin(stop_reason, LIMIT_STOP_REASONS)
    else:
        stopped = legacy.stopped_from_status(status)
    return failed, stopped & ~failed, stop_reason


def read_time_unit(attrs, model):
    """The root attribute time_unit (legacy.time_unit for files without it)."""
    unit = attrs.text("time_unit").strip()
    return unit if unit else legacy.time_unit(model)


# ---------------------------------------------------------------------------------------
# Sweep files
# ---------------------------------------------------------------------------------------

@dataclass
class Trajectory:
    """/sweep/optimal (or /sweep/optimal_below): one solved terminal problem in time."""
    tau: float = float("nan")
    t: Optional[np.ndarray] = None                 # RK4 nodes, S+1
    x: Optional[np.ndarray] = None                 # (S+1) x n
    psi: Optional[np.ndarray] = None               # (S+1) x n
    t_interval_start: Optional[np.ndarray] = None  # N
    u: Optional[np.ndarray] = None                 # N x m
    switching_function: Optional[np.ndarray] = None  # N x m
    switching_times: List[Optional[np.ndarray]] = field(default_factory=list)  # per control
    bang_fraction: np.ndarray = field(default_factory=lambda: np.array([]))
    sign_agreement: np.ndarray = field(default_factory=lambda: np.array([]))

    def interval_edges(self):
        """Interval start times plus the end time τ (for step plots), or None."""
        ts = self.t_interval_start
        if ts is None or ts.size == 0:
            return None
        end = self.tau
        if not math.isfinite(end) or end <= ts[-1]:
            end = self.t[-1] if self.t is not None and self.t.size else ts[-1] + (
                ts[-1] - ts[-2] if ts.size > 1 else 1.0)
        return np.append(ts, end)

    def switches(self, c):
        """The switching times of control c (finite ones), or None when not recorded."""
        return self.switching_times[c] if c < len(self.switching_times) else None


def read_trajectory(group, control_names, m):
    sw = subgroup(group, "switching_times")
    switching_times = []
    for name in control_names:
        st = numeric(dataset(sw, name, 1)) if sw is not None else None
        switching_times.append(st[np.isfinite(st)] if st is not None else None)
    return Trajectory(
        tau=Attributes(group).number("tau"),
        t=numeric(dataset(group, "t", 1)),
        x=numeric(dataset(group, "x", 2)),
        psi=numeric(dataset(group, "psi", 2)),
        t_interval_start=numeric(dataset(group, "t_interval_start", 1)),
        u=numeric(dataset(group, "u", 2)),
        switching_function=numeric(dataset(group, "switching_function", 2)),
        switching_times=switching_times,
        bang_fraction=Attributes(group).floats("bang_fraction", m),
        sign_agreement=Attributes(group).floats("sign_agreement", m))


@dataclass
class Sweep:
    """Everything the sweep figures need, with defaults for what the file lacks."""
    tau: np.ndarray
    phi: np.ndarray
    model: str = "(unknown model)"
    version: str = ""
    time_unit: str = "s"
    round: Optional[np.ndarray] = None         # 0 = the grid, then refinement rounds
    status: Optional[List[str]] = None
    failed: Optional[np.ndarray] = None        # bool per task
    stopped: Optional[np.ndarray] = None       # bool per task: a limit was hit
    stop_reason: Optional[np.ndarray] = None   # int per task, or None (older files)
    intervals: Optional[np.ndarray] = None     # N per task
    tau_star: float = float("nan")
    reached: bool = False
    phi_min: float = float("nan")
    tau0: float = float("nan")                 # τ at phi_min
    tol: float = float("nan")
    bracket: tuple = (float("nan"), float("nan"))
    tau_min: float = float("nan")
    tau_max: float = float("nan")
    state_names: List[str] = field(default_factory=list)
    state_units: List[str] = field(default_factory=list)
    control_names: List[str] = field(default_factory=list)
    control_units: List[str] = field(default_factory=list)
    lower: np.ndarray = field(default_factory=lambda: np.array([]))  # control bounds
    upper: np.ndarray = field(default_factory=lambda: np.array([]))
    x0: np.ndarray = field(default_factory=lambda: np.array([]))
    target: np.ndarray = field(default_factory=lambda: np.array([]))
    optimal: Optional[Trajectory] = None        # at τ* (or τ0)
    optimal_below: Optional[Trajectory] = None  # at the unreached end of the final bracket
    task_id: Optional[np.ndarray] = None        # int per task
    best_start: Optional[List[str]] = None      # the starting control kept, per task
    optimal_task: int = -1                      # the task_id of /sweep/optimal (-1: unknown)
    trace: Optional[Trace] = None               # per-iteration traces, or None
    polished_tau: float = float("nan")          # τ* polished by switching times (/sweep/polished)
    polished_switches: Optional[List[np.ndarray]] = None  # per control, or None
    polished_verdict: str = ""                  # the certificate's words
    # The answer (/sweep@answer_tau_star): the polished τ* where its certificate holds,
    # else the grid's tau_star; answer says which ("polished and certified", "the grid's",
    # "not reached"). NaN / "" for files from before the attribute.
    answer_tau_star: float = float("nan")
    answer: str = ""

    def __post_init__(self):
        T = self.tau.size
        if self.round is None:
            self.round = np.zeros(T, dtype=int)
        if self.status is None:
            self.status = ["ok"] * T
        if self.failed is None:
            self.failed = legacy.failed_from_status(self.status)
        if self.stopped is None:
            self.stopped = legacy.stopped_from_status(self.status) & ~self.failed
        if self.intervals is None:
            self.intervals = np.full(T, np.nan)

    @property
    def n(self):
        return len(self.state_names)

    @property
    def m(self):
        return len(self.control_names)

    @property
    def tau_opt(self):
        """τ of /sweep/optimal (τ* when reached, else τ0)."""
        if self.optimal is not None and math.isfinite(self.optimal.tau):
            return self.optimal.tau
        return self.tau_star if self.reached else self.tau0

    def optimal_row(self):
        """The row of the task at τ* (or τ0), the one /sweep/optimal shows, or None.

        By the attribute optimal_task (a task_id) when the file has it, else the
        non-failed task at τ = tau_opt (the latest round, then the least φ, among
        several).
        """
        T = self.tau.size
        if self.optimal_task >= 0:
            ids = self.task_id if self.task_id is not None else np.arange(T)
            rows = np.flatnonzero(ids == self.optimal_task)
            if rows.size:
                return int(rows[0])
        tau = self.tau_opt
        if not math.isfinite(tau):
            return None
        ok = ~self.failed & np.isfinite(self.tau)
        near = ok & np.isclose(self.tau, tau, rtol=1e-12, atol=0.0)
        if not near.any():
            return None
        rows = np.flatnonzero(near)
        phi = np.where(np.isfinite(self.phi[rows]), self.phi[rows], np.inf)
        order = np.lexsort((phi, -self.round[rows]))
        return int(rows[order[0]])

    def costate_trajectory(self):
        """(trajectory, note) for the costate figure: /sweep/optimal_below when present.

        At τ* the terminal problem is solved (J ≈ 0), so its costate ψ(τ) = W²(x(τ) − x_d)
        vanishes and the switching function is noise; at the unreached end of the final
        bracket J* > 0 and the minimum principle (eqs. 3.2–3.3) can be read off.
        """
        if self.optimal_below is None:
            return self.optimal, ""
        return self.optimal_below, " (nearest unreached τ: there J* > 0 and ψ ≠ 0)"

    def time_label(self):
        return "time t [%s]" % self.time_unit


def read_sweep(f):
    a = Attributes(f)
    model = a.text("model", "(unknown model)")
    s = subgroup(f, "sweep")
    if s is None:
        raise InputError("no /sweep group: not a complete attain sweep file")
    sa = Attributes(s)
    columns = RowColumns(s)
    tau = columns.numbers("tau")
    phi = columns.numbers("phi")
    if tau is None or phi is None or tau.size != phi.size:
        raise InputError("/sweep/tau or /sweep/phi is missing or malformed")
    T = tau.size
    rnd = columns.ints("round", T)
    status = columns.strings("status", T) or ["ok"] * T
    failed, stopped, stop_reason = classify_rows(columns, T, status)

    # The problem's size: root attributes, else the data.
    final_state = columns.numbers("final_state", T, per_row=True)
    n_guess = final_state.shape[1] if final_state is not None else 0
    n = (a.count("state_names") if a.has("state_names") else n_guess)
    m = (a.count("control_names") if a.has("control_names") else 0)
    optimal_group = subgroup(s, "optimal")
    if optimal_group is not None:
        x = dataset(optimal_group, "x", 2)
        u = dataset(optimal_group, "u", 2)
        if x is not None:
            n = max(n, x.shape[1])
        if u is not None:
            m = max(m, u.shape[1])
    control_names = a.texts("control_names", m, lambda i: "u%d" % (i + 1))

    tau_star = sa.number("tau_star")
    below_group = subgroup(s, "optimal_below")
    optimal_task = sa.number("optimal_task", -1.0)
    polished_tau, polished_switches, polished_verdict = float("nan"), None, ""
    listed = sa.layout is None or "answer_tau_star" in sa.layout  # files from before it lack it
    answer_tau_star = sa.number("answer_tau_star") if listed else float("nan")
    answer = sa.text("answer") if listed else ""
    polished_group = subgroup(s, "polished")
    polished_attrs = Attributes(polished_group)
    if polished_group is not None and polished_attrs.number("polished", 0.0) == 1.0:
        polished_tau = polished_attrs.number("tau_star")
        st = subgroup(polished_group, "switching_times")
        if st is not None:
            polished_switches = []
            for name in control_names:
                v = dataset(st, name)
                polished_switches.append(np.atleast_1d(np.asarray(v, dtype=float))
                                         if v is not None else np.array([]))
        polished_verdict = polished_attrs.text("verdict")
    return Sweep(
        tau=tau, phi=phi, model=model,
        version=a.text("attain_version", ""),
        time_unit=read_time_unit(a, model),
        round=rnd if rnd is not None else np.zeros(T, dtype=int),
        status=status, failed=failed, stopped=stopped, stop_reason=stop_reason,
        intervals=columns.numbers("intervals", T),
        tau_star=tau_star,
        reached=bool(sa.number("reached", 0.0) == 1.0) and math.isfinite(tau_star),
        phi_min=sa.number("phi_min"),
        tau0=sa.number("tau_at_phi_min"),
        tol=sa.number("phi_tolerance"),
        bracket=(sa.number("bracket_lo"), sa.number("bracket_hi")),
        tau_min=sa.number("tau_min"),
        tau_max=sa.number("tau_max"),
        state_names=a.texts("state_names", n, lambda i: "x%d" % (i + 1)),
        state_units=a.texts("state_units", n, lambda i: ""),
        control_names=control_names,
        control_units=a.texts("control_units", m, lambda i: ""),
        lower=a.floats("control_lower", m),
        upper=a.floats("control_upper", m),
        x0=a.floats("x0", n),
        target=a.floats("target", n),
        optimal=read_trajectory(optimal_group, control_names, m)
        if optimal_group is not None else None,
        optimal_below=read_trajectory(below_group, control_names, m)
        if below_group is not None else None,
        task_id=columns.ints("task_id", T),
        best_start=columns.strings("best_start", T),
        optimal_task=int(optimal_task) if math.isfinite(optimal_task) else -1,
        trace=read_trace(s, columns, T),
        polished_tau=polished_tau, polished_switches=polished_switches,
        polished_verdict=polished_verdict,
        answer_tau_star=answer_tau_star, answer=answer)


# ---------------------------------------------------------------------------------------
# Parameter sweep files (kind "parameter_sweep": one time sweep per grid point, /policy)
# ---------------------------------------------------------------------------------------

@dataclass
class SweptAxis:
    """/policy/axes/<name>: one swept quantity and its values, in grid order."""
    name: str
    values: np.ndarray
    quantity: str = ""     # "parameter", "x0", "target", ...
    index: int = -1        # the parameter's / state's index in the model
    spacing: str = "listed"  # "listed", "linear" or "log"
    unit: str = ""

    @property
    def log(self):
        """True for a log-spaced axis of positive values (drawn on a log scale)."""
        return self.spacing == "log" and self.values.size > 0 and bool(
            np.all(self.values[np.isfinite(self.values)] > 0))


@dataclass
class PolicyTasks:
    """/policy/tasks: every terminal problem of every grid point (one row each)."""
    point: np.ndarray      # the grid point of the row
    tau: np.ndarray
    phi: np.ndarray
    failed: np.ndarray     # bool
    round: Optional[np.ndarray] = None
    intervals: Optional[np.ndarray] = None

    def of_point(self, p):
        """(tau, phi) of grid point p's terminal problems that have a φ, sorted by τ."""
        sel = (self.point == p) & ~self.failed & np.isfinite(self.phi) & np.isfinite(
            self.tau)
        order = np.argsort(self.tau[sel], kind="stable")
        return self.tau[sel][order], self.phi[sel][order]


@dataclass
class Curve:
    """Grid points along the first axis at one combination of the other axes' values."""
    label: str             # "x0.x2 = 0.5 m/s" ("" with a single axis)
    rows: np.ndarray       # the rows of the points, in the order of the first axis
    x: np.ndarray          # their first-axis values


@dataclass
class ParameterSweep:
    """Everything the parameter-sweep figures need: the /policy table, row per grid point.

    Rows are the grid points (row-major over the axes, the last axis fastest); coords
    holds each row's index on every axis. arcs[c][p] is control c's switching structure
    at point p ("-+-": + upper bound, - lower bound, 0 interior arc; "" without a
    policy) and switches[c] its switching times, P x S (NaN-padded).
    """
    axes: List[SweptAxis]
    values: np.ndarray                 # P x d
    coords: np.ndarray                 # P x d ints: the row's index on every axis
    failed: np.ndarray                 # bool per point: no policy at all
    reached: np.ndarray                # bool per point
    tau_star: np.ndarray               # NaN where not reached
    model: str = "(unknown model)"
    time_unit: str = "s"
    point: Optional[np.ndarray] = None
    bracket_lo: Optional[np.ndarray] = None
    bracket_hi: Optional[np.ndarray] = None
    phi_min: Optional[np.ndarray] = None
    tau0: Optional[np.ndarray] = None  # tau_at_phi_min
    task_count: Optional[np.ndarray] = None
    message: Optional[List[str]] = None
    policy_tau: Optional[np.ndarray] = None
    policy_phi: Optional[np.ndarray] = None
    control_names: List[str] = field(default_factory=list)
    control_units: List[str] = field(default_factory=list)
    arcs: List[List[str]] = field(default_factory=list)           # per control, per point
    switches: List[np.ndarray] = field(default_factory=list)      # per control, P x S
    bang_fraction: Optional[np.ndarray] = None                    # P x m
    sign_agreement: Optional[np.ndarray] = None                   # P x m
    tol: float = float("nan")
    tasks: Optional[PolicyTasks] = None
    # The answer per point: the polished τ* where its certificate holds (polished), else
    # the grid's tau_star; None for files from before the polish of every point.
    answer_tau_star: Optional[np.ndarray] = None
    polished: Optional[np.ndarray] = None       # bool per point
    polish: Optional[List[str]] = None          # how each point's polish ended

    def __post_init__(self):
        P = self.P
        nan = np.full(P, np.nan)
        for name in ("bracket_lo", "bracket_hi", "phi_min", "tau0", "policy_tau",
                     "policy_phi"):
            if getattr(self, name) is None:
                setattr(self, name, nan.copy())
        if self.point is None:
            self.point = np.arange(P)
        if self.message is None:
            self.message = [""] * P
        m = len(self.control_names)
        while len(self.arcs) < m:
            self.arcs.append([""] * P)
        while len(self.switches) < m:
            self.switches.append(np.full((P, 0), np.nan))

    @property
    def P(self):
        return self.values.shape[0]

    @property
    def d(self):
        return len(self.axes)

    @property
    def m(self):
        return len(self.control_names)

    @property
    def not_reached(self):
        """bool per point: a policy at τ0 (nearest approach), the target not reached."""
        return ~self.reached & ~self.failed

    def has_policy(self, p):
        return not self.failed[p] and any(a[p] for a in self.arcs)

    def structure(self, p):
        """Point p's switching structure: the tuple of every control's arcs, or None when
        it has no policy."""
        if not self.has_policy(p):
            return None
        return tuple(a[p] for a in self.arcs)

    def structure_text(self, structure, controls=None):
        """'F -+-, T +-' (like `attain show`); controls: only these control indices."""
        if structure is None:
            return "no policy"
        cs = range(len(structure)) if controls is None else controls
        return ", ".join("%s %s" % (self.control_names[c], structure[c]) for c in cs)

    def axis_label(self, k=0):
        from .style import unit_label  # noqa: PLC0415 - style sets rcParams on import
        return unit_label(self.axes[k].name, self.axes[k].unit)

    def value_text(self, k, v):
        """'x0.x2 = 0.5 m/s' (the unit left out when dimensionless)."""
        unit = self.axes[k].unit.strip()
        unit = "" if unit in ("", "1", "-", "—") else " " + unit
        return "%s = %s%s" % (self.axes[k].name, "%.5g" % v, unit)

    def curves(self):
        """The grid as curves along the first axis: one per combination of the other
        axes' values (in grid order); a single curve with one axis."""
        if self.P == 0:
            return []
        others = [tuple(c[1:]) for c in self.coords]
        keys = sorted(set(others))
        out = []
        for key in keys:
            rows = np.array([p for p in range(self.P) if others[p] == key], dtype=int)
            rows = rows[np.argsort(self.coords[rows, 0], kind="stable")]
            label = ", ".join(self.value_text(k + 1, self.axes[k + 1].values[i])
                              for k, i in enumerate(key))
            out.append(Curve(label, rows, self.values[rows, 0]))
        return out

    def counts(self):
        """(reached, not reached, failed) grid points."""
        return (int(self.reached.sum()), int(self.not_reached.sum()),
                int(self.failed.sum()))

    def failed_note(self):
        """'2 of 51 grid points failed (no policy)', or ""."""
        k = int(self.failed.sum())
        if not k:
            return ""
        return "%d of %d grid point%s failed (no policy)" % (k, self.P,
                                                             "" if self.P == 1 else "s")


def axis_coordinates(axes, values, point):
    """Each row's index on every axis (P x d): by the row-major point index when the grid
    is complete, else by the nearest axis value."""
    P, d = values.shape
    sizes = [a.values.size for a in axes]
    total = int(np.prod(sizes)) if sizes else 0
    if total and P and point is not None and point.size == P and \
            np.all((point >= 0) & (point < total)):
        coords = np.column_stack(np.unravel_index(point, sizes))
        ok = all(np.allclose(values[:, k], axes[k].values[coords[:, k]], rtol=1e-9,
                             atol=1e-12, equal_nan=True) for k in range(d))
        if ok:
            return coords.astype(int)
    coords = np.zeros((P, d), dtype=int)
    for k, a in enumerate(axes):
        if a.values.size:
            coords[:, k] = np.argmin(np.abs(values[:, k][:, None] - a.values[None, :]),
                                     axis=1)
    return coords


def read_axes(g, names, values):
    """The swept axes named by /policy's `axes` attribute, from /policy/axes (values
    from the grid points' values where that dataset is missing)."""
    axes_group = subgroup(g, "axes")
    axes = []
    for k, name in enumerate(names):
        obj = axes_group.get(name) if axes_group is not None else None
        vals = numeric(obj[()]).ravel() if isinstance(obj, h5py.Dataset) else None
        attrs = Attributes(obj if isinstance(obj, h5py.Dataset) else None)
        if vals is None:
            col = values[:, k] if values is not None and k < values.shape[1] else np.array([])
            _, first = np.unique(col, return_index=True)
            vals = col[np.sort(first)]
        axes.append(SweptAxis(
            name=name, values=vals,
            quantity=attrs.text("quantity", ""),
            index=int(attrs.number("index", -1)),
            spacing=attrs.text("spacing", "listed").strip(),
            unit=attrs.text("unit", "")))
    return axes


def read_policy_tasks(g):
    t = subgroup(g, "tasks")
    if t is None:
        return None
    columns = RowColumns(t)
    point = columns.ints("point")
    if point is None:
        return None
    T = point.size
    tau, phi = columns.numbers("tau", T), columns.numbers("phi", T)
    if tau is None or phi is None:
        return None
    flag = columns.ints("failed", T)
    failed = flag != 0 if flag is not None else ~np.isfinite(phi)
    return PolicyTasks(point=point, tau=tau, phi=phi, failed=failed | ~np.isfinite(phi),
                       round=columns.ints("round", T),
                       intervals=columns.numbers("intervals", T))


def read_parameter_sweep(f):
    a = Attributes(f)
    model = a.text("model", "(unknown model)")
    g = subgroup(f, "policy")
    if g is None:
        raise InputError("no /policy group: not a complete attain parameter sweep file")
    ga = Attributes(g)
    columns = RowColumns(g)
    tau_star = columns.numbers("tau_star")
    if tau_star is None:
        raise InputError("/policy/tau_star is missing or malformed")
    P = tau_star.size
    values = columns.numbers("values", P, per_row=True)
    if values is None:
        raise InputError("/policy/values is missing or malformed")
    d = values.shape[1]
    names = [text(v) for v in np.atleast_1d(ga.get("axes"))] if ga.has("axes") else \
        ["axis%d" % (k + 1) for k in range(d)]
    if len(names) != d or d == 0:
        raise InputError("/policy has %d swept value(s) per grid point but its attribute "
                         "axes names %d axis/axes" % (d, len(names)))
    axes = read_axes(g, names, values)
    point = columns.ints("point", P)
    if point is None:
        point = np.arange(P)
    flag = columns.ints("failed", P)
    failed = flag != 0 if flag is not None else np.zeros(P, dtype=bool)
    reached_flag = columns.ints("reached", P)
    reached = (reached_flag == 1) if reached_flag is not None else np.isfinite(tau_star)
    reached &= np.isfinite(tau_star) & ~failed

    m = (a.count("control_names") if a.has("control_names") else 0)
    control_names = a.texts("control_names", m, lambda i: "u%d" % (i + 1))
    arcs, switches = [], []
    for name in control_names:
        arc = columns.strings("arcs_" + name, P)
        arcs.append([s.strip() for s in arc] if arc is not None else [""] * P)
        sw = columns.numbers("switches_" + name, P, per_row=True)
        switches.append(sw if sw is not None else np.full((P, 0), np.nan))

    def per_control(name):
        arr = columns.numbers(name, P, per_row=True)
        return arr if arr is not None and arr.shape[1] == m else None

    return ParameterSweep(
        axes=axes, values=values, coords=axis_coordinates(axes, values, point),
        failed=failed, reached=reached, tau_star=np.where(reached, tau_star, np.nan),
        model=model, time_unit=read_time_unit(a, model), point=point,
        bracket_lo=columns.numbers("bracket_lo", P),
        bracket_hi=columns.numbers("bracket_hi", P),
        phi_min=columns.numbers("phi_min", P),
        tau0=columns.numbers("tau_at_phi_min", P),
        task_count=columns.ints("task_count", P),
        message=columns.strings("message", P),
        policy_tau=columns.numbers("policy_tau", P),
        policy_phi=columns.numbers("policy_phi", P),
        control_names=control_names,
        control_units=a.texts("control_units", m, lambda i: ""),
        arcs=arcs, switches=switches,
        bang_fraction=per_control("bang_fraction"),
        sign_agreement=per_control("sign_agreement"),
        tol=ga.number("phi_tolerance"),
        tasks=read_policy_tasks(g),
        answer_tau_star=columns.numbers("answer_tau_star", P),
        polished=(lambda v: v == 1 if v is not None else None)(columns.ints("polished", P)),
        polish=columns.strings("polish", P))


# ---------------------------------------------------------------------------------------
# Identification files
# ---------------------------------------------------------------------------------------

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


@dataclass
class Fit:
    """/identify/fit: the trajectory at the best estimate."""
    t: Optional[np.ndarray] = None
    x: Optional[np.ndarray] = None
    x_at_data: Optional[np.ndarray] = None  # x at the data's times, K x n
    start: Optional[int] = None             # the start it belongs to
    y: Optional[np.ndarray] = None          # with [observables]: h on the grid, len(t) x ny
    y_at_data: Optional[np.ndarray] = None  # and at the data's times, K x ny


@dataclass
class Experiment:
    """/identify/experiments/<name> of a study: one experiment's data and fit."""
    name: str
    t_data: Optional[np.ndarray] = None
    y_data: Optional[np.ndarray] = None
    weights: Optional[np.ndarray] = None   # per observable: 0 = not observed
    fit: Optional[Fit] = None
    rank: int = -1                         # what the experiment alone determines
    summary: str = ""
    observables: List[str] = field(default_factory=list)  # y's columns with [observables]


@dataclass
class Identify:
    """Everything the identification figures need, with defaults for what is missing.

    failed rows have optimum -1; `best` is the row index of the best start (or None).
    """
    cost: np.ndarray
    estimates: np.ndarray                  # S x q
    optimum: np.ndarray                    # 0 = best, 1 = next, ...; -1 = failed
    failed: np.ndarray                     # bool per start
    model: str = "(unknown model)"
    time_unit: str = "s"
    start_id: Optional[np.ndarray] = None
    status: Optional[List[str]] = None
    stopped: Optional[np.ndarray] = None   # bool per start: a limit was hit
    stop_reason: Optional[np.ndarray] = None
    names: List[str] = field(default_factory=list)
    scales: List[str] = field(default_factory=list)
    lower: Optional[np.ndarray] = None
    upper: Optional[np.ndarray] = None
    rank: int = -1
    best_cost: float = float("nan")
    best: Optional[int] = None
    summary: str = ""
    truth: Optional[np.ndarray] = None     # true parameters (synthetic data), or None
    t_data: Optional[np.ndarray] = None
    y_data: Optional[np.ndarray] = None
    fit: Optional[Fit] = None
    state_names: List[str] = field(default_factory=list)
    state_units: List[str] = field(default_factory=list)
    trace: Optional[Trace] = None          # per-iteration traces of the starts, or None
    weights: Optional[np.ndarray] = None   # per observable: 0 = not observed (the data's weights)
    experiments: List[Experiment] = field(default_factory=list)  # a study's; empty for one
    # The data's columns with [observables] (y = h(t, x, p, q)); empty: the states.
    observables: List[str] = field(default_factory=list)

    def __post_init__(self):
        S, q = self.estimates.shape
        if self.start_id is None:
            self.start_id = np.arange(S)
        if self.status is None:
            self.status = ["ok"] * S
        if self.stopped is None:
            self.stopped = np.zeros(S, dtype=bool)
        if not self.names:
            self.names = ["p%d" % (i + 1) for i in range(q)]
        if not self.scales:
            self.scales = ["linear"] * q

    @property
    def S(self):
        return self.cost.size

    @property
    def q(self):
        return self.estimates.shape[1]

    @property
    def n(self):
        return len(self.state_names)

    @property
    def converged(self):
        """bool per start: not failed, no limit hit, a converged stop reason (when the
        file has the column) and a finite cost."""
        ok = ~self.failed & ~self.stopped & np.isfinite(self.cost)
        if self.stop_reason is not None:
            ok &= np.isin(self.stop_reason, CONVERGED_STOP_REASONS)
        return ok

    @property
    def at_best(self):
        return int((self.optimum == 0).sum())

    def headline(self):
        """'N starts, k at the best cost, rank r of q' (for the titles)."""
        parts = ["%d start%s" % (self.S, "" if self.S == 1 else "s"),
                 "%d at the best cost" % self.at_best]
        if self.rank >= 0:
            parts.append("rank %d of %d" % (self.rank, self.q))
        return ", ".join(parts)

    def failure_reason(self, row):
        # "failed: CVODES: CV_TOO_MUCH_WORK at t = 0.53" -> "CVODES: CV_TOO_MUCH_WORK"
        st = self.status[row]
        if st.startswith("failed"):
            reason = st.split(":", 1)[1].strip() if ":" in st else "failed"
        elif not math.isfinite(self.cost[row]):
            reason = "no finite cost"
        elif self.stop_reason is not None and self.stop_reason[row] == 6:
            reason = STOP_REASONS[6]
        else:  # flagged failed by the `failed` column only: its status is all there is
            reason = st or "failed"
        return re.sub(r"\s+at t = \S+$", "", reason)

    def failed_note(self):
        """One line about the failed starts (with the most common reason), or ""."""
        k = int(self.failed.sum())
        if not k:
            return ""
        reasons = {}
        for row in np.flatnonzero(self.failed):
            r = self.failure_reason(row)
            reasons[r] = reasons.get(r, 0) + 1
        top = sorted(reasons.items(), key=lambda kv: -kv[1])[0]
        more = "" if len(reasons) == 1 else "; %d other reason%s" % (
            len(reasons) - 1, "" if len(reasons) == 2 else "s")
        return "%d of %d starts failed (%d× %s%s)" % (k, self.S, top[1], top[0], more)


def read_data_and_fit(g):
    """(t, y, weights, Fit, observables) of a group's data and fit subgroups (None where
    missing; observables [] when y's columns are the states): /identify's for one
    experiment, /identify/experiments/<name>'s for a study's."""
    data = subgroup(g, "data")
    t_data = numeric(dataset(data, "t", 1)) if data is not None else None
    y_data = numeric(dataset(data, "y", 2)) if data is not None else None
    weights = None
    observables = []
    if data is not None and Attributes(data).has("weights"):
        weights = np.asarray(Attributes(data).get("weights"), dtype=float).ravel()
    if data is not None and Attributes(data).has("observables"):
        da = Attributes(data)
        observables = da.texts("observables", da.count("observables"), lambda i: "y%d" % (i + 1))
    fit_group = subgroup(g, "fit")
    fit = None
    if fit_group is not None:
        fa = Attributes(fit_group)
        fit = Fit(t=numeric(dataset(fit_group, "t", 1)),
                  x=numeric(dataset(fit_group, "x", 2)),
                  x_at_data=numeric(dataset(fit_group, "x_at_data", 2)),
                  start=int(fa.number("start")) if math.isfinite(fa.number("start")) else None,
                  y=numeric(dataset(fit_group, "y", 2)),
                  y_at_data=numeric(dataset(fit_group, "y_at_data", 2)))
    return t_data, y_data, weights, fit, observables


def read_identify(f):
    a = Attributes(f)
    model = a.text("model", "(unknown model)")
    g = subgroup(f, "identify")
    if g is None:
        raise InputError("no /identify group: not a complete attain identification file")
    ga = Attributes(g)
    columns = RowColumns(g)
    cost = columns.numbers("cost")
    estimates = columns.numbers("estimates", per_row=True)
    if cost is None or estimates is None or estimates.shape[0] != cost.size:
        raise InputError("/identify/cost or /identify/estimates is missing or malformed")
    S, q = estimates.shape
    start_id = columns.ints("start_id", S)
    status = columns.strings("status", S) or ["ok"] * S
    failed, stopped, stop_reason = classify_rows(columns, S, status)
    failed |= ~np.isfinite(cost)  # the engine writes inf (or NaN) for these
    optimum = columns.ints("optimum", S)
    if optimum is not None:
        failed |= optimum < 0
    else:
        optimum = legacy.optimum_from_best_cost(cost, failed)
    optimum[failed] = -1
    stopped &= ~failed
    if start_id is None:
        start_id = np.arange(S)

    names = ga.texts("parameter_names", q, lambda i: "p%d" % (i + 1))
    best_cost = ga.number("best_cost")
    ok_cost = cost[~failed]
    if not math.isfinite(best_cost) and ok_cost.size:
        best_cost = float(ok_cost.min())
    best_start = ga.number("best_start")
    best = None  # row index of the best start
    if math.isfinite(best_start):
        rows = np.flatnonzero(start_id == int(best_start))
        best = int(rows[0]) if rows.size else None
    if best is None and ok_cost.size:
        best = int(np.flatnonzero(~failed)[np.argmin(ok_cost)])

    t_data, y_data, weights, fit, observables = read_data_and_fit(g)
    experiments = []
    all_experiments = subgroup(g, "experiments")
    if all_experiments is not None:
        for name in Attributes(all_experiments).texts(
                "names", len(Attributes(all_experiments).get("names", [])), lambda i: ""):
            eg = subgroup(all_experiments, name)
            if eg is None:
                continue
            et, ey, ew, efit, eobs = read_data_and_fit(eg)
            ig = subgroup(eg, "identifiability")
            ia = Attributes(ig) if ig is not None else None
            experiments.append(Experiment(
                name=name, t_data=et, y_data=ey, weights=ew, fit=efit, observables=eobs,
                rank=ia.integer("rank") if ia is not None else -1,
                summary=ia.text("summary", "") if ia is not None else ""))
    n = (a.count("state_names") if a.has("state_names") else 0)
    for arr in [y_data if not observables else None, fit.x if fit is not None else None] + [
            e.y_data for e in experiments if not e.observables]:
        if arr is not None and arr.ndim == 2:
            n = max(n, arr.shape[1])

    return Identify(
        cost=cost, estimates=estimates, optimum=optimum, failed=failed, model=model,
        time_unit=read_time_unit(a, model), start_id=start_id, status=status,
        stopped=stopped, stop_reason=stop_reason, names=names,
        scales=ga.texts("parameter_scales", q, lambda i: "linear"),
        lower=ga.floats("lower", q), upper=ga.floats("upper", q),
        rank=int(ga.number("rank", -1)), best_cost=best_cost, best=best,
        summary=ga.text("summary", ""),
        truth=true_parameters(a.text("spec", ""), names),
        t_data=t_data, y_data=y_data, fit=fit, weights=weights, experiments=experiments,
        observables=observables,
        state_names=a.texts("state_names", n, lambda i: "x%d" % (i + 1)),
        state_units=a.texts("state_units", n, lambda i: ""),
        trace=read_trace(g, columns, S))


# ---------------------------------------------------------------------------------------
# Profile files (kind "profile": profile likelihoods of an identification's parameters)
# ---------------------------------------------------------------------------------------



def estimate_bounds(spec, names):
    """(lower, upper) of `names` from the spec's [estimate] section (the parameters' own
    units; NaN where not given), or (None, None).

    The spec is the TOML text in the root attribute `spec` (the identification's).
    """
    if not spec:
        return None, None
    try:
        import tomllib
        doc = tomllib.loads(spec)
    except Exception:  # noqa: BLE001 - no tomllib (Python < 3.11) or odd text: no bounds
        return None, None
    est = doc.get("estimate") if isinstance(doc, dict) else None
    if not isinstance(est, dict) or not isinstance(est.get("names"), list):
        return None, None
    spec_names = [str(n) for n in est["names"]]

    def side(key):
        vals = est.get(key)
        out = np.full(len(names), np.nan)
        if not isinstance(vals, list) or len(vals) != len(spec_names):
            return out
        for i, n in enumerate(names):
            if n in spec_names and isinstance(vals[spec_names.index(n)], (int, float)):
                out[i] = float(vals[spec_names.index(n)])
        return out

    lower, upper = side("lower"), side("upper")
    if not (np.isfinite(lower).any() or np.isfinite(upper).any()):
        return None, None
    return lower, upper


@dataclass
class ProfileInterval:
    """One row of /profile/intervals: the confidence interval of one parameter.

    lower/upper are in the parameter's own units and NaN where that end is open (the
    walk stopped at the bound, failed or ran out of steps before J - J* crossed the
    threshold); lower_end/upper_end say which ("crossed", "bound", "failed", "steps").
    hessian_lower/upper: the interval from the Gauss-Newton Hessian (NaN when singular).
    """
    parameter: int
    name: str
    lower: float = float("nan")
    upper: float = float("nan")
    lower_end: str = ""
    upper_end: str = ""
    hessian_lower: float = float("nan")
    hessian_upper: float = float("nan")

    def end(self, side):
        """("crossed" | "bound" | ..., value) of side "lower" or "upper"."""
        return (self.lower_end, self.lower) if side == "lower" else \
            (self.upper_end, self.upper)

    def crossed(self, side):
        kind, value = self.end(side)
        return kind == "crossed" and math.isfinite(value)


@dataclass
class Profile:
    """Everything the profile figure needs: the /profile table, one row per point.

    Row k holds parameter[k] at value[k] (theta, the search scale: ln(alpha) for a
    log-scale parameter, alpha otherwise), the others re-optimised: theta[k] (P x q,
    search scale) is every parameter there and cost[k] its J. The best estimate
    theta_hat (search scale) has J = best_cost (J*); the interval of a parameter is
    where J - J* <= threshold. own() turns search-scale values into the parameters'
    own units.
    """
    parameter: np.ndarray             # per point: index of the parameter held
    value: np.ndarray                 # per point: its theta (search scale)
    cost: np.ndarray                  # per point: J (NaN/inf where failed)
    failed: np.ndarray                # bool per point
    theta_hat: np.ndarray             # q, search scale
    model: str = "(unknown model)"
    time_unit: str = "s"
    names: List[str] = field(default_factory=list)
    scales: List[str] = field(default_factory=list)   # "log" / "linear"
    theta: Optional[np.ndarray] = None        # P x q, search scale (the profile paths)
    point_id: Optional[np.ndarray] = None
    direction: Optional[np.ndarray] = None    # -1 down, +1 up
    step: Optional[np.ndarray] = None         # the walk's step number
    status: Optional[List[str]] = None
    stopped: Optional[np.ndarray] = None      # bool per point: a limit was hit
    stop_reason: Optional[np.ndarray] = None
    best_cost: float = float("nan")
    cost_offset: float = 0.0
    level: float = float("nan")
    chi2: float = float("nan")
    threshold: float = float("nan")
    noise_model: str = ""
    threshold_meaning: str = ""
    step_fraction: float = float("nan")       # the /profile attribute `step`
    max_steps: int = -1
    rounds: int = -1
    intervals: List[ProfileInterval] = field(default_factory=list)
    lower_bound: Optional[np.ndarray] = None  # own units, from the spec (or None)
    upper_bound: Optional[np.ndarray] = None
    truth: Optional[np.ndarray] = None        # true parameters (synthetic data), or None
    identification_file: str = ""
    trace: Optional[Trace] = None             # per-iteration traces of the points, or None

    def __post_init__(self):
        P, q = self.P, self.theta_hat.size
        if self.point_id is None:
            self.point_id = np.arange(P)
        if self.status is None:
            self.status = ["ok"] * P
        if self.stopped is None:
            self.stopped = np.zeros(P, dtype=bool)
        if not self.names:
            self.names = ["p%d" % (i + 1) for i in range(q)]
        if not self.scales:
            self.scales = ["linear"] * q

    @property
    def P(self):
        return self.value.size

    @property
    def q(self):
        return self.theta_hat.size

    def log(self, i):
        return self.scales[i] == "log"

    def own(self, i, theta):
        """Search-scale values of parameter i in its own units (exp for a log scale)."""
        theta = np.asarray(theta, dtype=float)
        return np.exp(theta) if self.log(i) else theta

    @property
    def delta_j(self):
        """J - J* per point (NaN where failed)."""
        dj = self.cost - self.best_cost
        return np.where(self.failed | ~np.isfinite(dj), np.nan, dj)

    def profiled(self):
        """The indices of the profiled parameters: the intervals' order, then any other
        parameter that has points."""
        out = [iv.parameter for iv in self.intervals if 0 <= iv.parameter < self.q]
        for i in np.unique(self.parameter):
            if 0 <= i < self.q and int(i) not in out:
                out.append(int(i))
        return out

    def interval(self, i):
        for iv in self.intervals:
            if iv.parameter == i:
                return iv
        return None

    def rows(self, i):
        """The rows of parameter i's points, in the order of their values."""
        sel = np.flatnonzero(self.parameter == i)
        return sel[np.argsort(self.value[sel], kind="stable")]

    def failure_reason(self, row):
        st = self.status[row]
        if st.startswith("failed"):
            reason = st.split(":", 1)[1].strip() if ":" in st else "failed"
        elif not math.isfinite(self.cost[row]):
            reason = "no finite cost"
        else:
            reason = st or "failed"
        return re.sub(r"\s+at t = \S+$", "", reason)

    def failed_note(self):
        """One line about the failed points (with the most common reason), or ""."""
        k = int(self.failed.sum())
        if not k:
            return ""
        reasons = {}
        for row in np.flatnonzero(self.failed):
            r = self.failure_reason(row)
            reasons[r] = reasons.get(r, 0) + 1
        top = sorted(reasons.items(), key=lambda kv: -kv[1])[0]
        more = "" if len(reasons) == 1 else "; %d other reason%s" % (
            len(reasons) - 1, "" if len(reasons) == 2 else "s")
        return "%d of %d profile points failed (%d× %s%s)" % (k, self.P, top[1], top[0],
                                                               more)


def read_profile_intervals(g, names, scales):
    iv = subgroup(g, "intervals")
    if iv is None:
        return []
    parameter = numeric(dataset(iv, "parameter", 1))
    if parameter is None:
        return []
    K = parameter.size

    def nums(name):
        arr = numeric(dataset(iv, name, 1))
        return arr if arr is not None and arr.size == K else np.full(K, np.nan)

    def strs(name):
        arr = dataset(iv, name, 1)
        return [text(v).strip() for v in arr] if arr is not None and arr.size == K else \
            [""] * K

    lower, upper = nums("lower"), nums("upper")
    # Where an own-units end is missing, the search-scale one (exp for a log scale).
    for own, theta in ((lower, nums("theta_lower")), (upper, nums("theta_upper"))):
        for k in np.flatnonzero(~np.isfinite(own) & np.isfinite(theta)):
            i = int(parameter[k]) if math.isfinite(parameter[k]) else -1
            log = 0 <= i < len(scales) and scales[i] == "log"
            own[k] = math.exp(theta[k]) if log else theta[k]
    def ends(side):
        """An end's kind by its code through /enumerations/interval_end; the words
        (`lower_end`) in files without the codes (legacy)."""
        codes, names = nums(side + "_end_code"), enumeration(iv, "interval_end")
        if names is None or not np.all(np.isfinite(codes)):
            return strs(side + "_end")
        return [names[int(c)] if 0 <= c < len(names) else "" for c in codes]

    lower_end, upper_end = ends("lower"), ends("upper")
    hl, hu = nums("hessian_lower"), nums("hessian_upper")
    name = strs("name")
    out = []
    for k in range(K):
        if not math.isfinite(parameter[k]):
            continue
        i = int(parameter[k])
        # An open end's value is NaN (or whatever the walk left): not an end.
        lo = float(lower[k]) if lower_end[k] == "crossed" else float("nan")
        hi = float(upper[k]) if upper_end[k] == "crossed" else float("nan")
        out.append(ProfileInterval(
            parameter=i, name=name[k] or (names[i] if 0 <= i < len(names) else "p%d" % i),
            lower=lo, upper=hi, lower_end=lower_end[k], upper_end=upper_end[k],
            hessian_lower=float(hl[k]), hessian_upper=float(hu[k])))
    return out


class _RowSubset:
    """A RowColumns seen through a row mask (the rows a figure draws)."""

    def __init__(self, columns, keep):
        self.columns, self.keep = columns, np.asarray(keep, dtype=bool)

    def _rows(self, rows):
        return None if rows is None else int(self.keep.size)

    def numbers(self, name, rows=None, per_row=False):
        arr = self.columns.numbers(name, self._rows(rows), per_row)
        return None if arr is None else arr[self.keep]

    def ints(self, name, rows=None):
        arr = self.columns.ints(name, self._rows(rows))
        return None if arr is None else arr[self.keep]

    def strings(self, name, rows=None):
        arr = self.columns.strings(name, self._rows(rows))
        return None if arr is None else [v for v, k in zip(arr, self.keep) if k]

    def has(self, name):
        return self.columns.has(name)

    def ragged(self, name, rows=None):
        got = self.columns.ragged(name, self._rows(rows))
        if got is None:
            return None
        fields, per_row = got
        return fields, [r for r, k in zip(per_row, self.keep) if k]

    def __getattr__(self, name):
        return getattr(self.columns, name)


def read_profile(f):
    a = Attributes(f)
    model = a.text("model", "(unknown model)")
    g = subgroup(f, "profile")
    if g is None:
        raise InputError("no /profile group: not a complete attain profile file")
    ga = Attributes(g)
    columns = RowColumns(g)
    parameter = columns.ints("parameter")
    if parameter is None:
        raise InputError("/profile/parameter is missing or malformed")
    P = parameter.size
    value = columns.numbers("value", P)
    cost = columns.numbers("cost", P)
    if value is None or cost is None:
        raise InputError("/profile/value or /profile/cost is missing or malformed")
    theta = columns.numbers("theta", P, per_row=True)
    names_attr = ga.get("parameter_names")
    q = len(np.atleast_1d(names_attr)) if names_attr is not None else (
        theta.shape[1] if theta is not None else
        int(parameter.max()) + 1 if P else 0)
    if theta is not None and theta.shape[1] != q:
        theta = None
    # Rows of profiled combinations (parameter = q + m, `combination_names`) are not
    # drawn: the figure's panels are per parameter, on its search scale.
    combos = (ga.count("combination_names") if ga.has("combination_names") else 0)
    if combos and P:
        keep = parameter < q
        parameter, value, cost = parameter[keep], value[keep], cost[keep]
        theta = theta[keep] if theta is not None else None
        P = parameter.size
        columns = _RowSubset(columns, keep)
    if q == 0 or (P and (parameter.min() < 0 or parameter.max() >= q)):
        raise InputError("/profile/parameter holds indices outside the %d estimated "
                         "parameter(s)" % q)
    names = texts(names_attr, q, lambda i: "p%d" % (i + 1))
    status = columns.strings("status", P) or ["ok"] * P
    failed, stopped, stop_reason = classify_rows(columns, P, status)
    failed |= ~np.isfinite(cost) | ~np.isfinite(value)
    stopped &= ~failed
    best_cost = ga.number("best_cost")
    if not math.isfinite(best_cost) and (~failed).any():  # no attribute: the lowest J
        best_cost = float(cost[~failed].min())
    scales = [s.strip() for s in ga.texts("parameter_scales", q, lambda i: "linear")]
    spec = a.text("spec", "")
    lower_bound, upper_bound = estimate_bounds(spec, names)
    return Profile(
        parameter=parameter, value=value, cost=cost, failed=failed,
        theta_hat=ga.floats("theta_hat", q), model=model,
        time_unit=read_time_unit(a, model), names=names, scales=scales, theta=theta,
        point_id=columns.ints("point_id", P),
        direction=columns.ints("direction", P), step=columns.ints("step", P),
        status=status, stopped=stopped, stop_reason=stop_reason,
        best_cost=best_cost, cost_offset=ga.number("cost_offset", 0.0),
        level=ga.number("level"), chi2=ga.number("chi2"),
        threshold=ga.number("threshold"),
        noise_model=ga.text("noise_model", "").strip(),
        threshold_meaning=ga.text("threshold_meaning", "").strip(),
        step_fraction=ga.number("step"), max_steps=int(ga.number("max_steps", -1)),
        rounds=int(ga.number("rounds", -1)),
        intervals=[iv for iv in read_profile_intervals(g, names, scales) if iv.parameter < q],
        lower_bound=lower_bound, upper_bound=upper_bound,
        truth=true_parameters(spec, names),
        identification_file=a.text("identification_file", ""),
        trace=read_trace(g, columns, P))


# ---------------------------------------------------------------------------------------

def load(path):
    """The results file at path as a Sweep, a ParameterSweep, an Identify or a Profile;
    InputError when it is not one."""
    try:
        f = h5py.File(path, "r")
    except (OSError, ValueError) as e:
        raise InputError("cannot read %s as HDF5: %s" % (path, e))
    with f:
        if "kind" not in f.attrs:
            raise InputError("%s is not an attain results file (no root attribute 'kind')"
                             % path)
        kind = text(f.attrs["kind"])
        if kind not in KINDS:
            raise InputError("%s has kind '%s'; only sweep, parameter_sweep, identify "
                             "and profile files can be plotted" % (path, kind))
        reader = {"sweep": read_sweep, "parameter_sweep": read_parameter_sweep,
                  "identify": read_identify, "profile": read_profile}[kind]
        try:
            return reader(f)
        except InputError:
            raise
        except (KeyError, OSError, ValueError, TypeError) as e:
            raise InputError("cannot read %s: %s" % (path, e))
