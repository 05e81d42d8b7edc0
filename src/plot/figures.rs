//! The papers' figures from computed data: `quartic_gait plot KIND`.

use super::{Legend, Panel, Panels, PlotError, Series, Style, color};
use crate::analysis::slip::{ApexReturnMap, NumericalSlipMap, StepOutcome};
use crate::analysis::slip_approx::ApproxSlipMap;
use crate::analysis::{ApexMap, fixed_point};
use crate::integrate::{DenseIntegrator, DormandPrince54, Tolerance};
use crate::math::Vector;
use crate::model::VectorField;
use crate::model::closed_form::{
    corollary1_inner_radius, corollary1_outer_strip, linearized_amplitude,
};
use crate::model::hop::HopInPlace;
use crate::model::oscillator::QuarticOscillator;
use crate::model::running::RunningParams;
use crate::model::slip::SlipParams;
use crate::sim::hop::HopSim;
use crate::sim::{EventKind, Phase, RunningSim};
use plotters::style::RGBColor;
use std::f64::consts::PI;

/// The figures `quartic_gait plot` draws.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    /// Phase portraits of eq. (2) for ε = 3 and 0.5 with the Corollary 1 bounds (Fig. 2).
    Oscillator,
    /// Limit cycles of eq. (3) with the eq. (9) amplitude (Fig. 3).
    Accelerated,
    /// Hop in place, eq. (12), with its linearization (Fig. 4).
    Hop,
    /// Apex speed and height vs stride from several initial states (Fig. 6, Table I model).
    ApexConvergence,
    /// Force–time and force–compression loops for several ε at the marathon gait (Fig. 8).
    Force,
    /// Geyer's approximate apex return map with its fixed points (Geyer et al. Fig. 4).
    SlipReturnMap,
}

impl Kind {
    /// Every kind, in the papers' order.
    pub const ALL: [Kind; 6] = [
        Kind::Oscillator,
        Kind::Accelerated,
        Kind::Hop,
        Kind::ApexConvergence,
        Kind::Force,
        Kind::SlipReturnMap,
    ];

    /// The command-line name.
    pub fn name(self) -> &'static str {
        match self {
            Kind::Oscillator => "oscillator",
            Kind::Accelerated => "accelerated",
            Kind::Hop => "hop",
            Kind::ApexConvergence => "apex-convergence",
            Kind::Force => "force",
            Kind::SlipReturnMap => "slip-return-map",
        }
    }

    /// What the figure shows (one line).
    pub fn description(self) -> &'static str {
        match self {
            Kind::Oscillator => {
                "phase portraits of eq. (2), ε = 3 and 0.5, Corollary 1 bounds (quartic Fig. 2)"
            }
            Kind::Accelerated => {
                "limit cycles of eq. (3), δ = 0.5, with the eq. (9) amplitude (quartic Fig. 3)"
            }
            Kind::Hop => {
                "hop in place, eq. (12), ω = 13.34 1/s, with its linearization (quartic Fig. 4)"
            }
            Kind::ApexConvergence => {
                "apex speed and height vs stride, Table I model (quartic Fig. 6)"
            }
            Kind::Force => {
                "leg force vs time and vs compression for several ε, marathon gait (quartic Fig. 8)"
            }
            Kind::SlipReturnMap => {
                "approximate SLIP apex return map and its fixed points (Geyer et al. Fig. 4)"
            }
        }
    }

    /// The comma-separated list of names (for error messages).
    pub fn names() -> String {
        Self::ALL.map(Kind::name).join(", ")
    }

    /// Computes the figure's data; `gait` replaces the default model of `apex-convergence`
    /// (Table I) and `force` (marathon, whose ε is swept).
    pub fn build(self, gait: Option<RunningParams>) -> Result<Panels, PlotError> {
        match self {
            Kind::Oscillator => oscillator(),
            Kind::Accelerated => accelerated(),
            Kind::Hop => hop(),
            Kind::ApexConvergence => apex_convergence(match gait {
                Some(p) => p,
                None => table1_params()?,
            }),
            Kind::Force => force(gait.unwrap_or_else(RunningParams::marathon)),
            Kind::SlipReturnMap => slip_return_map(),
        }
    }
}

impl std::str::FromStr for Kind {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        Self::ALL
            .into_iter()
            .find(|k| k.name() == s)
            .ok_or_else(|| format!("unknown plot kind `{s}`; the kinds are: {}", Self::names()))
    }
}

fn data_err(e: impl std::fmt::Display) -> PlotError {
    PlotError::Data(e.to_string())
}

/// Samples the solution of `sys` from `x0` every `dt` on [0, t_end].
fn trajectory<S: VectorField<2>>(
    sys: &S,
    x0: Vector<2>,
    t_end: f64,
    dt: f64,
) -> Result<Vec<(f64, Vector<2>)>, PlotError> {
    let mut ig = DormandPrince54::<2>::new(Tolerance {
        rtol: 1e-10,
        atol: 1e-12,
    });
    ig.init(sys, 0.0, x0);
    let mut out = vec![(0.0, x0)];
    let mut next = dt;
    while ig.t() < t_end {
        ig.step(sys, t_end).map_err(data_err)?;
        while next <= ig.t() {
            out.push((next, ig.interpolate(next)));
            next += dt;
        }
    }
    Ok(out)
}

fn circle(cx: f64, cy: f64, rx: f64, ry: f64) -> Vec<(f64, f64)> {
    (0..=200)
        .map(|i| {
            let t = 2.0 * PI * i as f64 / 200.0;
            (cx + rx * t.cos(), cy + ry * t.sin())
        })
        .collect()
}

const GREY: RGBColor = RGBColor(90, 90, 90);
const BLACK: RGBColor = RGBColor(0, 0, 0);

fn oscillator() -> Result<Panels, PlotError> {
    let delta = 1.0;
    let starts = [(0.3, 0.0), (0.0, 2.6), (1.9, 0.0)];
    let mut panels = Vec::new();
    for eps in [3.0, 0.5] {
        let osc = QuarticOscillator::new(eps, delta).map_err(data_err)?;
        let mut series = Vec::new();
        for (i, &(x, v)) in starts.iter().enumerate() {
            let tr = trajectory(&osc, Vector::<2>::new(x, v), 40.0 + 60.0 / eps, 0.01)?;
            series.push(Series::new(
                format!("from (x, dx/dτ) = ({x}, {v})"),
                tr.iter().map(|(_, s)| (s[0], s[1])).collect(),
                color(i),
                Style::Line(2),
            ));
        }
        let r = corollary1_inner_radius(delta);
        series.push(Series::new(
            "inner bound x² + (dx/dτ)² = δ²",
            circle(0.0, 0.0, r, r),
            BLACK,
            Style::Dashed,
        ));
        let s = corollary1_outer_strip(delta);
        series.push(Series::new(
            "outer bound |x| = √(7/3)·δ",
            vec![(s, -3.0), (s, 3.0)],
            GREY,
            Style::Dashed,
        ));
        series.push(Series::unlabelled(
            vec![(-s, -3.0), (-s, 3.0)],
            GREY,
            Style::Dashed,
        ));
        if eps < 1.0 {
            let a = linearized_amplitude(0.0, delta);
            series.push(Series::new(
                "linearization, A = √2·δ",
                circle(0.0, 0.0, a, a),
                color(4),
                Style::Dashed,
            ));
        }
        panels.push(Panel {
            caption: format!("ε = {eps}, δ = {delta}"),
            x_label: "x (dimensionless)".into(),
            y_label: "dx/dτ (dimensionless)".into(),
            series,
            x_range: Some((-2.2, 2.2)),
            y_range: Some((-3.0, 3.0)),
            legend: Legend::LowerLeft,
        });
    }
    Ok(Panels {
        title: "Quartic oscillator, eq. (2): ẍ + ε(x⁴/δ² − x²)ẋ + x = 0, δ = 1 (Fig. 2)".into(),
        panels,
    })
}

fn accelerated() -> Result<Panels, PlotError> {
    let delta = 0.5;
    let mut panels = Vec::new();
    for eps in [0.5, 3.0] {
        let mut series = Vec::new();
        for (i, alpha) in [0.0, 0.15, 0.3].into_iter().enumerate() {
            let osc = QuarticOscillator::accelerated(eps, delta, alpha).map_err(data_err)?;
            let tr = trajectory(&osc, Vector::<2>::new(alpha + 0.05, 0.0), 120.0, 0.01)?;
            // The limit cycle: the last 2·2π of the run.
            let cycle: Vec<(f64, f64)> = tr
                .iter()
                .filter(|(t, _)| *t > 120.0 - 4.0 * PI)
                .map(|(_, s)| (s[0], s[1]))
                .collect();
            series.push(Series::new(
                format!("α = {alpha}: limit cycle"),
                cycle,
                color(i),
                Style::Line(2),
            ));
            let a = linearized_amplitude(alpha, delta);
            series.push(Series::new(
                format!("α = {alpha}: eq. (9), A = {a:.3}"),
                circle(alpha, 0.0, a, a),
                color(i),
                Style::Dashed,
            ));
        }
        panels.push(Panel {
            caption: format!("ε = {eps}"),
            x_label: "x (dimensionless)".into(),
            y_label: "dx/dτ (dimensionless)".into(),
            series,
            x_range: Some((-1.1, 1.6)),
            y_range: Some((-1.2, 1.2)),
            legend: Legend::UpperRight,
        });
    }
    Ok(Panels {
        title: "Accelerated quartic oscillator, eq. (3): ẍ + ε(x⁴/δ² − x²)ẋ + x − α = 0, δ = 0.5 (Fig. 3)".into(),
        panels,
    })
}

fn hop() -> Result<Panels, PlotError> {
    let (omega, g, eps) = (13.34, 9.81, 50.0);
    let alpha = g / (omega * omega);
    let mut series = Vec::new();
    for (i, delta) in [0.06, 0.09, 0.1219].into_iter().enumerate() {
        let m = HopInPlace::new(omega, eps, delta, g).map_err(data_err)?;
        // From rest at the linearization's deepest point, past the transient.
        let a0 = linearized_amplitude(alpha, delta);
        let mut sim = HopSim::new(
            m,
            0.0,
            Vector::<2>::new(alpha + a0, 0.0),
            Tolerance::DEFAULT,
        );
        let mut pts = Vec::new();
        let t_end = 20.0;
        sim.run_until(t_end - 2.0, |_, _, _| {}).map_err(data_err)?;
        // In 2 ms pieces, so that the (single-step) flights are drawn as parabolas.
        for k in 1..=1000 {
            sim.run_until(t_end - 2.0 + 2e-3 * k as f64, |_, x, _| {
                pts.push((x[0] * 100.0, x[1]))
            })
            .map_err(data_err)?;
        }
        let flight = if crate::model::closed_form::has_flight(alpha, delta) {
            "flight"
        } else {
            "no flight"
        };
        series.push(Series::new(
            format!("δ = {delta} m: hop model ({flight})"),
            pts,
            color(i),
            Style::Line(2),
        ));
        let a = linearized_amplitude(alpha, delta);
        series.push(Series::new(
            format!("δ = {delta} m: linearization, A = {:.1} cm", a * 100.0),
            circle(alpha * 100.0, 0.0, a * 100.0, a * omega),
            color(i),
            Style::Dashed,
        ));
    }
    series.push(Series::new(
        "x = 0 (touchdown / liftoff)",
        vec![(0.0, -2.0), (0.0, 2.0)],
        GREY,
        Style::Dashed,
    ));
    Ok(Panels {
        title: format!(
            "Hop in place, eq. (12): ω = {omega} 1/s, α = g/ω² = {:.4} m, ε = {eps} 1/m² (Fig. 4)",
            alpha
        ),
        panels: vec![Panel {
            caption: "state space (x > 0: stance, x < 0: flight)".into(),
            x_label: "leg compression x [cm]".into(),
            y_label: "compression rate ẋ [m/s]".into(),
            series,
            x_range: None,
            y_range: None,
            legend: Legend::UpperLeft,
        }],
    })
}

/// Table I's model: m = 50 kg, ℓ0 = 1 m, μ = 0.5, δ = 0.1 m, ω = 6π 1/s, ε = 5 1/m².
pub fn table1_params() -> Result<RunningParams, PlotError> {
    let w = 6.0 * PI;
    RunningParams::new(50.0, 1.0, 50.0 * w * w, 5.0, 0.1, 0.5, 9.81).map_err(data_err)
}

fn apex_convergence(p: RunningParams) -> Result<Panels, PlotError> {
    let lc = fixed_point(p, None).map_err(data_err)?;
    let (vs, hs) = (lc.fixed_point[1], lc.apex_height);
    let map = ApexMap::new(p);
    let starts = [
        (vs - 0.8, hs + 0.10),
        (vs - 0.4, hs - 0.06),
        (vs + 0.5, hs + 0.05),
        (vs + 1.0, hs - 0.05),
        (vs + 0.2, hs + 0.20),
    ];
    let strides = 150;
    let (mut speed, mut height) = (Vec::new(), Vec::new());
    for (i, &(v0, h0)) in starts.iter().enumerate() {
        let (mut v, mut h) = (v0, h0);
        let mut sp = vec![(0.0, v)];
        let mut hp = vec![(0.0, h)];
        for k in 1..=strides {
            match map.next_apex(v, h) {
                Ok(a) => {
                    (v, h) = (a.speed(), a.height());
                    sp.push((k as f64, v));
                    hp.push((k as f64, h));
                }
                Err(_) => break,
            }
        }
        let label = format!("from ẋ = {v0:.2} m/s, h = {h0:.3} m");
        speed.push(Series::new(label.clone(), sp, color(i), Style::Line(2)));
        height.push(Series::new(label, hp, color(i), Style::Line(2)));
    }
    let fixed = |y: f64| vec![(0.0, y), (strides as f64, y)];
    speed.push(Series::new(
        format!("fixed point ẋ* = {vs:.3} m/s"),
        fixed(vs),
        BLACK,
        Style::Dashed,
    ));
    height.push(Series::new(
        format!("fixed point h* = {hs:.4} m"),
        fixed(hs),
        BLACK,
        Style::Dashed,
    ));
    Ok(Panels {
        title: format!(
            "Apex convergence of the running model (Fig. 6): m = {} kg, ℓ0 = {} m, μ = {}, δ = {} m, ω = {:.3} 1/s, ε = {} 1/m²",
            p.mass,
            p.leg_length,
            p.vbla_mu,
            p.amplitude,
            p.omega(),
            p.energy_regulation
        ),
        panels: vec![
            Panel {
                caption: "apex forward speed".into(),
                x_label: "stride k".into(),
                y_label: "apex speed ẋ_k [m/s]".into(),
                series: speed,
                legend: Legend::UpperRight,
                ..Panel::default()
            },
            Panel {
                caption: "apex height".into(),
                x_label: "stride k".into(),
                y_label: "apex height h_k [m]".into(),
                series: height,
                legend: Legend::UpperRight,
                ..Panel::default()
            },
        ],
    })
}

fn force(base: RunningParams) -> Result<Panels, PlotError> {
    let (mut ft, mut fx) = (Vec::new(), Vec::new());
    let mut f_top: f64 = 0.0;
    for (i, eps) in [1.0, 5.0, 15.0, 30.0].into_iter().enumerate() {
        let p = RunningParams {
            energy_regulation: eps,
            ..base
        }
        .validated()
        .map_err(data_err)?;
        let lc = fixed_point(p, None).map_err(data_err)?;
        let mut sim = RunningSim::at_apex(
            p,
            0.0,
            lc.fixed_point[1],
            lc.apex_height,
            Tolerance::DEFAULT,
        )
        .map_err(data_err)?;
        let dt = 2e-4;
        let mut events = Vec::with_capacity(8);
        let (mut t_td, mut done) = (None, false);
        let (mut a, mut b) = (Vec::new(), Vec::new());
        let mut k = 0u64;
        while !done && k < 100_000 {
            k += 1;
            events.clear();
            sim.advance_to(k as f64 * dt, &mut events)
                .map_err(data_err)?;
            for e in &events {
                match e.kind {
                    EventKind::Touchdown if t_td.is_none() => {
                        t_td = Some(e.t);
                        a.push((0.0, 0.0));
                        b.push((0.0, 0.0));
                    }
                    EventKind::Liftoff if t_td.is_some() => {
                        if let Some(t0) = t_td {
                            a.push(((e.t - t0) * 1e3, 0.0));
                        }
                        b.push((0.0, 0.0));
                        done = true;
                    }
                    EventKind::Fall => {
                        return Err(PlotError::Data(format!("ε = {eps}: the model fell")));
                    }
                    _ => {}
                }
            }
            let s = sim.sample();
            if let (Some(t0), Phase::Stance, false) = (t_td, s.phase, done) {
                let f = s.force.norm();
                a.push(((s.t - t0) * 1e3, f));
                b.push((s.compression * 100.0, f));
            }
        }
        let label = format!(
            "ε = {eps} 1/m² (T* = {:.0} ms, f_max = {:.0} N)",
            lc.metrics.period * 1e3,
            lc.metrics.peak_force
        );
        f_top = f_top.max(lc.metrics.peak_force);
        ft.push(Series::new(label.clone(), a, color(i), Style::Line(2)));
        fx.push(Series::new(label, b, color(i), Style::Line(2)));
    }
    Ok(Panels {
        title: format!(
            "Leg force on the limit cycle, marathon gait (Fig. 8): m = {} kg, ℓ0 = {} m, k = {} N/m, δ = {} m, μ = {}",
            base.mass, base.leg_length, base.stiffness, base.amplitude, base.vbla_mu
        ),
        panels: vec![
            Panel {
                caption: "force vs time in stance".into(),
                x_label: "time since touchdown [ms]".into(),
                y_label: "leg force ‖f‖ [N]".into(),
                series: ft,
                y_range: Some((-0.02 * f_top, 1.4 * f_top)),
                legend: Legend::UpperRight,
                ..Panel::default()
            },
            Panel {
                caption: "force vs compression (work loops)".into(),
                x_label: "leg compression Δℓ [cm]".into(),
                y_label: "leg force ‖f‖ [N]".into(),
                series: fx,
                y_range: Some((-0.02 * f_top, 1.4 * f_top)),
                legend: Legend::UpperLeft,
                ..Panel::default()
            },
        ],
    })
}

/// Geyer Fig. 4's parameters: α0 = 60°, Ẽs = 1.61, k̃ = 10.8, with m = 80 kg, ℓ0 = 1 m.
fn slip_return_map() -> Result<Panels, PlotError> {
    let (m, l0, g) = (80.0, 1.0, 9.81);
    let (e_tilde, k_tilde, angle) = (1.61, 10.8, 60.0);
    let k = SlipParams::stiffness_from_dimensionless(k_tilde, m, l0, g);
    let p = SlipParams::with_degrees(m, k, l0, angle, g).map_err(data_err)?;
    let e_s = e_tilde * m * g * l0;
    let approx = ApproxSlipMap::new(p, e_s).map_err(data_err)?;
    let num = NumericalSlipMap::new(p, e_s, Tolerance::DEFAULT).map_err(data_err)?;
    let (lo, hi) = (p.touchdown_height(), e_s / (m * g));
    let n = 600;
    let ys: Vec<f64> = (1..n)
        .map(|i| lo + (hi - lo) * i as f64 / n as f64)
        .collect();
    let curve = |map: &dyn Fn(f64) -> Option<f64>| -> Vec<(f64, f64)> {
        ys.iter()
            .filter_map(|&y| map(y).map(|z| (y / l0, z / l0)))
            .collect()
    };
    let step_a = |y: f64| match approx.next_apex(y) {
        StepOutcome::Apex(z) => Some(z),
        StepOutcome::Failed(_) => None,
    };
    let step_n = |y: f64| match num.step(y) {
        Ok(StepOutcome::Apex(z)) => Some(z),
        _ => None,
    };
    let ca = curve(&step_a);
    let cn = curve(&step_n);
    // Fixed points of the approximate map: sign changes of y_{i+1} − y_i, bisected.
    let (mut stable, mut unstable) = (Vec::new(), Vec::new());
    for w in ys.windows(2) {
        let (Some(a), Some(b)) = (step_a(w[0]), step_a(w[1])) else {
            continue;
        };
        if (a - w[0]) * (b - w[1]) > 0.0 {
            continue;
        }
        let (mut l, mut r) = (w[0], w[1]);
        for _ in 0..60 {
            let c = 0.5 * (l + r);
            match (step_a(l), step_a(c)) {
                (Some(fl), Some(fc)) if (fl - l) * (fc - c) <= 0.0 => r = c,
                _ => l = c,
            }
        }
        let y = 0.5 * (l + r);
        let h = 1e-6;
        let slope = match (step_a(y + h), step_a(y - h)) {
            (Some(u), Some(d)) => (u - d) / (2.0 * h),
            _ => f64::NAN,
        };
        if slope.abs() < 1.0 {
            stable.push((y / l0, y / l0));
        } else {
            unstable.push((y / l0, y / l0));
        }
    }
    // Steps from disturbed apexes inside the basin (between the landing height and the
    // unstable fixed point).
    let upper = unstable.first().map_or(0.95 * l0, |q| q.0 * l0);
    let mut webs = Vec::new();
    for (i, y0) in [lo + 0.3 * (upper - lo), lo + 0.9 * (upper - lo)]
        .into_iter()
        .enumerate()
    {
        let mut web = vec![(y0 / l0, y0 / l0)];
        let mut y = y0;
        for _ in 0..8 {
            let Some(z) = step_a(y) else { break };
            web.push((y / l0, z / l0));
            web.push((z / l0, z / l0));
            y = z;
        }
        webs.push(Series::new(
            format!("steps from y0 = {:.3} ℓ0", y0 / l0),
            web,
            color(2 + i),
            Style::Line(1),
        ));
    }
    let diag = Series::new(
        "y_{i+1} = y_i",
        vec![(lo / l0, lo / l0), (hi / l0, hi / l0)],
        GREY,
        Style::Dashed,
    );
    let mut full = vec![
        diag,
        Series::new("approximate map, eq. (26)", ca, color(0), Style::Line(2)),
        Series::new("numerical map (DOP853)", cn, color(1), Style::Line(1)),
    ];
    let mut zoom = full.clone();
    zoom.extend(webs);
    for s in [&mut full, &mut zoom] {
        if !stable.is_empty() {
            s.push(Series::new(
                "stable fixed point",
                stable.clone(),
                BLACK,
                Style::Open,
            ));
        }
        if !unstable.is_empty() {
            s.push(Series::new(
                "unstable fixed point",
                unstable.clone(),
                BLACK,
                Style::Filled,
            ));
        }
    }
    let z1 = (lo + 1.6 * (upper - lo)) / l0;
    Ok(Panels {
        title: format!(
            "SLIP apex return map (Geyer et al. 2005, Fig. 4): α0 = {angle}°, Ẽs = {e_tilde}, k̃ = {k_tilde} (k = {k:.0} N/m, m = {m} kg, ℓ0 = {l0} m)"
        ),
        panels: vec![
            Panel {
                caption: format!("landing height ℓ0·sin α0 = {lo:.3} m to E_s/(m·g) = {hi:.3} m"),
                x_label: "apex height y_i / ℓ0".into(),
                y_label: "next apex height y_{i+1} / ℓ0".into(),
                series: full,
                x_range: Some((lo / l0, hi / l0)),
                y_range: Some((lo / l0, hi / l0)),
                legend: Legend::UpperLeft,
            },
            Panel {
                caption: "magnified: the basin of the stable fixed point".into(),
                x_label: "apex height y_i / ℓ0".into(),
                y_label: "next apex height y_{i+1} / ℓ0".into(),
                series: zoom,
                x_range: Some((lo / l0, z1)),
                y_range: Some((lo / l0, z1)),
                legend: Legend::UpperLeft,
            },
        ],
    })
}
