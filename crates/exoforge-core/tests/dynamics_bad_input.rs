//! Bad input to the model builder and the kinematics/dynamics entry points: every one gives an
//! error naming the value and the allowed range (the `Result` entry points), or a panic with
//! the documented contract's message (the hot-path functions without `Result`) — never a
//! silently ignored input, a NaN result or an index panic.

use exoforge_core::dynamics::{
    check_external_forces, crba, crba_on_transforms, forward_dynamics, kinetic_energy, rnea,
    DynamicsError, ExternalForce,
};
use exoforge_core::kinematics::{center_of_mass, forward_kinematics, frame_transform};
use exoforge_core::model::{Joint, JointLimits, Model, ModelBuilder, ModelError};
use exoforge_core::spatial::{rpy, Mat3, SpatialInertia, Transform, Vec3};
use exoforge_core::Workspace;

fn link(mass_kg: f64) -> SpatialInertia {
    SpatialInertia::from_com(
        mass_kg,
        Vec3::new(0.2, 0.0, 0.0),
        Mat3::from_diagonal(&Vec3::new(0.01, 0.02, 0.02)),
    )
}

/// Two links about ±z: the planar fast path (`planar` true) or the same model forced 3D.
fn arm(planar: bool) -> Model {
    let mut b = ModelBuilder::new("arm", Vec3::new(0.0, -9.81, 0.0));
    let upper = b
        .add_body(
            "upper",
            None,
            Joint::revolute("shoulder", Vec3::z()),
            Transform::identity(),
            link(2.0),
        )
        .unwrap();
    b.add_body(
        "lower",
        Some(upper),
        Joint::revolute("elbow", Vec3::z()),
        Transform::from_translation(Vec3::new(0.4, 0.0, 0.0)),
        link(1.0),
    )
    .unwrap();
    b.planar_fast_path(planar).build()
}

/// Three links, the middle one about x: never planar.
fn spatial_arm() -> Model {
    let mut b = ModelBuilder::new("spatial", Vec3::new(0.0, 0.0, -9.81));
    let mut parent = None;
    for (i, axis) in [Vec3::z(), Vec3::x(), Vec3::y()].into_iter().enumerate() {
        parent = Some(
            b.add_body(
                format!("b{i}"),
                parent,
                Joint::revolute(format!("j{i}"), axis),
                Transform::from_translation(Vec3::new(0.3, 0.0, 0.0)),
                link(1.0),
            )
            .unwrap(),
        );
    }
    b.build()
}

fn force_on(body: usize) -> ExternalForce {
    ExternalForce {
        body,
        point_m: Vec3::new(0.5, 0.1, 0.0),
        force_n: Vec3::new(0.0, -20.0, 0.0),
        moment_nm: Vec3::zeros(),
    }
}

fn builder() -> ModelBuilder {
    ModelBuilder::new("t", Vec3::new(0.0, 0.0, -9.81))
}

// ---- model building -------------------------------------------------------------------------

#[test]
fn duplicate_name_message_states_the_two_namespaces() {
    let mut b = builder();
    let j = || Joint::revolute("a", Vec3::z());
    // A body and a joint may share a name (URDF: links and joints are separate namespaces).
    b.add_body("a", None, j(), Transform::identity(), link(1.0))
        .unwrap();
    let err = b
        .add_body("b", None, j(), Transform::identity(), link(1.0))
        .unwrap_err();
    assert_eq!(err, ModelError::DuplicateName("a".into()));
    assert_eq!(
        err.to_string(),
        "duplicate name 'a': body and frame names must be unique among bodies and frames, \
         joint names among joints"
    );
    let err = b
        .add_fixed("a", Some(0), Transform::identity(), link(0.5))
        .unwrap_err();
    assert_eq!(err, ModelError::DuplicateName("a".into()));
}

#[test]
fn bad_armature_is_reported_as_an_armature() {
    let joint = Joint::revolute("knee", Vec3::z()).with_armature(-0.5);
    let err = builder()
        .add_body("shank", None, joint, Transform::identity(), link(1.0))
        .unwrap_err();
    assert_eq!(
        err,
        ModelError::BadInertia {
            name: "knee".into(),
            reason: "joint armature -0.5 (kg·m² or kg); allowed: finite and ≥ 0".into(),
        }
    );
}

#[test]
fn a_massless_inertia_with_a_first_moment_is_rejected() {
    let inertia = SpatialInertia {
        mass_kg: 0.0,
        first_moment_kgm: Vec3::new(0.0, 0.5, 0.0),
        inertia_origin_kgm2: Mat3::identity() * 0.01,
    };
    let expected = ModelError::BadInertia {
        name: "a".into(),
        reason: "first moment (0, 0.5, 0) kg·m with mass 0 kg; allowed: 0 when massless".into(),
    };
    let joint = Joint::revolute("j", Vec3::z());
    let err = builder()
        .add_body("a", None, joint, Transform::identity(), inertia)
        .unwrap_err();
    assert_eq!(err, expected);
    let err = builder()
        .add_fixed("a", None, Transform::identity(), inertia)
        .unwrap_err();
    assert_eq!(err, expected);
    // Massless and without a first moment is fine (a frame-only link).
    let massless = SpatialInertia {
        first_moment_kgm: Vec3::zeros(),
        ..inertia
    };
    assert!(builder()
        .add_fixed("a", None, Transform::identity(), massless)
        .is_ok());
}

#[test]
fn non_finite_gravity_is_rejected_at_the_first_body() {
    let mut b = ModelBuilder::new("t", Vec3::new(0.0, f64::NAN, -9.81));
    let err = b
        .add_body(
            "a",
            None,
            Joint::revolute("j", Vec3::z()),
            Transform::identity(),
            link(1.0),
        )
        .unwrap_err();
    match err {
        ModelError::BadGravity { gravity_mps2 } => {
            assert_eq!(gravity_mps2[0], 0.0);
            assert!(gravity_mps2[1].is_nan());
            assert_eq!(gravity_mps2[2], -9.81);
        }
        other => panic!("expected BadGravity, got {other:?}"),
    }
}

#[test]
fn placement_must_be_a_finite_proper_rotation() {
    let add =
        |x: Transform| builder().add_body("a", None, Joint::revolute("j", Vec3::z()), x, link(1.0));
    let reason = |r: Result<usize, ModelError>| match r.unwrap_err() {
        ModelError::BadPlacement { name, reason } => {
            assert_eq!(name, "a");
            reason
        }
        other => panic!("expected BadPlacement, got {other:?}"),
    };
    let infinite = Transform::from_translation(Vec3::new(0.0, f64::INFINITY, 0.0));
    assert_eq!(reason(add(infinite)), "non-finite entry inf");
    // A scaled rotation: EᵀE = 1.21 · 1.
    let scaled = Transform::from_pose(rpy(0.1, 0.2, 0.3) * 1.1, Vec3::zeros());
    let r = reason(add(scaled));
    assert!(
        r.starts_with("rotation is not orthonormal: max |EᵀE − 1| = 2.1"),
        "{r}"
    );
    let mirror = Transform::from_pose(
        Mat3::from_diagonal(&Vec3::new(1.0, 1.0, -1.0)),
        Vec3::zeros(),
    );
    assert_eq!(
        reason(add(mirror)),
        "rotation has determinant -1 (a reflection); allowed: +1"
    );
    // A proper rotation from rpy passes.
    assert!(add(Transform::from_pose(rpy(0.3, -1.2, 2.9), Vec3::x())).is_ok());
}

#[test]
fn joint_limits_are_checked() {
    let add = |limits: JointLimits| {
        let joint = Joint::prismatic("slide", Vec3::x()).with_limits(limits);
        builder().add_body("a", None, joint, Transform::identity(), link(1.0))
    };
    let bad = |reason: &str| ModelError::BadLimits {
        joint: "slide".into(),
        reason: reason.into(),
    };
    let range = |lower, upper| JointLimits {
        lower: Some(lower),
        upper: Some(upper),
        ..Default::default()
    };
    assert_eq!(
        add(range(0.3, -0.2)).unwrap_err(),
        bad("lower limit 0.3 is above upper limit -0.2; allowed: lower ≤ upper")
    );
    assert_eq!(
        add(range(f64::NAN, 1.0)).unwrap_err(),
        bad("lower limit is NaN")
    );
    let effort = JointLimits {
        effort: Some(-5.0),
        ..Default::default()
    };
    assert_eq!(
        add(effort).unwrap_err(),
        bad("effort limit -5 is negative; allowed: ≥ 0")
    );
    let velocity = JointLimits {
        velocity: Some(f64::NAN),
        ..Default::default()
    };
    assert_eq!(add(velocity).unwrap_err(), bad("velocity limit is NaN"));
    // Equal bounds, infinite bounds and zero rates are allowed.
    assert!(add(range(0.1, 0.1)).is_ok());
    assert!(add(range(f64::NEG_INFINITY, f64::INFINITY)).is_ok());
    let zero = JointLimits {
        effort: Some(0.0),
        velocity: Some(0.0),
        ..Default::default()
    };
    assert!(add(zero).is_ok());
}

#[test]
fn a_large_finite_axis_is_normalised_not_rejected() {
    let mut b = builder();
    let joint = Joint::revolute("j", Vec3::new(0.0, 3e200, 4e200));
    b.add_body("a", None, joint, Transform::identity(), link(1.0))
        .unwrap();
    let axis = b.model().bodies()[0].joint.axis;
    assert!((axis - Vec3::new(0.0, 0.6, 0.8)).norm() < 1e-15, "{axis:?}");
    let err = builder()
        .add_body(
            "a",
            None,
            Joint::revolute("j", Vec3::new(f64::INFINITY, 0.0, 0.0)),
            Transform::identity(),
            link(1.0),
        )
        .unwrap_err();
    assert_eq!(
        err,
        ModelError::BadAxis {
            joint: "j".into(),
            axis: [f64::INFINITY, 0.0, 0.0]
        }
    );
    assert_eq!(
        err.to_string(),
        "joint 'j': axis (inf, 0, 0); allowed: finite with norm ≥ 1e-12"
    );
    let tiny = Joint::revolute("j", Vec3::new(0.0, 0.0, 1e-13));
    let err = builder()
        .add_body("a", None, tiny, Transform::identity(), link(1.0))
        .unwrap_err();
    assert_eq!(
        err,
        ModelError::BadAxis {
            joint: "j".into(),
            axis: [0.0, 0.0, 1e-13]
        }
    );
}

// ---- forward dynamics: every bad input is an error ------------------------------------------

#[test]
fn forward_dynamics_reports_wrong_lengths() {
    for model in [arm(true), spatial_arm()] {
        let n = model.dof();
        let mut ws = Workspace::new(&model);
        let (ok, short, long) = (vec![0.1; n], vec![0.1; n - 1], vec![0.1; n + 1]);
        let cases = [
            ([&short, &ok, &ok], "q", n - 1),
            ([&ok, &long, &ok], "q̇", n + 1),
            ([&ok, &ok, &short], "τ", n - 1),
        ];
        for ([q, qd, tau], what, given) in cases {
            let err = forward_dynamics(&model, &mut ws, q, qd, tau, &[]).unwrap_err();
            assert_eq!(
                err,
                DynamicsError::WrongLength {
                    what,
                    expected: n,
                    given
                }
            );
        }
        assert!(forward_dynamics(&model, &mut ws, &ok, &ok, &ok, &[]).is_ok());
    }
}

#[test]
fn forward_dynamics_rejects_an_external_force_on_an_unknown_body() {
    for model in [arm(true), arm(false)] {
        let mut ws = Workspace::new(&model);
        let external = [force_on(1), force_on(5)];
        let err = forward_dynamics(
            &model,
            &mut ws,
            &[0.2, 0.3],
            &[0.0; 2],
            &[0.0; 2],
            &external,
        )
        .unwrap_err();
        assert_eq!(
            err,
            DynamicsError::UnknownBody {
                force: 1,
                body: 5,
                count: 2
            }
        );
        assert_eq!(
            err.to_string(),
            "external force 1: body index 5 does not exist; allowed: 0..2 (the model's bodies)"
        );
    }
}

#[test]
fn forward_dynamics_rejects_non_finite_external_forces() {
    let model = spatial_arm();
    let mut ws = Workspace::new(&model);
    let (q, zero) = ([0.1, 0.2, 0.3], [0.0; 3]);
    let mut e = force_on(2);
    e.moment_nm.z = f64::INFINITY;
    let err = forward_dynamics(&model, &mut ws, &q, &zero, &zero, &[force_on(0), e]).unwrap_err();
    assert_eq!(
        err,
        DynamicsError::NonFiniteExternalForce {
            force: 1,
            body: 2,
            field: "moment_nm",
            component: 2,
            value: f64::INFINITY
        }
    );
    for (field, set) in [
        (
            "point_m",
            (|e: &mut ExternalForce| e.point_m.x = f64::NAN) as fn(&mut ExternalForce),
        ),
        ("force_n", |e: &mut ExternalForce| e.force_n.y = f64::NAN),
    ] {
        let mut e = force_on(1);
        set(&mut e);
        let err = forward_dynamics(&model, &mut ws, &q, &zero, &zero, &[e]).unwrap_err();
        match err {
            DynamicsError::NonFiniteExternalForce {
                force: 0,
                body: 1,
                field: f,
                component,
                value,
            } => {
                assert_eq!(f, field);
                assert_eq!(component, if field == "point_m" { 0 } else { 1 });
                assert!(value.is_nan());
            }
            other => panic!("expected NonFiniteExternalForce, got {other:?}"),
        }
    }
    // The same check is public, for rnea callers that read forces from user data.
    assert_eq!(
        check_external_forces(&model, &[force_on(0), force_on(2)]),
        Ok(())
    );
    assert_eq!(
        check_external_forces(&model, &[force_on(3)]),
        Err(DynamicsError::UnknownBody {
            force: 0,
            body: 3,
            count: 3
        })
    );
}

#[test]
fn forward_dynamics_rejects_a_workspace_of_another_model() {
    let (small, big) = (arm(true), spatial_arm());
    let mut ws = Workspace::new(&big);
    let err = forward_dynamics(&small, &mut ws, &[0.0; 2], &[0.0; 2], &[0.0; 2], &[]).unwrap_err();
    assert_eq!(
        err,
        DynamicsError::WorkspaceMismatch {
            workspace_dof: 3,
            workspace_planar: false,
            model_dof: 2,
            model_planar: true
        }
    );
    // Same dof, but without the planar buffers the planar model needs.
    let mut ws = Workspace::new(&arm(false));
    let err =
        forward_dynamics(&arm(true), &mut ws, &[0.0; 2], &[0.0; 2], &[0.0; 2], &[]).unwrap_err();
    assert_eq!(
        err,
        DynamicsError::WorkspaceMismatch {
            workspace_dof: 2,
            workspace_planar: false,
            model_dof: 2,
            model_planar: true
        }
    );
    // A planar workspace serves the 3D model of the same dof (it only has extra buffers).
    let mut ws = Workspace::new(&arm(true));
    assert!(ws.fits(&arm(false)));
    assert!(forward_dynamics(&arm(false), &mut ws, &[0.0; 2], &[0.0; 2], &[0.0; 2], &[]).is_ok());
}

// ---- hot-path functions: the documented panics, with their messages ------------------------

#[test]
#[should_panic(expected = "external force 1: body index 2 does not exist; allowed: 0..2")]
fn rnea_planar_panics_on_an_external_force_on_an_unknown_body() {
    let model = arm(true);
    let mut ws = Workspace::new(&model);
    rnea(
        &model,
        &mut ws,
        &[0.0; 2],
        &[0.0; 2],
        &[0.0; 2],
        &[force_on(0), force_on(2)],
    );
}

#[test]
#[should_panic(expected = "external force 0: body index 7 does not exist; allowed: 0..3")]
fn rnea_3d_panics_on_an_external_force_on_an_unknown_body() {
    let model = spatial_arm();
    let mut ws = Workspace::new(&model);
    rnea(
        &model,
        &mut ws,
        &[0.0; 3],
        &[0.0; 3],
        &[0.0; 3],
        &[force_on(7)],
    );
}

#[test]
#[should_panic(
    expected = "workspace built for 3 dof (planar buffers: false) used with model 'arm' of 2 dof"
)]
fn rnea_panics_on_a_larger_workspace() {
    // Before the check this returned the 3-entry τ buffer for a 2-dof model.
    let mut ws = Workspace::new(&spatial_arm());
    rnea(&arm(false), &mut ws, &[0.0; 2], &[0.0; 2], &[0.0; 2], &[]);
}

#[test]
#[should_panic(
    expected = "workspace built for 2 dof (planar buffers: false) used with model 'arm' of 2 dof (planar fast path: true)"
)]
fn rnea_panics_on_a_workspace_without_planar_buffers() {
    let mut ws = Workspace::new(&arm(false));
    rnea(&arm(true), &mut ws, &[0.0; 2], &[0.0; 2], &[0.0; 2], &[]);
}

#[test]
#[should_panic(expected = "workspace built for 3 dof")]
fn crba_panics_on_a_workspace_of_another_model() {
    let mut ws = Workspace::new(&spatial_arm());
    crba(&arm(false), &mut ws, &[0.0; 2]);
}

#[test]
#[should_panic(expected = "workspace built for 3 dof")]
fn crba_on_transforms_panics_on_a_workspace_of_another_model() {
    let mut ws = Workspace::new(&spatial_arm());
    crba_on_transforms(&arm(false), &mut ws);
}

#[test]
#[should_panic(expected = "workspace built for 3 dof")]
fn forward_kinematics_panics_on_a_workspace_of_another_model() {
    let mut ws = Workspace::new(&spatial_arm());
    forward_kinematics(&arm(false), &mut ws, &[0.0; 2]);
}

#[test]
#[should_panic(expected = "workspace built for 3 dof")]
fn center_of_mass_panics_on_a_workspace_of_another_model() {
    // Before the check this read stale transforms of the other model.
    let ws = Workspace::new(&spatial_arm());
    center_of_mass(&arm(false), &ws);
}

#[test]
#[should_panic(expected = "workspace built for 2 dof")]
fn frame_transform_panics_on_a_workspace_of_another_model() {
    let ws = Workspace::new(&arm(false));
    frame_transform(&spatial_arm(), &ws, "b2");
}

#[test]
#[should_panic(expected = "q̇ has 3 entries, model 2 dof")]
fn kinetic_energy_panics_on_a_wrong_velocity_length() {
    // Before the check a longer q̇ was silently truncated.
    let model = arm(true);
    let mut ws = Workspace::new(&model);
    kinetic_energy(&model, &mut ws, &[0.0; 2], &[1.0; 3]);
}

#[test]
#[should_panic(expected = "q̈ has 1 entries, model 2 dof")]
fn rnea_names_the_wrong_length() {
    let model = arm(true);
    let mut ws = Workspace::new(&model);
    rnea(&model, &mut ws, &[0.0; 2], &[0.0; 2], &[0.0; 1], &[]);
}
