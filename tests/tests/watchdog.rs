//! The watchdog under QEMU: the firmware built to stall (`firmware/boards/mps2-an386/src/bin/stall.rs`) feeds it
//! once per engine step, then stops stepping; the watchdog's NMI marks the stall in RAM that
//! survives a reset, its second expiry resets the board, and the next boot reports it.
//!
//! Without QEMU the test says so and passes, unless `RAE_REQUIRE_QEMU` is set (CI sets it).

use lab::qemu;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// The number in `line` between `before` and the next space.
fn number_after(line: &str, before: &str) -> Option<u32> {
    let rest = &line[line.find(before)? + before.len()..];
    rest.split(' ').next()?.parse().ok()
}

#[test]
fn a_stalled_firmware_is_reset_by_the_watchdog_and_says_so() {
    if !rae_tests::qemu_here() {
        return;
    }
    let image = qemu::build_firmware()
        .expect("the firmware builds")
        .with_file_name("stall");
    let mut child = Command::new(qemu::QEMU)
        .args(["-M", "mps2-an386", "-display", "none", "-monitor", "none"])
        .args(["-semihosting-config", "enable=on,target=native"])
        .arg("-kernel")
        .arg(&image)
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .spawn()
        .expect("QEMU starts");
    // A watchdog that never fires would leave the stall spinning: give up after a minute.
    let start = Instant::now();
    let code = loop {
        if let Some(status) = child.try_wait().expect("QEMU runs") {
            break status.code();
        }
        if start.elapsed() > Duration::from_secs(60) {
            let _ = child.kill();
            panic!("the stalled firmware ran for a minute: the watchdog did not act");
        }
        std::thread::sleep(Duration::from_millis(20));
    };
    let out = std::io::read_to_string(child.stdout.take().expect("piped")).expect("utf-8");
    let lines: Vec<&str> = out.lines().collect();
    assert_eq!(
        code,
        Some(0),
        "QEMU's exit status; the firmware said:\n{out}"
    );
    assert_eq!(lines.len(), 3, "{out}");
    assert!(lines[0].starts_with("stall: first boot"), "{out}");
    let fed = number_after(lines[1], "stall: ").expect("the steps fed");
    assert!(lines[1].ends_with("now stalling"), "{out}");
    // The report comes from the second boot, and counts the feeds the first one made.
    let reported = number_after(lines[2], "after a stall (").expect("the feeds reported");
    assert!(
        lines[2].starts_with("firmware: reset by the watchdog"),
        "{out}"
    );
    assert_eq!(reported, fed, "{out}");
    assert!(fed > 0);
}
