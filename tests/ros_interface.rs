//! The ROS interface layer against the `.msg` files and against `rosbags`, an independent
//! implementation of CDR and REP-2011 hashes.
//!
//! Invariants: every struct serializes its fields in `.msg` order with the `.msg` names and
//! types; its CDR bytes equal rosbags' for the same values; our `RIHS01` hashes equal rosbags'
//! (for standard types from rosbags' own Jazzy store, so our copied definitions are checked
//! too); package.xml is what catkin_pkg expects. The Python peers (tests/peers/) need
//! `pip install rosbags catkin_pkg`; python is `$QG_PYTHON`, else `.venv/bin/python`, else
//! `python3`. Without them those tests print SKIPPED and pass, unless `QG_REQUIRE_PEERS=1`.

use quartic_gait::ros::RosMessage;
use quartic_gait::ros::cdr;
use quartic_gait::ros::defs;
use quartic_gait::ros::msg::builtin_interfaces::{Time, TimeError};
use quartic_gait::ros::msg::diagnostic_msgs::{DiagnosticArray, DiagnosticStatus, KeyValue};
use quartic_gait::ros::msg::geometry_msgs::{
    Point, Pose, PoseWithCovariance, Quaternion, Transform, TransformStamped, Twist,
    TwistWithCovariance, Vector3, Wrench, WrenchStamped,
};
use quartic_gait::ros::msg::lifecycle_msgs as lc;
use quartic_gait::ros::msg::nav_msgs::Odometry;
use quartic_gait::ros::msg::quartic_gait::{GaitEvent, GaitState};
use quartic_gait::ros::msg::rosgraph_msgs::Clock;
use quartic_gait::ros::msg::std_msgs::{Float64, Header};
use quartic_gait::ros::msg::tf2_msgs::TFMessage;
use quartic_gait::ros::msgspec::{self, Cardinality, ElementType, Primitive};
use quartic_gait::ros::typehash;
use serde::Serialize;
use serde_json::{Value, json};

mod common;
use common::manifest_dir;
use common::peers::{python_with, run_peer};

// ---------------------------------------------------------------------------------------------
// Samples: distinct values in every field, every sequence non-empty.

struct Gen(f64);
impl Gen {
    fn f(&mut self) -> f64 {
        self.0 += 1.0;
        self.0 * 0.1 - 3.3
    }
    fn point(&mut self) -> Point {
        Point {
            x: self.f(),
            y: self.f(),
            z: self.f(),
        }
    }
    fn vector(&mut self) -> Vector3 {
        Vector3 {
            x: self.f(),
            y: self.f(),
            z: self.f(),
        }
    }
    fn quaternion(&mut self) -> Quaternion {
        Quaternion {
            x: self.f(),
            y: self.f(),
            z: self.f(),
            w: self.f(),
        }
    }
    fn cov(&mut self) -> [f64; 36] {
        std::array::from_fn(|_| self.f())
    }
    fn header(&mut self, frame: &str) -> Header {
        Header {
            stamp: Time {
                sec: -7,
                nanosec: 999_999_999,
            },
            frame_id: frame.to_owned(),
        }
    }
    fn transform_stamped(&mut self) -> TransformStamped {
        TransformStamped {
            header: self.header("wörld"),
            child_frame_id: "com".into(),
            transform: Transform {
                translation: self.vector(),
                rotation: self.quaternion(),
            },
        }
    }
}

fn gait_state(g: &mut Gen) -> GaitState {
    GaitState {
        header: Header {
            stamp: Time {
                sec: 12,
                nanosec: 345_678_901,
            },
            frame_id: "world".into(),
        },
        phase: GaitState::PHASE_STANCE,
        stride_index: 0x0102_0304_0506_0708,
        com_position: g.point(),
        com_velocity: g.vector(),
        foot_position: g.point(),
        leg_length: g.f(),
        compression: g.f(),
        compression_rate: -0.0,
        force: g.vector(),
        rest_length: g.f(),
        stiffness: 1.5e4,
        damping: f64::MIN_POSITIVE / 4.0, // subnormal
        amplitude: g.f(),
        energy_regulation: g.f(),
        damping_coefficient: g.f(),
        vbla_mu: g.f(),
        gravity: g.f(),
        commanded_speed: g.f(),
        last_apex_speed: g.f(),
        robot_amplitude: f64::MAX,
        heading: -g.f(),
        yaw_rate: g.f(),
        side_slip: g.f(),
        steering_offset: -g.f(),
        robot_steering_offset: g.f(),
        leg_direction: g.vector(),
    }
}

fn gait_event(g: &mut Gen) -> GaitEvent {
    GaitEvent {
        header: Header {
            stamp: Time { sec: 1, nanosec: 1 },
            frame_id: String::new(),
        },
        kind: GaitEvent::FALL,
        stride_index: u64::MAX,
        com_position: g.point(),
        com_velocity: g.vector(),
        foot_position: g.point(),
        touchdown_angle: g.f(),
        position_correction: g.vector(),
        velocity_correction: g.vector(),
        heading: g.f(),
        steering_offset: -g.f(),
    }
}

/// (type name, serde_json value, CDR bytes, shape) of one sample per message type.
struct Sample {
    type_name: &'static str,
    definition: &'static str,
    dds_type_name: &'static str,
    json: Value,
    cdr: Vec<u8>,
    shape: Shape,
}

fn sample<T: RosMessage>(value: T) -> Sample {
    Sample {
        type_name: T::TYPE_NAME,
        definition: T::DEFINITION,
        dds_type_name: T::DDS_TYPE_NAME,
        json: serde_json::to_value(&value).expect("json"),
        cdr: cdr::to_vec(&value).expect("cdr"),
        shape: value.serialize(ShapeRecorder).expect("shape"),
    }
}

fn samples() -> Vec<Sample> {
    let mut g = Gen(0.0);
    let status = |g: &mut Gen| DiagnosticStatus {
        level: DiagnosticStatus::ERROR,
        name: format!("leg {}", g.f()),
        message: "ok".into(),
        hardware_id: String::new(),
        values: vec![
            KeyValue {
                key: "a".into(),
                value: "1".into(),
            },
            KeyValue {
                key: "bb".into(),
                value: "".into(),
            },
        ],
    };
    vec![
        sample(Time {
            sec: i32::MIN,
            nanosec: 999_999_999,
        }),
        sample(g.header("world")),
        sample(Float64 { data: g.f() }),
        sample(g.point()),
        sample(g.vector()),
        sample(g.quaternion()),
        sample(Pose {
            position: g.point(),
            orientation: g.quaternion(),
        }),
        sample(PoseWithCovariance {
            pose: Pose {
                position: g.point(),
                orientation: g.quaternion(),
            },
            covariance: g.cov(),
        }),
        sample(Twist {
            linear: g.vector(),
            angular: g.vector(),
        }),
        sample(TwistWithCovariance {
            twist: Twist {
                linear: g.vector(),
                angular: g.vector(),
            },
            covariance: g.cov(),
        }),
        sample(Wrench {
            force: g.vector(),
            torque: g.vector(),
        }),
        sample(WrenchStamped {
            header: g.header("foot"),
            wrench: Wrench {
                force: g.vector(),
                torque: g.vector(),
            },
        }),
        sample(Transform {
            translation: g.vector(),
            rotation: g.quaternion(),
        }),
        sample(g.transform_stamped()),
        sample(Odometry {
            header: g.header("odom"),
            child_frame_id: "base".into(),
            pose: PoseWithCovariance {
                pose: Pose {
                    position: g.point(),
                    orientation: g.quaternion(),
                },
                covariance: g.cov(),
            },
            twist: TwistWithCovariance {
                twist: Twist {
                    linear: g.vector(),
                    angular: g.vector(),
                },
                covariance: g.cov(),
            },
        }),
        sample(KeyValue {
            key: "k".into(),
            value: "vvv".into(),
        }),
        sample(status(&mut g)),
        sample(DiagnosticArray {
            header: g.header("x"),
            status: vec![status(&mut g), status(&mut g)],
        }),
        sample(TFMessage {
            transforms: vec![g.transform_stamped(), g.transform_stamped()],
        }),
        sample(Clock {
            clock: Time { sec: 3, nanosec: 4 },
        }),
        sample(gait_state(&mut g)),
        sample(gait_event(&mut g)),
        sample(lc::State {
            id: 3,
            label: "active".into(),
        }),
        sample(lc::Transition {
            id: 10,
            label: "on_configure_success".into(),
        }),
        sample(lc::TransitionDescription {
            transition: lc::Transition {
                id: 1,
                label: "configure".into(),
            },
            start_state: lc::State {
                id: 1,
                label: "unconfigured".into(),
            },
            goal_state: lc::State {
                id: 10,
                label: "configuring".into(),
            },
        }),
        sample(lc::TransitionEvent {
            timestamp: u64::MAX - 5,
            transition: lc::Transition {
                id: 3,
                label: "activate".into(),
            },
            start_state: lc::State {
                id: 2,
                label: "inactive".into(),
            },
            goal_state: lc::State {
                id: 13,
                label: "activating".into(),
            },
        }),
    ]
}

// ---------------------------------------------------------------------------------------------
// A serializer that records the shape of a value: struct names, field names, primitive types.

#[derive(Debug, Clone, PartialEq)]
enum Shape {
    Prim(&'static str),
    Str,
    Struct(&'static str, Vec<(&'static str, Shape)>),
    Seq(Vec<Shape>),
    Tuple(Vec<Shape>),
}

#[derive(Debug)]
struct ShapeError(String);
impl std::fmt::Display for ShapeError {
    fn fmt(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}
impl std::error::Error for ShapeError {}
impl serde::ser::Error for ShapeError {
    fn custom<T: std::fmt::Display>(msg: T) -> Self {
        ShapeError(msg.to_string())
    }
}

struct ShapeRecorder;
struct Items(Vec<Shape>, bool);
struct Fields(&'static str, Vec<(&'static str, Shape)>);

macro_rules! prim {
    ($($f:ident: $t:ty => $n:literal),*) => {
        $(fn $f(self, _: $t) -> Result<Shape, ShapeError> { Ok(Shape::Prim($n)) })*
    };
}

impl serde::Serializer for ShapeRecorder {
    type Ok = Shape;
    type Error = ShapeError;
    type SerializeSeq = Items;
    type SerializeTuple = Items;
    type SerializeTupleStruct = serde::ser::Impossible<Shape, ShapeError>;
    type SerializeTupleVariant = serde::ser::Impossible<Shape, ShapeError>;
    type SerializeMap = serde::ser::Impossible<Shape, ShapeError>;
    type SerializeStruct = Fields;
    type SerializeStructVariant = serde::ser::Impossible<Shape, ShapeError>;
    prim!(serialize_bool: bool => "bool", serialize_i8: i8 => "i8", serialize_i16: i16 => "i16",
          serialize_i32: i32 => "i32", serialize_i64: i64 => "i64", serialize_u8: u8 => "u8",
          serialize_u16: u16 => "u16", serialize_u32: u32 => "u32", serialize_u64: u64 => "u64",
          serialize_f32: f32 => "f32", serialize_f64: f64 => "f64", serialize_char: char => "char",
          serialize_bytes: &[u8] => "bytes");
    fn serialize_str(self, _: &str) -> Result<Shape, ShapeError> {
        Ok(Shape::Str)
    }
    fn serialize_none(self) -> Result<Shape, ShapeError> {
        Err(ShapeError("Option".into()))
    }
    fn serialize_some<T: Serialize + ?Sized>(self, _: &T) -> Result<Shape, ShapeError> {
        Err(ShapeError("Option".into()))
    }
    fn serialize_unit(self) -> Result<Shape, ShapeError> {
        Err(ShapeError("unit".into()))
    }
    fn serialize_unit_struct(self, _: &'static str) -> Result<Shape, ShapeError> {
        Err(ShapeError("unit struct".into()))
    }
    fn serialize_unit_variant(
        self,
        _: &'static str,
        _: u32,
        _: &'static str,
    ) -> Result<Shape, ShapeError> {
        Err(ShapeError("enum".into()))
    }
    fn serialize_newtype_struct<T: Serialize + ?Sized>(
        self,
        _: &'static str,
        v: &T,
    ) -> Result<Shape, ShapeError> {
        v.serialize(self)
    }
    fn serialize_newtype_variant<T: Serialize + ?Sized>(
        self,
        _: &'static str,
        _: u32,
        _: &'static str,
        _: &T,
    ) -> Result<Shape, ShapeError> {
        Err(ShapeError("enum".into()))
    }
    fn serialize_seq(self, _: Option<usize>) -> Result<Items, ShapeError> {
        Ok(Items(Vec::new(), true))
    }
    fn serialize_tuple(self, _: usize) -> Result<Items, ShapeError> {
        Ok(Items(Vec::new(), false))
    }
    fn serialize_tuple_struct(
        self,
        _: &'static str,
        _: usize,
    ) -> Result<Self::SerializeTupleStruct, ShapeError> {
        Err(ShapeError("tuple struct".into()))
    }
    fn serialize_tuple_variant(
        self,
        _: &'static str,
        _: u32,
        _: &'static str,
        _: usize,
    ) -> Result<Self::SerializeTupleVariant, ShapeError> {
        Err(ShapeError("enum".into()))
    }
    fn serialize_map(self, _: Option<usize>) -> Result<Self::SerializeMap, ShapeError> {
        Err(ShapeError("map".into()))
    }
    fn serialize_struct(self, name: &'static str, _: usize) -> Result<Fields, ShapeError> {
        Ok(Fields(name, Vec::new()))
    }
    fn serialize_struct_variant(
        self,
        _: &'static str,
        _: u32,
        _: &'static str,
        _: usize,
    ) -> Result<Self::SerializeStructVariant, ShapeError> {
        Err(ShapeError("enum".into()))
    }
}

impl serde::ser::SerializeSeq for Items {
    type Ok = Shape;
    type Error = ShapeError;
    fn serialize_element<T: Serialize + ?Sized>(&mut self, v: &T) -> Result<(), ShapeError> {
        self.0.push(v.serialize(ShapeRecorder)?);
        Ok(())
    }
    fn end(self) -> Result<Shape, ShapeError> {
        Ok(if self.1 {
            Shape::Seq(self.0)
        } else {
            Shape::Tuple(self.0)
        })
    }
}

impl serde::ser::SerializeTuple for Items {
    type Ok = Shape;
    type Error = ShapeError;
    fn serialize_element<T: Serialize + ?Sized>(&mut self, v: &T) -> Result<(), ShapeError> {
        serde::ser::SerializeSeq::serialize_element(self, v)
    }
    fn end(self) -> Result<Shape, ShapeError> {
        serde::ser::SerializeSeq::end(self)
    }
}

impl serde::ser::SerializeStruct for Fields {
    type Ok = Shape;
    type Error = ShapeError;
    fn serialize_field<T: Serialize + ?Sized>(
        &mut self,
        key: &'static str,
        v: &T,
    ) -> Result<(), ShapeError> {
        self.1.push((key, v.serialize(ShapeRecorder)?));
        Ok(())
    }
    fn end(self) -> Result<Shape, ShapeError> {
        Ok(Shape::Struct(self.0, self.1))
    }
}

/// The Rust primitive a `.msg` primitive must be.
fn rust_primitive(p: Primitive) -> &'static str {
    match p {
        Primitive::Bool => "bool",
        Primitive::Byte | Primitive::Char | Primitive::UInt8 => "u8",
        Primitive::Int8 => "i8",
        Primitive::Int16 => "i16",
        Primitive::UInt16 => "u16",
        Primitive::Int32 => "i32",
        Primitive::UInt32 => "u32",
        Primitive::Int64 => "i64",
        Primitive::UInt64 => "u64",
        Primitive::Float32 => "f32",
        Primitive::Float64 => "f64",
    }
}

/// Checks a recorded shape against the `.msg` of `type_name`, recursively; `path` names the spot.
fn check_shape(type_name: &str, shape: &Shape, path: &str) {
    let text = defs::definition(type_name)
        .unwrap_or_else(|| panic!("{path}: no definition of {type_name}"));
    let spec = msgspec::parse(type_name, text).unwrap_or_else(|e| panic!("{type_name}: {e}"));
    let Shape::Struct(rust_name, fields) = shape else {
        panic!("{path}: {type_name} is not a struct: {shape:?}")
    };
    let msg_name = type_name.rsplit('/').next().unwrap();
    assert_eq!(*rust_name, msg_name, "{path}: struct name");
    let msg_fields: Vec<&str> = spec.fields.iter().map(|f| f.name.as_str()).collect();
    let rust_fields: Vec<&str> = fields.iter().map(|(n, _)| *n).collect();
    assert_eq!(
        rust_fields, msg_fields,
        "{path}: field names and order of {type_name}"
    );
    for (field, (_, shape)) in spec.fields.iter().zip(fields) {
        let path = format!("{path}.{}", field.name);
        let elements: Vec<&Shape> = match (field.cardinality, shape) {
            (Cardinality::Scalar, s) => vec![s],
            (Cardinality::Array(n), Shape::Tuple(items)) => {
                assert_eq!(items.len() as u64, n, "{path}: array length");
                items.iter().collect()
            }
            (Cardinality::Sequence | Cardinality::BoundedSequence(_), Shape::Seq(items)) => {
                assert!(
                    !items.is_empty(),
                    "{path}: the sample must fill this sequence"
                );
                items.iter().collect()
            }
            (c, s) => panic!("{path}: {c:?} in .msg, {s:?} in Rust"),
        };
        for element in elements {
            match (&field.element, element) {
                (ElementType::Primitive(p), Shape::Prim(r)) => {
                    assert_eq!(*r, rust_primitive(*p), "{path}")
                }
                (ElementType::String { wide: false, .. }, Shape::Str) => {}
                (ElementType::Message(nested), s) => check_shape(nested, s, &path),
                (e, s) => panic!("{path}: {e:?} in .msg, {s:?} in Rust"),
            }
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Python peers

fn hex(bytes: &[u8]) -> String {
    bytes.iter().map(|b| format!("{b:02x}")).collect()
}

// ---------------------------------------------------------------------------------------------
// Tests without Python

#[test]
fn structs_match_msg_files_in_names_order_and_types() {
    for s in samples() {
        check_shape(s.type_name, &s.shape, s.type_name);
    }
}

#[test]
fn every_type_is_registered_with_consistent_names() {
    let all = samples();
    assert_eq!(all.len(), defs::ALL.len(), "one sample per definition");
    for s in &all {
        assert_eq!(
            defs::definition(s.type_name),
            Some(s.definition),
            "{}",
            s.type_name
        );
        let [pkg, "msg", name] = s.type_name.split('/').collect::<Vec<_>>()[..] else {
            panic!("{}", s.type_name)
        };
        assert_eq!(s.dds_type_name, format!("{pkg}::msg::dds_::{name}_"));
    }
    assert_eq!(
        WrenchStamped::DDS_TYPE_NAME,
        "geometry_msgs::msg::dds_::WrenchStamped_"
    );
    assert_eq!(
        (GaitState::PACKAGE, GaitState::NAME),
        ("quartic_gait", "GaitState")
    );
    for (name, text) in defs::ALL {
        msgspec::parse(name, text).unwrap_or_else(|e| panic!("{name}: {e}"));
    }
}

#[test]
fn our_definitions_are_the_package_msg_files() {
    for (file, text) in [
        ("GaitState.msg", defs::QUARTIC_GAIT_GAIT_STATE),
        ("GaitEvent.msg", defs::QUARTIC_GAIT_GAIT_EVENT),
    ] {
        let on_disk = std::fs::read_to_string(manifest_dir().join("msg").join(file)).unwrap();
        assert_eq!(on_disk, text, "{file}");
    }
    let msg_files: Vec<String> = std::fs::read_dir(manifest_dir().join("msg"))
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    assert_eq!(msg_files.len(), 2, "{msg_files:?}");
}

#[test]
fn msg_constants_equal_rust_constants() {
    let constants = |def| -> Vec<(String, String)> {
        msgspec::parse("quartic_gait/X", def)
            .unwrap()
            .constants
            .into_iter()
            .map(|c| (c.name, c.value))
            .collect()
    };
    let state = constants(defs::QUARTIC_GAIT_GAIT_STATE);
    assert_eq!(
        state,
        [
            ("PHASE_FLIGHT", GaitState::PHASE_FLIGHT),
            ("PHASE_STANCE", GaitState::PHASE_STANCE)
        ]
        .map(|(n, v)| (n.to_owned(), v.to_string()))
    );
    let event = constants(defs::QUARTIC_GAIT_GAIT_EVENT);
    assert_eq!(
        event,
        [
            ("TOUCHDOWN", GaitEvent::TOUCHDOWN),
            ("LIFTOFF", GaitEvent::LIFTOFF),
            ("APEX", GaitEvent::APEX),
            ("FALL", GaitEvent::FALL),
            ("RESYNC", GaitEvent::RESYNC),
        ]
        .map(|(n, v)| (n.to_owned(), v.to_string()))
    );
    let status = constants(defs::DIAGNOSTIC_MSGS_DIAGNOSTIC_STATUS);
    assert_eq!(
        status[3],
        ("STALE".to_owned(), DiagnosticStatus::STALE.to_string())
    );
}

#[test]
fn time_from_seconds_edge_cases() {
    let t = |s: f64| Time::from_secs_f64(s).unwrap();
    assert_eq!(t(0.0), Time::ZERO);
    assert_eq!(t(-0.0), Time::ZERO);
    assert_eq!(
        t(1.5),
        Time {
            sec: 1,
            nanosec: 500_000_000
        }
    );
    // Floor: negative times keep nanosec in [0, 1e9).
    assert_eq!(
        t(-0.25),
        Time {
            sec: -1,
            nanosec: 750_000_000
        }
    );
    assert_eq!(
        t(-1.0),
        Time {
            sec: -1,
            nanosec: 0
        }
    );
    // Nearest nanosecond, not truncation: 0.001 is 0.001000000000000000020816… and
    // 0.3 is 0.299999999999999988897…, both within a femtosecond of a nanosecond.
    assert_eq!(
        t(0.001),
        Time {
            sec: 0,
            nanosec: 1_000_000
        }
    );
    assert_eq!(
        t(0.3),
        Time {
            sec: 0,
            nanosec: 300_000_000
        }
    );
    assert_eq!(
        t(0.1 + 0.2),
        Time {
            sec: 0,
            nanosec: 300_000_000
        }
    );
    // Rounding up to a whole second carries into sec.
    assert_eq!(t(0.999_999_999_9), Time { sec: 1, nanosec: 0 });
    assert_eq!(t(-1e-10), Time::ZERO);
    assert_eq!(
        t(-6e-10),
        Time {
            sec: -1,
            nanosec: 999_999_999
        }
    );
    // Exact ties go to the even nanosecond: 2^-30 s = 0.931322574615478515625 ns.
    assert_eq!(t(2f64.powi(-31) * 3.0), Time { sec: 0, nanosec: 1 }); // 1.397 ns
    assert_eq!(
        t(2f64.powi(-10)),
        Time {
            sec: 0,
            nanosec: 976_562
        }
    ); // 976562.5 ns, tie
    assert_eq!(
        t(3.0 * 2f64.powi(-10)),
        Time {
            sec: 0,
            nanosec: 2_929_688
        }
    ); // 2929687.5 ns, tie
    assert_eq!(t(f64::MIN_POSITIVE), Time::ZERO);
    // Range ends of int32 seconds.
    assert_eq!(
        t(2_147_483_647.5),
        Time {
            sec: i32::MAX,
            nanosec: 500_000_000
        }
    );
    assert_eq!(t(-2_147_483_648.0), Time::MIN);
    assert_eq!(
        Time::from_secs_f64(2_147_483_648.0),
        Err(TimeError::OutOfRange)
    );
    assert_eq!(
        Time::from_secs_f64(-2_147_483_648.000_001),
        Err(TimeError::OutOfRange)
    );
    assert_eq!(Time::from_secs_f64(1e300), Err(TimeError::OutOfRange));
    assert!(matches!(
        Time::from_secs_f64(f64::NAN),
        Err(TimeError::NonFinite(_))
    ));
    assert_eq!(
        Time::from_secs_f64(f64::INFINITY),
        Err(TimeError::NonFinite(f64::INFINITY))
    );
}

#[test]
fn time_nanosecond_round_trips() {
    for ns in [
        0i64,
        1,
        -1,
        999_999_999,
        -999_999_999,
        1_000_000_000,
        123_456_789_012,
        -123_456_789_012,
    ] {
        let t = Time::from_nanos(ns).unwrap();
        assert!(t.nanosec < 1_000_000_000);
        assert_eq!(t.as_nanos(), ns);
        assert_eq!(Time::from_secs_f64(t.as_secs_f64()).unwrap(), t, "{ns} ns");
    }
    assert_eq!(Time::from_nanos(Time::MAX.as_nanos()), Ok(Time::MAX));
    assert_eq!(
        Time::from_nanos(Time::MAX.as_nanos() + 1),
        Err(TimeError::OutOfRange)
    );
    assert_eq!(Time::from_nanos(i64::MIN), Err(TimeError::OutOfRange));
    // 1 kHz ticks accumulated as k · 1e-3 land on whole milliseconds.
    for k in 0..5000i64 {
        assert_eq!(
            Time::from_secs_f64(k as f64 * 1e-3).unwrap().as_nanos(),
            k * 1_000_000
        );
    }
}

#[test]
fn gait_state_cdr_layout_by_hand() {
    let mut g = Gen(0.0);
    let s = gait_state(&mut g);
    let b = cdr::to_vec(&s).unwrap();
    assert_eq!(b[..4], cdr::ENCAPSULATION_CDR_LE);
    let body = &b[4..];
    // stamp (8) + frame_id "world" (4 + 6) = 18; phase at 18; stride_index aligned to 24.
    assert_eq!(body[..4], 12i32.to_le_bytes());
    assert_eq!(body[8..12], 6u32.to_le_bytes());
    assert_eq!(&body[12..18], b"world\0");
    assert_eq!(body[18], 1);
    assert_eq!(body[19..24], [0; 5]);
    assert_eq!(body[24..32], 0x0102_0304_0506_0708u64.to_le_bytes());
    // Then 9 + 3 + 3 + 11 float64 (com, vel, foot, 3 leg, force, 11 impedance/speeds), then
    // the steering: 5 float64 and the leg direction (3).
    let planar_end = 32 + 8 * (9 + 3 + 3 + 11);
    assert_eq!(body.len(), planar_end + 8 * (5 + 3));
    assert_eq!(body[planar_end - 8..planar_end], f64::MAX.to_le_bytes());
    assert_eq!(body[planar_end..planar_end + 8], s.heading.to_le_bytes());
}

#[test]
fn odometry_covariance_round_trips_through_serde() {
    let odom = Odometry {
        header: Header {
            stamp: Time {
                sec: -7,
                nanosec: 9,
            },
            frame_id: "odom".into(),
        },
        child_frame_id: "base".into(),
        // Multiples of 1/4: serde_json (without float_roundtrip) parses them exactly.
        pose: PoseWithCovariance {
            pose: Pose::default(),
            covariance: std::array::from_fn(|i| i as f64 * 0.25 - 3.0),
        },
        twist: TwistWithCovariance::default(),
    };
    let text = serde_json::to_string(&odom).unwrap();
    let back: Odometry = serde_json::from_str(&text).unwrap();
    assert_eq!(back, odom);
    assert!(serde_json::from_str::<PoseWithCovariance>(r#"{"pose": {"position": {"x":0,"y":0,"z":0}, "orientation": {"x":0,"y":0,"z":0,"w":1}}, "covariance": [1.0]}"#).is_err());
    assert_eq!(Quaternion::default().w, 1.0);
}

#[test]
fn impedance_force_rebuilds_the_leg_force() {
    let s = GaitState {
        com_position: Point {
            x: 0.3,
            y: 0.0,
            z: 0.4,
        },
        foot_position: Point::default(),
        leg_length: 0.5,
        compression: 0.05,
        compression_rate: -0.2,
        stiffness: 2.0e4,
        damping: 30.0,
        ..GaitState::default()
    };
    let f = s.impedance_force().unwrap();
    let magnitude = 2.0e4 * 0.05 + 30.0 * -0.2; // 994 N along (0.6, 0, 0.8)
    assert!(
        (f.x - 0.6 * magnitude).abs() < 1e-9 && f.y == 0.0 && (f.z - 0.8 * magnitude).abs() < 1e-9
    );
    assert_eq!(
        GaitState {
            leg_length: 0.0,
            ..s.clone()
        }
        .impedance_force(),
        None
    );
    assert_eq!(
        GaitState {
            leg_length: f64::NAN,
            ..s
        }
        .impedance_force(),
        None
    );
}

/// Jazzy hashes of standard types, as published by rosbags' ROS 2 Jazzy typestore (and ROS
/// Jazzy itself): regression values that need no Python.
#[test]
fn known_jazzy_type_hashes() {
    for (name, hash) in [
        (
            "std_msgs/msg/Header",
            "RIHS01_f49fb3ae2cf070f793645ff749683ac6b06203e41c891e17701b1cb597ce6a01",
        ),
        (
            "geometry_msgs/msg/WrenchStamped",
            "RIHS01_8dc3deaf06b2ab281f9f9a742a8961c328ca7cec16e3fd6586d3a5c83fa78f77",
        ),
        (
            "nav_msgs/msg/Odometry",
            "RIHS01_3cc97dc7fb7502f8714462c526d369e35b603cfc34d946e3f2eda2766dfec6e0",
        ),
        (
            "tf2_msgs/msg/TFMessage",
            "RIHS01_e369d0f05a23ae52508854b66f6aa0437f3449d652e8cbf22d5abe85d020f087",
        ),
        (
            "rosgraph_msgs/msg/Clock",
            "RIHS01_692f7a66e93a3c83e71765d033b60349ba68023a8c689a79e48078bcb5c58564",
        ),
        (
            "diagnostic_msgs/msg/DiagnosticArray",
            "RIHS01_5a8a36efb05fb25070fa0fb3810290c0e6cd4862b54a8fb975a1ee8dc55a333e",
        ),
    ] {
        assert_eq!(typehash::rihs01(name).unwrap(), hash, "{name}");
    }
    // Ours, pinned: a change here is an interface change of the package (update deliberately).
    assert_eq!(
        GaitState::type_hash().unwrap(),
        "RIHS01_2339696f567434a81cc1ee1e8e524f8bdb0a19dba1d2c4879b1e1813d9e7fabf"
    );
    assert_eq!(
        GaitEvent::type_hash().unwrap(),
        "RIHS01_a64737c13a74cd26355b09b72efb2bfb78e559e9d1ae43d20efd64cbadf74543"
    );
    assert_eq!(
        Header::type_hash().unwrap(),
        typehash::rihs01("std_msgs/Header").unwrap()
    );
}

// ---------------------------------------------------------------------------------------------
// Tests against rosbags and catkin_pkg

#[test]
fn cdr_bytes_equal_rosbags() {
    let Some(py) = python_with("cdr_bytes_equal_rosbags", "rosbags, numpy") else {
        return;
    };
    let all = samples();
    let request = json!({
        "msg_dir": manifest_dir().join("msg"),
        "samples": all.iter().map(|s| json!({"type": s.type_name, "value": s.json, "cdr_hex": hex(&s.cdr)})).collect::<Vec<_>>(),
    });
    let reply = run_peer(&py, "cdr_check.py", &[], &request);
    let results = reply["results"].as_array().unwrap();
    assert_eq!(results.len(), all.len());
    for (s, r) in all.iter().zip(results) {
        assert!(
            r["error"].is_null(),
            "{}: rosbags: {}",
            s.type_name,
            r["error"].as_str().unwrap_or_default()
        );
        assert_eq!(
            r["rosbags_hex"].as_str().unwrap(),
            hex(&s.cdr),
            "{}: CDR bytes",
            s.type_name
        );
        // Compared in Python: serde_json (without float_roundtrip) does not parse floats exactly.
        assert_eq!(
            r["decoded_equal"], true,
            "{}: rosbags decodes our bytes to {} (sent {})",
            s.type_name, r["decoded"], s.json
        );
    }
}

#[test]
fn type_hashes_equal_rosbags() {
    let Some(py) = python_with("type_hashes_equal_rosbags", "rosbags") else {
        return;
    };
    let names: Vec<&str> = defs::ALL.iter().map(|(n, _)| *n).collect();
    let reply = run_peer(
        &py,
        "typehash_check.py",
        &[],
        &json!({"msg_dir": manifest_dir().join("msg"), "types": names}),
    );
    for name in names {
        let ours = typehash::rihs01(name).unwrap();
        assert_eq!(
            reply["hashes"][name].as_str(),
            Some(ours.as_str()),
            "{name}"
        );
    }
    eprintln!("GaitState {}", GaitState::type_hash().unwrap());
    eprintln!("GaitEvent {}", GaitEvent::type_hash().unwrap());
}

#[test]
fn package_xml_parses_with_catkin_pkg() {
    let Some(py) = python_with("package_xml_parses_with_catkin_pkg", "catkin_pkg") else {
        return;
    };
    let path = manifest_dir().join("package.xml");
    let p = run_peer(
        &py,
        "check_package_xml.py",
        &[path.to_str().unwrap()],
        &json!({}),
    );
    assert_eq!(p["format"], 3);
    assert_eq!(p["name"], "quartic_gait");
    assert_eq!(p["version"], env!("CARGO_PKG_VERSION"));
    assert_eq!(p["build_type"], "ament_cmake");
    assert_eq!(p["licenses"], json!([env!("CARGO_PKG_LICENSE")]));
    assert_eq!(p["member_of_groups"], json!(["rosidl_interface_packages"]));
    assert_eq!(p["warnings"], json!([]));
    let has = |list: &str, dep: &str| p[list].as_array().unwrap().iter().any(|d| d == dep);
    for dep in ["ament_cmake", "rosidl_default_generators"] {
        assert!(has("buildtool_depends", dep), "buildtool {dep}");
    }
    // What the .msg files use must be a build dependency.
    for text in [defs::QUARTIC_GAIT_GAIT_STATE, defs::QUARTIC_GAIT_GAIT_EVENT] {
        let spec = msgspec::parse("quartic_gait/X", text).unwrap();
        for f in spec.fields {
            if let ElementType::Message(m) = f.element {
                let pkg = m.split('/').next().unwrap().to_owned();
                assert!(
                    has("build_depends", &pkg) && has("exec_depends", &pkg),
                    "depend {pkg}"
                );
            }
        }
    }
    for dep in [
        "rosidl_default_runtime",
        "builtin_interfaces",
        "nav_msgs",
        "diagnostic_msgs",
        "tf2_msgs",
        "rosgraph_msgs",
    ] {
        assert!(has("exec_depends", dep), "exec {dep}");
    }
}

#[test]
fn cmake_generates_every_msg_file() {
    let cmake = std::fs::read_to_string(manifest_dir().join("CMakeLists.txt")).unwrap();
    assert!(cmake.contains("project(quartic_gait)"));
    for file in ["msg/GaitState.msg", "msg/GaitEvent.msg"] {
        assert!(cmake.contains(&format!("\"{file}\"")), "{file}");
    }
    assert!(cmake.contains("DEPENDENCIES builtin_interfaces std_msgs geometry_msgs"));
    assert!(cmake.trim_end().ends_with("ament_package()"));
}
