//! The approximate stance solution of Geyer, Seyfarth & Blickhan (2005) and its apex return
//! map.
//!
//! With sin φ ≈ 1 (eq. 2) the stance is a central-force system conserving E and P = m·r²·φ̇
//! (eqs. 3–4); expanding 1/(1 + ρ)² to second order for r and to first order for φ (eqs. 9, 16)
//! gives the radial and angular motion in elementary functions (eqs. 19–23) and the swept angle
//! Δφ (eq. 18). The apex return map is eq. (26), built from eqs. (24), (5) and (25), with the
//! energy correction of eq. (27): the next apex speed always comes from the fixed E_s.
//!
//! Nothing here integrates or allocates; [`ApproxSlipMap`] precomputes its per-parameter
//! constants and evaluates sin/cos inline, so one evaluation costs four square roots, two
//! divisions, an arccosine and one short polynomial pair (`benches/slip_map.rs` times it).

use super::sin_cos::sin_cos;
use super::step::{
    ApexReturnMap, SlipError, StepFailure, StepOutcome, apex_energy, liftoff_outcome,
};
use crate::model::check;
use crate::model::slip::{Polar, SlipParams};
use std::f64::consts::PI;

/// The approximate stance from a touchdown state (eqs. 12, 19–23).
///
/// Time is measured from the touchdown (t = 0). With ω = φ̇_TD, ω0² = k/m and
/// ω̂0 = √(ω0² + 3ω²): a = (ω² − g/ℓ0)/ω̂0², b = √(a² + ṙ_TD²/(ℓ0·ω̂0)²) (eq. 12 with
/// ν = ṙ_TD²/ℓ0² from eq. 8 at touchdown).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ApproxStance {
    leg_length: f64,
    phi_td: f64,
    omega: f64,
    omega_hat: f64,
    a: f64,
    b: f64,
    /// √(b² − a²) = |ṙ_TD|/(ℓ0·ω̂0).
    c: f64,
}

impl ApproxStance {
    /// The stance of `params` from the touchdown state `td` (r = ℓ0, ṙ < 0, φ = π − α0, φ̇).
    pub fn new(params: &SlipParams, td: &Polar) -> Self {
        let l0 = params.leg_length;
        let w = td.phi_dot;
        let wh2 = params.stiffness / params.mass + 3.0 * w * w;
        let omega_hat = wh2.sqrt();
        let a = (w * w - params.gravity / l0) / wh2;
        let c = td.r_dot.abs() / (l0 * omega_hat);
        Self {
            leg_length: l0,
            phi_td: td.phi,
            omega: w,
            omega_hat,
            a,
            b: a.hypot(c),
            c,
        }
    }

    /// The shift a of the radial oscillation centre ℓ0·(1 + a), eq. (12).
    pub fn a(&self) -> f64 {
        self.a
    }
    /// The relative radial amplitude b, eq. (12).
    pub fn b(&self) -> f64 {
        self.b
    }
    /// The stance frequency ω̂0 = √(k/m + 3·φ̇_TD²) (rad/s), eq. (12).
    pub fn frequency(&self) -> f64 {
        self.omega_hat
    }

    /// Leg length r(t) (m), eqs. (19)/(21).
    pub fn radius(&self, t: f64) -> f64 {
        let (s, co) = (self.omega_hat * t).sin_cos();
        self.leg_length * (1.0 + self.a * (1.0 - co) - self.c * s)
    }

    /// Leg angle φ(t) (rad), eqs. (20)/(22).
    pub fn angle(&self, t: f64) -> f64 {
        let (s, co) = (self.omega_hat * t).sin_cos();
        self.phi_td
            + (1.0 - 2.0 * self.a) * self.omega * t
            + 2.0 * self.omega / self.omega_hat * (self.a * s + self.c * (1.0 - co))
    }

    /// Contact time t_c = [π + 2·arcsin(−a/b)]/ω̂0 (s), eq. (23).
    pub fn contact_time(&self) -> f64 {
        (PI + 2.0 * (-self.a / self.b).asin()) / self.omega_hat
    }

    /// Swept angle Δφ = 2·ω/ω̂0·[(1 − 2a)·arccos(a/b) + 2·√(b² − a²)] (rad), eq. (18).
    pub fn swept_angle(&self) -> f64 {
        2.0 * self.omega / self.omega_hat
            * ((1.0 - 2.0 * self.a) * (self.a / self.b).acos() + 2.0 * self.c)
    }

    /// Largest compression Δℓ_max = ℓ0·(b − a) (m), Fig. 2 and eq. (15).
    pub fn max_compression(&self) -> f64 {
        self.leg_length * (self.b - self.a)
    }

    /// The take-off state of eq. (5): r = ℓ0, ṙ = −ṙ_TD, φ = φ_TD + Δφ, φ̇ = φ̇_TD.
    pub fn liftoff(&self) -> Polar {
        Polar {
            r: self.leg_length,
            r_dot: self.c * self.leg_length * self.omega_hat,
            phi: self.phi_td + self.swept_angle(),
            phi_dot: self.omega,
        }
    }
}

/// The approximate apex return map, eq. (26) at a fixed system energy E_s (eq. 27).
#[derive(Clone, Copy, Debug)]
pub struct ApproxSlipMap {
    params: SlipParams,
    energy: f64,
    /// ℓ0·sin α0.
    y_td: f64,
    /// E_s/(m·g): no apex can be higher.
    y_max: f64,
    /// 2g.
    two_g: f64,
    sin_a: f64,
    cos_a: f64,
    l0: f64,
    inv_l0: f64,
    /// k/m.
    omega0_sq: f64,
    /// g/ℓ0.
    g_over_l0: f64,
    /// π − α0 = φ_TD.
    phi_td: f64,
}

impl ApproxSlipMap {
    /// The map at the system energy `energy` (J; finite, > 0).
    pub fn new(params: SlipParams, energy: f64) -> Result<Self, SlipError> {
        check("energy", energy, energy > 0.0, "must be > 0 J")?;
        let (sin_a, cos_a) = params.angle_of_attack.sin_cos();
        let g = params.gravity;
        Ok(Self {
            params,
            energy,
            y_td: params.leg_length * sin_a,
            y_max: energy / (params.mass * g),
            two_g: 2.0 * g,
            sin_a,
            cos_a,
            l0: params.leg_length,
            inv_l0: 1.0 / params.leg_length,
            omega0_sq: params.stiffness / params.mass,
            g_over_l0: g / params.leg_length,
            phi_td: PI - params.angle_of_attack,
        })
    }

    /// The map at the energy of the apex (height y0, speed ẋ0): E_s = m/2·ẋ0² + m·g·y0 (Fig. 5).
    pub fn from_apex(params: SlipParams, apex_height: f64, speed: f64) -> Result<Self, SlipError> {
        let energy = apex_energy(&params, apex_height, speed)?;
        Self::new(params, energy)
    }

    /// The model parameters.
    pub fn params(&self) -> &SlipParams {
        &self.params
    }

    /// The system energy E_s (J).
    pub fn energy(&self) -> f64 {
        self.energy
    }

    /// The touchdown velocity (ẋ, ẏ) from the apex `y` (eq. 24), or why there is none.
    #[inline]
    fn touchdown_velocity(&self, y: f64) -> Result<(f64, f64), StepFailure> {
        if y.is_nan() || y < self.y_td {
            return Err(StepFailure::NoTouchdown {
                apex_height: y,
                touchdown_height: self.y_td,
            });
        }
        if y > self.y_max {
            return Err(StepFailure::NotEnoughEnergy {
                apex_height: y,
                max_height: self.y_max,
            });
        }
        Ok((
            (self.two_g * (self.y_max - y)).sqrt(),
            -(self.two_g * (y - self.y_td)).sqrt(),
        ))
    }

    /// The touchdown polar state from the apex `y` (eq. 24).
    pub fn touchdown(&self, y: f64) -> Result<Polar, StepFailure> {
        let (vx, vy) = self.touchdown_velocity(y)?;
        Ok(Polar::at_touchdown(&self.params, vx, vy))
    }

    /// The swept angle Δφ(y_i) of eq. (18).
    pub fn swept_angle(&self, y: f64) -> Result<f64, StepFailure> {
        Ok(ApproxStance::new(&self.params, &self.touchdown(y)?).swept_angle())
    }

    /// Eq. (26) as printed, for the apex `y` and a swept angle `dphi`:
    /// y_{i+1} = [cos(Δφ − 2α0)·√(m·g·(y − ℓ0·sin α0)) + sin(Δφ − 2α0)·√(E_s − m·g·y)]²/(m·g)
    /// + ℓ0·sin(α0 − Δφ). [`next_apex`](Self::next_apex) computes the same through eq. (25).
    pub fn eq26(&self, y: f64, dphi: f64) -> f64 {
        let p = &self.params;
        let mg = p.mass * p.gravity;
        let a0 = p.angle_of_attack;
        let (s, c) = (dphi - 2.0 * a0).sin_cos();
        let bracket =
            c * (mg * (y - self.y_td)).sqrt() + s * (self.energy - mg * y).max(0.0).sqrt();
        bracket * bracket / mg + p.leg_length * (a0 - dphi).sin()
    }

    /// One step from the apex `y` (m): eqs. (24), (12), (18), (5), (25); allocation-free.
    ///
    /// Fails when the apex is outside [ℓ0·sin α0, E_s/(m·g)], when the radial solution reaches
    /// r ≤ 0 or takes off below the ground (fall), or when ẋ_TO or ẏ_TO is negative (Fig. 5).
    #[inline]
    pub fn next_apex(&self, y: f64) -> StepOutcome {
        let (vx, vy) = match self.touchdown_velocity(y) {
            Ok(v) => v,
            Err(f) => return StepOutcome::Failed(f),
        };
        // Eq. (24): ṙ_TD = −ẋ·cos α0 + ẏ·sin α0 < 0, ω = φ̇_TD = (−ẏ·cos α0 − ẋ·sin α0)/ℓ0.
        let r_dot = -vx * self.cos_a + vy * self.sin_a;
        let w = (-vy * self.cos_a - vx * self.sin_a) * self.inv_l0;
        let w2 = w * w;
        // Eq. (12), with 1/ω̂0 computed once: a = (ω² − g/ℓ0)/ω̂0², c = √(b² − a²) = |ṙ|/(ℓ0·ω̂0),
        // b = √(a² + c²).
        let inv_wh = 1.0 / (self.omega0_sq + 3.0 * w2).sqrt();
        let a = (w2 - self.g_over_l0) * inv_wh * inv_wh;
        let c = r_dot.abs() * self.inv_l0 * inv_wh;
        let b = (a * a + c * c).sqrt();
        // r_min = ℓ0·(1 + a − b) ≤ 0: the radial solution reaches the foot.
        if 1.0 + a - b <= 0.0 {
            return StepOutcome::Failed(StepFailure::Fell);
        }
        // Eq. (18).
        let dphi = 2.0 * w * inv_wh * ((1.0 - 2.0 * a) * (a / b).acos() + 2.0 * c);
        // Eq. (5) then eq. (25): r = ℓ0, ṙ = |ṙ_TD|, φ = π − α0 + Δφ, φ̇ = ω.
        let (s, co) = sin_cos(self.phi_td + dphi);
        if s <= 0.0 {
            return StepOutcome::Failed(StepFailure::Fell);
        }
        let r_dot_to = -r_dot;
        let lw = self.l0 * w;
        liftoff_outcome(
            &self.params,
            r_dot_to * co - lw * s,
            r_dot_to * s + lw * co,
            self.l0 * s,
        )
    }
}

impl ApexReturnMap for ApproxSlipMap {
    fn params(&self) -> &SlipParams {
        &self.params
    }
    fn energy(&self) -> f64 {
        self.energy
    }
    fn step(&self, y: f64) -> Result<StepOutcome, SlipError> {
        check("apex_height", y, true, "must be finite")?;
        Ok(self.next_apex(y))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analysis::slip::a0::{a0_apex_height, a0_stiffness, a0_swept_angle};

    fn fig4() -> (SlipParams, f64) {
        let e = 1.61;
        let k_tilde = a0_stiffness(60f64.to_radians(), e).unwrap();
        let k = SlipParams::stiffness_from_dimensionless(k_tilde, 80.0, 1.0, 9.81);
        let p = SlipParams::human(k, 60.0).unwrap();
        (p, e * 80.0 * 9.81)
    }

    #[test]
    fn eq26_as_printed_equals_the_composed_map() {
        let (p, e) = fig4();
        let m = ApproxSlipMap::new(p, e).unwrap();
        for i in 0..50 {
            let y = p.touchdown_height() + 1e-3 + 0.004 * i as f64;
            let dphi = m.swept_angle(y).unwrap();
            if let StepOutcome::Apex(next) = m.next_apex(y) {
                assert!((next - m.eq26(y, dphi)).abs() < 1e-12, "y = {y}");
            }
        }
    }

    #[test]
    fn a0_fixed_point_is_a_fixed_point_of_eq26() {
        let (p, e) = fig4();
        let m = ApproxSlipMap::new(p, e).unwrap();
        let y = a0_apex_height(60f64.to_radians(), 1.61).unwrap();
        let td = m.touchdown(y).unwrap();
        let st = ApproxStance::new(&p, &td);
        assert!(st.a().abs() < 1e-12, "a = {}", st.a());
        let StepOutcome::Apex(next) = m.next_apex(y) else {
            panic!("failed step")
        };
        assert!((next - y).abs() < 1e-12, "{next} vs {y}");
        let dphi = a0_swept_angle(p.dimensionless_stiffness(), p.angle_of_attack, 1.61).unwrap();
        assert!((dphi - (2.0 * p.angle_of_attack - PI)).abs() < 1e-12);
        assert!((st.swept_angle() - dphi).abs() < 1e-12);
    }

    #[test]
    fn stance_solution_is_consistent() {
        let p = SlipParams::human(11_000.0, 60.0).unwrap();
        let td = p.touchdown(0.95, 5.2).unwrap();
        let st = ApproxStance::new(&p, &td.polar);
        let tc = st.contact_time();
        assert!((st.radius(0.0) - 1.0).abs() < 1e-15);
        assert!((st.radius(tc) - 1.0).abs() < 1e-12);
        assert!((st.angle(tc) - st.liftoff().phi).abs() < 1e-12);
        // Eq. (23) in the form printed with arctan.
        let wh = st.frequency();
        let tc23 = (PI
            + 2.0
                * ((p.gravity - p.leg_length * td.polar.phi_dot.powi(2))
                    / (td.polar.r_dot.abs() * wh))
                    .atan())
            / wh;
        assert!((tc - tc23).abs() < 1e-12);
        // The minimum of r(t) is ℓ0·(1 + a − b).
        let r_min = (0..=10_000)
            .map(|i| st.radius(tc * i as f64 / 1e4))
            .fold(f64::INFINITY, f64::min);
        assert!((1.0 - r_min - st.max_compression()).abs() < 1e-7);
    }
}
