//! Models: vector fields, guards and resets, written out separately (no I/O, no allocation).
