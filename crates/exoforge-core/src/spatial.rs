//! 3D spatial (6D) vector algebra in Plücker coordinates, after Featherstone,
//! *Rigid Body Dynamics Algorithms* (RBDA, 2008), ch. 2.
//!
//! Conventions: a spatial vector is stored as (angular, linear). A [`Motion`] is
//! (ω, v) with v the velocity of the body-fixed point at the frame origin; a [`Force`]
//! is (n, f) with n the moment about the frame origin. Everything is f64 and SI.

use nalgebra::{Matrix3, Vector3};
use std::ops::{Add, AddAssign, Mul, Neg, Sub, SubAssign};

/// 3-vector (m, m/s, rad/s, N, N·m … as the context says).
pub type Vec3 = Vector3<f64>;
/// 3×3 matrix (rotation or rotational inertia in kg·m²).
pub type Mat3 = Matrix3<f64>;

/// Spatial motion vector (angular ω in rad/s, linear v in m/s), RBDA §2.2.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Motion {
    /// ω: angular velocity (rad/s; rad/s² in a spatial acceleration).
    pub angular: Vec3,
    /// v: velocity of the body-fixed point at the frame origin (m/s; m/s² in a spatial
    /// acceleration).
    pub linear: Vec3,
}

/// Spatial force vector (moment n in N·m about the frame origin, force f in N), RBDA §2.3.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Force {
    /// n: moment about the frame origin (N·m; kg·m²/s in a spatial momentum I·v).
    pub angular: Vec3,
    /// f: force (N; kg·m/s in a spatial momentum I·v).
    pub linear: Vec3,
}

macro_rules! spatial_vector_ops {
    ($t:ident) => {
        impl $t {
            /// The spatial vector (angular, linear).
            pub const fn new(angular: Vec3, linear: Vec3) -> Self {
                Self { angular, linear }
            }
            /// The zero vector.
            pub fn zero() -> Self {
                Self::default()
            }
        }
        impl Add for $t {
            type Output = Self;
            #[inline]
            fn add(self, o: Self) -> Self {
                Self::new(self.angular + o.angular, self.linear + o.linear)
            }
        }
        impl Sub for $t {
            type Output = Self;
            #[inline]
            fn sub(self, o: Self) -> Self {
                Self::new(self.angular - o.angular, self.linear - o.linear)
            }
        }
        impl AddAssign for $t {
            #[inline]
            fn add_assign(&mut self, o: Self) {
                self.angular += o.angular;
                self.linear += o.linear;
            }
        }
        impl SubAssign for $t {
            #[inline]
            fn sub_assign(&mut self, o: Self) {
                self.angular -= o.angular;
                self.linear -= o.linear;
            }
        }
        impl Mul<f64> for $t {
            type Output = Self;
            #[inline]
            fn mul(self, s: f64) -> Self {
                Self::new(self.angular * s, self.linear * s)
            }
        }
        impl Neg for $t {
            type Output = Self;
            #[inline]
            fn neg(self) -> Self {
                Self::new(-self.angular, -self.linear)
            }
        }
    };
}
spatial_vector_ops!(Motion);
spatial_vector_ops!(Force);

impl Motion {
    /// Motion cross product v × m (RBDA eq. 2.31): (ω×ω_m, ω×v_m + v×ω_m).
    #[inline]
    pub fn cross_motion(&self, m: &Motion) -> Motion {
        Motion::new(
            self.angular.cross(&m.angular),
            self.angular.cross(&m.linear) + self.linear.cross(&m.angular),
        )
    }

    /// Force cross product v ×* f (RBDA eq. 2.32): (ω×n + v×f, ω×f).
    #[inline]
    pub fn cross_force(&self, f: &Force) -> Force {
        Force::new(
            self.angular.cross(&f.angular) + self.linear.cross(&f.linear),
            self.angular.cross(&f.linear),
        )
    }

    /// Scalar product m·f (power, W).
    #[inline]
    pub fn dot(&self, f: &Force) -> f64 {
        self.angular.dot(&f.angular) + self.linear.dot(&f.linear)
    }
}

/// Plücker coordinate transform ᴮX_A from frame A to frame B (RBDA §2.8).
///
/// `rot` is E, which maps coordinates in A to coordinates in B (E = ᴬR_Bᵀ, where the
/// columns of ᴬR_B are B's axes expressed in A); `trans` is r, the origin of B expressed in A.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Transform {
    /// E: rotation from A coordinates to B coordinates (E = ᴬR_Bᵀ).
    pub rot: Mat3,
    /// r: origin of B expressed in A (m).
    pub trans: Vec3,
}

impl Default for Transform {
    fn default() -> Self {
        Self::identity()
    }
}

impl Transform {
    /// The identity transform: E = 1, r = 0.
    pub fn identity() -> Self {
        Self {
            rot: Mat3::identity(),
            trans: Vec3::zeros(),
        }
    }

    /// The transform into a frame B whose pose in A is given by its orientation ᴬR_B
    /// (columns = B's axes in A) and origin position `origin` (in A).
    pub fn from_pose(orientation: Mat3, origin: Vec3) -> Self {
        Self {
            rot: orientation.transpose(),
            trans: origin,
        }
    }

    /// A pure translation: frame B is frame A moved to `origin`.
    pub fn from_translation(origin: Vec3) -> Self {
        Self {
            rot: Mat3::identity(),
            trans: origin,
        }
    }

    /// Orientation of B in A (ᴬR_B = Eᵀ).
    pub fn orientation(&self) -> Mat3 {
        self.rot.transpose()
    }

    /// ᴮX_A · m: (Eω, E(v − r×ω)).
    #[inline]
    pub fn apply_motion(&self, m: &Motion) -> Motion {
        Motion::new(
            self.rot * m.angular,
            self.rot * (m.linear - self.trans.cross(&m.angular)),
        )
    }

    /// ᴮX_A* · f: (E(n − r×f), Ef).
    #[inline]
    pub fn apply_force(&self, f: &Force) -> Force {
        Force::new(
            self.rot * (f.angular - self.trans.cross(&f.linear)),
            self.rot * f.linear,
        )
    }

    /// ᴮX_A⁻¹ · m (B to A): (Eᵀω, Eᵀv + r×Eᵀω).
    #[inline]
    pub fn inv_apply_motion(&self, m: &Motion) -> Motion {
        let w = self.rot.tr_mul(&m.angular);
        Motion::new(w, self.rot.tr_mul(&m.linear) + self.trans.cross(&w))
    }

    /// ᴮX_Aᵀ · f (force from B back to A): (Eᵀn + r×Eᵀf, Eᵀf).
    #[inline]
    pub fn inv_apply_force(&self, f: &Force) -> Force {
        let lin = self.rot.tr_mul(&f.linear);
        Force::new(self.rot.tr_mul(&f.angular) + self.trans.cross(&lin), lin)
    }

    /// Composition ᶜX_A = ᶜX_B · ᴮX_A, where `self` = ᶜX_B and `inner` = ᴮX_A.
    #[inline]
    pub fn compose(&self, inner: &Transform) -> Transform {
        Transform {
            rot: self.rot * inner.rot,
            trans: inner.trans + inner.rot.tr_mul(&self.trans),
        }
    }

    /// ᴬX_B from ᴮX_A.
    pub fn inverse(&self) -> Transform {
        Transform {
            rot: self.rot.transpose(),
            trans: -(self.rot * self.trans),
        }
    }

    /// A point given in B, expressed in A: r + Eᵀp.
    #[inline]
    pub fn point_to_parent(&self, p: &Vec3) -> Vec3 {
        self.trans + self.rot.tr_mul(p)
    }

    /// A point given in A, expressed in B: E(p − r).
    #[inline]
    pub fn point_to_child(&self, p: &Vec3) -> Vec3 {
        self.rot * (p - self.trans)
    }
}

/// Rotation matrix ᴬR_B of angle `angle_rad` about the unit `axis` (Rodrigues' formula):
/// R = I cos θ + sin θ [a×] + (1 − cos θ) a aᵀ.
#[inline]
pub fn axis_angle(axis: &Vec3, angle_rad: f64) -> Mat3 {
    let (s, c) = angle_rad.sin_cos();
    let t = 1.0 - c;
    let (x, y, z) = (axis.x, axis.y, axis.z);
    Mat3::new(
        t * x * x + c,
        t * x * y - s * z,
        t * x * z + s * y,
        t * x * y + s * z,
        t * y * y + c,
        t * y * z - s * x,
        t * x * z - s * y,
        t * y * z + s * x,
        t * z * z + c,
    )
}

/// Rotation from URDF roll-pitch-yaw (fixed axes X, then Y, then Z): R = Rz(y)·Ry(p)·Rx(r).
pub fn rpy(roll: f64, pitch: f64, yaw: f64) -> Mat3 {
    axis_angle(&Vec3::z(), yaw) * axis_angle(&Vec3::y(), pitch) * axis_angle(&Vec3::x(), roll)
}

/// Spatial inertia of a rigid body about the origin of its frame (RBDA §2.13):
/// mass m (kg), first moment h = m·c (kg·m), and rotational inertia Ī about the
/// frame origin (kg·m²), Ī = I_c + m(c·c 1 − c cᵀ).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SpatialInertia {
    /// m: mass (kg).
    pub mass_kg: f64,
    /// h = m·c: first moment of mass about the frame origin (kg·m), c the CoM in this frame.
    pub first_moment_kgm: Vec3,
    /// Ī: rotational inertia about the frame origin, in this frame's axes (kg·m²).
    pub inertia_origin_kgm2: Mat3,
}

impl Default for SpatialInertia {
    fn default() -> Self {
        Self::zero()
    }
}

/// m(p·p 1 − p pᵀ): the inertia of a point mass m at p about the origin.
#[inline]
fn point_mass_inertia(mass: f64, p: &Vec3) -> Mat3 {
    (Mat3::identity() * p.dot(p) - p * p.transpose()) * mass
}

impl SpatialInertia {
    /// The inertia of nothing (m = 0, h = 0, Ī = 0), the neutral element of `+`.
    pub fn zero() -> Self {
        Self {
            mass_kg: 0.0,
            first_moment_kgm: Vec3::zeros(),
            inertia_origin_kgm2: Mat3::zeros(),
        }
    }

    /// From mass, centre of mass `com_m` (in this frame) and the rotational inertia
    /// about the CoM `inertia_com_kgm2` (in this frame's axes).
    pub fn from_com(mass_kg: f64, com_m: Vec3, inertia_com_kgm2: Mat3) -> Self {
        Self {
            mass_kg,
            first_moment_kgm: com_m * mass_kg,
            inertia_origin_kgm2: inertia_com_kgm2 + point_mass_inertia(mass_kg, &com_m),
        }
    }

    /// A point mass at `p`.
    pub fn point_mass(mass_kg: f64, p: Vec3) -> Self {
        Self::from_com(mass_kg, p, Mat3::zeros())
    }

    /// Centre of mass (m); the frame origin for a massless body.
    pub fn com(&self) -> Vec3 {
        if self.mass_kg > 0.0 {
            self.first_moment_kgm / self.mass_kg
        } else {
            Vec3::zeros()
        }
    }

    /// Rotational inertia about the CoM, Ī − m(c·c 1 − c cᵀ).
    pub fn inertia_com(&self) -> Mat3 {
        self.inertia_origin_kgm2 - point_mass_inertia(self.mass_kg, &self.com())
    }

    /// I·v (RBDA eq. 2.63 in (m, h, Ī) form): (Īω + h×v, m v − h×ω).
    #[inline]
    pub fn mul_motion(&self, v: &Motion) -> Force {
        Force::new(
            self.inertia_origin_kgm2 * v.angular + self.first_moment_kgm.cross(&v.linear),
            v.linear * self.mass_kg - self.first_moment_kgm.cross(&v.angular),
        )
    }

    /// Express an inertia given in frame B in frame A: ᴮX_Aᵀ I ᴮX_A, with `x` = ᴮX_A.
    ///
    /// With h' = Eᵀh and Ī' = EᵀĪE: h_A = h' + m r and
    /// Ī_A = Ī' + m(r·r 1 − r rᵀ) + 2(h'·r) 1 − h' rᵀ − r h'ᵀ (parallel-axis theorem
    /// written without dividing by m, so massless bodies pass through). Ī_A is symmetric, so
    /// only its upper triangle is computed (Ī E, then six entries of Eᵀ(Ī E)).
    #[inline(always)]
    pub fn transformed_to_parent(&self, x: &Transform) -> SpatialInertia {
        let e = &x.rot;
        let ie = self.inertia_origin_kgm2 * e;
        let mut inertia = Mat3::zeros();
        for col in 0..3 {
            for row in 0..=col {
                let v = e.column(row).dot(&ie.column(col));
                inertia[(row, col)] = v;
                inertia[(col, row)] = v;
            }
        }
        SpatialInertia {
            mass_kg: self.mass_kg,
            first_moment_kgm: e.tr_mul(&self.first_moment_kgm),
            inertia_origin_kgm2: inertia,
        }
        .translated_to_parent(&x.trans)
    }

    /// The parallel-axis part of [`Self::transformed_to_parent`]: this inertia, with axes
    /// already parallel to A's (h', Ī'), moved to A's origin, B's origin being at `r` in A.
    #[inline(always)]
    pub(crate) fn translated_to_parent(&self, r: &Vec3) -> SpatialInertia {
        let (h, m) = (&self.first_moment_kgm, self.mass_kg);
        let diagonal = m * r.dot(r) + 2.0 * h.dot(r);
        let mut inertia = self.inertia_origin_kgm2;
        for col in 0..3 {
            for row in 0..=col {
                let mut v =
                    inertia[(row, col)] - m * r[row] * r[col] - h[row] * r[col] - r[row] * h[col];
                if row == col {
                    v += diagonal;
                }
                inertia[(row, col)] = v;
                inertia[(col, row)] = v;
            }
        }
        SpatialInertia {
            mass_kg: m,
            first_moment_kgm: h + r * m,
            inertia_origin_kgm2: inertia,
        }
    }
}

impl Add for SpatialInertia {
    type Output = Self;
    fn add(self, o: Self) -> Self {
        Self {
            mass_kg: self.mass_kg + o.mass_kg,
            first_moment_kgm: self.first_moment_kgm + o.first_moment_kgm,
            inertia_origin_kgm2: self.inertia_origin_kgm2 + o.inertia_origin_kgm2,
        }
    }
}

impl AddAssign for SpatialInertia {
    fn add_assign(&mut self, o: Self) {
        *self = *self + o;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: &Vec3, b: &Vec3, tol: f64) -> bool {
        (a - b).norm() <= tol
    }

    fn some_transform() -> Transform {
        Transform::from_pose(rpy(0.3, -0.7, 1.1), Vec3::new(0.2, -0.4, 0.9))
    }

    #[test]
    fn transform_inverse_and_compose_are_consistent() {
        let x = some_transform();
        let m = Motion::new(Vec3::new(1.0, 2.0, -0.5), Vec3::new(-0.3, 0.1, 0.7));
        let back = x.inverse().apply_motion(&x.apply_motion(&m));
        assert!(close(&back.angular, &m.angular, 1e-14) && close(&back.linear, &m.linear, 1e-14));
        let y = Transform::from_pose(rpy(-1.0, 0.2, 0.4), Vec3::new(-0.1, 0.3, 0.05));
        let composed = y.compose(&x).apply_motion(&m);
        let stepwise = y.apply_motion(&x.apply_motion(&m));
        assert!(close(&composed.angular, &stepwise.angular, 1e-14));
        assert!(close(&composed.linear, &stepwise.linear, 1e-14));
        let ia = x.inv_apply_motion(&x.apply_motion(&m));
        assert!(close(&ia.linear, &m.linear, 1e-14));
    }

    #[test]
    fn power_is_invariant_under_transforms() {
        // (X m)·(X* f) = m·f: motion and force transforms are dual (RBDA eq. 2.26).
        let x = some_transform();
        let m = Motion::new(Vec3::new(0.4, -1.0, 2.0), Vec3::new(1.5, 0.2, -0.8));
        let f = Force::new(Vec3::new(-2.0, 0.3, 1.0), Vec3::new(4.0, -1.0, 0.5));
        let p0 = m.dot(&f);
        let p1 = x.apply_motion(&m).dot(&x.apply_force(&f));
        assert!((p0 - p1).abs() < 1e-12);
        let fb = x.inv_apply_force(&x.apply_force(&f));
        assert!(close(&fb.angular, &f.angular, 1e-13) && close(&fb.linear, &f.linear, 1e-13));
    }

    #[test]
    fn point_velocity_from_spatial_velocity() {
        // A body spinning at ω about an axis through p: the body-fixed point at the origin O
        // moves at v_O = ω × (O − p) = −ω × p.
        let w = Vec3::new(0.0, 0.0, 2.0);
        let p = Vec3::new(1.0, 0.0, 0.0);
        let m = Motion::new(w, w.cross(&(Vec3::zeros() - p)));
        // Moved to a frame whose origin is p, the linear part must vanish.
        let at_p = Transform::from_translation(p).apply_motion(&m);
        assert!(at_p.linear.norm() < 1e-15);
    }

    #[test]
    fn inertia_transform_matches_parallel_axis_theorem() {
        let inertia_com = Mat3::new(0.1, 0.01, 0.0, 0.01, 0.2, 0.02, 0.0, 0.02, 0.15);
        let com = Vec3::new(0.05, -0.1, 0.3);
        let body = SpatialInertia::from_com(3.0, com, inertia_com);
        let x = some_transform(); // child B placed in parent A
        let in_parent = body.transformed_to_parent(&x);
        let r = x.orientation();
        let expected = SpatialInertia::from_com(
            3.0,
            x.point_to_parent(&com),
            r * inertia_com * r.transpose(),
        );
        assert!((in_parent.inertia_origin_kgm2 - expected.inertia_origin_kgm2).norm() < 1e-13);
        assert!(close(
            &in_parent.first_moment_kgm,
            &expected.first_moment_kgm,
            1e-14
        ));
        // Kinetic energy is frame-independent: ½ vᵀ I v.
        let v_a = Motion::new(Vec3::new(0.3, 1.0, -0.2), Vec3::new(0.5, 0.0, 1.0));
        let v_b = x.apply_motion(&v_a);
        let e_a = v_a.dot(&in_parent.mul_motion(&v_a));
        let e_b = v_b.dot(&body.mul_motion(&v_b));
        assert!((e_a - e_b).abs() < 1e-12);
        assert!((body.inertia_com() - inertia_com).norm() < 1e-14);
    }

    #[test]
    fn rpy_matches_urdf_order() {
        // URDF: rotate about fixed X by roll, then fixed Y by pitch, then fixed Z by yaw.
        let r = rpy(
            std::f64::consts::FRAC_PI_2,
            0.0,
            std::f64::consts::FRAC_PI_2,
        );
        // x axis → (Rz Rx) x = Rz x = y
        assert!(close(&(r * Vec3::x()), &Vec3::y(), 1e-15));
        // y axis → Rx y = z → Rz z = z
        assert!(close(&(r * Vec3::y()), &Vec3::z(), 1e-15));
    }
}
