//! The discrete filters of the controller against their continuous transfer functions, up to a
//! fifth of the sample rate, and the ZOH discretisation against a closed form.

use exoforge_core::control::filters::{
    Biquad, DelayLine, FilteredDerivative, LeadLag, LeadLagParams,
};
use exoforge_core::control::lti::ContinuousSs;
use std::f64::consts::PI;

const FS: f64 = 1000.0;

fn paper_lead_lag() -> LeadLagParams {
    LeadLagParams {
        gain: 0.06,
        lag_time_constant_s: 0.008,
        lead_time_constant_s: 0.069,
        alpha: 0.15,
    }
}

/// Log-spaced frequencies from 0.1 Hz to fs/5.
fn frequencies() -> Vec<f64> {
    (0..=200)
        .map(|k| 0.1 * (FS / 5.0 / 0.1f64).powf(k as f64 / 200.0))
        .collect()
}

#[test]
fn lead_lag_matches_eq_12_within_1_percent_up_to_a_fifth_of_the_sample_rate() {
    let p = paper_lead_lag();
    let c = LeadLag::new(p, FS).unwrap();
    let mut worst: f64 = 0.0;
    for f in frequencies() {
        let (d, a) = (c.response(f, FS), p.continuous_response(f));
        worst = worst.max((d - a).norm() / a.norm());
    }
    println!("lead-lag: worst relative error up to fs/5 {worst}");
    // Tustin without prewarping: measured 0.46 % (the largest, near fs/5).
    assert!(worst < 0.01, "worst relative error {worst}");
    // The paper's design values: peak phase lead at 6 Hz.
    assert!(
        (p.peak_lead_hz() - 5.96).abs() < 0.01,
        "{}",
        p.peak_lead_hz()
    );
}

#[test]
fn lead_lag_step_response_is_the_difference_equation_of_its_response() {
    // Impulse response of the stepped filter against the inverse DFT of its frequency response.
    let p = paper_lead_lag();
    let mut c = LeadLag::new(p, FS).unwrap();
    let n = 4096;
    let h: Vec<f64> = (0..n)
        .map(|k| c.step(if k == 0 { 1.0 } else { 0.0 }))
        .collect();
    let reference = LeadLag::new(p, FS).unwrap();
    for f in [1.0, 10.0, 50.0, 150.0] {
        // DFT of the impulse response (truncated: the integrator's tail is a constant, so use
        // the differenced response, i.e. (1 − z⁻¹)H).
        let w = 2.0 * PI * f / FS;
        let (mut re, mut im) = (0.0, 0.0);
        for k in 0..n {
            let hk = h[k] - if k > 0 { h[k - 1] } else { 0.0 };
            re += hk * (w * k as f64).cos();
            im -= hk * (w * k as f64).sin();
        }
        let dft = nalgebra::Complex::new(re, im);
        let z1 = nalgebra::Complex::from_polar(1.0, -w);
        let want = reference.response(f, FS) * (nalgebra::Complex::from(1.0) - z1);
        assert!(
            (dft - want).norm() < 1e-9 * want.norm().max(1.0),
            "{f} Hz: {dft} vs {want}"
        );
    }
}

#[test]
fn butterworth_100_hz_matches_its_prototype_and_is_exact_at_the_cutoff() {
    let b = Biquad::butterworth_low_pass(100.0, FS).unwrap();
    // Prewarped: −3 dB exactly at the cut-off.
    let g = b.response(100.0, FS).norm();
    assert!((g - std::f64::consts::FRAC_1_SQRT_2).abs() < 1e-12, "{g}");
    assert!((b.dc_gain() - 1.0).abs() < 1e-12);
    let mut worst_abs: f64 = 0.0;
    let mut worst_db: f64 = 0.0;
    let mut worst_deg: f64 = 0.0;
    let mut worst_low: f64 = 0.0;
    for f in frequencies() {
        let (d, a) = (b.response(f, FS), b.continuous_response(f));
        worst_abs = worst_abs.max((d - a).norm());
        worst_db = worst_db.max((20.0 * (d.norm() / a.norm()).log10()).abs());
        worst_deg = worst_deg.max((d.arg() - a.arg()).to_degrees().abs());
        if f <= FS / 20.0 {
            worst_low = worst_low.max((d - a).norm());
        }
    }
    println!(
        "butterworth: up to fs/20 {worst_low}, up to fs/5 {worst_abs}, {worst_db} dB, {worst_deg}°"
    );
    assert!(worst_low < 0.03, "{worst_low}");
    // Bilinear frequency warping away from the cut-off: measured 0.050 (re DC gain 1),
    // 1.85 dB and 5.0° at 200 Hz.
    assert!(worst_abs < 0.06, "{worst_abs}");
    assert!(worst_db < 2.0, "{worst_db}");
    assert!(worst_deg < 6.0, "{worst_deg}");
    assert!(Biquad::butterworth_low_pass(600.0, FS).is_err());
}

#[test]
fn filtered_derivative_matches_s_over_1_plus_s_tau_within_2_percent() {
    let d = FilteredDerivative::new(10.0, FS).unwrap();
    let mut worst: f64 = 0.0;
    for f in frequencies() {
        let (x, a) = (d.response(f, FS), d.continuous_response(f));
        worst = worst.max((x - a).norm() / a.norm());
    }
    println!("filtered derivative: worst relative error up to fs/5 {worst}");
    assert!(worst < 0.02, "{worst}");
    // A ramp of 2 rad/s gives 2 rad/s once the filter has settled.
    let mut d = FilteredDerivative::new(10.0, FS).unwrap();
    let mut v = 0.0;
    for k in 0..2000 {
        v = d.step(2.0 * k as f64 / FS);
    }
    assert!((v - 2.0).abs() < 1e-9, "{v}");
}

#[test]
fn delay_line_returns_integer_and_interpolated_past_samples() {
    let mut d = DelayLine::new(12.0, 0.0);
    for k in 0..30 {
        d.push(k as f64);
    }
    assert_eq!(d.delayed(0.0), 29.0);
    assert_eq!(d.delayed(12.0), 17.0);
    assert_eq!(d.delayed_by(5), 24.0);
    assert!((d.delayed(2.25) - 26.75).abs() < 1e-12);
    // Requests outside 0–MAX_DELAY_SAMPLES are taken at its ends, not an overflow or a panic.
    for bad in [f64::INFINITY, 1e300, f64::NAN, -5.0] {
        let mut d = DelayLine::new(bad, 1.0);
        d.push(2.0);
        let oldest = d.delayed(f64::INFINITY);
        let want = if bad > 0.0 { 1.0 } else { 2.0 };
        assert_eq!(oldest, want, "{bad}");
    }
}

#[test]
fn zoh_of_a_first_order_lag_is_exp_minus_h_over_tau() {
    // 1/(τs + 1): Φ = e^{−h/τ}, Γ = 1 − e^{−h/τ} (in controllable form the output is x/τ…
    // compare through the step response instead).
    let tau = 0.02;
    let ss = ContinuousSs::from_transfer_function(&[1.0], &[tau, 1.0]).unwrap();
    let mut d = ss.zoh(1e-3);
    let mut y = Vec::new();
    for _ in 0..100 {
        y.push(d.output());
        d.update(1.0);
    }
    for (k, yk) in y.iter().enumerate() {
        let want = 1.0 - (-(k as f64) * 1e-3 / tau).exp();
        assert!((yk - want).abs() < 1e-12, "{k}: {yk} vs {want}");
    }
    // Frequency response of the continuous model.
    let h = ss.response(1.0 / (2.0 * PI * tau));
    assert!((h.norm() - std::f64::consts::FRAC_1_SQRT_2).abs() < 1e-12);
    assert!(ContinuousSs::from_transfer_function(&[1.0, 0.0], &[1.0, 0.0]).is_err());
}
