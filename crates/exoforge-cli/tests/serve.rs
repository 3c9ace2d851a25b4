//! `exoforge serve`: binds, prints its address, serves the page; a non-loopback host warns.

use std::io::{BufRead, BufReader, Read, Write};
use std::process::{Child, Command, Stdio};

struct Server(Child);

impl Drop for Server {
    fn drop(&mut self) {
        let _ = self.0.kill();
        let _ = self.0.wait();
    }
}

/// Starts `exoforge serve ARGS --port 0` on its own catalog; returns the process and the
/// lines it printed up to its address.
fn start(args: &[&str], catalog: &std::path::Path) -> (Server, Vec<String>, String) {
    let mut child = Command::new(env!("CARGO_BIN_EXE_exoforge"))
        .arg("serve")
        .args(args)
        .args(["--port", "0"])
        .env("EXOFORGE_CATALOG", catalog)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut lines = Vec::new();
    let mut err = BufReader::new(child.stderr.take().unwrap());
    let addr = loop {
        let mut line = String::new();
        assert!(
            err.read_line(&mut line).unwrap() > 0,
            "serve ended: {lines:?}"
        );
        if let Some(rest) = line.trim().strip_prefix("Exoforge Studio on http://") {
            break rest.split('/').next().unwrap().to_string();
        }
        lines.push(line);
    };
    (Server(child), lines, addr)
}

fn get(addr: &str, host: &str) -> String {
    let mut s = std::net::TcpStream::connect(addr).unwrap();
    write!(
        s,
        "GET / HTTP/1.1\r\nHost: {host}\r\nConnection: close\r\n\r\n"
    )
    .unwrap();
    let mut out = String::new();
    s.read_to_string(&mut out).unwrap();
    out
}

#[test]
fn serve_binds_loopback_and_serves_the_default_study() {
    let dir = tempfile::tempdir().unwrap();
    let (_server, lines, addr) = start(&[], &dir.path().join("c.sqlite"));
    assert!(addr.starts_with("127.0.0.1:"), "{addr}");
    assert!(lines.is_empty(), "no warning on loopback: {lines:?}");
    let page = get(&addr, &addr);
    assert!(
        page.starts_with("HTTP/1.1 200"),
        "{}",
        &page[..200.min(page.len())]
    );
    assert!(page.contains("<h1>Exoforge Studio</h1>") && page.contains("id=\"chosen\""));
    assert!(
        page.contains(&dir.path().join("c.sqlite").display().to_string()),
        "the catalog of $EXOFORGE_CATALOG"
    );
}

#[test]
fn a_host_that_is_not_loopback_is_warned_about() {
    let dir = tempfile::tempdir().unwrap();
    let (_server, lines, addr) = start(&["--host", "0.0.0.0"], &dir.path().join("c.sqlite"));
    assert!(addr.starts_with("0.0.0.0:"), "{addr}");
    assert!(
        lines
            .iter()
            .any(|l| l.contains("warning: --host 0.0.0.0 is not a loopback address")),
        "{lines:?}"
    );
}
