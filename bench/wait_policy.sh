#!/usr/bin/env bash
# How the OpenMP threads wait between the short rounds, on a quiet machine and on one
# with a busy loop on a core (another user's job): the whole `attain sweep` of the
# robot and `attain identify` of 1000 robot starts on 2 threads, under each wait
# setting, interleaved (one run of each setting per repetition), medians.
#   bash bench/wait_policy.sh [build/attain] [REPS]
# Settings: libgomp's default (nothing set: spin 300 000 iterations, about 3 ms, then
# sleep), passive (OMP_WAIT_POLICY=passive: sleep at once) and a short spin
# (GOMP_SPINCOUNT=10000); and, for scale, one thread with the default. Results do not
# depend on the setting.
set -euo pipefail
export LC_ALL=C
root="$(cd "$(dirname "$0")/.." && pwd)"
attain=${1:-$root/build/attain}
reps=${2:-7}
tmp=$(mktemp -d)
competitor=""
cleanup() { [ -n "$competitor" ] && kill "$competitor" 2> /dev/null; rm -rf "$tmp"; }
trap cleanup EXIT
sed 's/^starts = .*/starts = 1000/' "$root/specs/identify_cylindrical_robot.toml" > "$tmp/id1000.toml"
median() { sort -g | awk '{a[NR]=$1} END {print (NR % 2 ? a[(NR+1)/2] : (a[NR/2] + a[NR/2+1]) / 2)}'; }
wall() {  # setting, command, spec -> seconds
  local t0
  t0=$EPOCHREALTIME
  case $1 in
    libgomp_default) "$attain" "$2" "$3" -o "$tmp/o.h5" --overwrite --threads 2 > /dev/null ;;
    passive) OMP_WAIT_POLICY=passive "$attain" "$2" "$3" -o "$tmp/o.h5" --overwrite --threads 2 > /dev/null ;;
    spin10k) GOMP_SPINCOUNT=10000 "$attain" "$2" "$3" -o "$tmp/o.h5" --overwrite --threads 2 > /dev/null ;;
    one_thread) "$attain" "$2" "$3" -o "$tmp/o.h5" --overwrite --threads 1 > /dev/null ;;
  esac
  awk -v a="$t0" -v b="$EPOCHREALTIME" 'BEGIN { print b - a }'
}
settings="libgomp_default passive spin10k one_thread"
echo "CPU: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2- | sed 's/^ //'); $(nproc) cores; $reps interleaved repetitions, medians; whole process, 2 threads but in the last column"
echo
echo "| machine | job | $(echo $settings | sed 's/ / | /g') |"
echo "|---|---|$(for s in $settings; do printf -- '---:|'; done)"
for load in quiet loaded; do
  if [ "$load" = loaded ]; then
    /usr/bin/python3 -c 'while True: pass' &
    competitor=$!
    sleep 0.5
  fi
  for job in "sweep $root/specs/cylindrical_robot.toml" "identify $tmp/id1000.toml"; do
    set -- $job
    for s in $settings; do : > "$tmp/$s"; done
    for ((r = 0; r < reps; ++r)); do
      for s in $settings; do wall "$s" "$1" "$2" >> "$tmp/$s"; done
    done
    row="| $load | $1 $(basename "$2")"
    for s in $settings; do row+=" | $(median < "$tmp/$s" | awk '{printf "%.3f s", $1}')"; done
    echo "$row |"
  done
  if [ -n "$competitor" ]; then
    kill "$competitor"
    wait "$competitor" 2> /dev/null || true
    competitor=""
  fi
done
