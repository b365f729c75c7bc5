#!/usr/bin/env bash
# One lane of a fuzz campaign: the given targets one after another, each until 10^7
# executions or its share of the time left before DEADLINE (UTC, HH:MM), whichever comes
# first; time a target does not use goes to the ones after it. A target that stops on a
# finding is started again for the rest of its share (its crash input is in
# fuzz/artifacts/<target>/).
#   fuzz/scripts/campaign.sh BIN_DIR 19:10 calls deserialize
# BIN_DIR holds the built targets (cargo fuzz build -O [-s none]); corpora are
# fuzz/corpus/<target> (written), fuzz/seeds/<target> and fuzz/regressions/<target> (read);
# logs go to target/campaign/<target>.log.
set -uo pipefail
cd "$(dirname "$0")/../.."
bin=$1 deadline=$2
shift 2
end=$(date -u -d "$deadline" +%s)
out=target/campaign
mkdir -p "$out"
left=$#
for t in "$@"; do
  now=$(date -u +%s)
  share=$(( (end - now) / left ))
  left=$((left - 1))
  [ "$share" -gt 30 ] || { echo "$t: no time left"; continue; }
  stop=$((now + share))
  mkdir -p "fuzz/corpus/$t" "fuzz/artifacts/$t"
  extra=()
  for d in "fuzz/seeds/$t" "fuzz/regressions/$t"; do [ -d "$d" ] && extra+=("$d"); done
  run=0 done_runs=0
  while :; do
    now=$(date -u +%s)
    [ $((stop - now)) -gt 10 ] || break
    run=$((run + 1))
    echo "== $t run $run: $(date -u +%T), up to $((stop - now)) s, $((10000000 - done_runs)) executions" >> "$out/$t.log"
    "$bin/$t" "fuzz/corpus/$t" "${extra[@]}" -runs=$((10000000 - done_runs)) -max_total_time=$((stop - now)) \
      -seed="$run" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
      -artifact_prefix="fuzz/artifacts/$t/" >> "$out/$t.log" 2>&1
    rc=$?
    n=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$out/$t.log" | tail -1 | grep -o '[0-9]*$')
    done_runs=$((done_runs + ${n:-0}))
    echo "== $t run $run ended: exit $rc, $n executions (total $done_runs), $(date -u +%T)" >> "$out/$t.log"
    [ "$rc" -ne 0 ] || break
    [ "$done_runs" -lt 10000000 ] || break
  done
  echo "$t: $done_runs executions in $run run(s)"
done
