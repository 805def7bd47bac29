//! The HTML page of the slides' fetch trace (sensor failure), loaded in a real headless
//! Chromium: it renders without errors, the slides' nodes are there in their colours, stepping
//! back hides what had not happened yet, and a screenshot is kept under `target/tmp/pictures/`.
//!
//! Without Chromium the test says so and passes, unless `RAE_REQUIRE_CHROMIUM=1` (CI).

use domains::fetch::sim::SENSOR_FAILURE;
use rae_host::picture::{page, Run};
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};

const BROWSERS: [&str; 3] = ["chromium", "chromium-browser", "google-chrome"];

fn browser() -> Option<&'static str> {
    BROWSERS.into_iter().find(|b| {
        Command::new(b)
            .arg("--version")
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .status()
            .is_ok_and(|s| s.success())
    })
}

fn out_dir() -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("pictures");
    std::fs::create_dir_all(&dir).expect("target/tmp is writable");
    dir
}

/// Runs the browser headless on `url` with `args`, in a profile of its own.
fn headless(browser: &str, profile: &str, args: &[&str], url: &str) -> Output {
    let profile = out_dir().join(profile);
    Command::new(browser)
        .args([
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--hide-scrollbars",
        ])
        .arg(format!("--user-data-dir={}", profile.display()))
        .args(["--enable-logging=stderr", "--v=0"])
        .args(args)
        .arg(url)
        .stdin(Stdio::null())
        .output()
        .expect("the browser runs")
}

/// The class of the tree node labelled `label` in a dumped DOM.
fn class_of<'a>(dom: &'a str, label: &str) -> &'a str {
    let at = dom
        .find(&format!("data-label=\"{label}\""))
        .unwrap_or_else(|| panic!("no node {label} in the page"));
    let open = dom[..at].rfind("<g ").expect("a node is a <g>");
    let tag = &dom[open..at];
    tag.split("class=\"")
        .nth(1)
        .and_then(|c| c.split('"').next())
        .unwrap_or_else(|| panic!("node {label} has no class: {tag}"))
}

fn assert_rendered(output: &Output) -> String {
    let dom = String::from_utf8_lossy(&output.stdout).into_owned();
    let log = String::from_utf8_lossy(&output.stderr);
    assert!(output.status.success(), "the browser failed: {log}");
    assert!(
        dom.contains("data-status=\"ok\"") && dom.contains("<title>rae · fetch</title>"),
        "the page did not finish rendering: {}",
        dom.split("<pre id=\"errors\"").nth(1).unwrap_or(&dom)
    );
    assert!(
        dom.contains("<pre id=\"errors\" hidden=\"\"></pre>"),
        "the page reported errors: {dom}"
    );
    for line in log.lines().filter(|l| l.contains("CONSOLE")) {
        assert!(
            !line.contains("Uncaught") && !line.contains("Error"),
            "console: {line}"
        );
    }
    dom
}

#[test]
fn the_slides_trace_renders_in_chromium_and_steps_through_its_ticks() {
    let Some(browser) = browser() else {
        if std::env::var("RAE_REQUIRE_CHROMIUM").as_deref() == Ok("1") {
            panic!("RAE_REQUIRE_CHROMIUM=1 but none of {BROWSERS:?} runs here");
        }
        eprintln!(
            "skipped: no Chromium here (Debian: apt-get install chromium); \
             set RAE_REQUIRE_CHROMIUM=1 to make this a failure"
        );
        return;
    };
    let report = rae_host::run::fetch(&SENSOR_FAILURE, 200);
    let run = Run {
        title: format!("fetch / {}: {}", SENSOR_FAILURE.name, SENSOR_FAILURE.about),
        metrics: report.recorder.metrics.to_string(),
        history: report.history,
    };
    let dir = out_dir();
    let file = dir.join("fetch-sensor-failure.html");
    std::fs::write(&file, page::html("rae · fetch", &[run])).expect("the page is written");
    let url = format!("file://{}", file.display());
    at_the_end(browser, &url);
    at_tick_1(browser, &url);
    screenshot(browser, &dir, &url);
    for profile in ["profile-end", "profile-t1", "profile-shot"] {
        let _ = std::fs::remove_dir_all(dir.join(profile));
    }
}

/// At the end: every node of the slides' tree, in the colour of how it ended.
fn at_the_end(browser: &str, url: &str) {
    let dom = assert_rendered(&headless(browser, "profile-end", &["--dump-dom"], url));
    for (label, tone) in [
        ("fetch(r1, c2)", "failed"),
        ("m_fetch(r1, c2)", "failed"),
        ("search(r1, c2)", "open"),
        ("m_search(r1, c2)", "failed"),
        ("move_to(r1, loc1)", "ok"),
        ("perceive(loc1)", "failed"),
    ] {
        let class = class_of(&dom, label);
        assert!(
            !class.contains("unborn"),
            "{label} hidden at the end: {class}"
        );
        assert!(
            class.split(' ').any(|c| c == tone),
            "{label} should be {tone}: {class}"
        );
    }
    assert!(dom.contains("data-tick=\"4\""), "opens at the last tick");
    assert!(dom.contains("empty: every task's stack is done"));
}

/// At tick 1: move_to was just triggered, perceive not yet, and the stack holds both entries,
/// top first.
fn at_tick_1(browser: &str, url: &str) {
    let dom = assert_rendered(&headless(
        browser,
        "profile-t1",
        &["--dump-dom"],
        &format!("{url}#t=1"),
    ));
    assert!(dom.contains("data-tick=\"1\""));
    assert!(class_of(&dom, "perceive(loc1)").contains("unborn"));
    let move_to = class_of(&dom, "move_to(r1, loc1)");
    assert!(
        move_to.contains("open") && move_to.contains("fresh"),
        "{move_to}"
    );
    assert!(class_of(&dom, "m_search(r1, c2)").contains("open"));
    let agenda = dom
        .split("class=\"stacks\"")
        .nth(1)
        .and_then(|a| a.split("<h3>Log").next())
        .expect("the agenda pane");
    let search = agenda
        .find(">search(r1, c2) ")
        .expect("search on the stack");
    let fetch = agenda.find(">fetch(r1, c2) ").expect("fetch on the stack");
    assert!(
        search < fetch,
        "the agenda shows its stack top first: {agenda}"
    );
    assert!(agenda.contains("waits for move_to(r1, loc1) #0 triggered"));
}

/// The picture, kept as the test's artefact.
fn screenshot(browser: &str, dir: &Path, url: &str) {
    let shot = dir.join("fetch-sensor-failure.png");
    let _ = std::fs::remove_file(&shot);
    let out = headless(
        browser,
        "profile-shot",
        &[
            &format!("--screenshot={}", shot.display()),
            "--window-size=1200,900",
        ],
        url,
    );
    assert!(out.status.success());
    let size = std::fs::metadata(&shot).map(|m| m.len()).unwrap_or(0);
    assert!(
        size > 10_000,
        "screenshot {} is {size} bytes",
        shot.display()
    );
    eprintln!("screenshot: {}", shot.display());
}
