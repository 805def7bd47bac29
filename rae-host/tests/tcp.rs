//! The binary as the platform of, or the monitor of, an engine reached over TCP: here an engine
//! on a thread of the test, listening on a loopback port as QEMU's socket does.

use domains::fetch::Domain as Fetch;
use domains::fetch::*;
use rae_core::wire::link::Link;
use rae_core::wire::serial::Serial;
use rae_core::wire::Message;
use rae_core::{CommandId, Outcome, Reason, Status};
use rae_host::remote::StdIo;
use std::net::{TcpListener, TcpStream};
use std::process::Command as Process;
use std::time::{Duration, Instant};

fn listen() -> (TcpListener, String) {
    let listener = TcpListener::bind("127.0.0.1:0").expect("a loopback port");
    let addr = listener.local_addr().unwrap().to_string();
    (listener, addr)
}

fn serial(stream: TcpStream) -> Serial<StdIo<TcpStream>, 64> {
    stream.set_nodelay(true).unwrap();
    stream.set_nonblocking(true).unwrap();
    Serial::new(StdIo::new(stream))
}

#[test]
fn the_binary_plays_the_slides_scenario_for_an_engine_over_tcp() {
    let (listener, addr) = listen();
    let engine = std::thread::spawn(move || {
        let (stream, _) = listener.accept().expect("the host connects");
        let mut rae: rae_core::Rae<Fetch, 4, 16> =
            rae_core::Rae::with_default_timeout(Default::default(), 50);
        let mut link: Link<Fetch, _, 32> = Link::new(serial(stream));
        link.run_lockstep(&mut rae, &mut ())
    });
    let o = Process::new(env!("CARGO_BIN_EXE_rae-host"))
        .args(["platform", "--tcp", &addr, "sensor-failure"])
        .output()
        .expect("the binary runs");
    let out = String::from_utf8_lossy(&o.stdout);
    assert_eq!(
        o.status.code(),
        Some(0),
        "{out}{}",
        String::from_utf8_lossy(&o.stderr)
    );
    assert!(out.contains("[t= 1] trigger move_to(r1, loc1) #0"), "{out}");
    assert!(out.contains("failed to accomplish fetch(r1, c2)"), "{out}");
    assert!(out.contains("same as the in-process run"), "{out}");
    assert!(engine.join().expect("the engine ends") > 0);
}

#[test]
fn the_monitor_prints_what_the_engine_sends_and_counts_damaged_frames() {
    let (listener, addr) = listen();
    let engine = std::thread::spawn(move || {
        let (stream, _) = listener.accept().expect("the monitor connects");
        let mut wire = serial(stream.try_clone().unwrap());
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
            rae_core::wire::transport::send(&mut wire, m).expect("sent");
            if k == 0 {
                // A frame whose check fails.
                use std::io::Write;
                (&stream).write_all(&[3, 1, 2, 0]).unwrap();
            }
        }
        // Closing ends the watch.
    });
    let start = Instant::now();
    let o = Process::new(env!("CARGO_BIN_EXE_rae-host"))
        .args(["monitor", "--tcp", &addr, "--seconds", "20"])
        .output()
        .expect("the binary runs");
    engine.join().unwrap();
    let out = String::from_utf8_lossy(&o.stdout);
    assert_eq!(o.status.code(), Some(0), "{out}");
    assert!(out.contains("] trigger move_to(r1, loc1) #0"), "{out}");
    assert!(out.contains("] dropped a frame"), "{out}");
    assert!(out.contains("] status #1 failure ("), "{out}");
    assert!(
        out.contains("] failed to accomplish fetch(r1, c2)"),
        "{out}"
    );
    assert!(out.ends_with("-- 3 messages, 1 frames dropped\n"), "{out}");
    assert!(
        start.elapsed() < Duration::from_secs(15),
        "the watch ends when the engine closes"
    );
}

#[test]
fn the_monitor_says_a_hello_is_another_domains_and_names_it() {
    use rae_core::Domain as _;
    let (listener, addr) = listen();
    let engine = std::thread::spawn(move || {
        let (stream, _) = listener.accept().expect("the monitor connects");
        let mut wire = serial(stream);
        let hello: Message<domains::door::Domain> = Message::Hello {
            hash: domains::door::Domain::HASH,
            session: 1,
            peer: 0,
        };
        rae_core::wire::transport::send(&mut wire, &hello).expect("sent");
    });
    let o = Process::new(env!("CARGO_BIN_EXE_rae-host"))
        .args(["monitor", "--tcp", &addr, "--seconds", "20"])
        .output()
        .expect("the binary runs");
    engine.join().unwrap();
    let out = String::from_utf8_lossy(&o.stdout);
    assert_eq!(o.status.code(), Some(0), "{out}");
    assert!(out.contains("NOT the fetch domain"), "{out}");
    assert!(out.contains("it is the door domain's"), "{out}");
}

#[test]
fn a_refused_port_is_reported_soon_with_its_own_status() {
    let (listener, addr) = listen();
    drop(listener);
    let start = Instant::now();
    let o = Process::new(env!("CARGO_BIN_EXE_rae-host"))
        .args(["platform", "--tcp", &addr, "sensor-failure"])
        .output()
        .expect("the binary runs");
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(3), "{err}");
    assert!(err.contains(&format!("cannot reach tcp:{addr}")), "{err}");
    assert!(err.contains("refused") && err.contains("--wait"), "{err}");
    // The default patience is 1.5 s; the bound here is loose, for a loaded machine.
    assert!(
        start.elapsed() < Duration::from_secs(10),
        "{:?}",
        start.elapsed()
    );
}
