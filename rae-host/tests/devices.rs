//! The binary reaching an engine over a serial device and over CAN: here the device is one end
//! of a pseudo-terminal pair, and an engine on a thread of the test holds the other end, as a
//! board on a USB serial line or behind an SLCAN adapter would.
#![cfg(unix)]

use domains::fetch::Domain as Fetch;
use domains::fetch::*;
use rae_core::wire::can::CanBus;
use rae_core::wire::link::Link;
use rae_core::wire::serial::Serial;
use rae_core::wire::slcan::Slcan;
use rae_core::wire::transport::{self, Transport};
use rae_core::wire::Message;
use rae_core::{CommandId, Outcome, Reason, Status};
use rae_host::connect::port::{Port, ENGINE_NODE, HOST_NODE, READ_WAIT};
use serialport::{SerialPort, TTYPort};
use std::io::{BufRead, BufReader, Read, Write};
use std::net::TcpListener;
use std::process::{Child, Command as Process, Output, Stdio};
use std::sync::{Mutex, MutexGuard};
use std::time::{Duration, Instant};

/// Held while a pseudo-terminal pair is made and while a binary is started. The pair's ends
/// are opened without close-on-exec and only marked so after, so a binary that another test
/// started in between would inherit them: a copy of an engine's end in another process keeps
/// the device from hanging up when the engine lets go of it.
static SPAWN: Mutex<()> = Mutex::new(());

fn spawning() -> MutexGuard<'static, ()> {
    SPAWN.lock().unwrap_or_else(|e| e.into_inner())
}

/// A pseudo-terminal pair: the engine's end, the device's end (kept open so the pair lives
/// until the binary opens it too) and the device's path.
fn pty() -> (TTYPort, TTYPort, String) {
    let _spawning = spawning();
    let (mut engine, device) = TTYPort::pair().expect("a pseudo-terminal pair");
    for end in [&engine, &device] {
        use nix::fcntl::{fcntl, FcntlArg, FdFlag};
        use std::os::fd::AsRawFd;
        fcntl(end.as_raw_fd(), FcntlArg::F_SETFD(FdFlag::FD_CLOEXEC)).expect("close on exec");
    }
    engine.set_timeout(READ_WAIT).unwrap();
    let path = device.name().expect("the device's path");
    (engine, device, path)
}

/// Starts `command` where no pseudo-terminal is half made ([`SPAWN`]).
fn spawn(command: &mut Process) -> Child {
    let _spawning = spawning();
    command.spawn().expect("the binary runs")
}

fn rae_host(args: &[&str]) -> Output {
    let child = spawn(
        Process::new(env!("CARGO_BIN_EXE_rae-host"))
            .args(args)
            .stdin(Stdio::null())
            .stdout(Stdio::piped())
            .stderr(Stdio::piped()),
    );
    child.wait_with_output().expect("the binary ends")
}

/// Runs the fetch engine in lockstep over `wire` on a thread; gives its steps.
fn engine<T: Transport + Send + 'static>(wire: T) -> std::thread::JoinHandle<u32> {
    std::thread::spawn(move || {
        let mut rae: rae_core::Rae<Fetch, 4, 16> =
            rae_core::Rae::with_default_timeout(Default::default(), 50);
        let mut link: Link<Fetch, T, 32> = Link::new(wire);
        link.run_lockstep(&mut rae, &mut ())
    })
}

/// The binary played the slides' scenario and found the wire the same as in process.
fn played_the_slides(o: &Output) {
    let out = String::from_utf8_lossy(&o.stdout);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(0), "{out}{err}");
    assert!(out.contains("[t= 1] trigger move_to(r1, loc1) #0"), "{out}");
    assert!(
        out.contains("[t= 4] failed to accomplish fetch(r1, c2)"),
        "{out}"
    );
    assert!(out.contains("same as the in-process run"), "{out}");
}

#[test]
fn the_binary_plays_the_slides_scenario_over_a_serial_device() {
    let (end, _device, path) = pty();
    let engine = engine(Serial::<_, 64>::new(Port::new(end)));
    let o = rae_host(&["platform", "--serial", &path, "sensor-failure"]);
    played_the_slides(&o);
    assert!(String::from_utf8_lossy(&o.stdout).contains(&format!("== platform for {path} /")));
    assert!(engine.join().expect("the engine ends") > 0);
}

#[test]
fn the_binary_plays_the_slides_scenario_over_an_slcan_adapter() {
    // The engine reads the bare SLCAN lines an adapter would put on the bus, and skips the
    // adapter's opening commands as lines that are not frames.
    let (end, _device, path) = pty();
    let bus = CanBus::new(Slcan::plain(Port::new(end)), ENGINE_NODE).only_from(&[HOST_NODE]);
    let engine = engine(bus);
    let spec = format!("slcan:{path}");
    played_the_slides(&rae_host(&["platform", "--can", &spec, "sensor-failure"]));
    assert!(engine.join().expect("the engine ends") > 0);
}

/// Three messages of an engine, and a damaged frame after the first.
fn send_three<T: Transport>(wire: &mut T, mut damage: impl FnMut()) {
    let messages: [Message<Fetch>; 3] = [
        Message::Trigger {
            id: CommandId(0),
            command: Command::MoveTo { r: R1, l: LOC1 },
        },
        Message::Status {
            id: CommandId(1),
            status: Status::Failed(Reason::Platform(9)),
        },
        Message::Outcome {
            task: Task::Fetch { r: R1, c: C2 },
            outcome: Outcome::FailedToAccomplish,
            why: Some(rae_core::Reason::Timeout),
        },
    ];
    for (k, m) in messages.iter().enumerate() {
        transport::send(wire, m).expect("sent");
        if k == 0 {
            damage();
        }
    }
}

#[test]
fn the_monitor_watches_a_serial_device_until_it_hangs_up() {
    let (end, _device, path) = pty();
    let mut wire: Serial<_, 64> = Serial::new(Port::new(end));
    let mut watch = spawn(
        Process::new(env!("CARGO_BIN_EXE_rae-host"))
            .args(["monitor", "--serial", &path, "--seconds", "30"])
            .stdout(Stdio::piped()),
    );
    let start = Instant::now();
    send_three(&mut wire, || {});
    // A frame whose check fails, written on the device as the engine's bytes.
    embedded_io::Write::write_all(wire.io(), &[3, 1, 2, 0]).expect("the damaged frame");
    let mut lines = BufReader::new(watch.stdout.take().unwrap()).lines();
    let mut seen = Vec::new();
    while seen.len() < 4 {
        seen.push(lines.next().expect("a line").expect("text"));
    }
    // Hanging up the device's far end ends the watch.
    drop(wire);
    let rest: Vec<String> = lines.map(|l| l.unwrap()).collect();
    assert!(watch.wait().unwrap().success());
    assert!(
        start.elapsed() < Duration::from_secs(20),
        "ended by the hang-up"
    );
    let out = seen.join("\n");
    assert!(out.contains("] trigger move_to(r1, loc1) #0"), "{out}");
    assert!(out.contains("] status #1 failure ("), "{out}");
    assert!(
        out.contains("] failed to accomplish fetch(r1, c2)"),
        "{out}"
    );
    assert!(out.contains("] dropped a frame"), "{out}");
    assert_eq!(rest, ["-- 3 messages, 1 frames dropped"], "{out}");
}

#[test]
fn the_monitor_opens_an_slcan_adapter_over_tcp_and_reads_its_lines() {
    let listener = TcpListener::bind("127.0.0.1:0").expect("a loopback port");
    let addr = listener.local_addr().unwrap().to_string();
    let adapter = std::thread::spawn(move || {
        let (mut socket, _) = listener.accept().expect("the monitor connects");
        // The opening commands, at 125 kbit/s (SLCAN's S4).
        let mut opening = [0u8; 7];
        socket.read_exact(&mut opening).unwrap();
        // An adapter that refuses each command answers BELL, with no CR.
        socket.write_all(&[7, 7, 7]).unwrap();
        socket.set_read_timeout(Some(READ_WAIT)).unwrap();
        let mut bus = CanBus::new(
            Slcan::plain(Port::new(socket.try_clone().unwrap())),
            ENGINE_NODE,
        );
        send_three(&mut bus, || {
            (&socket).write_all(b"t1234zz\r").unwrap();
        });
        opening
    });
    let o = rae_host(&[
        "monitor",
        "--can",
        &format!("slcan:tcp:{addr}"),
        "--bitrate",
        "125000",
        "--seconds",
        "20",
    ]);
    assert_eq!(&adapter.join().unwrap(), b"C\rS4\rO\r");
    let out = String::from_utf8_lossy(&o.stdout);
    assert_eq!(o.status.code(), Some(0), "{out}");
    assert!(out.contains("] trigger move_to(r1, loc1) #0"), "{out}");
    assert!(
        out.contains("] failed to accomplish fetch(r1, c2)"),
        "{out}"
    );
    assert!(out.ends_with("-- 3 messages, 1 frames dropped\n"), "{out}");
}

#[test]
fn a_bad_place_exits_2_naming_the_accepted_forms() {
    let forms = "slcan:DEVICE, slcan:tcp:HOST:PORT, socketcan:IFACE";
    for (spec, why) in [
        ("ttyACM0", "no kind of place"),
        ("can:can0", "`can` is not a kind of place"),
        ("serial:/dev/ttyUSB0", "not a CAN bus"),
        ("slcan:tcp:localhost", "no `:PORT`"),
    ] {
        let o = rae_host(&["platform", "--can", spec, "sensor-failure"]);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{spec}: {err}");
        assert!(err.contains(why) && err.contains(forms), "{spec}: {err}");
        assert!(o.stdout.is_empty(), "nothing ran");
    }
    let o = rae_host(&["monitor", "--tcp", "localhost"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("HOST:PORT"));
}

#[test]
fn one_place_is_needed_and_one_only() {
    for args in [
        &["monitor"][..],
        &["monitor", "--serial", "/dev/null", "--tcp", "127.0.0.1:9"],
    ] {
        let o = rae_host(args);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains("--serial") && err.contains("--tcp"), "{err}");
    }
    let o = rae_host(&["monitor", "--can", "slcan:/dev/x", "--bitrate", "300000"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("500000"));
}

#[test]
fn a_device_that_is_not_there_is_reported_soon_with_its_own_status() {
    let path = "/dev/rae-no-such-device";
    let start = std::time::Instant::now();
    let o = rae_host(&["platform", "--serial", path, "sensor-failure"]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(3), "{err}");
    assert!(err.contains(&format!("cannot reach {path}")), "{err}");
    // The default patience is 1.5 s; the bound here is loose, for a loaded machine.
    assert!(start.elapsed() < std::time::Duration::from_secs(10));
}

#[test]
fn socketcan_is_a_usage_error_without_its_feature_and_opened_with_it() {
    // An interface that no machine has: with the feature, opening it fails and says which.
    let o = rae_host(&["monitor", "--can", "socketcan:raenone0", "--wait", "0"]);
    let err = String::from_utf8_lossy(&o.stderr);
    if cfg!(feature = "socketcan") {
        assert_eq!(o.status.code(), Some(1), "{err}");
        assert!(err.contains("socketcan:raenone0"), "{err}");
    } else {
        assert_eq!(o.status.code(), Some(2), "{err}");
        assert!(err.contains("--features socketcan"), "{err}");
    }
}
