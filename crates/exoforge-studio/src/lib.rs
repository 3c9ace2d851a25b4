//! Exoforge Studio: the local web page over the study library (`exoforge serve`).
//!
//! The page only parses, calls `exoforge-study` / the catalog and presents: every panel's
//! handler is one library call (docs/studio.md lists them) and its result rendered on the
//! server as HTML with the presentation kit's SVG plots. The little JavaScript it needs is
//! plain `fetch`, served from the binary (no CDN: the page works offline).
//!
//! Safety: every user-supplied string is escaped by the kit's one function; request bodies are
//! limited to [`UPLOAD_LIMIT_BYTES`] (413 with a clear message); a request that changes state
//! must come from the page's own origin (403 otherwise); a bad input is an inline error and
//! changes nothing.

#![forbid(unsafe_code)]
#![warn(missing_docs)]

mod catalog_panel;
mod compute;
mod extra;
mod form;
mod view;

pub use compute::{evaluate, Evaluated};
pub use form::StudyForm;

use axum::body::Body;
use axum::extract::{DefaultBodyLimit, Multipart, Path as UrlPath, Query, Request, State};
use axum::http::{header, HeaderValue, Method, StatusCode};
use axum::middleware::{self, Next};
use axum::response::{Html, IntoResponse, Response};
use axum::routing::{get, post};
use axum::Router;
use exoforge_study::catalog::CatalogChoice;
use exoforge_study::catalog_db::{ImportOptions, Query as CatalogQuery, Selection};
use serde::Deserialize;
use std::collections::HashMap;
use std::path::PathBuf;
use std::sync::{Arc, Mutex};

/// The largest request body accepted (uploads included): 20 MB.
pub const UPLOAD_LIMIT_BYTES: usize = 20 * 1024 * 1024;

/// Where the studio's state lives.
pub struct Config {
    /// The catalog every panel reads and writes (as `--catalog` / `$EXOFORGE_CATALOG`).
    pub catalog: CatalogChoice,
    /// A folder for uploaded motions and exoskeletons.
    pub upload_dir: PathBuf,
}

/// The server's state: its configuration and the last evaluated study.
pub struct Studio {
    config: Config,
    current: Mutex<Option<Arc<Evaluated>>>,
    population: Arc<Mutex<extra::PopulationJob>>,
}

type Shared = Arc<Studio>;

impl Studio {
    /// A studio over `config`; the default study is evaluated on the first page view.
    pub fn new(config: Config) -> Shared {
        Arc::new(Studio {
            config,
            current: Mutex::new(None),
            population: Arc::new(Mutex::new(extra::PopulationJob::default())),
        })
    }

    fn current(&self) -> Option<Arc<Evaluated>> {
        self.current.lock().ok().and_then(|c| c.clone())
    }

    fn set_current(&self, e: Arc<Evaluated>) {
        if let Ok(mut c) = self.current.lock() {
            *c = Some(e);
        }
    }

    fn catalog_name(&self) -> String {
        match &self.config.catalog {
            CatalogChoice::Path(p) => p.display().to_string(),
            CatalogChoice::Bundled => "bundled rows (in memory)".into(),
            CatalogChoice::User => exoforge_study::catalog_db::default_path()
                .map(|p| p.display().to_string())
                .unwrap_or_else(|_| "the user's catalog".into()),
        }
    }
}

/// The router with every panel's routes and the safety layers.
pub fn router(studio: Shared) -> Router {
    Router::new()
        .route("/", get(index))
        .route(
            "/static/studio.js",
            get(|| async {
                asset(
                    "text/javascript; charset=utf-8",
                    include_str!("../assets/studio.js"),
                )
            }),
        )
        .route(
            "/static/studio.css",
            get(|| async {
                asset(
                    "text/css; charset=utf-8",
                    include_str!("../assets/studio.css"),
                )
            }),
        )
        .route("/study", post(post_study))
        .route("/design/checks", get(design_checks))
        .route("/design/compare", get(design_compare))
        .route("/catalog", get(catalog_get))
        .route("/catalog/part", get(catalog_part))
        .route("/catalog/add", post(catalog_add))
        .route("/catalog/edit", post(catalog_edit))
        .route("/catalog/remove", post(catalog_remove))
        .route("/catalog/import", post(catalog_import))
        .route("/runs", get(runs_get))
        .route("/runs/save", post(runs_save))
        .route("/runs/{id}/export.json", get(run_export))
        .route("/export/report.html", get(export_report))
        .route("/export/study.json", get(export_json))
        .route("/export/design.csv", get(export_csv))
        .route(
            "/population",
            post(extra::population_start).get(extra::population_status),
        )
        .route("/hydraulics", get(extra::hydraulics))
        .route("/control", get(extra::control))
        .layer(DefaultBodyLimit::max(UPLOAD_LIMIT_BYTES))
        .layer(middleware::from_fn(guard))
        .with_state(studio)
}

/// Serves the studio on `listener` until the process ends.
pub async fn serve(listener: tokio::net::TcpListener, studio: Shared) -> std::io::Result<()> {
    axum::serve(listener, router(studio)).await
}

/// Binds `host:port` (port 0: any free one), tells `ready` the address, and serves until the
/// process ends (for a front end without its own runtime: `exoforge serve`).
pub fn run_blocking(
    host: &str,
    port: u16,
    config: Config,
    ready: impl FnOnce(std::net::SocketAddr),
) -> std::io::Result<()> {
    let rt = tokio::runtime::Builder::new_multi_thread()
        .enable_io()
        .build()?;
    rt.block_on(async {
        let listener = tokio::net::TcpListener::bind((host, port)).await?;
        ready(listener.local_addr()?);
        serve(listener, Studio::new(config)).await
    })
}

fn asset(content_type: &'static str, body: &'static str) -> Response {
    (
        [
            (header::CONTENT_TYPE, content_type),
            (header::CACHE_CONTROL, "no-cache"),
        ],
        body,
    )
        .into_response()
}

fn too_large() -> Response {
    (
        StatusCode::PAYLOAD_TOO_LARGE,
        Html(format!(
            "<div class=\"field-error\" role=\"alert\">upload too large: at most {} MB per request; nothing was changed</div>",
            UPLOAD_LIMIT_BYTES / (1024 * 1024)
        )),
    )
        .into_response()
}

/// Same-origin check for every request that may change state, and the size limit up front.
async fn guard(req: Request, next: Next) -> Response {
    if !matches!(*req.method(), Method::GET | Method::HEAD) {
        let host = req
            .headers()
            .get(header::HOST)
            .and_then(|h| h.to_str().ok());
        let origin = req
            .headers()
            .get(header::ORIGIN)
            .and_then(|h| h.to_str().ok());
        let same = matches!((host, origin), (Some(h), Some(o)) if o == format!("http://{h}"));
        if !same {
            return (
                StatusCode::FORBIDDEN,
                Html(format!(
                    "<div class=\"field-error\" role=\"alert\">refused: a request that changes state must come from this page (Origin {} for host {}); nothing was changed</div>",
                    exoforge_present::escape(origin.unwrap_or("missing")),
                    exoforge_present::escape(host.unwrap_or("missing"))
                )),
            )
                .into_response();
        }
        let length = req
            .headers()
            .get(header::CONTENT_LENGTH)
            .and_then(|v| v.to_str().ok())
            .and_then(|v| v.parse::<usize>().ok());
        if length.is_some_and(|n| n > UPLOAD_LIMIT_BYTES) {
            return too_large();
        }
    }
    let mut res = next.run(req).await;
    let h = res.headers_mut();
    h.insert(
        header::CONTENT_SECURITY_POLICY,
        HeaderValue::from_static("default-src 'self'; script-src 'self'; style-src 'self' 'unsafe-inline'; img-src 'self' data:; object-src 'none'; base-uri 'none'; form-action 'self'; frame-ancestors 'none'"),
    );
    h.insert(
        header::X_CONTENT_TYPE_OPTIONS,
        HeaderValue::from_static("nosniff"),
    );
    res
}

/// A form's text fields and files, read from a multipart body (an over-long body is a 413).
struct Posted {
    fields: HashMap<String, String>,
    files: HashMap<String, (String, Vec<u8>)>,
}

async fn read_multipart(mut m: Multipart) -> Result<Posted, Response> {
    let mut p = Posted {
        fields: HashMap::new(),
        files: HashMap::new(),
    };
    let failed = |e: axum::extract::multipart::MultipartError| {
        if e.status() == StatusCode::PAYLOAD_TOO_LARGE {
            too_large()
        } else {
            (
                StatusCode::BAD_REQUEST,
                Html(format!(
                    "<div class=\"field-error\" role=\"alert\">bad form data: {}</div>",
                    exoforge_present::escape(&e.body_text())
                )),
            )
                .into_response()
        }
    };
    while let Some(field) = m.next_field().await.map_err(failed)? {
        let name = field.name().unwrap_or("").to_string();
        let file_name = field.file_name().map(str::to_string);
        let bytes = field.bytes().await.map_err(failed)?;
        match file_name {
            Some(f) if !f.is_empty() || !bytes.is_empty() => {
                if !bytes.is_empty() {
                    p.files.insert(name, (f, bytes.to_vec()));
                }
            }
            Some(_) => {}
            None => {
                p.fields
                    .insert(name, String::from_utf8_lossy(&bytes).into_owned());
            }
        }
    }
    Ok(p)
}

fn bad_request(message: String) -> Response {
    (
        StatusCode::UNPROCESSABLE_ENTITY,
        Html(format!(
            "<div class=\"field-error\" role=\"alert\">{}</div>",
            exoforge_present::escape(&message)
        )),
    )
        .into_response()
}

async fn blocking<T: Send + 'static>(
    f: impl FnOnce() -> T + Send + 'static,
) -> Result<T, Response> {
    tokio::task::spawn_blocking(f).await.map_err(|e| {
        (
            StatusCode::INTERNAL_SERVER_ERROR,
            format!("internal error: {e}"),
        )
            .into_response()
    })
}

#[derive(Deserialize)]
struct IndexQuery {
    run: Option<i64>,
}

/// The page: the current study (evaluating the defaults on the first view), or a saved
/// study reopened (`?run=ID`: its inputs from the catalog's design runs, re-evaluated).
async fn index(State(s): State<Shared>, Query(q): Query<IndexQuery>) -> Response {
    let studio = s.clone();
    let r = blocking(move || -> Result<String, String> {
        let mut message = None;
        let reopened = match q.run {
            Some(id) => {
                let cat = studio.config.catalog.open().map_err(|e| e.to_string())?;
                let run = cat
                    .design_run(id)
                    .map_err(|e| e.to_string())?
                    .ok_or(format!("no saved study {id}"))?;
                let form: StudyForm = serde_json::from_value(run.inputs)
                    .map_err(|e| format!("saved study {id}: its inputs do not parse: {e}"))?;
                message = Some(format!("reopened saved study {id} “{}”", run.name));
                Some(form)
            }
            None => None,
        };
        let (form, current, error) = match (reopened, studio.current()) {
            (None, Some(c)) => (c.form.clone(), Some(c), None),
            (f, _) => {
                let form = f.unwrap_or_else(StudyForm::defaults);
                match evaluate(&form, &studio.config.catalog, &studio.config.upload_dir) {
                    Ok(e) => {
                        let e = Arc::new(e);
                        studio.set_current(e.clone());
                        (e.form.clone(), Some(e), None)
                    }
                    Err(err) => (form, studio.current(), Some(err)),
                }
            }
        };
        let catalog = catalog_html(&studio, &catalog_panel::Outcome::default());
        let saved = saved_html(&studio, message.as_deref());
        Ok(view::page(
            &form,
            current.as_deref(),
            error.as_ref().map(|e| (e.field, e.message.as_str())),
            &catalog,
            &saved,
            &studio.catalog_name(),
        ))
    })
    .await;
    match r {
        Ok(Ok(html)) => Html(html).into_response(),
        Ok(Err(m)) => bad_request(m),
        Err(resp) => resp,
    }
}

/// Re-runs the study from the posted Study panel (`design_from_file` and
/// `Prepared::torques`); on a bad input the inline error and nothing changed.
async fn post_study(State(s): State<Shared>, m: Multipart) -> Response {
    let posted = match read_multipart(m).await {
        Ok(p) => p,
        Err(r) => return r,
    };
    let studio = s.clone();
    let r = blocking(move || {
        let mut form = studio
            .current()
            .map_or_else(StudyForm::defaults, |c| c.form.clone());
        for (k, v) in posted.fields {
            form.set(&k, v);
        }
        if let Some((name, bytes)) = posted.files.get("motion_file") {
            let file = form::upload_file_name("motion.csv", name);
            let path = studio.config.upload_dir.join(&file);
            if let Err(e) = std::fs::write(&path, bytes) {
                return Err(("motion", format!("cannot keep the upload: {e}")));
            }
            form.motion = name.clone();
            form.motion_path = Some(path);
        } else if bundled(&form.motion) {
            form.motion_path = None;
        }
        if let Some((name, bytes)) = posted.files.get("exoskeleton_file") {
            form.exoskeleton = "uploaded".into();
            form.exoskeleton_name = name.clone();
            form.exoskeleton_toml = String::from_utf8_lossy(bytes).into_owned();
        }
        match evaluate(&form, &studio.config.catalog, &studio.config.upload_dir) {
            Ok(e) => {
                let ms = e.recompute_ms;
                let html = view::results(&e);
                let panel = view::study_panel(&e.form, None);
                studio.set_current(Arc::new(e));
                Ok((html, panel, ms))
            }
            Err(e) => Err((e.field, e.message)),
        }
    })
    .await;
    match r {
        Ok(Ok((html, panel, ms))) => {
            let body = serde_json::json!({"results": html, "study": panel, "recompute_ms": ms});
            (
                [
                    (header::CONTENT_TYPE, "application/json"),
                    (
                        header::HeaderName::from_static("server-timing"),
                        "recompute",
                    ),
                ],
                body.to_string(),
            )
                .into_response()
        }
        Ok(Err((field, message))) => {
            let body = serde_json::json!({"error": {"field": field, "message": message, "html": format!("<div class=\"field-error\" role=\"alert\">{}</div>", exoforge_present::escape(&message))}});
            (
                StatusCode::UNPROCESSABLE_ENTITY,
                [(header::CONTENT_TYPE, "application/json")],
                body.to_string(),
            )
                .into_response()
        }
        Err(r) => r,
    }
}

fn bundled(name: &str) -> bool {
    exoforge_study::io::motions::bundled_motions()
        .iter()
        .any(|m| m.name == name)
}

#[derive(Deserialize)]
struct ChecksQuery {
    joint: usize,
    index: Option<usize>,
    /// Comma-separated candidate indices (compare).
    indices: Option<String>,
    /// `MOTOR+GEARBOX` (the user's own combination) or a motor key.
    pair: Option<String>,
}

fn no_study() -> Response {
    bad_request("no study evaluated yet".into())
}

/// Every check of one candidate (`Parts::evaluation` against the final demand), or a user's
/// own `MOTOR+GEARBOX` at every joint (`DesignRun::compare`).
async fn design_checks(State(s): State<Shared>, Query(q): Query<ChecksQuery>) -> Response {
    let Some(cur) = s.current() else {
        return no_study();
    };
    let d = &cur.design;
    let it = &d.outcome.iterations[d.outcome.verified_in];
    let Some(sel) = it.selections.get(q.joint) else {
        return bad_request(format!("no design joint {}", q.joint));
    };
    if let Some(pair) = &q.pair {
        // The user's own combination at every joint: the study's `--compare`.
        return match d.compare(pair) {
            Ok(c) => Html(view::comparison(&c)).into_response(),
            Err(e) => bad_request(e.to_string()),
        };
    }
    let Some(c) = q.index.and_then(|i| sel.candidates.get(i)) else {
        return bad_request(format!("no candidate {:?} at joint {}", q.index, q.joint));
    };
    let e = d.parts.evaluation(&d.with_design[q.joint], c, &d.settings);
    Html(view::checks_table(&d.candidate_name(c), &e.checks)).into_response()
}

/// Two or three candidates' checks side by side.
async fn design_compare(State(s): State<Shared>, Query(q): Query<ChecksQuery>) -> Response {
    let Some(cur) = s.current() else {
        return no_study();
    };
    let d = &cur.design;
    let it = &d.outcome.iterations[d.outcome.verified_in];
    let Some(sel) = it.selections.get(q.joint) else {
        return bad_request(format!("no design joint {}", q.joint));
    };
    let idx: Vec<usize> = q
        .indices
        .as_deref()
        .unwrap_or("")
        .split(',')
        .filter_map(|x| x.trim().parse().ok())
        .collect();
    if !(2..=3).contains(&idx.len()) || idx.iter().any(|i| *i >= sel.candidates.len()) {
        return bad_request("tick two or three candidates to put side by side".into());
    }
    let cands: Vec<_> = idx.iter().map(|&i| sel.candidates[i]).collect();
    let names: Vec<String> = cands.iter().map(|c| d.candidate_name(c)).collect();
    let evals: Vec<_> = cands
        .iter()
        .map(|c| d.parts.evaluation(&d.with_design[q.joint], c, &d.settings))
        .collect();
    Html(view::compare_table(&names, &evals)).into_response()
}

fn catalog_html(s: &Studio, o: &catalog_panel::Outcome) -> String {
    match s
        .config
        .catalog
        .open()
        .and_then(|c| Ok(c.entries(&CatalogQuery::all())?))
    {
        Ok(entries) => catalog_panel::panel(&entries, o),
        Err(e) => format!(
            "<p class=\"field-error\">{}</p>",
            exoforge_present::escape(&e.to_string())
        ),
    }
}

#[derive(Deserialize)]
struct CatalogGet {
    q: Option<String>,
    key: Option<String>,
}

async fn catalog_get(State(s): State<Shared>, Query(q): Query<CatalogGet>) -> Response {
    let query = q.q.unwrap_or_default();
    let r = blocking(move || {
        catalog_html(
            &s,
            &catalog_panel::Outcome {
                query: &query,
                ..Default::default()
            },
        )
    })
    .await;
    r.map(|h| Html(h).into_response()).unwrap_or_else(|e| e)
}

async fn catalog_part(State(s): State<Shared>, Query(q): Query<CatalogGet>) -> Response {
    let key = q.key.unwrap_or_default();
    match s.config.catalog.open().and_then(|c| Ok(c.get(&key)?)) {
        Ok(e) => Html(catalog_panel::part_fields(&e)).into_response(),
        Err(e) => bad_request(e.to_string()),
    }
}

/// Applies a catalog change and re-renders the panel: 200 with the change, 422 with the
/// problems next to their fields and the catalog unchanged.
fn catalog_change(
    s: &Studio,
    typed: Vec<(String, String)>,
    change: impl FnOnce(
        &mut exoforge_study::catalog_db::Catalog,
    ) -> Result<String, exoforge_study::catalog_db::CatalogError>,
) -> Response {
    let result = s
        .config
        .catalog
        .open_for_writing()
        .map_err(|e| (Vec::new(), e.to_string()))
        .and_then(|mut c| change(&mut c).map_err(|e| catalog_panel::problems_of(&e)));
    match result {
        Ok(message) => Html(catalog_html(
            s,
            &catalog_panel::Outcome {
                message: Some(message),
                ..Default::default()
            },
        ))
        .into_response(),
        Err((problems, error)) => (
            StatusCode::UNPROCESSABLE_ENTITY,
            Html(catalog_html(
                s,
                &catalog_panel::Outcome {
                    typed,
                    problems,
                    error: Some(error),
                    ..Default::default()
                },
            )),
        )
            .into_response(),
    }
}

async fn catalog_add(State(s): State<Shared>, m: Multipart) -> Response {
    let posted = match read_multipart(m).await {
        Ok(p) => p,
        Err(r) => return r,
    };
    let r = blocking(move || {
        let typed: Vec<(String, String)> = posted
            .fields
            .iter()
            .map(|(k, v)| (k.clone(), v.clone()))
            .collect();
        let category = posted
            .fields
            .get("category")
            .cloned()
            .unwrap_or_else(|| "motor".into());
        let mut fields: Vec<(String, String)> = catalog_panel::ADD_FIELDS
            .iter()
            .filter_map(|(n, _)| {
                posted
                    .fields
                    .get(*n)
                    .filter(|v| !v.trim().is_empty())
                    .map(|v| (n.to_string(), v.trim().to_string()))
            })
            .collect();
        match catalog_panel::parse_sets(posted.fields.get("more").map_or("", String::as_str)) {
            Ok(more) => fields.extend(more),
            Err(e) => return bad_request(format!("more fields: {e}")),
        }
        catalog_change(&s, typed, |c| {
            let sel = Selection::parse(&category)?;
            let part = c.add_fields(Some(&sel), &fields, "studio add")?;
            Ok(format!("added {} ({category})", part.key()))
        })
    })
    .await;
    r.unwrap_or_else(|e| e)
}

async fn catalog_edit(State(s): State<Shared>, m: Multipart) -> Response {
    let posted = match read_multipart(m).await {
        Ok(p) => p,
        Err(r) => return r,
    };
    let r = blocking(move || {
        let key = posted.fields.get("key").cloned().unwrap_or_default();
        let sets =
            match catalog_panel::parse_sets(posted.fields.get("sets").map_or("", String::as_str)) {
                Ok(s) => s,
                Err(e) => return bad_request(format!("changes: {e}")),
            };
        catalog_change(&s, Vec::new(), |c| {
            let part = c.edit(&key, &sets)?;
            Ok(format!("edited {}", part.key()))
        })
    })
    .await;
    r.unwrap_or_else(|e| e)
}

async fn catalog_remove(State(s): State<Shared>, m: Multipart) -> Response {
    let posted = match read_multipart(m).await {
        Ok(p) => p,
        Err(r) => return r,
    };
    let r = blocking(move || {
        let key = posted.fields.get("key").cloned().unwrap_or_default();
        catalog_change(&s, Vec::new(), |c| {
            let e = c.remove(&key)?;
            Ok(format!("removed {}", e.record.part()))
        })
    })
    .await;
    r.unwrap_or_else(|e| e)
}

async fn catalog_import(State(s): State<Shared>, m: Multipart) -> Response {
    let posted = match read_multipart(m).await {
        Ok(p) => p,
        Err(r) => return r,
    };
    let r = blocking(move || {
        let Some((name, bytes)) = posted.files.get("csv") else {
            return bad_request("choose a CSV file to import".into());
        };
        let opts = ImportOptions {
            replace: posted.fields.contains_key("replace"),
            ..Default::default()
        };
        catalog_change(&s, Vec::new(), |c| {
            let sum = c.import_csv_bytes(name, bytes, &opts)?;
            Ok(format!(
                "imported {} rows from {name} ({} replaced, {} blank rows skipped)",
                sum.rows, sum.replaced, sum.blank_rows
            ))
        })
    })
    .await;
    r.unwrap_or_else(|e| e)
}

fn saved_html(s: &Studio, message: Option<&str>) -> String {
    match s.config.catalog.open().and_then(|c| Ok(c.design_runs()?)) {
        Ok(runs) => view::saved_panel(&runs, message),
        Err(e) => format!(
            "<p class=\"field-error\">{}</p>",
            exoforge_present::escape(&e.to_string())
        ),
    }
}

async fn runs_get(State(s): State<Shared>) -> Response {
    blocking(move || Html(saved_html(&s, None)).into_response())
        .await
        .unwrap_or_else(|e| e)
}

/// Saves the current study as a design run (`Catalog::save_design_run`): its inputs (the
/// Study panel) and the design's JSON.
async fn runs_save(State(s): State<Shared>, m: Multipart) -> Response {
    let posted = match read_multipart(m).await {
        Ok(p) => p,
        Err(r) => return r,
    };
    let r = blocking(move || {
        let Some(cur) = s.current() else {
            return no_study();
        };
        let name = posted.fields.get("name").cloned().unwrap_or_default();
        let note = posted.fields.get("note").cloned().unwrap_or_default();
        let inputs = serde_json::to_value(&cur.form).unwrap_or_default();
        let results = extra::design_json(&cur.design);
        match s
            .config
            .catalog
            .open_for_writing()
            .and_then(|mut c| Ok(c.save_design_run(&name, &inputs, &results, &note)?))
        {
            Ok(id) => Html(saved_html(&s, Some(&format!("saved as study {id}")))).into_response(),
            Err(e) => (
                StatusCode::UNPROCESSABLE_ENTITY,
                Html(saved_html(&s, Some(&e.to_string()))),
            )
                .into_response(),
        }
    })
    .await;
    r.unwrap_or_else(|e| e)
}

fn attachment(content_type: &'static str, file: &str, body: String) -> Response {
    (
        [
            (header::CONTENT_TYPE, content_type.to_string()),
            (
                header::CONTENT_DISPOSITION,
                format!("attachment; filename=\"{file}\""),
            ),
        ],
        Body::from(body),
    )
        .into_response()
}

async fn run_export(State(s): State<Shared>, UrlPath(id): UrlPath<i64>) -> Response {
    match s.config.catalog.open().and_then(|c| Ok(c.design_run(id)?)) {
        Ok(Some(run)) => attachment(
            "application/json",
            &format!("exoforge-study-{id}.json"),
            serde_json::to_string_pretty(&run).unwrap_or_default(),
        ),
        Ok(None) => bad_request(format!("no saved study {id}")),
        Err(e) => bad_request(e.to_string()),
    }
}

/// The HTML report of the current design (`exoforge_present::design_report::render`, the same
/// as `exoforge design --report`).
async fn export_report(State(s): State<Shared>) -> Response {
    let Some(cur) = s.current() else {
        return no_study();
    };
    attachment(
        "text/html; charset=utf-8",
        "exoforge-design-report.html",
        exoforge_present::design_report::render(&cur.design),
    )
}

async fn export_json(State(s): State<Shared>) -> Response {
    let Some(cur) = s.current() else {
        return no_study();
    };
    let body = serde_json::json!({
        "inputs": cur.form,
        "torques": cur.torques,
        "torques_without_exoskeleton": cur.torques_bare,
        "design": extra::design_json(&cur.design),
    });
    attachment(
        "application/json",
        "exoforge-study.json",
        serde_json::to_string_pretty(&body).unwrap_or_default(),
    )
}

async fn export_csv(State(s): State<Shared>) -> Response {
    let Some(cur) = s.current() else {
        return no_study();
    };
    attachment(
        "text/csv; charset=utf-8",
        "exoforge-design.csv",
        extra::design_csv(&cur.design),
    )
}
