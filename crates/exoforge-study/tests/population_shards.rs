//! Population shards and their merge: shard + merge equals one run (counts and coverage exact,
//! means to 1e-12, percentiles within the sketch's bound), the merge does not depend on the
//! order of the parts, and parts that do not belong together are refused. Also the statistics'
//! trip through JSON.

use exoforge_core::anthropometry::{BspModel, Sex};
use exoforge_core::population::coverage::Capability;
use exoforge_core::population::sample::{Sampling, SplitMix64};
use exoforge_core::population::sketch::DdSketch;
use exoforge_core::population::stats::{Accumulator, RELATIVE_ACCURACY};
use exoforge_core::population::{Scratch, Subject};
use exoforge_study::population::{
    fitted_model, merge, run_shard, PercentileAccuracy, PopulationPart, PopulationSetup, SexChoice,
    Shard, SubjectSource,
};
use exoforge_study::Study;

const PS: [f64; 6] = [0.0, 0.05, 0.5, 0.95, 0.99, 1.0];

fn setup() -> PopulationSetup {
    PopulationSetup::new(&Study::default(), BspModel::DeLeva1996).unwrap()
}

fn sampled(count: u64, seed: u64) -> SubjectSource {
    let (model, _) = fitted_model(SexChoice::Both, false, 0.5, Sampling::LogNormal).unwrap();
    SubjectSource::Sampled { model, count, seed }
}

fn median_man_set(setup: &PopulationSetup) -> Capability {
    let r = setup
        .evaluate(
            &Subject::new(0, Sex::Male, 1.738, 86.0),
            &mut Scratch::default(),
        )
        .unwrap();
    Capability::from_demands(&r.joints, 1.0)
}

fn shards(
    setup: &PopulationSetup,
    source: &SubjectSource,
    cap: Option<Capability>,
    n: u64,
) -> Vec<PopulationPart> {
    (1..=n)
        .map(|i| run_shard(setup, source, cap, Shard::new(i, n).unwrap(), Some(2)).unwrap())
        .collect()
}

#[test]
fn three_shards_merged_equal_one_run() {
    let setup = setup();
    let source = sampled(20_000, 5);
    let cap = Some(median_man_set(&setup));
    let whole = run_shard(&setup, &source, cap, Shard::WHOLE, None).unwrap();
    let parts = shards(&setup, &source, cap, 3);
    assert_eq!(
        parts
            .iter()
            .map(|p| p.subjects.end - p.subjects.start)
            .sum::<u64>(),
        20_000
    );
    // Through JSON, as from part files.
    let parts: Vec<PopulationPart> = parts
        .iter()
        .map(|p| PopulationPart::from_json(&p.to_json()).unwrap())
        .collect();
    let merged = merge(&parts).unwrap();
    assert!(merged.is_complete());
    assert_eq!(merged.fingerprint, whole.fingerprint);
    let (a, b) = (whole.summary(&PS, 0.95), merged.summary(&PS, 0.95));
    assert_eq!(a.percentile_accuracy, PercentileAccuracy::Exact);
    // Shards of ≤ FILE_EXACT_CAP values per group carry them: the merge is exact as the run.
    assert_eq!(b.percentile_accuracy, PercentileAccuracy::Exact);
    for (x, y) in a.all.iter().zip(&b.all) {
        assert_eq!(x.percentiles, y.percentiles);
    }
    // Shards too large to carry their values: percentiles from the sketch, within its bound.
    let big: Vec<PopulationPart> = shards(&setup, &source, cap, 1)
        .iter()
        .map(|p| PopulationPart::from_json(&p.to_json()).unwrap())
        .collect();
    let sketched = merge(&big).unwrap().summary(&PS, 0.95);
    assert_eq!(
        sketched.percentile_accuracy,
        PercentileAccuracy::Sketch {
            relative_accuracy: RELATIVE_ACCURACY
        }
    );
    for (x, y) in a.all.iter().zip(&sketched.all) {
        for (u, v) in x.percentiles.iter().zip(&y.percentiles) {
            assert!((u - v).abs() <= RELATIVE_ACCURACY * u.abs(), "{u} {v}");
        }
    }
    assert_eq!(a.subjects, 20_000);
    assert_eq!(a.groups.keys().collect::<Vec<_>>(), ["female", "male"]);
    let blocks = a
        .groups
        .values()
        .zip(b.groups.values())
        .chain([(&a.all, &b.all)]);
    for (ga, gb) in blocks {
        for (k, (x, y)) in ga.iter().zip(gb).enumerate() {
            assert_eq!(x.n, y.n, "metric {k}");
            assert_eq!((x.min, x.max), (y.min, y.max), "metric {k}");
            assert!(
                (x.mean - y.mean).abs() <= 1e-12 * x.mean.abs(),
                "metric {k}"
            );
            assert!(
                (x.sd - y.sd).abs() <= 1e-10 * x.sd.abs() + 1e-15,
                "metric {k}"
            );
            for (p, (u, v)) in PS.iter().zip(x.percentiles.iter().zip(&y.percentiles)) {
                assert!(
                    (u - v).abs() <= RELATIVE_ACCURACY * u.abs(),
                    "metric {k} P{p}: exact {u} vs merged {v}"
                );
            }
        }
    }
    let (ca, cb) = (a.coverage.unwrap(), b.coverage.unwrap());
    assert_eq!(
        (ca.n, ca.covered, ca.failures),
        (cb.n, cb.covered, cb.failures)
    );
    assert_eq!(
        (ca.share, ca.ci95_low, ca.ci95_high),
        (cb.share, cb.ci95_low, cb.ci95_high)
    );
    assert_eq!(ca.binding_check, cb.binding_check);
    assert!((ca.scale_for_target / cb.scale_for_target - 1.0).abs() <= RELATIVE_ACCURACY);
    let (wa, wb) = (
        whole.stats.coverage.as_ref().unwrap(),
        merged.stats.coverage.as_ref().unwrap(),
    );
    assert_eq!(wa.binding, wb.binding);

    // Any order of the parts gives the same result, bit for bit.
    let mut reversed = parts.clone();
    reversed.reverse();
    reversed.swap(0, 1);
    assert_eq!(merge(&reversed).unwrap(), merged);
}

#[test]
fn shard_ranges_are_contiguous_and_cover_every_subject_once() {
    for (total, n) in [(10u64, 3u64), (20_000, 3), (7, 7), (1_000_000_007, 13)] {
        let mut next = 0;
        for i in 1..=n {
            let r = Shard::new(i, n).unwrap().range(total);
            assert_eq!(r.start, next);
            assert!(r.end > r.start);
            next = r.end;
        }
        assert_eq!(next, total);
    }
    assert_eq!(Shard::WHOLE.range(5), 0..5);
    assert_eq!("2/8".parse::<Shard>().unwrap(), Shard::new(2, 8).unwrap());
    for bad in ["0/3", "4/3", "3", "a/b", "1/0", ""] {
        let e = bad.parse::<Shard>().unwrap_err();
        assert!(e.message().contains("shard"), "{bad}: {e}");
    }
}

#[test]
fn a_shard_is_the_same_for_any_thread_count_and_parts_that_do_not_belong_together_are_refused() {
    let setup = setup();
    let source = sampled(600, 9);
    let one = run_shard(&setup, &source, None, Shard::new(2, 3).unwrap(), Some(1)).unwrap();
    let two = run_shard(&setup, &source, None, Shard::new(2, 3).unwrap(), Some(2)).unwrap();
    assert_eq!(one, two);
    let parts = shards(&setup, &source, None, 3);
    let message = |parts: &[PopulationPart]| merge(parts).unwrap_err();
    // Missing.
    let e = message(&parts[..2]);
    assert!(e.message.contains("3/3 missing") && e.part.is_none(), "{e}");
    // A part claiming a split of 10⁹: refused by what is missing, without room for 10⁹ shards.
    let mut huge = parts[0].clone();
    huge.shard = Shard::new(1, 1_000_000_000).unwrap();
    let e = message(&[huge]);
    assert!(
        e.message.contains("2/1000000000") && e.message.contains("and 999999989 more missing"),
        "{e}"
    );
    // Duplicate.
    let e = message(&[parts[0].clone(), parts[1].clone(), parts[1].clone()]);
    assert!(e.message.contains("2/3 given twice"), "{e}");
    assert_eq!((e.part, e.also), (Some(2), Some(1)));
    // Another study: another seed, another count, another actuator set.
    for other in [
        run_shard(
            &setup,
            &sampled(600, 10),
            None,
            Shard::new(3, 3).unwrap(),
            None,
        )
        .unwrap(),
        run_shard(
            &setup,
            &sampled(601, 9),
            None,
            Shard::new(3, 3).unwrap(),
            None,
        )
        .unwrap(),
        run_shard(
            &setup,
            &source,
            Some(median_man_set(&setup)),
            Shard::new(3, 3).unwrap(),
            None,
        )
        .unwrap(),
    ] {
        let e = message(&[parts[0].clone(), parts[1].clone(), other]);
        assert!(e.message.contains("different study"), "{e}");
        assert_eq!(e.part, Some(2));
    }
    // Another split of the same study (2 of 4 and 1, 2 of 3 overlap).
    let quarter = run_shard(&setup, &source, None, Shard::new(2, 4).unwrap(), None).unwrap();
    let e = message(&[parts[0].clone(), quarter]);
    assert!(e.message.contains("one split"), "{e}");
    assert!(merge(&[]).is_err());
    // More shards than subjects.
    let e = run_shard(
        &setup,
        &sampled(2, 1),
        None,
        Shard::new(1, 3).unwrap(),
        None,
    )
    .unwrap_err();
    assert!(e.message().contains("at most one shard per subject"), "{e}");
}

#[test]
fn bad_part_files_are_refused_with_the_reason() {
    let setup = setup();
    let part = run_shard(
        &setup,
        &sampled(100, 1),
        None,
        Shard::new(1, 2).unwrap(),
        None,
    )
    .unwrap();
    let text = part.to_json();
    assert_eq!(PopulationPart::from_json(&text).unwrap().to_json(), text);
    let cases = [
        ("{", "not JSON"),
        (
            "{\"format\": \"something\"}",
            "not an Exoforge population part",
        ),
        (
            &text.replacen("\"version\": 1", "\"version\": 99", 1),
            "part version 99",
        ),
        (
            &text.replacen("\"end\": 50", "\"end\": 51", 1),
            "are not shard 1/2",
        ),
        (
            &text.replacen("\"index\": 1", "\"index\": 3", 1),
            "shard 3/2",
        ),
        (
            &text.replacen(
                "\"relative_accuracy\": 0.001,\n  \"notes\"",
                "\"relative_accuracy\": 0.01,\n  \"notes\"",
                1,
            ),
            "sketch relative accuracy 0.01",
        ),
        (
            &text.replacen(
                "\"zero_count\": 0",
                "\"zero_count\": 18446744073709551615",
                1,
            ),
            "do not add up",
        ),
    ];
    // A tampered mean (the review of stop 25: 1e308 merged into an infinite SD).
    let at = text.find("\"welford_mean\": ").unwrap() + "\"welford_mean\": ".len();
    let end = at + text[at..].find([',', '\n']).unwrap();
    let huge_mean = format!("{}1e308{}", &text[..at], &text[end..]);
    for (bad, want) in cases
        .iter()
        .map(|(b, w)| (*b, *w))
        .chain([(huge_mean.as_str(), "a number beyond ±1e100")])
    {
        assert_ne!(bad, text);
        let e = PopulationPart::from_json(bad).unwrap_err();
        assert!(e.contains(want), "want '{want}' in: {e}");
    }
    let dir = std::env::temp_dir().join(format!("exoforge-part-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("bad.json");
    std::fs::write(&path, "[]").unwrap();
    let e = PopulationPart::read(&path).unwrap_err();
    assert!(e.message().contains("bad.json"), "{e}");
    std::fs::remove_dir_all(&dir).unwrap();
}
#[test]
fn sketch_json_round_trips_and_inconsistent_counts_are_refused() {
    let mut s = DdSketch::new(RELATIVE_ACCURACY).unwrap();
    (1..500).for_each(|k| s.add(f64::from(k) * 0.37));
    let text = serde_json::to_string(&s).unwrap();
    let back: DdSketch = serde_json::from_str(&text).unwrap();
    assert_eq!(back, s);
    assert_eq!(back.percentile(0.9), s.percentile(0.9));
    let tampered = text.replacen("\"count\":499", "\"count\":498", 1);
    assert_ne!(tampered, text);
    let err = serde_json::from_str::<DdSketch>(&tampered).unwrap_err();
    assert!(err.to_string().contains("do not add up"), "{err}");
}

#[test]
fn merged_accumulators_equal_one_accumulator() {
    let mut rng = SplitMix64::new(11);
    let values: Vec<f64> = (0..30_000)
        .map(|_| 80.0 * (0.25 * rng.normal_pair().0).exp())
        .collect();
    let mut whole = Accumulator::new();
    values.iter().for_each(|&v| whole.push(v));
    let mut parts: Vec<Accumulator> = values
        .chunks(7_001)
        .map(|c| {
            let mut a = Accumulator::new();
            c.iter().for_each(|&v| a.push(v));
            a
        })
        .collect();
    // Merged backwards, after a trip through JSON: chunks of 7 001 ≤ FILE_EXACT_CAP carry their
    // values, so the merge is exact; without them (a dropped field) the sketch answers.
    parts.reverse();
    let mut merged = Accumulator::new();
    let mut sketched = Accumulator::new();
    for p in &parts {
        let text = serde_json::to_string(p).unwrap();
        let back: Accumulator = serde_json::from_str(&text).unwrap();
        assert!(back.is_exact());
        merged.merge(&back).unwrap();
        let mut v: serde_json::Value = serde_json::from_str(&text).unwrap();
        v.as_object_mut().unwrap().remove("values");
        let bare: Accumulator = serde_json::from_value(v).unwrap();
        assert!(!bare.is_exact());
        sketched.merge(&bare).unwrap();
    }
    assert!(merged.is_exact());
    assert_eq!(
        merged.summary(&[0.05, 0.5, 0.95]).percentiles,
        whole.summary(&[0.05, 0.5, 0.95]).percentiles
    );
    let merged = sketched;
    let ps = [0.0, 0.05, 0.5, 0.95, 1.0];
    let (w, m) = (whole.summary(&ps), merged.summary(&ps));
    assert_eq!(w.n, m.n);
    assert_eq!((w.min, w.max), (m.min, m.max));
    assert!(
        (w.mean - m.mean).abs() <= 1e-15 * w.mean,
        "{} {}",
        w.mean,
        m.mean
    );
    assert!((w.sd - m.sd).abs() <= 1e-12 * w.sd, "{} {}", w.sd, m.sd);
    assert!(whole.is_exact());
    for (k, p) in ps.iter().enumerate() {
        let exact = w.percentiles[k];
        assert!(
            (m.percentiles[k] - exact).abs() <= RELATIVE_ACCURACY * exact,
            "P{p}: {} vs {exact}",
            m.percentiles[k]
        );
    }
    // The mean of identical values is the value, their SD zero, however they are merged.
    let (mut a, mut b) = (Accumulator::new(), Accumulator::new());
    (0..1000).for_each(|_| a.push(4.2));
    (0..333).for_each(|_| b.push(4.2));
    a.merge(&b).unwrap();
    let s = a.summary(&[0.5]);
    assert_eq!((s.mean, s.sd, s.percentiles[0]), (4.2, 0.0, 4.2));
}
