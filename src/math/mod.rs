//! Fixed-size linear algebra aliases (nalgebra, stack allocated).

/// A state vector of dimension `N`.
pub type Vector<const N: usize> = nalgebra::SVector<f64, N>;
/// An `N × N` matrix (Jacobians, monodromy).
pub type Matrix<const N: usize> = nalgebra::SMatrix<f64, N, N>;
/// A point or vector in the sagittal plane: (horizontal x, vertical y).
///
/// The papers' vertical *y* is the ROS *z* axis (REP-103); the ROS layer does the renaming.
pub type Vec2 = nalgebra::Vector2<f64>;

pub mod roots;
