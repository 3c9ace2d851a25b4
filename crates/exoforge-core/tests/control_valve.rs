//! The servo valve's flow with the lines' turbulent loss in series (`flow_fraction`), against
//! the implicit equation it solves, and the equilibrium the actuator holds with it.

use exoforge_core::control::actuator::{flow_fraction, Orifice};
use exoforge_core::control::config::ControlConfig;

/// Q/Q_r from the series equation itself, by bisection on |Q̄|, Q̄ = Q/Q_r of the sign of o:
/// |Q̄| = |o| √(1 − sgn(o) p̄ − λ Q̄²) for the square-root orifice (the loss λ p_s Q̄² adds to the
/// load pressure the valve works against); for the linear orifice, the definition
/// |Q̄| √(1 + λ o²) = |o|.
fn series_flow(orifice: Orifice, o: f64, p: f64, lambda: f64) -> f64 {
    if o == 0.0 {
        return 0.0;
    }
    let s = o.signum();
    // residual(q) for q ≥ 0 the magnitude of the flow, increasing in q.
    let residual = |q: f64| match orifice {
        Orifice::SquareRoot => {
            let drop = 1.0 - s * p - lambda * q * q;
            q - o.abs() * drop.max(0.0).sqrt()
        }
        Orifice::Linear => q * (1.0 + lambda * o * o).sqrt() - o.abs(),
    };
    let (mut lo, mut hi) = (0.0, 2.0);
    if residual(lo) >= 0.0 {
        return 0.0;
    }
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if residual(mid) > 0.0 {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    s * 0.5 * (lo + hi)
}

#[test]
fn flow_with_line_loss_solves_the_series_equation() {
    let mut worst: f64 = 0.0;
    let mut cases = 0;
    for orifice in [Orifice::SquareRoot, Orifice::Linear] {
        for i in -20..=20 {
            let o = i as f64 / 20.0;
            for p in [-0.9, -0.5, 0.0, 0.3, 0.7, 0.95, 1.2] {
                for lambda in [0.0, 0.1, 1.0, 3.1, 20.0] {
                    let got = flow_fraction(orifice, o, p, lambda);
                    let want = series_flow(orifice, o, p, lambda);
                    worst = worst.max((got - want).abs());
                    cases += 1;
                }
            }
        }
    }
    assert_eq!(cases, 2 * 41 * 7 * 5);
    assert!(worst < 1e-12, "{worst}");
    // No loss: the orifice laws themselves.
    assert!((flow_fraction(Orifice::SquareRoot, 0.5, 0.36, 0.0) - 0.5 * 0.8).abs() < 1e-15);
    assert_eq!(flow_fraction(Orifice::Linear, -0.25, 0.9, 0.0), -0.25);
    // Full opening, no load: Q_r/√(1 + λ) — the loss, not the valve, limits the flow.
    let full = flow_fraction(Orifice::SquareRoot, 1.0, 0.0, 3.1);
    assert!((full - 1.0 / 4.1f64.sqrt()).abs() < 1e-15);
    // Against the supply pressure: no flow.
    assert_eq!(flow_fraction(Orifice::SquareRoot, 0.4, 1.2, 3.1), 0.0);
}

#[test]
fn the_example_actuator_holds_a_torque_against_its_leakage() {
    let path = format!(
        "{}/../../data/examples/control_limpact_upper_limb.toml",
        env!("CARGO_MANIFEST_DIR")
    );
    let mut cfg: ControlConfig = toml::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    // A leakage large enough that holding takes a visible opening.
    let a = cfg.actuators.get_mut("limpact_motor").unwrap();
    a.leakage_m3_per_s_per_pa = Some(2e-11);
    assert!(a.line_pressure_drop_pa.unwrap() > 1e7);
    let scenario = cfg.build(false).unwrap();
    let actuator = &scenario.simulator.joints()[0].actuator;
    for torque in [-30.0, -5.0, 0.0, 12.0, 40.0] {
        let (x, command) = actuator.equilibrium(0.0, torque).unwrap();
        assert!(x[0].abs() > 0.0 || torque == 0.0);
        // At rest: the spool holds (ẍ_v = 0), the valve's flow equals the leakage (ṗ = 0) and
        // the spring carries D p (θ̈ = 0).
        let xd = actuator.derivative(&x, command, 0.0, 0.0, false);
        assert!(
            xd.iter().all(|v| v.abs() < 1e-6),
            "{torque} N·m: ẋ = {xd:?}"
        );
    }
}
