//! Closed kinematic chains by state reduction (Otten et al. 2015, §III-B, eqs. 1–11).
//!
//! A parallelogram or four-bar linkage is modelled as the kinematic tree obtained by cutting
//! one joint of the loop, plus linear relations that make the cut joint close: every dependent
//! joint angle is a linear function of the independent ones, q = T q_r + q₀ (eq. 2; q₀ is a
//! constant offset, zero in the paper). Because T is constant, q̇ = T q̇_r and q̈ = T q̈_r
//! (eqs. 4–5), and premultiplying the tree's M(q)q̈ + C(q,q̇)q̇ + G(q) = τ by Tᵀ (eq. 6) gives
//! the reduced dynamics (eqs. 7–11)
//!
//! M_r q̈_r + C_r q̇_r + G_r = τ_r, M_r = TᵀMT, C_r q̇_r = TᵀC(q, Tq̇_r)Tq̇_r, G_r = TᵀG,
//! τ_r = Tᵀτ.
//!
//! The cut joint's constraint force does no work on any motion q̇ = Tq̇_r, so it drops out:
//! the reduction is exact for linear constraints (for a parallelogram it is; a general
//! four-bar is not linear, which is why the paper measures two extra angles to split its elbow
//! mechanism into linear parts). Tᵀ preserves energy: ½q̇ᵀMq̇ = ½q̇_rᵀM_r q̇_r.

use crate::dynamics::{
    crba, crba_on_transforms, gravity_torques, nonlinear_effects, DynamicsError,
};
use crate::model::Model;
use crate::workspace::Workspace;

/// One dependent joint: q_dep = Σ coefficient·q_indep + offset.
#[derive(Clone, Debug, PartialEq)]
pub struct DependentJoint {
    /// The dependent joint's name.
    pub joint: String,
    /// (independent joint name, coefficient).
    pub terms: Vec<(String, f64)>,
    /// The constant offset q₀ of the relation (rad).
    pub offset_rad: f64,
}

/// A [`DependentJoint`] list that does not make a valid reduction.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum ReductionError {
    #[error("dependent joint '{name}': unknown joint; the model has: {allowed}")]
    /// The dependent joint is not in the model.
    UnknownJoint {
        /// The name given.
        name: String,
        /// The model's joints.
        allowed: String,
    },
    /// A term names a joint that is not independent.
    #[error("dependent joint '{dependent}': term joint '{name}' is not an independent joint of the model; independent joints: {allowed}")]
    NotIndependent {
        /// The dependent joint.
        dependent: String,
        /// The term's joint.
        name: String,
        /// The independent joints.
        allowed: String,
    },
    /// The same joint appears twice as dependent.
    #[error("joint '{0}' is declared dependent twice")]
    Duplicate(String),
    /// A coefficient or offset is not finite.
    #[error("dependent joint '{name}': {field} = {}; allowed: a finite number", crate::number::compact(*value))]
    NonFinite {
        /// The dependent joint.
        name: String,
        /// `coefficient` or `offset_rad`.
        field: &'static str,
        /// The value given.
        value: f64,
    },
    /// No joint is left independent.
    #[error("every joint is dependent: at least one independent joint is needed")]
    NoIndependent,
}

/// The map q = T q_r + q₀ between the tree's joint coordinates q (n) and the independent ones
/// q_r (m ≤ n), stored sparse: T has one entry per (joint, independent) pair.
#[derive(Clone, Debug, PartialEq)]
pub struct StateReduction {
    n: usize,
    /// Tree index of each independent coordinate, in model order.
    independent: Vec<usize>,
    names: Vec<String>,
    /// Nonzeros of T: (row = tree joint, column = reduced coordinate, value).
    entries: Vec<(usize, usize, f64)>,
    /// The products of M_r = TᵀHT's lower triangle: (r·m + s, i + j·n, T_ir·T_js) for s ≤ r
    /// (H column-major).
    mass_terms: Vec<(usize, usize, f64)>,
    offset: Vec<f64>,
    identity: bool,
}

impl StateReduction {
    /// No dependent joints: T = I.
    pub fn identity(model: &Model) -> Self {
        let n = model.dof();
        Self {
            n,
            independent: (0..n).collect(),
            names: model.joint_names().map(str::to_string).collect(),
            entries: (0..n).map(|i| (i, i, 1.0)).collect(),
            mass_terms: Vec::new(),
            offset: vec![0.0; n],
            identity: true,
        }
        .with_mass_terms()
    }

    /// The reduction of `model` with the `dependent` joints' linear relations (eq. 2); every other
    /// joint is independent, in model order.
    pub fn new(model: &Model, dependent: &[DependentJoint]) -> Result<Self, ReductionError> {
        if dependent.is_empty() {
            return Ok(Self::identity(model));
        }
        let names: Vec<&str> = model.joint_names().collect();
        let all = names.join(", ");
        let mut is_dependent = vec![false; names.len()];
        for d in dependent {
            let Some(i) = model.joint_index(&d.joint) else {
                return Err(ReductionError::UnknownJoint {
                    name: d.joint.clone(),
                    allowed: all,
                });
            };
            if is_dependent[i] {
                return Err(ReductionError::Duplicate(d.joint.clone()));
            }
            is_dependent[i] = true;
        }
        let independent: Vec<usize> = (0..names.len()).filter(|&i| !is_dependent[i]).collect();
        if independent.is_empty() {
            return Err(ReductionError::NoIndependent);
        }
        let column = |i: usize| independent.iter().position(|&k| k == i);
        let mut entries: Vec<(usize, usize, f64)> = independent
            .iter()
            .enumerate()
            .map(|(r, &i)| (i, r, 1.0))
            .collect();
        let mut offset = vec![0.0; names.len()];
        let indep_names = || {
            independent
                .iter()
                .map(|&i| names[i])
                .collect::<Vec<_>>()
                .join(", ")
        };
        for d in dependent {
            let row = model.joint_index(&d.joint).expect("checked above");
            if !d.offset_rad.is_finite() {
                return Err(ReductionError::NonFinite {
                    name: d.joint.clone(),
                    field: "offset_rad",
                    value: d.offset_rad,
                });
            }
            offset[row] = d.offset_rad;
            for (name, coefficient) in &d.terms {
                let col = model.joint_index(name).and_then(column).ok_or_else(|| {
                    ReductionError::NotIndependent {
                        dependent: d.joint.clone(),
                        name: name.clone(),
                        allowed: indep_names(),
                    }
                })?;
                if !coefficient.is_finite() {
                    return Err(ReductionError::NonFinite {
                        name: d.joint.clone(),
                        field: "coefficient",
                        value: *coefficient,
                    });
                }
                entries.push((row, col, *coefficient));
            }
        }
        entries.sort_by_key(|e| (e.0, e.1));
        Ok(Self {
            n: names.len(),
            names: independent.iter().map(|&i| names[i].to_string()).collect(),
            independent,
            entries,
            mass_terms: Vec::new(),
            offset,
            identity: false,
        }
        .with_mass_terms())
    }

    fn with_mass_terms(mut self) -> Self {
        let (n, m) = (self.n, self.reduced_dof());
        self.mass_terms = self
            .entries
            .iter()
            .flat_map(|&(i, r, a)| {
                self.entries
                    .iter()
                    .filter(move |&&(_, s, _)| s <= r)
                    .map(move |&(j, s, b)| (r * m + s, i + j * n, a * b))
            })
            .collect();
        self
    }

    /// Number of tree joints n.
    pub fn full_dof(&self) -> usize {
        self.n
    }

    /// Number of independent coordinates m.
    pub fn reduced_dof(&self) -> usize {
        self.independent.len()
    }

    /// Whether T = I (no dependent joint).
    pub fn is_identity(&self) -> bool {
        self.identity
    }

    /// Names of the independent joints, in reduced-coordinate order.
    pub fn names(&self) -> &[String] {
        &self.names
    }

    /// Reduced-coordinate index of an independent joint by name.
    pub fn index(&self, name: &str) -> Option<usize> {
        self.names.iter().position(|n| n == name)
    }

    /// Tree index of reduced coordinate r.
    pub fn tree_index(&self, r: usize) -> usize {
        self.independent[r]
    }

    /// The dense T (n×m), for tests and reports.
    pub fn matrix(&self) -> nalgebra::DMatrix<f64> {
        let mut t = nalgebra::DMatrix::zeros(self.n, self.reduced_dof());
        for &(i, r, v) in &self.entries {
            t[(i, r)] += v;
        }
        t
    }

    /// q = T q_r + q₀.
    #[inline]
    pub fn expand(&self, q_r: &[f64], q: &mut [f64]) {
        q.copy_from_slice(&self.offset);
        for &(i, r, v) in &self.entries {
            q[i] += v * q_r[r];
        }
    }

    /// q̇ = T q̇_r.
    #[inline]
    pub fn expand_velocity(&self, qd_r: &[f64], qd: &mut [f64]) {
        qd.fill(0.0);
        for &(i, r, v) in &self.entries {
            qd[i] += v * qd_r[r];
        }
    }

    /// τ_r = Tᵀ τ.
    #[inline]
    pub fn project(&self, tau: &[f64], tau_r: &mut [f64]) {
        tau_r.fill(0.0);
        for &(i, r, v) in &self.entries {
            tau_r[r] += v * tau[i];
        }
    }
}

/// Buffers of the reduced dynamics (allocated once).
#[derive(Clone, Debug)]
pub struct ReducedWorkspace {
    pub(crate) ws: Workspace,
    q: Vec<f64>,
    qd: Vec<f64>,
    tau: Vec<f64>,
    bias_r: Vec<f64>,
    mass_r: Vec<f64>,
}

impl ReducedWorkspace {
    /// Buffers sized for `model` and `reduction`.
    pub fn new(model: &Model, reduction: &StateReduction) -> Self {
        let (n, m) = (reduction.full_dof(), reduction.reduced_dof());
        Self {
            ws: Workspace::new(model),
            q: vec![0.0; n],
            qd: vec![0.0; n],
            tau: vec![0.0; n],
            bias_r: vec![0.0; m],
            mass_r: vec![0.0; m * m],
        }
    }

    /// The full q of the last call.
    pub fn full_q(&self) -> &[f64] {
        &self.q
    }
}

impl StateReduction {
    /// q̈_r = M_r⁻¹ (τ_r − C_r q̇_r − G_r) into `qdd_r` (with T = I, q̈ = H⁻¹(τ − Cq̇ − G), the
    /// core's [`crate::dynamics::forward_dynamics`]):
    /// C q̇ + G = RNEA(q, q̇, 0), H by the CRBA on the RNEA's joint transforms
    /// ([`crba_on_transforms`]), the products with the sparse T, and an in-place Cholesky
    /// factorisation of the m×m M_r.
    pub fn forward_dynamics(
        &self,
        model: &Model,
        rw: &mut ReducedWorkspace,
        q_r: &[f64],
        qd_r: &[f64],
        tau_r: &[f64],
        qdd_r: &mut [f64],
    ) -> Result<(), DynamicsError> {
        self.forward_dynamics_impl(model, rw, q_r, qd_r, tau_r, qdd_r, true)
    }

    /// [`StateReduction::forward_dynamics`] at the q_r of the last call on `rw` (another q̇_r
    /// or τ_r): the RNEA's bias and the substitution with the factor of M_r(q_r) kept from
    /// that call (no CRBA, no factorisation).
    pub fn forward_dynamics_at_last_q(
        &self,
        model: &Model,
        rw: &mut ReducedWorkspace,
        q_r: &[f64],
        qd_r: &[f64],
        tau_r: &[f64],
        qdd_r: &mut [f64],
    ) -> Result<(), DynamicsError> {
        self.forward_dynamics_impl(model, rw, q_r, qd_r, tau_r, qdd_r, false)
    }

    #[allow(clippy::too_many_arguments)]
    fn forward_dynamics_impl(
        &self,
        model: &Model,
        rw: &mut ReducedWorkspace,
        q_r: &[f64],
        qd_r: &[f64],
        tau_r: &[f64],
        qdd_r: &mut [f64],
        factor_mass: bool,
    ) -> Result<(), DynamicsError> {
        let m = self.reduced_dof();
        self.expand(q_r, &mut rw.q);
        self.expand_velocity(qd_r, &mut rw.qd);
        // The sum is finite if every term is (and can overflow only from huge finite terms):
        // the terms are searched only when it is not.
        let sum: f64 = rw.q.iter().chain(&rw.qd).chain(tau_r).sum();
        if !sum.is_finite() {
            if let Some(index) =
                rw.q.iter()
                    .chain(&rw.qd)
                    .chain(tau_r)
                    .position(|v| !v.is_finite())
            {
                return Err(DynamicsError::NonFinite {
                    what: "reduced state or torque",
                    index: index % self.n,
                    value: f64::NAN,
                });
            }
        }
        let bias = nonlinear_effects(model, &mut rw.ws, &rw.q, &rw.qd);
        rw.tau.copy_from_slice(bias);
        self.project(&rw.tau, &mut rw.bias_r);
        for (k, out) in qdd_r.iter_mut().enumerate() {
            *out = tau_r[k] - rw.bias_r[k];
        }
        if factor_mass {
            let h = if model.is_planar() {
                crba(model, &mut rw.ws, &rw.q)
            } else {
                crba_on_transforms(model, &mut rw.ws)
            };
            let h = h.as_slice();
            rw.mass_r.fill(0.0);
            for &(rs, ij, ab) in &self.mass_terms {
                rw.mass_r[rs] += ab * h[ij];
            }
            cholesky_factor(&mut rw.mass_r, m).map_err(|pivot| {
                DynamicsError::SingularMassMatrix {
                    joint: self.names[pivot.0].clone(),
                    pivot: pivot.1,
                }
            })?;
        }
        cholesky_substitute(&rw.mass_r, m, qdd_r);
        Ok(())
    }

    /// Solves M_r x = b in place with the factor of the last
    /// [`StateReduction::forward_dynamics`] on `rw` (its M_r).
    pub fn solve_mass(&self, rw: &ReducedWorkspace, b: &mut [f64]) {
        cholesky_substitute(&rw.mass_r, self.reduced_dof(), b);
    }

    /// G_r(q_r) = Tᵀ G(T q_r + q₀) into `g_r`.
    pub fn gravity(&self, model: &Model, rw: &mut ReducedWorkspace, q_r: &[f64], g_r: &mut [f64]) {
        self.expand(q_r, &mut rw.q);
        let g = gravity_torques(model, &mut rw.ws, &rw.q);
        rw.tau.copy_from_slice(g);
        self.project(&rw.tau, g_r);
    }

    /// Kinetic and potential energy of the tree at (q_r, q̇_r) (J).
    pub fn energy(
        &self,
        model: &Model,
        rw: &mut ReducedWorkspace,
        q_r: &[f64],
        qd_r: &[f64],
    ) -> (f64, f64) {
        self.expand(q_r, &mut rw.q);
        self.expand_velocity(qd_r, &mut rw.qd);
        let t = crate::dynamics::kinetic_energy(model, &mut rw.ws, &rw.q, &rw.qd);
        let v = crate::dynamics::potential_energy(model, &mut rw.ws, &rw.q);
        (t, v)
    }

    /// The reduced mass matrix M_r = TᵀMT (dense, m×m), for tests and reports.
    pub fn mass_matrix(
        &self,
        model: &Model,
        rw: &mut ReducedWorkspace,
        q_r: &[f64],
    ) -> nalgebra::DMatrix<f64> {
        self.expand(q_r, &mut rw.q);
        let h = crba(model, &mut rw.ws, &rw.q).clone();
        let t = self.matrix();
        t.transpose() * h * t
    }
}

/// Factors symmetric positive-definite M = LLᵀ in place (lower triangle used, row-major m×m,
/// overwritten by L). Err((index, pivot)) if not positive definite.
fn cholesky_factor(a: &mut [f64], m: usize) -> Result<(), (usize, f64)> {
    let scale = (0..m).map(|i| a[i * m + i].abs()).fold(0.0, f64::max);
    for j in 0..m {
        let mut d = a[j * m + j];
        for k in 0..j {
            d -= a[j * m + k] * a[j * m + k];
        }
        if d <= 1e-14 * scale.max(f64::MIN_POSITIVE) || d.is_nan() {
            return Err((j, d));
        }
        let d = d.sqrt();
        a[j * m + j] = d;
        for i in j + 1..m {
            let mut v = a[i * m + j];
            for k in 0..j {
                v -= a[i * m + k] * a[j * m + k];
            }
            a[i * m + j] = v / d;
        }
    }
    Ok(())
}

/// Solves LLᵀx = b in place with the factor of [`cholesky_factor`].
fn cholesky_substitute(a: &[f64], m: usize, b: &mut [f64]) {
    for i in 0..m {
        let mut v = b[i];
        for k in 0..i {
            v -= a[i * m + k] * b[k];
        }
        b[i] = v / a[i * m + i];
    }
    for i in (0..m).rev() {
        let mut v = b[i];
        for k in i + 1..m {
            v -= a[k * m + i] * b[k];
        }
        b[i] = v / a[i * m + i];
    }
}
