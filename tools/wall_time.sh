#!/usr/bin/env bash
# Whole-process wall times: runs a command N times (after one warm-up run)
# and prints the minimum, median and maximum in seconds. The README's
# whole-process figures come from it.
#
#   bash tools/wall_time.sh N command [args...]
set -euo pipefail
if (($# < 2)) || ! [[ $1 =~ ^[1-9][0-9]*$ ]]; then
  echo "usage: bash tools/wall_time.sh N command [args...]   (N: a whole number of runs, at least 1)" >&2
  exit 2
fi
runs=$1
shift
"$@" > /dev/null 2>&1 || { echo "wall_time: '$*' failed (exit $?): nothing timed" >&2; exit 1; }
times=()
for ((i = 0; i < runs; ++i)); do
  start=${EPOCHREALTIME/./}
  "$@" > /dev/null 2>&1 || { echo "wall_time: run $((i + 1)) of '$*' failed" >&2; exit 1; }
  end=${EPOCHREALTIME/./}
  times+=("$(((end - start) / 1000))")
done
sorted=($(printf '%s\n' "${times[@]}" | sort -n))
ms() { printf '%d.%03d' $(($1 / 1000)) $(($1 % 1000)); }
echo "$runs runs of '$*': min $(ms "${sorted[0]}") s, median $(ms "${sorted[$((runs / 2))]}") s, max $(ms "${sorted[$((runs - 1))]}") s"
