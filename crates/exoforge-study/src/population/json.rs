//! A population's coverage and shard as JSON, in one layout for every front end (the CLI's
//! `--format json` metadata, Python's `population(…)`): units and check names in the keys.

use super::{PopulationPart, PopulationSummary};
use exoforge_core::population::coverage::CHECKS;
use exoforge_core::population::JOINTS;
use serde_json::{json, Map, Value};

/// The percentiles of every statistics block (fractions), before the coverage target's.
pub const PERCENTILES: [f64; 5] = [0.05, 0.25, 0.5, 0.75, 0.95];

/// The coverage of the part's actuator set (`None` without one): subjects, covered, share and
/// its Wilson interval, the binding check, failures per joint and check, the scale that covers
/// the target share, and the set's limits (`null`: unlimited).
pub fn coverage_json(part: &PopulationPart, summary: &PopulationSummary) -> Option<Value> {
    let cr = summary.coverage.as_ref()?;
    let failures: Map<String, Value> = JOINTS
        .iter()
        .enumerate()
        .flat_map(|(j, name)| {
            CHECKS
                .iter()
                .enumerate()
                .map(move |(k, check)| (format!("{name}_{check}"), json!(cr.failures[j][k])))
        })
        .collect();
    let limits = part
        .stats
        .coverage
        .as_ref()
        .map(|c| c.capability.limits)
        .unwrap_or([[f64::INFINITY; 4]; 3]);
    Some(json!({
        "n": cr.n,
        "covered": cr.covered,
        "share": cr.share,
        "ci95": [cr.ci95_low, cr.ci95_high],
        "binding_check": cr.binding_check,
        "failures": failures,
        "target_share": cr.target_share,
        "scale_for_target": cr.scale_for_target,
        "limits": limits
            .iter()
            .map(|l| l.map(|x| if x.is_finite() { json!(x) } else { Value::Null }))
            .collect::<Vec<_>>(),
    }))
}

/// Which shard of the subjects the part holds.
pub fn shard_json(part: &PopulationPart) -> Value {
    json!({
        "index": part.shard.index,
        "count": part.shard.count,
        "start": part.subjects.start,
        "end": part.subjects.end,
        "total": part.subjects.total,
    })
}
