//! ⁱX_λ of a revolute joint about a coordinate axis e_k whose placement X_tree has no rotation
//! (the usual case in human and exoskeleton models: URDF origins without rpy): E is then the
//! rotation by q about e_k — rows and columns i, j = k+1, k+2 (cyclic) hold (c, s; −s, c), row
//! and column k are e_k — and the spatial products need a third of the multiplications
//! (RBDA §2.8 with E sparse). The entries are read from the transform itself, so these are the
//! general products of [`crate::spatial`] with the zero terms left out (equal to round-off).

use crate::spatial::{Force, Motion, SpatialInertia, Transform, Vec3};

/// The axis index k of such a transform, or `None` for a general one (decided once per model).
pub(crate) type AxisIndex = Option<usize>;

/// (c, s) of E: E[(i,i)] = c, E[(i,j)] = s.
#[inline(always)]
fn cos_sin<const I: usize, const J: usize>(x: &Transform) -> (f64, f64) {
    (x.rot[(I, I)], x.rot[(I, J)])
}

/// E v.
#[inline(always)]
fn rotate<const I: usize, const J: usize>(c: f64, s: f64, v: &Vec3) -> Vec3 {
    let mut out = *v;
    out[I] = c * v[I] + s * v[J];
    out[J] = c * v[J] - s * v[I];
    out
}

/// Eᵀ v.
#[inline(always)]
fn rotate_back<const I: usize, const J: usize>(c: f64, s: f64, v: &Vec3) -> Vec3 {
    let mut out = *v;
    out[I] = c * v[I] - s * v[J];
    out[J] = s * v[I] + c * v[J];
    out
}

#[inline(always)]
fn apply_motion_ij<const I: usize, const J: usize>(x: &Transform, m: &Motion) -> Motion {
    let (c, s) = cos_sin::<I, J>(x);
    Motion::new(
        rotate::<I, J>(c, s, &m.angular),
        rotate::<I, J>(c, s, &(m.linear - x.trans.cross(&m.angular))),
    )
}

#[inline(always)]
fn inv_apply_force_ij<const I: usize, const J: usize>(x: &Transform, f: &Force) -> Force {
    let (c, s) = cos_sin::<I, J>(x);
    let lin = rotate_back::<I, J>(c, s, &f.linear);
    Force::new(
        rotate_back::<I, J>(c, s, &f.angular) + x.trans.cross(&lin),
        lin,
    )
}

/// Eᵀ Ī E for the rotation in the (i, j) plane, then the parallel-axis terms of
/// [`SpatialInertia::transformed_to_parent`].
#[inline(always)]
fn inertia_to_parent_ij<const I: usize, const J: usize, const K: usize>(
    x: &Transform,
    inertia: &SpatialInertia,
) -> SpatialInertia {
    let (c, s) = cos_sin::<I, J>(x);
    let a = &inertia.inertia_origin_kgm2;
    let (aii, ajj, aij) = (a[(I, I)], a[(J, J)], a[(I, J)]);
    let (cc, ss, cs) = (c * c, s * s, c * s);
    let mut rot = *a;
    rot[(I, I)] = cc * aii - 2.0 * cs * aij + ss * ajj;
    rot[(J, J)] = ss * aii + 2.0 * cs * aij + cc * ajj;
    let rij = cs * (aii - ajj) + (cc - ss) * aij;
    rot[(I, J)] = rij;
    rot[(J, I)] = rij;
    let rik = c * a[(I, K)] - s * a[(J, K)];
    let rjk = s * a[(I, K)] + c * a[(J, K)];
    rot[(I, K)] = rik;
    rot[(K, I)] = rik;
    rot[(J, K)] = rjk;
    rot[(K, J)] = rjk;
    let h = rotate_back::<I, J>(c, s, &inertia.first_moment_kgm);
    SpatialInertia {
        mass_kg: inertia.mass_kg,
        first_moment_kgm: h,
        inertia_origin_kgm2: rot,
    }
    .translated_to_parent(&x.trans)
}

/// ᴮX_A · m ([`Transform::apply_motion`]).
#[inline(always)]
pub(crate) fn apply_motion(axis: AxisIndex, x: &Transform, m: &Motion) -> Motion {
    match axis {
        Some(0) => apply_motion_ij::<1, 2>(x, m),
        Some(1) => apply_motion_ij::<2, 0>(x, m),
        Some(_) => apply_motion_ij::<0, 1>(x, m),
        None => x.apply_motion(m),
    }
}

/// ᴮX_Aᵀ · f ([`Transform::inv_apply_force`]).
#[inline(always)]
pub(crate) fn inv_apply_force(axis: AxisIndex, x: &Transform, f: &Force) -> Force {
    match axis {
        Some(0) => inv_apply_force_ij::<1, 2>(x, f),
        Some(1) => inv_apply_force_ij::<2, 0>(x, f),
        Some(_) => inv_apply_force_ij::<0, 1>(x, f),
        None => x.inv_apply_force(f),
    }
}

/// ᴮX_Aᵀ I ᴮX_A ([`SpatialInertia::transformed_to_parent`]).
#[inline(always)]
pub(crate) fn inertia_to_parent(
    axis: AxisIndex,
    x: &Transform,
    inertia: &SpatialInertia,
) -> SpatialInertia {
    match axis {
        Some(0) => inertia_to_parent_ij::<1, 2, 0>(x, inertia),
        Some(1) => inertia_to_parent_ij::<2, 0, 1>(x, inertia),
        Some(_) => inertia_to_parent_ij::<0, 1, 2>(x, inertia),
        None => inertia.transformed_to_parent(x),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::Joint;
    use crate::spatial::Mat3;

    #[test]
    fn sparse_products_equal_the_general_ones() {
        let inertia = SpatialInertia::from_com(
            2.5,
            Vec3::new(0.1, -0.2, 0.3),
            Mat3::new(0.05, 0.01, -0.02, 0.01, 0.04, 0.005, -0.02, 0.005, 0.03),
        );
        let m = Motion::new(Vec3::new(0.3, -1.2, 0.7), Vec3::new(-0.4, 0.9, 1.1));
        let f = Force::new(Vec3::new(1.5, 0.2, -0.8), Vec3::new(-2.0, 3.0, 0.6));
        let tree = Transform::from_translation(Vec3::new(0.05, -0.3, 0.2));
        for k in 0..3 {
            for sign in [1.0, -1.0] {
                let mut joint = Joint::revolute("j", Vec3::ith(k, sign));
                joint.aligned_axis = Some((k, sign));
                let x = joint.transform(&tree, 0.7);
                let (a, b) = (apply_motion(Some(k), &x, &m), x.apply_motion(&m));
                assert!((a.angular - b.angular).norm() + (a.linear - b.linear).norm() < 1e-15);
                let (a, b) = (inv_apply_force(Some(k), &x, &f), x.inv_apply_force(&f));
                assert!((a.angular - b.angular).norm() + (a.linear - b.linear).norm() < 1e-15);
                let (a, b) = (
                    inertia_to_parent(Some(k), &x, &inertia),
                    inertia.transformed_to_parent(&x),
                );
                assert!((a.inertia_origin_kgm2 - b.inertia_origin_kgm2).norm() < 1e-15);
                assert!((a.first_moment_kgm - b.first_moment_kgm).norm() < 1e-15);
                assert_eq!(a.mass_kg, b.mass_kg);
            }
        }
    }
}
