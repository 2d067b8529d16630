#!/usr/bin/python3
"""Unit tests of the plot package io/plot/attain_plot/ on small synthetic results files.

    /usr/bin/python3 tests/plot_unit_test.py [-v]

The files are written with h5py into a temporary folder, in the layout with the row
groups' `columns` table, the `failed` and `stop_reason` columns and the root attribute
`time_unit`, and in the older layout without them. Checks the readers (failed rows by
the `failed` column, not the status text; stopped rows by stop_reason; the time unit
from the attribute; older files) and that every figure function draws on the Axes or
Figure it is given. Needs Debian's python3 (h5py, numpy, matplotlib).
"""

import contextlib
import io
import os
import shutil
import sys
import tempfile
import unittest

import matplotlib

matplotlib.use("Agg")

import h5py  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.axes import Axes  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "io",
                                "plot"))

from attain_plot import cli, identify_figures, readers, sweep_figures  # noqa: E402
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
            ]
            write_columns(s, columns)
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

    def test_old_layout_draws_too(self):
        ident = readers.load(self.identify_old)
        self.assertTrue(draws_something(identify_figures.waterfall(ident)))
        self.assertIsInstance(identify_figures.estimates_figure(ident), Figure)
        fig = identify_figures.fit_figure(ident)
        self.assertIn("[s]", fig.axes[-1].get_xlabel())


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
                                              "states.png"]),
                            (self.identify_new, ["estimates.png", "fit.png",
                                                 "waterfall.png"])):
            with self.subTest(os.path.basename(path)):
                out_dir = os.path.join(self.tmp, "fig_" + os.path.basename(path))
                code, out, err = self.run_main(path, "-o", out_dir)
                self.assertEqual(code, 0, err)
                self.assertEqual(sorted(os.listdir(out_dir)), names)

    def test_rejects_a_file_that_is_not_an_attain_result(self):
        path = os.path.join(self.tmp, "bogus.h5")
        with h5py.File(path, "w") as f:
            f.attrs["kind"] = "bogus"
        code, _, err = self.run_main(path, "-o", os.path.join(self.tmp, "fig_bogus"))
        self.assertEqual(code, 2)
        self.assertTrue(err.startswith("attain plot: error:"), err)


if __name__ == "__main__":
    unittest.main()
