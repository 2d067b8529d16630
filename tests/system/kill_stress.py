#!/usr/bin/python3
"""kill -9 at many seeded moments, each followed by --resume to the end: every resumed
file must equal the uninterrupted run's (tests/system/compare_results.py: all datasets and
attributes but timings and provenance).

    /usr/bin/python3 tests/system/kill_stress.py --attain build/attain --specs specs [--kills 30]

For the robot's sweep (specs/cylindrical_robot.toml) and the robot's identification with
600 starts: one uninterrupted run on 2 threads, then KILLS runs each killed at a moment
drawn (seeded) between 5 % and 95 % of the uninterrupted run's time, each resumed on 2
threads. Prints "sweep: K kills, R resumed from a journal with rows, all identical" per job
and ends with "N passed, N failed".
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
    ap.add_argument("--kills", type=int, default=30)
    a = ap.parse_args()
    attain = os.path.abspath(a.attain)
    compare = os.path.join(os.path.dirname(os.path.abspath(__file__)), "compare_results.py")
    work = tempfile.mkdtemp(prefix="attain_kill_")
    robot_id = open(os.path.join(a.specs, "identify_cylindrical_robot.toml")).read().replace("starts = 100", "starts = 600")
    id_spec = os.path.join(work, "robot_id.toml")
    open(id_spec, "w").write(robot_id)
    jobs = [("sweep", ["sweep", os.path.join(os.path.abspath(a.specs), "cylindrical_robot.toml")]),
            ("identification", ["identify", id_spec])]
    passed = failed = 0
    rng = random.Random(20261219)
    for name, cmd in jobs:
        reference = os.path.join(work, name + "_reference.h5")
        t0 = time.time()
        subprocess.run([attain] + cmd + ["-o", reference, "--threads", "2"], check=True, capture_output=True)
        full = time.time() - t0
        with_rows = identical = 0
        problems = []
        for k in range(a.kills):
            out = os.path.join(work, "%s_%d.h5" % (name, k))
            p = subprocess.Popen([attain] + cmd + ["-o", out, "--threads", "2"], stdout=subprocess.DEVNULL,
                                 stderr=subprocess.DEVNULL)
            time.sleep(rng.uniform(0.05, 0.95) * full)
            p.send_signal(signal.SIGKILL)
            p.wait()
            if os.path.exists(out + ".partial"):
                with_rows += 1
            r = subprocess.run([attain] + cmd + ["-o", out, "--threads", "2", "--resume"], capture_output=True, text=True)
            if r.returncode != 0:
                problems.append("kill %d: the resume exited %d: %s" % (k, r.returncode, r.stderr[-300:]))
                continue
            c = subprocess.run(["/usr/bin/python3", compare, reference, out], capture_output=True, text=True)
            if c.stdout.strip() == "identical":
                identical += 1
            else:
                problems.append("kill %d: the resumed file differs: %s" % (k, c.stdout[-300:]))
            os.remove(out)
        ok = not problems and with_rows > 0
        print("%s: %d kills, %d resumed from a journal, %d identical to the uninterrupted run%s"
              % (name, a.kills, with_rows, identical, "" if ok else " -- FAIL"))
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
