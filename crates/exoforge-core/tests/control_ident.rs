//! PRBS identification: the maximum-length sequences, the averaged FFT estimate against a
//! direct DFT, and a second-order plant of known transfer function identified to its known
//! −3 dB and −90° bandwidths.

use exoforge_core::control::ident::{
    estimate_response, prbs, prbs_experiment, BandwidthResult, PrbsSettings, SisoSystem,
};
use std::f64::consts::PI;

#[test]
fn every_prbs_order_is_a_maximum_length_sequence() {
    for order in 2..=20u32 {
        let s = prbs(order).unwrap();
        let n = (1usize << order) - 1;
        assert_eq!(s.len(), n);
        // An m-sequence has 2^(n−1) ones and 2^(n−1) − 1 zeros, and its periodic
        // autocorrelation is N at lag 0 and −1 at every other lag.
        let ones = s.iter().filter(|&&v| v > 0.0).count();
        assert_eq!(ones, 1 << (order - 1), "order {order}");
        for lag in [1usize, 2, 3, n / 3, n / 2, n - 1] {
            if lag == 0 || lag >= n {
                continue;
            }
            let r: f64 = (0..n).map(|k| s[k] * s[(k + lag) % n]).sum();
            assert_eq!(r, -1.0, "order {order} lag {lag}");
        }
    }
    assert!(prbs(1).is_err() && prbs(21).is_err());
}

#[test]
fn averaged_estimate_equals_a_direct_dft_ratio() {
    // y = a delayed, scaled copy of r plus a periodic deterministic "disturbance".
    let r = prbs(8).unwrap();
    let n = r.len();
    let periods = 3;
    let input: Vec<f64> = (0..n * periods).map(|k| r[k % n]).collect();
    let output: Vec<f64> = (0..n * periods)
        .map(|k| 0.5 * input[(k + n * periods - 3) % (n * periods)] + 0.1 * (k as f64).sin())
        .collect();
    let est = estimate_response(&input, &output, n, 1000.0, 500.0).unwrap();
    for bin in [1usize, 7, 40, 120] {
        let (mut syr_re, mut syr_im, mut srr) = (0.0, 0.0, 0.0);
        for p in 0..periods {
            let (mut rr, mut ri, mut yr, mut yi) = (0.0, 0.0, 0.0, 0.0);
            for k in 0..n {
                let w = -2.0 * PI * (bin * k) as f64 / n as f64;
                rr += input[p * n + k] * w.cos();
                ri += input[p * n + k] * w.sin();
                yr += output[p * n + k] * w.cos();
                yi += output[p * n + k] * w.sin();
            }
            syr_re += yr * rr + yi * ri;
            syr_im += yi * rr - yr * ri;
            srr += rr * rr + ri * ri;
        }
        let gain = (syr_re * syr_re + syr_im * syr_im).sqrt() / srr;
        let k = bin - 1;
        assert!(
            (est.gain[k] - gain).abs() < 1e-9,
            "bin {bin}: {} vs {gain}",
            est.gain[k]
        );
        assert!((est.frequency_hz[k] - bin as f64 * 1000.0 / n as f64).abs() < 1e-9);
    }
}

/// ẍ + 2ζω ẋ + ω² x = ω² u, integrated by RK4 with 20 sub-steps per sample, u held.
struct SecondOrder {
    wn: f64,
    zeta: f64,
    x: [f64; 2],
    h: f64,
    substeps: usize,
}

impl SisoSystem for SecondOrder {
    fn sample(&mut self, input: f64) -> f64 {
        let y = self.x[0];
        let (w, z) = (self.wn, self.zeta);
        let f = |x: [f64; 2]| [x[1], w * w * (input - x[0]) - 2.0 * z * w * x[1]];
        let h = self.h / self.substeps as f64;
        for _ in 0..self.substeps {
            let k1 = f(self.x);
            let k2 = f([self.x[0] + 0.5 * h * k1[0], self.x[1] + 0.5 * h * k1[1]]);
            let k3 = f([self.x[0] + 0.5 * h * k2[0], self.x[1] + 0.5 * h * k2[1]]);
            let k4 = f([self.x[0] + h * k3[0], self.x[1] + h * k3[1]]);
            for i in 0..2 {
                self.x[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
            }
        }
        y
    }
}

/// −3 dB frequency of ω²/(s² + 2ζωs + ω²): ω_b = ω √(1 − 2ζ² + √(4ζ⁴ − 4ζ² + 2)).
fn analytic_bandwidth_hz(fn_hz: f64, zeta: f64) -> f64 {
    let z2 = zeta * zeta;
    fn_hz * (1.0 - 2.0 * z2 + (4.0 * z2 * z2 - 4.0 * z2 + 2.0).sqrt()).sqrt()
}

#[test]
fn prbs_identifies_a_second_order_plant_to_its_known_bandwidth_within_2_percent() {
    let settings = PrbsSettings {
        order: 14,
        periods: 5,
        transient_periods: 1,
        sample_rate_hz: 1000.0,
        max_frequency_hz: 500.0,
    };
    for (fn_hz, zeta) in [
        (30.0, std::f64::consts::FRAC_1_SQRT_2),
        (50.0, 0.5),
        (20.0, 1.0),
    ] {
        let mut plant = SecondOrder {
            wn: 2.0 * PI * fn_hz,
            zeta,
            x: [0.0; 2],
            h: 1e-3,
            substeps: 20,
        };
        let response = prbs_experiment(&mut plant, 5.0, &settings).unwrap();
        let result = BandwidthResult::from_response(5.0, response);
        let want = analytic_bandwidth_hz(fn_hz, zeta);
        let got = result.bandwidth_3db_hz.unwrap();
        println!(
            "f_n {fn_hz} Hz ζ {zeta}: −3 dB {got:.3} Hz (analytic {want:.3}), −90° {:.3} Hz, coherence {:.6}",
            result.bandwidth_90deg_hz.unwrap(),
            result.mean_coherence
        );
        assert!((got - want).abs() / want < 0.02, "{got} vs {want}");
        // The sampled output lags the continuous one by half a sample (ZOH): the −90° point
        // sits a little below f_n.
        let b90 = result.bandwidth_90deg_hz.unwrap();
        assert!(b90 < fn_hz && b90 > 0.9 * fn_hz, "{b90} vs {fn_hz}");
        assert!(
            result.mean_coherence > 0.999_999,
            "{}",
            result.mean_coherence
        );
    }
}

#[test]
fn noise_lowers_the_coherence() {
    struct Noisy(SecondOrder, u64);
    impl SisoSystem for Noisy {
        fn sample(&mut self, input: f64) -> f64 {
            self.1 = self
                .1
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            let u = (self.1 >> 11) as f64 / (1u64 << 53) as f64 - 0.5;
            self.0.sample(input) + 2.0 * u
        }
    }
    let settings = PrbsSettings {
        order: 10,
        periods: 5,
        transient_periods: 1,
        sample_rate_hz: 1000.0,
        max_frequency_hz: 500.0,
    };
    let plant = SecondOrder {
        wn: 2.0 * PI * 30.0,
        zeta: 0.7,
        x: [0.0; 2],
        h: 1e-3,
        substeps: 10,
    };
    let r = prbs_experiment(&mut Noisy(plant, 7), 1.0, &settings).unwrap();
    let c = r.mean_coherence_below(500.0);
    assert!(c < 0.9 && c > 0.05, "{c}");
}

#[test]
fn prbs_settings_refuse_a_highest_frequency_that_is_not_positive() {
    let ok = PrbsSettings {
        order: 8,
        periods: 1,
        transient_periods: 0,
        sample_rate_hz: 1000.0,
        max_frequency_hz: 500.0,
    };
    assert!(ok.validate().is_ok());
    for bad in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        let e = PrbsSettings {
            max_frequency_hz: bad,
            ..ok
        }
        .validate()
        .unwrap_err()
        .to_string();
        assert!(e.contains("max_frequency_Hz"), "{e}");
    }
}
