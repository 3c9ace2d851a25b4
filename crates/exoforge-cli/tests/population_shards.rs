//! `exoforge population --shard I/N --part FILE` and `exoforge population merge PARTS…` end to
//! end: the merged statistics equal one run's (counts and coverage exactly, means to 1e-12,
//! percentiles within the stated sketch bound), and bad merges exit 2 naming the file.

mod common;
use serde_json::Value;

fn run(args: &[&str]) -> (i32, String, String) {
    let out = common::exoforge(args);
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

fn json(args: &[&str]) -> Value {
    let mut a = vec!["--format", "json", "population"];
    a.extend_from_slice(args);
    let (code, out, err) = run(&a);
    assert_eq!(code, 0, "{args:?}: {err}");
    serde_json::from_str(&out).expect("json")
}

const STUDY: [&str; 7] = [
    "--sample",
    "3000",
    "--seed",
    "4",
    "--actuators-for",
    "male,1.738,86",
    "--no-progress",
];

/// Writes the parts of `n` shards into `dir`, returns their paths.
fn parts(dir: &std::path::Path, n: u64, extra: &[&str]) -> Vec<String> {
    (1..=n)
        .map(|i| {
            let path = dir.join(format!("part{i}.json")).display().to_string();
            let shard = format!("{i}/{n}");
            let v = json(&[&STUDY[..], extra, &["--shard", &shard, "--part", &path]].concat());
            assert_eq!(v["metadata"]["shard"]["index"], i);
            path
        })
        .collect()
}

#[test]
fn merged_shards_give_the_statistics_of_one_run() {
    let dir = tempfile::tempdir().unwrap();
    let whole = json(&STUDY);
    let mut files = parts(dir.path(), 3, &[]);
    files.reverse();
    let mut args = vec!["--format", "json", "population", "merge"];
    args.extend(files.iter().map(String::as_str));
    let (code, out, err) = run(&args);
    assert_eq!(code, 0, "{err}");
    let merged: Value = serde_json::from_str(&out).unwrap();
    // Shards of ≤ 10 000 values per group carry them: the merge's percentiles are exact, as in
    // the one run (larger shards: the sketch, below).
    assert_eq!(merged["metadata"]["percentile_accuracy"]["method"], "exact");
    assert_eq!(whole["metadata"]["percentile_accuracy"]["method"], "exact");
    let (a, b) = (
        &whole["metadata"]["statistics"],
        &merged["metadata"]["statistics"],
    );
    for group in ["male", "female", "all"] {
        for (metric, x) in a[group]["mean"].as_object().unwrap() {
            let get = |v: &Value, stat: &str| v[group][stat][metric].as_f64().unwrap();
            assert_eq!(get(a, "N"), get(b, "N"), "{group} {metric}");
            assert_eq!(get(a, "min"), get(b, "min"), "{group} {metric}");
            assert_eq!(get(a, "max"), get(b, "max"), "{group} {metric}");
            let mean = x.as_f64().unwrap();
            assert!((mean - get(b, "mean")).abs() <= 1e-12 * mean.abs());
            let sd = get(a, "SD");
            assert!((sd - get(b, "SD")).abs() <= 1e-10 * sd + 1e-15);
            for p in ["P5", "P50", "P95", "covering P95"] {
                let (u, v) = (get(a, p), get(b, p));
                assert!(
                    (u - v).abs() <= 1e-12 * u.abs(),
                    "{group} {metric} {p}: {u} vs {v}"
                );
            }
        }
    }
    let (ca, cb) = (
        &whole["metadata"]["coverage"],
        &merged["metadata"]["coverage"],
    );
    for key in [
        "n",
        "covered",
        "share",
        "ci95",
        "failures",
        "binding_check",
        "limits",
    ] {
        assert_eq!(ca[key], cb[key], "coverage {key}");
    }
    let (sa, sb) = (
        ca["scale_for_target"].as_f64().unwrap(),
        cb["scale_for_target"].as_f64().unwrap(),
    );
    assert!((sa / sb - 1.0).abs() <= 1e-12);
    assert!(merged["notes"]
        .as_array()
        .unwrap()
        .iter()
        .any(|n| n.as_str().unwrap().contains("percentiles exact")));
    // Parts without their values (a shard over 10 000 per group): the sketch, its bound stated.
    for f in &files {
        let mut v: Value = serde_json::from_str(&std::fs::read_to_string(f).unwrap()).unwrap();
        strip_values(&mut v);
        std::fs::write(f, v.to_string()).unwrap();
    }
    let mut args = vec!["population", "merge"];
    args.extend(files.iter().map(String::as_str));
    let (code, out, err) = run(&args);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("relative accuracy 0.001"), "{out}");
}

#[test]
fn bad_merges_exit_2_naming_the_file() {
    let dir = tempfile::tempdir().unwrap();
    let files = parts(dir.path(), 3, &[]);
    let other_seed = dir.path().join("other.json").display().to_string();
    json(&[
        "--sample",
        "3000",
        "--seed",
        "5",
        "--actuators-for",
        "male,1.738,86",
        "--no-progress",
        "--shard",
        "3/3",
        "--part",
        &other_seed,
    ]);
    let garbage = dir.path().join("garbage.json");
    std::fs::write(&garbage, "{\"hello\": 1}").unwrap();
    let garbage = garbage.display().to_string();
    let missing_file = dir.path().join("nope.json").display().to_string();
    let cases: Vec<(Vec<&str>, Vec<&str>)> = vec![
        (vec![&files[0], &files[1]], vec!["3/3 missing"]),
        (
            vec![&files[0], &files[1], &files[1], &files[2]],
            vec!["part2.json: shard 2/3 given twice (also", "part2.json)"],
        ),
        (
            vec![&files[0], &files[1], &other_seed],
            vec!["other.json", "different study"],
        ),
        (
            vec![&files[0], &garbage],
            vec!["garbage.json", "not an Exoforge population part"],
        ),
        (vec![&files[0], &missing_file], vec!["nope.json"]),
    ];
    for (given, wants) in cases {
        let mut args = vec!["population", "merge"];
        args.extend(given);
        let (code, _, err) = run(&args);
        assert_eq!(code, 2, "{args:?}: {err}");
        for want in wants {
            assert!(err.contains(want), "{args:?}: want '{want}' in {err}");
        }
    }
    // Bad shards and a shard without a part file.
    for shard in ["0/3", "4/3", "x"] {
        let (code, _, err) = run(&[
            "population",
            "--sample",
            "30",
            "--shard",
            shard,
            "--part",
            &files[0],
        ]);
        assert_eq!(code, 2, "{shard}: {err}");
        assert!(err.contains("shard"), "{err}");
    }
    let (code, _, err) = run(&["population", "--sample", "30", "--shard", "1/3"]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("--part"), "{err}");
}

/// Removes every accumulator's exact values from a part file's JSON.
fn strip_values(v: &mut Value) {
    match v {
        Value::Object(m) => {
            if m.contains_key("sketch") {
                m.remove("values");
            }
            m.values_mut().for_each(strip_values);
        }
        Value::Array(a) => a.iter_mut().for_each(strip_values),
        _ => {}
    }
}
