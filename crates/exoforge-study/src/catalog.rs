//! The one catalog every command reads: `--catalog PATH`, else `$EXOFORGE_CATALOG`, else the
//! user's default file (created from the bundled data on first use); or, asked for
//! explicitly, the pristine bundled rows in memory.

use crate::error::StudyError;
use exoforge_catalog::{
    fields_from_toml, Catalog, Filter, OpenOptions, Part, Query, Selection, DEFAULT_BUSY_TIMEOUT,
};
use std::path::{Path, PathBuf};
use std::time::Duration;

/// How long a command waits for another writer of the catalog (ms), overriding the default.
pub const ENV_BUSY_TIMEOUT: &str = "EXOFORGE_CATALOG_BUSY_TIMEOUT_MS";

/// Which catalog.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub enum CatalogChoice {
    /// `$EXOFORGE_CATALOG`, else the user's default file.
    #[default]
    User,
    /// This file (created from the bundled data if it does not exist).
    Path(PathBuf),
    /// The bundled rows, in memory (nothing the user added).
    Bundled,
}

impl CatalogChoice {
    /// From a front end's optional path and bundled flag.
    pub fn from_args(path: Option<PathBuf>, bundled: bool) -> Result<Self, StudyError> {
        match (path, bundled) {
            (Some(_), true) => Err(StudyError::input(
                "give --catalog PATH or --bundled, not both",
            )),
            (Some(p), false) => Ok(CatalogChoice::Path(p)),
            (None, true) => Ok(CatalogChoice::Bundled),
            (None, false) => Ok(CatalogChoice::User),
        }
    }

    /// Opens the catalog to read it (a design, a hydraulic sizing, `catalog list`): the same
    /// file for every command; an existing file is opened without writing (it may sit in a
    /// folder the user cannot write), a missing one is created from the bundled data.
    pub fn open(&self) -> Result<Catalog, StudyError> {
        self.open_with(true)
    }

    /// Opens the catalog to change it.
    pub fn open_for_writing(&self) -> Result<Catalog, StudyError> {
        self.open_with(false)
    }

    fn open_with(&self, read_only: bool) -> Result<Catalog, StudyError> {
        let busy_timeout = match std::env::var(ENV_BUSY_TIMEOUT) {
            Ok(v) => Duration::from_millis(v.trim().parse().map_err(|_| {
                StudyError::input(format!(
                    "{ENV_BUSY_TIMEOUT}={v:?}: must be a whole number of milliseconds"
                ))
            })?),
            Err(_) => DEFAULT_BUSY_TIMEOUT,
        };
        let options = OpenOptions {
            busy_timeout,
            read_only,
            ..Default::default()
        };
        let path = match self {
            CatalogChoice::Bundled => return Ok(Catalog::open_in_memory()?),
            CatalogChoice::Path(p) => p.clone(),
            CatalogChoice::User => {
                let p = exoforge_catalog::default_path()?;
                let from_env =
                    std::env::var_os(exoforge_catalog::ENV_CATALOG).is_some_and(|v| !v.is_empty());
                if !from_env {
                    if let Some(dir) = p.parent() {
                        std::fs::create_dir_all(dir).map_err(|e| {
                            StudyError::input(format!(
                                "{}: cannot create the catalog's folder: {e}",
                                dir.display()
                            ))
                        })?;
                    }
                }
                p
            }
        };
        Ok(Catalog::open_with(path, &options)?)
    }
}

/// The parts a front end asks for: `kind` (tables or kinds, comma-separated; all when `None`)
/// and a `where` filter.
pub fn query(kind: Option<&str>, filter: Option<&str>) -> Result<Query, StudyError> {
    let selections = match kind {
        Some(k) => {
            let s = Selection::parse_list(k)?;
            if s.is_empty() {
                return Err(StudyError::input("kind: empty; give a table or a kind"));
            }
            s
        }
        None => Vec::new(),
    };
    Ok(Query {
        selections,
        filter: filter.map(Filter::parse).transpose()?,
    })
}

/// A CSV delimiter given as one ASCII character or `tab` (also `\t` as typed in a shell).
pub fn delimiter(text: &str) -> Result<u8, StudyError> {
    match text {
        "tab" | "\\t" | "\t" => Ok(b'\t'),
        t if t.len() == 1 && t.is_ascii() && t != "\"" && t != "\n" && t != "\r" => {
            Ok(t.as_bytes()[0])
        }
        _ => Err(StudyError::input(format!(
            "delimiter {text:?}: must be one ASCII character (',', ';', '|') or 'tab'"
        ))),
    }
}

/// A part to add, read before any catalog is opened: its fields from a part TOML file and
/// field–value pairs (which override the file's), and its table or kind if given.
#[derive(Clone, Debug)]
pub struct NewPart {
    selection: Option<Selection>,
    fields: Vec<(String, String)>,
    context: String,
}

impl NewPart {
    /// Reads the part file `from` (if any) and merges the pairs `set` into its fields.
    pub fn read(
        kind: Option<&str>,
        from: Option<&Path>,
        set: Vec<(String, String)>,
    ) -> Result<Self, StudyError> {
        let selection = kind.map(Selection::parse).transpose()?;
        let mut fields: Vec<(String, String)> = Vec::new();
        let mut context = "add".to_string();
        if let Some(path) = from {
            let text = exoforge_io::input::read_text(path)
                .map_err(|e| StudyError::input(format!("from {e}")))?;
            let name = path.display().to_string();
            fields = fields_from_toml(&text, &name)?;
            context = format!("add from {name}");
        }
        for (k, v) in set {
            fields.retain(|(f, _)| *f != k);
            fields.push((k, v));
        }
        if fields.is_empty() {
            return Err(StudyError::input(
                "add: nothing to add: give a part file (TOML) and/or FIELD=VALUE pairs",
            ));
        }
        Ok(Self {
            selection,
            fields,
            context,
        })
    }

    /// Adds the part to `cat`; returns it as stored.
    pub fn add_to(&self, cat: &mut Catalog) -> Result<Part, StudyError> {
        Ok(cat.add_fields(self.selection.as_ref(), &self.fields, &self.context)?)
    }
}
