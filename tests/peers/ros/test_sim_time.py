"""`use_sim_time:=true` with an rclpy /clock publisher (rosgraph_msgs/msg/Clock) at 1 kHz: the
node publishes nothing before the first /clock, then stamps every tick with the simulated time,
one tick per simulated millisecond, and stops when the clock stops. Checked on the stamps
against the clock values this peer published, never against when it received them."""

import threading
import time

import rosqg as r

T0_NS = 1_000 * 1_000_000_000  # simulated time starts at t = 1000 s


class ClockPublisher:
    """Publishes /clock in a thread. Until `hold` nothing; held, the latest value again every
    10 ms (the node's /clock reader is best effort, keep last 1: a value published once can be
    lost or overwritten, a held one cannot); running, 1 ms steps at ~1 kHz on an absolute
    schedule (a late step is caught up, never skipped)."""

    def __init__(self, peer):
        from rosgraph_msgs.msg import Clock

        self.Clock = Clock
        # rclcpp's /clock publisher QoS is reliable keep-last; the node's reader is best effort.
        self.pub = peer.publisher(Clock, "/clock", r.reliable(10))
        self._latest = T0_NS
        self._mode = "off"
        self._lock = threading.Lock()
        self._thread = threading.Thread(target=self._loop, daemon=True)
        self._thread.start()

    def _publish(self, ns: int):
        from builtin_interfaces.msg import Time

        self.pub.publish(self.Clock(clock=Time(sec=ns // 1_000_000_000, nanosec=ns % 1_000_000_000)))

    def _loop(self):
        next_t = time.monotonic()
        while True:
            with self._lock:
                mode = self._mode
                if mode == "run":
                    self._latest += 1_000_000
                ns = self._latest
            if mode == "quit":
                return
            if mode != "run":
                if mode == "hold":
                    self._publish(ns)
                time.sleep(0.01)
                next_t = time.monotonic()
                continue
            self._publish(ns)
            next_t += 0.001
            delay = next_t - time.monotonic()
            if delay > 0:
                time.sleep(delay)

    def _set(self, mode: str):
        with self._lock:
            self._mode = mode

    def hold(self):
        self._set("hold")

    def run(self):
        self._set("run")

    def latest_ns(self):
        with self._lock:
            return self._latest

    def close(self):
        self._set("quit")
        self._thread.join(timeout=5)


def test_stamps_follow_an_rclpy_clock(peer):
    from diagnostic_msgs.msg import DiagnosticArray
    from quartic_gait.msg import GaitEvent, GaitState

    states = peer.subscribe(GaitState, "gait_state", r.reliable(20000))
    events = peer.subscribe(GaitEvent, "gait_events", r.reliable(1000, transient_local=True))
    diags = peer.subscribe(DiagnosticArray, "/diagnostics", r.reliable(100))
    clock = ClockPublisher(peer)
    sim_seconds = 2
    try:
        with r.NodeProcess(args=["--ros-args", "-p", "use_sim_time:=true"]) as node:
            r.wait_until(lambda: clock.pub.get_subscription_count() and
                         len(peer.node.get_publishers_info_by_topic("/gait_state")),
                         what="the node's /clock reader and gait_state writer")
            time.sleep(1.0)
            assert states.count() == 0, "published before the first /clock"

            # The first /clock value, held: the node's first tick is stamped with it.
            clock.hold()
            r.wait_until(lambda: states.count(), what="gait_state after the first /clock")
            # The clock runs for `sim_seconds` of simulated time, then stands still at `latest`.
            clock.run()
            r.wait_until(lambda: clock.latest_ns() >= T0_NS + sim_seconds * 1_000_000_000,
                         what=f"{sim_seconds} s of simulated time published")
            clock.hold()
            latest = clock.latest_ns()
            # Every tick up to the clock's last value reaches this peer (late under load) ...
            r.wait_until(lambda: r.stamp_ns(states.peek()[-1].header.stamp) >= latest, 2 * r.WAIT,
                         what="the tick stamped with the clock's last value")
            # ... and none after it while the clock stands still.
            time.sleep(0.5)
            got = states.take()
            r.wait_until(lambda: [d for d in diags.peek() if r.stamp_ns(d.header.stamp) >= latest],
                         what="diagnostics of the held clock")
            evs, ds = events.take(), diags.take()
            assert node.alive(), node.log()
    finally:
        clock.close()

    # Simulated time: every stamp is a value of the clock, one tick per simulated millisecond
    # from its first value to its last, none skipped, none repeated, none beyond.
    ns = r.tick_stamps(got)
    assert ns[0] == T0_NS, (ns[0], T0_NS)
    assert ns[-1] == latest, (ns[-1], latest)
    r.assert_contiguous(ns, what="gait_state under simulated time")
    assert len(ns) == (latest - T0_NS) // 1_000_000 + 1
    # Events and diagnostics in simulated time too (never the system time).
    assert evs and all(T0_NS <= r.stamp_ns(e.header.stamp) <= latest for e in evs)
    assert ds and all(r.stamp_ns(d.header.stamp) <= latest for d in ds)
    assert any(r.stamp_ns(d.header.stamp) >= T0_NS for d in ds)
    # With simulated time the rate is ticks per simulated second (1 kHz however fast the clock
    # runs), and the real-time factor says how fast it ran against the wall clock: above 0 in a
    # window where the clock moved; up to 1 when this peer keeps its 1 kHz, more in a window
    # that catches up a late stretch (the schedule is absolute, never ahead of the wall clock
    # over the run). How fast the clock actually ran under load is this peer's, not asserted.
    values = [r.diag_values(d) for d in ds if r.stamp_ns(d.header.stamp) >= T0_NS]
    running = [v for v in values if float(v.get("realtime_factor", "0")) > 0]
    assert running, values
    for v in running:
        assert abs(float(v["rate_hz_achieved"]) - r.RATE_HZ) < 1.0, v
        assert float(v["realtime_factor"]) < 2.0, v
