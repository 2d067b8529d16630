#!/usr/bin/env bash
# Installs the dependencies (Debian 12 packages) and builds attain into build/ (Release).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
mkdir -p build
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release > build/build.log 2>&1 || { cat build/build.log; exit 1; }
cmake --build build -j"$(nproc)" >> build/build.log 2>&1 || { tail -n 60 build/build.log; exit 1; }
echo "build: ok (build/attain)"
