//! Integrators for hybrid systems.
