//! The event vocabulary of the running simulator: the gait [`Phase`], the kinds of hybrid
//! events ([`EventKind`]), a located [`Event`], and where events go ([`EventSink`], with the
//! fixed-capacity [`EventBuffer`] of the real-time loop and the simulator's internal queue).

use crate::math::{Vec2, Vector};

/// Phase of the gait.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Phase {
    /// Ballistic flight.
    Flight,
    /// Foot on the ground.
    Stance,
}

/// Kinds of hybrid events.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum EventKind {
    /// The VBLA foot point reached the floor while descending; a stance begins.
    Touchdown,
    /// ṡ = 0 in stance (maximum compression, mid-stance).
    MaxCompression,
    /// A local maximum of the leg force.
    PeakForce,
    /// s = 0 with ṡ < 0; a flight begins.
    Liftoff,
    /// ẏ = 0 in flight (the Poincaré section Σ of §V).
    Apex,
    /// The centre of mass reached the floor.
    Fall,
}

/// A located event: exact time, state x⁻, foot point and stride index.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Event {
    /// What happened.
    pub kind: EventKind,
    /// Exact event time (s).
    pub t: f64,
    /// State (x, ẋ, y, ẏ) at the event.
    pub x: Vector<4>,
    /// Contact point in stance, VBLA foot point in flight.
    pub foot: Vec2,
    /// Stride index: incremented at each touchdown.
    pub stride: u64,
    /// Leg angle to the horizontal at this stride's touchdown (rad).
    pub touchdown_angle: f64,
}

/// Receives events (a fixed buffer in the real-time loop, a `Vec` offline): the planar
/// simulator's [`Event`]s by default, the spatial one's
/// [`SpatialEvent`](super::SpatialEvent)s too.
pub trait EventSink<E = Event> {
    /// Takes one event.
    fn push(&mut self, event: E);
}

impl<E> EventSink<E> for Vec<E> {
    fn push(&mut self, event: E) {
        Vec::push(self, event);
    }
}

/// Discards events.
impl<E> EventSink<E> for () {
    fn push(&mut self, _event: E) {}
}

/// A fixed-capacity event buffer that counts what it cannot hold (no allocation); of planar
/// [`Event`]s by default.
#[derive(Clone, Debug)]
pub struct EventBuffer<const C: usize, E = Event> {
    events: [Option<E>; C],
    len: usize,
    dropped: u64,
}

impl<const C: usize, E: Copy> Default for EventBuffer<C, E> {
    fn default() -> Self {
        Self {
            events: [None; C],
            len: 0,
            dropped: 0,
        }
    }
}

impl<const C: usize, E> EventBuffer<C, E> {
    /// The buffered events, oldest first.
    pub fn iter(&self) -> impl Iterator<Item = &E> {
        self.events[..self.len].iter().flatten()
    }
    /// Number of buffered events.
    pub fn len(&self) -> usize {
        self.len
    }
    /// Whether the buffer is empty.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }
    /// Events dropped because the buffer was full, since creation.
    pub fn dropped(&self) -> u64 {
        self.dropped
    }
    /// Empties the buffer (the drop count is kept).
    pub fn clear(&mut self) {
        self.len = 0;
    }
}

impl<const C: usize, E> EventSink<E> for EventBuffer<C, E> {
    fn push(&mut self, event: E) {
        if self.len < C {
            self.events[self.len] = Some(event);
            self.len += 1;
        } else {
            self.dropped += 1;
        }
    }
}

/// Events located but not yet handed out (monitor crossings found inside a step).
#[derive(Clone, Debug)]
pub(super) struct EventQueue<E = Event> {
    events: [Option<E>; QUEUE_CAPACITY],
    head: usize,
    len: usize,
}

impl<E: Copy> Default for EventQueue<E> {
    fn default() -> Self {
        Self {
            events: [None; QUEUE_CAPACITY],
            head: 0,
            len: 0,
        }
    }
}

/// Capacity of the internal event queue (a stance step yields at most a few events).
const QUEUE_CAPACITY: usize = 16;

impl<E: Copy> EventQueue<E> {
    pub(super) fn push(&mut self, e: E) {
        if self.len < QUEUE_CAPACITY {
            self.events[(self.head + self.len) % QUEUE_CAPACITY] = Some(e);
            self.len += 1;
        }
    }
    pub(super) fn pop(&mut self) -> Option<E> {
        if self.len == 0 {
            return None;
        }
        let e = self.events[self.head].take();
        self.head = (self.head + 1) % QUEUE_CAPACITY;
        self.len -= 1;
        e
    }
}
