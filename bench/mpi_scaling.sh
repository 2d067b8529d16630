#!/usr/bin/env bash
# Wall time of the robot sweep and of a 1000-start robot identification, in one
# process and across MPI ranks, interleaved (A B C D A B C D ...), medians:
#   bash bench/mpi_scaling.sh BUILD_DIR [REPS]    (its attain and attain-mpi)
# Rank 0 plans, writes and solves its share on a thread of its own; on a machine of
# C cores the comparison that matters is 1 process x C threads against C ranks x 1
# thread (the MPI path's cost on one machine).
set -euo pipefail
bin="$1/attain" mpi_bin="$1/attain-mpi" reps=${2:-3}
root="$(cd "$(dirname "$0")/.." && pwd)"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
tmp=$(mktemp -d)
sed 's/^starts = .*/starts = 1000/' "$root/specs/identify_cylindrical_robot.toml" > "$tmp/id1000.toml"
cores=$(nproc)
configs=("1 1" "1 $cores" "$cores 1")
wall() {  # ranks threads command spec -> "command-seconds run-seconds" (the run's own: no mpirun start)
  local t0 t1
  t0=$(date +%s.%N)
  if [ "$1" -eq 1 ]; then "$bin" "$3" "$4" -o "$tmp/out.h5" --overwrite --threads "$2" > /dev/null 2>&1
  else mpirun -np "$1" --bind-to none "$mpi_bin" "$3" "$4" -o "$tmp/out.h5" --overwrite --threads "$2" > /dev/null 2>&1; fi
  t1=$(date +%s.%N)
  echo "$(echo "$t1 - $t0" | bc),$(/usr/bin/python3 -c "import h5py; print(h5py.File('$tmp/out.h5').attrs['wall_seconds'])")"
}
echo "CPU: $(lscpu | sed -n 's/^Model name: *//p' | head -1); $cores cores; $reps interleaved repetitions, medians"
for job in "sweep $root/specs/cylindrical_robot.toml" "identify $tmp/id1000.toml"; do
  set -- $job
  declare -A times=()
  for ((r = 0; r < reps; ++r)); do
    for c in "${configs[@]}"; do
      set -- $c; ranks=$1 threads=$2
      set -- $job
      times["$c"]+="$(wall "$ranks" "$threads" "$1" "$2") "
    done
  done
  set -- $job
  echo "$1 $(basename "$2"):"
  for c in "${configs[@]}"; do
    med=$(echo ${times["$c"]} | tr ' ' '\n' | cut -d, -f1 | sort -g | awk '{a[NR]=$1} END {print a[int((NR+1)/2)]}')
    run=$(echo ${times["$c"]} | tr ' ' '\n' | cut -d, -f2 | sort -g | awk '{a[NR]=$1} END {print a[int((NR+1)/2)]}')
    set -- $c
    printf "  %d rank(s) x %d thread(s): command %.3f s, run %.3f s\n" "$1" "$2" "$med" "$run"
  done
  unset times
done
rm -rf "$tmp"
