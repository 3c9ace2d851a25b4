//! The mergeable statistics of populations: DDSketch error bound against exact sorted
//! percentiles (property test), exact merges, compensated sums. (Serialized statistics and
//! merged accumulators: exoforge-study's tests/population_shards.rs.)

use exoforge_core::population::sketch::{DdSketch, MIN_INDEXABLE};
use exoforge_core::population::stats::{percentile_sorted, CompensatedSum, RELATIVE_ACCURACY};
use proptest::prelude::*;

/// The bound of the module docs: α·((1 − f)|x_lo| + f|x_hi|) around rank h = p (n − 1), plus
/// the zero bucket's absolute error and rounding of the bucket index.
fn bound(sorted: &[f64], p: f64, alpha: f64) -> f64 {
    let h = p * (sorted.len() - 1) as f64;
    let lo = h.floor() as usize;
    let hi = (lo + 1).min(sorted.len() - 1);
    let f = h - lo as f64;
    alpha * (1.0 + 1e-9) * ((1.0 - f) * sorted[lo].abs() + f * sorted[hi].abs()) + MIN_INDEXABLE
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]

    #[test]
    fn sketch_percentiles_are_within_the_relative_bound(
        exps in prop::collection::vec(-3.0f64..4.0, 1..1500),
        signs in prop::collection::vec(prop::bool::weighted(0.2), 1500),
        ps in prop::collection::vec(0.0f64..=1.0, 1..8),
        alpha in prop::sample::select(vec![1e-3, 1e-2, 0.05]),
    ) {
        let values: Vec<f64> = exps
            .iter()
            .zip(&signs)
            .map(|(e, neg)| if *neg { -(10f64.powf(*e)) } else { 10f64.powf(*e) })
            .collect();
        let mut s = DdSketch::new(alpha).unwrap();
        values.iter().for_each(|&v| s.add(v));
        let mut sorted = values.clone();
        sorted.sort_by(f64::total_cmp);
        for p in ps.iter().copied().chain([0.0, 0.5, 1.0]) {
            let exact = percentile_sorted(&sorted, p);
            let est = s.percentile(p);
            prop_assert!(
                (est - exact).abs() <= bound(&sorted, p, alpha),
                "p {p}: sketch {est} vs exact {exact} (α {alpha}, n {})", sorted.len()
            );
        }
    }

    #[test]
    fn merged_sketches_equal_the_sketch_of_all_values(
        values in prop::collection::vec(-1e3f64..1e3, 0..600),
        cut in 0usize..600,
    ) {
        let cut = cut.min(values.len());
        let sketch = |v: &[f64]| {
            let mut s = DdSketch::new(RELATIVE_ACCURACY).unwrap();
            v.iter().for_each(|&x| s.add(x));
            s
        };
        let whole = sketch(&values);
        let (a, b) = (sketch(&values[..cut]), sketch(&values[cut..]));
        let mut ab = a.clone();
        ab.merge(&b).unwrap();
        let mut ba = b.clone();
        ba.merge(&a).unwrap();
        prop_assert_eq!(&ab, &whole);
        prop_assert_eq!(&ba, &whole);
    }
}

#[test]
fn bucket_representatives_are_within_alpha_and_zero_and_negatives_are_kept() {
    let alpha = 0.01;
    let mut s = DdSketch::new(alpha).unwrap();
    s.add(100.0);
    let v = s.percentile(0.5);
    assert!((v / 100.0 - 1.0).abs() <= alpha, "{v}");
    assert_ne!(v, 100.0, "a representative, not the value");
    let mut s = DdSketch::new(alpha).unwrap();
    for x in [-5.0, 0.0, 0.0, 7.0] {
        s.add(x);
    }
    s.add(f64::NAN);
    assert_eq!(s.count(), 4);
    assert!((s.percentile(0.0) / -5.0 - 1.0).abs() <= alpha);
    assert_eq!(s.percentile(1.0 / 3.0), 0.0);
    assert!((s.percentile(1.0) / 7.0 - 1.0).abs() <= alpha);
    assert!(DdSketch::new(0.0).is_err() && DdSketch::new(0.9).is_err());
    let other = DdSketch::new(0.02).unwrap();
    assert!(s.merge(&other).is_err());
}

#[test]
fn compensated_sum_keeps_what_naive_summation_loses() {
    // Neumaier's example: 1 + 1e100 + 1 − 1e100 = 2; naive summation gives 0.
    let mut s = CompensatedSum::default();
    [1.0, 1e100, 1.0, -1e100].iter().for_each(|&x| s.add(x));
    assert_eq!(s.value(), 2.0);
    // Merged in another grouping: the same.
    let (mut a, mut b) = (CompensatedSum::default(), CompensatedSum::default());
    a.add(1e100);
    a.add(1.0);
    b.add(-1e100);
    b.add(1.0);
    a.merge(&b);
    assert_eq!(a.value(), 2.0);
}
