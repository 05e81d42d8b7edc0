#!/usr/bin/env bash
# Timing run: quartic_gait_node at 1 kHz with a Cyclone DDS peer and, in the same run, a bare
# reference timer loop (benches/ref_timer.c: clock_nanosleep on absolute 1 ms deadlines, no
# model, no DDS) at the node's scheduling policy, and beside them, over the same window, the
# bare ros2-client publisher (benches/bare_publisher.rs: the node's topics, messages and QoS, no
# model, no loop thread) with a peer of its own on the next domain. Runs inside a private
# network namespace when possible.
#
#   benches/node_timing.sh [--load N] [SECONDS]   (needs QG_PYTHON or .venv with cyclonedds)
#
#   --load N        N busy loops beside the run (default 0), each ended by `timeout` after the
#                   run's length and by this script's trap on every exit path.
#   QG_NODE_ARGS    extra node arguments, e.g.
#                   "--ros-args -p realtime_priority:=80 -p lock_memory:=true"; the reference loop
#                   then runs at SCHED_FIFO 80 with mlockall too, so both face the same load
#                   under the same policy.
#   QG_NO_BARE=1    skip the bare publisher.
#   QG_NODE_CPUS, QG_BARE_CPUS   CPU lists (taskset -c) for the node and the bare publisher.
#   QG_PEER_PRIO=N  run the peers at SCHED_FIFO N (stamp-to-receive under load then measures
#                   the node's delivery, not the peer's own wake-ups behind the load).
#   QG_PERF=PATH    also `perf record` the node over its window into PATH.node (perf adds its
#                   own CPU: the figures of such a run are not the node's alone).
#
# Reports: the node's wake-up lateness p50/p99/max beside the reference loop's, over the run and
# after start-up (the first second of ticks excluded; goal: p99 within 1.5x reference + 20 us),
# compute-and-hand-off p50/p99 per tick (goal p99 <= 20 us), the peer's stamp-to-receive
# latency p50/p99, node CPU beside the bare publisher's and the ratio (goal <= 1.2), CPU per
# thread of both, mean rate over the run.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
args=("$@")
# shellcheck source=benches/load.sh
. "$root/benches/load.sh"
take_load_option 0 "$@"
set -- "${ARGS[@]}"
load="$LOAD"
secs="${1:-30}"
py="${QG_PYTHON:-$root/.venv/bin/python}"
export CARGO_TARGET_DIR="${CARGO_TARGET_DIR:-$root/target}"
if [ "${QG_IN_NETNS:-}" != 1 ]; then
  (cd "$root" && cargo build --release --bin quartic_gait_node)
  out="$(mktemp -d)"
  bare=""
  if [ "${QG_NO_BARE:-}" != 1 ]; then
    # The bench binary's path has a hash in it: cargo names it in its JSON messages.
    bare="$(cd "$root" && cargo build --release --bench bare_publisher --message-format=json 2>/dev/null |
      grep -o '"executable":"[^"]*bare_publisher[^"]*"' | tail -n 1 | sed 's/^"executable":"//; s/"$//')"
    [ -x "$bare" ] || { echo "bare_publisher not built" >&2; exit 1; }
  fi
  cc -O2 -o "$out/ref_timer" "$root/benches/ref_timer.c"
  QG_IN_NETNS=1 QG_BENCH_DIR="$out" QG_BARE_BIN="$bare" exec "$root/tests/netns_run.sh" "$0" "${args[@]}"
fi
out="$QG_BENCH_DIR"
export ROS_DOMAIN_ID="${QG_DOMAIN_ID:-78}" ROS_LOCALHOST_ONLY=1 QG_DOMAIN_ID="${QG_DOMAIN_ID:-78}"
node="${QG_NODE_BIN:-$root/target/release/quartic_gait_node}"
node_args="${QG_NODE_ARGS:-}"

# The node's policy, read from its arguments, for the reference loop.
# (`realtime_priority`, not `dds_realtime_priority`: the character before it is not `_`.)
prio=$(sed -n 's/\(^\|.*[^_]\)realtime_priority:=\([0-9]*\).*/\2/p' <<<"$node_args")
prio="${prio:-0}"
lock=0
if grep -q 'lock_memory:=true' <<<"$node_args"; then lock=1; fi
dds_prio=$(sed -n 's/.*dds_realtime_priority:=\([0-9]*\).*/\1/p' <<<"$node_args")

# Every child is listed here and stopped by the trap, whichever way the script ends.
pids=()
stop_all() {
  for p in "${pids[@]}"; do kill -INT "$p" 2>/dev/null || true; done
  sleep 0.5
  for p in "${pids[@]}"; do kill -KILL "$p" 2>/dev/null || true; done
}
trap stop_all EXIT
trap 'exit 130' INT TERM

# Busy loops, each bounded by `timeout` to the run's whole length (the run plus
# discovery), so none can outlive the run even if this script is killed with SIGKILL.
BUSY=()
start_busy_loops "$load" $((2 * secs + 60))
pids+=("${BUSY[@]}")

# Sums utime+stime (clock ticks) per thread of PID: "tid name ticks" lines.
thread_ticks() {
  for f in /proc/"$1"/task/*/stat; do
    # The name is in parentheses and may hold spaces: split after the last ')'.
    awk '{ s = $0; i = index(s, ") "); name = substr(s, index(s, "(") + 1, i - index(s, "(") - 1);
           split(substr(s, i + 2), a, " "); gsub(/ /, "_", name); printf "%s %s %d ", FILENAME, name, a[12] + a[13] }' "$f" 2>/dev/null || true
    # Context switches: the thread's wake-ups (voluntary) and preemptions.
    awk '/^voluntary_ctxt_switches/ { v = $2 } /^nonvoluntary_ctxt_switches/ { n = $2 } END { print v + n }' \
      "${f%/stat}/status" 2>/dev/null || echo 0
  done
}
proc_ticks() { awk '{ s = $0; i = index(s, ") "); split(substr(s, i + 2), a, " "); print a[12] + a[13] }' "/proc/$1/stat"; }

# The peer: at SCHED_FIFO $QG_PEER_PRIO if set, so that under load its own wake-ups do not
# hide the node's delivery (stamp-to-receive is then the node's DDS side plus the wire).
peer_cmd=()
if [ -n "${QG_PEER_PRIO:-}" ]; then peer_cmd=(chrt -f "$QG_PEER_PRIO"); fi

# Starts a program ($1 tag, $2 domain, then the command) and its peer on that domain.
declare -A prog_pid peer_pid
start() {
  local tag="$1" domain="$2"; shift 2
  ROS_DOMAIN_ID="$domain" "$@" > "$out/$tag.log" 2>&1 &
  prog_pid[$tag]=$!
  pids+=($!)
  QG_DOMAIN_ID="$domain" PYTHONPATH="$root/tests/peers:$root/tests/peers/ros" timeout $((secs + 60)) \
    "${peer_cmd[@]}" "$py" "$root/tests/peers/node_bench_peer.py" "$secs" > "$out/$tag.peer.json" &
  peer_pid[$tag]=$!
  pids+=($!)
}
snapshot() {  # $1 tag, $2 0|1: per-thread and process CPU ticks, and the time
  thread_ticks "${prog_pid[$1]}" > "$out/$1.threads$2"
  proc_ticks "${prog_pid[$1]}" > "$out/$1.ticks$2"
  date +%s.%N > "$out/$1.time$2"
}
finish() {  # $1 tag: waits for its peer, stops the program, writes its CPU % and window
  wait "${peer_pid[$1]}" || true
  kill -INT "${prog_pid[$1]}" 2>/dev/null || true
  wait "${prog_pid[$1]}" || true
  local hz
  hz=$(getconf CLK_TCK)
  echo "($(cat "$out/$1.ticks1") - $(cat "$out/$1.ticks0")) / $hz / ($(cat "$out/$1.time1") - $(cat "$out/$1.time0")) * 100" | bc -l > "$out/$1.cpu"
  echo "$(cat "$out/$1.time1") - $(cat "$out/$1.time0")" | bc -l > "$out/$1.window"
}

# The node and the bare publisher run at the same time, each with its own peer on its own
# domain, and their CPU is read over the same window: both see the machine at the same speed
# (run one after the other, the machine's speed moved by more than their difference). Then
# 3 s of discovery, and the window of (SECONDS - 5) s, over which the reference loop runs.
tags=(node)
# shellcheck disable=SC2086
start node "$ROS_DOMAIN_ID" ${QG_NODE_CPUS:+taskset -c "$QG_NODE_CPUS"} "$node" $node_args
if [ -n "${QG_BARE_BIN:-}" ]; then
  # Ends by itself after SECONDS + 2 (the peer's first sample comes after discovery).
  start bare "$((ROS_DOMAIN_ID + 1))" ${QG_BARE_CPUS:+taskset -c "$QG_BARE_CPUS"} "$QG_BARE_BIN" "$((secs + 2))"
  tags+=(bare)
fi
sleep 3
for t in "${tags[@]}"; do snapshot "$t" 0; done
if [ -n "${QG_PERF:-}" ]; then
  # A sampled profile of the window (software clock: this VM has no PMU); bounded by -- sleep.
  perf record -q -e cpu-clock -F 1999 -g -p "${prog_pid[node]}" -o "$QG_PERF.node" -- sleep "$((secs - 5))" \
    > "$out/node.perf.log" 2>&1 &
  pids+=($!)
fi
"$out/ref_timer" "$((secs - 5))" 1000000 "$prio" "$lock" > "$out/ref.json"
for t in "${tags[@]}"; do snapshot "$t" 1; done
for t in "${tags[@]}"; do finish "$t"; done

summary=$(grep '^QG_SUMMARY ' "$out/node.log" | sed 's/^QG_SUMMARY //')
"$py" - "$summary" "$out" "$load" "$prio" "$lock" "$(getconf CLK_TCK)" "${dds_prio:-0}" <<'PY'
import json, os, sys
node, out = json.loads(sys.argv[1]), sys.argv[2]
load, prio, lock, hz = int(sys.argv[3]), int(sys.argv[4]), int(sys.argv[5]), int(sys.argv[6])
dds_prio = int(sys.argv[7] or 0)
ref = json.load(open(os.path.join(out, "ref.json")))
def rd(name, default=None):
    p = os.path.join(out, name)
    return open(p).read().strip() if os.path.exists(p) and os.path.getsize(p) else default
peer = json.loads(rd("node.peer.json", "{}"))
cpu = float(rd("node.cpu"))
policy = f"SCHED_FIFO {prio}" if prio else "SCHED_OTHER"
peer_prio = os.environ.get("QG_PEER_PRIO", "")
print(f"conditions            {load} busy loop(s); node loop and reference at {policy}{', mlockall' if lock else ''};"
      f" node DDS side at {'SCHED_FIFO ' + str(dds_prio) if dds_prio else 'SCHED_OTHER'};"
      f" peers at {'SCHED_FIFO ' + peer_prio if peer_prio else 'SCHED_OTHER'}"
      f"{'; node and bare publisher side by side' if rd('bare.cpu') else ''}")
goal = 1.5 * ref["wake_p99_us"] + 20
print(f"node ticks            {node['ticks']} over {node['elapsed_s']:.2f} s, mean rate {node['mean_rate_hz']:.3f} Hz"
      f" ({(node['mean_rate_hz'] / 1000 - 1) * 100:+.4f} %), contiguous={node['contiguous']}, overruns {node['overruns']},"
      f" drops {node['sample_drops']}, watchdog takeovers {node.get('watchdog_takeovers', 0)}")
print(f"wake-up lateness      node p50 {node['wake_p50_us']:.1f} / p99 {node['wake_p99_us']:.1f} / max {node['wake_max_us']:.1f} us")
if "steady_wake_p99_us" in node:
    sgoal = 1.5 * ref.get("steady_wake_p99_us", ref["wake_p99_us"]) + 20
    smax = 1.5 * ref.get("steady_wake_max_us", ref["wake_max_us"]) + 200
    print(f"  after start-up      node p99 {node['steady_wake_p99_us']:.1f} / max {node['steady_wake_max_us']:.1f} us,"
          f" overruns {node.get('steady_overruns', '?')}  (goals p99 <= {sgoal:.1f}: "
          f"{'met' if node['steady_wake_p99_us'] <= sgoal else 'NOT met'}, max <= {smax:.1f}: "
          f"{'met' if node['steady_wake_max_us'] <= smax else 'NOT met'})")
    print(f"  start-up (1st s)    node max {node.get('startup_wake_max_us', 0):.1f} us,"
          f" overruns {node['overruns'] - node.get('steady_overruns', 0)}")
print(f"                      ref  p50 {ref['wake_p50_us']:.1f} / p99 {ref['wake_p99_us']:.1f} / max {ref['wake_max_us']:.1f} us"
      f"  (after its 1st s: p99 {ref.get('steady_wake_p99_us', float('nan')):.1f} / max {ref.get('steady_wake_max_us', float('nan')):.1f} us;"
      f" goal node p99 <= {goal:.1f} us: {'met' if node['wake_p99_us'] <= goal else 'NOT met'})")
print(f"compute + hand-off    p50 {node['compute_p50_us']:.1f} / p99 {node['compute_p99_us']:.1f} us"
      f"  (goal p99 <= 20 us: {'met' if node['compute_p99_us'] <= 20 else 'NOT met'})")
if "latency_p50_us" in peer:
    print(f"stamp-to-receive      p50 {peer['latency_p50_us']:.1f} / p99 {peer['latency_p99_us']:.1f} us ({peer['received']} samples at the peer,"
          f" {peer['received_per_s']:.0f} /s)")
print(f"node CPU              {cpu:.1f} % of one core")
def threads(tag):
    a, b = rd(f"{tag}.threads0"), rd(f"{tag}.threads1")
    window = float(rd(f"{tag}.window", "0") or 0)
    if not a or not b or window <= 0:
        return
    before = {l.split()[0]: (int(l.split()[2]), int(l.split()[3])) for l in a.splitlines() if len(l.split()) == 4}
    rows, switches = {}, {}
    for l in b.splitlines():
        if len(l.split()) != 4:
            continue
        f, name, ticks, sw = l.split()
        t0, s0 = before.get(f, (0, 0))
        rows[name] = rows.get(name, 0) + int(ticks) - t0
        switches[name] = switches.get(name, 0) + int(sw) - s0
    order = sorted(rows.items(), key=lambda x: -x[1])
    parts = [f"{n} {t / hz / window * 100:.1f}" for n, t in order if t > 0]
    print(f"  {tag} per thread     " + ", ".join(parts) + " (% of one core)")
    parts = [f"{n} {switches[n] / window:.0f}" for n, t in order if t > 0]
    print(f"  {tag} switches       " + ", ".join(parts) + " (context switches per second)")
threads("node")
bare = rd("bare.cpu")
if bare is not None:
    b = float(bare)
    bpeer = json.loads(rd("bare.peer.json", "{}"))
    print(f"bare publisher CPU    {b:.1f} % of one core; node / bare = {cpu / b:.2f} (goal <= 1.2:"
          f" {'met' if cpu <= 1.2 * b else 'NOT met'}); its peer received {bpeer.get('received_per_s', 0):.0f} /s")
    threads("bare")
    blog = rd("bare.log", "")
    last = [l for l in blog.splitlines() if l.startswith("{")]
    if last:
        print(f"  bare publisher      {last[-1]}")
PY
