//! The per-subject hot path of `exoforge population` (winter-walking with its ground reaction,
//! de Leva): one sampled subject's requirements by the similarity law and by the subject's own
//! RNEA (71 samples), the statistics update, and a whole 10 000-subject run on one thread
//! (sampling, evaluation, statistics, chunk merges).

use criterion::{criterion_group, criterion_main, Criterion};
use exoforge_core::anthropometry::BspModel;
use exoforge_core::population::sample::Sampling;
use exoforge_core::population::stats::PopulationStats;
use exoforge_core::population::Scratch;
use exoforge_study::population::{
    fitted_model, run_shard, PopulationSetup, SexChoice, Shard, SubjectSource,
};
use exoforge_study::Study;
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let setup = PopulationSetup::new(&Study::default(), BspModel::DeLeva1996).unwrap();
    let rnea_only = setup.clone().without_similarity();
    let (model, _) = fitted_model(SexChoice::Both, false, 0.5, Sampling::LogNormal).unwrap();
    let subject = model.sample(1, 12_345);
    let mut scratch = Scratch::default();
    c.bench_function("population: sample one subject", |b| {
        b.iter(|| black_box(model.sample(1, black_box(12_345))))
    });
    c.bench_function("population: one subject by similarity", |b| {
        b.iter(|| black_box(setup.evaluate(black_box(&subject), &mut scratch).unwrap()))
    });
    c.bench_function("population: one subject by its own RNEA", |b| {
        b.iter(|| {
            black_box(
                rnea_only
                    .evaluate(black_box(&subject), &mut scratch)
                    .unwrap(),
            )
        })
    });
    let result = setup.evaluate(&subject, &mut scratch).unwrap();
    let mut stats = PopulationStats::new(None);
    c.bench_function("population: statistics update (one subject)", |b| {
        b.iter(|| stats.push(black_box(&result)))
    });
    let source = SubjectSource::Sampled {
        model,
        count: 10_000,
        seed: 1,
    };
    let mut group = c.benchmark_group("population run");
    group.sample_size(10);
    group.bench_function("10 000 subjects, 1 thread", |b| {
        b.iter(|| black_box(run_shard(&setup, &source, None, Shard::WHOLE, Some(1)).unwrap()))
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
