//! The eigenvalues of a 4 × 4 matrix, for the Floquet multipliers ν of the monodromy Φ̃
//! (eq. 30), with roundoff-level imaginary parts read as real.

use super::error::HopperError;
use crate::analysis::floquet::{Multiplier, REAL_PAIR_TOLERANCE};
use crate::math::Matrix;

/// The eigenvalues of a 4 × 4 matrix, largest modulus first (real Schur form).
pub fn eigenvalues_4x4(m: &Matrix<4>) -> Result<[Multiplier; 4], HopperError> {
    if !m.iter().all(|v| v.is_finite()) {
        return Err(HopperError::Eigenvalues);
    }
    let schur = nalgebra::linalg::Schur::try_new(*m, f64::EPSILON, 10_000)
        .ok_or(HopperError::Eigenvalues)?;
    let ev = schur.complex_eigenvalues();
    // A pair whose imaginary parts are at roundoff level is a real (e.g. the double zero of the
    // monodromy, eq. 23, which the Schur form may split into ±1e-15·i).
    let split = REAL_PAIR_TOLERANCE * m.norm().max(1.0);
    let mut out = [Multiplier { re: 0.0, im: 0.0 }; 4];
    for (o, e) in out.iter_mut().zip(ev.iter()) {
        let im = if e.im.abs() <= split { 0.0 } else { e.im };
        *o = Multiplier { re: e.re, im };
    }
    out.sort_by(|a, b| b.modulus().total_cmp(&a.modulus()));
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn roundoff_pairs_are_real_and_true_pairs_stay_complex() -> Result<(), HopperError> {
        // diag(1, 0.5) ⊕ a rotation scaled by 1e-16 (roundoff) and by 0.3 (a true pair).
        let mut m = Matrix::<4>::zeros();
        m[(0, 0)] = 1.0;
        m[(1, 1)] = 0.5;
        m[(2, 3)] = 1e-16;
        m[(3, 2)] = -1e-16;
        let ev = eigenvalues_4x4(&m)?;
        assert!(ev.iter().all(|e| e.im == 0.0), "{ev:?}");
        assert_eq!((ev[0].re, ev[1].re), (1.0, 0.5));
        m[(2, 3)] = 0.3;
        m[(3, 2)] = -0.3;
        let ev = eigenvalues_4x4(&m)?;
        assert!(
            (ev[2].im.abs() - 0.3).abs() < 1e-15 && ev[2].im == -ev[3].im,
            "{ev:?}"
        );
        Ok(())
    }

    #[test]
    fn eigenvalues_of_a_rotation_are_complex() -> Result<(), HopperError> {
        let mut m = Matrix::<4>::identity() * 0.5;
        m[(0, 1)] = -0.3;
        m[(1, 0)] = 0.3;
        let ev = eigenvalues_4x4(&m)?;
        assert!((ev[0].im.abs() - 0.3).abs() < 1e-12 && (ev[0].re - 0.5).abs() < 1e-12);
        assert!(eigenvalues_4x4(&(m * f64::NAN)).is_err());
        Ok(())
    }
}
