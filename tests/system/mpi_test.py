#!/usr/bin/python3
"""attain-mpi across MPI ranks, as a user runs it:

    /usr/bin/python3 tests/system/mpi_test.py --attain build/attain-mpi --specs specs

- a sweep, a parameter sweep (its grid points' rounds pooled) and an identification on 3 ranks, and on 2 ranks with
  OMP_NUM_THREADS=1, give the single-process file, dataset for dataset
  (tests/system/compare_results.py), with the ranks, threads, hosts and each task's rank
  recorded;
- a worker killed with SIGKILL mid-run stops the job with a non-zero exit; the
  journal keeps the finished tasks and --resume on another number of ranks (2)
  completes the file, identical to an uninterrupted run;
- a worker that stops answering (SIGSTOP) is named after ATTAIN_RANK_TIMEOUT
  seconds and the job ends; --resume (one process) completes it.
Ends with "N passed, N failed"; exit 1 on any failure.
"""
import argparse, os, re, signal, subprocess, sys, tempfile, time

import h5py

HERE = os.path.dirname(os.path.abspath(__file__))
ENV = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1", OMPI_MCA_rmaps_base_oversubscribe="1")


class Results:
    def __init__(self):
        self.passed = self.failed = 0

    def check(self, ok, what, detail=""):
        if ok:
            self.passed += 1
            print("  ok    " + what)
        else:
            self.failed += 1
            print("  FAIL  " + what + (": " + detail if detail else ""))


def same(a, b):
    p = subprocess.run(["/usr/bin/python3", os.path.join(HERE, "compare_results.py"), a, b], capture_output=True, text=True)
    return p.returncode == 0, p.stdout.strip()


def worker_pids(mpirun_pid, rank):
    """The pid of the attain process of `rank` under mpirun (its environment says its rank)."""
    out = []
    for pid in os.listdir("/proc"):
        if not pid.isdigit():
            continue
        try:
            with open("/proc/%s/environ" % pid, "rb") as f:
                env = f.read().split(b"\0")
            with open("/proc/%s/cmdline" % pid, "rb") as f:
                cmd = f.read()
        except OSError:
            continue
        if b"attain" in cmd and (b"OMPI_COMM_WORLD_RANK=%d" % rank) in env:
            out.append(int(pid))
    return out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--attain", required=True)
    ap.add_argument("--specs", required=True)
    a = ap.parse_args()
    r = Results()
    d = tempfile.mkdtemp(prefix="attain_mpi_")
    spec = lambda name: os.path.join(a.specs, name)

    def attain(args, ranks=None, **kw):
        cmd = ([ "mpirun", "-np", str(ranks)] if ranks else []) + [a.attain] + args
        return subprocess.run(cmd, env=kw.get("env", ENV), capture_output=True, text=True, timeout=600)

    print("sweep, parameter sweep and identification on 3 ranks = one process")
    for kind, name in [("sweep", "cylindrical_robot.toml"), ("sweep", "double_integrator_x0_grid.toml"),
                       ("identify", "identify_budworm_B.toml")]:
        one, many = os.path.join(d, name + "_1.h5"), os.path.join(d, name + "_3.h5")
        p1 = attain([kind, spec(name), "-o", one, "--threads", "2"])
        p3 = attain([kind, spec(name), "-o", many, "--threads", "1"], ranks=3)
        r.check(p1.returncode == 0 and p3.returncode == 0, kind + ": both runs finish", p1.stderr + p3.stderr)
        if p1.returncode == 0 and p3.returncode == 0:
            ok, diff = same(one, many)
            r.check(ok, kind + ": same datasets on 3 ranks as in one process", diff)
            with h5py.File(many) as f:
                ranks = f["mpi/task_rank"][:]
                r.check(int(f.attrs["mpi_ranks"]) == 3 and len(f.attrs["mpi_hosts"]) == 3,
                        kind + ": ranks and hosts recorded")
                r.check(set(ranks) == {0, 1, 2}, kind + ": every rank solved tasks (rank 0 too)",
                        str(sorted(set(ranks))))

    print("2 ranks, OMP_NUM_THREADS=1 (the smallest layout)")
    env1 = dict(ENV, OMP_NUM_THREADS="1")
    for kind, name in [("sweep", "double_integrator.toml"), ("identify", "identify_budworm_B.toml")]:
        one, two = os.path.join(d, kind + "_s.h5"), os.path.join(d, kind + "_2.h5")
        p1 = attain([kind, spec(name), "-o", one], env=env1)
        p2 = attain([kind, spec(name), "-o", two], ranks=2, env=env1)
        r.check(p1.returncode == 0 and p2.returncode == 0, kind + ": both runs finish", p1.stderr + p2.stderr)
        if p1.returncode == 0 and p2.returncode == 0:
            ok, diff = same(one, two)
            r.check(ok, kind + ": same datasets on 2 ranks as in one process", diff)

    print("a worker killed mid-run; --resume on 2 ranks")
    # Long enough to be caught mid-run (Dormand-Prince runs the shipped 100 starts in
    # well under the 0.4 s the test waits): the robot's spec with 4000 starts.
    job = os.path.join(d, "identify_robot_4000.toml")
    with open(spec("identify_cylindrical_robot.toml")) as f, open(job, "w") as g:
        g.write("".join("starts = 4000\n" if l.startswith("starts = ") else l for l in f))
    full = os.path.join(d, "id_full.h5")
    attain(["identify", job, "-o", full, "--threads", "1"])
    out = os.path.join(d, "id_killed.h5")
    proc = subprocess.Popen(["mpirun", "-np", "3", a.attain, "identify", job, "-o", out, "--threads", "1"],
                            env=ENV, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    killed = False
    t0 = time.time()
    while time.time() - t0 < 20 and not killed:
        time.sleep(0.05)
        with_rows = os.path.exists(out + ".partial")
        pids = worker_pids(proc.pid, 2)
        if with_rows and pids and time.time() - t0 > 0.4:
            os.kill(pids[0], signal.SIGKILL)
            killed = True
    so, se = proc.communicate(timeout=120)
    r.check(killed, "killed rank 2 while the run was going")
    r.check(proc.returncode != 0, "the job ends with a non-zero exit", "exit %d" % proc.returncode)
    # attain's own report, not mpirun's: which rank died, what the journal holds, and
    # the command that continues the run.
    said = [l for l in se.splitlines() if l.startswith("attain: stopped by SIGTERM")]
    r.check(len(said) == 1, "attain reports the stop once", se[-1200:])
    said = said[0] if said else ""
    m = re.search(r"rank 2 \(host [^,]+, pid (\d+)\) has died", said)
    r.check(m is not None and int(m.group(1)) == pids[0], "attain names the rank that died, its host and pid", said)
    m = re.search(r"the journal '([^']+)' holds at least (\d+) finished task", said)
    held = int(m.group(2)) if m else -1
    r.check(m is not None and m.group(1) == out + ".partial" and held > 0, "attain says what the journal holds", said)
    r.check(os.path.exists(out + ".partial") and not os.path.exists(out), "the journal is kept, no results file")
    with h5py.File(out + ".partial", "r") as j:
        written = len(j["start_id"])
    r.check(written >= held > 0, "the journal holds at least the tasks said (%d written, %d said)" % (written, held))
    m = re.search(r"continue with: (.*)$", said)
    command = m.group(1).split() if m else []
    r.check(command[:3] == ["mpirun", "-np", "3"] and command[-1] == "--resume",
            "the command that continues is mpirun's, with --resume", said)
    if command[:3] == ["mpirun", "-np", "3"]:
        command[2] = "2"  # the printed command, on the ranks this machine can spare
        p = subprocess.run(command, env=ENV, capture_output=True, text=True, timeout=600)
        r.check(p.returncode == 0, "the printed command (on 2 ranks) completes", p.stderr[-400:])
        r.check("resuming" in p.stderr and "finished task(s) taken" in p.stderr, "--resume says what it took",
                p.stderr[-400:])
        if p.returncode == 0:
            ok, diff = same(full, out)
            r.check(ok, "the resumed file equals the uninterrupted run", diff)

    print("the job cancelled from outside (SIGTERM to mpirun)")
    out = os.path.join(d, "id_cancelled.h5")
    proc = subprocess.Popen(["mpirun", "-np", "3", a.attain, "identify", job, "-o", out, "--threads", "1"],
                            env=ENV, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    t0 = time.time()
    while not os.path.exists(out + ".partial") and time.time() - t0 < 20:
        time.sleep(0.05)
    time.sleep(0.3)
    proc.send_signal(signal.SIGTERM)
    so, se = proc.communicate(timeout=120)
    said = [l for l in se.splitlines() if l.startswith("attain: stopped by SIGTERM")]
    r.check(len(said) == 1 and "no rank on" in said[0] and "has died" in said[0] and "--resume" in said[0],
            "attain says no rank died, and how to continue", se[-800:])
    r.check(proc.returncode != 0 and os.path.exists(out + ".partial") and not os.path.exists(out),
            "a non-zero exit, the journal kept, no results file", "exit %s" % proc.returncode)

    print("a worker that stops answering")
    out = os.path.join(d, "id_hung.h5")
    env = dict(ENV, ATTAIN_RANK_TIMEOUT="2")
    proc = subprocess.Popen(["mpirun", "-np", "3", a.attain, "identify", job, "-o", out, "--threads", "1"],
                            env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    stopped = []
    t0 = time.time()
    while time.time() - t0 < 20 and not stopped:
        time.sleep(0.05)
        pids = worker_pids(proc.pid, 1)
        if pids and os.path.exists(out + ".partial") and time.time() - t0 > 0.4:
            os.kill(pids[0], signal.SIGSTOP)
            stopped = pids
    try:
        so, se = proc.communicate(timeout=60)
    finally:
        for pid in stopped:
            try:
                os.kill(pid, signal.SIGCONT)
                os.kill(pid, signal.SIGKILL)
            except OSError:
                pass
    r.check(bool(stopped), "stopped rank 1 while the run was going")
    r.check(proc.returncode != 0, "the job ends with a non-zero exit", "exit %s" % proc.returncode)
    r.check("rank 1" in se and "has not answered" in se, "the error names the silent rank", se[-400:])
    p = attain(["identify", job, "-o", out, "--threads", "2", "--resume"])
    r.check(p.returncode == 0, "--resume in one process completes", p.stderr[-400:])
    if p.returncode == 0:
        ok, diff = same(full, out)
        r.check(ok, "the resumed file equals the uninterrupted run", diff)

    print("%d passed, %d failed" % (r.passed, r.failed))
    return 1 if r.failed else 0


if __name__ == "__main__":
    sys.exit(main())
