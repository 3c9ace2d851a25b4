//! Shared by the studio's tests: a studio over its own temporary catalog, and multipart bodies.
#![allow(dead_code)]

use exoforge_studio::{Config, Studio};
use exoforge_study::catalog::CatalogChoice;
use std::path::{Path, PathBuf};
use std::sync::Arc;

pub const HOST: &str = "127.0.0.1:8750";
pub const ORIGIN: &str = "http://127.0.0.1:8750";

/// A studio whose catalog is `dir/catalog.sqlite` (created from the bundled rows).
pub fn studio(dir: &Path) -> (Arc<Studio>, PathBuf) {
    let catalog = dir.join("catalog.sqlite");
    let s = Studio::new(Config {
        catalog: CatalogChoice::Path(catalog.clone()),
        upload_dir: dir.to_path_buf(),
    });
    (s, catalog)
}

/// A `multipart/form-data` body of text `fields` and `(name, file name, bytes)` files; returns
/// its content type and bytes.
pub fn multipart(fields: &[(&str, &str)], files: &[(&str, &str, &[u8])]) -> (String, Vec<u8>) {
    let boundary = "exoforgeTestBoundary7MA4YWxkTrZu0gW";
    let mut b = Vec::new();
    for (k, v) in fields {
        b.extend(
            format!("--{boundary}\r\nContent-Disposition: form-data; name=\"{k}\"\r\n\r\n{v}\r\n")
                .as_bytes(),
        );
    }
    for (k, f, bytes) in files {
        b.extend(
            format!("--{boundary}\r\nContent-Disposition: form-data; name=\"{k}\"; filename=\"{f}\"\r\nContent-Type: application/octet-stream\r\n\r\n")
                .as_bytes(),
        );
        b.extend(*bytes);
        b.extend(b"\r\n");
    }
    b.extend(format!("--{boundary}--\r\n").as_bytes());
    (format!("multipart/form-data; boundary={boundary}"), b)
}

/// The rows of the catalog at `path` (keys, sorted), read through the catalog crate.
pub fn catalog_keys(path: &Path) -> Vec<String> {
    let c = CatalogChoice::Path(path.to_path_buf()).open().unwrap();
    let mut keys: Vec<String> = c
        .entries(&exoforge_study::catalog_db::Query::all())
        .unwrap()
        .iter()
        .map(|e| e.record.part().to_string())
        .collect();
    keys.sort();
    keys
}

/// The fields of a quasi-direct-drive motor copied from the bundled CubeMars AK80-64 KV80
/// row, lighter (700 g instead of 850 g), as the catalog panel's add form takes them.
pub const QDD_MORE: &str = "nominal_voltage_V = 48\nno_load_speed_radps = 7.854\nnominal_speed_radps = 5.0265\nnominal_torque_Nm = 48\nnominal_current_A = 7\npeak_current_A = 19\ntorque_constant_Nm_per_A = 0.136\nintegrated_ratio = 64\nbacklash_rad = 0.0031";
