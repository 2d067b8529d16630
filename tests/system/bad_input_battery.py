#!/usr/bin/python3
"""The bad-input battery: hundreds of bad inputs and faults against the attain CLI.

    /usr/bin/python3 tests/system/bad_input_battery.py --attain build/attain --specs specs [--keep DIR]

Every case is run with a timeout and checked for what docs/errors.md promises:
  - bad input (a spec key misspelt, of the wrong type or length, non-finite or
    beyond a double's range; TOML that does not parse; data with inf or a NaN time, unsorted
    times or wrong columns; an output that exists, is a directory, is unwritable or
    is an input; a bad command line): exit 2, a message "attain: error: ..." that
    contains the fragment the case names (the key, value or file), and no output,
    journal or temporary file left behind;
  - a fault (numerical trouble: a singular mass matrix, overflowing states; a
    damaged or truncated results file or journal given to show, --resume or
    profile): no signal, no hang, a documented exit code (0 with the trouble in the
    tasks' statuses, 1, 2 or 3), and for a damaged file never exit 0 from --resume;
  - always: every input file byte for byte as it was.
Ends with the counts docs/errors.md quotes ("bad inputs tried", "faults injected",
crashes, hangs, exit 0 on bad input, files damaged) and exits non-zero on any failure.
"""

import argparse
import hashlib
import os
import random
import re
import shutil
import signal
import subprocess
import sys
import tempfile
import time

# Per case; a sanitizer build runs ten times slower (scripts/sanitize.sh sets 600).
TIMEOUT = int(os.environ.get("ATTAIN_BATTERY_TIMEOUT", "60"))
# A refusal answers within this many seconds, or its message names the step that takes
# longer (a compile of an inline model or a library, with its limit).
PROMPT = float(os.environ.get("ATTAIN_BATTERY_PROMPT", "2"))


class Battery:
    def __init__(self, attain, work, every=1):
        self.attain, self.work = attain, work
        self.every, self.offered = every, 0  # --every K: one bad input in K (faults: all)
        self.bad = self.faults = 0
        self.crashes = self.hangs = self.exit0 = self.damaged = 0
        self.failures = []
        self.codes = {}
        self.times = []  # (seconds, what) per bad input
        self.slow_named = 0  # refusals slower than PROMPT that name their compile

    def run(self, args, cwd=None):
        try:
            p = subprocess.run([self.attain] + args, capture_output=True, text=True, timeout=TIMEOUT,
                               cwd=cwd or self.work, errors="replace")
            return p.returncode, p.stdout, p.stderr
        except subprocess.TimeoutExpired:
            return None, "", ""

    def fail(self, what, why):
        self.failures.append("%s: %s" % (what, why))

    def bad_input(self, what, args, fragment, inputs=(), outputs=()):
        """A bad input: exit 2, the fragment in the message, nothing written, inputs intact."""
        self.offered += 1
        if (self.offered - 1) % self.every != 0:
            return None
        self.bad += 1
        digests = {f: digest(f) for f in inputs}
        t0 = time.monotonic()
        rc, out, err = self.run(args)
        elapsed = time.monotonic() - t0
        self.times.append((elapsed, what))
        self.codes[rc] = self.codes.get(rc, 0) + 1
        if rc is None:
            self.hangs += 1
            return self.fail(what, "no answer in %d s" % TIMEOUT)
        if rc < 0 or rc >= 128:
            self.crashes += 1
            return self.fail(what, "killed by signal %d" % (-rc if rc < 0 else rc - 128))
        if elapsed > PROMPT:
            if "compil" in err:
                self.slow_named += 1
            else:
                self.fail(what, "refused after %.1f s (over %g s) without naming the step that takes longer: %s"
                          % (elapsed, PROMPT, err.strip()[-200:]))
        if rc == 0:
            self.exit0 += 1
            return self.fail(what, "exit 0 on bad input")
        if rc != 2:
            self.fail(what, "exit %d, not 2: %s" % (rc, err.strip()[-300:]))
        if "attain: error:" not in err and "error" not in err.lower():
            self.fail(what, "no error message: %r" % err[-200:])
        if fragment and fragment not in err:
            self.fail(what, "the message does not name %r: %s" % (fragment, err.strip()[-300:]))
        for f, d in digests.items():
            if digest(f) != d:
                self.damaged += 1
                self.fail(what, "%s changed" % f)
        for o in outputs:
            for left in [o, o + ".partial"] + [os.path.join(os.path.dirname(o) or ".", n)
                                                for n in os.listdir(os.path.dirname(o) or ".")
                                                if n.startswith(os.path.basename(o) + ".tmp.")]:
                if os.path.exists(left) and left not in digests and not os.path.isdir(left):
                    self.fail(what, "left %s behind" % left)

    def fault(self, what, args, inputs=(), allowed=(0, 1, 2, 3), check=None):
        """A fault: no crash, no hang, a documented exit code, inputs intact."""
        self.faults += 1
        digests = {f: digest(f) for f in inputs}
        rc, out, err = self.run(args)
        self.codes[rc] = self.codes.get(rc, 0) + 1
        if rc is None:
            self.hangs += 1
            return self.fail(what, "no answer in %d s" % TIMEOUT)
        if rc < 0 or rc >= 128:
            self.crashes += 1
            return self.fail(what, "killed by signal %d: %s" % (-rc if rc < 0 else rc - 128, err[-200:]))
        if rc not in allowed:
            self.fail(what, "exit %d, not one of %s: %s" % (rc, allowed, err.strip()[-300:]))
        for f, d in digests.items():
            if digest(f) != d:
                self.damaged += 1
                self.fail(what, "%s changed" % f)
        if check:
            why = check(rc, out, err)
            if why:
                self.fail(what, why)


def says_damaged(rc, out, err):
    return None if "is damaged" in err else "the error does not say the file is damaged: " + err.strip()[-200:]


def digest(path):
    if not os.path.isfile(path):
        return None
    with open(path, "rb") as f:
        return hashlib.sha256(f.read()).hexdigest()


def write(path, text, mode="w"):
    with open(path, mode) as f:
        f.write(text)
    return path


# Lines of a spec that hold `key = value`, with the table they are in.
def keyed_lines(text):
    table, out = "", []
    for i, line in enumerate(text.splitlines()):
        s = line.split("#", 1)[0].strip() if not line.strip().startswith("rhs") else line.strip()
        m = re.match(r"^\[+\s*([A-Za-z0-9_.]+)\s*\]+$", s)
        if m:
            table = m.group(1)
            continue
        m = re.match(r"^([A-Za-z_][A-Za-z0-9_]*)\s*=\s*(.+)$", s)
        if m:
            out.append((i, table, m.group(1), m.group(2).strip()))
    return out


def replace_line(text, i, new):
    lines = text.splitlines()
    lines[i] = new
    return "\n".join(lines) + "\n"


def spec_mutations(name, text):
    """(what, mutated text, fragment the error must name) for one spec."""
    out = []
    for i, table, key, value in keyed_lines(text):
        where = "%s [%s] %s" % (name, table, key) if table else "%s %s" % (name, key)
        # Keys of free names: a parameter sweep's grids, parameter overrides, true parameters.
        free = table in ("parameter_sweep", "parameters", "data.true_parameters", "controls.bounds")
        if not free:
            # Named as the unknown key, or as the key now missing (with the misspelling as its hint);
            # a misspelt `kind` leaves the default kind, which misses its own keys: the table is named.
            # A table of an array of tables ([[experiment]]'s [experiment.input]) is named with
            # its element: [experiment[0].input].
            named = "[%s]" % table if not table.startswith("experiment.") else ".%s]" % table.split(".", 1)[1]
            out.append((where + ": misspelt", replace_line(text, i, "%sx = %s" % (key, value)),
                        named if key == "kind" else key))
        number = re.match(r"^[-+]?[0-9.]+([eE][-+]?[0-9]+)?$", value)
        array = value.startswith("[") and value.endswith("]") and "\"" not in value
        string = value.startswith("\"")
        if number or array:
            out.append((where + ": a string instead of a number", replace_line(text, i, "%s = \"oops\"" % key), key))
        if string and key not in ("description",):
            out.append((where + ": a number instead of a string", replace_line(text, i, "%s = 3" % key), key))
        if number and key not in ("seed",):
            out.append((where + ": nan", replace_line(text, i, "%s = nan" % key), key))
            out.append((where + ": beyond a double", replace_line(text, i, "%s = 1e999" % key), key))
        if array and not free and re.match(r"^\[[-+0-9.eE, ]+\]$", value) and value != "[]":
            out.append((where + ": inf in the array", replace_line(text, i, "%s = %s" % (key, value.replace("[", "[inf, ", 1))), key))
            out.append((where + ": an array of arrays", replace_line(text, i, "%s = [%s]" % (key, value)), key))
    # TOML that does not parse: a line cut inside its key or value.
    lines = text.splitlines()
    for k, (i, table, key, value) in enumerate(keyed_lines(text)[:3]):
        cut = "\n".join(lines[:i] + [lines[i][: len(key) + 3] + "\"unterminated"]) + "\n"
        out.append(("%s: cut inside line %d" % (name, i + 1), cut, "not valid TOML"))
    out.append((name + ": a key twice", lines_first_key(text) + "\n" + text, "not valid TOML"))
    out.append((name + ": arrays nested 10000 deep", text.replace("model = ", "deep = " + "[" * 10000 + "]" * 10000 + "\nmodel = ", 1), "nested"))
    out.append((name + ": inline tables nested 10000 deep", text.replace("model = ", "deep = " + "{a=" * 10000 + "1" + "}" * 10000 + "\nmodel = ", 1), "nested"))
    out.append((name + ": an unknown model", re.sub(r'^model = ".*"', 'model = "no_such_model"', text, count=1, flags=re.M), "no_such_model"))
    return out


def lines_first_key(text):
    for i, table, key, value in keyed_lines(text):
        if not table:
            return "%s = %s" % (key, value)
    return "model = \"x\""


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--attain", required=True)
    ap.add_argument("--specs", required=True)
    ap.add_argument("--keep")
    ap.add_argument("--every", type=int, default=1,
                    help="try one bad input in K, every fault (for slow sanitized builds)")
    a = ap.parse_args()
    attain = os.path.abspath(a.attain)
    a.specs = os.path.abspath(a.specs)
    work = a.keep or tempfile.mkdtemp(prefix="attain_battery_")
    os.makedirs(work, exist_ok=True)
    if a.every < 1:
        ap.error("--every: %d must be at least 1" % a.every)
    b = Battery(attain, work, a.every)
    specs = sorted(f for f in os.listdir(a.specs) if f.endswith(".toml"))
    texts = {f: open(os.path.join(a.specs, f)).read() for f in specs}

    def command_of(name):
        return "identify" if name.startswith("identify") else "sweep"

    # 1. Every shipped spec, mutated key by key.
    n = 0
    for name in specs:
        for what, text, fragment in spec_mutations(name, texts[name]):
            n += 1
            path = write(os.path.join(work, "m%04d.toml" % n), text)
            out = os.path.join(work, "m%04d.h5" % n)
            b.bad_input(what, [command_of(name), path, "-o", out, "--threads", "2"], fragment, [path], [out])

    # 2. The command line.
    robot = os.path.join(work, "robot.toml")
    write(robot, texts["cylindrical_robot.toml"])
    di = os.path.join(work, "di.toml")
    write(di, texts["double_integrator.toml"])
    out = os.path.join(work, "cli.h5")
    for what, args, fragment in [
        ("--threads 0", ["sweep", di, "-o", out, "--threads", "0"], "--threads"),
        ("--threads -3", ["sweep", di, "-o", out, "--threads", "-3"], "--threads"),
        ("--threads many", ["sweep", di, "-o", out, "--threads", "many"], "--threads"),
        ("--threads 99999", ["identify", os.path.join(a.specs, "identify_budworm_B.toml"), "-o", out, "--threads", "99999"], "--threads"),
        ("an unknown flag", ["sweep", di, "-o", out, "--fast"], "--fast"),
        ("an unknown command", ["sweeep", di], "sweeep"),
        ("a spec that is not TOML", ["sweep", "/etc/hostname", "-o", out], "not valid TOML"),
        ("no -o", ["sweep", di], "--output"),
        ("a missing spec", ["sweep", os.path.join(work, "nope.toml"), "-o", out], "nope.toml"),
        ("the spec is a directory", ["sweep", work, "-o", out], ""),
        ("--strategy bogus", ["sweep", di, "-o", out, "--strategy", "bogus"], "bogus"),
        ("--method bogus", ["sweep", di, "-o", out, "--method", "bogus"], "bogus"),
        ("--method bogus (identify)", ["identify", os.path.join(a.specs, "identify_budworm_B.toml"), "-o", out, "--method", "bogus"], "bogus"),
        ("--allow-large-grid without a grid", ["sweep", di, "-o", out, "--allow-large-grid"], "--allow-large-grid"),
        ("--pypesto-history with --no-trace", ["identify", os.path.join(a.specs, "identify_budworm_B.toml"), "-o", out, "--pypesto-history", "--no-trace"], "--pypesto-history"),
        ("show of a missing file", ["show", os.path.join(work, "nope.h5")], "nope.h5"),
        ("show --every 0", ["show", os.path.join(work, "nope.h5"), "--every", "0"], ""),
        ("profile of a missing file", ["profile", os.path.join(work, "nope.h5"), "-o", out], "nope.h5"),
        ("models of an unknown name", ["models", "no_such_model"], "no_such_model"),
        ("simulate of an unknown model", ["simulate", "no_such_model"], "no_such_model"),
    ]:
        b.bad_input(what, args, fragment, [di], [out])

    # 3. Outputs that must not be written.
    existing = write(os.path.join(work, "existing.h5"), "keep me\n")
    b.bad_input("-o exists without --overwrite", ["sweep", di, "-o", existing], "exists", [di, existing])
    b.bad_input("-o is the spec", ["sweep", di, "-o", di, "--overwrite"], "-o", [di])
    b.bad_input("-o is a directory", ["sweep", di, "-o", work], "directory", [di])
    b.bad_input("-o in a folder that does not exist", ["sweep", di, "-o", os.path.join(work, "no", "dir.h5")], "cannot write", [di])
    b.bad_input("-o in an unwritable place", ["sweep", di, "-o", "/proc/attain.h5"], "cannot write", [di])
    finished = os.path.join(work, "finished.h5")
    b.run(["sweep", di, "-o", finished, "--threads", "2"])
    b.bad_input("--resume onto a finished file of another spec", ["sweep", robot, "-o", finished, "--resume"],
                "another spec", [robot, finished])

    # 4. Data files for an identification.
    robot_id = texts["identify_cylindrical_robot.toml"]
    make_csv = os.path.join(work, "data.toml")
    write(make_csv, robot_id.replace("[data]", "[data]\nwrite = \"robot_data.csv\"", 1).replace("starts = 100", "starts = 2"))
    rc, _, err = b.run(["identify", make_csv, "-o", os.path.join(work, "made.h5"), "--threads", "2"])
    csv = open(os.path.join(work, "robot_data.csv")).read().splitlines()
    reading = re.sub(r"\[data\][^\[]*?(?=\n\[)", "[data]\nfile = \"DATA\"\n", robot_id, count=1, flags=re.S)
    reading = re.sub(r"\[data\.true_parameters\][^\[]*", "", reading)
    def data_case(what, rows, fragment):
        path = write(os.path.join(work, "d_%d.csv" % b.bad), "\n".join(rows) + "\n")
        spec = write(os.path.join(work, "d_%d.toml" % b.bad), reading.replace("DATA", os.path.basename(path)))
        out = os.path.join(work, "d_%d.h5" % b.bad)
        b.bad_input("data: " + what, ["identify", spec, "-o", out, "--threads", "2"], fragment, [path, spec], [out])
    head, rows = csv[0], csv[1:]
    # NaN (or an empty cell, NA) is a missing value, and fits; inf is no value, nor a NaN time.
    data_case("inf", [head] + [rows[0].replace(rows[0].split(",")[1], "inf", 1)] + rows[1:], "finite")
    data_case("a NaN time", [head, "nan" + rows[0][rows[0].index(","):]] + rows[1:], "finite")
    data_case("unsorted times", [head, rows[1], rows[0]] + rows[2:], "increase")
    data_case("a missing column", [",".join(head.split(",")[:-1])] + [",".join(r.split(",")[:-1]) for r in rows], "header")
    data_case("an extra column", [head + ",extra"] + [r + ",1" for r in rows], "header")
    data_case("a short row", [head, ",".join(rows[0].split(",")[:-1])] + rows[1:], "columns")
    data_case("a word", [head, rows[0].replace(rows[0].split(",")[2], "fast", 1)] + rows[1:], "")
    data_case("no rows", [head], "")
    data_case("renamed states", [head.replace("x1", "y1").replace(head.split(",")[1], "q")] + rows, "header")
    data_case("a negative time", [head, "-1" + rows[0][rows[0].index(","):]] + rows[1:], "")
    data_case("an empty file", [""], "")
    data_case("binary", ["\x00\x01\x02\x03"], "")
    missing = write(os.path.join(work, "d_missing.toml"), reading.replace("DATA", "no_such.csv"))
    b.bad_input("data: a missing file", ["identify", missing, "-o", os.path.join(work, "dm.h5")], "no_such.csv", [missing])
    b.bad_input("data: -o is the data file", ["identify", write(os.path.join(work, "d_self.toml"), reading.replace("DATA", "robot_data.csv")),
                "-o", os.path.join(work, "robot_data.csv"), "--overwrite"], "-o", [os.path.join(work, "robot_data.csv")])

    # 5. Sizes that would take the machine (refused before allocating).
    di_text = texts["double_integrator.toml"]
    for what, text, fragment in [
        ("points = 1e9", di_text.replace("points = 32", "points = 1000000000"), "--allow-large"),
        ("intervals = 1e9", di_text.replace("intervals = 200", "intervals = 1000000000"), "--allow-large"),
        ("refine_to = 1e-300", di_text.replace("refine_to = 1e-4", "refine_to = 1e-300"), "refine_to"),
        ("tau_max = 1e78", di_text.replace("tau_max = 4.0", "tau_max = 1e78"), "refine_to"),
    ]:
        path = write(os.path.join(work, "size_%d.toml" % b.bad), text)
        out = os.path.join(work, "size_%d.h5" % b.bad)
        b.bad_input(what, ["sweep", path, "-o", out], fragment, [path], [out])
    for what, text, fragment in [
        ("starts = 1e9", robot_id.replace("starts = 100", "starts = 1000000000"), "--allow-large"),
        ("samples = 1e9", robot_id.replace("samples = 200", "samples = 1000000000"), "samples"),
        ("two [estimate] names the same", robot_id.replace('names = ["m_k", "m_l"', 'names = ["m_k", "m_k"'), "m_k"),
    ]:
        path = write(os.path.join(work, "size_%d.toml" % b.bad), text)
        out = os.path.join(work, "size_%d.h5" % b.bad)
        b.bad_input(what, ["identify", path, "-o", out], fragment, [path], [out])

    # 6. Numerical faults in valid specs: statuses, never signals.
    def statuses_recorded(rc, out, err):
        if rc not in (0, 1):
            return "exit %d: %s" % (rc, err[-200:])
        return None
    for what, name, old, new in [
        ("the double integrator from x0 = 1e300", "double_integrator.toml", "x0 = [1.0, 0.0]", "x0 = [1e300, 0.0]"),
        ("the double integrator from x0 = 1e154", "double_integrator.toml", "x0 = [1.0, 0.0]", "x0 = [1e154, -1e154]"),
        ("the double integrator, tau_max = 1e78, refine_to = 1e70", "double_integrator.toml", "tau_max = 4.0", "tau_max = 1e78\nrefine_to = 1e70"),
        ("the budworm under huge controls", "budworm.toml", "upper = [5.0]", "upper = [1e150]"),
        ("the budworm over 1e6 years", "budworm.toml", "tau_max = 8.0", "tau_max = 1e6"),
        ("the oscillator from 1e200", "harmonic_oscillator.toml", "[problem]", "[problem]"),
        ("the arm with a singular mass matrix", "two_link_arm_a.toml", r"(?m)^(Mh|Ms|mh|ms|Mf) = .*$", r"\1 = 0.0"),
        ("the arm with negative masses", "two_link_arm_a.toml", r"(?m)^ms = .*$", "ms = -50.0"),
    ]:
        text = texts[name]
        if old == "tau_max = 4.0":
            text = text.replace("refine_to = 1e-4\n", "")
        text = re.sub(old, new, text) if old.startswith("(?m)") else text.replace(old, new, 1)
        path = write(os.path.join(work, "num_%d.toml" % b.faults), text)
        b.fault("numerical: " + what, ["sweep", path, "-o", os.path.join(work, "num_%d.h5" % b.faults), "--threads", "2"],
                [path], check=statuses_recorded)
    for what, name, old, new in [
        ("the arm's identification from singular starts", "identify_two_link_arm.toml", "starts = 50", "starts = 30"),
        ("the budworm with rates 1e6 times too big", "identify_budworm_B.toml", "upper = [5.0, 1e-2, 10.0]", "upper = [5e6, 1e4, 1e7]"),
    ]:
        path = write(os.path.join(work, "num_%d.toml" % b.faults), texts[name].replace(old, new, 1))
        b.fault("numerical: " + what, ["identify", path, "-o", os.path.join(work, "num_%d.h5" % b.faults), "--threads", "2"],
                [path], check=statuses_recorded)

    # 7. Damaged and truncated files: results files for show and profile, journals for show and --resume.
    files = {}
    for name, cmd in [("sweep", ["sweep", di]), ("identify", ["identify", os.path.join(a.specs, "identify_budworm_B.toml")])]:
        path = os.path.join(work, "good_%s.h5" % name)
        b.run(cmd + ["-o", path, "--threads", "2", "--overwrite"])
        files[name] = path
    rng = random.Random(11)
    for name, path in files.items():
        data = open(path, "rb").read()
        for k in range(12):
            cut = rng.randrange(1, len(data))
            bad = write(os.path.join(work, "cut_%s_%d.h5" % (name, k)), data[:cut], "wb")
            b.fault("%s file cut at byte %d: show" % (name, cut), ["show", bad], [bad], allowed=(2, 3))
            b.fault("%s file cut at byte %d: show --json" % (name, cut), ["show", bad, "--json"], [bad], allowed=(2, 3))
        for k in range(20):
            at = rng.randrange(0, len(data))
            flipped = bytearray(data)
            flipped[at] ^= 1 << rng.randrange(8)
            bad = write(os.path.join(work, "flip_%s_%d.h5" % (name, k)), bytes(flipped), "wb")
            # Any flipped bit, in data, metadata, the global heap or the seal itself, fails the
            # file's seal before HDF5 parses it (HDF5 crashes on some: a damaged global heap).
            b.fault("%s file, bit flipped at byte %d: show" % (name, at), ["show", bad], [bad], allowed=(2,),
                    check=says_damaged)
            if name == "identify" and k < 8:
                b.fault("%s file, bit flipped at byte %d: profile" % (name, at),
                        ["profile", bad, "-o", os.path.join(work, "flip_prof_%d.h5" % k), "--threads", "2"], [bad],
                        allowed=(2,), check=says_damaged)
    # Results files whose attributes or datasets disagree with their rows.
    import h5py
    for what, name, edit in [
        ("a best-start index out of range", "identify", lambda f: f["identify"].attrs.modify("best_start", 10**6)),
        ("a negative best-start index", "identify", lambda f: f["identify"].attrs.modify("best_start", -7)),
        ("a column one row short", "sweep", lambda f: (f["sweep"].__delitem__("phi"), f["sweep"].create_dataset("phi", data=[0.1]))),
        ("a trace offset beyond the trace", "identify", lambda f: f["identify"]["trace_offsets"].__setitem__(-1, 10**9)),
        ("a kind attain does not know", "sweep", lambda f: f.attrs.modify("kind", "bogus")),
    ]:
        bad = os.path.join(work, "edited_%d.h5" % b.faults)
        shutil.copy(files[name], bad)
        with h5py.File(bad, "r+") as f:
            edit(f)
        # Changed after attain sealed it: refused as such; with --ignore-checksum, read and checked.
        b.fault("%s file with %s: show" % (name, what), ["show", bad], [bad], allowed=(2,), check=says_damaged)
        for extra in ([], ["--json"]):
            b.fault("%s file with %s: show --ignore-checksum %s" % (name, what, " ".join(extra)),
                    ["show", bad, "--ignore-checksum"] + extra, [bad], allowed=(0, 2) if "negative" in what else (2,))

    # Journals: a run killed half-way, then cut or flipped, then shown and resumed.
    slow = write(os.path.join(work, "slow.toml"), texts["cylindrical_robot.toml"])
    for k in range(6):
        out = os.path.join(work, "killed_%d.h5" % k)
        p = subprocess.Popen([attain, "sweep", slow, "-o", out, "--threads", "2"], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        try:
            p.wait(timeout=0.06 + 0.01 * k)
        except subprocess.TimeoutExpired:
            p.kill()
            p.wait()
        journal = out + ".partial"
        if not os.path.exists(journal):
            continue
        data = open(journal, "rb").read()
        damaged = bytearray(data)
        if k % 2 == 0:
            damaged = damaged[: rng.randrange(1, len(damaged))]
        else:
            at = rng.randrange(0, len(damaged))
            damaged[at] ^= 0xFF
        write(journal, bytes(damaged), "wb")
        b.fault("a journal %s: show" % ("cut" if k % 2 == 0 else "with a flipped byte"), ["show", journal], [journal])
        b.fault("a journal %s: --resume" % ("cut" if k % 2 == 0 else "with a flipped byte"),
                ["sweep", slow, "-o", out, "--resume", "--threads", "2"], [slow])

    # 8. A journal whose row data are damaged: the damaged rows are reported and solved
    # again, and the resumed file equals an uninterrupted run's.
    import h5py
    compare = os.path.join(os.path.dirname(os.path.abspath(__file__)), "compare_results.py")
    reference = os.path.join(work, "journal_reference.h5")
    b.run(["sweep", slow, "-o", reference, "--threads", "2", "--overwrite"])
    for k in range(4):
        out = os.path.join(work, "journal_flip_%d.h5" % k)
        p = subprocess.Popen([attain, "sweep", slow, "-o", out, "--threads", "2", "--overwrite"],
                             stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        try:
            p.wait(timeout=0.08 + 0.02 * k)
        except subprocess.TimeoutExpired:
            p.kill()
            p.wait()
        journal = out + ".partial"
        if not os.path.exists(journal):
            continue
        with h5py.File(journal, "r", swmr=True) as f:
            # A finished row (its task_id written): one still under way is dropped as
            # unfinished whatever its bytes, not reported as damaged.
            ids = f["task_id"][()]
            done = [i for i, t in enumerate(ids) if t >= 0 and i < f["controls"].shape[0]]
            ds = f["controls"]
            info = ds.id.get_chunk_info_by_coord((rng.choice(done),) + (0,) * (ds.ndim - 1)) if done else None
        if info is None or info.byte_offset is None:
            continue
        data = bytearray(open(journal, "rb").read())
        data[info.byte_offset + info.size // 2] ^= 0x20
        write(journal, bytes(data), "wb")
        def same_as_reference(rc, so, se, out=out):
            if rc != 0:
                return "exit %d: %s" % (rc, se[-300:])
            if "could not be read" not in se:
                return "the damaged row was not reported: %r" % se[-300:]
            c = subprocess.run(["/usr/bin/python3", compare, reference, out], capture_output=True, text=True)
            return None if c.stdout.strip() == "identical" else "the resumed file differs: " + c.stdout[-300:]
        b.fault("a journal with a flipped byte in row data: --resume", ["sweep", slow, "-o", out, "--resume", "--threads", "2"],
                [slow], allowed=(0,), check=same_as_reference)

    # 9. What round two added: planted links where a run writes, libraries cut short,
    # sizes that hung or ran out of memory, a global heap HDF5 loops on, observables.
    target = write(os.path.join(work, "link_target.toml"), texts["double_integrator.toml"])
    for command, spec_name in (("sweep", "double_integrator.toml"), ("identify", "identify_budworm_B.toml")):
        spec = write(os.path.join(work, "link_%s.toml" % command), texts[spec_name])
        for suffix in ("", ".lock", ".partial", ".partial.new"):
            out = os.path.join(work, "linked_%s.h5" % command)
            for f in (out, out + suffix):
                if os.path.lexists(f):
                    os.remove(f)
            os.symlink(target, out + suffix)
            b.bad_input("%s with a symbolic link planted at OUT.h5%s" % (command, suffix),
                        [command, spec, "-o", out, "--overwrite"], "is a symbolic link", [target, spec])
            os.remove(out + suffix)
    # The plain outputs: simulate's CSV and a figure of plot, through a planted link.
    csv_link = os.path.join(work, "linked.csv")
    os.symlink(target, csv_link)
    b.bad_input("simulate -o a symbolic link", ["simulate", "double_integrator", "--tau", "1", "-o", csv_link],
                "is a symbolic link", [target])
    os.remove(csv_link)
    swept = files.get("sweep")
    if swept:
        figures = os.path.join(work, "linked_figures")
        os.makedirs(figures, exist_ok=True)
        os.symlink(target, os.path.join(figures, os.path.basename(swept)[:-3] + "_phi.png"))
        b.bad_input("plot onto a symbolic link at a figure", ["plot", swept, "-o", figures], "is a symbolic link", [target])
        shutil.rmtree(figures)
    # Inline models too large to compile in reasonable time: refused before the compiler runs.
    def inline_spec(name, states, rhs):
        quoted = lambda items: ", ".join('"%s"' % v for v in items)
        return ('[model]\nname = "%s"\nstates = [%s]\ncontrols = [{name = "u", lower = -1, upper = 1}]\n'
                'rhs = [%s]\n[problem]\nx0 = [%s]\ntarget = [%s]\n[controls]\nintervals = 10\n'
                '[sweep]\ntau_min = 0.5\ntau_max = 2.0\npoints = 4\n'
                % (name, quoted(states), quoted(rhs), ", ".join("1.0" for _ in states), ", ".join("0.0" for _ in states)))
    many = ["x%d" % i for i in range(1001)]
    spec = write(os.path.join(work, "inline_1001_states.toml"), inline_spec("many", many, ["-%s + u" % x for x in many]))
    b.bad_input("an inline model of 1001 states", ["sweep", spec, "-o", os.path.join(work, "many.h5")],
                "at most 1000", [spec], [os.path.join(work, "many.h5")])
    leaves = ["sin(x1*%d)" % (i % 97) for i in range(6000)]
    while len(leaves) > 1:
        leaves = ["(%s + %s)" % (leaves[i], leaves[i + 1]) if i + 1 < len(leaves) else leaves[i]
                  for i in range(0, len(leaves), 2)]
    spec = write(os.path.join(work, "inline_long.toml"), inline_spec("long", ["x1", "x2"], ["x2", leaves[0] + " + u"]))
    b.bad_input("an inline model of 6000 terms (%d kB)" % (len(leaves[0]) // 1000),
                ["sweep", spec, "-o", os.path.join(work, "long.h5")], "at most 10000", [spec],
                [os.path.join(work, "long.h5")])
    library = os.path.join(work, "libpendulum.so")
    examples = os.path.join(os.path.dirname(a.specs), "examples")
    if b.run(["build-model", os.path.join(examples, "pendulum.cpp"), "-o", library])[0] == 0:
        whole = open(library, "rb").read()
        for k in range(20):
            cut = os.path.join(work, "libcut_%d.so" % k)
            write(cut, whole[: 40 + (len(whole) - 41) * k // 19], "wb")
            b.bad_input("a model library cut at byte %d of %d" % (40 + (len(whole) - 41) * k // 19, len(whole)),
                        ["models", "--models", cut], "libcut_%d.so" % k, [cut])
    else:
        b.fail("build-model of examples/pendulum.cpp", "did not build")
    identified = files.get("identify")
    for what, args, fragment in [
        ("simulate --intervals 1e9", ["simulate", "double_integrator", "--intervals", "1000000000", "-o", "-"],
         "--allow-large"),
        ("check-model --points 2e9", ["check-model", "double_integrator", "--points", "2000000000"], "--points"),
        ("profile --step 1e-17", ["profile", identified or "missing.h5", "-o", os.path.join(work, "tiny.h5"),
                                  "--step", "1e-17"], "--step"),
    ]:
        b.bad_input(what, args, fragment)
    heap = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "fuzz", "regressions", "show",
                        "hang_in_hdf5_on_a_global_heap_object_of_size_0")
    if os.path.exists(heap):
        crafted = os.path.join(work, "crafted_heap.h5")
        shutil.copy(heap, crafted)
        for extra in ([], ["--json"]):
            b.bad_input("a global heap HDF5 loops on: show %s" % " ".join(extra), ["show", crafted] + extra,
                        "global heap collection", [crafted])
        b.bad_input("a global heap HDF5 loops on: profile", ["profile", crafted, "-o", os.path.join(work, "h.h5")],
                    "global heap collection", [crafted])
    observed = texts.get("identify_budworm_observables.toml")
    if observed:
        for what, old, new, fragment in [
            ("an unknown name in an observable", 'larvae = "B / S"', 'larvae = "B / Sx"', "unknown name 'Sx'"),
            ("an observable that is not a string", 'larvae = "B / S"', "larvae = 3", "[observables] larvae"),
            ("an observable parameter named like a model's", "scale = 1.0", "beta = 1.0", "beta"),
            ("an observable's name that is not a word", 'larvae = "B / S"', '"lar vae" = "B / S"', "is not a name"),
            ("sigma of an unknown observable", '"sigma.larvae"', '"sigma.larva"', "no observable 'larva'"),
            ("a noise level per state, not per observable", "noise = [0.02, 0.01]              # the",
             "noise = [0.02, 0.01, 0.1]              # the", "one standard deviation per observable"),
            ("a transformation per state", 'transformation = ["log10", "lin"]',
             'transformation = ["log10", "lin", "lin"]', "2 observables"),
            ("observable parameters without observables", '[observables]\nlarvae = "B / S"\ngreenness = "scale * E + offset"\n',
             "", "no [observables]"),
            ("an observable whose log10 has no value", 'larvae = "B / S"', 'larvae = "B - S"', "log10"),
        ]:
            if old not in observed:
                b.fail(what, "the shipped observables spec no longer holds %r" % old)
                continue
            spec = write(os.path.join(work, "obs_%d.toml" % b.bad), observed.replace(old, new, 1))
            out = os.path.join(work, "obs_%d.h5" % b.bad)
            b.bad_input(what, ["identify", spec, "-o", out], fragment, [spec], [out])

    if b.every > 1:
        print("one bad input in %d of %d (--every %d)" % (b.every, b.offered, b.every))
    print("bad inputs tried: %d; faults injected: %d; crashes: %d; hangs: %d; exit 0 on bad input: %d; files damaged: %d"
          % (b.bad, b.faults, b.crashes, b.hangs, b.exit0, b.damaged))
    print("exit codes: %s" % ", ".join("%s: %d" % (k, v) for k, v in sorted(b.codes.items(), key=lambda kv: str(kv[0]))))
    slowest = sorted(b.times, reverse=True)[:3]
    print("refusals: median %.3f s; over %g s: %d, each naming its compile; slowest: %s"
          % (sorted(t for t, _ in b.times)[len(b.times) // 2] if b.times else 0.0, PROMPT, b.slow_named,
             "; ".join("%.2f s (%s)" % (t, w[:60]) for t, w in slowest)))
    for f in b.failures:
        print("  FAIL  " + f)
    print("%d failed" % len(b.failures))
    if not a.keep:
        shutil.rmtree(work, ignore_errors=True)
    return 1 if b.failures else 0


if __name__ == "__main__":
    sys.exit(main())
