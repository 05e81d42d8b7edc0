//! SROS2 (DDS Security) for the node (feature `security`): writing keystores in SROS2's layout
//! and formats ([`keystore`], [`policy`], [`pki`]) and checking an enclave before the node hands
//! it to RustDDS ([`check`], [`permissions`]). The start-up that reads `ROS_SECURITY_*` as rcl
//! does is `node::secure`. Design notes and RustDDS's limits: `docs/security.md`.

pub mod check;
pub mod keystore;
pub mod permissions;
pub mod pki;
pub mod policy;
mod xml;
