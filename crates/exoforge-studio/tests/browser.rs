//! The studio's journeys in a real browser: headless Chromium driven through chromedriver
//! (fantoccini). Each journey runs against its own server on port 0 with its own temporary
//! catalog; expectations come from the study library called directly on the same inputs.
//! Screenshots go to `target/studio-screenshots/`. No JavaScript error may occur in any journey
//! (the page's `window.onerror` / `unhandledrejection` / CSP-violation hooks collect them).
//!
//! Needs `/usr/bin/chromedriver` and `/usr/bin/chromium` (Debian `chromium-driver`, installed
//! by `.ci/run`); without them the test fails, unless `EXOFORGE_SKIP_BROWSER=1`.

mod common;

use common::{studio, QDD_MORE};
use exoforge_study::catalog::CatalogChoice;
use exoforge_study::catalog_db::DataPolicy;
use exoforge_study::design::{design_from_file, study_from_file, DesignRun};
use exoforge_study::io::design_toml::{DesignFile, PersonFile};
use fantoccini::elements::Element;
use fantoccini::key::Key;
use fantoccini::{Client, ClientBuilder, Locator};
use serde_json::{json, Value};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

const CHROMEDRIVER: &str = "/usr/bin/chromedriver";
const CHROMIUM: &str = "/usr/bin/chromium";

struct Driver(Child);

impl Drop for Driver {
    fn drop(&mut self) {
        let _ = self.0.kill();
        let _ = self.0.wait();
    }
}

fn free_port() -> u16 {
    std::net::TcpListener::bind("127.0.0.1:0")
        .unwrap()
        .local_addr()
        .unwrap()
        .port()
}

fn screenshots_dir() -> PathBuf {
    let target = std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| Path::new(env!("CARGO_MANIFEST_DIR")).join("../../target"));
    let dir = target.join("studio-screenshots");
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// A server over its own catalog, on port 0; returns its base URL and catalog path.
async fn server(dir: &Path) -> (String, PathBuf) {
    let (s, catalog) = studio(dir);
    let listener = tokio::net::TcpListener::bind("127.0.0.1:0").await.unwrap();
    let addr = listener.local_addr().unwrap();
    tokio::spawn(exoforge_studio::serve(listener, s));
    (format!("http://{addr}"), catalog)
}

async fn js(c: &Client, script: &str) -> Value {
    c.execute(script, vec![]).await.unwrap()
}

async fn generation(c: &Client) -> u64 {
    js(c, "return Number(document.body.dataset.generation || 0);")
        .await
        .as_u64()
        .unwrap_or(0)
}

/// Waits until the page has applied a server response after generation `g`.
#[track_caller]
fn after(c: &Client, g: u64) -> impl std::future::Future<Output = ()> + '_ {
    let at = std::panic::Location::caller();
    async move {
        let start = Instant::now();
        while generation(c).await <= g {
            assert!(
                start.elapsed() < Duration::from_secs(60),
                "the page did not update (waiting at {at})"
            );
            tokio::time::sleep(Duration::from_millis(20)).await;
        }
    }
}

async fn open(c: &Client, url: &str) {
    c.goto(url).await.unwrap();
    let start = Instant::now();
    while js(
        c,
        "return document.body && document.body.dataset.ready === '1' && !!window.__exoforge;",
    )
    .await
        != json!(true)
    {
        assert!(
            start.elapsed() < Duration::from_secs(60),
            "the page did not load its script"
        );
        tokio::time::sleep(Duration::from_millis(20)).await;
    }
}

async fn el(c: &Client, css: &str) -> Element {
    c.wait()
        .at_most(Duration::from_secs(30))
        .for_element(Locator::Css(css))
        .await
        .unwrap_or_else(|e| panic!("{css}: {e}"))
}

/// The element's text content (also of a panel in a tab not shown).
async fn text(c: &Client, css: &str) -> String {
    let e = el(c, css).await;
    let v = c
        .execute(
            "return arguments[0].textContent;",
            vec![serde_json::to_value(&e).unwrap()],
        )
        .await
        .unwrap();
    v.as_str().unwrap_or("").trim().to_string()
}

/// Types `value` into the input (replacing what is there) and leaves it, as a user does.
async fn type_into(c: &Client, css: &str, value: &str) {
    let e = el(c, css).await;
    c.execute(
        "arguments[0].focus(); arguments[0].select();",
        vec![serde_json::to_value(&e).unwrap()],
    )
    .await
    .unwrap();
    e.send_keys(&format!(
        "{}{value}{}",
        char::from(Key::Backspace),
        char::from(Key::Tab)
    ))
    .await
    .unwrap();
}

async fn shot(c: &Client, name: &str) {
    let png = c.screenshot().await.unwrap();
    std::fs::write(screenshots_dir().join(format!("{name}.png")), png).unwrap();
}

async fn no_js_errors(c: &Client, journey: &str) {
    let errors = js(
        c,
        "return window.__exoforge ? window.__exoforge.errors : ['the page script did not run'];",
    )
    .await;
    assert_eq!(errors, json!([]), "{journey}: JavaScript errors");
}

fn design(catalog: &Path, person: Option<PersonFile>) -> DesignRun {
    let cfg = DesignFile {
        person,
        ..Default::default()
    };
    design_from_file(
        &cfg,
        None,
        CatalogChoice::Path(catalog.to_path_buf()),
        DataPolicy::DEFAULT,
        None,
        None,
        &|_, _, _| {},
    )
    .unwrap()
}

fn chosen_motor(d: &DesignRun, k: usize) -> String {
    d.outcome.design[k].map_or("NONE PASSES".into(), |c| {
        d.parts.motor_specs[c.motor].key.clone()
    })
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn big_person() -> PersonFile {
    PersonFile {
        sex: Some("male".into()),
        stature_m: Some(1.80),
        mass_kg: Some(95.0),
        bsp: None,
    }
}

/// Open with no arguments: the default design (as `exoforge design`), then the recompute
/// and round-trip figures of the default study.
async fn default_design(c: &Client) {
    let dir = tempfile::tempdir().unwrap();
    let (url, catalog) = server(dir.path()).await;
    open(c, &url).await;
    let expected = design(&catalog, None);
    for (k, j) in expected.model.joints.iter().enumerate() {
        assert_eq!(
            text(c, &format!("#chosen tr[data-joint='{}'] td.motor", j.name)).await,
            chosen_motor(&expected, k)
        );
    }
    assert_eq!(
        el(c, "#f-mass_kg")
            .await
            .prop("value")
            .await
            .unwrap()
            .as_deref(),
        Some("56.7")
    );
    shot(c, "1-default-torques").await;
    el(c, "nav.tabs button[data-tab='design']")
        .await
        .click()
        .await
        .unwrap();
    shot(c, "1-default-design").await;
    // Live recompute of the default study: the supply voltage typed as its default (48 V)
    // and cleared (the default again) re-runs the same study.
    js(c, "window.__exoforge.timings = [];").await;
    for i in 0..12 {
        let g = generation(c).await;
        type_into(c, "#f-supply_voltage_v", if i % 2 == 0 { "48" } else { "" }).await;
        after(c, g).await;
    }
    let t = js(c, "return window.__exoforge.timings;").await;
    let t = t.as_array().unwrap();
    assert_eq!(t.len(), 12, "{t:?}");
    let server: Vec<f64> = t
        .iter()
        .skip(2)
        .map(|x| x["recompute_ms"].as_f64().unwrap())
        .collect();
    let round: Vec<f64> = t
        .iter()
        .skip(2)
        .map(|x| x["round_trip_ms"].as_f64().unwrap())
        .collect();
    println!(
        "STUDIO TIMING (default study, {} build, median of 10): server recompute {:.1} ms (min {:.1}, max {:.1}); browser round trip {:.1} ms (min {:.1}, max {:.1})",
        if cfg!(debug_assertions) { "debug" } else { "release" },
        median(server.clone()),
        server.iter().cloned().fold(f64::INFINITY, f64::min),
        server.iter().cloned().fold(0.0, f64::max),
        median(round.clone()),
        round.iter().cloned().fold(f64::INFINITY, f64::min),
        round.iter().cloned().fold(0.0, f64::max),
    );
    for (k, j) in expected.model.joints.iter().enumerate() {
        assert_eq!(
            text(c, &format!("#chosen tr[data-joint='{}'] td.motor", j.name)).await,
            chosen_motor(&expected, k),
            "the same study"
        );
    }
    no_js_errors(c, "default design").await;
}

/// 56.7 kg → 95 kg (stature 1.80 m): the torques and the chosen parts change, to the
/// library's numbers for that person.
async fn heavier_person(c: &Client) {
    let dir = tempfile::tempdir().unwrap();
    let (url, catalog) = server(dir.path()).await;
    open(c, &url).await;
    let before = text(c, "#torque-table tr[data-joint='hip'] td.peak").await;
    let g = generation(c).await;
    type_into(c, "#f-stature_m", "1.80").await;
    after(c, g).await;
    let g = generation(c).await;
    type_into(c, "#f-mass_kg", "95").await;
    after(c, g).await;
    let cfg = DesignFile {
        person: Some(big_person()),
        ..Default::default()
    };
    let torques = study_from_file(&cfg, None)
        .unwrap()
        .prepare()
        .unwrap()
        .torques()
        .unwrap();
    for j in &torques.joints {
        assert_eq!(
            text(
                c,
                &format!("#torque-table tr[data-joint='{}'] td.peak", j.joint)
            )
            .await,
            format!("{:.2}", j.peak_abs_torque_nm),
            "{} peak torque is the library's",
            j.joint
        );
    }
    assert_ne!(
        text(c, "#torque-table tr[data-joint='hip'] td.peak").await,
        before,
        "the torques changed"
    );
    let expected = design(&catalog, Some(big_person()));
    let default = design(&catalog, None);
    let mut changed = false;
    for (k, j) in expected.model.joints.iter().enumerate() {
        let shown = text(c, &format!("#chosen tr[data-joint='{}'] td.motor", j.name)).await;
        assert_eq!(shown, chosen_motor(&expected, k));
        changed |= shown != chosen_motor(&default, k);
    }
    assert!(changed, "the chosen parts changed");
    assert_eq!(
        el(c, "#f-person")
            .await
            .prop("value")
            .await
            .unwrap()
            .as_deref(),
        Some("table")
    );
    el(c, "nav.tabs button[data-tab='design']")
        .await
        .click()
        .await
        .unwrap();
    shot(c, "2-mass-95kg-design").await;
    no_js_errors(c, "heavier person").await;
}

/// A motor added in the Catalog panel is among the candidates (chosen, being lighter).
async fn added_motor_is_a_candidate(c: &Client) {
    let dir = tempfile::tempdir().unwrap();
    let (url, _catalog) = server(dir.path()).await;
    open(c, &url).await;
    el(c, "nav.tabs button[data-tab='catalog']")
        .await
        .click()
        .await
        .unwrap();
    for (id, v) in [
        ("part", "STUDIO-QDD-1"),
        ("kind", "quasi-direct-drive"),
        ("manufacturer", "Studio test"),
        ("peak_torque_Nm", "120"),
        ("rotor_inertia_gcm2", "564.5"),
        ("mass_g", "700"),
        ("source", "browser test, figures of AK80-64 KV80"),
    ] {
        el(c, &format!("#cat-{id}"))
            .await
            .send_keys(v)
            .await
            .unwrap();
    }
    el(c, "#cat-more").await.send_keys(QDD_MORE).await.unwrap();
    let g = generation(c).await;
    el(c, "#catalog-add button").await.click().await.unwrap();
    after(c, g).await;
    assert_eq!(
        text(c, "#catalog-message").await,
        "added STUDIO-QDD-1 (motor)"
    );
    shot(c, "3-catalog-added").await;
    el(c, "nav.tabs button[data-tab='design']")
        .await
        .click()
        .await
        .unwrap();
    el(c, "input.filter[data-table='cand-0']")
        .await
        .send_keys("STUDIO-QDD")
        .await
        .unwrap();
    let visible = js(c, "return Array.from(document.querySelectorAll('#cand-0 tbody tr')).filter(r => !r.hidden).map(r => r.querySelector('td.name').textContent);").await;
    assert_eq!(
        visible,
        json!(["STUDIO-QDD-1"]),
        "found among the hip's candidates"
    );
    assert_eq!(
        text(c, "#chosen tr[data-joint='hip'] td.motor").await,
        "STUDIO-QDD-1"
    );
    // Its every check, opened from its row.
    let g = generation(c).await;
    el(c, "#cand-0 tbody tr:not([hidden]) button.checks")
        .await
        .click()
        .await
        .unwrap();
    after(c, g).await;
    assert!(text(c, "#cand-0 tr.expanded caption")
        .await
        .contains("STUDIO-QDD-1"));
    shot(c, "3-candidate-checks").await;
    no_js_errors(c, "added motor").await;
}

/// An invalid stature: the inline error, nothing changed (results and catalog).
async fn invalid_stature(c: &Client) {
    let dir = tempfile::tempdir().unwrap();
    let (url, catalog) = server(dir.path()).await;
    open(c, &url).await;
    let keys = common::catalog_keys(&catalog);
    let results = js(c, "return document.getElementById('results').innerHTML;").await;
    let g = generation(c).await;
    type_into(c, "#f-stature_m", "9").await;
    after(c, g).await;
    let msg = text(c, "#err-stature_m").await;
    assert!(msg.contains("stature_m = 9 is out of range"), "{msg}");
    assert_eq!(
        el(c, "#f-stature_m")
            .await
            .attr("aria-invalid")
            .await
            .unwrap()
            .as_deref(),
        Some("true")
    );
    assert_eq!(
        js(c, "return document.getElementById('results').innerHTML;").await,
        results,
        "the results are unchanged"
    );
    assert_eq!(
        common::catalog_keys(&catalog),
        keys,
        "the catalog is unchanged"
    );
    shot(c, "4-invalid-stature").await;
    no_js_errors(c, "invalid stature").await;
}

/// Save a study, reload the page, reopen it; then download its report.
async fn save_reopen_and_report(c: &Client) {
    let dir = tempfile::tempdir().unwrap();
    let (url, _catalog) = server(dir.path()).await;
    open(c, &url).await;
    let g = generation(c).await;
    type_into(c, "#f-safety_factor", "1.3").await;
    after(c, g).await;
    let motor_saved = text(c, "#chosen tr[data-joint='hip'] td.motor").await;
    el(c, "nav.tabs button[data-tab='saved']")
        .await
        .click()
        .await
        .unwrap();
    el(c, "#save-name")
        .await
        .send_keys("safety factor 1.3")
        .await
        .unwrap();
    el(c, "#save-note")
        .await
        .send_keys("journey")
        .await
        .unwrap();
    let g = generation(c).await;
    el(c, "#save-form button").await.click().await.unwrap();
    after(c, g).await;
    assert_eq!(
        text(c, "#saved tbody tr td.name").await,
        "safety factor 1.3"
    );
    // Another edit, a reload: the saved one is listed and reopens with its inputs.
    let g = generation(c).await;
    type_into(c, "#f-safety_factor", "1.6").await;
    after(c, g).await;
    c.refresh().await.unwrap();
    open(c, c.current_url().await.unwrap().as_ref()).await;
    assert_eq!(
        el(c, "#f-safety_factor")
            .await
            .prop("value")
            .await
            .unwrap()
            .as_deref(),
        Some("1.6")
    );
    el(c, "nav.tabs button[data-tab='saved']")
        .await
        .click()
        .await
        .unwrap();
    el(c, "#saved a.reopen").await.click().await.unwrap();
    open(c, c.current_url().await.unwrap().as_ref()).await;
    assert!(c.current_url().await.unwrap().as_str().ends_with("/?run=1"));
    assert!(text(c, "#saved-panel .message")
        .await
        .contains("reopened saved study 1"));
    assert_eq!(
        el(c, "#f-safety_factor")
            .await
            .prop("value")
            .await
            .unwrap()
            .as_deref(),
        Some("1.3")
    );
    assert_eq!(
        text(c, "#chosen tr[data-joint='hip'] td.motor").await,
        motor_saved
    );
    shot(c, "5-reopened").await;
    // The report, as the download link fetches it.
    let r = c
        .execute_async(
            "const done = arguments[0]; const a = document.getElementById('download-report'); fetch(a.href).then(async r => done({status: r.status, disposition: r.headers.get('content-disposition'), html: await r.text()}));",
            vec![],
        )
        .await
        .unwrap();
    assert_eq!(r["status"], 200);
    assert_eq!(
        r["disposition"],
        "attachment; filename=\"exoforge-design-report.html\""
    );
    let html = r["html"].as_str().unwrap();
    assert!(html.contains("<h1>Exoforge drivetrain design</h1>"));
    assert_ne!(motor_saved, "NONE PASSES");
    assert!(
        html.contains(&motor_saved),
        "the report names the chosen motor {motor_saved}"
    );
    assert!(
        html.matches("<svg").count() >= 4,
        "torque, operating-point and candidate plots"
    );
    no_js_errors(c, "save, reopen, report").await;
}

/// A population run in the background: progress, then coverage and histograms; the
/// hydraulic sizing of the same study.
async fn population_and_hydraulics(c: &Client) {
    let dir = tempfile::tempdir().unwrap();
    let (url, _catalog) = server(dir.path()).await;
    open(c, &url).await;
    el(c, "nav.tabs button[data-tab='population']")
        .await
        .click()
        .await
        .unwrap();
    type_into(c, "#population-form input[name='n']", "500").await;
    let g = generation(c).await;
    el(c, "#population-form button")
        .await
        .click()
        .await
        .unwrap();
    after(c, g).await;
    let coverage = text(c, "#coverage").await;
    assert!(
        coverage
            .parse::<f64>()
            .is_ok_and(|v| (0.0..=100.0).contains(&v)),
        "{coverage}"
    );
    assert!(text(c, "#population-result p")
        .await
        .starts_with("500 subjects"));
    shot(c, "6-population").await;
    el(c, "nav.tabs button[data-tab='hydraulics']")
        .await
        .click()
        .await
        .unwrap();
    let g = generation(c).await;
    el(c, "#hydraulics-panel button")
        .await
        .click()
        .await
        .unwrap();
    after(c, g).await;
    assert!(text(c, "#hydraulics-panel h2").await == "Hydraulics");
    shot(c, "6-hydraulics").await;
    no_js_errors(c, "population and hydraulics").await;
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn journeys_in_headless_chromium() {
    if std::env::var("EXOFORGE_SKIP_BROWSER").as_deref() == Ok("1") {
        println!("EXOFORGE_SKIP_BROWSER=1: the browser journeys are skipped");
        return;
    }
    assert!(
        Path::new(CHROMEDRIVER).exists() && Path::new(CHROMIUM).exists(),
        "the studio's browser journeys need {CHROMEDRIVER} and {CHROMIUM}: apt-get install -y chromium chromium-driver (CI's .ci/run installs them), or set EXOFORGE_SKIP_BROWSER=1 to skip"
    );
    let port = free_port();
    let _driver = Driver(
        Command::new(CHROMEDRIVER)
            .arg(format!("--port={port}"))
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .expect("chromedriver starts"),
    );
    let start = Instant::now();
    while std::net::TcpStream::connect(("127.0.0.1", port)).is_err() {
        assert!(
            start.elapsed() < Duration::from_secs(20),
            "chromedriver did not listen on port {port}"
        );
        std::thread::sleep(Duration::from_millis(50));
    }
    let profile = tempfile::tempdir().unwrap();
    let mut caps = serde_json::Map::new();
    caps.insert("browserName".into(), json!("chrome"));
    caps.insert(
        "goog:chromeOptions".into(),
        json!({
            "binary": CHROMIUM,
            "args": ["--headless=new", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
                     "--disable-background-networking", "--disable-component-update", "--disable-sync",
                     "--disable-dev-shm-usage", "--window-size=1400,1000",
                     format!("--user-data-dir={}", profile.path().display())],
        }),
    );
    let c = ClientBuilder::new(hyper_util::client::legacy::connect::HttpConnector::new())
        .capabilities(caps)
        .connect(&format!("http://127.0.0.1:{port}"))
        .await
        .expect("a chromedriver session");
    default_design(&c).await;
    heavier_person(&c).await;
    added_motor_is_a_candidate(&c).await;
    invalid_stature(&c).await;
    save_reopen_and_report(&c).await;
    population_and_hydraulics(&c).await;
    c.close().await.unwrap();
}
