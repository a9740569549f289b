//! The page in a real browser: headless Chromium, driven over the DevTools protocol
//! (`headless_chrome`), loads the page from a server started here. With the bundled example
//! it sees the route drawn, drags the goal with mouse events (Input.dispatchMouseEvent) and
//! sees a new route, then takes a screenshot to `target/serve-screenshot.png`; with Imazu
//! case 12 it clicks a vessel for its encounter and plays the replay.
//!
//! Without Chromium (`chromium` on the PATH, /usr/bin/chromium, or `CHROME`) the tests say
//! they skipped, unless `SEAFIELD_BROWSER_TEST=require` (as `.ci/run` sets): then they fail.

use std::ffi::OsStr;
use std::path::PathBuf;
use std::sync::Arc;
use std::time::{Duration, Instant};

use headless_chrome::protocol::cdp::Input::{
    DispatchMouseEvent, DispatchMouseEventTypeOption, MouseButton,
};
use headless_chrome::protocol::cdp::Page::CaptureScreenshotFormatOption;
use headless_chrome::{Browser, LaunchOptions, Tab};
use seafield_io::{Format, parse_scenario_file};
use seafield_serve::{AppState, BUNDLED_SCENARIO, BUNDLED_SCENARIO_NAME, ServeOptions};
use serde_json::Value;

/// The Chromium to drive, if there is one.
fn chromium() -> Option<PathBuf> {
    if let Some(p) = std::env::var_os("CHROME").map(PathBuf::from) {
        if p.exists() {
            return Some(p);
        }
    }
    let path = std::env::var_os("PATH").unwrap_or_default();
    std::env::split_paths(&path)
        .chain([PathBuf::from("/usr/bin")])
        .flat_map(|d| [d.join("chromium"), d.join("chromium-browser")])
        .find(|p| p.is_file())
}

/// The value of a JavaScript expression.
fn eval(tab: &Tab, expression: &str) -> Value {
    tab.evaluate(expression, false)
        .unwrap_or_else(|e| panic!("{expression}: {e}"))
        .value
        .unwrap_or(Value::Null)
}

/// Waits (at most 60 s) until `expression` is true.
fn wait_until(tab: &Tab, expression: &str, what: &str) {
    let start = Instant::now();
    while eval(tab, expression) != Value::Bool(true) {
        assert!(
            start.elapsed() < Duration::from_secs(60),
            "timed out waiting for {what}"
        );
        std::thread::sleep(Duration::from_millis(50));
    }
}

fn mouse(tab: &Tab, kind: DispatchMouseEventTypeOption, x: f64, y: f64, pressed: bool) {
    let released = matches!(kind, DispatchMouseEventTypeOption::MouseReleased);
    tab.call_method(DispatchMouseEvent {
        Type: kind,
        x,
        y,
        modifiers: None,
        timestamp: None,
        button: Some(if pressed || released {
            MouseButton::Left
        } else {
            MouseButton::None
        }),
        buttons: Some(u32::from(pressed)),
        click_count: Some(1),
        force: None,
        tangential_pressure: None,
        tilt_x: None,
        tilt_y: None,
        twist: None,
        delta_x: None,
        delta_y: None,
        pointer_Type: None,
    })
    .expect("a mouse event");
}

/// The centre of an element, in CSS pixels of the viewport.
fn centre(tab: &Tab, id: &str) -> (f64, f64) {
    eval_point(tab, &format!("document.getElementById('{id}')"))
}

/// The centre of the element `element` (a JavaScript expression).
fn eval_point(tab: &Tab, element: &str) -> (f64, f64) {
    let v = eval(
        tab,
        &format!(
            "JSON.stringify((r => [r.x + r.width / 2, r.y + r.height / 2])(({element}).getBoundingClientRect()))"
        ),
    );
    let xy: Vec<f64> = serde_json::from_str(v.as_str().expect("a string")).unwrap();
    (xy[0], xy[1])
}

/// A server for `scenario` (TOML) started in-process on a free port of 127.0.0.1, and
/// headless Chromium with its page loaded; `None` (the test skips) without Chromium unless
/// `SEAFIELD_BROWSER_TEST=require`.
struct Page {
    tab: Arc<Tab>,
    _browser: Browser,
    _runtime: tokio::runtime::Runtime,
    profile: PathBuf,
}

impl Drop for Page {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.profile);
    }
}

fn open_page(scenario: &str, name: &str) -> Option<Page> {
    let Some(exe) = chromium() else {
        let required = std::env::var("SEAFIELD_BROWSER_TEST").is_ok_and(|v| v == "require");
        assert!(
            !required,
            "SEAFIELD_BROWSER_TEST=require but no Chromium was found (install Debian's chromium package)"
        );
        eprintln!(
            "skipped: no Chromium found (apt-get install chromium; SEAFIELD_BROWSER_TEST=require makes this a failure)"
        );
        return None;
    };
    let runtime = tokio::runtime::Runtime::new().unwrap();
    let listener = runtime
        .block_on(tokio::net::TcpListener::bind("127.0.0.1:0"))
        .unwrap();
    let url = format!("http://{}/", listener.local_addr().unwrap());
    let file = parse_scenario_file(scenario, Format::Toml).unwrap();
    let state = AppState::new(&file, name, Vec::new(), ServeOptions::default()).unwrap();
    runtime.spawn(seafield_serve::serve(listener, state));

    let tag: String = name.chars().filter(char::is_ascii_alphanumeric).collect();
    let profile = std::env::temp_dir().join(format!(
        "seafield-browser-test-{}-{tag}",
        std::process::id()
    ));
    let args: Vec<&OsStr> = [
        "--disable-gpu",
        "--disable-background-networking",
        "--disable-component-update",
        "--disable-sync",
        "--no-first-run",
        "--no-proxy-server",
    ]
    .iter()
    .map(OsStr::new)
    .collect();
    let options = LaunchOptions::default_builder()
        .path(Some(exe))
        .headless(true)
        .sandbox(false)
        .window_size(Some((1400, 900)))
        .user_data_dir(Some(profile.clone()))
        .idle_browser_timeout(Duration::from_secs(120))
        .args(args)
        .build()
        .unwrap();
    let browser = Browser::new(options).expect("Chromium starts");
    let tab = browser.new_tab().unwrap();
    tab.navigate_to(&url)
        .unwrap()
        .wait_until_navigated()
        .unwrap();
    Some(Page {
        tab,
        _browser: browser,
        _runtime: runtime,
        profile,
    })
}

#[test]
fn the_page_draws_the_route_and_replans_when_the_goal_is_dragged() {
    let Some(page) = open_page(BUNDLED_SCENARIO, BUNDLED_SCENARIO_NAME) else {
        return;
    };
    let tab = &page.tab;
    // The bundled example's route is drawn.
    wait_until(
        tab,
        "(() => { const r = document.getElementById('route'); return !!r && Number(r.dataset.points) > 100 && !r.classList.contains('stale'); })()",
        "the route",
    );
    let points = eval(
        tab,
        "Number(document.getElementById('route').dataset.points)",
    );
    let file = parse_scenario_file(BUNDLED_SCENARIO, Format::Toml).unwrap();
    let planned = seafield_io::plan_report(&file.scenario, None).unwrap();
    assert_eq!(
        points,
        Value::from(planned.plan.points.len()),
        "every point of the bundled example's route is drawn"
    );
    let route0 = eval(tab, "document.getElementById('route').getAttribute('d')");
    let plans0 = eval(tab, "Number(document.getElementById('map').dataset.plans)")
        .as_u64()
        .unwrap();
    assert!(
        eval(tab, "document.getElementById('summary').textContent")
            .as_str()
            .unwrap()
            .contains("reached")
    );

    // Drag the goal 150 px to the right and 60 px down with the mouse.
    let (x, y) = centre(tab, "goal");
    mouse(tab, DispatchMouseEventTypeOption::MouseMoved, x, y, false);
    mouse(tab, DispatchMouseEventTypeOption::MousePressed, x, y, true);
    for i in 1..=15 {
        let f = f64::from(i) / 15.0;
        mouse(
            tab,
            DispatchMouseEventTypeOption::MouseMoved,
            x + 150.0 * f,
            y + 60.0 * f,
            true,
        );
        std::thread::sleep(Duration::from_millis(30));
    }
    mouse(
        tab,
        DispatchMouseEventTypeOption::MouseReleased,
        x + 150.0,
        y + 60.0,
        false,
    );

    // A new route is planned to the new goal and drawn.
    wait_until(
        tab,
        &format!(
            "(() => {{ const r = document.getElementById('route'); return !S.inflight && !S.pending && Number(document.getElementById('map').dataset.plans) > {plans0} && r.getAttribute('d') !== {route0} && !r.classList.contains('stale'); }})()"
        ),
        "the new route",
    );
    let goal = eval(tab, "JSON.stringify(S.doc.goal.position)");
    let goal: Vec<f64> = serde_json::from_str(goal.as_str().unwrap()).unwrap();
    assert!(goal[0] > 1.0, "the goal moved east: {goal:?}");
    let last = eval(
        tab,
        "JSON.stringify((p => [p.x, p.y])(S.report.points[S.report.points.length - 1]))",
    );
    let last: Vec<f64> = serde_json::from_str(last.as_str().unwrap()).unwrap();
    let to_goal = ((last[0] - goal[0]).powi(2) + (last[1] - goal[1]).powi(2)).sqrt();
    assert!(
        to_goal < 0.2 + 1e-6,
        "the new route ends at the new goal: {last:?} vs {goal:?}"
    );

    // Half-way through the replay, for the picture.
    eval(
        tab,
        "(() => { const s = document.getElementById('time'); s.value = String(Math.round(Number(s.max) * 0.55)); s.dispatchEvent(new Event('input')); return true; })()",
    );
    let png = tab
        .capture_screenshot(CaptureScreenshotFormatOption::Png, None, None, true)
        .unwrap();
    let target = std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../target"));
    std::fs::create_dir_all(&target).unwrap();
    let shot = target.join("serve-screenshot.png");
    std::fs::write(&shot, &png).unwrap();
    assert!(
        png.len() > 10_000 && png.starts_with(b"\x89PNG"),
        "a real screenshot"
    );
    eprintln!("screenshot: {}", shot.display());
}

#[test]
fn an_imazu_encounter_is_clicked_and_replayed() {
    let case = include_str!("../../../examples/imazu/case-12.toml");
    let Some(page) = open_page(case, "examples/imazu/case-12.toml") else {
        return;
    };
    let tab = &page.tab;
    wait_until(
        tab,
        "(() => { const r = document.getElementById('route'); return !!r && Number(r.dataset.points) > 100; })()",
        "the route",
    );
    assert_eq!(
        eval(
            tab,
            "document.querySelectorAll('#encounters tr.vessel-row').length"
        ),
        Value::from(3),
        "one row per vessel"
    );
    // Click vessel 0 (a real mouse click on its mark): its encounter is shown.
    let (x, y) = eval_point(tab, "document.querySelector('[data-drag=\"vessel:0\"]')");
    mouse(tab, DispatchMouseEventTypeOption::MouseMoved, x, y, false);
    mouse(tab, DispatchMouseEventTypeOption::MousePressed, x, y, true);
    mouse(
        tab,
        DispatchMouseEventTypeOption::MouseReleased,
        x,
        y,
        false,
    );
    wait_until(tab, "S.selected === 0", "vessel 0 selected");
    let info = eval(tab, "document.getElementById('vessel-info').textContent");
    let info = info.as_str().unwrap();
    assert!(
        info.contains("vessels[0]")
            && info.contains("crossing")
            && info.contains("DCPA")
            && info.contains("rule 17"),
        "{info}"
    );
    // Play: own ship and the vessels move together.
    let before = eval(
        tab,
        "document.getElementById('own').getAttribute('points') + '|' + document.querySelector('[data-drag=\"vessel:1\"]').getAttribute('points')",
    );
    eval(tab, "document.getElementById('play').click(), true");
    wait_until(tab, "S.t > 0.3 * S.report.duration_s", "the replay");
    let after = eval(
        tab,
        "document.getElementById('own').getAttribute('points') + '|' + document.querySelector('[data-drag=\"vessel:1\"]').getAttribute('points')",
    );
    let (b, a) = (before.as_str().unwrap(), after.as_str().unwrap());
    let (own_b, ves_b) = b.split_once('|').unwrap();
    let (own_a, ves_a) = a.split_once('|').unwrap();
    assert_ne!(own_b, own_a, "own ship moved");
    assert_ne!(ves_b, ves_a, "the vessel moved");
}
