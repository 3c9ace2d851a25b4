// Throwaway timing loop (not committed).
use exoforge_io::design_toml::DesignFile;
use exoforge_study::catalog::CatalogChoice;
use exoforge_study::design::{load_parts, run_design, study_from_file, DesignModel, DesignOptions};
fn main() {
    let n: usize = std::env::args().nth(1).map_or(200, |s| s.parse().unwrap());
    let cfg = DesignFile::default();
    let catalog = CatalogChoice::Bundled.open().unwrap();
    let parts = load_parts(
        &catalog,
        cfg.assumed_strain_wave_life_h(),
        exoforge_catalog::DataPolicy::DEFAULT,
    )
    .unwrap();
    let settings = cfg.settings().unwrap();
    let options = DesignOptions::from_file(&cfg, None, None).unwrap();
    let study = study_from_file(&cfg, None).unwrap();
    eprintln!(
        "motors {} (geared {}), gearboxes {}",
        parts.motor_specs.len(),
        parts.motor_specs.iter().filter(|m| m.needs_gearbox).count(),
        parts.gearbox_specs.len()
    );
    if std::env::var("ZZ_STATS").is_ok() {
        let model = DesignModel::new(study.prepare().unwrap(), &cfg).unwrap();
        let r = run_design(
            model,
            parts.clone(),
            settings.clone(),
            options,
            &|_, _, _| {},
        )
        .unwrap();
        eprintln!("iterations {}", r.outcome.iterations.len());
        for st in &r.ratio_studies {
            eprintln!(
                "ratio: {} motors, optimum passes {}, band {}",
                st.len(),
                st.iter().filter(|s| s.optimum_passes).count(),
                st.iter().filter(|s| s.band.is_some()).count()
            );
        }
    }
    let t = std::time::Instant::now();
    let mut best = f64::INFINITY;
    for _ in 0..n {
        let t0 = std::time::Instant::now();
        let model = DesignModel::new(study.prepare().unwrap(), &cfg).unwrap();
        let r = run_design(
            model,
            parts.clone(),
            settings.clone(),
            options,
            &|_, _, _| {},
        )
        .unwrap();
        std::hint::black_box(r);
        best = best.min(t0.elapsed().as_secs_f64());
    }
    eprintln!(
        "mean {:.3} ms, best {:.3} ms",
        t.elapsed().as_secs_f64() * 1e3 / n as f64,
        best * 1e3
    );
}
#[allow(dead_code)]
fn stats() {}
