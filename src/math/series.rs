//! Recurrences on truncated Taylor series (coefficient k of a product, square, quotient, root),
//! as in Jorba & Zou, "A software package for the numerical integration of ODEs by means of
//! high-order Taylor methods", Exp. Math. 14 (2005) §2.

/// Σᵢ aᵢ·b₍ₙ₋₁₋ᵢ₎ over equal-length slices (the kernel of every Cauchy sum), with four
/// independent accumulators so that the additions do not wait on each other.
#[inline(always)]
fn dot_reversed(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b.iter().rev()).map(|(x, y)| x * y).sum()
}

/// Coefficient k of the product a·b: Σⱼ₌₀ᵏ aⱼ·b₍ₖ₋ⱼ₎.
#[inline]
pub fn product(a: &[f64], b: &[f64], k: usize) -> f64 {
    dot_reversed(&a[..=k], &b[..=k])
}

/// Coefficient k of the square a², with the symmetric half of the Cauchy sum.
#[inline]
pub fn square(a: &[f64], k: usize) -> f64 {
    // 2·Σⱼ<k/2 aⱼ·a₍ₖ₋ⱼ₎ (+ a²_{k/2} for even k).
    let half = k.div_ceil(2);
    let mut s = 2.0 * dot_reversed(&a[..half], &a[k + 1 - half..=k]);
    if k % 2 == 0 {
        s += a[k / 2] * a[k / 2];
    }
    s
}

/// Coefficient k ≥ 1 of q = a/b, given q₀..q₍ₖ₋₁₎ and 1/b₀: (aₖ − Σⱼ₌₁ᵏ bⱼ·q₍ₖ₋ⱼ₎)/b₀.
#[inline]
pub fn quotient(a_k: f64, b: &[f64], q: &[f64], inv_b0: f64, k: usize) -> f64 {
    (a_k - dot_reversed(&b[1..=k], &q[..k])) * inv_b0
}

/// Coefficient k ≥ 1 of r = √a, given r₀..r₍ₖ₋₁₎ and 1/r₀: (aₖ − Σⱼ₌₁ᵏ⁻¹ rⱼ·r₍ₖ₋ⱼ₎)/(2r₀).
#[inline]
pub fn sqrt(a_k: f64, r: &[f64], inv_r0: f64, k: usize) -> f64 {
    // Σⱼ₌₁ᵏ⁻¹ rⱼ·r₍ₖ₋ⱼ₎ = 2·Σ₁≤ⱼ<k/2 rⱼ·r₍ₖ₋ⱼ₎ (+ r²_{k/2} for even k).
    let half = k.div_ceil(2);
    let mut s = if half > 1 {
        2.0 * dot_reversed(&r[1..half], &r[k + 1 - half..k])
    } else {
        0.0
    };
    if k % 2 == 0 {
        s += r[k / 2] * r[k / 2];
    }
    0.5 * (a_k - s) * inv_r0
}

/// Value of the polynomial Σₖ cₖ·τᵏ at τ (Horner).
#[inline]
pub fn horner(c: &[f64], tau: f64) -> f64 {
    c.iter().rev().fold(0.0, |acc, ck| acc * tau + ck)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Taylor coefficients of e^{t} about 0 up to order n.
    fn exp_series(n: usize) -> Vec<f64> {
        let mut c = vec![1.0];
        for k in 1..=n {
            c.push(c[k - 1] / k as f64);
        }
        c
    }

    #[test]
    fn product_and_square_of_exponentials() {
        // e^t · e^t = e^{2t}: coefficient k is 2^k/k!.
        let e = exp_series(12);
        for k in 0..=12 {
            let want = 2f64.powi(k as i32) * e[k];
            assert!((product(&e, &e, k) - want).abs() < 1e-15 * want.max(1.0));
            assert!((square(&e, k) - want).abs() < 1e-15 * want.max(1.0));
        }
    }

    #[test]
    fn quotient_and_root_invert_the_product() {
        // e^{2t} / e^t = e^t and √(e^{2t}) = e^t, built coefficient by coefficient.
        let e = exp_series(15);
        let e2: Vec<f64> = (0..=15).map(|k| square(&e, k)).collect();
        let (mut q, mut r) = (vec![1.0], vec![1.0]);
        for k in 1..=15 {
            q.push(quotient(e2[k], &e, &q, 1.0, k));
            r.push(sqrt(e2[k], &r, 1.0, k));
        }
        for k in 0..=15 {
            assert!((q[k] - e[k]).abs() < 1e-15, "quotient {k}");
            assert!((r[k] - e[k]).abs() < 1e-15, "sqrt {k}");
        }
        assert!((horner(&e, 0.5) - 0.5f64.exp()).abs() < 1e-13);
    }
}
