//! Bracketed scalar root finding (Brent–Dekker), used for guard crossings and closed-form events.
//!
//! # References
//! R. P. Brent, *Algorithms for Minimization without Derivatives*, ch. 4 (1973).

/// Iteration cap: Brent's method converges superlinearly and a bisection step is taken at
/// least every few iterations, so 200 is far beyond what a 64-bit bracket needs.
pub const MAX_ITERATIONS: usize = 200;

/// Result of [`brent`]: the best root estimate and the final bracket `[lo, hi]` around it.
///
/// `hi` is the end of the bracket on the far side of the crossing (the side of `b` in the
/// original bracket), so restarting a scan at `hi` never finds the same root twice.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Root {
    /// Root estimate.
    pub t: f64,
    /// Bracket end on the side of the original `a`.
    pub lo: f64,
    /// Bracket end on the side of the original `b`.
    pub hi: f64,
}

/// Finds a root of `f` in `[a, b]` where `fa = f(a)` and `fb = f(b)` differ in sign (or one is 0).
///
/// Converges to a bracket of width ≤ 4·ε·max(|a|, |b|, 1e-300) (machine precision), or to an exact
/// zero. Returns `None` if the bracket is invalid or an evaluation is not finite.
pub fn brent(mut f: impl FnMut(f64) -> f64, a: f64, b: f64, fa: f64, fb: f64) -> Option<Root> {
    if !(fa.is_finite() && fb.is_finite() && a.is_finite() && b.is_finite()) {
        return None;
    }
    if fa == 0.0 {
        return Some(Root { t: a, lo: a, hi: a });
    }
    if fb == 0.0 {
        return Some(Root { t: b, lo: b, hi: b });
    }
    if fa.signum() == fb.signum() {
        return None;
    }
    // Invariant: the root lies between `b` (best estimate) and `c`; |fb| <= |fc|.
    let side_a_sign = fa.signum();
    let (mut a, mut fa_v) = (a, fa);
    let (mut b, mut fb_v) = (b, fb);
    let (mut c, mut fc) = (a, fa_v);
    let mut d = b - a;
    let mut e = d;
    for _ in 0..MAX_ITERATIONS {
        if fb_v.signum() == fc.signum() {
            c = a;
            fc = fa_v;
            d = b - a;
            e = d;
        }
        if fc.abs() < fb_v.abs() {
            a = b;
            b = c;
            c = a;
            fa_v = fb_v;
            fb_v = fc;
            fc = fa_v;
        }
        let tol = 2.0 * f64::EPSILON * b.abs().max(1e-300);
        let m = 0.5 * (c - b);
        if m.abs() <= tol || fb_v == 0.0 {
            return Some(finish(b, c, fb_v, side_a_sign));
        }
        if e.abs() >= tol && fa_v.abs() > fb_v.abs() {
            // Inverse quadratic interpolation or secant.
            let s = fb_v / fa_v;
            let (mut p, mut q);
            if a == c {
                p = 2.0 * m * s;
                q = 1.0 - s;
            } else {
                let qq = fa_v / fc;
                let r = fb_v / fc;
                p = s * (2.0 * m * qq * (qq - r) - (b - a) * (r - 1.0));
                q = (qq - 1.0) * (r - 1.0) * (s - 1.0);
            }
            if p > 0.0 {
                q = -q;
            } else {
                p = -p;
            }
            if 2.0 * p < (3.0 * m * q - (tol * q).abs()).min((e * q).abs()) {
                e = d;
                d = p / q;
            } else {
                d = m;
                e = m;
            }
        } else {
            d = m;
            e = m;
        }
        a = b;
        fa_v = fb_v;
        b += if d.abs() > tol { d } else { tol.copysign(m) };
        fb_v = f(b);
        if !fb_v.is_finite() {
            return None;
        }
    }
    Some(finish(b, c, fb_v, side_a_sign))
}

/// Orders the final bracket by which side of the crossing each end lies on.
fn finish(b: f64, c: f64, fb: f64, side_a_sign: f64) -> Root {
    if fb == 0.0 {
        return Root { t: b, lo: b, hi: b };
    }
    let (lo, hi) = if fb.signum() == side_a_sign {
        (b, c)
    } else {
        (c, b)
    };
    Root { t: b, lo, hi }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_cosine_root_to_machine_precision() {
        let r = brent(f64::cos, 1.0, 2.0, 1.0f64.cos(), 2.0f64.cos()).unwrap();
        assert!((r.t - std::f64::consts::FRAC_PI_2).abs() <= 4.0 * f64::EPSILON);
        assert!(r.lo <= r.hi);
    }

    #[test]
    fn bracket_sides_follow_the_input() {
        // f decreasing: a side positive, b side negative; hi must be on the negative side.
        let f = |t: f64| 1.0 - t;
        let r = brent(f, 0.0, 3.0, 1.0, -2.0).unwrap();
        assert!(f(r.hi) <= 0.0 && f(r.lo) >= 0.0);
    }

    #[test]
    fn rejects_an_invalid_bracket() {
        assert!(brent(|t| t * t + 1.0, -1.0, 1.0, 2.0, 2.0).is_none());
        assert!(brent(|t| t, f64::NAN, 1.0, 0.5, 1.0).is_none());
    }
}
