//! `docs/validation.md` is generated here: every reproduced number of the papers is computed
//! with the library (the same calls as `tests/paper_*.rs`, `tests/floquet_running.rs` and
//! `tests/speed_regulation.rs`), checked against its bound, and rendered as Markdown. The test
//! fails if the file differs from the rendering, so the page cannot drift from the code;
//! `QG_BLESS=1 cargo test --release --test docs_validation` rewrites it.
//!
//! The paper values below are copied from the papers (never produced by this code); the bounds
//! are the paper tests' tolerances.

mod common;

use common::{rel, table1};
use quartic_gait::analysis::floquet::{Multiplier, apex_stability};
use quartic_gait::analysis::hopper::periodic_orbit;
use quartic_gait::analysis::regulation::{SpeedController, amplitude_for_speed};
use quartic_gait::analysis::slip::{
    ApexReturnMap, NumericalSlipMap, StepOutcome, compare_stance, count_steps,
    fixed_point as slip_fixed_point, is_stable, stability_edge,
};
use quartic_gait::analysis::slip_approx::a0_fixed_point;
use quartic_gait::analysis::{ApexMap, SHOOTING_TOLERANCE, fixed_point, iterate_from_touchdown};
use quartic_gait::integrate::Tolerance;
use quartic_gait::math::{Vec2, Vector};
use quartic_gait::model::parameterization::GaitSpec;
use quartic_gait::model::running::RunningParams;
use quartic_gait::model::slip::SlipParams;
use quartic_gait::model::two_mass_hopper::TwoMassHopper;

const PATH: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/docs/validation.md");

/// A Markdown table.
struct Table {
    head: Vec<String>,
    rows: Vec<Vec<String>>,
}

impl Table {
    fn new(head: &[&str]) -> Self {
        Self {
            head: head.iter().map(|s| s.to_string()).collect(),
            rows: Vec::new(),
        }
    }

    fn row(&mut self, cells: Vec<String>) {
        assert_eq!(cells.len(), self.head.len());
        self.rows.push(cells);
    }

    fn render(&self, out: &mut String) {
        let line = |cells: &[String]| format!("| {} |\n", cells.join(" | "));
        out.push_str(&line(&self.head));
        out.push_str(&format!("|{}\n", "---|".repeat(self.head.len())));
        for r in &self.rows {
            out.push_str(&line(r));
        }
        out.push('\n');
    }
}

/// `v` with `d` decimals.
fn f(v: f64, d: usize) -> String {
    format!("{v:.d$}")
}

/// `v` with `d` decimals, or `0` when it is exactly zero.
fn g(v: f64, d: usize) -> String {
    if v == 0.0 { "0".into() } else { f(v, d) }
}

/// A value near zero, to one significant digit (`0` when exactly zero).
fn tiny(v: f64) -> String {
    if v == 0.0 {
        "0".into()
    } else {
        format!("{v:.0e}")
    }
}

/// A relative error as a percentage.
fn pct(r: f64) -> String {
    format!("{:.2} %", 100.0 * r)
}

/// Asserts |got − paper| ≤ tol·|paper| and returns the table row
/// (quantity, paper, reproduced, relative error, bound).
#[track_caller]
fn rel_row(what: &str, paper: &str, got: f64, decimals: usize, tol: f64) -> Vec<String> {
    let p: f64 = paper.parse().unwrap();
    let r = rel(got, p);
    assert!(
        r <= tol,
        "{what}: got {got}, paper {paper}, relative error {r:e} > {tol:e}"
    );
    vec![
        what.into(),
        paper.into(),
        f(got, decimals),
        pct(r),
        format!("{} %", 100.0 * tol),
    ]
}

/// Asserts |got − paper| ≤ tol and returns the row (quantity, paper, reproduced, |Δ|, bound).
#[track_caller]
fn abs_row(what: &str, paper: &str, got: f64, decimals: usize, tol: f64) -> Vec<String> {
    let p: f64 = paper.parse().unwrap();
    let d = (got - p).abs();
    assert!(
        d <= tol * (1.0 + 1e-9),
        "{what}: got {got}, paper {paper}, |Δ| = {d} > {tol}"
    );
    vec![
        what.into(),
        paper.into(),
        f(got, decimals),
        f(d, decimals),
        format!("{tol}"),
    ]
}

/// Half a unit of the last printed digit of `printed`.
fn half_ulp(printed: &str) -> f64 {
    let decimals = printed.split('.').nth(1).map_or(0, str::len);
    0.5 * 10f64.powi(-(decimals as i32))
}

fn multiplier(m: &Multiplier) -> String {
    if m.im == 0.0 {
        f(m.re, 4)
    } else {
        format!("{} ± {}i", f(m.re, 4), f(m.im.abs(), 4))
    }
}

fn table_i(out: &mut String) {
    out.push_str(
        "## Table I: convergence of the running model (quartic paper, §V)\n\n\
         m = 50 kg, ℓ0 = 1 m, μ = 0.5, δ = 0.1 m, ω = 6π s⁻¹ (α = g/ω² = 0.0276 m: the printed \
         α = 0.03 m does not reproduce the printed results), iterated from the touchdown state \
         X(0) = (0, 2.5, 0, −4.46) until ‖X_k − X_{k−1}‖ < 1e-4. Bounds: x*, ẋ*, y*, T* within \
         0.5 % (the paper used ode45 with a 1 ms step cap), k within 25 %. The last column is the \
         exact limit the iteration tends to (Newton shooting, ‖F‖ < 1e-10), which the paper's \
         stopping rule approaches within 1 %. `tests/paper_quartic_table1.rs`; \
         `quartic_gait limit-cycle --params-file params/table1.yaml -p energy_regulation:=5 \
         --iterate-from 0,2.5,0,-4.46`. Fig. 6 shows the ε = 5 row (x* = 0.956 m, \
         ẋ* = 2.657 m/s, y* = 0.184 m, T* = 561 ms).\n\n",
    );
    // ε, x*, ẋ*, y*, T* (ms), k: Table I.
    const ROWS: [(&str, &str, &str, &str, &str, usize); 6] = [
        ("1", "0.960", "2.662", "0.185", "563", 403),
        ("5", "0.956", "2.657", "0.184", "561", 114),
        ("10", "0.955", "2.655", "0.183", "561", 54),
        ("15", "0.956", "2.657", "0.183", "561", 68),
        ("20", "0.957", "2.660", "0.183", "561", 67),
        ("25", "0.958", "2.663", "0.183", "561", 66),
    ];
    let mut t = Table::new(&[
        "ε (m⁻²)",
        "x* (m) paper / here",
        "ẋ* (m/s) paper / here",
        "y* (m) paper / here",
        "T* (ms) paper / here",
        "largest error",
        "k paper / here",
        "limit (x*, ẋ*, y*, T* ms)",
    ]);
    for (eps, x, xd, y, tm, k) in ROWS {
        let p = table1(eps.parse().unwrap());
        let c = iterate_from_touchdown(p, Vec2::new(2.5, -4.46), 1e-4, 2000, Tolerance::DEFAULT)
            .unwrap();
        let got = [c.state[0], c.state[1], c.state[2], c.period * 1e3];
        let paper = [x, xd, y, tm];
        let worst = got
            .iter()
            .zip(paper)
            .map(|(g, p)| rel(*g, p.parse().unwrap()))
            .fold(0.0, f64::max);
        assert!(worst <= 5e-3, "ε = {eps}: {got:?} vs {paper:?}");
        assert_eq!(c.state[3], 0.0);
        let k_err = rel(c.strides as f64, k as f64);
        assert!(k_err <= 0.25, "ε = {eps}: k = {} vs {k}", c.strides);
        let lc = fixed_point(p, None).unwrap();
        assert!(lc.residual < 1e-10);
        t.row(vec![
            eps.into(),
            format!("{x} / {}", f(got[0], 4)),
            format!("{xd} / {}", f(got[1], 4)),
            format!("{y} / {}", f(got[2], 4)),
            format!("{tm} / {}", f(got[3], 1)),
            pct(worst),
            format!("{k} / {}", c.strides),
            format!(
                "{}, {}, {}, {}",
                f(lc.fixed_point[0], 4),
                f(lc.fixed_point[1], 4),
                f(lc.fixed_point[2], 4),
                f(lc.metrics.period * 1e3, 2)
            ),
        ]);
    }
    t.render(out);
}

fn marathon_spec() -> GaitSpec {
    GaitSpec {
        speed: 5.55,
        mass: 55.17,
        leg_length: 1.0,
        contact_time: 0.170,
        duty_factor: 0.25,
        gravity: 9.81,
    }
}

fn table_ii(out: &mut String) {
    out.push_str(
        "## Table II: the marathon parameterization (quartic paper, §V-A, eqs. 16–23)\n\n\
         Inputs: v_d = 5.55 m/s, m = 55.17 kg, ℓ0 = 1 m, t_c = 170 ms, DF = 0.25, g = 9.81 m/s². \
         Bound: 0.1 % on every derived quantity. `tests/paper_quartic_table2.rs`; \
         `quartic_gait design --speed 5.55 --mass 55.17 --leg-length 1 --contact-time 0.170 \
         --duty-factor 0.25`.\n\n",
    );
    let d = marathon_spec().design().unwrap();
    let tol = 1e-3;
    let mut t = Table::new(&["quantity", "paper", "here", "error", "bound"]);
    t.row(rel_row("f_max (N), eq. (17)", "1700", d.f_max, 1, tol));
    t.row(rel_row(
        "α_o (deg), eq. (21)",
        "61.9",
        d.touchdown_angle_deg,
        3,
        tol,
    ));
    t.row(rel_row(
        "v_y(t_TD) (m/s), eq. (20)",
        "-0.834",
        d.touchdown_vy,
        4,
        tol,
    ));
    t.row(rel_row("μ, eq. (22)", "0.493", d.vbla_mu, 4, tol));
    t.row(rel_row(
        "Δℓ (m), eq. (19)",
        "0.173",
        d.max_compression,
        4,
        tol,
    ));
    t.row(rel_row("k_p (N/m), eq. (18)", "9824", d.stiffness, 1, tol));
    t.row(rel_row("ω (rad/s), eq. (18)", "13.34", d.omega, 4, tol));
    t.row(rel_row("α (m), eq. (11)", "0.0551", d.alpha, 5, tol));
    t.row(rel_row("δ (m), eq. (23)", "0.1219", d.amplitude, 5, tol));
    t.render(out);
}

fn table_iii(out: &mut String) {
    out.push_str(
        "## Table III and Fig. 8: the marathon limit cycle (quartic paper, §V-B)\n\n\
         The limit cycle at ε = 5 m⁻² with the printed (rounded) parameters of Table II \
         (`params/marathon.yaml`, the node's default), found by Newton shooting on the apex map; \
         f_max is the largest leg-force magnitude. Bound: 0.5 %. `tests/paper_quartic_table3.rs`; \
         `quartic_gait limit-cycle`.\n\n",
    );
    let lc = fixed_point(RunningParams::marathon(), None).unwrap();
    let (x, m) = (lc.fixed_point, lc.metrics);
    assert_eq!(x[3], 0.0);
    let tol = 5e-3;
    let mut t = Table::new(&["quantity (δ = 0.1219 m)", "paper", "here", "error", "bound"]);
    t.row(rel_row("x* (m), Fig. 8", "1.396", x[0], 4, tol));
    t.row(rel_row("ẋ* = v_x (m/s), Fig. 8", "5.461", x[1], 4, tol));
    t.row(rel_row("y* (m), Fig. 8", "0.0355", x[2], 5, tol));
    t.row(rel_row("T* (ms), Fig. 8", "346", m.period * 1e3, 2, tol));
    t.row(rel_row(
        "t_f (ms), Fig. 8",
        "170",
        m.flight_time * 1e3,
        2,
        tol,
    ));
    t.row(rel_row("t_c (ms)", "176", m.contact_time * 1e3, 2, tol));
    t.row(rel_row("DF", "0.254", m.duty_factor, 4, tol));
    t.row(rel_row("f_max (N)", "1725.5", m.peak_force, 1, tol));
    t.row(rel_row("α_o (deg)", "62.24", m.touchdown_angle_deg, 3, tol));
    t.row(rel_row("v_y (m/s)", "-0.835", m.touchdown_vy, 4, tol));
    t.row(rel_row(
        "Δℓ (cm)",
        "17.28",
        m.max_compression * 100.0,
        3,
        tol,
    ));
    t.render(out);

    out.push_str(
        "The last column of Table III, δ = 0.1247 m (the speed-regulated gait), at the printed \
         δ:\n\n",
    );
    let p = RunningParams::marathon().with_amplitude(0.1247).unwrap();
    let lc = fixed_point(p, None).unwrap();
    let (x, m) = (lc.fixed_point, lc.metrics);
    let mut t = Table::new(&["quantity (δ = 0.1247 m)", "paper", "here", "error", "bound"]);
    t.row(rel_row("v_x (m/s)", "5.55", x[1], 4, tol));
    t.row(rel_row("t_c (ms)", "175", m.contact_time * 1e3, 2, tol));
    t.row(rel_row("DF", "0.249", m.duty_factor, 4, tol));
    t.row(rel_row("f_max (N)", "1768.5", m.peak_force, 1, tol));
    t.row(rel_row("α_o (deg)", "61.9", m.touchdown_angle_deg, 3, tol));
    t.row(rel_row("v_y (m/s)", "-0.868", m.touchdown_vy, 4, tol));
    t.row(rel_row(
        "Δℓ (cm)",
        "17.68",
        m.max_compression * 100.0,
        3,
        tol,
    ));
    t.render(out);
}

fn floquet(out: &mut String) {
    out.push_str(
        "## Floquet multipliers of the running model\n\n\
         The papers print no multipliers for the running model; these are the library's, from \
         the variational equations along the stride and the saltation matrices of its events \
         (composed as in eq. (23) of Zelei & Insperger), checked against central finite \
         differences of the apex return map itself (step 1e-5, bound 1e-6 on every entry of the \
         2 × 2 Jacobian on (ẋ, apex height)). All are inside the unit circle: every gait is a \
         stable limit cycle. `tests/floquet_running.rs`; the `floquet_multipliers` key of \
         `quartic_gait limit-cycle --json`.\n\n",
    );
    let mut gaits: Vec<(String, RunningParams)> = vec![(
        "marathon (Table II, ε = 5)".into(),
        RunningParams::marathon(),
    )];
    for eps in [1.0, 5.0, 10.0, 15.0, 20.0, 25.0] {
        gaits.push((format!("Table I, ε = {eps}"), table1(eps)));
    }
    let mut t = Table::new(&[
        "gait",
        "λ₁",
        "λ₂",
        "largest modulus",
        "variational vs finite differences",
    ]);
    for (name, p) in gaits {
        let lc = fixed_point(p, None).unwrap();
        let (v, h) = (lc.fixed_point[1], lc.apex_height);
        let st = apex_stability(&p, v, h, SHOOTING_TOLERANCE).unwrap();
        let map = ApexMap {
            params: p,
            tol: SHOOTING_TOLERANCE,
        };
        let fd = map.jacobian_fd(&Vector::<2>::new(v, h), 1e-5).unwrap();
        let err = (st.jacobian - fd).abs().max();
        assert!(err < 1e-6, "{name}: max error {err:e}");
        let max = st.multipliers[0].modulus();
        assert!(max < 1.0, "{name}: |λ| = {max}");
        t.row(vec![
            name,
            multiplier(&st.multipliers[0]),
            multiplier(&st.multipliers[1]),
            f(max, 4),
            format!("{err:.0e} (< 1e-6)"),
        ]);
    }
    t.render(out);
}

fn speed_regulation(out: &mut String) {
    out.push_str(
        "## Speed regulation by δ (quartic paper, §V-B)\n\n\
         The amplitude δ whose limit cycle runs at exactly 5.55 m/s (Newton on δ with the \
         sensitivity ∂ẋ*/∂δ from the variational equations), against the paper's δ = 0.1247 m \
         (bound 0.5 %); `quartic_gait speed-regulate --target-speed 5.55`.\n\n",
    );
    let g = amplitude_for_speed(&RunningParams::marathon(), 5.55).unwrap();
    assert!((g.cycle.fixed_point[1] - 5.55).abs() < 1e-8);
    let mut t = Table::new(&["quantity", "paper", "here", "error", "bound"]);
    t.row(rel_row(
        "δ for 5.55 m/s (m)",
        "0.1247",
        g.params.amplitude,
        5,
        5e-3,
    ));
    t.render(out);

    out.push_str(
        "The stride-to-stride controller (the feed-forward δ(v_c) and the apex map linearized \
         about it, δ set at every apex; the node runs the same controller on `cmd_vel`), for the \
         command steps 5.55 → 4.5 → 6.5 → 5.55 m/s on the marathon geometry, against the open \
         loop (δ fixed at the feed-forward value of 4.5 m/s). How fast the speed follows depends \
         on ε, the quartic term's authority over the stride energy: at ε = 5 m⁻² the whole δ \
         range moves only tens of joules per stride while 5.55 → 6.5 m/s needs \
         ½·m·Δ(v²) ≈ 315 J, so the steps take tens of strides; at ε = 50 m⁻² the \
         specification (≤ 6 strides to 1 %, ≤ 15 to 1e-4 m/s, ≤ 2 % overshoot) holds. \
         `tests/speed_regulation.rs`.\n\n",
    );
    let mut t = Table::new(&[
        "ε (m⁻²)",
        "step (m/s)",
        "strides to 1 %",
        "strides to 1e-4 m/s",
        "overshoot",
        "open loop to 1e-4 m/s (5.55 → 4.5)",
    ]);
    for (eps, n) in [(50.0, 20), (5.0, 120)] {
        let (steps, k_open) = command_steps(eps, n);
        for (i, (label, (k1, k4, over))) in ["5.55 → 4.5", "4.5 → 6.5", "6.5 → 5.55"]
            .iter()
            .zip(&steps)
            .enumerate()
        {
            if eps == 50.0 {
                assert!(*k1 <= 6 && *k4 <= 15 && *over <= 0.02, "{label}");
            } else {
                assert!(*k4 < n && *over <= 0.02, "{label}");
            }
            t.row(vec![
                if i == 0 {
                    format!("{eps}")
                } else {
                    String::new()
                },
                label.to_string(),
                k1.to_string(),
                k4.to_string(),
                pct(*over),
                if i == 0 {
                    k_open.to_string()
                } else {
                    String::new()
                },
            ]);
        }
        assert!(k_open > 2 * steps[0].1);
    }
    t.render(out);
}

/// Strides after a command step until |v − v_c| ≤ max(rel·v_c, abs) holds for good.
fn settle(speeds: &[f64], target: f64, rel: f64, abs: f64) -> usize {
    let bad = |v: f64| (v - target).abs() > (rel * target).max(abs);
    speeds.iter().rposition(|&v| bad(v)).map_or(0, |i| i + 1)
}

/// The command steps of `tests/speed_regulation.rs`: per step (strides to 1 %, strides to
/// 1e-4 m/s, overshoot), and the open-loop strides to 1e-4 m/s for the 4.5 m/s step.
fn command_steps(eps: f64, n: usize) -> (Vec<(usize, usize, f64)>, usize) {
    let m = RunningParams {
        energy_regulation: eps,
        ..RunningParams::marathon()
    };
    let start = amplitude_for_speed(&m, 5.55).unwrap().cycle;
    let mut ctl = SpeedController::new(&m, 5.55).unwrap();
    let (mut v, mut h) = (start.fixed_point[1], start.apex_height);
    let mut out = Vec::new();
    let mut k_open = 0;
    for w in [5.55, 4.5, 6.5, 5.55].windows(2) {
        let (from, to) = (w[0], w[1]);
        let run = ctl
            .simulate(v, h, &vec![to; n], Tolerance::DEFAULT)
            .unwrap();
        let speeds: Vec<f64> = run.iter().map(|r| r.0).collect();
        let overshoot = speeds
            .iter()
            .map(|&s| {
                if to > from {
                    (s - to) / to
                } else {
                    (to - s) / to
                }
            })
            .fold(0.0, f64::max);
        out.push((
            settle(&speeds, to, 1e-2, 0.0),
            settle(&speeds, to, 0.0, 1e-4),
            overshoot,
        ));
        (v, h) = (run[n - 1].0, run[n - 1].1);
        if to == 4.5 {
            let g = amplitude_for_speed(&m, to).unwrap();
            let map = ApexMap {
                params: g.params,
                tol: Tolerance::DEFAULT,
            };
            let (mut zv, mut zh) = (start.fixed_point[1], start.apex_height);
            let mut open = Vec::new();
            for _ in 0..600 {
                let (a, _) = map.stride(zv, zh).unwrap();
                (zv, zh) = (a.speed(), a.height());
                open.push(zv);
            }
            k_open = settle(&open, to, 0.0, 1e-4);
        }
    }
    (out, k_open)
}

fn zelei(out: &mut String) {
    out.push_str(
        "## Two-mass hopper with inelastic impact (Zelei & Insperger, §4.1)\n\n\
         The periodic orbit of the paper's hopper (Newton on the liftoff state), the Jacobian M \
         of its return map (eq. 27; printed to 2–3 digits, apparently truncated: bound 1 %), its \
         multipliers μ (eq. 29) and the Floquet multipliers ν of the monodromy matrix \
         Φ(t_G2F) (eqs. 28, 30; bound: half a unit of the last printed digit; ν₁ = 1 and \
         ν₃ = ν₄ = 0 are structural, bound 1e-9). `tests/paper_zelei_hopper.rs`; \
         `quartic_gait hopper`.\n\n",
    );
    let o = periodic_orbit(&TwoMassHopper::PAPER, None).unwrap();
    assert!(o.residual < 1e-10);
    let m = o.return_map_jacobian;
    let mut t = Table::new(&["quantity", "paper", "here", "error", "bound"]);
    t.row(rel_row("M₁₁", "0.0175", m[(0, 0)], 5, 0.01));
    t.row(rel_row("M₁₂", "0.0024", m[(0, 1)], 6, 0.01));
    t.row(rel_row("M₂₁", "3.28", m[(1, 0)], 4, 0.01));
    t.row(rel_row("M₂₂", "0.453", m[(1, 1)], 5, 0.01));
    t.render(out);

    let mu = o.multipliers;
    let nu = o.monodromy_multipliers;
    assert!(mu[0].im == 0.0 && mu[1].modulus() < 1e-9);
    assert!((nu[0].re - 1.0).abs() < 1e-9 && nu[0].im.abs() < 1e-9);
    assert!(nu[1].im.abs() < 1e-9 && nu[2].modulus() < 1e-9 && nu[3].modulus() < 1e-9);
    let mut t = Table::new(&["multiplier", "paper", "here", "difference", "bound"]);
    t.row(abs_row(
        "μ₁ (eq. 29)",
        "0.4714",
        mu[0].re,
        6,
        half_ulp("0.4714"),
    ));
    t.row(vec![
        "μ₂".into(),
        "0".into(),
        tiny(mu[1].modulus()),
        tiny(mu[1].modulus()),
        "1e-9".into(),
    ]);
    t.row(vec![
        "ν₁ (eq. 30)".into(),
        "1".into(),
        f(nu[0].re, 6),
        tiny((nu[0].re - 1.0).hypot(nu[0].im)),
        "1e-9".into(),
    ]);
    t.row(abs_row("ν₂", "0.4714", nu[1].re, 6, half_ulp("0.4714")));
    for (i, n) in nu[2..].iter().enumerate() {
        t.row(vec![
            format!("ν{}", ['₃', '₄'][i]),
            "0".into(),
            tiny(n.modulus()),
            tiny(n.modulus()),
            "1e-9".into(),
        ]);
    }
    t.render(out);

    out.push_str("Φ(t_G2F) of eq. (28), paper / here:\n\n");
    const PAPER: [[&str; 4]; 4] = [
        ["-0.729", "-0.134", "-0.248", "-0.0634"],
        ["0", "0", "0", "0"],
        ["11.41", "4.19", "3.18", "0.803"],
        ["-11.45", "-2.27", "-3.84", "-0.980"],
    ];
    let phi = o.period.monodromy;
    let mut t = Table::new(&["row", "1", "2", "3", "4"]);
    for (i, row) in PAPER.iter().enumerate() {
        let mut cells = vec![format!("{}", i + 1)];
        for (j, printed) in row.iter().enumerate() {
            let got = phi[(i, j)];
            let paper: f64 = printed.parse().unwrap();
            let bound = half_ulp(printed);
            assert!(
                (got - paper).abs() <= bound * (1.0 + 1e-9),
                "Φ[{i}][{j}] = {got} vs {printed}"
            );
            let decimals = printed.split('.').nth(1).map_or(0, str::len) + 2;
            cells.push(format!("{printed} / {}", g(got, decimals)));
        }
        t.row(cells);
    }
    t.render(out);
}

fn geyer(out: &mut String) {
    out.push_str(
        "## Spring-mass running (Geyer, Seyfarth & Blickhan 2005, §4.3–4.4)\n\n\
         The baseline the quartic model extends. Fig. 5 set-up: m = 80 kg, ℓ0 = 1 m, start at \
         the apex y0 = ℓ0 with ẋ0 = 5 m/s; stable means more than 24 successful steps. The \
         range edges are marched on a grid (50 N/m, 0.05°) and bisected (to 2 N/m, 0.002°), \
         with the numerical return map and with the paper's approximate one (eqs. 18–26). \
         Bounds: ±0.15 kN/m, ±0.25° (the paper reads them off a figure). \
         `tests/paper_geyer_slip.rs`; `quartic_gait slip …`, `quartic_gait stability-map slip`.\n\n",
    );
    let tol = Tolerance::DEFAULT;
    let stable_k = |k: f64, approx: bool| is_stable(SlipParams::human(k, 60.0)?, 5.0, approx, tol);
    let stable_a =
        |a: f64, approx: bool| is_stable(SlipParams::human(11_000.0, a)?, 5.0, approx, tol);
    let mut t = Table::new(&["quantity", "paper", "here", "difference", "bound"]);
    for (approx, fig, k_paper, a_paper) in [
        (false, ("5d", "5e"), ("10.5", "12.5"), ("58.0", "60.7")),
        (true, ("5a", "5b"), ("10.6", "12.2"), ("58.6", "60.3")),
    ] {
        let how = if approx { "approximate" } else { "numerical" };
        let f_k = |k: f64| stable_k(k, approx);
        let lo = stability_edge(f_k, 11_500.0, 9_000.0, 50.0, 2.0).unwrap();
        let hi = stability_edge(f_k, 11_500.0, 14_000.0, 50.0, 2.0).unwrap();
        t.row(abs_row(
            &format!("{how} k_min (kN/m), α0 = 60°, Fig. {}", fig.0),
            k_paper.0,
            lo / 1e3,
            3,
            0.15,
        ));
        t.row(abs_row(
            &format!("{how} k_max (kN/m)"),
            k_paper.1,
            hi / 1e3,
            3,
            0.15,
        ));
        let f_a = |a: f64| stable_a(a, approx);
        let lo = stability_edge(f_a, 59.5, 56.0, 0.05, 0.002).unwrap();
        let hi = stability_edge(f_a, 59.5, 63.0, 0.05, 0.002).unwrap();
        t.row(abs_row(
            &format!("{how} α0_min (deg), k = 11 kN/m, Fig. {}", fig.1),
            a_paper.0,
            lo,
            3,
            0.25,
        ));
        t.row(abs_row(
            &format!("{how} α0_max (deg)"),
            a_paper.1,
            hi,
            3,
            0.25,
        ));
    }
    t.render(out);

    out.push_str(
        "The a = 0 example of Fig. 4 (α0 = 60°, Ẽs = 1.61; printed to three digits, bound half a \
         unit of the last) and the stance approximation of §4.4 against the numerical stance at \
         the steady state (k = 11 kN/m, α0 = 60°; the paper: \"better than 1 % in spring \
         compression and 0.6° for the angle swept during stance\", compression in units of \
         ℓ0):\n\n",
    );
    let fp = a0_fixed_point(60f64.to_radians(), 1.61).unwrap();
    let mut t = Table::new(&["quantity", "paper", "here", "difference", "bound"]);
    t.row(abs_row("k̃ (eq. 33)", "10.8", fp.k_tilde, 3, 0.05));
    t.row(abs_row(
        "y*/ℓ0 (eq. 30)",
        "0.872",
        fp.apex_height,
        5,
        0.0005,
    ));
    let p = SlipParams::human(11_000.0, 60.0).unwrap();
    let map = NumericalSlipMap::from_apex(p, 1.0, 5.0, tol).unwrap();
    let mut last = 1.0;
    count_steps(&map, 1.0, 60, &mut |y| last = y).unwrap();
    let y_star = slip_fixed_point(&map, last).unwrap();
    let StepOutcome::Apex(back) = map.step(y_star).unwrap() else {
        panic!("the fixed point fails")
    };
    assert!((back - y_star).abs() < 1e-10);
    let c = compare_stance(p, map.energy(), y_star, tol, 2000).unwrap();
    let (n, a) = (c.numerical, c.approximate);
    let dl = (a.max_compression - n.max_compression).abs() / p.leg_length;
    let dphi = (a.swept_angle - n.swept_angle).abs().to_degrees();
    assert!(dl < 0.01 && c.max_radial_error / p.leg_length < 0.01 && dphi < 0.6);
    t.row(vec![
        "largest compression, approximate − numerical (ℓ0)".into(),
        "< 0.01".into(),
        f(dl, 4),
        String::new(),
        "0.01".into(),
    ]);
    t.row(vec![
        "largest radial difference over the stance (ℓ0)".into(),
        "< 0.01".into(),
        f(c.max_radial_error / p.leg_length, 4),
        String::new(),
        "0.01".into(),
    ]);
    t.row(vec![
        "swept angle, approximate − numerical (deg)".into(),
        "< 0.6".into(),
        f(dphi, 3),
        String::new(),
        "0.6".into(),
    ]);
    t.render(out);
}

fn render() -> String {
    let mut out = String::new();
    out.push_str(
        "# Validation: the papers' numbers, reproduced\n\n\
         <!-- Generated by tests/docs_validation.rs: do not edit. \
         QG_BLESS=1 cargo test --release --test docs_validation rewrites it. -->\n\n\
         Every number here is computed by the library when the test suite runs \
         (`tests/docs_validation.rs`, the same calls as the paper tests named in each section) \
         and checked against its bound; the test fails if this page differs from what the code \
         computes, so it cannot drift. Paper values are copied from the papers: \
         Carvalho, Botto & Martins, *Quartic Oscillator Model with Applications in Locomotion* \
         (\"the quartic paper\"); Zelei & Insperger, *Simplest mechanical model of stable \
         hopping with inelastic ground-foot impact*; Geyer, Seyfarth & Blickhan, *Spring-mass \
         running: simple approximate solution and application to gait stability* (J. Theor. \
         Biol. 232, 2005). \"here\" is this library at its default integration \
         tolerance (rtol 1e-11, atol 1e-12; 1e-13/1e-14 inside Newton shooting).\n\n",
    );
    table_i(&mut out);
    table_ii(&mut out);
    table_iii(&mut out);
    floquet(&mut out);
    speed_regulation(&mut out);
    zelei(&mut out);
    geyer(&mut out);
    // One trailing newline.
    while out.ends_with("\n\n") {
        out.pop();
    }
    out
}

#[test]
fn validation_page_is_what_the_library_computes() {
    let page = render();
    if std::env::var_os("QG_BLESS").is_some() {
        std::fs::write(PATH, &page).expect("write docs/validation.md");
        return;
    }
    let on_disk = std::fs::read_to_string(PATH).unwrap_or_default();
    if on_disk != page {
        let first = on_disk
            .lines()
            .zip(page.lines())
            .position(|(a, b)| a != b)
            .unwrap_or(on_disk.lines().count().min(page.lines().count()));
        panic!(
            "docs/validation.md differs from what the library computes (first at line {}):\n\
             on disk: {:?}\ncomputed: {:?}\n\
             Rewrite it with QG_BLESS=1 cargo test --release --test docs_validation",
            first + 1,
            on_disk.lines().nth(first),
            page.lines().nth(first)
        );
    }
}
