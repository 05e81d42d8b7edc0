"""The opt-in managed (lifecycle) node, `-p lifecycle:=true`, driven from rclpy through the
standard lifecycle_msgs services (~/change_state, ~/get_state, ~/get_available_states,
~/get_available_transitions, ~/get_transition_graph) and watched on ~/transition_event, with the
REP / design-article semantics: nothing published until `activate`, nothing after `deactivate`,
`cleanup` back to unconfigured, `shutdown` to finalized, and a clean exit."""

import time

import pytest

import rosqg as r

UNCONFIGURED, INACTIVE, ACTIVE, FINALIZED = 1, 2, 3, 4
TRANSITION_STATES = {10, 11, 12, 13, 14, 15}  # configuring … errorprocessing
CONFIGURE, CLEANUP, ACTIVATE, DEACTIVATE = 1, 2, 3, 4
UNCONFIGURED_SHUTDOWN, INACTIVE_SHUTDOWN, ACTIVE_SHUTDOWN = 5, 6, 7
CONFIGURING, CLEANINGUP, SHUTTINGDOWN, ACTIVATING, DEACTIVATING = 10, 11, 12, 13, 14
# The public transitions as rcl's default state machine registers them (rcl_lifecycle,
# default_state_machine.c): id → (start, transition state); each transition state then ends in
# the primary state of the design article by its on_*_success transition.
PUBLIC = {
    CONFIGURE: (UNCONFIGURED, CONFIGURING), CLEANUP: (INACTIVE, CLEANINGUP),
    ACTIVATE: (INACTIVE, ACTIVATING), DEACTIVATE: (ACTIVE, DEACTIVATING),
    UNCONFIGURED_SHUTDOWN: (UNCONFIGURED, SHUTTINGDOWN), INACTIVE_SHUTDOWN: (INACTIVE, SHUTTINGDOWN),
    ACTIVE_SHUTDOWN: (ACTIVE, SHUTTINGDOWN),
}
SUCCESS = {10: (CONFIGURING, INACTIVE), 20: (CLEANINGUP, UNCONFIGURED), 30: (ACTIVATING, ACTIVE),
           40: (DEACTIVATING, INACTIVE), 50: (SHUTTINGDOWN, FINALIZED)}
LABELS = {CONFIGURE: "configure", CLEANUP: "cleanup", ACTIVATE: "activate", DEACTIVATE: "deactivate",
          UNCONFIGURED_SHUTDOWN: "shutdown", INACTIVE_SHUTDOWN: "shutdown", ACTIVE_SHUTDOWN: "shutdown"}


class Lifecycle:
    """`ros2 lifecycle` against one node."""

    def __init__(self, peer, node: str):
        from lifecycle_msgs import srv

        self.peer, self.node, self.srv = peer, node, srv

    def ready(self, timeout: float):
        for name, typ in (("change_state", self.srv.ChangeState), ("get_state", self.srv.GetState),
                          ("get_available_states", self.srv.GetAvailableStates),
                          ("get_available_transitions", self.srv.GetAvailableTransitions),
                          ("get_transition_graph", self.srv.GetAvailableTransitions)):
            assert self.peer.service_available(typ, f"{self.node}/{name}", timeout), name

    def state(self) -> int:
        return self.peer.call(self.srv.GetState, f"{self.node}/get_state", self.srv.GetState.Request()) \
            .current_state.id

    def change(self, transition: int) -> bool:
        from lifecycle_msgs.msg import Transition

        req = self.srv.ChangeState.Request(transition=Transition(id=transition, label=LABELS[transition]))
        return self.peer.call(self.srv.ChangeState, f"{self.node}/change_state", req).success

    def available_states(self):
        return self.peer.call(self.srv.GetAvailableStates, f"{self.node}/get_available_states",
                              self.srv.GetAvailableStates.Request()).available_states

    def available_transitions(self):
        return self.peer.call(self.srv.GetAvailableTransitions, f"{self.node}/get_available_transitions",
                              self.srv.GetAvailableTransitions.Request()).available_transitions

    def graph(self):
        return self.peer.call(self.srv.GetAvailableTransitions, f"{self.node}/get_transition_graph",
                              self.srv.GetAvailableTransitions.Request()).available_transitions


# The loop rate of this test's node: the transitions and what is published between them do not
# depend on it, and a tenth of the samples keeps a loaded machine's rclpy executor (a few
# hundred messages a second) from falling behind.
RATE_HZ = 100


def _quiet(collectors, seconds: float) -> bool:
    """Nothing received for `seconds` (before the first activate nothing can be in flight)."""
    for c in collectors:
        c.take()
    time.sleep(seconds)
    return all(not c.take() for c in collectors)


def _stamps(msgs) -> list[int]:
    """The header stamps (ns) of stamped messages of any of the node's topics."""
    return [r.stamp_ns(m.header.stamp) for m in msgs]


def test_plain_node_has_no_lifecycle_services(peer):
    from lifecycle_msgs.srv import GetState

    with r.NodeProcess() as node:
        r.Params(peer).ready()
        assert not peer.service_available(GetState, f"{r.fqn()}/get_state", 1.0)
        served = dict(peer.node.get_service_names_and_types_by_node(r.NODE_NAME, "/"))
        assert f"{r.fqn()}/get_parameters" in served, served
        assert not [s for s in served if "state" in s or "transition" in s], served
        assert node.alive(), node.log()


def test_lifecycle_transitions_from_rclpy(peer):
    from diagnostic_msgs.msg import DiagnosticArray
    from geometry_msgs.msg import WrenchStamped
    from lifecycle_msgs.msg import TransitionEvent
    from quartic_gait.msg import GaitEvent, GaitState

    # Deep enough for everything of the run: a peer that falls behind must not lose a sample.
    states = peer.subscribe(GaitState, "gait_state", r.reliable(10000))
    forces = peer.subscribe(WrenchStamped, "leg_force", r.reliable(10000))
    events = peer.subscribe(GaitEvent, "gait_events", r.reliable(1000, transient_local=True))
    diags = peer.subscribe(DiagnosticArray, "/diagnostics", r.reliable(100))
    transitions = peer.subscribe(TransitionEvent, f"{r.fqn()}/transition_event", r.reliable(100))
    quiet = [states, forces, events, diags]
    with r.NodeProcess(args=["--ros-args", "-p", "lifecycle:=true", "-p", f"rate_hz:={RATE_HZ}"]) as node:
        lc = Lifecycle(peer, r.fqn())
        time.sleep(0.5)
        assert node.alive(), f"the node exited: {node.log()[-2000:]}"
        try:
            lc.ready(20)
        except AssertionError:
            raise AssertionError(f"no lifecycle services; node output:\n{node.log()[-2000:]}")
        assert lc.state() == UNCONFIGURED
        ids = {s.id for s in lc.available_states()}
        assert {UNCONFIGURED, INACTIVE, ACTIVE, FINALIZED} | TRANSITION_STATES <= ids, ids
        graph = {(t.transition.id, t.start_state.id, t.goal_state.id) for t in lc.graph()}
        assert {(i, a, b) for i, (a, b) in PUBLIC.items()} <= graph, graph
        assert {(i, a, b) for i, (a, b) in SUCCESS.items()} <= graph, graph
        assert {t.transition.id for t in lc.available_transitions()} == {CONFIGURE, UNCONFIGURED_SHUTDOWN}
        r.wait_until(lambda: len(peer.node.get_publishers_info_by_topic("/gait_state")), 20,
                     what="the gait_state publisher on the graph")
        assert _quiet(quiet, 1.5), "published while unconfigured"

        assert not lc.change(ACTIVATE), "activate accepted from unconfigured"
        assert lc.state() == UNCONFIGURED

        assert lc.change(CONFIGURE) and lc.state() == INACTIVE
        assert {t.transition.id for t in lc.available_transitions()} == {CLEANUP, ACTIVATE, INACTIVE_SHUTDOWN}
        assert _quiet(quiet, 1.5), "published while inactive"

        # Active: every tick, stamped in system time from the activation on.
        t_activate = time.time_ns()
        assert lc.change(ACTIVATE) and lc.state() == ACTIVE
        r.wait_count(states, 2 * RATE_HZ, what="gait_state once active")
        r.wait_count(forces, 2 * RATE_HZ, what="leg_force once active")
        ns = _stamps(states.peek())
        r.assert_contiguous(ns, 1_000_000_000 // RATE_HZ, what="gait_state once active")
        assert ns[0] >= t_activate, (ns[0], t_activate)

        # Deactivated: no sample stamped after the reply. What the node published before it may
        # still be on its way to this peer (under load rclpy falls seconds behind), so the check
        # is on the stamps of everything received until the next activate, not on silence.
        assert lc.change(DEACTIVATE)
        t_deactivated = time.time_ns()
        assert lc.state() == INACTIVE
        time.sleep(1.5)
        t_activate = time.time_ns()
        # The loop resumes on a second activate.
        assert lc.change(ACTIVATE) and lc.state() == ACTIVE
        r.wait_until(lambda: sum(1 for t in states.stamps() if t >= t_activate) > RATE_HZ,
                     what="gait_state after the second activate")
        assert lc.change(DEACTIVATE) and lc.change(CLEANUP) and lc.state() == UNCONFIGURED
        assert lc.change(UNCONFIGURED_SHUTDOWN) and lc.state() == FINALIZED
        assert lc.available_transitions() == [] or \
            all(t.start_state.id == FINALIZED for t in lc.available_transitions())
        r.wait_until(lambda: len([e for e in transitions.peek() if e.goal_state.id < 10]) >= 7,
                     what="the 7 transition events")
        evs = transitions.take()
        assert node.alive(), node.log()
        assert node.stop() == 0, node.log()

    # Nothing stamped between the first deactivate's reply and the second activate's request.
    for c, name in ((states, "gait_state"), (forces, "leg_force"), (events, "gait_events"),
                    (diags, "/diagnostics")):
        late = [t for t in _stamps(c.peek()) if t_deactivated < t < t_activate]
        assert not late, f"{name}: {len(late)} stamped after deactivate"

    # ~/transition_event: every change, in order (with or without the transition states).
    goals = [e.goal_state.id for e in evs if e.goal_state.id < 10]
    assert goals == [INACTIVE, ACTIVE, INACTIVE, ACTIVE, INACTIVE, UNCONFIGURED, FINALIZED], \
        [(e.start_state.label, e.goal_state.label) for e in evs]
    assert all(e.timestamp > 0 for e in evs)
