//! The limit cycle and its stability as JSON and text, shared by `limit-cycle` and
//! `speed-regulate`.

use crate::analysis::LimitCycle;
use crate::analysis::floquet::{ApexStability, Multiplier};
use serde_json::{Value, json};
use std::io::Write;

/// The touchdown or apex state (x, ẋ, y, ẏ) as a JSON object.
pub(crate) fn state_json(x: &[f64]) -> Value {
    json!({ "x": x[0], "xdot": x[1], "y": x[2], "ydot": x[3] })
}

/// The fixed point and the gait metrics of `lc`.
pub(crate) fn limit_cycle_json(lc: &LimitCycle) -> serde_json::Map<String, Value> {
    let m = &lc.metrics;
    let v = json!({
        "fixed_point": state_json(lc.fixed_point.as_slice()),
        "apex_height": lc.apex_height,
        "period": m.period,
        "contact_time": m.contact_time,
        "flight_time": m.flight_time,
        "duty_factor": m.duty_factor,
        "peak_force": m.peak_force,
        "touchdown_angle_deg": m.touchdown_angle_deg,
        "touchdown_vy": m.touchdown_vy,
        "max_compression": m.max_compression,
        "newton_residual": lc.residual,
    });
    match v {
        Value::Object(o) => o,
        _ => serde_json::Map::new(),
    }
}

fn multiplier_json(m: &Multiplier) -> Value {
    if m.im == 0.0 {
        json!(m.re)
    } else {
        json!({ "re": m.re, "im": m.im })
    }
}

/// Adds the Floquet multipliers and the return-map Jacobian of `st` to `obj`.
pub(crate) fn add_stability(obj: &mut serde_json::Map<String, Value>, st: &ApexStability) {
    let j = &st.jacobian;
    obj.insert(
        "floquet_multipliers".into(),
        Value::Array(st.multipliers.iter().map(multiplier_json).collect()),
    );
    obj.insert(
        "return_map_jacobian".into(),
        json!([[j[(0, 0)], j[(0, 1)]], [j[(1, 0)], j[(1, 1)]]]),
    );
}

/// The Floquet multipliers and the return-map Jacobian of `st`, one line each.
pub(crate) fn write_stability(out: &mut dyn Write, st: &ApexStability) -> std::io::Result<()> {
    let [a, b] = st.multipliers;
    let f = |m: Multiplier| {
        if m.im == 0.0 {
            format!("{:.5}", m.re)
        } else {
            format!("{:.5} {:+.5}i", m.re, m.im)
        }
    };
    writeln!(
        out,
        "  Floquet multipliers of the apex map (ẋ, h): {}, {}  (|λ|max = {:.5})",
        f(a),
        f(b),
        a.modulus()
    )?;
    let j = &st.jacobian;
    writeln!(
        out,
        "  return-map Jacobian: [[{:.5}, {:.5}], [{:.5}, {:.5}]]",
        j[(0, 0)],
        j[(0, 1)],
        j[(1, 0)],
        j[(1, 1)]
    )
}
