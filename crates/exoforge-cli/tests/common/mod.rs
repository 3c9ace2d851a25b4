//! What every CLI test shares: the binary, run against a catalog of the test process's own
//! (never the user's), created once from the bundled data.

#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::sync::OnceLock;

/// A catalog file for this test process, created before the first use so that parallel tests
/// only read it.
pub fn test_catalog() -> &'static Path {
    static CATALOG: OnceLock<(tempfile::TempDir, PathBuf)> = OnceLock::new();
    let (_, path) = CATALOG.get_or_init(|| {
        let dir = tempfile::tempdir().expect("temp dir");
        let path = dir.path().join("catalog.sqlite");
        let out = Command::new(env!("CARGO_BIN_EXE_exoforge"))
            .args(["catalog", "list", "--catalog", path.to_str().unwrap()])
            .stdin(Stdio::null())
            .output()
            .expect("run exoforge");
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        (dir, path)
    });
    path
}

/// `exoforge ARGS` with the test catalog as `EXOFORGE_CATALOG`.
pub fn exoforge(args: &[&str]) -> Output {
    exoforge_with_catalog(test_catalog(), args)
}

/// `exoforge ARGS` with `catalog` as `EXOFORGE_CATALOG` (a test's own, to edit).
pub fn exoforge_with_catalog(catalog: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_exoforge"))
        .args(args)
        .env("EXOFORGE_CATALOG", catalog)
        .env_remove("EXOFORGE_CATALOG_BUSY_TIMEOUT_MS")
        .stdin(Stdio::null())
        .output()
        .expect("run exoforge")
}

pub fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

pub fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// A path in the repository.
pub fn repo(path: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../..")
        .join(path)
}
