//! The Catalog panel: browse and search (`Catalog::entries`), add (`Catalog::add_fields`, the
//! validation of `exoforge catalog add`), edit (`Catalog::edit`), remove (`Catalog::remove`),
//! CSV import all or nothing (`Catalog::import_csv_bytes`). A rejected change is shown next to
//! the field it names and changes nothing (the catalog's own transaction).

use exoforge_present::escape as esc;
use exoforge_study::catalog_db::{CatalogError, CellProblem, Entry};
use std::fmt::Write;

/// Rows listed at most (the search narrows them).
pub const LISTED: usize = 300;

/// The add form's own inputs (catalog columns as `exoforge catalog add` takes them).
pub const ADD_FIELDS: [(&str, &str); 8] = [
    ("part", "part (key)"),
    ("kind", "kind"),
    ("manufacturer", "manufacturer"),
    (
        "continuous_stall_torque_mNm",
        "continuous stall torque (mN·m)",
    ),
    ("peak_torque_Nm", "peak torque (N·m)"),
    ("rotor_inertia_gcm2", "rotor inertia (g·cm²)"),
    ("mass_g", "mass (g)"),
    ("source", "source"),
];

/// What the panel shows after a request.
#[derive(Default)]
pub struct Outcome<'a> {
    pub query: &'a str,
    pub message: Option<String>,
    /// The fields typed into the add form (kept when it is rejected).
    pub typed: Vec<(String, String)>,
    pub problems: Vec<CellProblem>,
    pub error: Option<String>,
}

/// The problems of a rejected add / edit / import, as the catalog reports them.
pub fn problems_of(e: &CatalogError) -> (Vec<CellProblem>, String) {
    match e {
        CatalogError::Invalid(p) => (p.row.problems.clone(), e.to_string()),
        _ => (Vec::new(), e.to_string()),
    }
}

fn matches(e: &Entry, q: &str) -> bool {
    if q.is_empty() {
        return true;
    }
    let q = q.to_lowercase();
    let r = &e.record;
    [
        r.part().to_string(),
        r.text("manufacturer").unwrap_or("").into(),
        r.text("kind").unwrap_or("").into(),
        r.category.name().into(),
    ]
    .iter()
    .any(|s| s.to_lowercase().contains(&q))
}

/// The whole panel.
pub fn panel(entries: &[Entry], o: &Outcome) -> String {
    let typed = |name: &str| {
        o.typed
            .iter()
            .find(|(k, _)| k == name)
            .map_or("", |(_, v)| v.as_str())
    };
    let mut s = String::from("<h2>Catalog</h2>");
    if let Some(m) = &o.message {
        let _ = write!(
            s,
            "<p class=\"message\" id=\"catalog-message\" role=\"status\">{}</p>",
            esc(m)
        );
    }
    if let Some(e) = &o.error {
        let _ = write!(
            s,
            "<pre class=\"field-error\" id=\"catalog-error\" role=\"alert\">{}</pre>",
            esc(e)
        );
    }
    s += "<div class=\"cols\"><form id=\"catalog-add\" class=\"card\"><h3>Add a part</h3><label class=\"field\"><span>table</span><select name=\"category\"><option value=\"motor\">motor</option><option value=\"gearbox\">gearbox</option></select></label>";
    for (name, label) in ADD_FIELDS {
        let problem = o.problems.iter().find(|p| p.column == name);
        let err = problem.map_or(String::new(), |p| {
            format!(
                "<div class=\"field-error\" id=\"cat-err-{name}\" role=\"alert\">{}: {}</div>",
                esc(&p.value),
                esc(&p.message)
            )
        });
        let _ = write!(
            s,
            "<label class=\"field\"><span>{label}</span><input name=\"{name}\" id=\"cat-{name}\" value=\"{}\"{}>{err}</label>",
            esc(typed(name)),
            if problem.is_some() { " aria-invalid=\"true\"" } else { "" }
        );
    }
    let others: Vec<&CellProblem> = o
        .problems
        .iter()
        .filter(|p| !ADD_FIELDS.iter().any(|(n, _)| *n == p.column))
        .collect();
    let _ = write!(
        s,
        "<label class=\"field\"><span>more fields, one <code>column = value</code> a line (units as in CSV)</span><textarea name=\"more\" id=\"cat-more\" rows=\"3\">{}</textarea></label>",
        esc(typed("more"))
    );
    for p in others {
        let _ = write!(
            s,
            "<div class=\"field-error\" role=\"alert\">{} = {}: {}</div>",
            esc(&p.column),
            esc(&p.value),
            esc(&p.message)
        );
    }
    s += "<button>add</button></form>";
    s += "<form id=\"catalog-edit\" class=\"card\"><h3>Edit a part</h3><label class=\"field\"><span>part (key)</span><input name=\"key\" id=\"edit-key\"></label><label class=\"field\"><span>changes, one <code>column = value</code> a line (empty value clears)</span><textarea name=\"sets\" id=\"edit-sets\" rows=\"3\"></textarea></label><button>apply</button></form>";
    s += "<form id=\"catalog-import\" class=\"card\" enctype=\"multipart/form-data\"><h3>Import CSV (all or nothing)</h3><input type=\"file\" name=\"csv\" id=\"import-file\" accept=\".csv\"><label><input type=\"checkbox\" name=\"replace\" value=\"1\"> replace existing parts</label><button>import</button></form></div>";
    let listed: Vec<&Entry> = entries.iter().filter(|e| matches(e, o.query)).collect();
    let _ = write!(
        s,
        "<form id=\"catalog-search\" class=\"inline\"><input type=\"search\" name=\"q\" id=\"catalog-q\" value=\"{}\" placeholder=\"search part, manufacturer, kind\" aria-label=\"search the catalog\"><button>search</button> <span class=\"muted\">{} of {} parts{}</span></form>",
        esc(o.query),
        listed.len().min(LISTED),
        entries.len(),
        if listed.len() > LISTED { format!(" (first {LISTED} shown)") } else { String::new() }
    );
    s += "<table id=\"catalog-table\" class=\"data\"><thead><tr><th>part</th><th>table</th><th>kind</th><th>manufacturer</th><th>origin</th><th>added (UTC)</th><th></th></tr></thead><tbody>";
    for e in listed.iter().take(LISTED) {
        let r = &e.record;
        let key = r.part().to_string();
        let _ = write!(
            s,
            "<tr data-key=\"{k}\"><td class=\"name\">{k}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td><button type=\"button\" class=\"show-part\" data-key=\"{k}\">fields</button> <button type=\"button\" class=\"remove-part\" data-key=\"{k}\">remove</button></td></tr>",
            r.category.name(),
            esc(r.text("kind").unwrap_or("")),
            esc(r.text("manufacturer").unwrap_or("")),
            e.origin.as_str(),
            esc(&e.added_at),
            k = esc(&key),
        );
    }
    s + "</tbody></table>"
}

/// Every field of one part, column (with its unit) and value.
pub fn part_fields(e: &Entry) -> String {
    let r = &e.record;
    let mut s = format!("<table class=\"data fields\"><caption>{}</caption><thead><tr><th>column (unit in the name)</th><th>value</th></tr></thead><tbody>", esc(r.part()));
    for (f, v) in r.category.fields().iter().zip(&r.values) {
        if v.is_null() {
            continue;
        }
        let _ = write!(
            s,
            "<tr><td>{}</td><td>{}</td></tr>",
            esc(f.column),
            esc(&v.to_csv())
        );
    }
    s + "</tbody></table>"
}

/// `column = value` lines (blank lines skipped; a line without `=` is an error naming it).
pub fn parse_sets(text: &str) -> Result<Vec<(String, String)>, String> {
    text.lines()
        .map(str::trim)
        .filter(|l| !l.is_empty())
        .map(|l| {
            l.split_once('=')
                .map(|(k, v)| (k.trim().to_string(), v.trim().to_string()))
                .ok_or_else(|| format!("'{l}': expected column = value"))
        })
        .collect()
}
