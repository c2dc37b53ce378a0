#!/usr/bin/env bash
# Re-measure the benchmarks of docs/performance.md: each criterion bench (release build)
# under /usr/bin/time, so that the process's CPU time (user + sys, all threads) is printed
# beside its wall time, with the load average before and after (the machine is shared).
# Criterion's per-iteration numbers are wall time; the process totals include set-up.
#   benches/measure.sh                 # every bench but Fig. 9 (a minute of CPU per iteration)
#   benches/measure.sh "diagrams figure9"
set -euo pipefail
cd "$(dirname "$0")/.."
runs=("integrator" "notebook" "sweep" "curves" "diagrams figure6|branch_p6")
[ $# -gt 0 ] && runs=("$@")
echo "commit $(git rev-parse --short HEAD), $(date -u +%Y-%m-%dT%H:%MZ), $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs)"
for r in "${runs[@]}"; do
  read -r bench filter <<<"$r"
  echo "=== $bench ${filter:-} load before: $(cut -d' ' -f1-3 /proc/loadavg)"
  /usr/bin/time -f "process: wall %e s, CPU %U s user + %S s sys" \
    cargo bench --bench "$bench" -- ${filter:+"$filter"} 2>&1 |
    grep -E "^[a-z0-9_/ ,.()-]+$|time:|process:" | grep -v "^Benchmarking" || true
  echo "=== load after: $(cut -d' ' -f1-3 /proc/loadavg)"
done
