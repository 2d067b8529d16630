#!/usr/bin/env bash
# Two builds' headline benchmarks in one run, interleaved (A B A B ...), so that a
# change is judged by a ratio measured under the same machine load:
#   bash bench/compare_builds.sh BEFORE_BUILD_DIR AFTER_BUILD_DIR [PAIRS]
# Prints, per build, the robot sweep job's 2-thread wall time (bench_sweep_job's
# median of 3 pairs) and the 1000-start robot identification's 2-thread time
# (bench_identify_job), then the medians over the PAIRS rounds and after/before.
set -euo pipefail
before=$1 after=$2 pairs=${3:-3}
spec="$(cd "$(dirname "$0")/.." && pwd)/specs/cylindrical_robot.toml"
median() { sort -g | awk '{a[NR]=$1} END {print (NR % 2 ? a[(NR+1)/2] : (a[NR/2] + a[NR/2+1]) / 2)}'; }
sweep_time() { "$1/bench_sweep_job" "$spec" 3 | sed -n 's/.*2 threads \([0-9.]*\) s, speed-up.*/\1/p'; }
identify_time() { "$1/bench_identify_job" 1000 2 1 | sed -n 's/.*: 2 threads \([0-9.]*\) s, 1 thread.*/\1/p'; }
echo "CPU: $(lscpu | sed -n 's/^Model name: *//p' | head -1); $(nproc) cores"
: > /tmp/compare_builds.$$
for ((k = 1; k <= pairs; ++k)); do
  for which in before after; do
    dir=$before; [[ $which == after ]] && dir=$after
    s=$(sweep_time "$dir"); i=$(identify_time "$dir")
    echo "round $k $which: sweep job $s s, 1000 identification starts $i s"
    echo "$which $s $i" >> /tmp/compare_builds.$$
  done
done
for which in before after; do
  s=$(awk -v w=$which '$1 == w {print $2}' /tmp/compare_builds.$$ | median)
  i=$(awk -v w=$which '$1 == w {print $3}' /tmp/compare_builds.$$ | median)
  echo "median $which: sweep job $s s, identification $i s"
  eval "${which}_s=$s ${which}_i=$i"
done
awk -v a="$after_s" -v b="$before_s" -v c="$after_i" -v d="$before_i" \
  'BEGIN {printf "after/before: sweep job %.3f, identification %.3f\n", a / b, c / d}'
rm -f /tmp/compare_builds.$$
