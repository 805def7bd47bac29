//! `lab screenshot`: the README's picture, `docs/fetch-sensor-failure.png`, taken again from
//! the page as the code draws it now (the slides' sensor-failure run), in headless Chromium.

use domains::fetch::sim::SENSOR_FAILURE;
use rae_host::picture::{page, Run};
use std::path::Path;
use std::process::{Command, Stdio};

/// The browsers tried, in order.
const BROWSERS: [&str; 3] = ["chromium", "chromium-browser", "google-chrome"];

/// Writes the page of the sensor-failure run and its picture at `png`, 1200 × 900.
pub fn take(png: &Path) -> Result<(), String> {
    let browser = BROWSERS
        .into_iter()
        .find(|b| {
            Command::new(b)
                .arg("--version")
                .stdout(Stdio::null())
                .stderr(Stdio::null())
                .status()
                .is_ok_and(|s| s.success())
        })
        .ok_or_else(|| {
            format!("none of {BROWSERS:?} runs here (Debian: apt-get install chromium)")
        })?;
    let report = rae_host::run::fetch(&SENSOR_FAILURE, 200);
    let run = Run {
        title: format!("fetch / {}: {}", SENSOR_FAILURE.name, SENSOR_FAILURE.about),
        metrics: report.recorder.metrics.to_string(),
        history: report.history,
    };
    let dir = std::env::temp_dir().join(format!("rae-screenshot-{}", std::process::id()));
    std::fs::create_dir_all(&dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    let html = dir.join("fetch-sensor-failure.html");
    std::fs::write(&html, page::html("rae · fetch", &[run]))
        .map_err(|e| format!("{}: {e}", html.display()))?;
    let out = Command::new(browser)
        .args([
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--hide-scrollbars",
        ])
        // Without these, Chromium's background connections fail on a closed network.
        .args([
            "--disable-background-networking",
            "--disable-component-update",
            "--no-first-run",
        ])
        .arg(format!("--user-data-dir={}", dir.join("profile").display()))
        .arg(format!("--screenshot={}", png.display()))
        .arg("--window-size=1200,900")
        .arg(format!("file://{}", html.display()))
        .stdin(Stdio::null())
        .output()
        .map_err(|e| format!("{browser}: {e}"))?;
    let _ = std::fs::remove_dir_all(&dir);
    if out.status.success() && png.exists() {
        Ok(())
    } else {
        Err(format!(
            "{browser} failed: {}",
            String::from_utf8_lossy(&out.stderr)
                .lines()
                .last()
                .unwrap_or("")
        ))
    }
}
