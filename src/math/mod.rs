//! Fixed-size linear algebra aliases (nalgebra, stack allocated).

/// A state vector of dimension `N`.
pub type Vector<const N: usize> = nalgebra::SVector<f64, N>;
/// An `N × N` matrix (Jacobians, monodromy).
pub type Matrix<const N: usize> = nalgebra::SMatrix<f64, N, N>;
/// A point or vector in the sagittal plane: (horizontal x, vertical y).
///
/// The papers' vertical *y* is the ROS *z* axis (REP-103); the ROS layer does the renaming.
pub type Vec2 = nalgebra::Vector2<f64>;
/// A point or vector in space, REP-103 axes: x forward, y left, z up.
pub type Vec3 = nalgebra::Vector3<f64>;

pub mod roots;

/// Whether the whole build has hardware FMA (x86-64 built with `-C target-cpu=native` or
/// `x86-64-v3` on a CPU that has it, aarch64), so that [`mul_add_when`] and [`add_scaled_when`]
/// may fuse everywhere. Elsewhere `f64::mul_add` is a library call and only code compiled for
/// FMA (the simulator's run-time dispatch) fuses.
pub const FUSED: bool = cfg!(any(target_feature = "fma", target_arch = "aarch64"));

/// a·b + c, fused if `fused` (a constant at each call site; only in code compiled for FMA,
/// where `f64::mul_add` is one instruction).
#[inline(always)]
pub fn mul_add_when(fused: bool, a: f64, b: f64, c: f64) -> f64 {
    if fused { a.mul_add(b, c) } else { a * b + c }
}

/// y + c·x component-wise, fused if `fused` (as for [`mul_add_when`]).
#[inline(always)]
pub fn add_scaled_when<const N: usize>(
    fused: bool,
    y: Vector<N>,
    c: f64,
    x: &Vector<N>,
) -> Vector<N> {
    if fused {
        y.zip_map(x, |y, x| x.mul_add(c, y))
    } else {
        y + x * c
    }
}
