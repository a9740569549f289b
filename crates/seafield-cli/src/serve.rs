//! `seafield serve [SCENARIO] [--chart FILE]... [--port N] [--bind ADDR]`: the page and API
//! of `seafield-serve` on a local web server. This file only parses the arguments, reads
//! the files given (the scenario, its charts, `--chart`) and runs the runtime; a request
//! never opens a file.

use std::io::Write;
use std::net::IpAddr;
use std::path::{Path, PathBuf};

use anyhow::{Context, Result, anyhow};
use clap::Args;
use seafield_io::{Format, ScenarioError, ScenarioErrorKind, parse_scenario_file_bytes};
use seafield_serve::{
    AppState, BUNDLED_SCENARIO, BUNDLED_SCENARIO_NAME, ServeOptions, ServedChart,
};

use crate::{say, shown};

pub(crate) const SERVE_LONG_ABOUT: &str = "\
Starts a local web server with a page on which you drag the start, the goal, obstacles and
vessels and watch the route re-planned, replay the voyage, and download the scenario and
route; and its JSON API (POST /api/plan takes a JSON scenario and answers the report; see
the README). Prints the URL; runs until stopped (Ctrl-C).

The page opens with SCENARIO (default: the paper's situation 4, bundled). Charts (the
scenario's own `charts` and every --chart) are read once, now, and added to every plan of
a geographic scenario. Nothing else is read from the file system: a request cannot name a
file. Bound to 127.0.0.1 unless --bind says otherwise.";

/// `seafield serve`'s arguments.
#[derive(Args, Debug)]
pub(crate) struct ServeArgs {
    /// Scenario file the page opens with: TOML, or JSON when the name ends in .json
    /// (default: the bundled examples/paper/situation-4.toml)
    #[arg(value_name = "SCENARIO")]
    scenario: Option<PathBuf>,
    /// Add the hazards of a GeoJSON chart to every plan (after the scenario's own
    /// `charts`); repeatable; the scenario needs a [frame]
    #[arg(long = "chart", value_name = "FILE.geojson")]
    charts: Vec<PathBuf>,
    /// The port to listen on (0: any free port)
    #[arg(long, default_value_t = 8765)]
    port: u16,
    /// The address to listen on (0.0.0.0 serves every network: anyone who can reach the
    /// machine can use the page and the API)
    #[arg(long, value_name = "ADDR", default_value = "127.0.0.1")]
    bind: IpAddr,
}

/// Runs `seafield serve`: returns only on an error (exit 2).
pub(crate) fn serve_command(args: &ServeArgs) -> Result<u8> {
    let (file, name, dir) = match &args.scenario {
        Some(p) => {
            let bytes = seafield_io::read_input(p).map_err(|error| {
                ScenarioError::new(ScenarioErrorKind::Read { error }).with_path(p)
            })?;
            let file = parse_scenario_file_bytes(&bytes, Format::from_path(p))
                .map_err(|e| e.with_path(p))?;
            let dir = p.parent().unwrap_or(Path::new("")).to_owned();
            (file, shown(p), dir)
        }
        None => (
            seafield_io::parse_scenario_file(BUNDLED_SCENARIO, Format::Toml)?,
            BUNDLED_SCENARIO_NAME.to_owned(),
            PathBuf::new(),
        ),
    };
    // The scenario's charts (relative to its folder), then --chart: read once, here.
    let mut paths: Vec<PathBuf> = file.charts.files.iter().map(|f| dir.join(f)).collect();
    paths.extend(args.charts.iter().cloned());
    let mut charts = Vec::new();
    for p in &paths {
        let text = seafield_io::read_input(p)
            .and_then(|b| {
                String::from_utf8(b)
                    .map_err(|e| std::io::Error::new(std::io::ErrorKind::InvalidData, e))
            })
            .map_err(|e| {
                anyhow!(
                    "{}: cannot read: {}",
                    shown(p),
                    e.to_string().split(" (os error").next().unwrap_or_default()
                )
            })?;
        charts.push(ServedChart {
            name: shown(p),
            text,
        });
    }
    let state = AppState::new(&file, &name, charts, ServeOptions::default()).map_err(|e| {
        match &args.scenario {
            Some(p) => anyhow!("{}: {e}", shown(p)),
            None => anyhow!("{e}"),
        }
    })?;
    let runtime = tokio::runtime::Builder::new_multi_thread()
        .enable_all()
        .build()
        .context("cannot start the server's runtime")?;
    let addr = (args.bind, args.port);
    let listener = runtime
        .block_on(tokio::net::TcpListener::bind(addr))
        .map_err(|e| anyhow!("cannot listen on {}:{}: {e}", args.bind, args.port))?;
    let local = listener.local_addr().context("the server's address")?;
    let url = match local.ip() {
        IpAddr::V6(ip) => format!("http://[{ip}]:{}/", local.port()),
        IpAddr::V4(ip) => format!("http://{ip}:{}/", local.port()),
    };
    let mut out = std::io::stdout().lock();
    let _ = writeln!(out, "seafield: serving {name} at {url} (Ctrl-C to stop)");
    let _ = out.flush();
    drop(out);
    // A request must not end the server: a panic in a plan is answered 500 and said on
    // stderr (the `plan` command's hook exits instead).
    std::panic::set_hook(Box::new(|info| {
        say(&format!(
            "internal error in a request: {info} (answered 500; this is a bug, please report it)"
        ));
    }));
    runtime
        .block_on(seafield_serve::serve(listener, state))
        .map_err(|e| anyhow!("the server stopped: {e}"))?;
    Ok(0)
}
