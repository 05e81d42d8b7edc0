//! What the sweeps share: the output checks, the progress bar, the CSV sink and the text of
//! the summary tables.

use super::MapOutput;
use crate::analysis::stability_map::{Axis, Map, sweep};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::io::{IsTerminal, Write};
use std::path::Path;
use std::time::Instant;

/// Checks the figure name before the sweep runs.
pub(super) fn check_outputs(o: &MapOutput) -> Result<(), Box<dyn std::error::Error>> {
    if let Some(f) = &o.figure {
        crate::plot::Format::of(f)?;
    }
    Ok(())
}

/// Runs `f` over the grid with a progress bar on stderr (hidden when quiet or not a TTY).
pub(super) fn with_progress<C: Send>(
    x: Axis,
    y: Axis,
    quiet: bool,
    f: impl Fn(f64, f64) -> C + Sync,
) -> (Map<C>, f64) {
    let n = (x.count * y.count) as u64;
    let target = if quiet || !std::io::stderr().is_terminal() {
        ProgressDrawTarget::hidden()
    } else {
        ProgressDrawTarget::stderr()
    };
    let bar = ProgressBar::with_draw_target(Some(n), target);
    if let Ok(style) = ProgressStyle::with_template(
        "{elapsed_precise} [{bar:40}] {pos}/{len} cells, {per_sec}, ETA {eta}",
    ) {
        bar.set_style(style.progress_chars("=> "));
    }
    let t0 = Instant::now();
    let map = sweep(x, y, f, &|| bar.inc(1));
    let dt = t0.elapsed().as_secs_f64();
    bar.finish_and_clear();
    (map, dt)
}

/// A buffered writer to `path`, or to `out` for `-`.
pub(super) fn open_csv<'a>(
    path: &Path,
    out: &'a mut dyn Write,
) -> Result<Box<dyn Write + 'a>, String> {
    if path.as_os_str() == "-" {
        Ok(Box::new(std::io::BufWriter::new(out)))
    } else {
        let f = std::fs::File::create(path)
            .map_err(|e| format!("cannot create {}: {e}", path.display()))?;
        Ok(Box::new(std::io::BufWriter::new(f)))
    }
}

/// One grid axis for the summary: name, range, unit, count and spacing.
pub(super) fn axis_text(name: &str, unit: &str, a: &Axis) -> String {
    format!(
        "{name} {}–{} {unit} ({} values, spacing {:.4})",
        a.start,
        a.stop,
        a.count,
        a.step()
    )
}

/// The contiguous runs of `true` in one row, as value ranges.
pub(super) fn runs(axis: &Axis, flags: impl Iterator<Item = bool>) -> Vec<(f64, f64)> {
    let mut out = Vec::new();
    let mut start: Option<usize> = None;
    let mut last = 0;
    for (i, f) in flags.enumerate() {
        match (f, start) {
            (true, None) => start = Some(i),
            (false, Some(s)) => {
                out.push((axis.value(s), axis.value(i - 1)));
                start = None;
            }
            _ => {}
        }
        last = i;
    }
    if let Some(s) = start {
        out.push((axis.value(s), axis.value(last)));
    }
    out
}

/// The ranges of [`runs`] with `digits` decimals, or "—" for none.
pub(super) fn runs_text(r: &[(f64, f64)], digits: usize) -> String {
    if r.is_empty() {
        return "—".into();
    }
    r.iter()
        .map(|(a, b)| format!("{a:.digits$}–{b:.digits$}"))
        .collect::<Vec<_>>()
        .join(", ")
}

/// Up to `n` evenly spaced row indices.
pub(super) fn sample_rows(count: usize, n: usize) -> Vec<usize> {
    if count <= n {
        return (0..count).collect();
    }
    let mut v: Vec<usize> = (0..n).map(|i| i * (count - 1) / (n - 1)).collect();
    v.dedup();
    v
}
