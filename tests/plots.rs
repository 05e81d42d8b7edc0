//! `quartic_gait plot KIND`, the stability-map and the perturbation figures: every kind renders
//! to a valid PNG and SVG of the requested size with non-trivial content; unknown kinds and bad
//! names are errors.

use std::collections::HashSet;
use std::path::{Path, PathBuf};

mod common;
use common::cli::run;

const KINDS: [&str; 6] = [
    "oscillator",
    "accelerated",
    "hop",
    "apex-convergence",
    "force",
    "slip-return-map",
];

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("quartic_gait_plots_{}_{name}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Checks the signature, the IHDR size and that the image has many distinct colours.
pub fn check_png(path: &Path, w: u32, h: u32) {
    let bytes = std::fs::read(path).unwrap();
    assert_eq!(
        &bytes[..8],
        b"\x89PNG\r\n\x1a\n",
        "{}: not a PNG",
        path.display()
    );
    assert_eq!(&bytes[12..16], b"IHDR");
    let be = |i: usize| u32::from_be_bytes([bytes[i], bytes[i + 1], bytes[i + 2], bytes[i + 3]]);
    assert_eq!((be(16), be(20)), (w, h), "{}: IHDR size", path.display());
    let dec = png::Decoder::new(std::io::Cursor::new(&bytes));
    let mut reader = dec.read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size().unwrap()];
    let info = reader.next_frame(&mut buf).unwrap();
    let px = info.color_type.samples();
    let colours: HashSet<&[u8]> = buf[..info.buffer_size()].chunks(px).collect();
    let white = buf[..info.buffer_size()]
        .chunks(px)
        .filter(|c| c.iter().all(|&v| v == 255))
        .count();
    let total = (w * h) as usize;
    assert!(
        colours.len() > 50,
        "{}: only {} colours",
        path.display(),
        colours.len()
    );
    assert!(white < total * 99 / 100, "{}: almost blank", path.display());
}

/// Checks the SVG root, its size and the number of drawn elements.
pub fn check_svg(path: &Path, w: u32, h: u32) {
    let s = std::fs::read_to_string(path).unwrap();
    let root = s
        .find("<svg")
        .unwrap_or_else(|| panic!("{}: no <svg> root", path.display()));
    let head = &s[root..root + s[root..].find('>').unwrap()];
    assert!(head.contains(&format!("width=\"{w}\"")), "{head}");
    assert!(head.contains(&format!("height=\"{h}\"")), "{head}");
    assert!(s.trim_end().ends_with("</svg>"));
    let drawn: usize = [
        "<polyline",
        "<path",
        "<line",
        "<rect",
        "<circle",
        "<polygon",
    ]
    .iter()
    .map(|t| s.matches(t).count())
    .sum();
    let text = s.matches("<text").count();
    assert!(
        drawn > 40,
        "{}: only {drawn} drawn elements",
        path.display()
    );
    assert!(
        text > 10,
        "{}: only {text} text elements (labels, legend, title)",
        path.display()
    );
}

#[test]
fn every_kind_renders_to_png_and_svg() {
    let d = tmp("kinds");
    for kind in KINDS {
        for (ext, w, h) in [("png", 800, 500), ("svg", 900, 600)] {
            let f = d.join(format!("{kind}.{ext}"));
            let (ws, hs) = (w.to_string(), h.to_string());
            let (code, out, err) = run(&[
                "plot",
                kind,
                "--out",
                f.to_str().unwrap(),
                "--width",
                &ws,
                "--height",
                &hs,
            ]);
            assert_eq!(code, 0, "{kind}.{ext}: {err}");
            assert!(out.contains("wrote") && out.contains("title:"), "{out}");
            if ext == "png" {
                check_png(&f, w, h);
            } else {
                check_svg(&f, w, h);
            }
        }
    }
    std::fs::remove_dir_all(d).ok();
}

#[test]
fn json_report_names_the_file() {
    let d = tmp("json");
    let f = d.join("hop.svg");
    let (code, out, err) = run(&["plot", "hop", "--out", f.to_str().unwrap(), "--json"]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["kind"], "hop");
    assert_eq!(v["format"], "svg");
    assert_eq!(v["width"], 1600);
    check_svg(&f, 1600, 900);
    std::fs::remove_dir_all(d).ok();
}

#[test]
fn unknown_kind_lists_the_kinds() {
    let (code, _, err) = run(&["plot", "phase-portrait"]);
    assert_ne!(code, 0);
    for k in KINDS {
        assert!(err.contains(k), "{err}");
    }
}

#[test]
fn bad_output_names_and_sizes_are_errors() {
    let d = tmp("bad");
    let f = d.join("x.jpg");
    let (code, _, err) = run(&["plot", "hop", "--out", f.to_str().unwrap()]);
    assert_ne!(code, 0);
    assert!(err.contains(".png or .svg"), "{err}");
    assert!(!f.exists());
    let f = d.join("x.png");
    let (code, _, err) = run(&["plot", "hop", "--out", f.to_str().unwrap(), "--width", "10"]);
    assert_ne!(code, 0);
    assert!(err.contains("200–8000"), "{err}");
    let (code, _, err) = run(&["plot", "oscillator", "-p", "energy_regulation:=3"]);
    assert_ne!(code, 0);
    assert!(err.contains("force and apex-convergence"), "{err}");
    std::fs::remove_dir_all(d).ok();
}

#[test]
fn force_takes_a_parameter_file() {
    let d = tmp("params");
    let f = d.join("force.png");
    let (code, out, err) = run(&[
        "plot",
        "force",
        "--out",
        f.to_str().unwrap(),
        "-p",
        "amplitude:=0.125",
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("δ = 0.125 m"), "{out}");
    check_png(&f, 1600, 900);
    std::fs::remove_dir_all(d).ok();
}

#[test]
fn stability_map_heat_maps_render() {
    let d = tmp("maps");
    for (args, name) in [
        (
            vec![
                "stability-map",
                "slip",
                "--k",
                "8000:14000:30",
                "--angle",
                "55:65:30",
                "--approx",
            ],
            "slip",
        ),
        (
            vec![
                "stability-map",
                "eps-delta",
                "--eps",
                "1:20:4",
                "--delta",
                "0.11:0.13:3",
                "--strides",
                "5",
            ],
            "eps",
        ),
    ] {
        for (ext, w, h) in [("png", 1000, 500), ("svg", 1000, 500)] {
            let f = d.join(format!("{name}.{ext}"));
            let mut a = args.clone();
            a.extend([
                "--figure",
                f.to_str().unwrap(),
                "--width",
                "1000",
                "--height",
                "500",
                "-q",
            ]);
            let (code, _, err) = run(&a);
            assert_eq!(code, 0, "{a:?}: {err}");
            if ext == "png" {
                check_png(&f, w, h);
            } else {
                check_svg(&f, w, h);
            }
        }
    }
    std::fs::remove_dir_all(d).ok();
}

/// The SVG's text, with XML entities decoded (for looking up the title).
fn svg_text(path: &Path) -> String {
    std::fs::read_to_string(path)
        .unwrap()
        .replace("&lt;", "<")
        .replace("&gt;", ">")
        .replace("&quot;", "\"")
        .replace("&apos;", "'")
        .replace("&amp;", "&")
}

#[test]
fn perturb_figures_render() {
    let d = tmp("perturb");
    let sweep = [
        "--sweep-steps",
        "--sweep-max",
        "30",
        "--sweep-increment",
        "6",
        "--sweep-resolution",
        "1",
        "--max-strides",
        "40",
    ];
    let cases: [(&str, Vec<&str>, &[&str]); 4] = [
        (
            "step_down",
            vec!["--step-down", "1"],
            &[
                "Step down 1 cm at the marathon gait, ε = 5 m⁻², δ = 0.1219 m, open loop",
                "recovery band",
                "recovered from stride",
            ],
        ),
        (
            "step_down_controller",
            vec!["--step-down", "1", "--controller"],
            &["with the speed controller", "commanded speed"],
        ),
        (
            "step_up_fails",
            vec!["--step-up", "20"],
            &["Step up 20 cm at the marathon gait", "failed in stride 1"],
        ),
        (
            "sweep",
            sweep.to_vec(),
            &[
                "Ground steps at the marathon gait, ε = 5 m⁻², δ = 0.1219 m",
                "open loop: failed",
                "controller: largest step survived",
            ],
        ),
    ];
    for (name, args, texts) in &cases {
        for (ext, w, h) in [("png", 1200, 700), ("svg", 1000, 800)] {
            let f = d.join(format!("{name}.{ext}"));
            let (ws, hs) = (w.to_string(), h.to_string());
            let mut a = vec!["perturb"];
            a.extend(args.iter().copied());
            a.extend([
                "--figure",
                f.to_str().unwrap(),
                "--width",
                &ws,
                "--height",
                &hs,
            ]);
            let (code, out, err) = run(&a);
            assert_eq!(code, 0, "{a:?}: {err}");
            assert!(
                out.contains(&format!("wrote {}", f.display())) && out.contains("title:"),
                "{out}"
            );
            if ext == "png" {
                check_png(&f, w, h);
            } else {
                check_svg(&f, w, h);
                let s = svg_text(&f);
                for t in texts.iter() {
                    assert!(s.contains(t), "{name}.svg lacks `{t}`");
                }
            }
        }
    }
    // --json names the file and its title.
    let f = d.join("push.svg");
    let (code, out, err) = run(&[
        "perturb",
        "--push-x",
        "10",
        "--json",
        "--figure",
        f.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["outcome"], "recovered");
    assert_eq!(v["figure"]["format"], "svg");
    assert_eq!(v["figure"]["width"], 1600);
    let title = v["figure"]["title"].as_str().unwrap();
    assert!(title.starts_with("Push (10, 0) N·s at the apex"), "{title}");
    check_svg(&f, 1600, 900);
    assert!(svg_text(&f).contains(title));
    std::fs::remove_dir_all(d).ok();
}

#[test]
fn perturb_figure_bad_names_are_refused_before_the_run() {
    let d = tmp("perturb_bad");
    let bmp = d.join("x.bmp");
    let (code, _, err) = run(&[
        "perturb",
        "--step-down",
        "1",
        "--figure",
        bmp.to_str().unwrap(),
    ]);
    assert_ne!(code, 0);
    assert!(err.contains(".png or .svg"), "{err}");
    assert!(!bmp.exists());
    let missing = d.join("no_such_dir").join("x.png");
    let (code, _, err) = run(&[
        "perturb",
        "--sweep-steps",
        "--figure",
        missing.to_str().unwrap(),
    ]);
    assert_ne!(code, 0);
    assert!(
        err.contains("does not exist") && err.contains("no_such_dir"),
        "{err}"
    );
    let (code, _, err) = run(&[
        "perturb",
        "--step-down",
        "1",
        "--figure",
        d.join("x.png").to_str().unwrap(),
        "--height",
        "50",
    ]);
    assert_ne!(code, 0);
    assert!(err.contains("200–8000"), "{err}");
    std::fs::remove_dir_all(d).ok();
}
