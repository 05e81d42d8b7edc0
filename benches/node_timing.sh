#!/usr/bin/env bash
# 30 s timing run: quartic_gait_node at 1 kHz with a Cyclone DDS peer and, in the same run, a
# bare reference timer loop (benches/ref_timer.c: clock_nanosleep on absolute 1 ms deadlines,
# no model, no DDS). Runs inside a private network namespace when possible.
#
#   benches/node_timing.sh [SECONDS]      (needs QG_PYTHON or .venv with cyclonedds)
#
# Reports: the node's wake-up lateness p50/p99/max beside the reference loop's (goal: p99 within
# 1.5x reference + 20 us), compute-and-hand-off p50/p99 per tick (goal p99 <= 20 us), the peer's
# stamp-to-receive latency p50/p99, node CPU (goal <= 10 % of one core), mean rate over the run.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
secs="${1:-30}"
py="${QG_PYTHON:-$root/.venv/bin/python}"
if [ "${QG_IN_NETNS:-}" != 1 ]; then
  (cd "$root" && cargo build --release --bin quartic_gait_node)
  out="$(mktemp -d)"
  cc -O2 -o "$out/ref_timer" "$root/benches/ref_timer.c"
  QG_IN_NETNS=1 QG_BENCH_DIR="$out" exec "$root/tests/netns_run.sh" "$0" "$secs"
fi
out="$QG_BENCH_DIR"
export ROS_DOMAIN_ID="${QG_DOMAIN_ID:-78}" ROS_LOCALHOST_ONLY=1 QG_DOMAIN_ID="${QG_DOMAIN_ID:-78}"
node="${QG_NODE_BIN:-$root/target/release/quartic_gait_node}"
# shellcheck disable=SC2086
"$node" ${QG_NODE_ARGS:-} > "$out/node.log" 2>&1 &
node_pid=$!
trap 'kill -INT $node_pid 2>/dev/null || true' EXIT
PYTHONPATH="$root/tests/peers:$root/tests/peers/ros" timeout $((secs + 60)) "$py" "$root/tests/peers/node_bench_peer.py" "$secs" > "$out/peer.json" &
peer_pid=$!
# Let discovery settle, then measure node CPU and the reference loop over the same window.
sleep 3
read -r u0 s0 < <(awk '{print $14, $15}' "/proc/$node_pid/stat")
t0=$(date +%s.%N)
"$out/ref_timer" "$((secs - 5))" > "$out/ref.json"
read -r u1 s1 < <(awk '{print $14, $15}' "/proc/$node_pid/stat")
t1=$(date +%s.%N)
wait "$peer_pid" || true
kill -INT "$node_pid"
wait "$node_pid" || true
trap - EXIT
hz=$(getconf CLK_TCK)
cpu=$(echo "($u1 + $s1 - $u0 - $s0) / $hz / ($t1 - $t0) * 100" | bc -l)
summary=$(grep '^QG_SUMMARY ' "$out/node.log" | sed 's/^QG_SUMMARY //')
"$py" - "$summary" "$(cat "$out/ref.json")" "$(cat "$out/peer.json")" "$cpu" <<'PY'
import json, sys
node, ref, peer, cpu = json.loads(sys.argv[1]), json.loads(sys.argv[2]), json.loads(sys.argv[3]), float(sys.argv[4])
goal = 1.5 * ref["wake_p99_us"] + 20
print(f"node ticks            {node['ticks']} over {node['elapsed_s']:.2f} s, mean rate {node['mean_rate_hz']:.3f} Hz"
      f" ({(node['mean_rate_hz'] / 1000 - 1) * 100:+.4f} %), contiguous={node['contiguous']}, overruns {node['overruns']},"
      f" drops {node['sample_drops']}")
print(f"wake-up lateness      node p50 {node['wake_p50_us']:.1f} / p99 {node['wake_p99_us']:.1f} / max {node['wake_max_us']:.1f} us")
print(f"                      ref  p50 {ref['wake_p50_us']:.1f} / p99 {ref['wake_p99_us']:.1f} / max {ref['wake_max_us']:.1f} us"
      f"  (goal node p99 <= {goal:.1f} us: {'met' if node['wake_p99_us'] <= goal else 'NOT met'})")
print(f"compute + hand-off    p50 {node['compute_p50_us']:.1f} / p99 {node['compute_p99_us']:.1f} us"
      f"  (goal p99 <= 20 us: {'met' if node['compute_p99_us'] <= 20 else 'NOT met'})")
if "latency_p50_us" in peer:
    print(f"stamp-to-receive      p50 {peer['latency_p50_us']:.1f} / p99 {peer['latency_p99_us']:.1f} us ({peer['received']} samples at the peer,"
          f" {peer['received_per_s']:.0f} /s)")
print(f"node CPU              {cpu:.1f} % of one core (goal <= 10 %)")
PY
