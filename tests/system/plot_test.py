#!/usr/bin/python3
"""Checks io/plot/attain_plot.py (what `attain plot` runs) on real sweep and
identification files.

    /usr/bin/python3 tests/system/plot_test.py --script io/plot/attain_plot.py \
        --attain build/attain --specs specs [--via-attain] [--keep DIR] [EXTRA.h5 ...]

With --attain and --specs it first runs `attain sweep` on specs/double_integrator.toml
(~0.1 s) and specs/cylindrical_robot.toml (2-4 s), `attain sweep` on the parameter sweep
specs/double_integrator_x0_grid.toml (~0.5 s; the other parameter-sweep specs take
seconds and are left out), `attain identify` on specs/identify_budworm_B.toml (~0.5 s)
and `attain profile` of `attain identify` on specs/identify_budworm_B_noise.toml (~0.5 s
together), with --threads 2 to get sample files, and the double integrator's sweep and the
budworm's identification again with --no-trace; EXTRA.h5 files (sweep, parameter sweep,
identification or profile files made elsewhere, told apart by their root attribute kind)
are checked as well. For every sweep file the plot script must exit 0 and write exactly
<stem>_phi.png (the results file's name without .h5 first), controls, states, costates and
traces; for every parameter sweep
file exactly tau_star.png, switching_times.png and phi_curves.png; for every
identification file exactly waterfall.png, estimates.png, fit.png and traces.png; for
every profile file exactly profiles.png; each a real PNG (signature, readable by
matplotlib, at least 300 px a side) that is not blank (pixel standard deviation above a
threshold). traces.png is expected of the files `attain` makes here, but not of the
--no-trace ones, and of an EXTRA file only when its trace has entries (older files have
none). It must also write only phi.png for a sweep file without /sweep/optimal, only
tau_star.png and switching_times.png for a parameter sweep file without /policy/tasks,
only waterfall.png, estimates.png and traces.png for an identification file without
/identify/fit, and exit 2 with "attain plot: error:" on stderr for an HDF5 file that is
not an attain result, for an unknown kind ("bogus"), for a parameter sweep or
identification file without its group, and for a non-HDF5 file. Needs Debian's python3
(h5py, numpy, matplotlib). Exits non-zero on any failure and ends with the line "N
passed, N failed".
"""

import argparse
import os
import shutil
import subprocess
import sys
import tempfile

import matplotlib

matplotlib.use("Agg")

import h5py  # noqa: E402
import matplotlib.image as mpimg  # noqa: E402
import numpy as np  # noqa: E402

PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"
TRACE_FIGURE = "traces.png"  # sweep and identification files with a trace
SWEEP_FIGURES = ["phi.png", "controls.png", "states.png", "costates.png"]
PARAMETER_SWEEP_FIGURES = ["tau_star.png", "switching_times.png", "phi_curves.png"]
IDENTIFY_FIGURES = ["waterfall.png", "estimates.png", "fit.png"]
PROFILE_FIGURES = ["profiles.png"]
ERROR_PREFIX = "attain plot: error:"
MIN_STD = 0.02      # pixel standard deviation (0..1 scale) below which a figure is blank
MIN_PIXELS = 300    # smallest acceptable width and height
PLOT_TIMEOUT = 300  # seconds for one run of the plot script
SWEEP_TIMEOUT = 300  # seconds for one `attain sweep` or `attain identify`


class Results:
    def __init__(self):
        self.passed = 0
        self.failed = 0

    def check(self, ok, what, detail=""):
        if ok:
            self.passed += 1
            print("  ok    %s" % what)
        else:
            self.failed += 1
            print("  FAIL  %s%s" % (what, (": " + detail) if detail else ""))
        return ok


def run(cmd, timeout):
    try:
        p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                           stdin=subprocess.DEVNULL, timeout=timeout)
        return p.returncode, p.stdout.decode("utf-8", "replace"), \
            p.stderr.decode("utf-8", "replace")
    except subprocess.TimeoutExpired:
        return None, "", "timed out after %d s" % timeout
    except OSError as e:
        return None, "", str(e)


PLOT_VIA = None  # the attain binary, when the test goes through `attain plot`


def plot(script, h5, out_dir, edited=False):
    if PLOT_VIA:
        # A file changed after attain sealed it is refused unless the user says so.
        return run([PLOT_VIA, "plot", h5, "-o", out_dir] + (["--ignore-checksum"] if edited else []), PLOT_TIMEOUT)
    return run([sys.executable, script, h5, "-o", out_dir], PLOT_TIMEOUT)


def check_png(res, path):
    name = os.path.basename(path)
    if not res.check(os.path.isfile(path), "%s exists" % name):
        return
    with open(path, "rb") as fh:
        head = fh.read(8)
    res.check(head == PNG_SIGNATURE, "%s starts with the PNG signature" % name, repr(head))
    try:
        img = mpimg.imread(path)
    except Exception as e:  # noqa: BLE001
        res.check(False, "%s opens with matplotlib.image.imread" % name, str(e))
        return
    res.check(True, "%s opens with matplotlib.image.imread" % name)
    h, w = img.shape[:2]
    res.check(h >= MIN_PIXELS and w >= MIN_PIXELS, "%s is %dx%d px" % (name, w, h),
              "smaller than %d px" % MIN_PIXELS)
    rgb = np.asarray(img, dtype=float)
    if rgb.ndim == 3 and rgb.shape[2] == 4:
        rgb = rgb[:, :, :3]
    if rgb.max() > 1.0:
        rgb = rgb / 255.0
    std = float(rgb.std())
    res.check(std > MIN_STD, "%s is not blank (pixel std %.3f)" % (name, std),
              "std %.4f <= %.3f" % (std, MIN_STD))


def check_sweep_file(res, script, h5, out_dir, expected, edited=False):
    print("%s -> %s" % (h5, out_dir))
    if edited and PLOT_VIA:
        rc, out, err = plot(script, h5, out_dir)
        res.check(rc == 2 and "is damaged" in err and "--ignore-checksum" in err and not os.path.exists(out_dir),
                  "an edited file is refused without --ignore-checksum", "exit %s; stderr: %s" % (rc, err.strip()))
    rc, out, err = plot(script, h5, out_dir, edited)
    if not res.check(rc == 0, "plot script exits 0", "exit %s; stderr: %s" % (rc, err.strip())):
        return
    res.check(ERROR_PREFIX not in err, "no error on stderr", err.strip())
    # Each figure is named after its results file: <stem>_<figure>.png.
    stem = os.path.basename(h5)[:-3] if h5.endswith(".h5") else os.path.basename(h5)
    expected = [stem + "_" + name for name in expected]
    written = sorted(os.listdir(out_dir)) if os.path.isdir(out_dir) else []
    res.check(written == sorted(expected), "writes exactly %s" % ", ".join(expected),
              "wrote %s" % written)
    for name in expected:
        check_png(res, os.path.join(out_dir, name))


def check_rejected(res, script, h5, out_dir, what):
    print("%s (%s)" % (h5, what))
    rc, out, err = plot(script, h5, out_dir)
    res.check(rc == 2, "exit code 2 for %s" % what, "exit %s" % rc)
    lines = [ln for ln in err.splitlines() if ln.strip()]
    res.check(len(lines) == 1 and lines[0].startswith(ERROR_PREFIX),
              "one stderr line starting with '%s'" % ERROR_PREFIX, repr(err))
    pngs = [f for f in os.listdir(out_dir)] if os.path.isdir(out_dir) else []
    res.check(not pngs, "writes nothing", "wrote %s" % pngs)


def make_sample(res, attain, command, spec, out, *extra):
    """`attain sweep|identify|profile SPEC -o OUT --threads 2 [EXTRA...]` (SPEC: the
    identification file for profile); True when OUT was written."""
    print("attain %s %s%s" % (command, spec, "".join(" " + e for e in extra)))
    rc, out_text, err = run([attain, command, spec, "-o", out, "--threads", "2"] +
                            list(extra), SWEEP_TIMEOUT)
    ok = rc == 0 and os.path.isfile(out)
    res.check(ok, "attain %s %s%s" % (command, os.path.basename(spec),
                                      "".join(" " + e for e in extra)),
              "exit %s; %s" % (rc, (err or out_text).strip()[-500:]))
    return ok


def trace_entries(path, group):
    """The number of entries of /group/trace (0 when it has none or cannot be read)."""
    try:
        with h5py.File(path, "r") as f:
            obj = f.get(group + "/trace")
            return int(obj.shape[0]) if isinstance(obj, h5py.Dataset) and obj.ndim else 0
    except (OSError, ValueError):
        return 0


def with_traces(figures, traced):
    return figures + [TRACE_FIGURE] if traced else list(figures)


def file_kind(path):
    """The root attribute kind of an HDF5 file ("sweep" when it cannot be read)."""
    try:
        with h5py.File(path, "r") as f:
            kind = f.attrs.get("kind", "sweep")
    except (OSError, ValueError):
        return "sweep"
    return kind.decode() if isinstance(kind, bytes) else str(kind)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--script", required=True, help="path of io/plot/attain_plot.py")
    ap.add_argument("--attain", help="the attain binary (to make the sample files)")
    ap.add_argument("--specs", help="the specs folder (double_integrator.toml, ...)")
    ap.add_argument("--keep", help="copy the figures into this folder for a look")
    ap.add_argument("--via-attain", action="store_true",
                    help="run the figures through `attain plot` (the --attain binary), not the script")
    ap.add_argument("files", nargs="*",
                    help="more sweep, parameter sweep, identification or profile files "
                         "(HDF5) to plot")
    args = ap.parse_args()
    if bool(args.attain) != bool(args.specs):
        ap.error("--attain and --specs go together")
    if not args.attain and not args.files:
        ap.error("give --attain and --specs, or result files")
    global PLOT_VIA
    if args.via_attain:
        if not args.attain:
            ap.error("--via-attain needs --attain")
        PLOT_VIA = os.path.abspath(args.attain)
    script = os.path.abspath(args.script)
    if not os.path.isfile(script):
        ap.error("no such script: %s" % args.script)

    res = Results()
    tmp = tempfile.mkdtemp(prefix="attain_plot_test.")
    try:
        # (stem, path, traced): traced says whether traces.png is expected.
        samples = []     # sweep files
        ps_samples = []  # parameter sweep files
        id_samples = []  # identification files
        prof_samples = []  # profile files
        if args.attain:
            for stem, command, spec, into, extra in (
                    ("di", "sweep", "double_integrator.toml", samples, ()),
                    ("robot", "sweep", "cylindrical_robot.toml", samples, ()),
                    ("di_grid", "sweep", "double_integrator_x0_grid.toml", ps_samples,
                     ()),
                    ("bw_id", "identify", "identify_budworm_B.toml", id_samples, ()),
                    ("di_no_trace", "sweep", "double_integrator.toml", samples,
                     ("--no-trace",)),
                    ("bw_id_no_trace", "identify", "identify_budworm_B.toml", id_samples,
                     ("--no-trace",))):
                h5 = os.path.join(tmp, stem + ".h5")
                if make_sample(res, os.path.abspath(args.attain), command,
                               os.path.join(args.specs, spec), h5, *extra):
                    into.append((stem, h5, not extra))
            # Profiles of the noisy budworm's identification (Gaussian noise model).
            bn_id = os.path.join(tmp, "bn_id.h5")
            bn_prof = os.path.join(tmp, "bn_prof.h5")
            if make_sample(res, os.path.abspath(args.attain), "identify",
                           os.path.join(args.specs, "identify_budworm_B_noise.toml"),
                           bn_id) and \
                    make_sample(res, os.path.abspath(args.attain), "profile", bn_id,
                                bn_prof):
                prof_samples.append(("bn_prof", bn_prof, False))
        for i, path in enumerate(args.files):
            stem = "file%d_%s" % (i, os.path.splitext(os.path.basename(path))[0])
            kind = file_kind(path)
            into = {"identify": id_samples, "parameter_sweep": ps_samples,
                    "profile": prof_samples}.get(kind, samples)
            group = {"identify": "identify", "sweep": "sweep"}.get(kind)
            into.append((stem, path, bool(group) and trace_entries(path, group) > 0))

        for stem, h5, traced in samples:
            check_sweep_file(res, script, h5, os.path.join(tmp, "fig_" + stem),
                             with_traces(SWEEP_FIGURES, traced))
        for stem, h5, _ in ps_samples:
            check_sweep_file(res, script, h5, os.path.join(tmp, "fig_" + stem),
                             PARAMETER_SWEEP_FIGURES)
        for stem, h5, traced in id_samples:
            check_sweep_file(res, script, h5, os.path.join(tmp, "fig_" + stem),
                             with_traces(IDENTIFY_FIGURES, traced))
        for stem, h5, _ in prof_samples:
            check_sweep_file(res, script, h5, os.path.join(tmp, "fig_" + stem),
                             PROFILE_FIGURES)

        # A parameter sweep file without /policy/tasks: no phi_curves.png.
        if ps_samples:
            notasks = os.path.join(tmp, "ps_no_tasks.h5")
            shutil.copyfile(ps_samples[0][1], notasks)
            with h5py.File(notasks, "a") as f:
                if "policy/tasks" in f:
                    del f["policy/tasks"]
            check_sweep_file(res, script, notasks, os.path.join(tmp, "fig_ps_no_tasks"),
                             ["tau_star.png", "switching_times.png"], edited=True)

        # An identification file without /identify/fit: no fit.png.
        if id_samples:
            nofit = os.path.join(tmp, "id_no_fit.h5")
            shutil.copyfile(id_samples[0][1], nofit)
            with h5py.File(nofit, "a") as f:
                if "identify/fit" in f:
                    del f["identify/fit"]
            check_sweep_file(res, script, nofit, os.path.join(tmp, "fig_id_no_fit"),
                             with_traces(["waterfall.png", "estimates.png"],
                                         id_samples[0][2]), edited=True)

        # A sweep file without /sweep/optimal (every task failed): only phi.png.
        if samples:
            noopt = os.path.join(tmp, "no_optimal.h5")
            shutil.copyfile(samples[0][1], noopt)
            with h5py.File(noopt, "a") as f:
                if "sweep/optimal" in f:
                    del f["sweep/optimal"]
            check_sweep_file(res, script, noopt, os.path.join(tmp, "fig_no_optimal"),
                             ["phi.png"], edited=True)

        # Files that are not attain sweep results: exit 2, one error line, no figures.
        plain = os.path.join(tmp, "plain.h5")
        with h5py.File(plain, "w") as f:
            f["data"] = np.arange(10.0)
            f.attrs["model"] = "cylindrical_robot"
        check_rejected(res, script, plain, os.path.join(tmp, "fig_plain"),
                       "an HDF5 file without 'kind'")
        other = os.path.join(tmp, "bogus.h5")
        with h5py.File(other, "w") as f:
            f.attrs["kind"] = "bogus"
        check_rejected(res, script, other, os.path.join(tmp, "fig_bogus"), "kind = 'bogus'")
        empty_id = os.path.join(tmp, "empty_identify.h5")
        with h5py.File(empty_id, "w") as f:
            f.attrs["kind"] = "identify"
        check_rejected(res, script, empty_id, os.path.join(tmp, "fig_empty_identify"),
                       "kind = 'identify' without /identify")
        empty_ps = os.path.join(tmp, "empty_parameter_sweep.h5")
        with h5py.File(empty_ps, "w") as f:
            f.attrs["kind"] = "parameter_sweep"
        check_rejected(res, script, empty_ps,
                       os.path.join(tmp, "fig_empty_parameter_sweep"),
                       "kind = 'parameter_sweep' without /policy")
        text = os.path.join(tmp, "text.h5")
        with open(text, "w") as fh:
            fh.write("not HDF5\n")
        check_rejected(res, script, text, os.path.join(tmp, "fig_text"), "a non-HDF5 file")
        check_rejected(res, script, os.path.join(tmp, "missing.h5"),
                       os.path.join(tmp, "fig_missing"), "a missing file")

        if args.keep:
            for entry in sorted(os.listdir(tmp)):
                src = os.path.join(tmp, entry)
                if entry.startswith("fig_") and os.path.isdir(src):
                    dst = os.path.join(args.keep, entry[4:])
                    shutil.rmtree(dst, ignore_errors=True)
                    shutil.copytree(src, dst)
            print("figures kept in %s" % args.keep)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)

    print("%d passed, %d failed" % (res.passed, res.failed))
    return 0 if res.failed == 0 and res.passed > 0 else 1


if __name__ == "__main__":
    sys.exit(main())
