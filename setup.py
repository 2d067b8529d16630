"""Builds attain._core, the engine of the Python module, with CMake (python/CMakeLists.txt).

The build folder is ATTAIN_PYTHON_BUILD_DIR, else build-python/ in this tree (kept between
installs, so a second `pip install .` recompiles only what changed). The module goes into
the package with what it needs beside it, laid out as attain's own files are
(io/models/installation.hpp): include/attain/{engine,models} (inline models and
build-model compile against them), share/attain (`attain plot`'s script) and _plot (the
figures, attain.plot). ATTAIN_PYTHON_BUILD_TYPE: the CMake build type (default Release)."""

import os
import shutil
import subprocess
import sys

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext

ROOT = os.path.dirname(os.path.abspath(__file__))


class CMakeExtension(Extension):
    def __init__(self, name):
        super().__init__(name, sources=[])


class CMakeBuild(build_ext):
    def build_extension(self, ext):
        build = os.environ.get("ATTAIN_PYTHON_BUILD_DIR") or os.path.join(ROOT, "build-python")
        build_type = os.environ.get("ATTAIN_PYTHON_BUILD_TYPE") or "Release"
        jobs = os.environ.get("ATTAIN_PYTHON_BUILD_JOBS") or str(os.cpu_count() or 1)
        subprocess.check_call([
            "cmake", "-S", ROOT, "-B", build, "-DCMAKE_BUILD_TYPE=" + build_type, "-DATTAIN_PYTHON=ON",
            "-DATTAIN_STATIC_LIBS=OFF", "-DCMAKE_POSITION_INDEPENDENT_CODE=ON", "-DATTAIN_BUILD_TESTS=OFF",
            "-DATTAIN_BUILD_BENCH=OFF", "-DATTAIN_MPI=OFF", "-DPython3_EXECUTABLE=" + sys.executable])
        subprocess.check_call(["cmake", "--build", build, "--target", "attain_python", "-j", jobs])
        target = self.get_ext_fullpath(ext.name)
        package = os.path.dirname(target)
        os.makedirs(package, exist_ok=True)
        built = [f for f in os.listdir(os.path.join(build, "python", "attain")) if f.startswith("_core")]
        if len(built) != 1:
            raise RuntimeError("expected one _core module in %s/python/attain, found %s" % (build, built))
        shutil.copyfile(os.path.join(build, "python", "attain", built[0]), target)
        for room in ("engine", "models"):
            copy_tree(os.path.join(ROOT, room), os.path.join(package, "include", "attain", room), ".hpp")
        copy_tree(os.path.join(ROOT, "io", "plot", "attain_plot"), os.path.join(package, "_plot"), ".py")
        # `attain.run(["plot", ...])`: the script and its package where the CLI looks for them.
        share = os.path.join(package, "share", "attain")
        copy_tree(os.path.join(ROOT, "io", "plot", "attain_plot"), os.path.join(share, "attain_plot"), ".py")
        shutil.copyfile(os.path.join(ROOT, "io", "plot", "attain_plot.py"), os.path.join(share, "attain_plot.py"))


def copy_tree(source, destination, suffix):
    if os.path.isdir(destination):
        shutil.rmtree(destination)
    for folder, _, files in os.walk(source):
        for f in files:
            if f.endswith(suffix):
                out = os.path.join(destination, os.path.relpath(folder, source))
                os.makedirs(out, exist_ok=True)
                shutil.copyfile(os.path.join(folder, f), os.path.join(out, f))


setup(ext_modules=[CMakeExtension("attain._core")], cmdclass={"build_ext": CMakeBuild})
