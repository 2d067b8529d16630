#!/usr/bin/env bash
# ctest python_module: `pip install .` of the Python module into a fresh virtual
# environment (Debian's python3, its site packages for numpy, h5py, matplotlib and toml;
# no build isolation and no index: no network), then its pytest suite (tests/python)
# against the attain program of the same build.
#   python_test.sh SOURCE_DIR MODULE_BUILD_DIR ATTAIN_PROGRAM [BUILD_TYPE]
# The module is built with the program's build type: the test compares their numbers bit
# for bit.
set -euo pipefail
source_dir=$1 module_build=$2 program=$3 build_type=${4:-Release}
work=$(mktemp -d /tmp/attain-python-XXXXXX)
trap 'rm -rf "$work"' EXIT
/usr/bin/python3 -m venv --system-site-packages "$work/venv"
# The module's CMake build is kept in MODULE_BUILD_DIR (a rerun recompiles only changes).
if ! ATTAIN_PYTHON_BUILD_DIR=$module_build ATTAIN_PYTHON_BUILD_TYPE=$build_type "$work/venv/bin/pip" install --no-build-isolation --no-index \
    --disable-pip-version-check -q "$source_dir" > "$work/pip.log" 2>&1; then
  tail -n 60 "$work/pip.log"
  exit 1
fi
echo "pip install: ok ($("$work/venv/bin/python" -c 'import attain; print(attain.__version__, attain.__file__)'))"
cd "$work"  # not the source tree: the installed package is what is imported
ATTAIN_CLI=$program ATTAIN_SPECS=$source_dir/specs ATTAIN_CACHE_DIR=$work/cache \
  "$work/venv/bin/python" -m pytest -q -p no:cacheprovider "$source_dir/tests/python"
