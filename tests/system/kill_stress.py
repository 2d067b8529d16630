#!/usr/bin/python3
"""Signals at many seeded moments, each followed by --resume to the end: every resumed
file must equal the uninterrupted run's (tests/system/compare_results.py: all datasets and
attributes but timings and provenance).

    /usr/bin/python3 tests/system/kill_stress.py --attain build/attain --specs specs [--kills 15]

Four run kinds: the robot's sweep (specs/cylindrical_robot.toml), the robot's
identification with 600 starts, a parameter sweep (the robot over 11 loads) and a
profile (of the budworm study's identification, walked in steps of 0.2 %). For each, one
uninterrupted run on 2 threads, then KILLS runs each stopped at a moment drawn (seeded)
between 5 % and 95 % of the uninterrupted run's time by SIGKILL, SIGINT or SIGTERM in
turn, each resumed on 2 threads. A run stopped by SIGINT or SIGTERM must exit 128 + the
signal (or die of it, when it came before the run's handlers were installed, or exit 0
when the run had finished). Prints per job "K stops (S by SIGKILL, …), R resumed from a
journal with rows, I identical" and ends with "N passed, N failed".
"""

import argparse
import os
import random
import shutil
import signal
import subprocess
import sys
import tempfile
import time


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--attain", required=True)
    ap.add_argument("--specs", required=True)
    ap.add_argument("--kills", type=int, default=15)
    a = ap.parse_args()
    attain = os.path.abspath(a.attain)
    compare = os.path.join(os.path.dirname(os.path.abspath(__file__)), "compare_results.py")
    work = tempfile.mkdtemp(prefix="attain_kill_")
    specs = os.path.abspath(a.specs)
    robot_id = open(os.path.join(specs, "identify_cylindrical_robot.toml")).read().replace("starts = 100", "starts = 600")
    id_spec = os.path.join(work, "robot_id.toml")
    open(id_spec, "w").write(robot_id)
    load = open(os.path.join(specs, "cylindrical_robot_load.toml")).read().replace("points = 51", "points = 11")
    load_spec = os.path.join(work, "robot_load.toml")
    open(load_spec, "w").write(load)
    study = os.path.join(work, "budworm_study.h5")
    subprocess.run([attain, "identify", os.path.join(specs, "identify_budworm_study.toml"), "-o", study,
                    "--threads", "2"], check=True, capture_output=True)
    jobs = [("sweep", ["sweep", os.path.join(specs, "cylindrical_robot.toml")]),
            ("identification", ["identify", id_spec]),
            ("parameter sweep", ["sweep", load_spec]),
            ("profile", ["profile", study, "--step", "0.002", "--max-steps", "1000"])]
    signals = [signal.SIGKILL, signal.SIGINT, signal.SIGTERM]
    passed = failed = 0
    rng = random.Random(20261219)
    for name, cmd in jobs:
        reference = os.path.join(work, name + "_reference.h5")
        t0 = time.time()
        subprocess.run([attain] + cmd + ["-o", reference, "--threads", "2"], check=True, capture_output=True)
        full = time.time() - t0
        with_rows = identical = 0
        sent = {sig: 0 for sig in signals}
        clean = {}
        problems = []
        for k in range(a.kills):
            sig = signals[k % len(signals)]
            out = os.path.join(work, "%s_%d.h5" % (name.replace(" ", "_"), k))
            p = subprocess.Popen([attain] + cmd + ["-o", out, "--threads", "2"], stdout=subprocess.DEVNULL,
                                 stderr=subprocess.PIPE, text=True)
            time.sleep(rng.uniform(0.05, 0.95) * full)
            p.send_signal(sig)
            _, err = p.communicate()
            sent[sig] += 1
            if p.returncode == 128 + sig:
                clean[sig] = clean.get(sig, 0) + 1
            if sig != signal.SIGKILL and p.returncode not in (128 + sig, -sig, 0):
                problems.append("stop %d (%s): exit %d: %s" % (k, sig.name, p.returncode, err[-300:]))
            if sig != signal.SIGKILL and p.returncode == 128 + sig and "continue with: " not in err:
                problems.append("stop %d (%s): no command to continue with: %s" % (k, sig.name, err[-300:]))
            if os.path.exists(out + ".partial"):
                with_rows += 1
            r = subprocess.run([attain] + cmd + ["-o", out, "--threads", "2", "--resume"], capture_output=True, text=True)
            if r.returncode != 0:
                problems.append("stop %d (%s): the resume exited %d: %s" % (k, sig.name, r.returncode, r.stderr[-300:]))
                continue
            c = subprocess.run(["/usr/bin/python3", compare, reference, out], capture_output=True, text=True)
            if c.stdout.strip() == "identical":
                identical += 1
            else:
                problems.append("stop %d (%s): the resumed file differs: %s" % (k, sig.name, c.stdout[-300:]))
            os.remove(out)
        # A handled signal must have been seen at least once per signal: a run that
        # ignored them, or died of them every time, would pass the rest.
        for sig in (signal.SIGINT, signal.SIGTERM):
            if not clean.get(sig):
                problems.append("no stop by %s ended with exit %d (the journaled run's handler)" % (sig.name, 128 + sig))
        ok = not problems and with_rows > 0
        print("%s: %d stops (%s), %d resumed from a journal, %d identical to the uninterrupted run%s"
              % (name, a.kills, ", ".join("%d by %s" % (n, sig.name) for sig, n in sent.items()), with_rows,
                 identical, "" if ok else " -- FAIL"))
        for pr in problems:
            print("  " + pr)
        if with_rows == 0:
            print("  no kill found a journal: the test tested nothing")
        passed, failed = passed + ok, failed + (not ok)
    shutil.rmtree(work, ignore_errors=True)
    print("%d passed, %d failed" % (passed, failed))
    return 0 if failed == 0 else 1


if __name__ == "__main__":
    sys.exit(main())
