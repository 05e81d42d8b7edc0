"""`use_sim_time:=true` with an rclpy /clock publisher (rosgraph_msgs/msg/Clock) at 1 kHz: the
node publishes nothing before the first /clock, then stamps every tick with the simulated time,
one tick per simulated millisecond, and stops when the clock stops."""

import threading
import time

import rosqg as r

T0_NS = 1_000 * 1_000_000_000  # simulated time starts at t = 1000 s


class ClockPublisher:
    """Publishes /clock from T0_NS in 1 ms steps at ~1 kHz (absolute schedule), in a thread."""

    def __init__(self, peer):
        from rosgraph_msgs.msg import Clock

        self.Clock = Clock
        # rclcpp's /clock publisher QoS is reliable keep-last; the node's reader is best effort.
        self.pub = peer.publisher(Clock, "/clock", r.reliable(10))
        self.now_ns = T0_NS
        self.sent = 0
        self._run = threading.Event()
        self._quit = threading.Event()
        self._lock = threading.Lock()
        self._thread = threading.Thread(target=self._loop, daemon=True)
        self._thread.start()

    def _loop(self):
        from builtin_interfaces.msg import Time

        next_t = time.monotonic()
        while not self._quit.is_set():
            if not self._run.is_set():
                self._run.wait(0.05)
                next_t = time.monotonic()
                continue
            with self._lock:
                ns = self.now_ns
                self.now_ns += 1_000_000
                self.sent += 1
            self.pub.publish(self.Clock(clock=Time(sec=ns // 1_000_000_000, nanosec=ns % 1_000_000_000)))
            next_t += 0.001
            delay = next_t - time.monotonic()
            if delay > 0:
                time.sleep(delay)

    def start(self):
        self._run.set()

    def pause(self):
        self._run.clear()
        time.sleep(0.01)

    def latest_ns(self):
        with self._lock:
            return self.now_ns - 1_000_000

    def close(self):
        self._quit.set()
        self._run.set()
        self._thread.join(timeout=5)


def test_stamps_follow_an_rclpy_clock(peer):
    from diagnostic_msgs.msg import DiagnosticArray
    from quartic_gait.msg import GaitEvent, GaitState

    states = peer.subscribe(GaitState, "gait_state", r.reliable(20000))
    events = peer.subscribe(GaitEvent, "gait_events", r.reliable(1000, transient_local=True))
    diags = peer.subscribe(DiagnosticArray, "/diagnostics", r.reliable(10))
    clock = ClockPublisher(peer)
    try:
        with r.NodeProcess(args=["--ros-args", "-p", "use_sim_time:=true"]) as node:
            r.wait_until(lambda: clock.pub.get_subscription_count() and
                         len(peer.node.get_publishers_info_by_topic("/gait_state")), 30,
                         what="the node's /clock reader and gait_state writer")
            time.sleep(1.0)
            assert states.count() == 0, "published before the first /clock"

            clock.start()
            r.wait_until(lambda: states.count(), 10, what="gait_state after the first /clock")
            time.sleep(3.0)
            clock.pause()
            latest = clock.latest_ns()
            time.sleep(0.5)
            got = states.take()
            time.sleep(0.5)
            after_pause = states.take()
            evs, ds = events.take(), diags.take()
            assert node.alive(), node.log()
    finally:
        clock.close()

    ns = [r.stamp_ns(s.header.stamp) for s in got]
    # Simulated time, on the 1 ms grid from the first /clock, one tick per simulated ms.
    assert T0_NS <= ns[0] < T0_NS + 100_000_000, ns[0]
    assert ns[-1] <= latest + 1_000_000, (ns[-1], latest)
    assert latest - ns[-1] < 20_000_000, "the node's stamps lag the clock by more than 20 ms"
    assert {b - a for a, b in zip(ns, ns[1:])} == {1_000_000}
    sim_ms = (latest - T0_NS) // 1_000_000
    assert len(got) > 0.95 * sim_ms, (len(got), sim_ms)
    # The clock stopped: so did the loop.
    assert not after_pause, len(after_pause)
    # Events and diagnostics in simulated time too (never the system time).
    assert evs and all(T0_NS <= r.stamp_ns(e.header.stamp) <= latest for e in evs)
    assert ds and all(r.stamp_ns(d.header.stamp) <= latest for d in ds)
    assert any(r.stamp_ns(d.header.stamp) >= T0_NS for d in ds)
    # With simulated time the rate is ticks per simulated second (1 kHz however fast the clock
    # runs), and the real-time factor says how fast it ran against the wall clock.
    running = [r.diag_values(d) for d in ds if r.stamp_ns(d.header.stamp) >= T0_NS]
    running = [v for v in running if float(v.get("realtime_factor", "0")) > 0.5]
    assert running, [r.diag_values(d) for d in ds]
    for v in running:
        assert abs(float(v["rate_hz_achieved"]) - r.RATE_HZ) < 1.0, v
        assert 0.5 < float(v["realtime_factor"]) < 1.5, v
