#!/usr/bin/env bash
# Two attain binaries as a user runs them, interleaved (A B A B ...), medians: the
# whole `attain sweep` of the robot and `attain identify` of 1000 robot starts, on 2
# threads. For a change that must not slow the commands down (the io layer's):
#   bash bench/compare_processes.sh BEFORE/attain AFTER/attain [REPS]
set -euo pipefail
export LC_ALL=C
before=$1 after=$2 reps=${3:-9}
root="$(cd "$(dirname "$0")/.." && pwd)"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
sed 's/^starts = .*/starts = 1000/' "$root/specs/identify_cylindrical_robot.toml" > "$tmp/id1000.toml"
median() { sort -g | awk '{a[NR]=$1} END {print (NR % 2 ? a[(NR+1)/2] : (a[NR/2] + a[NR/2+1]) / 2)}'; }
wall() {  # binary, command, spec -> seconds
  local t0=$EPOCHREALTIME
  "$1" "$2" "$3" -o "$tmp/out.h5" --overwrite --threads 2 > /dev/null
  awk -v a="$t0" -v b="$EPOCHREALTIME" 'BEGIN { print b - a }'
}
echo "CPU: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2- | sed 's/^ //'); $(nproc) cores; $reps interleaved pairs, medians"
for job in "sweep $root/specs/cylindrical_robot.toml" "identify $tmp/id1000.toml"; do
  set -- $job
  : > "$tmp/a"; : > "$tmp/b"
  for ((r = 0; r < reps; ++r)); do
    wall "$before" "$1" "$2" >> "$tmp/a"
    wall "$after" "$1" "$2" >> "$tmp/b"
  done
  a=$(median < "$tmp/a") b=$(median < "$tmp/b")
  awk -v j="$1 $(basename "$2")" -v a="$a" -v b="$b" \
    'BEGIN { printf "%-36s before %.4f s, after %.4f s, after/before %.3f\n", j, a, b, b / a }'
done
