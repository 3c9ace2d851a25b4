//! Population requirements (`exoforge population`, `exoforge population merge`,
//! `exoforge.population`): the statistics per group in the layout of Kavalieros et al. (2022)
//! Tables 8–9, with the percentile method, the similarity-law share and the coverage of an
//! actuator set in the notes and metadata.

use crate::table::{Cell, Table};
use exoforge_study::core::population::stats::{Summary, EXACT_CAP, FILE_EXACT_CAP};
use exoforge_study::core::population::METRIC_NAMES;
use exoforge_study::population::json::{coverage_json, shard_json, PERCENTILES};
use exoforge_study::population::{PercentileAccuracy, PopulationPart, PopulationSummary};
use serde_json::{json, Value};

/// The statistics table, notes and metadata of a run or of merged parts.
pub fn statistics(part: &PopulationPart, target: f64) -> Table {
    let mut ps = PERCENTILES.to_vec();
    ps.push(target);
    let summary = part.summary(&ps, target);
    let mut report = tables(&summary, target);
    report.notes.extend(part.notes.iter().cloned());
    report.note(match summary.percentile_accuracy {
        PercentileAccuracy::Exact => {
            "percentiles exact: linear interpolation between order statistics (type 7)".to_string()
        }
        PercentileAccuracy::Sketch { relative_accuracy } => format!(
            "percentiles from a DDSketch (mergeable quantile sketch) of relative accuracy {relative_accuracy}: each within {} % of the exact type-7 percentile (exact up to {} values per group in one run, and in a merge of shards of at most {} values per group each)",
            100.0 * relative_accuracy,
            EXACT_CAP,
            FILE_EXACT_CAP
        ),
    });
    let by_similarity = part.stats.by_similarity;
    report.note(format!(
        "torques: {by_similarity} of {} subjects by the similarity law τ = μλ(τs + λτi) from one RNEA reference person per table (exact up to rounding; docs/population.md), the rest by their own RNEA",
        summary.subjects
    ));
    report
        .metadata
        .insert("subjects_by_similarity".into(), json!(by_similarity));
    report.metadata.insert(
        "percentile_accuracy".into(),
        serde_json::to_value(summary.percentile_accuracy).expect("serializes"),
    );
    if let Some(cr) = &summary.coverage {
        report.note(format!(
            "coverage of the actuator set: {:.2} % of {} subjects (95 % Wilson CI {:.2}–{:.2} %); binding check: {}; scale the whole set by {:.3} to cover {:.0} %",
            100.0 * cr.share,
            cr.n,
            100.0 * cr.ci95_low,
            100.0 * cr.ci95_high,
            cr.binding_check.as_deref().unwrap_or("none (all covered)"),
            cr.scale_for_target,
            100.0 * cr.target_share
        ));
    }
    if let Some(c) = coverage_json(part, &summary) {
        report.metadata.insert("coverage".into(), c);
    }
    report
        .metadata
        .insert("subjects".into(), json!(summary.subjects));
    report.metadata.insert("shard".into(), shard_json(part));
    report
}

/// Tables 8–9 layout: a block of rows per group (mean, SD, min, max, percentiles), one column
/// per metric; then the covering requirement and the paper's max + SD rule per metric.
/// `summary` has the percentiles [`PERCENTILES`] and then `target`.
fn tables(summary: &PopulationSummary, target: f64) -> Table {
    let mut columns = vec!["group".to_string(), "statistic".to_string()];
    columns.extend(METRIC_NAMES.iter().map(|s| s.to_string()));
    let mut r = Table::new(
        "Population requirements per group (kavalieros2022 Tables 8–9 layout)",
        columns,
    );
    let mut stats_json = serde_json::Map::new();
    let blocks = summary
        .groups
        .iter()
        .map(|(k, v)| (k.as_str(), v))
        .chain([("all", &summary.all)]);
    for (name, sums) in blocks {
        let sums: &Vec<Summary> = sums;
        let mut rows: Vec<(String, Vec<f64>)> = vec![
            ("N".into(), sums.iter().map(|s| s.n as f64).collect()),
            ("mean".into(), sums.iter().map(|s| s.mean).collect()),
            ("SD".into(), sums.iter().map(|s| s.sd).collect()),
            ("min".into(), sums.iter().map(|s| s.min).collect()),
            ("max".into(), sums.iter().map(|s| s.max).collect()),
        ];
        for (k, p) in PERCENTILES.iter().enumerate() {
            rows.push((
                format!("P{}", (p * 100.0).round()),
                sums.iter().map(|s| s.percentiles[k]).collect(),
            ));
        }
        rows.push((
            format!("covering P{}", target * 100.0),
            sums.iter()
                .map(|s| s.percentiles[PERCENTILES.len()])
                .collect(),
        ));
        rows.push((
            "paper rule max + SD".into(),
            sums.iter().map(|s| s.max + s.sd).collect(),
        ));
        let mut gj = serde_json::Map::new();
        for (stat, values) in &rows {
            let mut row: Vec<Cell> = vec![name.into(), stat.as_str().into()];
            // A count is printed as a whole number.
            row.extend(values.iter().map(|&v| {
                if stat == "N" {
                    Cell::Integer(v as i64)
                } else {
                    Cell::from(v)
                }
            }));
            r.push(row);
            gj.insert(
                stat.clone(),
                Value::Object(
                    METRIC_NAMES
                        .iter()
                        .zip(values)
                        // A count as a whole number, as in the table.
                        .map(|(k, v)| {
                            let v = if stat == "N" {
                                json!(*v as u64)
                            } else {
                                json!(v)
                            };
                            ((*k).to_string(), v)
                        })
                        .collect(),
                ),
            );
        }
        stats_json.insert(name.to_string(), Value::Object(gj));
    }
    r.note(format!("covering P{}: the smallest value of each requirement met by that share of the group (marginal, per metric; a set covering every metric at once needs the coverage scale below); paper rule: the group maximum + one SD (kavalieros2022 §3, for comparison)", target * 100.0));
    r.note("SD: sample SD (n − 1); mean from a compensated (Neumaier) sum, SD by Welford / Chan et al.");
    r.metadata
        .insert("statistics".into(), Value::Object(stats_json));
    r
}
