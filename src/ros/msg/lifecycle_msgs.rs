//! `lifecycle_msgs`: the messages and service payloads of a managed (lifecycle) node.

use crate::ros::{defs, ros_message};
use serde::{Deserialize, Serialize};

/// `lifecycle_msgs/msg/State`: a state id and label.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct State {
    /// State id (1–4 primary, 10–15 transition states).
    pub id: u8,
    /// Its label, e.g. `inactive`.
    pub label: String,
}
ros_message!(State, "lifecycle_msgs", "State", defs::LIFECYCLE_MSGS_STATE);

/// `lifecycle_msgs/msg/Transition`: a transition id and label.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Transition {
    /// Transition id.
    pub id: u8,
    /// Its label, e.g. `configure`.
    pub label: String,
}
ros_message!(
    Transition,
    "lifecycle_msgs",
    "Transition",
    defs::LIFECYCLE_MSGS_TRANSITION
);

/// `lifecycle_msgs/msg/TransitionDescription`: a transition and its two ends.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct TransitionDescription {
    /// The transition.
    pub transition: Transition,
    /// Where it starts.
    pub start_state: State,
    /// Where it goes.
    pub goal_state: State,
}
ros_message!(
    TransitionDescription,
    "lifecycle_msgs",
    "TransitionDescription",
    defs::LIFECYCLE_MSGS_TRANSITION_DESCRIPTION
);

/// `lifecycle_msgs/msg/TransitionEvent`, published on `~/transition_event`.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct TransitionEvent {
    /// When (ns).
    pub timestamp: u64,
    /// The transition taken.
    pub transition: Transition,
    /// The state before.
    pub start_state: State,
    /// The state after.
    pub goal_state: State,
}
ros_message!(
    TransitionEvent,
    "lifecycle_msgs",
    "TransitionEvent",
    defs::LIFECYCLE_MSGS_TRANSITION_EVENT
);

/// The request of a service without arguments (`GetState`, `GetAvailableStates`,
/// `GetAvailableTransitions`): an empty ROS structure carries one placeholder byte.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct EmptyRequest {
    /// The placeholder rosidl generates for an empty structure.
    pub structure_needs_at_least_one_member: u8,
}

/// `lifecycle_msgs/srv/ChangeState` request.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct ChangeStateRequest {
    /// The transition asked for (by id, or by label with id 0).
    pub transition: Transition,
}

/// `lifecycle_msgs/srv/ChangeState` response.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct ChangeStateResponse {
    /// Whether the transition was taken and succeeded.
    pub success: bool,
}

/// `lifecycle_msgs/srv/GetState` response.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct GetStateResponse {
    /// The state now.
    pub current_state: State,
}

/// `lifecycle_msgs/srv/GetAvailableStates` response.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct GetAvailableStatesResponse {
    /// Every state of the machine.
    pub available_states: Vec<State>,
}

/// `lifecycle_msgs/srv/GetAvailableTransitions` response (also of `~/get_transition_graph`).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct GetAvailableTransitionsResponse {
    /// The transitions.
    pub available_transitions: Vec<TransitionDescription>,
}
