"""How the peer tests wait and what they assert on the node's own output, shared by the rclpy
peers (rosqg) and the Cyclone DDS peers (qg_peer); plain Python, any message type with a
std_msgs/Header (`header.stamp.sec`, `.nanosec`) and diagnostic_msgs/DiagnosticArray fields.

A peer test asserts what the node does: the stamps it published (spacing, contiguity), its own
counters (/diagnostics, QG_SUMMARY), the values. It waits for the condition it needs, bounded in
time, and never for a fixed time: on a loaded machine a Python peer takes the 1 kHz streams
seconds late (rclpy's executor falls behind first), while the node keeps its ticks. How fast a
peer receives is a benchmark figure (benches/node_timing.sh), not a test's.
"""

import time

# The bound of a wait for something the node does within a second or two when the machine is
# idle; reached only on failure, so generous.
WAIT = 30.0

TICK_NS = 1_000_000  # 1 kHz, the default rate_hz


def wait_until(pred, timeout: float = WAIT, step: float = 0.02, what: str = "condition"):
    """Polls `pred` until it returns a truthy value, which it returns, or `timeout` seconds pass
    (then AssertionError naming `what`)."""
    end = time.monotonic() + timeout
    while True:
        v = pred()
        if v:
            return v
        if time.monotonic() >= end:
            raise AssertionError(f"timed out after {timeout} s waiting for {what}")
        time.sleep(step)


def header_ns(msg) -> int:
    """A stamped message's header stamp (ns)."""
    st = msg.header.stamp
    return st.sec * 1_000_000_000 + st.nanosec


def assert_contiguous(ns: list[int], period_ns: int = TICK_NS, what: str = "stamps", diags=()):
    """The node's tick stamps: consecutive ticks `period_ns` apart, none missing or repeated.
    On failure the message lists the gaps and the node's own drop counters from `diags` (a
    gap the node did not count was lost between its writer and this reader)."""
    assert len(ns) >= 2, f"{what}: only {len(ns)}"
    bad = [(i, b - a) for i, (a, b) in enumerate(zip(ns, ns[1:])) if b - a != period_ns]
    if bad:
        drops = [diagnostics_values(d).get("dropped_samples") for d in diags]
        raise AssertionError(f"{what}: {len(bad)} steps of {len(ns) - 1} not {period_ns} ns, first "
                             f"(index, step ns) {bad[:5]}; the node's dropped_samples {drops}")


def assert_every_tick_published(summary, what: str = "the node"):
    """The node's own account at exit (QG_SUMMARY): it drained every tick index from the first
    to the last and its loop's queue dropped none, i.e. it published every tick."""
    assert summary is not None, f"{what}: no QG_SUMMARY line"
    assert summary["contiguous"] and summary["sample_drops"] == 0, summary


def assert_ticks_received(ns: list[int], period_ns: int = TICK_NS, what: str = "stamps", diags=()):
    """The tick stamps a reliable reader received: on the tick grid, strictly in order, and with
    at most 1 % of the steps longer than one tick. The node publishes every tick (its own
    account: `assert_every_tick_published`); its per-tick writers keep the last 10 samples, so a
    reader starved for longer than that on a loaded machine (its socket buffer overflowing)
    loses samples reliable delivery can no longer repair: the transport's, not the node's."""
    assert len(ns) >= 2, f"{what}: only {len(ns)}"
    steps = [b - a for a, b in zip(ns, ns[1:])]
    off_grid = [(i, dt) for i, dt in enumerate(steps) if dt <= 0 or dt % period_ns]
    gaps = [(i, dt) for i, dt in enumerate(steps) if dt > period_ns and not dt % period_ns]
    drops = [diagnostics_values(d).get("dropped_samples") for d in diags]
    assert not off_grid, f"{what}: steps off the {period_ns} ns grid or backwards (index, ns) {off_grid[:5]}"
    assert len(gaps) <= 0.01 * len(steps), \
        f"{what}: {len(gaps)} gaps in {len(steps)} steps (index, ns) {gaps[:5]}; node dropped_samples {drops}"
    if gaps:
        print(f"{what}: {len(gaps)} gaps in {len(steps)} steps at this reader (index, ns) {gaps[:5]}")


def diagnostics_values(d) -> dict[str, str]:
    """The key-value pairs of a DiagnosticArray, all statuses together."""
    return {kv.key: kv.value for s in d.status for kv in s.values}


def _level(status) -> int:
    # `byte`: bytes in rclpy, an int in Cyclone's IDL types.
    lv = status.level
    return lv[0] if isinstance(lv, bytes) else int(lv)


def assert_diagnostics_at_1hz(diags, at_least: int = 3):
    """/diagnostics closes a window every second of the node's steady clock, on an absolute
    schedule: consecutive stamps typically a second apart (median within 20 %), never two
    windows at once (no step under 0.2 s). A longer step is a window closed late, after the
    publishing thread was held up (the machine, not the rate): allowed, and named on failure."""
    assert len(diags) >= at_least, len(diags)
    ns = [header_ns(d) for d in diags]
    steps = [(b - a) * 1e-9 for a, b in zip(ns, ns[1:])]
    median = sorted(steps)[len(steps) // 2]
    late = [(round(dt, 3), diagnostics_values(d)) for dt, d in zip(steps, diags[1:]) if dt > 1.5]
    assert 0.8 < median < 1.2 and min(steps) > 0.2, f"steps {steps}; windows after a long step {late}"


def assert_diagnostics_healthy(diags):
    """Every full window received: nothing dropped, the rate the node counted near its target.

    The node's window rate is ticks per second of its publishing thread's clock, so under load
    it moves by that thread's wake-up (a few %), and the node then says WARN "tick rate off
    target" for the window: its honest report, not a failure here. How close the rate stays to
    1 kHz under load is benches/node_timing.sh's figure. The first window received may be the
    node's first, which starts before its first tick: not judged."""
    ok, warn = 0, 1
    for d in diags[1:]:
        st = d.status[0]
        v = {kv.key: kv.value for kv in st.values}
        assert v["dropped_samples"] == "0" and v["dropped_events"] == "0", v
        target = float(v["rate_hz_target"])
        assert abs(float(v["rate_hz_achieved"]) - target) < 0.1 * target, v
        assert _level(st) == ok or (_level(st) == warn and st.message == "tick rate off target"), \
            (st.level, st.message)
