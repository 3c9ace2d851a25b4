//! Table III (Otten et al. 2015): the bundled example's plant, identified by `exoforge control
//! fit`, on the fixed-output PRBS bench at every amplitude. The acceptance target is 15 % of
//! the paper for both bandwidth definitions; the fitted model reaches it at 5–20 N·m (eight of
//! ten values), not at 1 N·m, which the paper measured at a coherence below 0.4 and the fit
//! weighs accordingly (docs/control.md §5.1). The test pins the values reached.

use exoforge_core::control::config::ControlConfig;
use exoforge_core::control::fit::{bandwidths, cost};
use exoforge_core::control::ident::BandwidthResult;

#[test]
fn fitted_plant_reproduces_table_iii_where_documented() {
    let path = format!(
        "{}/../../data/examples/control_limpact_upper_limb.toml",
        env!("CARGO_MANIFEST_DIR")
    );
    let cfg: ControlConfig = toml::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    let scenario = cfg.build(false).unwrap();
    let settings = scenario.bandwidth.as_ref().unwrap().settings;
    let targets = &cfg.fit.as_ref().unwrap().targets;
    let results = bandwidths(&cfg, targets, &settings).unwrap();
    // (−3 dB, −90°) reached by the fitted model (Hz), and whether each is within 15 % of the
    // paper.
    let reached = [
        ((131.9, false), (65.2, false)),
        ((127.7, true), (65.1, true)),
        ((117.7, true), (63.6, true)),
        ((103.6, true), (60.7, true)),
        ((82.4, true), (58.2, true)),
    ];
    for ((t, r), ((f3, ok3), (f90, ok90))) in targets.iter().zip(&results).zip(reached) {
        let g3 = r.bandwidth_3db_hz.unwrap();
        let g90 = r.bandwidth_90deg_hz.unwrap();
        println!(
            "{:>4} N·m: −3 dB {g3:6.1} Hz (paper {:5.1}, {:+5.1} %), −90° {g90:5.1} Hz (paper {:4.1}, {:+5.1} %)",
            t.amplitude_nm,
            t.bandwidth_3db_hz,
            100.0 * (g3 / t.bandwidth_3db_hz - 1.0),
            t.bandwidth_90deg_hz,
            100.0 * (g90 / t.bandwidth_90deg_hz - 1.0)
        );
        assert!((g3 - f3).abs() < 0.03 * f3, "{g3} vs {f3}");
        assert!((g90 - f90).abs() < 0.03 * f90, "{g90} vs {f90}");
        assert_eq!((g3 / t.bandwidth_3db_hz - 1.0).abs() < 0.15, ok3);
        assert_eq!((g90 / t.bandwidth_90deg_hz - 1.0).abs() < 0.15, ok90);
    }
    // The mechanism of the amplitude dependence: the lines' turbulent loss limits the flow
    // gradually, so the −3 dB bandwidth falls from 5 to 20 N·m. Without it the bandwidth is
    // flat up to 15 N·m (within 1 %) and collapses at 20 N·m, where the valve's rated flow
    // saturates on every PRBS edge (the low-frequency gain drops below −3 dB).
    let c = cost(&results, targets);
    let mut lossless = cfg.clone();
    lossless
        .actuators
        .get_mut("limpact_motor")
        .unwrap()
        .line_pressure_drop_pa = Some(0.0);
    let flat = bandwidths(&lossless, targets, &settings).unwrap();
    let f3 = |r: &[BandwidthResult]| -> Vec<f64> {
        r.iter()
            .map(|b| b.bandwidth_3db_hz.unwrap_or(0.0))
            .collect()
    };
    let (fitted, flat) = (f3(&results), f3(&flat));
    println!("−3 dB with the loss {fitted:.1?} Hz, without {flat:.1?} Hz");
    assert!(fitted[1..].windows(2).all(|w| w[1] < w[0]));
    assert!(fitted[4] < 0.75 * fitted[2]);
    assert!(flat[1..4].iter().all(|f| (f / flat[2] - 1.0).abs() < 0.01));
    assert!(flat[4] < 10.0);
    // The 12 ms pure dead time the paper quotes caps −90° near 1/(4 t_d) ≈ 21 Hz: the fit's
    // cost is far higher with it.
    let mut hoses = cfg.clone();
    let a = hoses.actuators.get_mut("limpact_motor").unwrap();
    a.delay_s = 0.012;
    a.torque_controller.as_mut().unwrap().estimated_delay_s = Some(0.012);
    let with_12ms = bandwidths(&hoses, targets, &settings).unwrap();
    assert!(with_12ms
        .iter()
        .all(|r| r.bandwidth_90deg_hz.unwrap() < 25.0));
    assert!(cost(&with_12ms, targets) > 3.0 * c, "{c}");
}
