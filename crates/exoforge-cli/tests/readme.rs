//! The README's example command lines run as written (from the repository root).

mod common;
use common::{exoforge, repo, stderr};

#[test]
fn readme_examples_run() {
    let root = repo("");
    let examples: &[&[&str]] = &[
        &["design"],
        &["design", "--config", "data/examples/design.toml"],
        &[
            "design",
            "--compare",
            "500269@kavalieros2022+CSG-20-160",
            "--compare",
            "323772@maxon-2006+CSG-20-160",
        ],
        &[
            "subject",
            "--sex",
            "male",
            "--stature-m",
            "1.80",
            "--mass-kg",
            "80",
        ],
        &[
            "torques",
            "--motion",
            "winter-walking-angles",
            "--time-scale",
            "1.2",
        ],
        &[
            "torques",
            "--motion",
            "winter-walking-angles",
            "--walking-speed-mps",
            "1.3,0.6",
        ],
        &["torques", "--exo", "data/examples/exo_lower_limb.toml"],
        &["motion", "list"],
        &["motion", "show", "winter-walking", "--cycle-points", "101"],
        &[
            "hydraulic",
            "--geometry",
            "data/examples/hydraulic_leg.toml",
            "--pressure-MPa",
            "8",
        ],
        &[
            "catalog",
            "list",
            "--kind",
            "motor",
            "--where",
            "nominal_torque_Nm>0.5",
        ],
        &[
            "control",
            "simulate",
            "--config",
            "data/examples/control_limpact_upper_limb.toml",
            "--experiment",
            "slow",
        ],
    ];
    for args in examples {
        let mut full: Vec<&str> = args.to_vec();
        full.extend(["--format", "json"]);
        let out = std::process::Command::new(env!("CARGO_BIN_EXE_exoforge"))
            .args(&full)
            .current_dir(&root)
            .env("EXOFORGE_CATALOG", common::test_catalog())
            .output()
            .unwrap();
        assert!(out.status.success(), "{args:?}: {}", stderr(&out));
    }
    // `catalog import FILE.csv --kind motor --delimiter ';' --decimal-comma` on a catalog of its own.
    let dir = tempfile::tempdir().unwrap();
    let db = dir.path().join("c.sqlite");
    let csv = dir.path().join("m.csv");
    std::fs::write(
        &csv,
        "part;kind;nominal_torque_mNm;source\nREADME-1;brushless;444,5;readme test\n",
    )
    .unwrap();
    let out = exoforge(&[
        "catalog",
        "import",
        csv.to_str().unwrap(),
        "--kind",
        "motor",
        "--delimiter",
        ";",
        "--decimal-comma",
        "--catalog",
        db.to_str().unwrap(),
    ]);
    assert!(out.status.success(), "{}", stderr(&out));
}
