#!/usr/bin/env python3
"""attain outside its source tree (ctest install, CI).

Copies the repository, configures, builds and installs it to a temporary prefix and makes
the Debian package there (cpack), deletes the copy, and then, from the prefix alone (a
working folder elsewhere, nothing of the tree on any path):
  - no installed file names the copy or the prefix (the programs, the CMake package); the
    prefix is then moved, and what follows runs from the moved prefix;
  - a sweep, an inline model (compiled against the installed headers), `build-model` of
    the pendulum example and a sweep with it, `plot` and an identification;
  - find_package(attain) in a separate CMake project builds the pendulum as a model library
    with attain_add_model, and attain runs it;
  - the .deb: installed with dpkg, `attain sweep` of the robot from /usr/bin, removed again
    (as root, where dpkg is; said as skipped otherwise).
"""

import argparse
import glob
import json
import os
import shutil
import subprocess
import sys
import tempfile

from checks import check, finish  # noqa: E402 (tests/system/checks.py, beside this script)


def run(cmd, cwd=None, env=None, quiet=True):
    p = subprocess.run(cmd, cwd=cwd, env=env, text=True, capture_output=True)
    if p.returncode != 0:
        print("$ " + " ".join(cmd) + "\n" + p.stdout[-4000:] + p.stderr[-4000:], flush=True)
    elif not quiet:
        print(p.stdout, end="")
    return p


def copy_repository(source, copy):
    """The tracked and untracked (not ignored) files of the source tree: what a clone has."""
    listed = subprocess.run(["git", "-C", source, "ls-files", "-z", "-co", "--exclude-standard"],
                            capture_output=True, check=True).stdout.split(b"\0")
    for name in filter(None, (n.decode() for n in listed)):
        src = os.path.join(source, name)
        if not os.path.lexists(src):
            continue  # deleted in the work tree
        dst = os.path.join(copy, name)
        os.makedirs(os.path.dirname(dst), exist_ok=True)
        if os.path.islink(src):
            os.symlink(os.readlink(src), dst)
        else:
            shutil.copy2(src, dst)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--source", required=True)
    ap.add_argument("--jobs", default=str(os.cpu_count() or 1))
    args = ap.parse_args()

    top = tempfile.mkdtemp(prefix="attain-install-")
    copy = os.path.join(top, "attain-copy")
    prefix = os.path.join(top, "prefix")
    work = os.path.join(top, "work")
    os.makedirs(work)
    try:
        copy_repository(args.source, copy)
        build = os.path.join(copy, "build")
        if not check(run(["cmake", "-S", copy, "-B", build, "-DCMAKE_BUILD_TYPE=Release",
                          "-DATTAIN_BUILD_TESTS=OFF", "-DATTAIN_BUILD_BENCH=OFF",
                          "-DCMAKE_INSTALL_PREFIX=" + prefix]).returncode == 0, "configure the copy"):
            return 1
        if not check(run(["cmake", "--build", build, "-j", args.jobs]).returncode == 0, "build the copy"):
            return 1
        check(run(["cmake", "--install", build]).returncode == 0, "cmake --install to the prefix")
        packages = os.path.join(top, "packages")
        check(run(["cpack", "-G", "DEB", "-B", packages], cwd=build).returncode == 0, "cpack -G DEB")
        debs = glob.glob(os.path.join(packages, "*.deb"))
        check(len(debs) == 1, "one .deb made: %s" % [os.path.basename(d) for d in debs])
        shutil.rmtree(copy)
        check(not os.path.exists(copy), "the copy is deleted")

        # Nothing installed refers to the copy (or to the tree this test runs from), nor to
        # the prefix itself: the installation is then moved, and everything below runs there.
        named = []
        for folder, _, files in os.walk(prefix):
            for f in files:
                path = os.path.join(folder, f)
                with open(path, "rb") as fh:
                    data = fh.read()
                if copy.encode() in data or args.source.encode() in data or prefix.encode() in data:
                    named.append(os.path.relpath(path, prefix))
        check(not named, "no installed file names the source tree, the build tree or the prefix (%s)" % named)
        moved = prefix + "-moved"
        os.rename(prefix, moved)
        prefix = moved

        env = {k: v for k, v in os.environ.items() if not k.startswith("ATTAIN_")}
        env["PATH"] = os.path.join(prefix, "bin") + os.pathsep + env.get("PATH", "")
        env["ATTAIN_CACHE_DIR"] = os.path.join(top, "cache")  # inline models compiled afresh
        share = os.path.join(prefix, "share", "attain")
        attain = os.path.join(prefix, "bin", "attain")

        def attain_ok(what, *cmd, cwd=work):
            return check(run([attain] + list(cmd), cwd=cwd, env=env).returncode == 0, what)

        attain_ok("sweep of the robot", "sweep", os.path.join(share, "specs", "cylindrical_robot.toml"),
                  "-o", "robot.h5")
        p = run([attain, "show", "robot.h5", "--json"], cwd=work, env=env)
        if check(p.returncode == 0, "show --json of the sweep"):
            shown = json.loads(p.stdout)
            check(abs(shown["tau_star"] - 1.163058290) < 1e-8, "the robot's answer τ* = %.9f" % shown["tau_star"])
        attain_ok("an inline model (compiled against the installed headers)", "sweep",
                  os.path.join(share, "examples", "rayleigh.toml"), "-o", "rayleigh.h5")
        examples = os.path.join(work, "examples")
        shutil.copytree(os.path.join(share, "examples"), examples)
        attain_ok("build-model of the pendulum example", "build-model", "pendulum.cpp", "-o", "libpendulum.so",
                  cwd=examples)
        attain_ok("a sweep with the built pendulum", "sweep", "pendulum_sweep.toml", "-o",
                  os.path.join(work, "pendulum.h5"), cwd=examples)
        attain_ok("plot of the sweep", "plot", "robot.h5", "-o", "figures")
        check(len(glob.glob(os.path.join(work, "figures", "robot_*.png"))) >= 3, "plot wrote the robot's figures")
        attain_ok("an identification (inline model, CSV data)", "identify",
                  os.path.join(examples, "identify_lotka_volterra.toml"), "-o", "lv.h5")

        # find_package(attain) from a separate project.
        project = os.path.join(top, "plugin")
        os.makedirs(project)
        shutil.copyfile(os.path.join(share, "examples", "pendulum.cpp"), os.path.join(project, "pendulum.cpp"))
        with open(os.path.join(project, "CMakeLists.txt"), "w") as f:
            f.write("cmake_minimum_required(VERSION 3.16)\nproject(pendulum_model CXX)\n"
                    "find_package(attain REQUIRED)\nattain_add_model(pendulum pendulum.cpp)\n")
        pbuild = os.path.join(project, "build")
        ok = check(run(["cmake", "-S", project, "-B", pbuild, "-DCMAKE_PREFIX_PATH=" + prefix]).returncode == 0,
                   "find_package(attain) configures a separate project")
        ok = ok and check(run(["cmake", "--build", pbuild]).returncode == 0, "attain_add_model builds the pendulum")
        if ok:
            library = os.path.join(pbuild, "libpendulum.so")
            attain_ok("attain runs the CMake-built model library", "sweep",
                      os.path.join(examples, "pendulum_sweep.toml"), "--models", library, "-o", "pendulum_cmake.h5")

        # The Debian package.
        if os.geteuid() != 0 or shutil.which("dpkg") is None or not debs:
            print("skipped: the .deb install (needs root and dpkg)")
        elif subprocess.run(["dpkg", "-s", "attain"], capture_output=True).returncode == 0 or \
                os.path.exists("/usr/bin/attain"):
            check(False, "dpkg: attain is already installed on this machine; not touching it")
        else:
            try:
                check(run(["dpkg", "-i", debs[0]]).returncode == 0, "dpkg -i " + os.path.basename(debs[0]))
                deps = run(["dpkg-deb", "-f", debs[0], "Depends"]).stdout.strip()
                check("libgomp1" in deps and "libc6" in deps, "its dependencies are computed: " + deps)
                env_usr = dict(env, PATH="/usr/bin:/bin")
                check(run(["/usr/bin/attain", "sweep", "/usr/share/attain/specs/cylindrical_robot.toml", "-o",
                           "robot_deb.h5"], cwd=work, env=env_usr).returncode == 0,
                      "attain sweep of the robot from /usr/bin")
            finally:
                check(run(["dpkg", "-r", "attain"]).returncode == 0, "dpkg -r attain")
                check(not os.path.exists("/usr/bin/attain"), "/usr/bin/attain is gone again")
    finally:
        shutil.rmtree(top, ignore_errors=True)
    return finish()


if __name__ == "__main__":
    sys.exit(main())
