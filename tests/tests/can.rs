//! The CAN transport: the identifier scheme, every message in one classic frame, a lockstep run
//! over an in-process loopback bus, and the same over SLCAN on a socket.

use domains::fetch::sim::SCENARIOS;
use domains::fetch::{Command, Domain as Fetch, Fact, Task, C2, LOC1, LOC3, R1};
use embedded_can::{ExtendedId, Frame, Id, StandardId};
use rae_core::wire::can::{identifier, split, CanBus, CanFrame};
use rae_core::wire::slcan::{self, Slcan, SlcanError};
use rae_core::wire::transport;
use rae_core::wire::Message;
use rae_core::{CommandId, Outcome, Status};
use rae_host::remote::{remote_and_local, StdIo};
use rae_tests::bus;
use std::os::unix::net::UnixStream;

#[test]
fn identifiers_carry_kind_and_node() {
    let id = identifier(3, 42).unwrap();
    assert_eq!(id.as_raw(), 3 << 7 | 42);
    assert_eq!(split(Id::Standard(id)), Some((3, 42)));
    assert_eq!(identifier(16, 0), None);
    assert_eq!(identifier(1, 128), None);
    assert_eq!(split(Id::Extended(ExtendedId::new(5).unwrap())), None);
    assert!(
        identifier(2, 0).unwrap().as_raw() < identifier(6, 0).unwrap().as_raw(),
        "triggers win over outcomes"
    );
}

#[test]
fn every_message_fits_one_classic_frame_and_comes_back() {
    let messages: Vec<Message<Fetch>> = vec![
        Message::Trigger {
            id: CommandId(300),
            command: Command::Take {
                r: R1,
                o: C2,
                l: LOC3,
            },
        },
        Message::Status {
            id: CommandId(300),
            status: Status::Failed(rae_core::Reason::Platform(7)),
        },
        Message::Fact(Fact::Pos { c: C2, value: LOC3 }),
        Message::Task(Task::Fetch { r: R1, c: C2 }),
        Message::Outcome {
            task: Task::Fetch { r: R1, c: C2 },
            outcome: Outcome::Accomplished,
            why: None,
        },
        // The longest outcome: a task with two fields, a reason with a code.
        Message::Outcome {
            task: Task::Emergency { l: LOC1, i: 9 },
            outcome: Outcome::FailedToAccomplish,
            why: Some(rae_core::Reason::Platform(7)),
        },
        Message::Sync {
            step: 70_000,
            next: 3,
        },
    ];
    let (a, b) = bus();
    let (mut tx, mut rx) = (CanBus::new(a, 1), CanBus::new(b, 2));
    for m in messages {
        transport::send(&mut tx, &m).unwrap();
        let frame = *tx.controller().tx.lock().unwrap().back().unwrap();
        assert!(frame.dlc() <= 8);
        assert_eq!(split(frame.id()), Some((m.kind(), 1)));
        assert_eq!(transport::receive::<Fetch, _>(&mut rx), Some(Ok(m)));
    }
    assert_eq!(transport::receive::<Fetch, _>(&mut rx), None);
}

#[test]
fn a_lockstep_run_over_a_loopback_bus_matches_the_in_process_run() {
    for scenario in SCENARIOS {
        let (a, b) = bus();
        let (remote, local) = remote_and_local(CanBus::new(a, 1), CanBus::new(b, 2), scenario);
        assert_eq!(remote.lines, local, "scenario {}", scenario.name);
    }
}

#[test]
fn slcan_lines_encode_and_decode() {
    let f = CanFrame::new(StandardId::new(0x123).unwrap(), &[0x11, 0x22, 0x33]).unwrap();
    let mut out = [0u8; 27];
    let n = slcan::encode(&f, &mut out);
    assert_eq!(&out[..n], b"t1233112233\r");
    assert_eq!(slcan::decode(b"t1233112233"), Ok(Some(f)));
    let e = CanFrame::new(ExtendedId::new(0x1ABCDEF0).unwrap(), &[]).unwrap();
    let n = slcan::encode(&e, &mut out);
    assert_eq!(&out[..n], b"T1ABCDEF00\r");
    assert_eq!(slcan::decode(&out[..n - 1]), Ok(Some(e)));
    assert_eq!(
        slcan::decode(b"z"),
        Ok(None),
        "an adapter's acknowledgement is not a frame"
    );
    assert_eq!(slcan::decode(b"t12"), Err(SlcanError::Malformed));
    assert_eq!(
        slcan::decode(b"t1239"),
        Err(SlcanError::Malformed),
        "length above 8"
    );
    assert_eq!(
        slcan::decode(b"t12321"),
        Err(SlcanError::Malformed),
        "data shorter than its length"
    );
    assert_eq!(slcan::decode(b"tXYZ0"), Err(SlcanError::Malformed));
}

#[test]
fn checked_slcan_lines_catch_every_single_character_edit() {
    let frames = [
        CanFrame::new(StandardId::new(0x123).unwrap(), &[0x11, 0x22, 0x33]).unwrap(),
        CanFrame::new(StandardId::new(0x7FF).unwrap(), &[0; 8]).unwrap(),
        CanFrame::new(ExtendedId::new(0x1ABCDEF0).unwrap(), &[]).unwrap(),
    ];
    let (mut edits, mut undetected) = (0u32, 0u32);
    for f in frames {
        let mut out = [0u8; slcan::MAX_LINE];
        let n = slcan::encode_checked(&f, &mut out);
        let line = &out[..n - 1];
        assert_eq!(slcan::decode_checked(line), Ok(Some(f)));
        let mut check = |edited: Vec<u8>| {
            edits += 1;
            // A CR inside the line ends it early: each piece is a line of its own.
            for piece in edited.split(|c| *c == b'\r' || *c == b'\n') {
                if let Ok(Some(got)) = slcan::decode_checked(piece) {
                    undetected += (got != f) as u32;
                }
            }
        };
        for k in 0..line.len() {
            let mut v = line.to_vec();
            v.remove(k);
            check(v);
            for c in 0..=255u8 {
                if c != line[k] {
                    let mut v = line.to_vec();
                    v[k] = c;
                    check(v);
                }
            }
        }
        for k in 0..=line.len() {
            for c in 0..=255u8 {
                let mut v = line.to_vec();
                v.insert(k, c);
                check(v);
            }
        }
    }
    println!("single-character edits of checked SLCAN lines: {edits}, undetected {undetected}");
    assert_eq!(undetected, 0);
}

#[test]
fn a_lockstep_run_over_slcan_on_a_socket_matches_the_in_process_run() {
    for scenario in SCENARIOS {
        let (engine_end, host_end) = UnixStream::pair().unwrap();
        engine_end.set_nonblocking(true).unwrap();
        host_end.set_nonblocking(true).unwrap();
        let engine = CanBus::new(Slcan::new(StdIo::new(engine_end)), 1);
        let host = CanBus::new(Slcan::new(StdIo::new(host_end)), 2);
        let (remote, local) = remote_and_local(engine, host, scenario);
        assert_eq!(remote.lines, local, "scenario {}", scenario.name);
    }
}
