//! `exoforge serve`: the local web studio over the study library (crate `exoforge-studio`;
//! docs/studio.md). Binds 127.0.0.1 unless `--host` says otherwise (then a warning: the page
//! has no login, anyone who reaches the port can read and change the catalog).

use crate::error::CliError;
use crate::report::Report;
use clap::Args;
use exoforge_study::catalog::CatalogChoice;
use std::net::IpAddr;
use std::path::PathBuf;

#[derive(Args, Debug)]
pub struct ServeArgs {
    /// TCP port (0: any free port).
    #[arg(long, default_value_t = 8750)]
    pub port: u16,
    /// Address to bind; anything but a loopback address exposes the page to the network.
    #[arg(long, default_value = "127.0.0.1")]
    pub host: String,
    /// The catalog database (default: $EXOFORGE_CATALOG, else the user's catalog).
    #[arg(long, value_name = "PATH")]
    pub catalog: Option<PathBuf>,
}

/// True for 127.0.0.0/8, ::1 and `localhost`.
fn is_loopback(host: &str) -> bool {
    host.eq_ignore_ascii_case("localhost")
        || host
            .trim_matches(['[', ']'])
            .parse::<IpAddr>()
            .is_ok_and(|ip| ip.is_loopback())
}

pub fn run(args: &ServeArgs) -> Result<Report, CliError> {
    if !is_loopback(&args.host) {
        eprintln!(
            "warning: --host {} is not a loopback address: anyone who can reach this port can use the studio and change the catalog (there is no login)",
            args.host
        );
    }
    let upload_dir = std::env::temp_dir().join(format!("exoforge-studio-{}", std::process::id()));
    std::fs::create_dir_all(&upload_dir).map_err(|e| {
        CliError::input(format!(
            "{}: cannot create the upload folder: {e}",
            upload_dir.display()
        ))
    })?;
    let config = exoforge_studio::Config {
        catalog: CatalogChoice::from_args(args.catalog.clone(), false)?,
        upload_dir,
    };
    exoforge_studio::run_blocking(&args.host, args.port, config, |addr| {
        eprintln!("Exoforge Studio on http://{addr}/ (Ctrl-C to stop)");
    })
    .map_err(|e| CliError::input(format!("serve on {}:{}: {e}", args.host, args.port)))?;
    Ok(Report::new("exoforge serve", Vec::new()))
}

#[cfg(test)]
mod tests {
    use super::is_loopback;

    #[test]
    fn only_loopback_hosts_pass_without_a_warning() {
        for h in ["127.0.0.1", "127.1.2.3", "::1", "[::1]", "localhost"] {
            assert!(is_loopback(h), "{h}");
        }
        for h in ["0.0.0.0", "192.168.1.10", "::", "example.org"] {
            assert!(!is_loopback(h), "{h}");
        }
    }
}
