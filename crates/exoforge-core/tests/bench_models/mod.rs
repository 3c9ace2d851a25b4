//! The models of the dynamics bench (`benches/dynamics.rs`), shared with the test that ties them
//! to Pinocchio (`tests/dynamics_bench_models.rs`; URDFs in `tools/pinocchio_check/bench_models/`).

use exoforge_core::model::{Joint, Model, ModelBuilder};
use exoforge_core::spatial::{rpy, Mat3, SpatialInertia, Transform, Vec3};
use std::f64::consts::FRAC_PI_2;

/// Hip, knee and ankle about the medio-lateral axis, pelvis fixed: the shape of the sagittal leg
/// template (thigh 0.43 m / 8 kg, shank 0.43 m / 3.7 kg, foot 1.1 kg).
pub fn sagittal_leg(planar_fast_path: bool) -> Model {
    let mut b = ModelBuilder::new("leg", Vec3::new(0.0, -9.81, 0.0));
    let segment = |m: f64, l: f64| {
        SpatialInertia::from_com(
            m,
            Vec3::new(0.0, -0.43 * l, 0.0),
            Mat3::from_diagonal(&Vec3::new(0.1, 0.02, 0.1)) * m * l * l,
        )
    };
    let hip = b
        .add_body(
            "thigh",
            None,
            Joint::revolute("hip", Vec3::z()),
            Transform::identity(),
            segment(8.0, 0.43),
        )
        .unwrap();
    let knee = b
        .add_body(
            "shank",
            Some(hip),
            Joint::revolute("knee", -Vec3::z()),
            Transform::from_translation(Vec3::new(0.0, -0.43, 0.0)),
            segment(3.7, 0.43),
        )
        .unwrap();
    b.add_body(
        "foot",
        Some(knee),
        Joint::revolute("ankle", Vec3::z()),
        Transform::from_translation(Vec3::new(0.0, -0.43, 0.0)),
        segment(1.1, 0.2),
    )
    .unwrap();
    b.planar_fast_path(planar_fast_path).build()
}

/// A 7-joint serial arm with alternating axes and rotated joint frames (the shape of a
/// Panda/KUKA-type manipulator).
pub fn seven_joint_chain() -> Model {
    let mut b = ModelBuilder::new("chain7", Vec3::new(0.0, 0.0, -9.81));
    let mut parent = None;
    for i in 0..7 {
        let placement = Transform::from_pose(
            rpy(
                if i % 2 == 0 { FRAC_PI_2 } else { -FRAC_PI_2 },
                0.0,
                0.1 * i as f64,
            ),
            Vec3::new(0.0, 0.05, 0.3),
        );
        let inertia = SpatialInertia::from_com(
            3.0 - 0.3 * i as f64,
            Vec3::new(0.01, 0.02, 0.1),
            Mat3::from_diagonal(&Vec3::new(0.02, 0.03, 0.01)),
        );
        parent = Some(
            b.add_body(
                format!("link{i}"),
                parent,
                Joint::revolute(format!("j{i}"), Vec3::z()),
                placement,
                inertia,
            )
            .unwrap(),
        );
    }
    b.build()
}

/// The bench state of an n-joint model: q_i = 0.3 + 0.1 i, q̇_i = −1 + 0.4 i, q̈_i = 2 − 0.7 i
/// (rad, rad/s, rad/s²).
pub fn bench_state(n: usize) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let i = |k: usize| k as f64;
    (
        (0..n).map(|k| 0.3 + 0.1 * i(k)).collect(),
        (0..n).map(|k| -1.0 + 0.4 * i(k)).collect(),
        (0..n).map(|k| 2.0 - 0.7 * i(k)).collect(),
    )
}
