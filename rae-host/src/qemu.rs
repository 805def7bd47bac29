//! Booting the firmware under QEMU (`mps2-an386`, a Cortex-M4) and playing a scenario for its
//! free-running engine over its UART0, which QEMU serves on a local TCP port.

use crate::faults::stream::FaultyStream;
use crate::remote::{serve_free, StdIo, WireReport};
use domains::fetch::sim::Scenario;
use rae_core::wire::serial::Serial;
use std::io;
use std::net::{TcpListener, TcpStream};
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// The QEMU binary.
pub const QEMU: &str = "qemu-system-arm";

/// Whether QEMU can be run here.
pub fn available() -> bool {
    Command::new(QEMU)
        .arg("--version")
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .status()
        .is_ok_and(|s| s.success())
}

/// The firmware crate's directory, beside this one in the repository.
pub fn firmware_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../firmware")
}

/// Builds the firmware (release) and returns the image's path.
pub fn build_firmware() -> io::Result<PathBuf> {
    let dir = firmware_dir();
    let status = Command::new(std::env::var("CARGO").unwrap_or_else(|_| "cargo".into()))
        .args(["build", "--release", "--quiet"])
        .current_dir(&dir)
        .env_remove("RUSTFLAGS")
        .env_remove("CARGO_TARGET_DIR")
        .status()?;
    if !status.success() {
        return Err(io::Error::other("building the firmware failed"));
    }
    Ok(dir.join("target/thumbv7em-none-eabihf/release/rae-firmware"))
}

/// Boots `image`, plays `scenario` for it, and waits for QEMU to exit. Returns what crossed the
/// wire and QEMU's exit code (the firmware's semihosting exit status).
pub fn run(image: &Path, scenario: &Scenario) -> io::Result<(WireReport, i32)> {
    run_with(image, scenario, None)
}

/// As [`run`], the wire between the host and QEMU dropping and flipping each byte with
/// probability `p` when `faults` is `Some((p, seed))`.
pub fn run_with(
    image: &Path,
    scenario: &Scenario,
    faults: Option<(f64, u64)>,
) -> io::Result<(WireReport, i32)> {
    let port = TcpListener::bind("127.0.0.1:0")?.local_addr()?.port();
    let mut child = Command::new(QEMU)
        .args(["-M", "mps2-an386", "-display", "none", "-monitor", "none"])
        .args(["-semihosting-config", "enable=on,target=native"])
        .args([
            "-serial",
            &format!("tcp:127.0.0.1:{port},server=on,wait=on,nodelay=on"),
        ])
        .arg("-kernel")
        .arg(image)
        .stdin(Stdio::null())
        .spawn()?;
    let start = Instant::now();
    let stream = loop {
        match TcpStream::connect(("127.0.0.1", port)) {
            Ok(s) => break s,
            Err(_) if start.elapsed() < Duration::from_secs(20) => {
                std::thread::sleep(Duration::from_millis(20))
            }
            Err(e) => {
                let _ = child.kill();
                return Err(e);
            }
        }
    };
    stream.set_nodelay(true)?;
    stream.set_nonblocking(true)?;
    let report = match faults {
        None => {
            let transport: Serial<StdIo<TcpStream>, 64> = Serial::new(StdIo::new(stream));
            serve_free(transport, scenario, 1000)
        }
        Some((p, seed)) => {
            let faulty = FaultyStream::new(stream, p, seed);
            let transport: Serial<StdIo<FaultyStream<TcpStream>>, 64> =
                Serial::new(StdIo::new(faulty));
            serve_free(transport, scenario, 1000)
        }
    };
    let deadline = Instant::now() + Duration::from_secs(20);
    let code = loop {
        if let Some(status) = child.try_wait()? {
            break status.code().unwrap_or(-1);
        }
        if Instant::now() > deadline {
            let _ = child.kill();
            break -1;
        }
        std::thread::sleep(Duration::from_millis(10));
    };
    Ok((report?, code))
}
