//! The studio's safety rules over plain HTTP (the router called in-process): escaping of every
//! user-supplied string, the upload limit, the same-origin check, and a bad input changing
//! nothing.

mod common;

use axum::body::{to_bytes, Body};
use axum::http::{header, Request, StatusCode};
use common::{catalog_keys, multipart, studio, HOST, ORIGIN, QDD_MORE};
use exoforge_studio::{router, UPLOAD_LIMIT_BYTES};
use std::sync::Arc;
use tower::ServiceExt;

async fn send(app: &axum::Router, req: Request<Body>) -> (StatusCode, String) {
    let res = app.clone().oneshot(req).await.unwrap();
    let status = res.status();
    let body = to_bytes(res.into_body(), usize::MAX).await.unwrap();
    (status, String::from_utf8_lossy(&body).into_owned())
}

fn get(uri: &str) -> Request<Body> {
    Request::get(uri)
        .header(header::HOST, HOST)
        .body(Body::empty())
        .unwrap()
}

fn post(
    uri: &str,
    origin: Option<&str>,
    fields: &[(&str, &str)],
    files: &[(&str, &str, &[u8])],
) -> Request<Body> {
    let (ct, body) = multipart(fields, files);
    let mut r = Request::post(uri)
        .header(header::HOST, HOST)
        .header(header::CONTENT_TYPE, ct)
        .header(header::CONTENT_LENGTH, body.len());
    if let Some(o) = origin {
        r = r.header(header::ORIGIN, o);
    }
    r.body(Body::from(body)).unwrap()
}

const XSS: &str = "<script>alert(1)</script>";

fn assert_escaped(what: &str, html: &str) {
    assert!(
        !html.contains("<script>alert"),
        "{what}: raw <script> from user input:\n{}",
        &html[html.find("<script>alert").unwrap_or(0).saturating_sub(200)..][..400.min(html.len())]
    );
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn script_in_a_part_name_a_file_name_and_a_note_is_escaped_in_every_view() {
    let dir = tempfile::tempdir().unwrap();
    let (s, _) = studio(dir.path());
    let app = router(Arc::clone(&s));
    // A part whose name, manufacturer and source are markup; it passes validation.
    let part = format!("{XSS}QDD");
    let (st, html) = send(
        &app,
        post(
            "/catalog/add",
            Some(ORIGIN),
            &[
                ("category", "motor"),
                ("part", &part),
                ("kind", "quasi-direct-drive"),
                ("manufacturer", XSS),
                ("peak_torque_Nm", "120"),
                ("rotor_inertia_gcm2", "564.5"),
                ("mass_g", "700"),
                ("source", XSS),
                ("more", QDD_MORE),
            ],
            &[],
        ),
    )
    .await;
    assert_eq!(st, StatusCode::OK, "{html}");
    assert!(
        html.contains("&lt;script&gt;alert(1)&lt;/script&gt;QDD"),
        "the part is listed, escaped"
    );
    assert_escaped("catalog panel", &html);
    // Its fields.
    let (_, html) = send(
        &app,
        get(&format!(
            "/catalog/part?key={}",
            "%3Cscript%3Ealert(1)%3C%2Fscript%3EQDD"
        )),
    )
    .await;
    assert!(html.contains("&lt;script&gt;"), "{html}");
    assert_escaped("part fields", &html);
    // An exoskeleton uploaded under a markup file name, named with markup inside.
    let exo = exoforge_study::exoskeleton::EXAMPLE_EXOSKELETON_TOML.replacen(
        "name = \"",
        &format!("name = \"{XSS}"),
        1,
    );
    assert!(exo.contains(XSS), "the example names its exoskeleton");
    let (st, json) = send(
        &app,
        post(
            "/study",
            Some(ORIGIN),
            &[],
            &[("exoskeleton_file", &format!("{XSS}.toml"), exo.as_bytes())],
        ),
    )
    .await;
    assert_eq!(st, StatusCode::OK, "{json}");
    let v: serde_json::Value = serde_json::from_str(&json).unwrap();
    for key in ["results", "study"] {
        let h = v[key].as_str().unwrap();
        assert!(
            h.contains("&lt;script&gt;"),
            "{key} shows the names, escaped"
        );
        assert_escaped(key, h);
    }
    // The new part is a candidate, listed under its escaped name (it is lighter than the
    // bundled AK80-64 it copies, so it is chosen).
    assert!(
        v["results"]
            .as_str()
            .unwrap()
            .contains("class=\"motor\">&lt;script&gt;alert(1)&lt;/script&gt;QDD"),
        "the added part is chosen"
    );
    // A saved study whose name and note are markup.
    let (st, html) = send(
        &app,
        post(
            "/runs/save",
            Some(ORIGIN),
            &[("name", XSS), ("note", XSS)],
            &[],
        ),
    )
    .await;
    assert_eq!(st, StatusCode::OK, "{html}");
    assert_eq!(
        html.matches("&lt;script&gt;alert(1)&lt;/script&gt;")
            .count(),
        2,
        "{html}"
    );
    assert_escaped("saved panel", &html);
    // Every view of the page, the exports and the report.
    for uri in [
        "/",
        "/?run=1",
        "/catalog",
        "/runs",
        "/export/report.html",
        "/design/checks?joint=0&index=0",
    ] {
        let (st, html) = send(&app, get(uri)).await;
        assert_eq!(st, StatusCode::OK, "{uri}: {html}");
        assert_escaped(uri, &html);
    }
    // The user's own combination at every joint: the study's `compare`, escaped.
    let (st, html) = send(
        &app,
        get("/design/checks?joint=0&pair=%3Cscript%3Ealert(1)%3C%2Fscript%3EQDD"),
    )
    .await;
    assert_eq!(st, StatusCode::OK, "{html}");
    assert!(
        html.contains("at every joint, with its own mass on the model"),
        "{html}"
    );
    assert_escaped("compare", &html);
    let (st, html) = send(&app, get("/design/checks?joint=0&pair=NO-SUCH%2BPART")).await;
    assert_eq!(st, StatusCode::UNPROCESSABLE_ENTITY);
    assert!(html.contains("no motor &#39;NO-SUCH&#39;"), "{html}");
    let (_, report) = send(&app, get("/export/report.html")).await;
    assert!(
        report.contains("&lt;script&gt;alert(1)&lt;/script&gt;QDD"),
        "the report names the part, escaped"
    );
    // A rejected add echoes what was typed, escaped.
    let (st, html) = send(
        &app,
        post(
            "/catalog/add",
            Some(ORIGIN),
            &[("category", "motor"), ("part", XSS), ("mass_g", XSS)],
            &[],
        ),
    )
    .await;
    assert_eq!(st, StatusCode::UNPROCESSABLE_ENTITY);
    assert!(
        html.contains("cat-err-mass_g"),
        "the problem sits at its field: {html}"
    );
    assert_escaped("rejected add", &html);
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn an_upload_over_the_limit_is_refused_with_a_clear_413() {
    let dir = tempfile::tempdir().unwrap();
    let (s, catalog) = studio(dir.path());
    let app = router(s);
    let before = catalog_keys(&catalog);
    let big = vec![b'1'; UPLOAD_LIMIT_BYTES + 1024];
    // With a Content-Length (what browsers send): refused before the body is read.
    let (st, html) = send(
        &app,
        post(
            "/catalog/import",
            Some(ORIGIN),
            &[],
            &[("csv", "big.csv", &big)],
        ),
    )
    .await;
    assert_eq!(st, StatusCode::PAYLOAD_TOO_LARGE);
    assert!(html.contains("upload too large: at most 20 MB"), "{html}");
    // Without one (chunked): refused while reading, with the same message.
    let (ct, body) = multipart(&[], &[("motion_file", "big.csv", &big)]);
    let req = Request::post("/study")
        .header(header::HOST, HOST)
        .header(header::ORIGIN, ORIGIN)
        .header(header::CONTENT_TYPE, ct)
        .body(Body::from(body))
        .unwrap();
    let (st, html) = send(&app, req).await;
    assert_eq!(st, StatusCode::PAYLOAD_TOO_LARGE, "{html}");
    assert!(html.contains("upload too large: at most 20 MB"), "{html}");
    assert_eq!(catalog_keys(&catalog), before, "nothing changed");
    // Just under the limit is read (and then judged on its content).
    let fine = b"part,category\n";
    let (st, _) = send(
        &app,
        post(
            "/catalog/import",
            Some(ORIGIN),
            &[],
            &[("csv", "small.csv", fine)],
        ),
    )
    .await;
    assert_ne!(st, StatusCode::PAYLOAD_TOO_LARGE);
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_state_changing_request_from_another_origin_is_refused_and_changes_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let (s, catalog) = studio(dir.path());
    let app = router(s);
    let before = catalog_keys(&catalog);
    let victim = "AK80-64 KV80";
    assert!(before.iter().any(|k| k == victim));
    let add = [
        ("category", "motor"),
        ("part", "FOREIGN-1"),
        ("kind", "quasi-direct-drive"),
        ("peak_torque_Nm", "120"),
        ("mass_g", "700"),
        ("more", QDD_MORE),
    ];
    for origin in [
        None,
        Some("http://evil.example"),
        Some("http://127.0.0.1:9999"),
        Some("null"),
    ] {
        for (uri, fields) in [
            ("/catalog/add", &add[..]),
            ("/catalog/remove", &[("key", victim)][..]),
            ("/runs/save", &[("name", "x")][..]),
            ("/study", &[("mass_kg", "95")][..]),
        ] {
            let (st, html) = send(&app, post(uri, origin, fields, &[])).await;
            assert_eq!(st, StatusCode::FORBIDDEN, "{uri} from {origin:?}: {html}");
            assert!(html.contains("must come from this page"), "{html}");
        }
    }
    assert_eq!(catalog_keys(&catalog), before, "catalog unchanged");
    // The page's own origin is accepted.
    let (st, html) = send(&app, post("/catalog/add", Some(ORIGIN), &add, &[])).await;
    assert_eq!(st, StatusCode::OK, "{html}");
    assert!(catalog_keys(&catalog).iter().any(|k| k == "FOREIGN-1"));
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_bad_input_is_an_inline_error_and_changes_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let (s, catalog) = studio(dir.path());
    let app = router(s);
    let (st, page) = send(&app, get("/")).await;
    assert_eq!(st, StatusCode::OK);
    let chosen = |html: &str| {
        html.split("class=\"motor\">")
            .nth(1)
            .and_then(|t| t.split('<').next())
            .unwrap_or("")
            .to_string()
    };
    let motor = chosen(&page);
    assert!(!motor.is_empty(), "the default design chooses a motor");
    // An out-of-range stature: 422, the study library's message at the stature field.
    for (stature, expect) in [("9", "out of range"), ("tall", "'tall' is not a number")] {
        let (st, json) = send(
            &app,
            post(
                "/study",
                Some(ORIGIN),
                &[
                    ("person", "table"),
                    ("sex", "male"),
                    ("stature_m", stature),
                    ("mass_kg", "80"),
                ],
                &[],
            ),
        )
        .await;
        assert_eq!(st, StatusCode::UNPROCESSABLE_ENTITY, "{json}");
        let v: serde_json::Value = serde_json::from_str(&json).unwrap();
        assert_eq!(v["error"]["field"], "stature_m", "{json}");
        assert!(
            v["error"]["message"].as_str().unwrap().contains(expect),
            "{json}"
        );
    }
    // The current study is still the default one.
    let (_, again) = send(&app, get("/")).await;
    assert_eq!(chosen(&again), motor);
    assert!(
        again.contains("name=\"mass_kg\" id=\"f-mass_kg\" value=\"56.7\""),
        "the trial subject's mass is still shown"
    );
    // A rejected catalog add: the problem next to its field, the catalog unchanged.
    let before = catalog_keys(&catalog);
    let (st, html) = send(
        &app,
        post(
            "/catalog/add",
            Some(ORIGIN),
            &[
                ("category", "motor"),
                ("part", "BAD-1"),
                ("kind", "frameless"),
                ("mass_g", "-5"),
            ],
            &[],
        ),
    )
    .await;
    assert_eq!(st, StatusCode::UNPROCESSABLE_ENTITY);
    assert!(html.contains("id=\"cat-err-mass_g\""), "{html}");
    assert!(html.contains("must be &gt; 0"), "{html}");
    assert!(html.contains("value=\"BAD-1\""), "what was typed is kept");
    assert_eq!(catalog_keys(&catalog), before);
    // An import with one bad row imports nothing.
    let csv = b"category,part,kind,peak_torque_Nm,mass_g\nmotor,GOOD-1,frameless,2,400\nmotor,BAD-2,frameless,2,-1\n";
    let (st, html) = send(
        &app,
        post(
            "/catalog/import",
            Some(ORIGIN),
            &[],
            &[("csv", "two.csv", csv)],
        ),
    )
    .await;
    assert_eq!(st, StatusCode::UNPROCESSABLE_ENTITY, "{html}");
    assert!(html.contains("BAD-2"), "{html}");
    assert_eq!(catalog_keys(&catalog), before, "all or nothing");
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn an_uploaded_motion_population_and_hydraulics_are_library_results() {
    let dir = tempfile::tempdir().unwrap();
    let (s, catalog) = studio(dir.path());
    let app = router(s);
    // A cycle-normalised joint-angle file (no force plate, no subject): the person is given.
    let csv = std::fs::read(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../data/examples/winter_walking_angles.csv"
    ))
    .unwrap();
    let fields = [
        ("person", "table"),
        ("sex", "female"),
        ("stature_m", "1.65"),
        ("mass_kg", "60"),
        ("cycle_duration_s", "0.987"),
    ];
    let (st, json) = send(
        &app,
        post(
            "/study",
            Some(ORIGIN),
            &fields,
            &[("motion_file", "my walk.csv", &csv)],
        ),
    )
    .await;
    assert_eq!(st, StatusCode::OK, "{json}");
    let v: serde_json::Value = serde_json::from_str(&json).unwrap();
    assert!(
        v["study"]
            .as_str()
            .unwrap()
            .contains("uploaded: my walk.csv"),
        "the upload is the chosen motion"
    );
    assert!(v["results"]
        .as_str()
        .unwrap()
        .contains("no force plate: estimated from the motion&#39;s kinematics"));
    // The same numbers as the library on the same file.
    let kept = dir.path().join("my_walk.csv");
    let cfg = exoforge_study::io::design_toml::DesignFile {
        motion: Some(kept.display().to_string()),
        cycle_duration_s: Some(0.987),
        person: Some(exoforge_study::io::design_toml::PersonFile {
            sex: Some("female".into()),
            stature_m: Some(1.65),
            mass_kg: Some(60.0),
            bsp: None,
        }),
        ..Default::default()
    };
    let t = exoforge_study::design::study_from_file(&cfg, None)
        .unwrap()
        .prepare()
        .unwrap()
        .torques()
        .unwrap();
    assert!(v["results"].as_str().unwrap().contains(&format!(
        "<td class=\"peak\">{:.2}</td>",
        t.joints[0].peak_abs_torque_nm
    )));
    // Hydraulic sizing of that study.
    let (st, html) = send(&app, get("/hydraulics")).await;
    assert_eq!(st, StatusCode::OK, "{html}");
    assert!(
        html.contains("peak pressure (MPa)") && html.matches("<svg").count() == 3,
        "{html}"
    );
    // A population run in the background: progress, then coverage and histograms.
    let (st, html) = send(
        &app,
        post(
            "/population",
            Some(ORIGIN),
            &[
                ("n", "300"),
                ("seed", "7"),
                ("sex", "male"),
                ("stature_m", "1.90"),
                ("mass_kg", "100"),
            ],
            &[],
        ),
    )
    .await;
    assert_eq!(st, StatusCode::OK, "{html}");
    let start = std::time::Instant::now();
    let done = loop {
        let (_, html) = send(&app, get("/population")).await;
        if html.contains("population-result") || html.contains("field-error") {
            break html;
        }
        assert!(
            start.elapsed().as_secs() < 120,
            "the population run did not finish"
        );
        tokio::time::sleep(std::time::Duration::from_millis(100)).await;
    };
    assert!(done.contains("300 subjects"), "{done}");
    assert!(done.contains("id=\"coverage\""), "{done}");
    assert_eq!(
        done.matches("class=\"histogram\"").count(),
        6,
        "peak torque and power of three joints"
    );
    let (st, html) = send(
        &app,
        post(
            "/population",
            Some(ORIGIN),
            &[
                ("n", "0"),
                ("seed", "1"),
                ("stature_m", "1.8"),
                ("mass_kg", "80"),
            ],
            &[],
        ),
    )
    .await;
    assert_eq!(st, StatusCode::UNPROCESSABLE_ENTITY, "{html}");
    assert!(!catalog_keys(&catalog).is_empty());
}

/// The control panel is the study's control pipeline: the same Table V tracking errors as
/// `exoforge_study::control::simulate_scenario` on the bundled LIMPACT scenario.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn the_control_panel_shows_the_libraries_table_v_metrics() {
    let dir = tempfile::tempdir().unwrap();
    let (s, _catalog) = studio(dir.path());
    let app = router(s);
    let (st, html) = send(&app, get("/control")).await;
    assert_eq!(st, StatusCode::OK, "{html}");
    let (source, text) = exoforge_study::control::LIMPACT_EXAMPLE;
    let scenario = exoforge_study::control::scenario_from_text(source, text, false).unwrap();
    let run = exoforge_study::control::simulate_scenario(scenario, source, Some("slow")).unwrap();
    assert_eq!(run.runs.len(), 1);
    for m in &run.runs[0].metrics {
        assert!(
            html.contains(&format!("{:.4}", m.tracking_error_rad)),
            "{}: {html}",
            m.joint
        );
    }
    assert!(html.contains("tracking error (rad)"));
}
