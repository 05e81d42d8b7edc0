//! Two-parameter stability maps: the spring-mass model's step counts of Geyer et al. (2005),
//! Fig. 5, and the quartic running model's fixed point, Floquet multipliers and strides survived
//! from a disturbed start. Pure code: the cells are computed in parallel (rayon) and reported
//! through a progress callback; printing and figures live in the CLI and `plot`.

use crate::analysis::floquet::apex_stability;
use crate::analysis::slip::{NumericalSlipMap, STABLE_STEPS, StepFailure, count_steps};
use crate::analysis::slip_approx::ApproxSlipMap;
use crate::analysis::{ApexMap, SHOOTING_TOLERANCE, fixed_point};
use crate::integrate::Tolerance;
use crate::model::ModelError;
use crate::model::running::RunningParams;
use crate::model::slip::SlipParams;
use rayon::prelude::*;

/// An evenly spaced, inclusive grid `start:stop:count` of one swept parameter.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct Axis {
    /// First value.
    pub start: f64,
    /// Last value (equal to `start` when `count` is 1).
    pub stop: f64,
    /// Number of values, at least 1.
    pub count: usize,
}

/// A grid that has no values or runs backwards.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum AxisError {
    /// Not three `:`-separated fields.
    #[error("`{0}` is not a range: write START:STOP:COUNT, e.g. 5000:20000:200")]
    Syntax(String),
    /// A field that is not a finite number.
    #[error("`{text}` in range `{range}` is not a finite number")]
    Number {
        /// The range as given.
        range: String,
        /// The offending field.
        text: String,
    },
    /// COUNT is zero.
    #[error("range `{0}` is empty: COUNT must be at least 1")]
    Empty(String),
    /// STOP < START, or START = STOP with more than one value.
    #[error("range `{0}` is inverted or empty: STOP must be greater than START (or COUNT = 1)")]
    Inverted(String),
}

impl std::str::FromStr for Axis {
    type Err = AxisError;
    fn from_str(s: &str) -> Result<Self, AxisError> {
        let f: Vec<&str> = s.split(':').map(str::trim).collect();
        let [a, b, n] = f[..] else {
            return Err(AxisError::Syntax(s.into()));
        };
        let num = |t: &str| match t.parse::<f64>() {
            Ok(v) if v.is_finite() => Ok(v),
            _ => Err(AxisError::Number {
                range: s.into(),
                text: t.into(),
            }),
        };
        let (start, stop) = (num(a)?, num(b)?);
        let count: usize = n.parse().map_err(|_| AxisError::Number {
            range: s.into(),
            text: n.into(),
        })?;
        Axis::new(start, stop, count).map_err(|e| match e {
            AxisError::Empty(_) => AxisError::Empty(s.into()),
            _ => AxisError::Inverted(s.into()),
        })
    }
}

impl Axis {
    /// A validated grid: `count ≥ 1`, `stop > start` unless `count` is 1.
    pub fn new(start: f64, stop: f64, count: usize) -> Result<Self, AxisError> {
        let text = format!("{start}:{stop}:{count}");
        if count == 0 {
            return Err(AxisError::Empty(text));
        }
        if !(start.is_finite() && stop.is_finite()) {
            return Err(AxisError::Syntax(text));
        }
        if count == 1 && start != stop {
            return Err(AxisError::Inverted(text));
        }
        if count > 1 && stop <= start {
            return Err(AxisError::Inverted(text));
        }
        Ok(Self { start, stop, count })
    }

    /// Spacing between neighbouring values (0 for a single value).
    pub fn step(&self) -> f64 {
        if self.count > 1 {
            (self.stop - self.start) / (self.count - 1) as f64
        } else {
            0.0
        }
    }

    /// The `i`-th value.
    pub fn value(&self, i: usize) -> f64 {
        if i + 1 == self.count {
            self.stop
        } else {
            self.start + self.step() * i as f64
        }
    }

    /// All values.
    pub fn values(&self) -> impl Iterator<Item = f64> + '_ {
        (0..self.count).map(|i| self.value(i))
    }
}

/// A computed map: `cells[j * x.count + i]` is the cell at (x_i, y_j).
#[derive(Clone, Debug, serde::Serialize)]
pub struct Map<C> {
    /// The first (horizontal) parameter.
    pub x: Axis,
    /// The second (vertical) parameter.
    pub y: Axis,
    /// Cells, row by row (y outer, x inner).
    pub cells: Vec<C>,
}

impl<C> Map<C> {
    /// The cell at (x_i, y_j).
    pub fn get(&self, i: usize, j: usize) -> &C {
        &self.cells[j * self.x.count + i]
    }
}

/// Computes every cell `f(x_i, y_j)` in parallel over the available cores, calling `progress`
/// once per finished cell (from any worker thread).
pub fn sweep<C: Send>(
    x: Axis,
    y: Axis,
    f: impl Fn(f64, f64) -> C + Sync,
    progress: &(dyn Fn() + Sync),
) -> Map<C> {
    let n = x.count * y.count;
    let cells = (0..n)
        .into_par_iter()
        .map(|k| {
            let c = f(x.value(k % x.count), y.value(k / x.count));
            progress();
            c
        })
        .collect();
    Map { x, y, cells }
}

/// One cell of the spring-mass map (Fig. 5).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct SlipCell {
    /// Successful steps from y0 = ℓ0, at most the requested number.
    pub steps: usize,
    /// More than [`STABLE_STEPS`] steps.
    pub stable: bool,
    /// Why the run stopped early, if it did.
    pub failure: Option<StepFailure>,
    /// Invalid parameters for this cell (then `steps` is 0).
    pub error: Option<&'static str>,
}

/// The fixed part of a spring-mass sweep over stiffness k (N/m) × angle of attack α0 (deg).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct SlipSweep {
    /// Mass m (kg).
    pub mass: f64,
    /// Leg rest length ℓ0 (m).
    pub leg_length: f64,
    /// Gravity g (m/s²).
    pub gravity: f64,
    /// Forward speed ẋ0 at the first apex y0 = ℓ0 (m/s).
    pub speed: f64,
    /// Steps to run per cell (Fig. 5: 24 + 1, so that "stable" is decidable).
    pub max_steps: usize,
    /// Use the approximate map of eq. (26) instead of integrating the stance.
    pub approximate: bool,
}

impl SlipSweep {
    /// Fig. 5's set-up: m = 80 kg, ℓ0 = 1 m, g = 9.81 m/s², ẋ0 = 5 m/s, 25 steps.
    pub fn fig5(approximate: bool) -> Self {
        Self {
            mass: 80.0,
            leg_length: 1.0,
            gravity: 9.81,
            speed: 5.0,
            max_steps: STABLE_STEPS + 1,
            approximate,
        }
    }

    /// One cell at stiffness `k` (N/m) and angle of attack `angle_deg` (deg).
    pub fn cell(&self, k: f64, angle_deg: f64) -> SlipCell {
        let bad = |e: &'static str| SlipCell {
            steps: 0,
            stable: false,
            failure: None,
            error: Some(e),
        };
        let Ok(p) =
            SlipParams::with_degrees(self.mass, k, self.leg_length, angle_deg, self.gravity)
        else {
            return bad("invalid parameters");
        };
        let y0 = p.leg_length;
        let r = if self.approximate {
            ApproxSlipMap::from_apex(p, y0, self.speed)
                .and_then(|m| count_steps(&m, y0, self.max_steps, &mut |_| {}))
        } else {
            NumericalSlipMap::from_apex(p, y0, self.speed, Tolerance::DEFAULT)
                .and_then(|m| count_steps(&m, y0, self.max_steps, &mut |_| {}))
        };
        match r {
            Ok(c) => SlipCell {
                steps: c.steps,
                stable: c.stable(),
                failure: c.failure,
                error: None,
            },
            Err(_) => bad("step computation failed"),
        }
    }

    /// The whole map, k (N/m) along `x`, α0 (deg) along `y`.
    pub fn run(&self, k: Axis, angle: Axis, progress: &(dyn Fn() + Sync)) -> Map<SlipCell> {
        sweep(k, angle, |k, a| self.cell(k, a), progress)
    }
}

/// One cell of a quartic-model map.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct QuarticCell {
    /// The parameters are valid (for gait sweeps: the §V-A design exists).
    pub valid: bool,
    /// A fixed point of the apex map was found (Newton).
    pub fixed_point: bool,
    /// Apex speed ẋ* and height h* of the fixed point (m/s, m).
    pub apex: Option<[f64; 2]>,
    /// Largest Floquet multiplier modulus |λ|max of the apex map.
    pub max_multiplier: Option<f64>,
    /// Strides survived from the disturbed start, at most the requested number.
    pub strides: usize,
    /// Distance ‖(ẋ, h) − (ẋ*, h*)‖ after the last stride (when both exist).
    pub final_error: Option<f64>,
}

impl QuarticCell {
    fn invalid() -> Self {
        Self {
            valid: false,
            fixed_point: false,
            apex: None,
            max_multiplier: None,
            strides: 0,
            final_error: None,
        }
    }

    /// A fixed point with |λ|max < 1 that survived every stride.
    pub fn stable(&self, max_strides: usize) -> bool {
        self.max_multiplier.is_some_and(|m| m < 1.0) && self.strides >= max_strides
    }
}

/// How a quartic cell is disturbed and run.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct Disturbance {
    /// Relative change of the apex speed at the start (e.g. 0.05 = +5 %).
    pub speed: f64,
    /// Change of the apex height at the start (m).
    pub height: f64,
    /// Strides to run.
    pub strides: usize,
}

/// One quartic cell: fixed point, multipliers, and strides survived from the disturbed
/// fixed point — or, without one, from the `fallback` apex (ẋ, h) with the same disturbance.
pub fn quartic_cell(
    params: Result<RunningParams, ModelError>,
    fallback: Option<[f64; 2]>,
    d: &Disturbance,
) -> QuarticCell {
    let Ok(p) = params else {
        return QuarticCell::invalid();
    };
    let lc = fixed_point(p, None).ok();
    let apex = lc.as_ref().map(|l| [l.fixed_point[1], l.apex_height]);
    let max_multiplier = apex.and_then(|[v, h]| {
        apex_stability(&p, v, h, SHOOTING_TOLERANCE)
            .ok()
            .map(|s| s.multipliers[0].modulus().max(s.multipliers[1].modulus()))
    });
    let (strides, final_error) = match apex.or(fallback) {
        Some([v, h]) => {
            let map = ApexMap::new(p);
            let (mut v1, mut h1) = (v * (1.0 + d.speed), h + d.height);
            let mut n = 0;
            while n < d.strides {
                match map.next_apex(v1, h1) {
                    Ok(a) if a.speed() > 0.0 && a.height().is_finite() => {
                        (v1, h1) = (a.speed(), a.height());
                        n += 1;
                    }
                    _ => break,
                }
            }
            let err = apex.map(|[v, h]| ((v1 - v).powi(2) + (h1 - h).powi(2)).sqrt());
            (n, err)
        }
        None => (0, None),
    };
    QuarticCell {
        valid: true,
        fixed_point: apex.is_some(),
        apex,
        max_multiplier,
        strides,
        final_error,
    }
}
