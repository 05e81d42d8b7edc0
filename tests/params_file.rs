//! Parameter files, `-p` overrides and `--ros-args`, through the public API only.

use std::path::{Path, PathBuf};

use quartic_gait::params::{
    Origin, ParamFileError, Parameter, ParameterSet, ParameterValue, load_params_file,
    parse_params_file, parse_ros_args,
};

fn parse(text: &str, fqn: &str) -> Result<Vec<Parameter>, ParamFileError> {
    parse_params_file(text, Path::new("params/x.yaml"), fqn)
}

fn err(text: &str) -> String {
    match parse(text, "/quartic_gait_node") {
        Ok(p) => panic!("expected an error, got {p:?}"),
        Err(e) => e.to_string(),
    }
}

fn get<'a>(ps: &'a [Parameter], name: &str) -> &'a Parameter {
    ps.iter()
        .find(|p| p.name == name)
        .unwrap_or_else(|| panic!("no parameter {name} in {ps:?}"))
}

fn line_of(p: &Parameter) -> usize {
    match &p.origin {
        Origin::File { line, .. } => *line,
        o => panic!("not from a file: {o:?}"),
    }
}

const EXAMPLE: &str = "\
quartic_gait_node:
  ros__parameters:
    mass: 55.17
    stiffness: 9824
    gains:
      kp: 1.0        # nested maps flatten to \"gains.kp\"
    names: [a, b]
";

#[test]
fn the_example_file() {
    let ps = parse(EXAMPLE, "/quartic_gait_node").unwrap();
    let names: Vec<_> = ps.iter().map(|p| p.name.as_str()).collect();
    assert_eq!(names, ["mass", "stiffness", "gains.kp", "names"]);
    assert_eq!(get(&ps, "mass").value, ParameterValue::Double(55.17));
    assert_eq!(get(&ps, "stiffness").value, ParameterValue::Integer(9824));
    assert_eq!(get(&ps, "stiffness").value.as_f64(), Some(9824.0));
    assert_eq!(get(&ps, "gains.kp").value, ParameterValue::Double(1.0));
    assert_eq!(
        get(&ps, "names").value,
        ParameterValue::StringArray(vec!["a".into(), "b".into()])
    );
    assert_eq!(
        get(&ps, "gains.kp").origin,
        Origin::File {
            path: "params/x.yaml".into(),
            line: 6
        }
    );
    assert_eq!(line_of(get(&ps, "mass")), 3);
    // A plain name is rooted: it is not the node in /robot.
    assert!(
        parse(EXAMPLE, "/robot/quartic_gait_node")
            .unwrap()
            .is_empty()
    );
    // A missing leading slash on the node's name is tolerated.
    assert_eq!(parse(EXAMPLE, "quartic_gait_node").unwrap().len(), 4);
}

const LAYERED: &str = "\
/**:
  ros__parameters:
    use_sim_time: true
    mass: 50.0
/robot/quartic_gait_node:
  ros__parameters:
    mass: 60.0
    frame: odom
other_node:
  ros__parameters:
    mass: 1.0
/**/quartic_gait_node:
  ros__parameters:
    frame: base
/robot/*:
  ros__parameters:
    rate: 500
";

#[test]
fn two_matching_blocks_and_wildcards_later_wins() {
    let ps = parse(LAYERED, "/robot/quartic_gait_node").unwrap();
    let names: Vec<_> = ps.iter().map(|p| p.name.as_str()).collect();
    assert_eq!(names, ["use_sim_time", "mass", "frame", "rate"]);
    assert_eq!(get(&ps, "use_sim_time").value, ParameterValue::Bool(true));
    assert_eq!(get(&ps, "mass").value, ParameterValue::Double(60.0));
    assert_eq!(line_of(get(&ps, "mass")), 7);
    assert_eq!(get(&ps, "frame").value.as_str(), Some("base"));
    assert_eq!(line_of(get(&ps, "frame")), 14);
    assert_eq!(get(&ps, "rate").value, ParameterValue::Integer(500));

    let root = parse(LAYERED, "/quartic_gait_node").unwrap();
    let names: Vec<_> = root.iter().map(|p| p.name.as_str()).collect();
    assert_eq!(names, ["use_sim_time", "mass", "frame"]);
    assert_eq!(get(&root, "mass").value, ParameterValue::Double(50.0));

    let other = parse(LAYERED, "/other_node").unwrap();
    assert_eq!(get(&other, "mass").value, ParameterValue::Double(1.0));
    assert_eq!(other.len(), 2);

    // `/robot/*` is one level only.
    let deep = parse(LAYERED, "/robot/arm/quartic_gait_node").unwrap();
    let names: Vec<_> = deep.iter().map(|p| p.name.as_str()).collect();
    assert_eq!(names, ["use_sim_time", "mass", "frame"]);
}

#[test]
fn nested_namespace_form() {
    let text = "\
robot:
  quartic_gait_node:
    ros__parameters:
      mass: 70
  other:
    ros__parameters:
      mass: 1
";
    let ps = parse(text, "/robot/quartic_gait_node").unwrap();
    assert_eq!(ps.len(), 1);
    assert_eq!(ps[0].value, ParameterValue::Integer(70));
    assert_eq!(line_of(&ps[0]), 4);
}

#[test]
fn rcl_type_rules() {
    let text = "\
n:
  ros__parameters:
    i: 42
    hex: 0x10
    d: 1e3
    inf: .inf
    ninf: -.Inf
    quoted_int: \"42\"
    single: '1.5'
    tagged: !!str 7
    yes_bool: yes
    off_bool: Off
    text: hello world
    bools: [true, false]
    ints: [1, 2, 3]
    doubles:
      - 1.5
      - 2.0
    strings: ['1', two]
    empty_string: ''
    version: 1.2.3
";
    let ps = parse(text, "/n").unwrap();
    let v = |n: &str| get(&ps, n).value.clone();
    assert_eq!(v("i"), ParameterValue::Integer(42));
    assert_eq!(v("hex"), ParameterValue::Integer(16));
    assert_eq!(v("d"), ParameterValue::Double(1000.0));
    assert_eq!(v("inf"), ParameterValue::Double(f64::INFINITY));
    assert_eq!(v("ninf"), ParameterValue::Double(f64::NEG_INFINITY));
    assert_eq!(v("quoted_int"), ParameterValue::String("42".into()));
    assert_eq!(v("single"), ParameterValue::String("1.5".into()));
    assert_eq!(v("tagged"), ParameterValue::String("7".into()));
    assert_eq!(v("yes_bool"), ParameterValue::Bool(true));
    assert_eq!(v("off_bool"), ParameterValue::Bool(false));
    assert_eq!(v("text"), ParameterValue::String("hello world".into()));
    assert_eq!(v("bools"), ParameterValue::BoolArray(vec![true, false]));
    assert_eq!(v("ints"), ParameterValue::IntegerArray(vec![1, 2, 3]));
    assert_eq!(v("doubles"), ParameterValue::DoubleArray(vec![1.5, 2.0]));
    assert_eq!(
        v("strings"),
        ParameterValue::StringArray(vec!["1".into(), "two".into()])
    );
    assert_eq!(v("empty_string"), ParameterValue::String(String::new()));
    assert_eq!(v("version"), ParameterValue::String("1.2.3".into()));
    assert_eq!(line_of(get(&ps, "doubles")), 16);
}

#[test]
fn errors_name_file_line_and_column() {
    // Mixed-type array: points at the first element of another type.
    assert_eq!(
        err("quartic_gait_node:\n  ros__parameters:\n    names: [1, b]\n"),
        "params/x.yaml:3:16: mixed-type array for parameter 'names' (integer and string)"
    );
    // rcl also rejects integers mixed with doubles.
    assert_eq!(
        err("n:\n  ros__parameters:\n    xs:\n      - 1\n      - 2.5\n"),
        "params/x.yaml:5:9: mixed-type array for parameter 'xs' (integer and double)"
    );
    assert_eq!(
        err("n:\n  ros__parameters:\n    xs: []\n"),
        "params/x.yaml:3:5: empty array for parameter 'xs' (its type cannot be inferred)"
    );
    assert_eq!(
        err("n:\n  ros__parameters:\n    gains:\n      kp:\n"),
        "params/x.yaml:4:7: null value for parameter 'gains.kp'"
    );
    assert_eq!(
        err("n:\n  ros__parameters:\n    a: ~\n"),
        "params/x.yaml:3:8: null value for parameter 'a'"
    );
    assert_eq!(
        err("n:\n  ros__parameters:\n    a: [1, null]\n"),
        "params/x.yaml:3:12: null value for parameter 'a'"
    );
    assert_eq!(
        err("quartic_gait_node:\n  mass: 1\n"),
        "params/x.yaml:2:3: block 'quartic_gait_node' has no 'ros__parameters' \
         (found 'mass'; parameters go under 'ros__parameters')"
    );
    assert_eq!(
        err("a: 1\n"),
        "params/x.yaml:1:1: block 'a' has no 'ros__parameters'"
    );
    assert_eq!(
        err("ok:\n  ros__parameters: {}\nempty: {}\n"),
        "params/x.yaml:3:1: block 'empty' has no 'ros__parameters'"
    );
    assert_eq!(
        err("n:\n  ros__parameters: [1, 2]\n"),
        "params/x.yaml:2:3: 'ros__parameters' of 'n' must be a mapping, found a sequence"
    );
    assert_eq!(
        err("n:\n  ros__parameters:\n"),
        "params/x.yaml:2:3: 'ros__parameters' of 'n' must be a mapping, found a scalar"
    );
    assert_eq!(
        err("ros__parameters:\n  a: 1\n"),
        "params/x.yaml:1:1: 'ros__parameters' needs a node name above it"
    );
    assert_eq!(
        err("n:\n  ros__parameters:\n    a: 1\n  b: 2\n"),
        "params/x.yaml:4:3: key 'b' next to 'ros__parameters' of 'n' (put parameters under it)"
    );
    assert_eq!(
        err("bad-name:\n  ros__parameters:\n    a: 1\n"),
        "params/x.yaml:1:1: invalid node name 'bad-name': only letters, digits and '_' are allowed"
    );
    assert_eq!(
        err("n:\n  ros__parameters:\n    a: [[1]]\n"),
        "params/x.yaml:3:9: parameter 'a': array elements must be scalars, found a sequence"
    );
    assert_eq!(
        err("- n\n"),
        "params/x.yaml:1:1: expected a mapping of node names at the top level, found a sequence"
    );
    assert_eq!(
        err("n:\n  ros__parameters:\n    a: &x 1\n    b: *x\n"),
        "params/x.yaml:4:8: malformed YAML: YAML aliases are not supported (rcl rejects them too)"
    );
}

#[test]
fn duplicates_are_errors() {
    // libyaml/rcl silently keep the last; a duplicate is almost always a mistake.
    assert_eq!(
        err("n:\n  ros__parameters:\n    mass: 1\n    mass: 2\n"),
        "params/x.yaml:4:5: duplicate key 'mass' (first at line 3)"
    );
    assert_eq!(
        err("n:\n  ros__parameters:\n    a: 1\nn:\n  ros__parameters:\n    a: 2\n"),
        "params/x.yaml:4:1: duplicate key 'n' (first at line 1)"
    );
    // The same flattened name spelled two ways in one block.
    assert_eq!(
        err("n:\n  ros__parameters:\n    gains.kp: 1\n    gains:\n      kp: 2\n"),
        "params/x.yaml:5:7: duplicate key 'gains.kp' (first at line 3)"
    );
    // Different blocks matching one node are not duplicates: the later one wins.
    let ps = parse(
        "n:\n  ros__parameters:\n    a: 1\n/n:\n  ros__parameters:\n    a: 2\n",
        "/n",
    )
    .unwrap();
    assert_eq!(ps.len(), 1);
    assert_eq!(ps[0].value, ParameterValue::Integer(2));
    assert_eq!(line_of(&ps[0]), 6);
}

#[test]
fn malformed_yaml_reports_a_position() {
    let e = parse("n:\n  ros__parameters:\n    a: [1, 2\n", "/n").unwrap_err();
    let loc = e.location().expect("a location");
    assert_eq!(loc.path, PathBuf::from("params/x.yaml"));
    assert!(loc.line >= 3, "{e}");
    assert!(e.to_string().starts_with("params/x.yaml:"), "{e}");
    assert!(e.to_string().contains("malformed YAML"), "{e}");

    let e = parse("n:\n\tros__parameters:\n", "/n").unwrap_err();
    assert!(
        matches!(e, ParamFileError::Syntax { ref at, .. } if at.line == 2),
        "{e}"
    );
}

#[test]
fn empty_files_have_no_parameters() {
    assert!(parse("", "/n").unwrap().is_empty());
    assert!(parse("# nothing\n", "/n").unwrap().is_empty());
    assert!(parse("{}\n", "/n").unwrap().is_empty());
    assert!(
        parse("n:\n  ros__parameters: {}\n", "/n")
            .unwrap()
            .is_empty()
    );
}

#[test]
fn unreadable_file_names_the_file() {
    let e = load_params_file(Path::new("/nonexistent/q.yaml"), "/n").unwrap_err();
    assert!(matches!(e, ParamFileError::Io { .. }));
    assert!(
        e.to_string()
            .starts_with("/nonexistent/q.yaml: cannot read parameter file: "),
        "{e}"
    );
}

/// A fresh directory under the system temp dir for this test.
fn temp_dir(tag: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("quartic_params_{}_{tag}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

#[test]
fn layering_defaults_files_overrides() {
    let dir = temp_dir("layering");
    let a = dir.join("a.yaml");
    let b = dir.join("b.yaml");
    std::fs::write(
        &a,
        "/**:\n  ros__parameters:\n    mass: 50.0\n    stiffness: 9000\n    typo_mass: 1.0\n",
    )
    .unwrap();
    std::fs::write(
        &b,
        "quartic_gait_node:\n  ros__parameters:\n    mass: 55.17\n",
    )
    .unwrap();

    let argv: Vec<String> = [
        "quartic_gait",
        "simulate",
        "--ros-args",
        "--params-file",
        a.to_str().unwrap(),
        "--params-file",
        b.to_str().unwrap(),
        "-p",
        "stiffness:=9824",
        "--",
        "--steps",
        "10",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    let args = parse_ros_args(&argv).unwrap();
    assert_eq!(
        args.user_args,
        ["quartic_gait", "simulate", "--steps", "10"]
    );

    let defaults = [
        ("mass", ParameterValue::Double(80.0)),
        ("stiffness", ParameterValue::Double(1.0)),
        ("leg_length", ParameterValue::Double(1.0)),
    ]
    .map(|(n, v)| Parameter {
        name: n.into(),
        value: v,
        origin: Origin::Default,
    });
    let set = ParameterSet::from_sources(
        defaults,
        &args.params_files,
        &args.params,
        "/quartic_gait_node",
    )
    .unwrap();
    assert_eq!(set.value("mass"), Some(&ParameterValue::Double(55.17)));
    assert_eq!(
        set.get("mass").map(|p| &p.origin),
        Some(&Origin::File {
            path: b.clone(),
            line: 3
        })
    );
    assert_eq!(set.value("stiffness"), Some(&ParameterValue::Integer(9824)));
    assert_eq!(
        set.get("stiffness").map(|p| &p.origin),
        Some(&Origin::CommandLine)
    );
    assert_eq!(
        set.get("leg_length").map(|p| &p.origin),
        Some(&Origin::Default)
    );

    let unknown = set.unknown(&["mass", "stiffness", "leg_length"]);
    assert_eq!(unknown.len(), 1);
    assert_eq!(unknown[0].name, "typo_mass");
    assert_eq!(unknown[0].origin.to_string(), format!("{}:5", a.display()));

    // A bad file fails the whole layering, naming the file.
    let bad = dir.join("bad.yaml");
    std::fs::write(&bad, "n:\n  ros__parameters:\n    xs: [1, x]\n").unwrap();
    let e = ParameterSet::from_sources([], std::slice::from_ref(&bad), &[], "/n").unwrap_err();
    assert_eq!(
        e.to_string(),
        format!(
            "{}:3:13: mixed-type array for parameter 'xs' (integer and string)",
            bad.display()
        )
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn binary_file_is_an_io_error_not_a_panic() {
    let dir = temp_dir("binary");
    let f = dir.join("bin.yaml");
    std::fs::write(&f, [0xff_u8, 0xfe, 0x00, 0x80, b'a', b':', 0xc3]).unwrap();
    let e = load_params_file(&f, "/n").unwrap_err();
    assert!(matches!(e, ParamFileError::Io { .. }), "{e}");
    let _ = std::fs::remove_dir_all(&dir);
}

/// Deterministic pseudo-random bytes (xorshift), so failures reproduce.
fn noise(seed: u64, len: usize) -> Vec<u8> {
    let mut x = seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1;
    (0..len)
        .map(|_| {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            (x >> 24) as u8
        })
        .collect()
}

#[test]
fn garbage_never_panics() {
    let mut inputs: Vec<String> = vec![
        "\t".into(),
        "n:\n\tros__parameters:\n\t\ta: 1\n".into(),
        "n:\n  ros__parameters:\n    a: 1\n   b: 2\n".into(),
        ":".into(),
        ": :".into(),
        "? [a, b]\n: 1\n".into(),
        "n:\n  ros__parameters:\n    ? [k]\n    : 1\n".into(),
        "n:\n  ros__parameters:\n    '': 1\n".into(),
        "n: {ros__parameters: {a: {b: {c: [1, {d: 2}]}}}}".into(),
        "---\nn: {ros__parameters: {a: 1}}\n---\nm: {ros__parameters: {a: 2}}\n".into(),
        "--- [\n".into(),
        "%YAML 1.2\n%YAML 1.2\n---\n".into(),
        "%TAG ! tag:x,2000:\n--- !foo\nn: 1\n".into(),
        "n: !!binary aGVsbG8=\n".into(),
        "n:\n  ros__parameters:\n    a: !!int x\n    b: !!float y\n    c: !custom 3\n".into(),
        "n:\n  ros__parameters:\n    a: |\n      5\n    b: >-\n      6\n".into(),
        "n:\n  ros__parameters:\n    a: \"\\u0000\\x01\"\n".into(),
        "\u{feff}n:\n  ros__parameters:\n    a: 1\n".into(),
        "n:\n  ros__parameters:\n    a: 1\n    a: 2\n    a: 3\n".into(),
        "n:\n  n:\n    n:\n      n: 1\n".into(),
        "*a".into(),
        "&a [*a]".into(),
        "n: &a {ros__parameters: *a}".into(),
        "\0\0\0".into(),
        "n:\n  ros__parameters:\n    a: 99999999999999999999999999999999\n".into(),
        "n:\n  ros__parameters:\n    a: -0x8000000000000000\n    b: 0x1p99999\n".into(),
        "/**/**:\n  ros__parameters:\n    a: 1\n".into(),
        "/***:\n  ros__parameters:\n    a: 1\n".into(),
        "//:\n  ros__parameters:\n    a: 1\n".into(),
        "/:\n  ros__parameters:\n    a: 1\n".into(),
        "\"\n".into(),
        "'unterminated".into(),
        "{a: 1, a: 2}".into(),
        "[".repeat(5000),
        "{a: ".repeat(5000),
        "- ".repeat(3000),
    ];
    // Deeply nested block mappings.
    let mut deep = String::new();
    for i in 0..400 {
        deep.push_str(&" ".repeat(i));
        deep.push_str("k:\n");
    }
    inputs.push(deep.clone());
    inputs.push(format!(
        "n:\n  ros__parameters:\n{}",
        deep.lines()
            .map(|l| format!("    {l}\n"))
            .collect::<String>()
    ));
    // Every truncation of real files.
    for text in [EXAMPLE, LAYERED] {
        for (i, _) in text.char_indices() {
            inputs.push(text[..i].to_owned());
        }
    }
    // Random bytes, random YAML-ish characters, and real files with corrupted bytes.
    let alphabet = b"ab:_-[]{},'\"#&*!|>?%@` \t\n/.~0123456789ros__parameters";
    for seed in 0..300 {
        inputs.push(String::from_utf8_lossy(&noise(seed, 64)).into_owned());
        let ish: Vec<u8> = noise(seed + 1000, 80)
            .iter()
            .map(|b| alphabet[*b as usize % alphabet.len()])
            .collect();
        inputs.push(String::from_utf8_lossy(&ish).into_owned());
        let mut corrupt = LAYERED.as_bytes().to_vec();
        let n = noise(seed + 2000, 3);
        let at = (usize::from(n[0]) * 7 + usize::from(n[1])) % corrupt.len();
        corrupt[at] = alphabet[usize::from(n[2]) % alphabet.len()];
        inputs.push(String::from_utf8_lossy(&corrupt).into_owned());
    }

    let mut oks = 0;
    for input in &inputs {
        for fqn in [
            "/n",
            "/quartic_gait_node",
            "/robot/quartic_gait_node",
            "",
            "/**",
        ] {
            let r = std::panic::catch_unwind(|| parse(input, fqn));
            match r {
                Ok(Ok(_)) => oks += 1,
                Ok(Err(e)) => {
                    // Every error except I/O has a position, and it is 1-based.
                    let loc = e.location().expect("located");
                    assert!(loc.line >= 1 && loc.col >= 1, "{e} for {input:?}");
                }
                Err(_) => panic!("panicked on {input:?} (node {fqn:?})"),
            }
        }
    }
    assert!(oks > 0);
}

#[test]
fn ros_args_and_overrides_feed_the_set() {
    let argv: Vec<String> = "prog --ros-args -r __node:=gait -r __ns:=robot -p mass:=60 \
        -p use_sim_time:=true -p frame:=odom -p xs:=[1.0,2.0] --log-level WARN"
        .split_whitespace()
        .map(str::to_owned)
        .collect();
    let args = parse_ros_args(&argv).unwrap();
    let fqn = quartic_gait::params::fully_qualified_name(
        args.namespace.as_deref().unwrap_or("/"),
        args.node_name.as_deref().unwrap_or("quartic_gait_node"),
    );
    assert_eq!(fqn, "/robot/gait");
    let set = ParameterSet::from_sources([], &[], &args.params, &fqn).unwrap();
    assert_eq!(set.value("mass"), Some(&ParameterValue::Integer(60)));
    assert_eq!(set.value("use_sim_time"), Some(&ParameterValue::Bool(true)));
    assert_eq!(
        set.value("frame"),
        Some(&ParameterValue::String("odom".into()))
    );
    assert_eq!(
        set.value("xs"),
        Some(&ParameterValue::DoubleArray(vec![1.0, 2.0]))
    );
    assert_eq!(
        quartic_gait::params::apply_remap(&args, "quartic_gait_node", "leg_force"),
        "/robot/leg_force"
    );
}
