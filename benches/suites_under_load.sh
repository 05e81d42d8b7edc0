#!/usr/bin/env bash
# The DDS peer suites, ROUNDS times each, beside N busy loops (default 2, one per core of the
# 2-core CI machine): how often each passes on a loaded machine. A suite that fails by timing
# here would fail CI by chance.
#
#   benches/suites_under_load.sh [--load N] [ROUNDS] [SUITE...]
#
# Suites default to the ones that talk to a live peer: node_peer, node_rclpy, node_secure,
# secure_cyclone, anchor_mujoco. Needs the peers' environment as .ci/run sets it (QG_PYTHON,
# QG_ROS_PYTHON, QG_ROS_BUILD; QG_REQUIRE_PEERS=1 is set here so a missing peer fails).
# The test binaries are built once (`cargo test --release --no-run`) and run directly.
# Writes one line per run to $QG_OUT/runs.tsv (suite, round, status, seconds) and each failed
# run's output to $QG_OUT/<suite>.<round>.log; QG_OUT defaults to a new temporary directory.
# Touch $QG_OUT/pause to hold the next run (the busy loops stop while paused).
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
# shellcheck source=benches/load.sh
. "$root/benches/load.sh"
take_load_option 2 "$@"
set -- "${ARGS[@]}"
load="$LOAD"
rounds="${1:-20}"
[ $# -gt 0 ] && shift
suites=("$@")
[ ${#suites[@]} -gt 0 ] || suites=(node_peer node_rclpy node_secure secure_cyclone anchor_mujoco)
case "$rounds" in ''|*[!0-9]*) echo "ROUNDS is a count, got '$rounds'" >&2; exit 2 ;; esac
out="${QG_OUT:-$(mktemp -d)}"
mkdir -p "$out"
export QG_REQUIRE_PEERS=1
export CARGO_TARGET_DIR="${CARGO_TARGET_DIR:-$root/target}"

declare -A bin
while read -r exe; do
  name="$(basename "$exe")"
  bin[${name%-*}]="$exe"
done < <(cd "$root" && cargo test --release --no-run --message-format=json 2>/dev/null |
  grep -o '"executable":"[^"]*"' | sed 's/^"executable":"//; s/"$//')
for s in "${suites[@]}"; do
  [ -x "${bin[$s]:-}" ] || { echo "no test binary for suite $s" >&2; exit 2; }
done

BUSY=()
start_load() {
  # Each loop is bounded by `timeout` (an hour) and stopped by stop_load and the trap.
  start_busy_loops "$load" 3600
}
stop_load() {
  for p in "${BUSY[@]}"; do kill "$p" 2>/dev/null || true; done
  for p in "${BUSY[@]}"; do wait "$p" 2>/dev/null || true; done
  BUSY=()
}
trap stop_load EXIT
trap 'exit 130' INT TERM

echo "results in $out"
for r in $(seq 1 "$rounds"); do
  # Fresh loops each round, so their one-hour bound never ends the load early.
  stop_load
  start_load
  for s in "${suites[@]}"; do
    if [ -e "$out/pause" ]; then
      stop_load
      while [ -e "$out/pause" ]; do sleep 5; done
      start_load
    fi
    t0=$(date +%s)
    if (cd "$root" && timeout 900 "${bin[$s]}" > "$out/$s.$r.log" 2>&1); then
      status=pass
      rm -f "$out/$s.$r.log"
    else
      status=FAIL
    fi
    printf '%s\t%s\t%s\t%s\n' "$s" "$r" "$status" "$(( $(date +%s) - t0 ))" | tee -a "$out/runs.tsv"
  done
done
stop_load
echo "passed / runs per suite:"
awk -F'\t' '{ n[$1]++; if ($3 == "pass") p[$1]++ } END { for (s in n) printf "  %-16s %d / %d\n", s, p[s], n[s] }' "$out/runs.tsv"
