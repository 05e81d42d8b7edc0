//! The managed-node state machine of the ROS 2 lifecycle design (design.ros2.org,
//! "Managed nodes"; `lifecycle_msgs`): primary states, the transition states between them, the
//! transitions a client may request and those the node takes itself when a callback ends.
//!
//! ```text
//! Unconfigured ──configure──▶ (Configuring) ──▶ Inactive ──activate──▶ (Activating) ──▶ Active
//!      ▲  ◀──────────(CleaningUp)◀──cleanup──     │  ◀──(Deactivating)◀──deactivate──   │
//!      └─────shutdown──▶ (ShuttingDown) ──▶ Finalized ◀──shutdown──────────────────────┘
//! ```
//!
//! A callback that fails returns to the start state; one that raises an error goes through
//! ErrorProcessing to Unconfigured (or Finalized if that fails). Pure: no DDS here.

/// A lifecycle state (`lifecycle_msgs/msg/State` ids and labels).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[repr(u8)]
pub enum State {
    /// Created, not configured.
    Unconfigured = 1,
    /// Configured, not running.
    Inactive = 2,
    /// Running.
    Active = 3,
    /// Shut down.
    Finalized = 4,
    /// Transition state of `configure`.
    Configuring = 10,
    /// Transition state of `cleanup`.
    CleaningUp = 11,
    /// Transition state of `shutdown`.
    ShuttingDown = 12,
    /// Transition state of `activate`.
    Activating = 13,
    /// Transition state of `deactivate`.
    Deactivating = 14,
    /// Transition state after a callback error.
    ErrorProcessing = 15,
}

impl State {
    /// Every state, primary first.
    pub const ALL: [State; 10] = [
        State::Unconfigured,
        State::Inactive,
        State::Active,
        State::Finalized,
        State::Configuring,
        State::CleaningUp,
        State::ShuttingDown,
        State::Activating,
        State::Deactivating,
        State::ErrorProcessing,
    ];

    /// The id of `lifecycle_msgs/msg/State`.
    pub fn id(self) -> u8 {
        self as u8
    }

    /// The label rclcpp gives it.
    pub fn label(self) -> &'static str {
        match self {
            State::Unconfigured => "unconfigured",
            State::Inactive => "inactive",
            State::Active => "active",
            State::Finalized => "finalized",
            State::Configuring => "configuring",
            State::CleaningUp => "cleaningup",
            State::ShuttingDown => "shuttingdown",
            State::Activating => "activating",
            State::Deactivating => "deactivating",
            State::ErrorProcessing => "errorprocessing",
        }
    }
}

/// A transition (`lifecycle_msgs/msg/Transition` ids and labels).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Transition {
    /// Its id.
    pub id: u8,
    /// Its label.
    pub label: &'static str,
    /// Where it starts.
    pub start: State,
    /// Where it goes.
    pub goal: State,
}

const fn t(id: u8, label: &'static str, start: State, goal: State) -> Transition {
    Transition {
        id,
        label,
        start,
        goal,
    }
}

use State::*;

/// The transitions a client may request (ids 1–7).
pub const REQUESTABLE: [Transition; 7] = [
    t(1, "configure", Unconfigured, Configuring),
    t(2, "cleanup", Inactive, CleaningUp),
    t(3, "activate", Inactive, Activating),
    t(4, "deactivate", Active, Deactivating),
    t(5, "shutdown", Unconfigured, ShuttingDown),
    t(6, "shutdown", Inactive, ShuttingDown),
    t(7, "shutdown", Active, ShuttingDown),
];

/// The transitions out of the transition states, taken when a callback ends.
pub const COMPLETIONS: [Transition; 18] = [
    t(10, "on_configure_success", Configuring, Inactive),
    t(11, "on_configure_failure", Configuring, Unconfigured),
    t(12, "on_configure_error", Configuring, ErrorProcessing),
    t(20, "on_cleanup_success", CleaningUp, Unconfigured),
    t(21, "on_cleanup_failure", CleaningUp, Inactive),
    t(22, "on_cleanup_error", CleaningUp, ErrorProcessing),
    t(30, "on_activate_success", Activating, Active),
    t(31, "on_activate_failure", Activating, Inactive),
    t(32, "on_activate_error", Activating, ErrorProcessing),
    t(40, "on_deactivate_success", Deactivating, Inactive),
    t(41, "on_deactivate_failure", Deactivating, Active),
    t(42, "on_deactivate_error", Deactivating, ErrorProcessing),
    t(50, "on_shutdown_success", ShuttingDown, Finalized),
    t(51, "on_shutdown_failure", ShuttingDown, Finalized),
    t(52, "on_shutdown_error", ShuttingDown, ErrorProcessing),
    t(60, "on_error_success", ErrorProcessing, Unconfigured),
    t(61, "on_error_failure", ErrorProcessing, Finalized),
    t(62, "on_error_error", ErrorProcessing, Finalized),
];

/// Every transition of the graph (`~/get_transition_graph`).
pub fn graph() -> impl Iterator<Item = Transition> {
    REQUESTABLE.into_iter().chain(COMPLETIONS)
}

/// How a transition's callback ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Outcome {
    /// Done: go on to the goal.
    Success,
    /// Refused: back to the start state.
    Failure,
    /// Raised an error: through ErrorProcessing.
    Error,
}

/// What a client asked for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Callback {
    /// `configure`.
    Configure,
    /// `cleanup`.
    Cleanup,
    /// `activate`.
    Activate,
    /// `deactivate`.
    Deactivate,
    /// `shutdown` (from `start`).
    Shutdown(State),
}

/// The node's lifecycle state.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Machine {
    state: State,
}

impl Default for Machine {
    fn default() -> Self {
        Self {
            state: Unconfigured,
        }
    }
}

impl Machine {
    /// The current state.
    pub fn state(&self) -> State {
        self.state
    }

    /// The transitions a client may request now.
    pub fn available(&self) -> impl Iterator<Item = Transition> + '_ {
        REQUESTABLE.into_iter().filter(|t| t.start == self.state)
    }

    /// Starts the requested transition (by id, or by label when the id is 0, as rclcpp):
    /// moves to its transition state and says which callback to run; `None` if it is not
    /// available from the current state.
    pub fn begin(&mut self, id: u8, label: &str) -> Option<(Transition, Callback)> {
        let tr = self.available().find(|t| {
            if id == 0 {
                t.label == label
            } else {
                t.id == id
            }
        })?;
        let cb = match tr.id {
            1 => Callback::Configure,
            2 => Callback::Cleanup,
            3 => Callback::Activate,
            4 => Callback::Deactivate,
            _ => Callback::Shutdown(tr.start),
        };
        self.state = tr.goal;
        Some((tr, cb))
    }

    /// Ends the transition in progress with its callback's outcome; returns the completion
    /// transition taken.
    pub fn finish(&mut self, outcome: Outcome) -> Transition {
        let suffix = match outcome {
            Outcome::Success => 0,
            Outcome::Failure => 1,
            Outcome::Error => 2,
        };
        let c = COMPLETIONS
            .into_iter()
            .filter(|c| c.start == self.state)
            .nth(suffix)
            .unwrap_or(COMPLETIONS[16]);
        self.state = c.goal;
        c
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_design_articles_cycle() {
        let mut m = Machine::default();
        let ids = |m: &Machine| m.available().map(|t| t.id).collect::<Vec<_>>();
        assert_eq!(ids(&m), [1, 5]);
        assert!(m.begin(3, "").is_none(), "activate from unconfigured");
        let (tr, cb) = m.begin(1, "").unwrap();
        assert_eq!(
            (tr.label, cb, m.state()),
            ("configure", Callback::Configure, Configuring)
        );
        assert!(
            m.available().next().is_none(),
            "nothing requestable mid-transition"
        );
        assert_eq!(m.finish(Outcome::Success).id, 10);
        assert_eq!((m.state(), ids(&m)), (Inactive, vec![2, 3, 6]));
        m.begin(0, "activate").unwrap();
        m.finish(Outcome::Success);
        assert_eq!(m.state(), Active);
        // A failing deactivate stays active; an erroring one ends unconfigured.
        m.begin(4, "").unwrap();
        assert_eq!(m.finish(Outcome::Failure).goal, Active);
        m.begin(4, "").unwrap();
        assert_eq!(m.finish(Outcome::Error).goal, ErrorProcessing);
        assert_eq!(m.finish(Outcome::Success).goal, Unconfigured);
        let (_, cb) = m.begin(5, "").unwrap();
        assert_eq!(cb, Callback::Shutdown(Unconfigured));
        m.finish(Outcome::Success);
        assert_eq!((m.state(), ids(&m)), (Finalized, vec![]));
    }

    #[test]
    fn the_graph_holds_every_transition_once() {
        let all: Vec<_> = graph().collect();
        assert_eq!(all.len(), 25);
        for s in State::ALL {
            assert!(all.iter().any(|t| t.start == s || t.goal == s), "{s:?}");
        }
        let mut ids: Vec<_> = all.iter().map(|t| (t.id, t.start.id())).collect();
        ids.sort();
        ids.dedup();
        assert_eq!(ids.len(), 25);
    }
}
