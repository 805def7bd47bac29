//! The CAN transport: the identifier scheme, every fetch message in one classic frame, a
//! lockstep run over an in-process loopback bus, and the same over SLCAN on a socket; messages
//! longer than a frame as segments, their reassembly's edge cases, and issue 20's warehouse
//! (a task of three objects) acting and under faults over CAN.

use domains::fetch::sim::SCENARIOS;
use domains::fetch::{Command, Domain as Fetch, Fact, Task, C2, LOC1, LOC3, R1};
use embedded_can::{ExtendedId, Frame, Id, StandardId};
use rae_core::wire::can::{
    bound_identifier, host_node, identifier, seal, split, CanBus, CanFrame, Segment,
    FRAMES_PER_RECEIVE, MAX_CONTROLLER,
};
use rae_core::wire::slcan::{self, Slcan, SlcanError};
use rae_core::wire::transport;
use rae_core::wire::Message;
use rae_core::wire::{Dropped, Transport};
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
    // A segment's identifier extends the standard one: the same kind and node on top.
    assert_eq!(
        split(Id::Extended(
            ExtendedId::new(3 << 25 | 42 << 18 | 5).unwrap()
        )),
        Some((3, 42))
    );
    assert!(
        identifier(2, 0).unwrap().as_raw() < identifier(6, 0).unwrap().as_raw(),
        "triggers win over outcomes"
    );
    // Any node's statuses and outcomes, bound or not, win over any node's trace events.
    use rae_core::wire::kind;
    let raw = |id: Id| match id {
        Id::Standard(s) => (s.as_raw() as u32) << 18,
        Id::Extended(e) => e.as_raw(),
    };
    for urgent in [kind::STATUS, kind::OUTCOME, kind::TRIGGER, kind::HELLO] {
        let worst = raw(Id::Extended(
            bound_identifier(urgent, 127, u16::MAX).unwrap(),
        ));
        let best_trace = raw(Id::Standard(identifier(kind::TRACE, 0).unwrap()));
        assert!(worst < best_trace, "kind {urgent} wins over trace events");
    }
    // Each controller and its host end are a pair of nodes, every pair apart.
    let mut nodes = std::collections::HashSet::new();
    for n in 1..=MAX_CONTROLLER {
        assert!(nodes.insert(n) && nodes.insert(host_node(n)));
        assert!(host_node(n) <= rae_core::wire::can::MAX_NODE);
    }
}

#[test]
fn a_session_message_carries_its_key_in_the_identifier_and_only_its_session_takes_it() {
    let (a, b) = bus();
    let (mut tx, mut rx) = (CanBus::new(a, 1), CanBus::new(b, 2));
    let take = |rx: &mut CanBus<rae_tests::Loopback>| {
        let got = rx.receive().map(|r| r.map(<[u8]>::to_vec));
        (got, rx.bound())
    };
    for m in [message(3, 9, 0), message(6, 26, 1)] {
        tx.bind(0x1234);
        rx.bind(0x1234);
        tx.send_bound(&m).unwrap();
        let frames: Vec<CanFrame> = tx.controller().tx.lock().unwrap().clone().into();
        for f in &frames {
            let Id::Extended(id) = f.id() else {
                panic!("a bound frame has an extended identifier")
            };
            match Segment::of(id) {
                Some(seg) => assert_eq!(seg.seal, seal(0x1234)),
                None => assert_eq!(id, bound_identifier(3, 1, 0x1234).unwrap()),
            }
            assert_eq!(
                split(f.id()),
                Some((m[0], 1)),
                "the kind keeps its priority"
            );
        }
        let send = |tx: &mut CanBus<rae_tests::Loopback>, bound: bool| {
            tx.controller().tx.lock().unwrap().clear();
            if bound {
                tx.send_bound(&m).unwrap();
            } else {
                tx.send(&m).unwrap();
            }
            let frames: Vec<CanFrame> = tx.controller().tx.lock().unwrap().drain(..).collect();
            frames
        };
        let frames = send(&mut tx, true);
        rx.controller()
            .rx
            .lock()
            .unwrap()
            .extend(frames.iter().copied());
        assert_eq!(take(&mut rx), (Some(Ok(m.clone())), true));
        // The same frames in another session (a restart of either end since): taken, refused
        // by the link as not bound.
        rx.bind(0x4321);
        rx.controller()
            .rx
            .lock()
            .unwrap()
            .extend(frames.iter().copied());
        assert_eq!(take(&mut rx), (Some(Ok(m.clone())), false));
        // Sent bound to no session: not bound to one; bound to none where none is.
        let plain = send(&mut tx, false);
        rx.controller()
            .rx
            .lock()
            .unwrap()
            .extend(plain.iter().copied());
        assert_eq!(take(&mut rx), (Some(Ok(m.clone())), false));
        rx.bind(0);
        rx.controller()
            .rx
            .lock()
            .unwrap()
            .extend(plain.iter().copied());
        assert_eq!(take(&mut rx), (Some(Ok(m.clone())), true));
        tx.controller().tx.lock().unwrap().clear();
    }
    // An extended identifier that is neither a bound frame's nor a segment's is no one's.
    let odd = ExtendedId::new(3 << 25 | 1 << 18 | 1 << 16).unwrap();
    assert_eq!(
        receive_all(&[CanFrame::new(odd, &[1]).unwrap()]),
        vec![Err(Dropped::Unknown)]
    );
}

#[test]
fn a_frame_of_an_earlier_session_is_almost_never_taken_for_one_of_the_next() {
    use rae_core::wire::session::{key, tag};
    // One end restarts under another number; a frame of the old session, one frame or a
    // segmented message, reaches the new one: taken only if bound to its key and under its tag.
    let mut rng = Rng(0x57A1E);
    let (a, b) = bus();
    let (mut tx, mut rx) = (CanBus::new(a, 1), CanBus::new(b, 2));
    // RAE_STALE_TRIES for more.
    let tries: u32 = std::env::var("RAE_STALE_TRIES")
        .ok()
        .and_then(|t| t.parse().ok())
        .unwrap_or(100_000);
    let (mut one, mut segmented) = (0u32, 0u32);
    for _ in 0..tries {
        let n = |rng: &mut Rng| (1 + rng.below(65_535)) as u16;
        let (old, peer) = (n(&mut rng), n(&mut rng));
        let new = loop {
            let x = n(&mut rng);
            if x != old {
                break x;
            }
        };
        tx.bind(key(old, peer));
        rx.bind(key(new, peer));
        let same_tag = tag(old, peer) == tag(new, peer);
        for (m, count) in [
            (message(3, 9, 0), &mut one),
            (message(6, 26, 0), &mut segmented),
        ] {
            tx.send_bound(&m).unwrap();
            let frames: Vec<CanFrame> = tx.controller().tx.lock().unwrap().drain(..).collect();
            rx.controller().rx.lock().unwrap().extend(frames);
            while let Some(got) = rx.receive() {
                *count += (got.is_ok() && rx.bound() && same_tag) as u32;
            }
        }
    }
    println!("stale frames taken in {tries} restarts: one frame {one}, segmented {segmented}");
    assert_eq!(one, 0, "a new number changes the key");
    assert!(segmented * 1000 < tries, "8 bits of seal and 3 of tag");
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

/// A sender's segmented message as frames: `CanBus` node 1 sends `message` onto a loopback bus.
fn frames_of(message: &[u8]) -> Vec<CanFrame> {
    let (a, _b) = bus();
    let mut tx = CanBus::new(a, 1);
    tx.send(message).unwrap();
    let frames: Vec<CanFrame> = tx.controller().tx.lock().unwrap().drain(..).collect();
    frames
}

/// Feeds `frames` to a fresh receiver (node 2) and reads until nothing more is waiting.
fn receive_all(frames: &[CanFrame]) -> Vec<Result<Vec<u8>, Dropped>> {
    let (_a, b) = bus();
    let mut rx = CanBus::new(b, 2);
    receive_into(&mut rx, frames)
}

fn receive_into(
    rx: &mut CanBus<rae_tests::Loopback>,
    frames: &[CanFrame],
) -> Vec<Result<Vec<u8>, Dropped>> {
    rx.controller()
        .rx
        .lock()
        .unwrap()
        .extend(frames.iter().copied());
    let mut got = Vec::new();
    loop {
        let before = rx.controller().rx.lock().unwrap().len();
        let next = rx.receive().map(|r| r.map(<[u8]>::to_vec));
        let after = rx.controller().rx.lock().unwrap().len();
        assert!(
            before - after <= FRAMES_PER_RECEIVE,
            "one receive reads a bounded number of frames"
        );
        match next {
            Some(r) => got.push(r),
            None if after == 0 => return got,
            None => {}
        }
    }
}

/// A message of kind `kind` and `len` bytes, its bytes counting from `seed`.
fn message(kind: u8, len: usize, seed: u8) -> Vec<u8> {
    std::iter::once(kind)
        .chain((1..len).map(|k| seed.wrapping_add(k as u8)))
        .collect()
}

#[test]
fn a_message_longer_than_a_frame_goes_as_segments_and_one_that_fits_as_before() {
    // One that fits: the standard frame of old, bit for bit.
    let short = message(3, 9, 0);
    let frames = frames_of(&short);
    assert_eq!(frames.len(), 1);
    assert_eq!(frames[0].id(), Id::Standard(identifier(3, 1).unwrap()));
    assert_eq!(frames[0].data(), &short[1..]);
    for len in [10, 17, 18, 25, 26, transport::MAX_MESSAGE] {
        let m = message(6, len, len as u8);
        let frames = frames_of(&m);
        assert_eq!(frames.len(), (len - 1).div_ceil(8), "{len} bytes");
        for (k, f) in frames.iter().enumerate() {
            let Id::Extended(id) = f.id() else {
                panic!("a segment has an extended identifier")
            };
            let seg = Segment::of(id).unwrap();
            assert_eq!((seg.kind, seg.node, seg.index as usize), (6, 1, k));
            assert_eq!(seg.last as usize, frames.len() - 1);
            // The top 11 bits are the standard identifier: the kind keeps its priority.
            assert_eq!(id.as_raw() >> 18, identifier(6, 1).unwrap().as_raw() as u32);
            assert_eq!(split(f.id()), Some((6, 1)));
        }
        assert_eq!(receive_all(&frames), vec![Ok(m)], "{len} bytes");
    }
    let (a, _b) = bus();
    assert_eq!(
        CanBus::new(a, 1).send(&message(6, transport::MAX_MESSAGE + 1, 0)),
        Err(rae_core::ErrorKind::Other),
        "longer than the receiver's buffer"
    );
}

#[test]
fn a_lost_middle_segment_drops_the_message_once_and_the_next_comes_whole() {
    let (first, second) = (message(6, 30, 1), message(6, 30, 2));
    let mut frames = frames_of(&first);
    frames.remove(1);
    frames.extend(frames_of(&second));
    // Both from the same sender: the second under the next counter.
    let (a, _b) = bus();
    let mut tx = CanBus::new(a, 1);
    tx.send(&first).unwrap();
    tx.send(&second).unwrap();
    let mut frames: Vec<CanFrame> = tx.controller().tx.lock().unwrap().drain(..).collect();
    frames.remove(1);
    assert_eq!(
        receive_all(&frames),
        vec![Err(Dropped::Corrupt), Ok(second)],
        "the rest of the broken message is ignored, not counted again"
    );
    // A lost first segment: the tail is dropped once.
    let mut frames = frames_of(&first);
    frames.remove(0);
    assert_eq!(receive_all(&frames), vec![Err(Dropped::Corrupt)]);
    // A lost last segment: the message is dropped when the next one starts.
    let mut tx = CanBus::new(bus().0, 1);
    tx.send(&first).unwrap();
    tx.send(&message(2, 12, 9)).unwrap();
    let mut frames: Vec<CanFrame> = tx.controller().tx.lock().unwrap().drain(..).collect();
    frames.remove(3);
    assert_eq!(
        receive_all(&frames),
        vec![Err(Dropped::Corrupt), Ok(message(2, 12, 9))]
    );
}

#[test]
fn a_duplicated_segment_is_ignored() {
    let m = message(6, 26, 3);
    let frames = frames_of(&m);
    for k in 0..frames.len() {
        let mut doubled = frames.clone();
        doubled.insert(k + 1, frames[k]);
        assert_eq!(
            receive_all(&doubled),
            vec![Ok(m.clone())],
            "segment {k} twice"
        );
    }
}

#[test]
fn interleaved_senders_cost_at_most_one_message_and_never_mix_them() {
    let (a, b) = (message(6, 30, 10), message(6, 30, 20));
    let from_1 = frames_of(&a);
    let (c, _d) = bus();
    let mut node3 = CanBus::new(c, 3);
    node3.send(&b).unwrap();
    let from_3: Vec<CanFrame> = node3.controller().tx.lock().unwrap().drain(..).collect();
    let mixed: Vec<CanFrame> = from_1
        .iter()
        .zip(&from_3)
        .flat_map(|(x, y)| [*x, *y])
        .collect();
    let got = receive_all(&mixed);
    let taken: Vec<&Vec<u8>> = got.iter().filter_map(|r| r.as_ref().ok()).collect();
    assert_eq!(
        taken,
        vec![&b],
        "the newer message is assembled, the older dropped"
    );
    assert!(got
        .iter()
        .all(|r| matches!(r, Ok(_) | Err(Dropped::Corrupt))));
    // Each whole, one after the other: both taken.
    let one_then_other: Vec<CanFrame> = from_1.iter().chain(&from_3).copied().collect();
    assert_eq!(receive_all(&one_then_other), vec![Ok(a), Ok(b)]);
    // A standard frame between segments takes nothing from the message in assembly.
    let mut with_single = from_1.clone();
    with_single.insert(1, frames_of(&message(7, 3, 0))[0]);
    assert_eq!(
        receive_all(&with_single),
        vec![Ok(message(7, 3, 0)), Ok(message(6, 30, 10))]
    );
}

#[test]
fn a_segment_count_past_the_buffer_is_oversize_and_displaces_nothing() {
    let seg = |index: u8, last: u8, counter: u16| {
        let id = Segment {
            kind: 6,
            node: 1,
            counter,
            seal: 0,
            index,
            last,
        }
        .id()
        .unwrap();
        CanFrame::new(id, &[0xAA; 8]).unwrap()
    };
    // Five segments would be 33 bytes and more: past the 32 of the buffer.
    let too_many: Vec<CanFrame> = (0..5).map(|k| seg(k, 4, 7)).collect();
    assert_eq!(receive_all(&too_many), vec![Err(Dropped::Oversize)]);
    let m = message(6, 30, 5);
    let mut frames = frames_of(&m);
    frames.insert(1, seg(0, 7, 5));
    assert_eq!(
        receive_all(&frames),
        vec![Err(Dropped::Oversize), Ok(m)],
        "the message in assembly goes on"
    );
    // Nonsense identifiers: an index past the last, a segmented message of one segment, a
    // short segment before the last.
    let short = CanFrame::new(
        Segment {
            kind: 6,
            node: 1,
            counter: 0,
            seal: 0,
            index: 0,
            last: 2,
        }
        .id()
        .unwrap(),
        &[1, 2],
    )
    .unwrap();
    assert_eq!(
        receive_all(&[seg(3, 2, 0), seg(0, 0, 0), short]),
        vec![Err(Dropped::Corrupt); 3]
    );
}

/// A small xorshift generator, seeded.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        self.0
    }
    fn below(&mut self, n: u64) -> u64 {
        self.next() % n
    }
}

#[test]
fn frames_lost_duplicated_or_reordered_never_make_a_message_that_was_not_sent() {
    let mut rng = Rng(0x5EED);
    let (a, _b) = bus();
    let mut tx = CanBus::new(a, 1);
    let (_c, d) = bus();
    let mut rx = CanBus::new(d, 2);
    let (mut sent, mut taken, mut dropped) = (Vec::new(), 0, 0);
    for round in 0..3000 {
        let m = message(
            1 + rng.below(14) as u8,
            2 + rng.below(31) as usize,
            round as u8,
        );
        tx.send(&m).unwrap();
        sent.push(m);
        let mut frames: Vec<CanFrame> = tx.controller().tx.lock().unwrap().drain(..).collect();
        match rng.below(8) {
            0 => drop(frames.remove(rng.below(frames.len() as u64) as usize)),
            1 => {
                let k = rng.below(frames.len() as u64) as usize;
                frames.insert(k, frames[k]);
            }
            2 if frames.len() > 1 => {
                let k = rng.below(frames.len() as u64 - 1) as usize;
                frames.swap(k, k + 1);
            }
            _ => {}
        }
        for got in receive_into(&mut rx, &frames) {
            match got {
                Ok(m) => {
                    assert!(sent.contains(&m), "round {round}: {m:?} was never sent");
                    taken += 1;
                }
                Err(_) => dropped += 1,
            }
        }
    }
    println!("3000 messages: taken {taken}, drops reported {dropped}");
    assert!(taken > 2000 && dropped > 0);
}

#[test]
fn any_frame_at_all_is_read_without_a_panic() {
    let mut rng = Rng(0xF00D);
    let (_a, b) = bus();
    let mut rx = CanBus::new(b, 2);
    let mut frames = Vec::new();
    for _ in 0..20_000 {
        let len = rng.below(9) as usize;
        let data: Vec<u8> = (0..len).map(|_| rng.next() as u8).collect();
        // Segments of few counters and kinds, so they meet each other; and any identifier.
        let id = match rng.below(3) {
            0 => Id::Extended(
                Segment {
                    kind: rng.below(16) as u8,
                    node: rng.below(4) as u8,
                    counter: rng.below(3) as u16,
                    seal: rng.below(2) as u8,
                    index: rng.below(8) as u8,
                    last: rng.below(8) as u8,
                }
                .id()
                .unwrap(),
            ),
            1 => Id::Extended(ExtendedId::new(rng.below(1 << 29) as u32).unwrap()),
            _ => Id::Standard(StandardId::new(rng.below(1 << 11) as u16).unwrap()),
        };
        frames.push(CanFrame::new(id, &data).unwrap());
    }
    // Each receive reads a bounded number of frames (checked in `receive_into`).
    for m in receive_into(&mut rx, &frames).into_iter().flatten() {
        assert!(m.len() <= transport::MAX_MESSAGE);
    }
}

#[test]
fn the_warehouse_acts_over_can_and_slcan_as_over_serial_and_in_process() {
    use rae_host::faults::harness::{self, CanWire, SerialWire, SlcanWire, Verdict, HANG_LIMIT};
    use rae_host::faults::Fault;
    use rae_tests::warehouse;
    const {
        assert!(
            Message::<warehouse::Domain>::MAX_SIZE > 1 + rae_core::wire::can::DATA_SIZE,
            "some of its messages need more than one frame"
        )
    };
    for case in warehouse::cases() {
        let over = [
            harness::run::<_, _, SerialWire>(&case, Fault::Drop, 0.0, 1, HANG_LIMIT),
            harness::run::<_, _, CanWire>(&case, Fault::Drop, 0.0, 1, HANG_LIMIT),
            harness::run::<_, _, SlcanWire>(&case, Fault::Drop, 0.0, 1, HANG_LIMIT),
        ];
        for run in &over {
            assert_eq!(run.verdict, Verdict::Same, "{}", case.name);
            assert_eq!(run.ticks, case.ticks, "{}", case.name);
        }
    }
}

#[test]
fn the_warehouse_deadline_goes_in_two_frames_and_comes_back() {
    use rae_tests::warehouse::{Domain, Task, PACKING, R1, S3};
    let m: Message<Domain> = Message::Deadline {
        at: 70_000,
        task: Task::Deliver {
            r: R1,
            sh: S3,
            p: PACKING,
        },
    };
    let (a, b) = bus();
    let (mut tx, mut rx) = (CanBus::new(a, 1), CanBus::new(b, 2));
    transport::send(&mut tx, &m).unwrap();
    assert_eq!(tx.controller().tx.lock().unwrap().len(), 2);
    assert_eq!(transport::receive::<Domain, _>(&mut rx), Some(Ok(m)));
}

#[test]
fn the_fault_campaign_over_can_and_slcan_finds_no_violation_in_the_warehouse() {
    use rae_host::faults::harness::HANG_LIMIT;
    use rae_host::faults::{campaign, Cases, Fault, Plan, Wire, PROBABILITIES};
    let mut cases = Cases::new();
    for case in rae_tests::warehouse::cases() {
        cases.push(case);
    }
    let plan = Plan {
        rows: Plan::rows(&[Wire::Can, Wire::Slcan], &Fault::ALL, &PROBABILITIES),
        runs: 2 * cases.len() as u32,
        seed: 20,
        budget: HANG_LIMIT,
        threads: 2,
    };
    let tallies = campaign(&cases, &plan);
    for (row, t) in plan.rows.iter().zip(&tallies) {
        let line = rae_host::faults::campaign::line(row, t);
        println!("{line}");
        assert_eq!(t.runs, plan.runs);
        assert_eq!(
            (
                t.hangs,
                t.silent_wrong,
                t.lost,
                t.doubled,
                t.panics,
                t.forged
            ),
            (0, 0, 0, 0, 0, 0),
            "{line}"
        );
    }
}
