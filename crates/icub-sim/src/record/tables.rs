//! The field tables of the records ([`super::fields`]): a plane's
//! [`Sample`] (the joints, the same for every plane, and what the plane adds:
//! [`PlaneRecord`]) and the [`ImpactEvent`]. The order of a table is the order
//! of the CSV columns, of the keys in each topic's messages and of the Python
//! result's fields.

use icub_dynamics::{ImpactValidity, JOINT_NAMES, LATERAL_JOINT_NAMES};

use super::fields::{Csv, Field, Json, Kind, NamedJoints, Shape, Table, Topic, Topics};
use super::{Contact, ImpactEvent, Sample, Support};

/// The names a plane's joint fields take in every sink.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct PlaneNames {
    /// The record's name in the Python layout (`sample`, `lateral`).
    pub record: &'static str,
    pub joint_names: &'static [&'static str],
    /// The topics of the joint state, the reference and the torque.
    pub joint_state: Topic,
    pub reference: Topic,
    pub torque: Topic,
    /// The topics of the plane's own fields, in channel order after those three.
    pub plane_topics: &'static [Topic],
    /// Python names and CSV stems of the angles, rates and their references
    /// (`q`, `qd`, `q_ref`, `qd_ref`, `qdd_ref`).
    pub angle: &'static str,
    pub rate: &'static str,
    pub angle_ref: &'static str,
    pub rate_ref: &'static str,
    pub accel_ref: &'static str,
    /// Their JSON keys (`q_rad`, `qd_rad_s`, `q_ref_rad`, `qd_ref_rad_s`, `qdd_ref_rad_s2`).
    pub angle_key: &'static str,
    pub rate_key: &'static str,
    pub angle_ref_key: &'static str,
    pub rate_ref_key: &'static str,
    pub accel_ref_key: &'static str,
    /// What `step` counts in this plane.
    pub step_doc: &'static str,
    /// The joint-state topic may carry the joints by name ([`NamedJoints`]).
    pub named_joints: bool,
}

/// What a plane adds to its samples (`X` of [`Sample<N, X>`]), and its names.
pub trait PlaneRecord<const N: usize>: Copy + Default + 'static {
    const NAMES: PlaneNames;
    /// The plane's fields in its joint-state topic, after the step (the walking plane's step time).
    fn state_fields() -> Vec<Field<Sample<N, Self>>>;
    /// The plane's other fields, after the joints'.
    fn plane_fields() -> Vec<Field<Sample<N, Self>>>;
}

/// Time, step, the joints, and the plane's own fields: the table of a plane's samples.
pub fn sample_table<const N: usize, X: PlaneRecord<N>>() -> Table<Sample<N, X>> {
    let new = Field::<Sample<N, X>>::new;
    let n = X::NAMES;
    let mut fields = vec![
        new("t", Topics::All, "t_s", |s: &Sample<N, X>, o| o[0] = s.t_s, |s, v| s.t_s = v[0])
            .doc("s", "simulation time; the MCAP log time is this in ns"),
        new(
            "step",
            Topics::One(n.joint_state.name),
            "step",
            |s, o| o[0] = s.step as f64,
            |s, v| s.step = v[0] as usize,
        )
        .kind(Kind::Count)
        .doc("", n.step_doc),
    ];
    fields.extend(X::state_fields());
    fields.extend(joint_fields::<N, X>(&n));
    fields.extend(X::plane_fields());
    let named_joints = n.named_joints.then_some(NamedJoints {
        topic: n.joint_state.name,
        joint_names: n.joint_names,
        fields: [n.angle, n.rate],
    });
    let mut topics = vec![n.joint_state, n.reference, n.torque];
    topics.extend_from_slice(n.plane_topics);
    Table { record: n.record, topics, fields, named_joints }
}

/// The joints' fields, the same in every plane: angles, rates, their reference, torque, saturation.
fn joint_fields<const N: usize, X: PlaneRecord<N>>(n: &PlaneNames) -> [Field<Sample<N, X>>; 7] {
    let new = Field::<Sample<N, X>>::new;
    let (state, reference, torque) =
        (Topics::One(n.joint_state.name), Topics::One(n.reference.name), Topics::One(n.torque.name));
    [
        new(
            n.angle,
            state,
            n.angle_key,
            |s: &Sample<N, X>, o| o.copy_from_slice(s.q.as_slice()),
            |s, v| s.q.copy_from_slice(v),
        )
        .vector(N, n.angle, "_rad")
        .doc("rad", "joint angles"),
        new(n.rate, state, n.rate_key, |s, o| o.copy_from_slice(s.qd.as_slice()), |s, v| s.qd.copy_from_slice(v))
            .vector(N, n.rate, "_rad_s")
            .doc("rad/s", "joint rates"),
        new(
            n.angle_ref,
            reference,
            n.angle_ref_key,
            |s, o| o.copy_from_slice(s.q_ref.as_slice()),
            |s, v| s.q_ref.copy_from_slice(v),
        )
        .vector(N, n.angle_ref, "_rad")
        .doc("rad", "reference joint angles"),
        new(
            n.rate_ref,
            reference,
            n.rate_ref_key,
            |s, o| o.copy_from_slice(s.qd_ref.as_slice()),
            |s, v| s.qd_ref.copy_from_slice(v),
        )
        .vector(N, n.rate_ref, "_rad_s")
        .doc("rad/s", "reference joint rates"),
        new(
            n.accel_ref,
            reference,
            n.accel_ref_key,
            |s, o| o.copy_from_slice(s.qdd_ref.as_slice()),
            |s, v| s.qdd_ref.copy_from_slice(v),
        )
        .vector(N, n.accel_ref, "_rad_s2")
        .doc("rad/s^2", "reference joint accelerations (what a log needs to replay its reference exactly)"),
        new("tau", torque, "tau_nm", |s, o| o.copy_from_slice(s.tau.as_slice()), |s, v| s.tau.copy_from_slice(v))
            .vector(N, "tau", "_nm")
            .doc("N m", "joint torque applied to the plant (after clipping)"),
        new(
            "saturated",
            torque,
            "saturated",
            |s, o| o.iter_mut().zip(s.saturated).for_each(|(o, b)| *o = b as u8 as f64),
            |s, v| s.saturated.iter_mut().zip(v).for_each(|(b, x)| *b = *x != 0.0),
        )
        .vector(N, "saturated", "")
        .kind(Kind::Flag)
        .doc("", "whether the command exceeded the joint's torque limit"),
    ]
}

const fn topic(
    name: &'static str,
    title: &'static str,
    description: &'static str,
    joints: &'static [&'static str],
) -> Topic {
    Topic { name, title, description, joint_names: Some(joints) }
}

/// Joint angles and rates, once per control period.
pub const TOPIC_JOINT_STATE: &str = "/joint_state";
/// The gait reference, once per control period.
pub const TOPIC_REFERENCE: &str = "/reference";
/// Applied joint torques and saturation flags, once per control period.
pub const TOPIC_TORQUE: &str = "/torque";
/// Whole-robot centre of mass in the world frame, once per control period.
pub const TOPIC_COM: &str = "/com";
/// Ground reaction on the stance foot and centre of pressure, once per control period.
pub const TOPIC_GROUND_REACTION: &str = "/ground_reaction";
/// One message per touchdown.
pub const TOPIC_EVENTS: &str = "/events";
/// One message at the end of the run.
pub const TOPIC_SUMMARY: &str = "/summary";
pub const TOPIC_LATERAL_JOINT_STATE: &str = "/lateral/joint_state";
pub const TOPIC_LATERAL_REFERENCE: &str = "/lateral/reference";
pub const TOPIC_LATERAL_TORQUE: &str = "/lateral/torque";
/// The support polygon, the whole-robot COM over it and the decoupling error.
pub const TOPIC_SUPPORT: &str = "/support";
pub const TOPIC_SWING_FOOT: &str = "/swing_foot";
pub const TOPIC_LATERAL_SUMMARY: &str = "/lateral/summary";

/// The walking plane's own per-sample topics.
const CONTACT_TOPICS: &[Topic] = &[
    topic(
        TOPIC_COM,
        "icub_walk.Com",
        "Whole-robot centre of mass in the world frame (origin: the first stance ankle; x forward, z up)",
        &JOINT_NAMES,
    ),
    topic(
        TOPIC_GROUND_REACTION,
        "icub_walk.GroundReaction",
        "Ground reaction force on the stance foot (zero in pinned runs)",
        &JOINT_NAMES,
    ),
];

/// The frontal plane's own per-sample topics.
const SUPPORT_TOPICS: &[Topic] = &[
    topic(
        TOPIC_SUPPORT,
        "icub_walk.Support",
        "Whole-robot COM over the support polygon (stance sole, or both soles' hull in double support)",
        &LATERAL_JOINT_NAMES,
    ),
    topic(
        TOPIC_SWING_FOOT,
        "icub_walk.SwingFoot",
        "Swing foot angles from level and the swing-ankle loop torques",
        &LATERAL_JOINT_NAMES,
    ),
];

impl PlaneRecord<6> for Contact {
    const NAMES: PlaneNames = PlaneNames {
        record: "sample",
        joint_names: &JOINT_NAMES,
        joint_state: topic(
            TOPIC_JOINT_STATE,
            "icub_walk.JointState",
            "Relative joint angles and rates (docs/conventions.md, the sagittal model), current stance-leg labelling",
            &JOINT_NAMES,
        ),
        reference: topic(
            TOPIC_REFERENCE,
            "icub_walk.Reference",
            "The gait reference the controller tracks",
            &JOINT_NAMES,
        ),
        torque: topic(
            TOPIC_TORQUE,
            "icub_walk.Torque",
            "Joint torques applied to the plant (after clipping at the limits)",
            &JOINT_NAMES,
        ),
        plane_topics: CONTACT_TOPICS,
        angle: "q",
        rate: "qd",
        angle_ref: "q_ref",
        rate_ref: "qd_ref",
        accel_ref: "qdd_ref",
        angle_key: "q_rad",
        rate_key: "qd_rad_s",
        angle_ref_key: "q_ref_rad",
        rate_ref_key: "qd_ref_rad_s",
        accel_ref_key: "qdd_ref_rad_s2",
        step_doc: "index of the current step (0-based; increments at each touchdown)",
        named_joints: true,
    };

    fn state_fields() -> Vec<Field<Sample<6, Contact>>> {
        let new = Field::<Sample<6, Contact>>::new;
        let t_step = new(
            "t_step",
            Topics::One(TOPIC_JOINT_STATE),
            "t_step_s",
            |s: &Sample<6, Contact>, o| o[0] = s.plane.t_step_s,
            |s, v| s.plane.t_step_s = v[0],
        );
        vec![t_step.doc("s", "time since the current step began")]
    }

    fn plane_fields() -> Vec<Field<Sample<6, Contact>>> {
        let new = Field::<Sample<6, Contact>>::new;
        let (com, ground) = (Topics::One(TOPIC_COM), Topics::One(TOPIC_GROUND_REACTION));
        vec![
            new(
                "com",
                com,
                "",
                |s: &Sample<6, Contact>, o| o.copy_from_slice(s.plane.com_world_m.as_slice()),
                |s, v| s.plane.com_world_m.copy_from_slice(v),
            )
            .json(Json::Keys(&["x_m", "z_m"]))
            .columns(Shape::Vector(2), &["com_x_m", "com_z_m"])
            .doc("m", "whole-robot COM [x, z], world frame"),
            new(
                "ground_reaction",
                ground,
                "",
                |s, o| o.copy_from_slice(s.plane.ground_reaction_n.as_slice()),
                |s, v| s.plane.ground_reaction_n.copy_from_slice(v),
            )
            .json(Json::Keys(&["fx_n", "fz_n"]))
            .columns(Shape::Vector(2), &["grf_x_n", "grf_z_n"])
            .doc("N", "ground force on the stance foot [tangential x, normal z]"),
            new(
                "cop",
                ground,
                "cop_m",
                |s, o| o[0] = s.plane.cop_m.unwrap_or(f64::NAN),
                |s, v| s.plane.cop_m = (!v[0].is_nan()).then_some(v[0]),
            )
            .kind(Kind::Optional)
            .doc("m", "centre of pressure forward of the stance ankle; absent if the foot is not loaded"),
            new(
                "stance_ankle_x",
                com,
                "stance_ankle_x_m",
                |s, o| o[0] = s.plane.stance_ankle_x_m,
                |s, v| s.plane.stance_ankle_x_m = v[0],
            )
            .doc("m", "world x of the current stance ankle"),
        ]
    }
}

impl PlaneRecord<4> for Support {
    const NAMES: PlaneNames = PlaneNames {
        record: "lateral",
        joint_names: &LATERAL_JOINT_NAMES,
        joint_state: topic(
            TOPIC_LATERAL_JOINT_STATE,
            "icub_walk.LateralJointState",
            "Lateral roll angles and rates (docs/conventions.md, the frontal-plane model), current lateral labelling",
            &LATERAL_JOINT_NAMES,
        ),
        reference: topic(
            TOPIC_LATERAL_REFERENCE,
            "icub_walk.LateralReference",
            "The lateral weight-shift reference",
            &LATERAL_JOINT_NAMES,
        ),
        torque: topic(
            TOPIC_LATERAL_TORQUE,
            "icub_walk.LateralTorque",
            "Applied lateral joint torques (after clipping) and clipping flags",
            &LATERAL_JOINT_NAMES,
        ),
        plane_topics: SUPPORT_TOPICS,
        angle: "phi",
        rate: "phid",
        angle_ref: "phi_ref",
        rate_ref: "phid_ref",
        accel_ref: "phidd_ref",
        angle_key: "phi_rad",
        rate_key: "phid_rad_s",
        angle_ref_key: "phi_ref_rad",
        rate_ref_key: "phid_ref_rad_s",
        accel_ref_key: "phidd_ref_rad_s2",
        step_doc: "lateral relabellings so far (the lateral stance leg changes in mid double support)",
        named_joints: false,
    };

    fn state_fields() -> Vec<Field<Sample<4, Support>>> {
        vec![]
    }

    fn plane_fields() -> Vec<Field<Sample<4, Support>>> {
        let mut fields = support_fields();
        fields.extend(swing_foot_fields());
        fields
    }
}

/// The frontal plane's `/support` fields: the feet, the COM over them, the margins, the decoupling.
fn support_fields() -> Vec<Field<Sample<4, Support>>> {
    let new = Field::<Sample<4, Support>>::new;
    let t = Topics::One(TOPIC_SUPPORT);
    vec![
        new(
            "double_support",
            t,
            "double_support",
            |s: &Sample<4, Support>, o| o[0] = s.plane.double_support as u8 as f64,
            |s, v| s.plane.double_support = v[0] != 0.0,
        )
        .kind(Kind::Flag)
        .doc("", "both feet on the ground"),
        new(
            "feet",
            t,
            "feet_m",
            |s, o| o.copy_from_slice(s.plane.feet_m.as_flattened()),
            |s, v| s.plane.feet_m.as_flattened_mut().copy_from_slice(v),
        )
        .columns(Shape::Matrix(2, 2), &["foot0_x_m", "foot0_y_m", "foot1_x_m", "foot1_y_m"])
        .doc("m", "world (x, y) of the two ankles; foot 0 is the first stance foot"),
        new(
            "com",
            t,
            "com_m",
            |s, o| o.copy_from_slice(&s.plane.com_world_m),
            |s, v| s.plane.com_world_m.copy_from_slice(v),
        )
        .json(Json::Object("com_m", &["x", "y", "z"]))
        .columns(Shape::Vector(3), &["com_x_m", "com_y_m", "com_z_m"])
        .doc("m", "whole-robot COM in the world: x from the sagittal plane, y and z from the lateral one"),
        new("margin_x", t, "margin_x_m", |s, o| o[0] = s.plane.margin_x_m, |s, v| s.plane.margin_x_m = v[0])
            .doc("m", "distance to the support polygon's x extent (positive inside)"),
        new("margin_y", t, "margin_y_m", |s, o| o[0] = s.plane.margin_y_m, |s, v| s.plane.margin_y_m = v[0])
            .doc("m", "distance to the support polygon's y extent (positive inside)"),
        new("margin", t, "margin_m", |s, o| o[0] = s.plane.margin_m, |s, v| s.plane.margin_m = v[0])
            .doc("m", "signed distance of the COM to the support polygon (positive inside)"),
        new(
            "leg_shortening",
            t,
            "leg_shortening_m",
            |s, o| o.copy_from_slice(&s.plane.leg_shortening_m),
            |s, v| s.plane.leg_shortening_m.copy_from_slice(v),
        )
        .columns(Shape::Vector(2), &["leg_shortening_stance_m", "leg_shortening_swing_m"])
        .doc("m", "lateral leg length minus the sagittal vertical extent, stance and swing leg"),
    ]
}

/// The frontal plane's `/swing_foot` fields: the swing foot's angles from level and its loops' torques.
fn swing_foot_fields() -> Vec<Field<Sample<4, Support>>> {
    let new = Field::<Sample<4, Support>>::new;
    let t = Topics::One(TOPIC_SWING_FOOT);
    vec![
        new(
            "foot_pitch",
            t,
            "pitch_rad",
            |s: &Sample<4, Support>, o| o[0] = s.plane.foot_pitch_rad,
            |s, v| s.plane.foot_pitch_rad = v[0],
        )
        .csv(Csv::Name("foot_pitch_rad"))
        .doc("rad", "swing foot pitch from level"),
        new("foot_roll", t, "roll_rad", |s, o| o[0] = s.plane.foot_roll_rad, |s, v| s.plane.foot_roll_rad = v[0])
            .csv(Csv::Name("foot_roll_rad"))
            .doc("rad", "swing foot roll from level"),
        new(
            "ankle_torque",
            t,
            "",
            |s, o| o.copy_from_slice(&[s.plane.ankle_pitch_torque_nm, s.plane.ankle_roll_torque_nm]),
            |s, v| (s.plane.ankle_pitch_torque_nm, s.plane.ankle_roll_torque_nm) = (v[0], v[1]),
        )
        .json(Json::Keys(&["pitch_torque_nm", "roll_torque_nm"]))
        .columns(Shape::Vector(2), &["ankle_pitch_torque_nm", "ankle_roll_torque_nm"])
        .doc("N m", "swing-ankle loop torques [pitch, roll]"),
    ]
}

/// The impact validities as written in logs, in [`ImpactValidity`] order.
pub const VALIDITY_NAMES: &[&str] = &["valid", "pulls", "slips", "no_lift_off"];

const VALIDITIES: [ImpactValidity; 4] =
    [ImpactValidity::Valid, ImpactValidity::Pulls, ImpactValidity::Slips, ImpactValidity::NoLiftOff];

/// The index of `v` in [`VALIDITY_NAMES`].
pub fn validity_index(v: ImpactValidity) -> usize {
    VALIDITIES.iter().position(|x| *x == v).expect("every validity is listed")
}

/// The validity at `index` of [`VALIDITY_NAMES`], if any.
pub fn validity_at(index: usize) -> Option<ImpactValidity> {
    VALIDITIES.get(index).copied()
}

/// The table of the touchdowns.
pub fn impact_table() -> Table<ImpactEvent> {
    let mut fields = impact_state_fields();
    fields.extend(impact_outcome_fields());
    fields.extend(impact_after_fields());
    let events = Topic {
        name: TOPIC_EVENTS,
        title: "icub_walk.Impact",
        description: "A touchdown of the swing foot: impact map and relabelling (report section 6)",
        joint_names: None,
    };
    Table { record: "impact", topics: vec![events], fields, named_joints: None }
}

const EVENTS: Topics = Topics::One(TOPIC_EVENTS);

/// When and where the foot landed, and the states either side of the impact.
fn impact_state_fields() -> Vec<Field<ImpactEvent>> {
    let new = Field::<ImpactEvent>::new;
    vec![
        new("t", EVENTS, "t_s", |e: &ImpactEvent, o| o[0] = e.t_s, |e, v| e.t_s = v[0])
            .doc("s", "touchdown time, located to within the event tolerance"),
        new("step", EVENTS, "step", |e, o| o[0] = e.step as f64, |e, v| e.step = v[0] as usize)
            .kind(Kind::Count)
            .doc("", "the step this touchdown ended (0-based)"),
        new(
            "impulse",
            EVENTS,
            "",
            |e, o| o.copy_from_slice(e.impulse_ns.as_slice()),
            |e, v| e.impulse_ns.copy_from_slice(v),
        )
        .json(Json::Keys(&["impulse_x_ns", "impulse_z_ns"]))
        .columns(Shape::Vector(2), &["impulse_x_ns", "impulse_z_ns"])
        .doc("N s", "impulse of the ground on the landing foot [x, z]"),
        new("step_length", EVENTS, "step_length_m", |e, o| o[0] = e.step_length_m, |e, v| e.step_length_m = v[0])
            .doc("m", "landing ankle forward of the old stance ankle"),
        new(
            "q_minus",
            EVENTS,
            "q_minus_rad",
            |e, o| o.copy_from_slice(e.q_minus.as_slice()),
            |e, v| e.q_minus.copy_from_slice(v),
        )
        .vector(6, "q_minus", "_rad")
        .doc("rad", "joint angles just before the impact"),
        new(
            "qd_minus",
            EVENTS,
            "qd_minus_rad_s",
            |e, o| o.copy_from_slice(e.qd_minus.as_slice()),
            |e, v| e.qd_minus.copy_from_slice(v),
        )
        .vector(6, "qd_minus", "_rad_s")
        .doc("rad/s", "joint rates just before the impact"),
        new(
            "q_plus",
            EVENTS,
            "q_plus_rad",
            |e, o| o.copy_from_slice(e.q_plus.as_slice()),
            |e, v| e.q_plus.copy_from_slice(v),
        )
        .vector(6, "q_plus", "_rad")
        .doc("rad", "joint angles after the impact, relabelled to the new stance leg"),
        new(
            "qd_plus",
            EVENTS,
            "qd_plus_rad_s",
            |e, o| o.copy_from_slice(e.qd_plus.as_slice()),
            |e, v| e.qd_plus.copy_from_slice(v),
        )
        .vector(6, "qd_plus", "_rad_s")
        .doc("rad/s", "joint rates after the impact, relabelled"),
    ]
}

/// Whether the impact is valid, and its energies (with two values the others derive).
fn impact_outcome_fields() -> Vec<Field<ImpactEvent>> {
    let new = Field::<ImpactEvent>::new;
    vec![
        new(
            "validity",
            EVENTS,
            "validity",
            |e: &ImpactEvent, o| o[0] = validity_index(e.validity) as f64,
            |e, v| e.validity = validity_at(v[0] as usize).unwrap_or(ImpactValidity::Valid),
        )
        .kind(Kind::Choice(VALIDITY_NAMES))
        .doc("", "valid, or why not: the vertical impulse pulls, the foot slips, the rear foot does not lift off"),
        new("valid", EVENTS, "valid", |e, o| o[0] = (e.validity == ImpactValidity::Valid) as u8 as f64, |_, _| {})
            .kind(Kind::Flag)
            .csv(Csv::Skip)
            .doc("", "validity == valid"),
        new(
            "kinetic_before_j",
            EVENTS,
            "kinetic_before_j",
            |e, o| o[0] = e.kinetic_before_j,
            |e, v| e.kinetic_before_j = v[0],
        )
        .doc("J", "kinetic energy before the impact"),
        new(
            "kinetic_after_j",
            EVENTS,
            "kinetic_after_j",
            |e, o| o[0] = e.kinetic_after_j,
            |e, v| e.kinetic_after_j = v[0],
        )
        .doc("J", "kinetic energy after the impact"),
        new(
            "kinetic_lost_j",
            EVENTS,
            "kinetic_lost_j",
            |e, o| o[0] = e.kinetic_before_j - e.kinetic_after_j,
            |_, _| {},
        )
        .csv(Csv::Skip)
        .doc("J", "kinetic energy lost in the impact"),
    ]
}

/// What the closed loop did at the touchdown: the torque held after it and the
/// reference its controller was given there.
fn impact_after_fields() -> Vec<Field<ImpactEvent>> {
    let new = Field::<ImpactEvent>::new;
    vec![
        new(
            "tau_after",
            EVENTS,
            "tau_after_nm",
            |e: &ImpactEvent, o| o.copy_from_slice(e.tau_after_nm.as_slice()),
            |e, v| e.tau_after_nm.copy_from_slice(v),
        )
        .vector(6, "tau_after", "_nm")
        .kind(Kind::Optional)
        .doc("N m", "torque held for the rest of the period after the touchdown (null if the run ended there)"),
        new(
            "q_ref_after",
            EVENTS,
            "q_ref_after_rad",
            |e, o| o.copy_from_slice(e.q_ref_after_rad.as_slice()),
            |e, v| e.q_ref_after_rad.copy_from_slice(v),
        )
        .vector(6, "q_ref_after", "_rad")
        .kind(Kind::Optional)
        .doc(
            "rad",
            "reference angles given to the controller at the touchdown (the new step's start; null if not sampled)",
        ),
        new(
            "qd_ref_after",
            EVENTS,
            "qd_ref_after_rad_s",
            |e, o| o.copy_from_slice(e.qd_ref_after_rad_s.as_slice()),
            |e, v| e.qd_ref_after_rad_s.copy_from_slice(v),
        )
        .vector(6, "qd_ref_after", "_rad_s")
        .kind(Kind::Optional)
        .doc("rad/s", "reference rates given to the controller at the touchdown"),
        new(
            "qdd_ref_after",
            EVENTS,
            "qdd_ref_after_rad_s2",
            |e, o| o.copy_from_slice(e.qdd_ref_after_rad_s2.as_slice()),
            |e, v| e.qdd_ref_after_rad_s2.copy_from_slice(v),
        )
        .vector(6, "qdd_ref_after", "_rad_s2")
        .kind(Kind::Optional)
        .doc("rad/s^2", "reference accelerations given to the controller at the touchdown"),
    ]
}
