//! Small linear time-invariant models: continuous state space ẋ = Ax + Bu, y = Cx, its exact
//! zero-order-hold discretisation, and transfer functions in s.
//!
//! ZOH (Franklin, Powell & Workman §6.3.3, eq. 6.48): Φ = e^{Ah}, Γ = ∫₀ʰ e^{Aσ} dσ B, both
//! read from one matrix exponential exp([[A, B], [0, 0]] h) = [[Φ, Γ], [0, 1]]. For an input
//! that is constant between samples (a DAC, a controller output) the discrete model is exact.

use nalgebra::{Complex, DMatrix, DVector};
use std::f64::consts::PI;

type C64 = Complex<f64>;

/// ẋ = A x + B u, y = C x (single input, single output).
#[derive(Clone, Debug, PartialEq)]
pub struct ContinuousSs {
    /// State matrix A (n × n).
    pub a: DMatrix<f64>,
    /// Input vector B (n).
    pub b: DVector<f64>,
    /// Output row C (n entries): y = C x.
    pub c: DVector<f64>,
}

/// Invalid model input.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum LtiError {
    /// A transfer function that cannot be realised (holds the reason).
    #[error("transfer function: {0}")]
    TransferFunction(String),
    /// Matrices of inconsistent shapes or order 0 (holds the shapes).
    #[error("state-space model: {0}")]
    Shape(String),
}

impl ContinuousSs {
    /// Number of states n.
    pub fn order(&self) -> usize {
        self.b.len()
    }

    /// A strictly proper transfer function N(s)/D(s) (coefficients in descending powers of s,
    /// deg N < deg D) in controllable canonical form.
    pub fn from_transfer_function(
        numerator: &[f64],
        denominator: &[f64],
    ) -> Result<Self, LtiError> {
        let bad = |m: &str| Err(LtiError::TransferFunction(m.to_string()));
        if numerator.iter().chain(denominator).any(|v| !v.is_finite()) {
            return bad("coefficients must be finite");
        }
        let den: Vec<f64> = denominator
            .iter()
            .copied()
            .skip_while(|v| *v == 0.0)
            .collect();
        let num: Vec<f64> = numerator
            .iter()
            .copied()
            .skip_while(|v| *v == 0.0)
            .collect();
        if den.len() < 2 {
            return bad(
                "the denominator needs degree ≥ 1 (coefficients in descending powers of s)",
            );
        }
        let n = den.len() - 1;
        if num.len() > n {
            return bad(
                "the model must be strictly proper: degree of numerator < degree of denominator",
            );
        }
        if num.is_empty() {
            return bad("the numerator is zero");
        }
        let lead = den[0];
        let mut a = DMatrix::zeros(n, n);
        for i in 0..n - 1 {
            a[(i, i + 1)] = 1.0;
        }
        // x₁ = y-like phase variables: ẋ_n = −Σ a_k x_{n−k} + u.
        for k in 0..n {
            a[(n - 1, k)] = -den[n - k] / lead;
        }
        let mut b = DVector::zeros(n);
        b[n - 1] = 1.0;
        let mut c = DVector::zeros(n);
        for (k, v) in num.iter().rev().enumerate() {
            c[k] = v / lead;
        }
        Ok(Self { a, b, c })
    }

    /// Checks A is n × n, C has n entries and n > 0.
    pub fn check(&self) -> Result<(), LtiError> {
        let n = self.b.len();
        if self.a.shape() != (n, n) || self.c.len() != n || n == 0 {
            return Err(LtiError::Shape(format!(
                "A {:?}, B {}, C {}",
                self.a.shape(),
                n,
                self.c.len()
            )));
        }
        Ok(())
    }

    /// C (jωI − A)⁻¹ B.
    pub fn response(&self, frequency_hz: f64) -> C64 {
        let n = self.order();
        let s = C64::new(0.0, 2.0 * PI * frequency_hz);
        let m = DMatrix::<C64>::from_fn(n, n, |i, j| {
            let d = if i == j { s } else { C64::from(0.0) };
            d - C64::from(self.a[(i, j)])
        });
        let b = self.b.map(C64::from);
        match m.lu().solve(&b) {
            Some(x) => (0..n).map(|i| x[i] * self.c[i]).sum(),
            None => C64::new(f64::INFINITY, 0.0),
        }
    }

    /// The steady state for a unit constant input, −A⁻¹B, when A is invertible.
    pub fn unit_steady_state(&self) -> Option<DVector<f64>> {
        self.a.clone().lu().solve(&(-&self.b))
    }

    /// Eigenvalue of largest magnitude |λ|max (rad/s): the fastest mode, for choosing a step.
    pub fn fastest_mode_rad_per_s(&self) -> f64 {
        self.a
            .complex_eigenvalues()
            .iter()
            .map(|l| l.norm())
            .fold(0.0, f64::max)
    }

    /// Exact ZOH discretisation at sample period `h` (s).
    pub fn zoh(&self, h: f64) -> DiscreteSs {
        let n = self.order();
        let mut m = DMatrix::zeros(n + 1, n + 1);
        m.view_mut((0, 0), (n, n)).copy_from(&(&self.a * h));
        m.view_mut((0, n), (n, 1)).copy_from(&(&self.b * h));
        let e = m.exp();
        let phi = e.view((0, 0), (n, n)).into_owned();
        let gamma = e.view((0, n), (n, 1)).column(0).into_owned();
        DiscreteSs {
            phi: phi.iter().copied().collect(),
            gamma: gamma.iter().copied().collect(),
            c: self.c.iter().copied().collect(),
            x: vec![0.0; n],
            scratch: vec![0.0; n],
            h,
        }
    }
}

/// x_{k+1} = Φ x_k + Γ u_k, y_k = C x_k. Buffers are allocated once; stepping allocates nothing.
#[derive(Clone, Debug, PartialEq)]
pub struct DiscreteSs {
    /// Φ, column-major n×n.
    phi: Vec<f64>,
    gamma: Vec<f64>,
    c: Vec<f64>,
    x: Vec<f64>,
    scratch: Vec<f64>,
    h: f64,
}

impl DiscreteSs {
    /// Number of states.
    pub fn order(&self) -> usize {
        self.x.len()
    }

    /// Sample period h (s).
    pub fn sample_period_s(&self) -> f64 {
        self.h
    }

    /// Scales the output matrix C (a deliberately under- or over-estimated model gain).
    pub fn scale_output(&mut self, factor: f64) {
        self.c.iter_mut().for_each(|c| *c *= factor);
    }

    /// y_k = C x_k.
    #[inline]
    pub fn output(&self) -> f64 {
        self.c.iter().zip(&self.x).map(|(c, x)| c * x).sum()
    }

    /// x ← Φx + Γu.
    #[inline]
    pub fn update(&mut self, u: f64) {
        let n = self.x.len();
        for i in 0..n {
            let mut v = self.gamma[i] * u;
            for j in 0..n {
                v += self.phi[j * n + i] * self.x[j];
            }
            self.scratch[i] = v;
        }
        std::mem::swap(&mut self.x, &mut self.scratch);
    }

    /// The current state.
    pub fn state(&self) -> &[f64] {
        &self.x
    }

    /// Sets the state to `x` (panics unless `x` has [`DiscreteSs::order`] entries).
    pub fn set_state(&mut self, x: &[f64]) {
        self.x.copy_from_slice(x);
    }

    /// Zero state.
    pub fn reset(&mut self) {
        self.x.fill(0.0);
    }

    /// C(zI − Φ)⁻¹Γ at z = e^{jωh}.
    pub fn response(&self, frequency_hz: f64) -> C64 {
        let n = self.order();
        let z = C64::from_polar(1.0, 2.0 * PI * frequency_hz * self.h);
        let m = DMatrix::<C64>::from_fn(n, n, |i, j| {
            let d = if i == j { z } else { C64::from(0.0) };
            d - C64::from(self.phi[j * n + i])
        });
        let g = DVector::from_iterator(n, self.gamma.iter().map(|v| C64::from(*v)));
        match m.lu().solve(&g) {
            Some(x) => (0..n).map(|i| x[i] * self.c[i]).sum(),
            None => C64::new(f64::INFINITY, 0.0),
        }
    }
}
