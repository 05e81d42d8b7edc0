//! The Dormand–Prince 8(5,3) embedded Runge–Kutta method (Hairer's DOP853) with its
//! 7th-order dense output.
//!
//! Twelve stages of order 8, first-same-as-last (the thirteenth evaluation, at the new point,
//! is the next step's first stage), and three more stages for the continuous extension of
//! order 7, built only for a step that needs it ([`DormandPrince853::prepare_dense`]). The local
//! error is estimated by the embedded 5th- and 3rd-order solutions combined as
//! err = err₅² / √(err₅² + 0.01·err₃²) (Hairer–Nørsett–Wanner I, §II.10), which behaves like an
//! 8th-order estimate for the step-size controller. No allocation: all
//! stages are fixed-size vectors on the stack.
//!
//! Per accepted step this costs 12 evaluations (11 stages and the FSAL point; 15 with the dense
//! output) against DOPRI5's 6, but at tight tolerances it takes several times fewer steps, and
//! the event scan in [`advance`](super::advance) (guards and interpolation) scales with steps.
//!
//! # References
//! - J. R. Dormand, P. J. Prince, "A family of embedded Runge–Kutta formulae",
//!   J. Comp. Appl. Math. 6 (1980) 19–26; P. J. Prince, J. R. Dormand, "High order embedded
//!   Runge–Kutta formulae", J. Comp. Appl. Math. 7 (1981) 67–75.
//! - E. Hairer, S. P. Nørsett, G. Wanner, *Solving Ordinary Differential Equations I*, 2nd ed.,
//!   Springer (1993): §II.5 (the 8(7) pair), §II.6 (its dense output), §II.10 (the 8(5,3)
//!   error estimator of DOP853), §II.4 (starting step).
//! - E. Hairer, G. Wanner, `dop853.f`, version of April 25, 1996 (corrections March 4, 2002),
//!   <https://www.unige.ch/~hairer/software.html>: the coefficients below (`DP86CO`), the
//!   controller (safety 0.9, 1/3 ≤ h_new/h ≤ 6) and the dense-output formula (`CONTD8`).

// The coefficients are quoted with the 30 digits of their published definition.
#![allow(clippy::excessive_precision)]

use super::{IntegrateError, Stats, Tolerance, hermite, rms};
use crate::math::{Vector, add_scaled_when};
use crate::model::VectorField;

// Nodes c_i, weights b_i of the 8th-order solution, the 3rd-order weights b̂ (BHH, on stages
// 1, 9, 12), the 5th-order error weights (ER), the stage matrix a_ij (a_i2, a_i3 = 0 for i ≥ 4
// except as listed), the three dense-output stages 14–16 and the dense-output weights D4–D7
// (dop853.f, `DP86CO`).
const C2: f64 = 0.526001519587677318785587544488e-01;
const C3: f64 = 0.789002279381515978178381316732e-01;
const C4: f64 = 0.118350341907227396726757197510e+00;
const C5: f64 = 0.281649658092772603273242802490e+00;
const C6: f64 = 0.333333333333333333333333333333e+00;
const C7: f64 = 0.25;
const C8: f64 = 0.307692307692307692307692307692e+00;
const C9: f64 = 0.651282051282051282051282051282e+00;
const C10: f64 = 0.6;
const C11: f64 = 0.857142857142857142857142857142e+00;
const C14: f64 = 0.1;
const C15: f64 = 0.2;
const C16: f64 = 0.777777777777777777777777777778e+00;
const B1: f64 = 5.42937341165687622380535766363e-2;
const B6: f64 = 4.45031289275240888144113950566e0;
const B7: f64 = 1.89151789931450038304281599044e0;
const B8: f64 = -5.8012039600105847814672114227e0;
const B9: f64 = 3.1116436695781989440891606237e-1;
const B10: f64 = -1.52160949662516078556178806805e-1;
const B11: f64 = 2.01365400804030348374776537501e-1;
const B12: f64 = 4.47106157277725905176885569043e-2;
const BHH1: f64 = 0.244094488188976377952755905512e+00;
const BHH2: f64 = 0.733846688281611857341361741547e+00;
const BHH3: f64 = 0.220588235294117647058823529412e-01;
const ER1: f64 = 0.1312004499419488073250102996e-01;
const ER6: f64 = -0.1225156446376204440720569753e+01;
const ER7: f64 = -0.4957589496572501915214079952e+00;
const ER8: f64 = 0.1664377182454986536961530415e+01;
const ER9: f64 = -0.3503288487499736816886487290e+00;
const ER10: f64 = 0.3341791187130174790297318841e+00;
const ER11: f64 = 0.8192320648511571246570742613e-01;
const ER12: f64 = -0.2235530786388629525884427845e-01;
const A21: f64 = 5.26001519587677318785587544488e-2;
const A31: f64 = 1.97250569845378994544595329183e-2;
const A32: f64 = 5.91751709536136983633785987549e-2;
const A41: f64 = 2.95875854768068491816892993775e-2;
const A43: f64 = 8.87627564304205475450678981324e-2;
const A51: f64 = 2.41365134159266685502369798665e-1;
const A53: f64 = -8.84549479328286085344864962717e-1;
const A54: f64 = 9.24834003261792003115737966543e-1;
const A61: f64 = 3.7037037037037037037037037037e-2;
const A64: f64 = 1.70828608729473871279604482173e-1;
const A65: f64 = 1.25467687566822425016691814123e-1;
const A71: f64 = 3.7109375e-2;
const A74: f64 = 1.70252211019544039314978060272e-1;
const A75: f64 = 6.02165389804559606850219397283e-2;
const A76: f64 = -1.7578125e-2;
const A81: f64 = 3.70920001185047927108779319836e-2;
const A84: f64 = 1.70383925712239993810214054705e-1;
const A85: f64 = 1.07262030446373284651809199168e-1;
const A86: f64 = -1.53194377486244017527936158236e-2;
const A87: f64 = 8.27378916381402288758473766002e-3;
const A91: f64 = 6.24110958716075717114429577812e-1;
const A94: f64 = -3.36089262944694129406857109825e0;
const A95: f64 = -8.68219346841726006818189891453e-1;
const A96: f64 = 2.75920996994467083049415600797e1;
const A97: f64 = 2.01540675504778934086186788979e1;
const A98: f64 = -4.34898841810699588477366255144e1;
const A101: f64 = 4.77662536438264365890433908527e-1;
const A104: f64 = -2.48811461997166764192642586468e0;
const A105: f64 = -5.90290826836842996371446475743e-1;
const A106: f64 = 2.12300514481811942347288949897e1;
const A107: f64 = 1.52792336328824235832596922938e1;
const A108: f64 = -3.32882109689848629194453265587e1;
const A109: f64 = -2.03312017085086261358222928593e-2;
const A111: f64 = -9.3714243008598732571704021658e-1;
const A114: f64 = 5.18637242884406370830023853209e0;
const A115: f64 = 1.09143734899672957818500254654e0;
const A116: f64 = -8.14978701074692612513997267357e0;
const A117: f64 = -1.85200656599969598641566180701e1;
const A118: f64 = 2.27394870993505042818970056734e1;
const A119: f64 = 2.49360555267965238987089396762e0;
const A1110: f64 = -3.0467644718982195003823669022e0;
const A121: f64 = 2.27331014751653820792359768449e0;
const A124: f64 = -1.05344954667372501984066689879e1;
const A125: f64 = -2.00087205822486249909675718444e0;
const A126: f64 = -1.79589318631187989172765950534e1;
const A127: f64 = 2.79488845294199600508499808837e1;
const A128: f64 = -2.85899827713502369474065508674e0;
const A129: f64 = -8.87285693353062954433549289258e0;
const A1210: f64 = 1.23605671757943030647266201528e1;
const A1211: f64 = 6.43392746015763530355970484046e-1;
const A141: f64 = 5.61675022830479523392909219681e-2;
const A147: f64 = 2.53500210216624811088794765333e-1;
const A148: f64 = -2.46239037470802489917441475441e-1;
const A149: f64 = -1.24191423263816360469010140626e-1;
const A1410: f64 = 1.5329179827876569731206322685e-1;
const A1411: f64 = 8.20105229563468988491666602057e-3;
const A1412: f64 = 7.56789766054569976138603589584e-3;
const A1413: f64 = -8.298e-3;
const A151: f64 = 3.18346481635021405060768473261e-2;
const A156: f64 = 2.83009096723667755288322961402e-2;
const A157: f64 = 5.35419883074385676223797384372e-2;
const A158: f64 = -5.49237485713909884646569340306e-2;
const A1511: f64 = -1.08347328697249322858509316994e-4;
const A1512: f64 = 3.82571090835658412954920192323e-4;
const A1513: f64 = -3.40465008687404560802977114492e-4;
const A1514: f64 = 1.41312443674632500278074618366e-1;
const A161: f64 = -4.28896301583791923408573538692e-1;
const A166: f64 = -4.69762141536116384314449447206e0;
const A167: f64 = 7.68342119606259904184240953878e0;
const A168: f64 = 4.06898981839711007970213554331e0;
const A169: f64 = 3.56727187455281109270669543021e-1;
const A1613: f64 = -1.39902416515901462129418009734e-3;
const A1614: f64 = 2.9475147891527723389556272149e0;
const A1615: f64 = -9.15095847217987001081870187138e0;
const D41: f64 = -0.84289382761090128651353491142e+01;
const D46: f64 = 0.56671495351937776962531783590e+00;
const D47: f64 = -0.30689499459498916912797304727e+01;
const D48: f64 = 0.23846676565120698287728149680e+01;
const D49: f64 = 0.21170345824450282767155149946e+01;
const D410: f64 = -0.87139158377797299206789907490e+00;
const D411: f64 = 0.22404374302607882758541771650e+01;
const D412: f64 = 0.63157877876946881815570249290e+00;
const D413: f64 = -0.88990336451333310820698117400e-01;
const D414: f64 = 0.18148505520854727256656404962e+02;
const D415: f64 = -0.91946323924783554000451984436e+01;
const D416: f64 = -0.44360363875948939664310572000e+01;
const D51: f64 = 0.10427508642579134603413151009e+02;
const D56: f64 = 0.24228349177525818288430175319e+03;
const D57: f64 = 0.16520045171727028198505394887e+03;
const D58: f64 = -0.37454675472269020279518312152e+03;
const D59: f64 = -0.22113666853125306036270938578e+02;
const D510: f64 = 0.77334326684722638389603898808e+01;
const D511: f64 = -0.30674084731089398182061213626e+02;
const D512: f64 = -0.93321305264302278729567221706e+01;
const D513: f64 = 0.15697238121770843886131091075e+02;
const D514: f64 = -0.31139403219565177677282850411e+02;
const D515: f64 = -0.93529243588444783865713862664e+01;
const D516: f64 = 0.35816841486394083752465898540e+02;
const D61: f64 = 0.19985053242002433820987653617e+02;
const D66: f64 = -0.38703730874935176555105901742e+03;
const D67: f64 = -0.18917813819516756882830838328e+03;
const D68: f64 = 0.52780815920542364900561016686e+03;
const D69: f64 = -0.11573902539959630126141871134e+02;
const D610: f64 = 0.68812326946963000169666922661e+01;
const D611: f64 = -0.10006050966910838403183860980e+01;
const D612: f64 = 0.77771377980534432092869265740e+00;
const D613: f64 = -0.27782057523535084065932004339e+01;
const D614: f64 = -0.60196695231264120758267380846e+02;
const D615: f64 = 0.84320405506677161018159903784e+02;
const D616: f64 = 0.11992291136182789328035130030e+02;
const D71: f64 = -0.25693933462703749003312586129e+02;
const D76: f64 = -0.15418974869023643374053993627e+03;
const D77: f64 = -0.23152937917604549567536039109e+03;
const D78: f64 = 0.35763911791061412378285349910e+03;
const D79: f64 = 0.93405324183624310003907691704e+02;
const D710: f64 = -0.37458323136451633156875139351e+02;
const D711: f64 = 0.10409964950896230045147246184e+03;
const D712: f64 = 0.29840293426660503123344363579e+02;
const D713: f64 = -0.43533456590011143754432175058e+02;
const D714: f64 = 0.96324553959188282948394950600e+02;
const D715: f64 = -0.39177261675615439165231486172e+02;
const D716: f64 = -0.14972683625798562581422125276e+03;

/// Safety factor of the step-size prediction. Hairer's 0.9 with the exact e^(−1/8); with
/// [`inv_eighth_root`] 0.87 took the fewest evaluations over seven gaits (marathon at four
/// starts and ε values, Table I at ε = 1, 5, 25; 200 strides each): 1.3 % fewer than before.
const SAFE: f64 = 0.87;
/// Lower bound of h_new/h (Hairer's FAC1).
const MIN_GROWTH: f64 = 0.333;
/// Upper bound of h_new/h (Hairer's FAC2).
const MAX_GROWTH: f64 = 6.0;
/// An accepted error below this fraction of the previous one counts as a drop of the estimate.
const DROP: f64 = 0.7;
/// Largest h_new/h right after such a drop.
const DROP_GROWTH: f64 = 1.1;
/// Smallest step relative to t before the integrator gives up (as for DOPRI5).
const MIN_STEP_FACTOR: f64 = 1e3 * f64::EPSILON;
/// Rejections of one step before giving up.
const MAX_REJECTIONS: usize = 60;

/// e^(−1/8) for e = p/√q (the controller's exponent), without a square root or division: the
/// bits of a positive float, less those of 1.0, are 2⁵²·log₂ of it to within 0.09·2⁵², so the
/// power is two shifts (within 1.1 %, which the safety factor absorbs). The next step waits on
/// this factor; three square roots and two divisions there cost about a tenth of the stride.
#[inline]
fn inv_eighth_root(p: f64, q: f64) -> f64 {
    const ONE: i64 = 0x3ff0_0000_0000_0000;
    let log = |x: f64| x.to_bits() as i64 - ONE;
    f64::from_bits((ONE - (log(p) >> 3) + (log(q) >> 4)) as u64)
}

/// DOP853 integrator state for a system of dimension `N`.
///
/// After a successful [`step`](Self::step) the solution is at [`t`](Self::t) and the dense
/// output covers `[t_prev, t]`; after an error the state is unchanged.
#[derive(Clone, Debug)]
pub struct DormandPrince853<const N: usize> {
    tol: Tolerance,
    t: f64,
    x: Vector<N>,
    f: Vector<N>,
    t_prev: f64,
    /// Proposed size of the next step (unclamped by step-end targets).
    h: f64,
    h_max: f64,
    /// Length of the last accepted step (the dense output's interval is `[t_prev, t_prev + h_dense]`).
    h_dense: f64,
    /// End of the last accepted step and the state there (kept across [`rewind_to`](Self::rewind_to),
    /// so that the dense output is exact at the step's end).
    t_next: f64,
    x_next: Vector<N>,
    /// Dense-output coefficients of the last step (Hairer's `CONT`, 8 vectors); `cont[0]` is the
    /// step's start state, the rest are valid once `dense_ready`.
    cont: [Vector<N>; 8],
    /// Stages k1, k6–k12 of the last accepted step and its step size, kept for the dense output
    /// (k13, the FSAL evaluation at its end, is `f`).
    stages: [Vector<N>; 8],
    h_stage: f64,
    /// Whether `cont` holds the last step's dense output.
    dense_ready: bool,
    /// Error ratio of the last accepted step (0 after `init`).
    err_old: f64,
    /// Size of the first accepted, unclamped step since `init` (0 before it).
    first_step: f64,
    stats: Stats,
}

impl<const N: usize> DormandPrince853<N> {
    /// A new integrator; call [`init`](Self::init) before stepping.
    pub fn new(tol: Tolerance) -> Self {
        let z = Vector::<N>::zeros();
        Self {
            tol,
            t: 0.0,
            x: z,
            f: z,
            t_prev: 0.0,
            h: 0.0,
            h_max: f64::INFINITY,
            h_dense: 0.0,
            t_next: 0.0,
            x_next: z,
            cont: [z; 8],
            stages: [z; 8],
            h_stage: 0.0,
            dense_ready: true,
            err_old: 0.0,
            first_step: 0.0,
            stats: Stats::default(),
        }
    }

    /// The tolerances in use.
    pub fn tolerance(&self) -> Tolerance {
        self.tol
    }

    /// Sets the size of the first step (otherwise chosen by the starting-step heuristic).
    pub fn set_initial_step(&mut self, h: f64) {
        self.h = h;
    }

    /// The size of the first accepted step since [`init`](Self::init) that was not shortened to
    /// land on a target: a good first step for a phase that starts like this one did.
    pub fn first_step(&self) -> Option<f64> {
        (self.first_step > 0.0).then_some(self.first_step)
    }

    /// Caps the step size (e.g. to compare with a fixed-step reference).
    pub fn set_max_step(&mut self, h_max: f64) {
        self.h_max = h_max;
    }

    /// Starts (or restarts after a reset) at (t0, x0); keeps the last proposed step size if any,
    /// else chooses one by Hairer's starting-step heuristic (§II.4, `HINIT` with order 8).
    pub fn init<S: VectorField<N>>(&mut self, sys: &S, t0: f64, x0: Vector<N>) {
        self.t = t0;
        self.t_prev = t0;
        self.x = x0;
        self.f = sys.rhs(t0, &x0);
        self.stats.evaluations += 1;
        self.h_dense = 0.0;
        self.t_next = t0;
        self.x_next = x0;
        self.cont = [Vector::zeros(); 8];
        self.cont[0] = x0;
        self.dense_ready = true;
        self.first_step = 0.0;
        self.err_old = 0.0;
        if !(self.h > 0.0 && self.h.is_finite()) {
            self.h = self.initial_step(sys);
        }
    }

    fn initial_step<S: VectorField<N>>(&mut self, sys: &S) -> f64 {
        let sk = self.x.map(|v| self.tol.atol + self.tol.rtol * v.abs());
        let d0 = rms(&self.x, &sk);
        let d1 = rms(&self.f, &sk);
        let h0 = if d0 < 1e-5 || d1 < 1e-5 {
            1e-6
        } else {
            0.01 * d0 / d1
        }
        .min(self.h_max);
        let x1 = self.x + self.f * h0;
        let f1 = sys.rhs(self.t + h0, &x1);
        self.stats.evaluations += 1;
        let d2 = rms(&(f1 - self.f), &sk) / h0;
        let dm = d1.max(d2);
        let h1 = if dm <= 1e-15 {
            (h0 * 1e-3).max(1e-6)
        } else {
            (0.01 / dm).sqrt().sqrt().sqrt()
        };
        (100.0 * h0).min(h1).min(self.h_max)
    }

    /// Current time.
    pub fn t(&self) -> f64 {
        self.t
    }
    /// Start of the last step (the dense output covers `[t_prev, t]`).
    pub fn t_prev(&self) -> f64 {
        self.t_prev
    }
    /// Current state.
    pub fn x(&self) -> &Vector<N> {
        &self.x
    }
    /// f(t, x) at the current state.
    pub fn dxdt(&self) -> &Vector<N> {
        &self.f
    }
    /// The interval `[t_prev, t_prev + h]` covered by the last accepted step's dense output.
    pub fn last_step(&self) -> (f64, f64) {
        (self.t_prev, self.t_prev + self.h_dense)
    }
    /// Work counters.
    pub fn stats(&self) -> Stats {
        self.stats
    }

    /// Takes one accepted step, ending no later than `t_end` (exactly at `t_end` if it is
    /// reached). On error the state is unchanged.
    pub fn step<S: VectorField<N>>(&mut self, sys: &S, t_end: f64) -> Result<(), IntegrateError> {
        let remaining = t_end - self.t;
        if remaining <= 0.0 {
            return Err(IntegrateError::NoProgress { t: self.t, t_end });
        }
        let mut h = self.h.min(self.h_max);
        let mut clamped = false;
        let mut rejected = false;
        for _ in 0..MAX_REJECTIONS {
            if h >= remaining * (1.0 - 1e-12) {
                h = remaining;
                clamped = true;
            }
            if h <= MIN_STEP_FACTOR * self.t.abs().max(1.0) * 1e-3 {
                return Err(IntegrateError::StepSizeTooSmall { t: self.t, h });
            }
            let (t, x) = (self.t, self.x);
            let fused = sys.fused_multiply_add();
            // Each stage point is x + h·Σⱼ a_ij·k_j with the newest stage added last, scaled
            // by a precomputed a_ij·h: the next evaluation waits on one multiply–add only
            // (fused where the target has FMA).
            let k1 = self.f;
            let k2 = sys.rhs(t + C2 * h, &add_scaled_when(fused, x, A21 * h, &k1));
            let k3 = sys.rhs(
                t + C3 * h,
                &add_scaled_when(fused, x + k1 * (A31 * h), A32 * h, &k2),
            );
            let k4 = sys.rhs(
                t + C4 * h,
                &add_scaled_when(fused, x + k1 * (A41 * h), A43 * h, &k3),
            );
            let k5 = sys.rhs(
                t + C5 * h,
                &add_scaled_when(fused, x + (k1 * A51 + k3 * A53) * h, A54 * h, &k4),
            );
            let k6 = sys.rhs(
                t + C6 * h,
                &add_scaled_when(fused, x + (k1 * A61 + k4 * A64) * h, A65 * h, &k5),
            );
            let k7 = sys.rhs(
                t + C7 * h,
                &add_scaled_when(
                    fused,
                    x + (k1 * A71 + k4 * A74 + k5 * A75) * h,
                    A76 * h,
                    &k6,
                ),
            );
            let k8 = sys.rhs(
                t + C8 * h,
                &add_scaled_when(
                    fused,
                    x + (k1 * A81 + k4 * A84 + k5 * A85 + k6 * A86) * h,
                    A87 * h,
                    &k7,
                ),
            );
            let k9 = sys.rhs(
                t + C9 * h,
                &add_scaled_when(
                    fused,
                    x + (k1 * A91 + k4 * A94 + k5 * A95 + k6 * A96 + k7 * A97) * h,
                    A98 * h,
                    &k8,
                ),
            );
            let k10 = sys.rhs(
                t + C10 * h,
                &add_scaled_when(
                    fused,
                    x + (k1 * A101 + k4 * A104 + k5 * A105 + k6 * A106 + k7 * A107 + k8 * A108) * h,
                    A109 * h,
                    &k9,
                ),
            );
            let k11 = sys.rhs(
                t + C11 * h,
                &add_scaled_when(
                    fused,
                    x + (k1 * A111
                        + k4 * A114
                        + k5 * A115
                        + k6 * A116
                        + k7 * A117
                        + k8 * A118
                        + k9 * A119)
                        * h,
                    A1110 * h,
                    &k10,
                ),
            );
            let t1 = if clamped { t_end } else { t + h };
            let k12 = sys.rhs(
                t1,
                &add_scaled_when(
                    fused,
                    x + (k1 * A121
                        + k4 * A124
                        + k5 * A125
                        + k6 * A126
                        + k7 * A127
                        + k8 * A128
                        + k9 * A129
                        + k10 * A1210)
                        * h,
                    A1211 * h,
                    &k11,
                ),
            );
            self.stats.evaluations += 11;
            // The 8th-order increment (divided by h) and the new point.
            let incr =
                k1 * B1 + k6 * B6 + k7 * B7 + k8 * B8 + k9 * B9 + k10 * B10 + k11 * B11 + k12 * B12;
            let x1 = x + incr * h;
            // Error estimates (divided by h): 5th order (ER), and 3rd order (b − b̂).
            let err5 = k1 * ER1
                + k6 * ER6
                + k7 * ER7
                + k8 * ER8
                + k9 * ER9
                + k10 * ER10
                + k11 * ER11
                + k12 * ER12;
            let err3 = incr - k1 * BHH1 - k9 * BHH2 - k12 * BHH3;
            let mut e5 = 0.0;
            let mut e3 = 0.0;
            for i in 0..N {
                let sk = self.tol.atol + self.tol.rtol * x[i].abs().max(x1[i].abs());
                let r5 = err5[i] / sk;
                let r3 = err3[i] / sk;
                e5 += r5 * r5;
                e3 += r3 * r3;
            }
            let mut deno = e5 + 0.01 * e3;
            if deno <= 0.0 {
                deno = 1.0;
            }
            // e = p/√q. The next step waits on the step-size factor, so it is computed from p
            // and q without a square root or division; e itself is only compared.
            let (p, q) = (h * e5, N as f64 * deno);
            let e = p / q.sqrt();
            if !e.is_finite() || !x1.iter().all(|v| v.is_finite()) {
                if !(x1.iter().all(|v| v.is_finite())) && h < 1e-12 {
                    return Err(IntegrateError::NonFinite { t });
                }
                self.stats.rejected += 1;
                h *= 0.1;
                clamped = false;
                rejected = true;
                continue;
            }
            let growth = SAFE * inv_eighth_root(p, q);
            if p * p <= q {
                let k13 = sys.rhs(t1, &x1);
                self.stats.evaluations += 1;
                // The dense output is built from these on demand (`prepare_dense`).
                self.stages = [k1, k6, k7, k8, k9, k10, k11, k12];
                self.h_stage = h;
                self.dense_ready = false;
                self.cont[0] = x;
                self.t_prev = t;
                self.h_dense = t1 - t;
                self.t_next = t1;
                self.x_next = x1;
                self.t = t1;
                self.x = x1;
                self.f = k13;
                self.stats.accepted += 1;
                if !clamped && self.first_step == 0.0 {
                    self.first_step = t1 - t;
                }
                // Hairer's controller: 1/3 ≤ h_new/h ≤ 6, and no growth right after a rejection.
                // DOP853's error estimate now and then drops far below its trend (a component of
                // err₅ passing through zero); growing the step on such a drop mostly ends in a
                // rejection, so after a drop below DROP·err_old the growth is capped at 1.1.
                let dropped = p * p < (DROP * self.err_old).powi(2) * q;
                let max_growth = if dropped { DROP_GROWTH } else { MAX_GROWTH };
                self.err_old = e;
                let mut h_new = h * growth.clamp(MIN_GROWTH, max_growth);
                if rejected {
                    h_new = h_new.min(h);
                }
                let h_new = h_new.min(self.h_max);
                // A step shortened to hit `t_end` does not shrink the next proposal.
                self.h = if clamped { self.h.max(h_new) } else { h_new };
                return Ok(());
            }
            self.stats.rejected += 1;
            h *= growth.max(MIN_GROWTH);
            clamped = false;
            rejected = true;
        }
        Err(IntegrateError::StepSizeTooSmall { t: self.t, h })
    }

    /// Builds the 7th-order dense output of the last accepted step (Hairer's `CONTD8`): three
    /// more stages (14–16) and the coefficients `cont`. [`step`](Self::step) leaves this undone,
    /// since most steps need no interpolation; call it before [`interpolate`](Self::interpolate).
    pub fn prepare_dense<S: VectorField<N>>(&mut self, sys: &S) {
        if self.dense_ready {
            return;
        }
        self.dense_ready = true;
        let [k1, k6, k7, k8, k9, k10, k11, k12] = self.stages;
        let k13 = self.f;
        let (t, x, x1, h) = (self.t_prev, self.cont[0], self.x_next, self.h_stage);
        // The three extra stages of the continuous extension.
        let k14 = sys.rhs(
            t + C14 * h,
            &(x + (k1 * A141
                + k7 * A147
                + k8 * A148
                + k9 * A149
                + k10 * A1410
                + k11 * A1411
                + k12 * A1412
                + k13 * A1413)
                * h),
        );
        let k15 = sys.rhs(
            t + C15 * h,
            &(x + (k1 * A151
                + k6 * A156
                + k7 * A157
                + k8 * A158
                + k11 * A1511
                + k12 * A1512
                + k13 * A1513
                + k14 * A1514)
                * h),
        );
        let k16 = sys.rhs(
            t + C16 * h,
            &(x + (k1 * A161
                + k6 * A166
                + k7 * A167
                + k8 * A168
                + k9 * A169
                + k13 * A1613
                + k14 * A1614
                + k15 * A1615)
                * h),
        );
        self.stats.evaluations += 3;
        let dx = x1 - x;
        let bspl = k1 * h - dx;
        self.cont = [
            x,
            dx,
            bspl,
            dx - k13 * h - bspl,
            (k1 * D41
                + k6 * D46
                + k7 * D47
                + k8 * D48
                + k9 * D49
                + k10 * D410
                + k11 * D411
                + k12 * D412
                + k13 * D413
                + k14 * D414
                + k15 * D415
                + k16 * D416)
                * h,
            (k1 * D51
                + k6 * D56
                + k7 * D57
                + k8 * D58
                + k9 * D59
                + k10 * D510
                + k11 * D511
                + k12 * D512
                + k13 * D513
                + k14 * D514
                + k15 * D515
                + k16 * D516)
                * h,
            (k1 * D61
                + k6 * D66
                + k7 * D67
                + k8 * D68
                + k9 * D69
                + k10 * D610
                + k11 * D611
                + k12 * D612
                + k13 * D613
                + k14 * D614
                + k15 * D615
                + k16 * D616)
                * h,
            (k1 * D71
                + k6 * D76
                + k7 * D77
                + k8 * D78
                + k9 * D79
                + k10 * D710
                + k11 * D711
                + k12 * D712
                + k13 * D713
                + k14 * D714
                + k15 * D715
                + k16 * D716)
                * h,
        ];
    }

    /// Dense output at `t` in the last accepted step `[t_prev, t_prev + h]` (7th order,
    /// continuous, exact at both ends), also after [`rewind_to`](Self::rewind_to).
    ///
    /// Needs [`prepare_dense`](Self::prepare_dense) after the step (checked in debug builds).
    pub fn interpolate(&self, t: f64) -> Vector<N> {
        let h = self.h_dense;
        if h == 0.0 || t == self.t_prev {
            return self.cont[0];
        }
        if t == self.t_next {
            return self.x_next;
        }
        debug_assert!(
            self.dense_ready,
            "DOP853 dense output used before prepare_dense"
        );
        let s = (t - self.t_prev) / h;
        let s1 = 1.0 - s;
        let c = &self.cont;
        let conpar = c[4] + (c[5] + (c[6] + c[7] * s) * s1) * s;
        c[0] + (c[1] + (c[2] + (c[3] + conpar * s1) * s) * s1) * s
    }

    /// The cubic Hermite interpolant of the last step through its end states and slopes (the
    /// first stage and the FSAL evaluation): 3rd order, exact at both ends, no extra evaluation.
    pub fn hermite(&self, t: f64) -> Vector<N> {
        let h = self.h_dense;
        if h == 0.0 || t == self.t_prev {
            return self.cont[0];
        }
        if t == self.t_next {
            return self.x_next;
        }
        hermite(
            (t - self.t_prev) / h,
            h,
            (&self.cont[0], &self.stages[0]),
            (&self.x_next, &self.f),
        )
    }

    /// Moves the current point back to `t` in the last step's interval (after an event), taking
    /// the state from the dense output (prepared first); the caller re-`init`s with the (reset)
    /// state.
    pub fn rewind_to(&mut self, t: f64) -> Vector<N> {
        let x = self.interpolate(t);
        self.t = t;
        self.x = x;
        x
    }
}

super::forward_dense_integrator!(DormandPrince853);

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::Vector;

    struct Harmonic;
    impl VectorField<2> for Harmonic {
        fn rhs(&self, _t: f64, x: &Vector<2>) -> Vector<2> {
            Vector::<2>::new(x[1], -x[0])
        }
    }

    #[test]
    fn takes_fewer_steps_than_dopri5_at_tight_tolerance() {
        let t_end = 20.0 * std::f64::consts::PI;
        let mut ig = DormandPrince853::<2>::new(Tolerance::DEFAULT);
        ig.init(&Harmonic, 0.0, Vector::<2>::new(1.0, 0.0));
        let mut ig5 = super::super::DormandPrince54::<2>::new(Tolerance::DEFAULT);
        ig5.init(&Harmonic, 0.0, Vector::<2>::new(1.0, 0.0));
        while ig.t() < t_end {
            ig.step(&Harmonic, t_end).unwrap();
        }
        while ig5.t() < t_end {
            ig5.step(&Harmonic, t_end).unwrap();
        }
        assert!(
            3 * ig.stats().accepted < ig5.stats().accepted,
            "{:?} vs {:?}",
            ig.stats(),
            ig5.stats()
        );
        // On this smooth problem the controller never overshoots.
        assert_eq!(ig.stats().rejected, 0);
    }

    #[test]
    fn dense_output_is_built_on_demand_and_the_hermite_interpolant_is_third_order() {
        let mut ig = DormandPrince853::<2>::new(Tolerance::DEFAULT);
        ig.set_initial_step(0.2);
        ig.init(&Harmonic, 0.0, Vector::<2>::new(1.0, 0.0));
        ig.step(&Harmonic, f64::INFINITY).unwrap();
        let (t0, t1) = ig.last_step();
        // 12 evaluations per step (11 stages + FSAL), plus the first one at init.
        assert_eq!(ig.stats().evaluations, 1 + 12 * ig.stats().accepted);
        // Exact at the ends, error ≈ h⁴/384·max|x⁗| inside.
        assert_eq!(ig.hermite(t0), Vector::<2>::new(1.0, 0.0));
        assert_eq!(ig.hermite(t1), *ig.x());
        let h = t1 - t0;
        let tm = 0.5 * (t0 + t1);
        let err = (ig.hermite(tm)[0] - tm.cos()).abs();
        assert!(err < h.powi(4) / 384.0 * 1.01 && err > 1e-9, "{err}");
        ig.prepare_dense(&Harmonic);
        ig.prepare_dense(&Harmonic);
        assert_eq!(ig.stats().evaluations, 1 + 12 * ig.stats().accepted + 3);
        assert!((ig.interpolate(tm)[0] - tm.cos()).abs() < 1e-10);
    }

    #[test]
    fn dense_output_is_exact_at_the_step_start_and_survives_rewind() {
        let mut ig = DormandPrince853::<2>::new(Tolerance::DEFAULT);
        ig.init(&Harmonic, 0.0, Vector::<2>::new(1.0, 0.0));
        ig.step(&Harmonic, f64::INFINITY).unwrap();
        ig.prepare_dense(&Harmonic);
        let x0 = Vector::<2>::new(1.0, 0.0);
        let (t0, t1) = ig.last_step();
        assert_eq!(ig.interpolate(t0), x0);
        let x1 = *ig.x();
        let tm = 0.5 * (t0 + t1);
        let xm = ig.interpolate(tm);
        assert_eq!(ig.rewind_to(tm), xm);
        assert_eq!(ig.t(), tm);
        assert_eq!(*ig.x(), xm);
        // The step's dense output is still there, ends included.
        assert_eq!(ig.interpolate(t1), x1);
        assert_eq!(ig.interpolate(t0), x0);
        assert_eq!(ig.last_step(), (t0, t1));
    }

    #[test]
    fn lands_on_t_end_without_shrinking_the_next_proposal() {
        let mut ig = DormandPrince853::<2>::new(Tolerance::DEFAULT);
        ig.init(&Harmonic, 0.0, Vector::<2>::new(1.0, 0.0));
        ig.step(&Harmonic, f64::INFINITY).unwrap();
        let h_free = ig.t() - ig.t_prev();
        let t_end = ig.t() + 1e-3 * h_free;
        ig.step(&Harmonic, t_end).unwrap();
        assert_eq!(ig.t(), t_end);
        // The next free step is as long as an unclamped one would have been (or longer).
        let t = ig.t();
        ig.step(&Harmonic, f64::INFINITY).unwrap();
        assert!(ig.t() - t >= h_free, "{} < {h_free}", ig.t() - t);
    }

    #[test]
    fn reports_a_singular_field() {
        struct Blowup;
        impl VectorField<1> for Blowup {
            fn rhs(&self, _t: f64, x: &Vector<1>) -> Vector<1> {
                Vector::<1>::new(x[0] * x[0])
            }
        }
        // x' = x², x(0) = 1 blows up at t = 1.
        let mut ig = DormandPrince853::<1>::new(Tolerance::DEFAULT);
        ig.init(&Blowup, 0.0, Vector::<1>::new(1.0));
        let mut result = Ok(());
        for _ in 0..100_000 {
            result = ig.step(&Blowup, 2.0);
            if result.is_err() {
                break;
            }
        }
        // It stops at the singularity (to the accuracy of the solution) with a finite state.
        assert!(
            matches!(result, Err(IntegrateError::StepSizeTooSmall { .. })),
            "{result:?}"
        );
        assert!((ig.t() - 1.0).abs() < 1e-9, "stopped at t = {}", ig.t());
        assert!(ig.x()[0].is_finite() && ig.x()[0] > 1e9);
    }
}
