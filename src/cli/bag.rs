//! `simulate --bag DIR`: an offline rosbag2 (MCAP) of what the node would publish.

use crate::bag::BagOptions;
use crate::bag::gait::{GaitBagSpec, record};
use crate::model::running::RunningParams;
use clap::Args;
use std::io::Write;
use std::path::Path;

/// Options of the bag (the node parameters that shape its messages).
#[derive(Args, Debug, Clone, Default)]
pub struct BagArgs {
    /// `header.frame_id` of the bag's messages (the node's `world_frame`).
    #[arg(long = "world-frame", default_value = "odom", requires = "bag")]
    pub world_frame: String,
    /// Also record `/tf` world_frame → com (the node's `publish_tf`).
    #[arg(long = "tf", requires = "bag")]
    pub publish_tf: bool,
}

/// Records `strides` strides at the tick interval `dt` into the new directory `dir`; the
/// summary goes to `out` (to standard error if the CSV is on standard output).
pub fn write_bag(
    params: RunningParams,
    strides: usize,
    dt: f64,
    dir: &Path,
    a: &BagArgs,
    csv_on_stdout: bool,
    out: &mut dyn Write,
) -> Result<(), Box<dyn std::error::Error>> {
    if a.world_frame.is_empty() || a.world_frame.contains(char::is_whitespace) {
        return Err(format!(
            "--world-frame {:?} is invalid: give a non-empty frame id without spaces",
            a.world_frame
        )
        .into());
    }
    let mut spec = GaitBagSpec::new(params, strides);
    spec.rate_hz = 1.0 / dt;
    spec.world_frame = a.world_frame.clone();
    spec.publish_tf = a.publish_tf;
    let s = record(&spec, dir, BagOptions::default())?;
    let total: u64 = s.counts.iter().map(|(_, n)| n).sum();
    let mut stderr = std::io::stderr();
    // The CSV owns standard output when it goes there.
    let out: &mut dyn Write = if csv_on_stdout { &mut stderr } else { out };
    writeln!(
        out,
        "wrote {} ({} ticks at {} Hz, {} messages):",
        s.path.display(),
        s.ticks,
        spec.rate_hz,
        total
    )?;
    for (topic, n) in &s.counts {
        writeln!(out, "  {topic:<14} {n:>8}")?;
    }
    Ok(())
}
