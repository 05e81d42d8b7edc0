//! The managed node's DDS side (`-p lifecycle:=true`): the five `lifecycle_msgs` services under
//! the node's name (`~/change_state`, `~/get_state`, `~/get_available_states`,
//! `~/get_available_transitions`, `~/get_transition_graph`) and `~/transition_event`, served
//! from the main thread with the state machine of [`super::lifecycle`].

use ros2_client::{Name, Publisher, Server, ServiceMapping, ServiceTypeName};

use super::lifecycle::{self, Machine, Transition};
use super::qos;
use super::{NodeError, dds_error};
use crate::ros::msg::lifecycle_msgs::{
    self as msg, ChangeStateRequest, ChangeStateResponse, EmptyRequest, GetAvailableStatesResponse,
    GetAvailableTransitionsResponse, GetStateResponse, TransitionDescription, TransitionEvent,
};
use crate::ros::qos::Qos;

impl ros2_client::Message for msg::State {}
impl ros2_client::Message for msg::Transition {}
impl ros2_client::Message for TransitionDescription {}
impl ros2_client::Message for TransitionEvent {}
impl ros2_client::Message for EmptyRequest {}
impl ros2_client::Message for ChangeStateRequest {}
impl ros2_client::Message for ChangeStateResponse {}
impl ros2_client::Message for GetStateResponse {}
impl ros2_client::Message for GetAvailableStatesResponse {}
impl ros2_client::Message for GetAvailableTransitionsResponse {}

/// rclcpp's service QoS: reliable, volatile, keep last 10.
const SERVICE_QOS: Qos = Qos::reliable(10);

/// The servers and the event publisher.
pub(crate) struct LifecycleServers {
    pub change_state: Server<ChangeStateRequest, ChangeStateResponse>,
    pub get_state: Server<EmptyRequest, GetStateResponse>,
    pub get_available_states: Server<EmptyRequest, GetAvailableStatesResponse>,
    pub get_available_transitions: Server<EmptyRequest, GetAvailableTransitionsResponse>,
    pub get_transition_graph: Server<EmptyRequest, GetAvailableTransitionsResponse>,
    pub transition_event: Publisher<TransitionEvent>,
}

impl LifecycleServers {
    /// Creates them on `node` (whose fully qualified name is `fqn`).
    pub fn create(
        node: &mut ros2_client::Node,
        fqn: &str,
        mapping: ServiceMapping,
    ) -> Result<Self, NodeError> {
        let q = qos::profile(SERVICE_QOS);
        let name = |n: &str| {
            Name::new(fqn, n).map_err(|e| NodeError::Config(format!("service {fqn}/{n}: {e:?}")))
        };
        let ty = |n: &str| ServiceTypeName::new("lifecycle_msgs", n);
        let change_state = node
            .create_server(
                mapping,
                &name("change_state")?,
                &ty("ChangeState"),
                q.clone(),
                q.clone(),
            )
            .map_err(dds_error("change_state"))?;
        let get_state = node
            .create_server(
                mapping,
                &name("get_state")?,
                &ty("GetState"),
                q.clone(),
                q.clone(),
            )
            .map_err(dds_error("get_state"))?;
        let get_available_states = node
            .create_server(
                mapping,
                &name("get_available_states")?,
                &ty("GetAvailableStates"),
                q.clone(),
                q.clone(),
            )
            .map_err(dds_error("get_available_states"))?;
        let get_available_transitions = node
            .create_server(
                mapping,
                &name("get_available_transitions")?,
                &ty("GetAvailableTransitions"),
                q.clone(),
                q.clone(),
            )
            .map_err(dds_error("get_available_transitions"))?;
        let get_transition_graph = node
            .create_server(
                mapping,
                &name("get_transition_graph")?,
                &ty("GetAvailableTransitions"),
                q.clone(),
                q.clone(),
            )
            .map_err(dds_error("get_transition_graph"))?;
        let event_qos = qos::profile(Qos::reliable(10));
        let topic = node
            .create_topic(
                &name("transition_event")?,
                ros2_client::MessageTypeName::new("lifecycle_msgs", "TransitionEvent"),
                &event_qos,
            )
            .map_err(dds_error("transition_event"))?;
        let transition_event = node
            .create_publisher(&topic, Some(event_qos))
            .map_err(dds_error("transition_event"))?;
        Ok(Self {
            change_state,
            get_state,
            get_available_states,
            get_available_transitions,
            get_transition_graph,
            transition_event,
        })
    }

    /// Publishes one transition on `~/transition_event`.
    pub fn publish_transition(&self, t: &Transition) {
        let _ = self.transition_event.publish(TransitionEvent {
            timestamp: u64::try_from(crate::rt::clock::system_time_ns()).unwrap_or(0),
            transition: transition_msg(t),
            start_state: state_msg(t.start),
            goal_state: state_msg(t.goal),
        });
    }
}

/// A state as a message.
pub fn state_msg(s: lifecycle::State) -> msg::State {
    msg::State {
        id: s.id(),
        label: s.label().to_owned(),
    }
}

fn transition_msg(t: &Transition) -> msg::Transition {
    msg::Transition {
        id: t.id,
        label: t.label.to_owned(),
    }
}

fn description(t: Transition) -> TransitionDescription {
    TransitionDescription {
        transition: transition_msg(&t),
        start_state: state_msg(t.start),
        goal_state: state_msg(t.goal),
    }
}

/// `~/get_state`.
pub fn get_state(m: &Machine) -> GetStateResponse {
    GetStateResponse {
        current_state: state_msg(m.state()),
    }
}

/// `~/get_available_states`: every state of the machine.
pub fn get_available_states() -> GetAvailableStatesResponse {
    GetAvailableStatesResponse {
        available_states: lifecycle::State::ALL.into_iter().map(state_msg).collect(),
    }
}

/// `~/get_available_transitions`: what a client may request now.
pub fn get_available_transitions(m: &Machine) -> GetAvailableTransitionsResponse {
    GetAvailableTransitionsResponse {
        available_transitions: m.available().map(description).collect(),
    }
}

/// `~/get_transition_graph`: every transition.
pub fn get_transition_graph() -> GetAvailableTransitionsResponse {
    GetAvailableTransitionsResponse {
        available_transitions: lifecycle::graph().map(description).collect(),
    }
}
