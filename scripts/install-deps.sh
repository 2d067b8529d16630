#!/usr/bin/env bash
# Installs every package attain needs to build, test and plot, from Debian 12's archive.
# Idempotent: apt-get skips what is already there. Uses sudo when not run as root.
set -euo pipefail

packages=(
  build-essential cmake pkg-config git
  clang-format             # the code's layout (.clang-format), checked by the ctest code_format
  libeigen3-dev            # dense linear algebra, AutoDiff module for model Jacobians
  libhdf5-dev              # results store (C++ API: libhdf5_cpp)
  libsundials-dev          # CVODES (identification sensitivities)
  libcli11-dev             # command-line parsing
  libtoml11-dev            # spec files, with line numbers in errors
  liblbfgsb-dev            # reference L-BFGS-B 3.0 (Fortran), the default optimiser
  # the static archives attain links by default (ATTAIN_STATIC_LIBS in CMakeLists.txt)
  libblas-dev liblapack-dev libgfortran-12-dev libaec-dev zlib1g-dev
  nlohmann-json3-dev       # `attain show --json`
  libsbml5-dev libyaml-cpp-dev   # PEtab problems (io/petab): SBML models, the YAML file
  libgtest-dev libgmock-dev libbenchmark-dev
  libopenmpi-dev openmpi-bin   # the optional MPI build (-DATTAIN_MPI=ON), tested by scripts/test.sh
  python3-h5py python3-matplotlib python3-numpy   # `attain plot`, through /usr/bin/python3
  # the Python module (pip install . without the network; tests/system/python_test.sh) and
  # the Debian package (cpack: dpkg-shlibdeps needs dpkg-dev and file)
  pybind11-dev python3-dev python3-venv python3-pip python3-setuptools python3-wheel python3-toml
  python3-pytest dpkg-dev file
  # pyPESTO's own reader and plots, in tests/system/pypesto_reader_test.py (third_party/pypesto)
  python3-scipy python3-pandas python3-seaborn python3-tqdm python3-cloudpickle python3-tabulate
  python3-more-itertools
  # the sanitizer and fuzz jobs (scripts/sanitize.sh, tests/fuzz/run.sh): clang's TSan with
  # LLVM's OpenMP runtime (and its Archer tool), libFuzzer
  clang libomp-dev libclang-rt-14-dev
)

sudo_cmd=()
if [ "$(id -u)" -ne 0 ]; then sudo_cmd=(sudo); fi

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi
echo "install-deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -qq
"${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
