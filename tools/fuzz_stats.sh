#!/usr/bin/env bash
# Prints each libFuzzer target's executions (total and per second), new
# corpus units and peak memory from a CTest log of the fuzz tests:
#   bash tools/fuzz_stats.sh build-fuzz/Testing/Temporary/LastTest.log
set -euo pipefail
log=${1:?usage: fuzz_stats.sh LastTest.log}
awk '
  /Testing: / { name = $NF }
  /^stat::number_of_executed_units:/ { runs[name] = $2 }
  /^stat::average_exec_per_sec:/ { rate[name] = $2 }
  /^stat::new_units_added:/ { added[name] = $2 }
  /^stat::peak_rss_mb:/ { rss[name] = $2; order[++n] = name }
  END {
    printf "%-26s %12s %10s %10s %8s\n", "target", "executions", "exec/s", "new units", "rss MB"
    for (i = 1; i <= n; ++i) {
      t = order[i]
      printf "%-26s %12d %10d %10d %8d\n", t, runs[t], rate[t], added[t], rss[t]
    }
  }' "$log"
