//! Wait-free hand-offs between the loop thread and the I/O side (style anchors §4).
//!
//! - [`latest_slot`]: a latest-value slot for commands (realtime_tools' `RealtimeBuffer`
//!   role). The writer (non-RT) keeps the newest value until the ring has room; the reader (RT)
//!   drains the ring and keeps the newest, like boost's `get_latest`. Never blocks, never
//!   allocates after construction.
//! - [`queue`]: a bounded SPSC ring (rtrb) for samples and events; a full ring drops the new
//!   element and the caller counts it (realtime_tools' `try_publish`).

/// Ring depth of a latest-value slot: the reader drains it every tick, so a few suffice.
const SLOT_DEPTH: usize = 8;

/// The writing half of a latest-value slot (non-RT side).
pub struct SlotWriter<T> {
    tx: rtrb::Producer<T>,
    pending: Option<T>,
}

/// The reading half of a latest-value slot (RT side).
pub struct SlotReader<T> {
    rx: rtrb::Consumer<T>,
}

/// A latest-value slot: [`SlotWriter::write`] on the non-RT side, [`SlotReader::latest`] on the
/// RT side.
pub fn latest_slot<T: Copy>() -> (SlotWriter<T>, SlotReader<T>) {
    let (tx, rx) = rtrb::RingBuffer::new(SLOT_DEPTH);
    (SlotWriter { tx, pending: None }, SlotReader { rx })
}

impl<T: Copy> SlotWriter<T> {
    /// Makes `value` the latest value. If the ring is full it is kept and sent by the next
    /// [`Self::flush`] or `write` (a newer `write` replaces it). Returns whether it was sent.
    pub fn write(&mut self, value: T) -> bool {
        self.pending = Some(value);
        self.flush()
    }

    /// Sends a value kept back by [`Self::write`]; returns whether nothing is left pending.
    pub fn flush(&mut self) -> bool {
        if let Some(v) = self.pending
            && self.tx.push(v).is_ok()
        {
            self.pending = None;
        }
        self.pending.is_none()
    }
}

impl<T: Copy> SlotReader<T> {
    /// The newest value written since the last call, if any (older ones are skipped).
    pub fn latest(&mut self) -> Option<T> {
        let mut last = None;
        while let Ok(v) = self.rx.pop() {
            last = Some(v);
        }
        last
    }
}

/// A bounded single-producer single-consumer queue of `capacity` elements.
pub fn queue<T>(capacity: usize) -> (rtrb::Producer<T>, rtrb::Consumer<T>) {
    rtrb::RingBuffer::new(capacity)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn slot_keeps_only_the_latest() {
        let (mut w, mut r) = latest_slot::<u32>();
        assert_eq!(r.latest(), None);
        for i in 0..3 {
            assert!(w.write(i));
        }
        assert_eq!(r.latest(), Some(2));
        assert_eq!(r.latest(), None);
    }

    #[test]
    fn slot_full_keeps_pending_until_flushed() {
        let (mut w, mut r) = latest_slot::<u32>();
        for i in 0..SLOT_DEPTH as u32 {
            assert!(w.write(i));
        }
        assert!(!w.write(100));
        assert!(!w.write(101)); // replaces 100
        assert_eq!(r.latest(), Some(SLOT_DEPTH as u32 - 1));
        assert!(w.flush());
        assert_eq!(r.latest(), Some(101));
    }

    #[test]
    fn queue_drops_when_full() {
        let (mut tx, mut rx) = queue::<u8>(2);
        assert!(tx.push(1).is_ok());
        assert!(tx.push(2).is_ok());
        assert!(tx.push(3).is_err());
        assert_eq!(rx.pop().ok(), Some(1));
        assert!(tx.push(4).is_ok());
        assert_eq!(rx.pop().ok(), Some(2));
        assert_eq!(rx.pop().ok(), Some(4));
        assert!(rx.pop().is_err());
    }
}
