//! The authenticated wire (feature `secoc`): forged, replayed and foreign frames are dropped and
//! the engine acts as if they were never sent; whole runs over authenticated serial, CAN and
//! SLCAN match the in-process run; CAN takes configured nodes only; a domain that declares its
//! external tasks refuses the others from the wire.

use domains::fetch::sim::SCENARIOS;
use domains::fetch::{Command, Domain as Fetch, Fact, Task, C1, C2, LOC1, LOC3, R1};
use embedded_can::{Frame, StandardId};
use rae_core::wire::auth::{Authenticated, Freshness, Key, SPLIT, TRAILER};
use rae_core::wire::can::{identifier, split, CanBus, CanFrame};
use rae_core::wire::frame::{self, Accumulator, Feed};
use rae_core::wire::link::Link;
use rae_core::wire::serial::Serial;
use rae_core::wire::session;
use rae_core::wire::slcan::Slcan;
use rae_core::wire::transport;
use rae_core::wire::{Control, Dropped, Header, Message, Peer, Transport};
use rae_core::{CommandId, Domain, Input, Outcome, Platform, Reason, Status};
use rae_host::remote::{remote_and_local, StdIo};
use rae_tests::bus;
use rae_tests::Pipe;
use std::collections::VecDeque;
use std::os::unix::net::UnixStream;
use std::sync::Arc;

// Every message, its session header included, fits one CAN frame (kind and 8 bytes), so a split
// message's second half is the message unchanged.
const _: () = assert!(
    Message::<Fetch>::MAX_SIZE <= 9,
    "a message longer than a CAN frame"
);

const KEY: Key = *b"rae test key 128";
const WRONG: Key = *b"not the real key";
/// The engine's id and the platform's, in the MAC.
const ENGINE: u8 = 0;
const PLATFORM: u8 = 1;

type Secure = Authenticated<Serial<Pipe>>;
type SecureLink = Link<Fetch, Secure>;
type PlainLink = Link<Fetch, Serial<Pipe>>;

/// The platform's end: it signs what it sends with `key`.
fn platform(key: Key) -> Secure {
    Authenticated::new(
        Serial::new(Pipe::default()),
        key,
        PLATFORM,
        ENGINE,
        Freshness::default(),
    )
}

/// The serial bytes `end` sends for `m`, a sequenced one with `header`.
fn signed_with(end: &mut Secure, header: Header, m: &Message<Fetch>) -> Vec<u8> {
    transport::send_with(end, header, m).unwrap();
    std::mem::take(&mut end.inner().io().tx)
}

/// The serial bytes `end` sends for `m` (a sequenced one with a zero header).
fn signed(end: &mut Secure, m: &Message<Fetch>) -> Vec<u8> {
    signed_with(end, Header::default(), m)
}

/// The serial bytes of `m` with `header` and no trailer, as a peer without authentication
/// sends it.
fn bare_with(header: Header, m: &Message<Fetch>) -> Vec<u8> {
    let (mut raw, mut out) = ([0u8; 64], [0u8; 64]);
    let len = m.encode_with(header, &mut raw).unwrap();
    // Bound to the session's key, as a forger who saw both hellos computes it.
    let key = if m.is_session() {
        session::key(ENGINE_SESSION, PLATFORM_SESSION)
    } else {
        0
    };
    let n = frame::encode_bound(&raw[..len], key, &mut out).unwrap();
    out[..n].to_vec()
}

/// [`bare_with`], the frame bound to no key: as it reaches an authenticated end, whose frames
/// the MAC binds, not the frame check.
fn unkeyed_with(header: Header, m: &Message<Fetch>) -> Vec<u8> {
    let (mut raw, mut out) = ([0u8; 64], [0u8; 64]);
    let len = m.encode_with(header, &mut raw).unwrap();
    let n = frame::encode(&raw[..len], &mut out).unwrap();
    out[..n].to_vec()
}

/// The serial bytes of `m` with no trailer (a sequenced one with a zero header).
fn bare(m: &Message<Fetch>) -> Vec<u8> {
    bare_with(Header::default(), m)
}

/// The engine link's session number (a new link's) and the platform's.
const ENGINE_SESSION: u16 = 1;
const PLATFORM_SESSION: u16 = 2;

/// The platform's hello to an engine whose session it knows.
fn hello() -> Message<Fetch> {
    Message::Hello {
        hash: <Fetch as Domain>::HASH,
        session: PLATFORM_SESSION,
        peer: ENGINE_SESSION,
    }
}

/// A hello for another domain's hash, as an attacker sends it to cut the real peer off.
fn foreign_hello() -> Message<Fetch> {
    Message::Hello {
        hash: 0xdead_beef,
        session: PLATFORM_SESSION,
        peer: ENGINE_SESSION,
    }
}

/// The header the link takes next: its session's tag and the sequence number it expects, as
/// a forger who watched the line computes it.
fn expected<T: Transport>(link: &Link<Fetch, T>) -> Header {
    Header {
        tag: link.session().tag(),
        seq: link.session().next_rx(),
    }
}

/// An engine's authenticated link that took the real platform's hello, and that platform.
fn secure_pair() -> (SecureLink, Secure) {
    let mut peer = platform(KEY);
    let mut link: SecureLink = Link::new(Authenticated::new(
        Serial::new(Pipe::default()),
        KEY,
        ENGINE,
        PLATFORM,
        Freshness::default(),
    ));
    let bytes = signed(&mut peer, &hello());
    link.transport().inner().io().rx.extend(bytes);
    assert_eq!(link.poll(), None);
    assert_eq!(link.peer(), Peer::Accepted);
    link.transport().inner().io().tx.clear();
    // The session's messages are MACed over its key, as the platform's link binds them.
    peer.bind(session::key(ENGINE_SESSION, PLATFORM_SESSION));
    (link, peer)
}

fn plain_link() -> PlainLink {
    let mut link: PlainLink = Link::new(Serial::new(Pipe::default()));
    link.transport().io().rx.extend(bare(&hello()));
    assert_eq!(link.poll(), None);
    assert_eq!(link.peer(), Peer::Accepted);
    link.transport().io().tx.clear();
    link
}

/// A forgery: what it attempts, the message, and the input it would give the engine.
type Forgery = (&'static str, Message<Fetch>, Option<Input<Fetch>>);

/// The messages an attacker would forge.
fn forgeries() -> Vec<Forgery> {
    let task = Task::Fetch { r: R1, c: C2 };
    let fact = Fact::Pos { c: C2, value: LOC3 };
    let failed = Status::Failed(Reason::Platform(1));
    vec![
        (
            "inject a task",
            Message::Task(task),
            Some(Input::Task(task)),
        ),
        ("set a fact", Message::Fact(fact), Some(Input::Fact(fact))),
        (
            "forge done",
            Message::Status {
                id: CommandId(0),
                status: Status::Done,
            },
            Some(Input::Status(CommandId(0), Status::Done)),
        ),
        (
            "forge failed",
            Message::Status {
                id: CommandId(0),
                status: failed,
            },
            Some(Input::Status(CommandId(0), failed)),
        ),
        (
            "cancel a task",
            Message::Control {
                control: Control::Cancel,
                task,
            },
            Some(Input::Cancel(task)),
        ),
    ]
}

#[test]
fn without_the_mac_a_forged_frame_drives_the_engine() {
    // The control: what the attacker achieves on a plain link, so the tests below can fail.
    for (what, m, input) in forgeries() {
        // With the session's header, as a forger who watched the line writes it.
        let mut link = plain_link();
        let header = expected(&link);
        link.transport().io().rx.extend(bare_with(header, &m));
        assert_eq!(link.poll(), input, "{what}");
    }
    // A hello of another domain no longer cuts the real peer off, MAC or not.
    let mut link = plain_link();
    link.transport().io().rx.extend(bare(&foreign_hello()));
    assert_eq!(link.poll(), None);
    assert_eq!(link.peer(), Peer::Accepted, "the real peer stays");
    assert!(link
        .trigger(CommandId(0), &Command::Perceive { l: LOC1 })
        .is_ok());
}

#[test]
fn with_the_mac_a_forged_frame_is_dropped_and_counted() {
    for (what, m, input) in forgeries() {
        let (mut link, mut peer) = secure_pair();
        // Signed with another key, and bare as an unauthenticated peer sends it, both with the
        // session's right header.
        let header = expected(&link);
        let mut attacker = platform(WRONG);
        let forged = signed_with(&mut attacker, header, &m);
        link.transport().inner().io().rx.extend(forged);
        link.transport()
            .inner()
            .io()
            .rx
            .extend(unkeyed_with(header, &m));
        assert_eq!(link.poll(), None, "{what}");
        assert_eq!(link.transport().counters().forged, 2, "{what}");
        assert_eq!(link.counters().corrupt, 2, "{what}");
        // The run is unchanged: the session still expects the same number, and the real
        // peer's message with it is taken.
        assert_eq!(expected(&link), header, "{what}");
        let real = signed_with(&mut peer, header, &m);
        link.transport().inner().io().rx.extend(real);
        assert_eq!(link.poll(), input, "{what}");
    }
}

#[test]
fn a_forged_hello_for_another_hash_does_not_cut_off_the_real_peer() {
    let (mut link, mut peer) = secure_pair();
    let mut attacker = platform(WRONG);
    let forged = signed(&mut attacker, &foreign_hello());
    link.transport().inner().io().rx.extend(forged);
    assert_eq!(link.poll(), None);
    assert_eq!(link.peer(), Peer::Accepted);
    // The real peer still drives the engine.
    link.trigger(CommandId(0), &Command::Perceive { l: LOC1 })
        .unwrap();
    let done = signed_with(
        &mut peer,
        expected(&link),
        &Message::Status {
            id: CommandId(0),
            status: Status::Done,
        },
    );
    link.transport().inner().io().rx.extend(done);
    assert_eq!(link.poll(), Some(Input::Status(CommandId(0), Status::Done)));
}

/// The outcomes a link sends in its next tick.
fn outcomes_sent(bytes: &[u8]) -> usize {
    let mut acc: Accumulator<64> = Accumulator::new();
    let mut n = 0;
    for &b in bytes {
        if let Feed::Frame(p) = acc.feed(b) {
            // The message is the payload without its trailer.
            let m = Message::<Fetch>::decode(&p[..p.len() - TRAILER]).unwrap();
            n += matches!(m, Message::Outcome { .. }) as usize;
        }
    }
    n
}

#[test]
fn a_forged_ack_does_not_stop_the_outcome_being_repeated() {
    let task = Task::Fetch { r: R1, c: C2 };
    // The cumulative acknowledgement of the outcome (the link's first sequenced message), in
    // the session's tag: what the real platform sends, and what a forger who watched the line
    // computes.
    // Without the MAC, the forged ack stops the repeats: the outcome is lost if its first copy
    // was.
    let mut plain = plain_link();
    plain.report(&task, Outcome::Accomplished);
    let ack = Message::<Fetch>::Ack {
        tag: plain.session().tag(),
        next: plain.session().next_tx(),
    };
    plain.transport().io().rx.extend(bare(&ack));
    assert_eq!(plain.poll(), None);
    plain.transport().io().tx.clear();
    plain.tick();
    let mut acc: Accumulator<64> = Accumulator::new();
    let repeats = plain
        .transport()
        .io()
        .tx
        .iter()
        .filter(
            |b| matches!(acc.feed(**b), Feed::Frame(p) if p[0] == rae_core::wire::kind::OUTCOME),
        )
        .count();
    assert_eq!(repeats, 0);

    let (mut link, mut peer) = secure_pair();
    link.report(&task, Outcome::Accomplished);
    assert_eq!(
        link.session().tag(),
        session::tag(ENGINE_SESSION, PLATFORM_SESSION)
    );
    assert_eq!(
        Message::Ack {
            tag: link.session().tag(),
            next: link.session().next_tx(),
        },
        ack,
        "the same sessions on both links"
    );
    let mut attacker = platform(WRONG);
    let forged = signed(&mut attacker, &ack);
    link.transport().inner().io().rx.extend(forged);
    assert_eq!(link.poll(), None);
    link.transport().inner().io().tx.clear();
    link.tick();
    assert_eq!(outcomes_sent(&link.transport().inner().io().tx), 1);
    // The real ack stops them.
    let real = signed(&mut peer, &ack);
    link.transport().inner().io().rx.extend(real);
    assert_eq!(link.poll(), None);
    link.transport().inner().io().tx.clear();
    link.tick();
    assert_eq!(outcomes_sent(&link.transport().inner().io().tx), 0);
}

#[test]
fn a_replayed_frame_is_dropped() {
    let (mut link, mut peer) = secure_pair();
    let fact = Fact::View {
        l: LOC1,
        value: true,
    };
    let recorded = signed_with(&mut peer, expected(&link), &Message::Fact(fact));
    link.transport().inner().io().rx.extend(recorded.clone());
    assert_eq!(link.poll(), Some(Input::Fact(fact)));
    link.transport().inner().io().rx.extend(recorded.clone());
    assert_eq!(link.poll(), None, "played again");
    assert_eq!(link.transport().counters().replayed, 1);
    // Dropped by the MAC's freshness, before the session sees it as a repeat.
    assert_eq!(link.counters().repeats, 0);
    // On a plain link the same frame played again is now dropped by the session alone, as a
    // repeat of a number already taken (before sessions, it was taken again): the MAC is what
    // keeps a replay from being given a fresh header, as the next check shows.
    let mut plain = plain_link();
    let frame = bare_with(expected(&plain), &Message::Fact(fact));
    plain.transport().io().rx.extend(frame.clone());
    assert_eq!(plain.poll(), Some(Input::Fact(fact)));
    plain.transport().io().rx.extend(frame);
    assert_eq!(plain.poll(), None);
    assert_eq!(plain.counters().repeats, 1);
    // An older frame than the last taken is a replay too, though its header is the one the
    // session expects next.
    let header = expected(&link);
    let older = signed_with(
        &mut peer,
        header,
        &Message::Task(Task::Fetch { r: R1, c: C1 }),
    );
    let newer = signed_with(&mut peer, header, &Message::Fact(fact));
    link.transport().inner().io().rx.extend(newer);
    link.transport().inner().io().rx.extend(older);
    assert_eq!(link.poll(), Some(Input::Fact(fact)));
    assert_eq!(link.poll(), None);
    assert_eq!(link.transport().counters().replayed, 2);
    assert_eq!(link.transport().counters().forged, 0);
}

#[test]
fn a_frame_reflected_to_its_sender_is_dropped() {
    // The engine's own signed frame, sent back to it: bound to the engine as its sender.
    let (mut link, _) = secure_pair();
    link.trigger(CommandId(0), &Command::Perceive { l: LOC1 })
        .unwrap();
    let own = std::mem::take(&mut link.transport().inner().io().tx);
    link.transport().inner().io().rx.extend(own);
    assert_eq!(link.poll(), None);
    assert_eq!(link.transport().counters().forged, 1);
}

#[test]
fn freshness_resumes_where_the_board_kept_it() {
    // A platform that restarted with its counters kept (and stepped on) is taken at once.
    let (mut link, peer) = secure_pair();
    let kept = peer.freshness();
    let mut restarted = Authenticated::new(
        Serial::new(Pipe::default()),
        KEY,
        PLATFORM,
        ENGINE,
        Freshness {
            sent: kept.sent + 4096,
            ..kept
        },
    );
    // It restarts with a new session number: its hello opens the new session, and its first
    // sequenced message is number 0 of it.
    let fact = Fact::Pos { c: C1, value: LOC1 };
    let again = |session| Message::Hello {
        hash: <Fetch as Domain>::HASH,
        session,
        peer: ENGINE_SESSION,
    };
    let first = Header {
        tag: session::tag(ENGINE_SESSION, PLATFORM_SESSION + 1),
        seq: 0,
    };
    let mut bytes = signed(&mut restarted, &again(PLATFORM_SESSION + 1));
    restarted.bind(session::key(ENGINE_SESSION, PLATFORM_SESSION + 1));
    bytes.extend(signed_with(&mut restarted, first, &Message::Fact(fact)));
    link.transport().inner().io().rx.extend(bytes);
    assert_eq!(link.poll(), Some(Input::Fact(fact)));
    assert_eq!(link.counters().restarts, 1);
    assert_eq!(expected(&link), Header { seq: 1, ..first });
    // One that lost them starts again at zero: its frames are replays until it passes the
    // values taken, never misread; not even its hello for a new session is taken.
    let mut forgetful = platform(KEY);
    let mut bytes = signed(&mut forgetful, &again(PLATFORM_SESSION + 2));
    forgetful.bind(session::key(ENGINE_SESSION, PLATFORM_SESSION + 2));
    let header = Header {
        tag: session::tag(ENGINE_SESSION, PLATFORM_SESSION + 2),
        seq: 0,
    };
    bytes.extend(signed_with(&mut forgetful, header, &Message::Fact(fact)));
    let forged = link.transport().counters().forged;
    link.transport().inner().io().rx.extend(bytes);
    assert_eq!(link.poll(), None);
    // Its hello is a replay; its fact's MAC covers a session this end never opened.
    assert_eq!(link.transport().counters().replayed, 1);
    assert_eq!(link.transport().counters().forged, forged + 1);
    assert_eq!(
        link.counters().restarts,
        1,
        "still the restarted platform's session"
    );
    assert_eq!(expected(&link), Header { seq: 1, ..first });
}

#[test]
fn can_takes_frames_from_configured_nodes_only() {
    let (a, b) = bus();
    let inject = Arc::clone(&a.tx);
    let mut rx = CanBus::new(b, 2).only_from(&[1]);
    let fact = Message::<Fetch>::Fact(Fact::Pos { c: C2, value: LOC3 });
    let mut raw = [0u8; 16];
    let n = fact.encode(&mut raw).unwrap();
    for node in [3, 1, 127] {
        let id = identifier(raw[0], node).unwrap();
        inject
            .lock()
            .unwrap()
            .push_back(CanFrame::new(id, &raw[1..n]).unwrap());
    }
    assert_eq!(
        transport::receive::<Fetch, _>(&mut rx),
        Some(Err(Dropped::Unknown))
    );
    assert_eq!(transport::receive::<Fetch, _>(&mut rx), Some(Ok(fact)));
    assert_eq!(
        transport::receive::<Fetch, _>(&mut rx),
        Some(Err(Dropped::Unknown))
    );
    assert_eq!(transport::receive::<Fetch, _>(&mut rx), None);
    assert_eq!(rx.strangers(), 2);
    // Without the list every node is taken, as before.
    let (a, b) = bus();
    let mut open = CanBus::new(b, 2);
    let id = StandardId::new(((raw[0] as u16) << 7) | 3).unwrap();
    a.tx.lock()
        .unwrap()
        .push_back(CanFrame::new(id, &raw[1..n]).unwrap());
    assert!(matches!(
        transport::receive::<Fetch, _>(&mut open),
        Some(Ok(_))
    ));
}

/// A transport that carries messages of at most 9 bytes (a kind and one classic CAN frame's
/// data) over the loopback bus: CAN without its segments, where a message with its trailer is
/// split.
struct OneFrame(CanBus<rae_tests::Loopback>);

impl Transport for OneFrame {
    const MAX_MESSAGE: usize = 9;
    fn send(&mut self, message: &[u8]) -> Result<(), rae_core::ErrorKind> {
        self.0.send(message)
    }
    fn receive(&mut self) -> Option<Result<&[u8], Dropped>> {
        self.0.receive()
    }
}

impl OneFrame {
    fn controller(&mut self) -> &mut rae_tests::Loopback {
        self.0.controller()
    }
}

#[test]
fn on_can_a_message_with_its_trailer_goes_as_segments_and_a_lost_one_is_dropped() {
    let (a, b) = bus();
    let mut tx = Authenticated::new(CanBus::new(a, 1), KEY, 1, 2, Freshness::default());
    let mut rx = Authenticated::new(CanBus::new(b, 2), KEY, 2, 1, Freshness::default());
    let long = Message::<Fetch>::Trigger {
        id: CommandId(300),
        command: Command::Take {
            r: R1,
            o: C2,
            l: LOC3,
        },
    };
    transport::send(&mut tx, &long).unwrap();
    let frames: Vec<CanFrame> = tx
        .inner()
        .controller()
        .tx
        .lock()
        .unwrap()
        .iter()
        .copied()
        .collect();
    assert_eq!(
        frames.len(),
        2,
        "one message in two segments, no split half"
    );
    assert!(frames.iter().all(|f| f.is_extended()));
    assert_eq!(
        transport::receive::<Fetch, _>(&mut rx),
        Some(Ok(long.clone()))
    );
    // A lost segment: the transport drops the message; nothing reaches the MAC's check.
    transport::send(&mut tx, &long).unwrap();
    transport::send(&mut tx, &long).unwrap();
    let queue = Arc::clone(&tx.inner().controller().tx);
    queue.lock().unwrap().pop_front();
    assert_eq!(
        transport::receive::<Fetch, _>(&mut rx),
        Some(Err(Dropped::Corrupt))
    );
    assert_eq!(transport::receive::<Fetch, _>(&mut rx), Some(Ok(long)));
    assert_eq!((rx.counters().forged, rx.counters().authentic), (0, 2));
}

#[test]
fn on_can_a_message_too_long_for_its_trailer_is_split_and_checked_whole() {
    let (a, b) = bus();
    let mut tx = Authenticated::new(OneFrame(CanBus::new(a, 1)), KEY, 1, 2, Freshness::default());
    let mut rx = Authenticated::new(
        OneFrame(CanBus::new(b, 2).only_from(&[1])),
        KEY,
        2,
        1,
        Freshness::default(),
    );
    let long = Message::<Fetch>::Trigger {
        id: CommandId(300),
        command: Command::Take {
            r: R1,
            o: C2,
            l: LOC3,
        },
    };
    // A cancel now carries the session header too (4 bytes), so it is split as well: the
    // acknowledgement (3 bytes) is the message that still fits whole with its trailer.
    let short = Message::<Fetch>::Ack { tag: 3, next: 7 };
    let cancel = Message::<Fetch>::Cancel { id: CommandId(2) };
    assert_eq!(cancel.encode(&mut [0u8; 16]).unwrap() + TRAILER, 10);
    transport::send(&mut tx, &long).unwrap();
    assert_eq!(tx.inner().controller().tx.lock().unwrap().len(), 2, "split");
    transport::send(&mut tx, &short).unwrap();
    assert_eq!(tx.inner().controller().tx.lock().unwrap().len(), 3, "whole");
    assert_eq!(
        transport::receive::<Fetch, _>(&mut rx),
        Some(Ok(long.clone()))
    );
    assert_eq!(transport::receive::<Fetch, _>(&mut rx), Some(Ok(short)));
    // A lost first half leaves the message unverifiable: dropped, and the next one taken.
    transport::send(&mut tx, &long).unwrap();
    transport::send(&mut tx, &long).unwrap();
    let queue = Arc::clone(&tx.inner().controller().tx);
    queue.lock().unwrap().pop_front();
    assert_eq!(
        transport::receive::<Fetch, _>(&mut rx),
        Some(Err(Dropped::Corrupt))
    );
    assert_eq!(
        transport::receive::<Fetch, _>(&mut rx),
        Some(Ok(long.clone()))
    );
    assert_eq!(rx.counters().forged, 1);
    // A forged half between a real half and its message: the message is dropped, not misread.
    transport::send(&mut tx, &long).unwrap();
    let mut forger = Authenticated::new(
        OneFrame(CanBus::new(bus().0, 1)),
        WRONG,
        1,
        2,
        Freshness::default(),
    );
    transport::send(&mut forger, &long).unwrap();
    let fake = forger
        .inner()
        .controller()
        .tx
        .lock()
        .unwrap()
        .pop_front()
        .unwrap();
    assert_eq!(
        split(fake.id()),
        Some((SPLIT, 1)),
        "the forger's first half"
    );
    queue.lock().unwrap().insert(1, fake);
    // The forged half displaces the real one, and the message is then unverifiable.
    for _ in 0..2 {
        assert_eq!(
            transport::receive::<Fetch, _>(&mut rx),
            Some(Err(Dropped::Corrupt))
        );
    }
    assert_eq!(transport::receive::<Fetch, _>(&mut rx), None);
    assert_eq!(rx.counters().authentic, 3);
}

#[test]
fn bytes_per_message_with_and_without_the_mac() {
    let messages = [
        ("hello", hello()),
        (
            "trigger",
            Message::Trigger {
                id: CommandId(7),
                command: Command::Take {
                    r: R1,
                    o: C2,
                    l: LOC3,
                },
            },
        ),
        (
            "status",
            Message::Status {
                id: CommandId(7),
                status: Status::Done,
            },
        ),
        (
            "outcome",
            Message::Outcome {
                task: Task::Fetch { r: R1, c: C2 },
                outcome: Outcome::Accomplished,
                why: None,
            },
        ),
        ("heartbeat", Message::Heartbeat { seq: 5 }),
        ("ack", Message::Ack { tag: 3, next: 7 }),
        (
            "deadline",
            Message::Deadline {
                at: 1000,
                task: Task::Fetch { r: R1, c: C2 },
            },
        ),
    ];
    println!("message      serial  serial+MAC  CAN frames  CAN+MAC frames");
    for (name, m) in messages {
        let plain = bare(&m).len();
        let mut end = platform(KEY);
        let secured = signed(&mut end, &m).len();
        assert!(secured > plain && secured <= plain + TRAILER + 1, "{name}");
        let (a, _b) = bus();
        let mut can = Authenticated::new(CanBus::new(a, 1), KEY, 1, 2, Freshness::default());
        transport::send(&mut can, &m).unwrap();
        let frames = can.inner().controller().tx.lock().unwrap().len();
        println!(
            "{name:<12} {plain:>6}  {secured:>10}  {:>10}  {frames:>14}",
            1
        );
        let raw = m.encode(&mut [0u8; 64]).unwrap();
        assert_eq!(frames, 1 + (raw + TRAILER > 9) as usize, "{name}");
    }
}

#[test]
fn a_lockstep_run_over_authenticated_serial_under_attack_matches_the_in_process_run() {
    for scenario in SCENARIOS {
        let (engine_end, host_end) = UnixStream::pair().unwrap();
        engine_end.set_nonblocking(true).unwrap();
        host_end.set_nonblocking(true).unwrap();
        let engine: Serial<StdIo<UnixStream>> = Serial::new(StdIo::new(engine_end));
        let host: Serial<StdIo<UnixStream>> = Serial::new(StdIo::new(host_end));
        let engine = Authenticated::new(engine, KEY, ENGINE, PLATFORM, Freshness::default());
        let host = Forger::new(host, |h| attack::<28>(PLATFORM, ENGINE, h));
        let host = Authenticated::new(host, KEY, PLATFORM, ENGINE, Freshness::default());
        let (remote, local) = remote_and_local(engine, host, scenario);
        assert_eq!(remote.lines, local, "scenario {}", scenario.name);
    }
}

#[test]
fn a_lockstep_run_over_authenticated_slcan_under_attack_and_can_matches_the_in_process_run() {
    for scenario in SCENARIOS {
        let (engine_end, host_end) = UnixStream::pair().unwrap();
        engine_end.set_nonblocking(true).unwrap();
        host_end.set_nonblocking(true).unwrap();
        let engine = CanBus::new(Slcan::new(StdIo::new(engine_end)), 1).only_from(&[2]);
        let host = CanBus::new(Slcan::new(StdIo::new(host_end)), 2).only_from(&[1]);
        let engine = Authenticated::new(engine, KEY, 1, 2, Freshness::default());
        // A half of the attacker's own slipped between a real half and its message makes the
        // message be dropped (jamming, which a run without retransmission does not survive):
        // the attacker here sends only whole frames.
        let host = Forger::new(host, |h| {
            let mut forged = attack::<9>(2, 1, h);
            forged.retain(|f| f[0] != SPLIT);
            forged
        });
        let host = Authenticated::new(host, KEY, 2, 1, Freshness::default());
        let (remote, local) = remote_and_local(engine, host, scenario);
        assert_eq!(remote.lines, local, "SLCAN, scenario {}", scenario.name);

        let (a, b) = bus();
        let engine = Authenticated::new(CanBus::new(a, 1), KEY, 1, 2, Freshness::default());
        let host = Authenticated::new(CanBus::new(b, 2), KEY, 2, 1, Freshness::default());
        let (remote, local) = remote_and_local(engine, host, scenario);
        assert_eq!(remote.lines, local, "CAN, scenario {}", scenario.name);
    }
}

/// A transport that keeps what it is given, as an attacker's signer writes it.
#[derive(Default)]
struct Capture<const N: usize>(Vec<Vec<u8>>);

impl<const N: usize> Transport for Capture<N> {
    const MAX_MESSAGE: usize = N;
    fn send(&mut self, message: &[u8]) -> Result<(), rae_core::ErrorKind> {
        self.0.push(message.to_vec());
        Ok(())
    }
    fn receive(&mut self) -> Option<Result<&[u8], Dropped>> {
        None
    }
}

/// What an attacker without the key puts on the line, as frames for a transport of `N` bytes:
/// every forgery and a `Hello` for another hash, an ack and the end of the run, each signed
/// with the wrong key, with a made-up trailer, and bare; the sequenced ones with `header`,
/// the one the engine expects next as far as the attacker can tell from the line.
fn attack<const N: usize>(sender: u8, receiver: u8, header: Header) -> Vec<Vec<u8>> {
    let mut messages: Vec<Message<Fetch>> = forgeries().into_iter().map(|f| f.1).collect();
    messages.push(Message::Ack {
        tag: header.tag,
        next: 0,
    });
    messages.push(foreign_hello());
    messages.push(Message::End { key: 0x1234 });
    let mut signer = Authenticated::new(
        Capture::<N>::default(),
        WRONG,
        sender,
        receiver,
        Freshness::default(),
    );
    let mut out = Vec::new();
    for m in messages {
        transport::send_with(&mut signer, header, &m).unwrap();
        let mut raw = [0u8; 64];
        let n = m.encode_with(header, &mut raw).unwrap();
        out.push(raw[..n].to_vec());
        let mut made_up = raw[..n].to_vec();
        made_up.extend([0x5a; TRAILER]);
        out.push(made_up);
    }
    out.append(&mut signer.inner().0);
    out
}

/// The host's line with an attacker on it: after each frame the host sends, the attacker plays
/// the host's previous frame again (a replay) and sends its forgeries, their header the one
/// the engine expects after the host's latest sequenced frame (its header is in the clear).
struct Forger<T, F> {
    line: T,
    forge: F,
    header: Header,
    last: Option<Vec<u8>>,
}

impl<T: Transport, F: Fn(Header) -> Vec<Vec<u8>>> Forger<T, F> {
    fn new(line: T, forge: F) -> Self {
        Forger {
            line,
            forge,
            header: Header::default(),
            last: None,
        }
    }
}

/// Whether frames of `kind` carry a session header.
fn sequenced(kind: u8) -> bool {
    use rae_core::wire::kind::*;
    [
        TRIGGER, STATUS, FACT, TASK, OUTCOME, CANCEL, CONTROL, DEADLINE,
    ]
    .contains(&kind)
}

impl<T: Transport, F: Fn(Header) -> Vec<Vec<u8>>> Transport for Forger<T, F> {
    const MAX_MESSAGE: usize = T::MAX_MESSAGE;

    fn send(&mut self, message: &[u8]) -> Result<(), rae_core::ErrorKind> {
        self.line.send(message)?;
        if let [kind, byte, ..] = *message {
            if sequenced(kind) {
                let h = Header::from_byte(byte);
                self.header = Header {
                    tag: h.tag,
                    seq: (h.seq + 1) & rae_core::wire::message::SEQ_MASK,
                };
            }
        }
        if let Some(last) = self.last.replace(message.to_vec()) {
            self.line.send(&last)?;
        }
        for f in (self.forge)(self.header) {
            // A forgery too long for one frame of this line is not sent.
            let _ = self.line.send(&f);
        }
        Ok(())
    }

    fn receive(&mut self) -> Option<Result<&[u8], Dropped>> {
        self.line.receive()
    }
}

/// A platform that records the commands it is given.
#[derive(Default)]
struct Recorder(Vec<CommandId>);

impl Platform<Fetch> for Recorder {
    type Error = core::convert::Infallible;
    fn trigger(&mut self, id: CommandId, _: &Command) -> Result<(), Self::Error> {
        self.0.push(id);
        Ok(())
    }
    fn poll(&mut self) -> Option<Input<Fetch>> {
        None
    }
}

#[test]
fn the_platform_takes_no_forged_trigger_either() {
    use rae_core::wire::endpoint::{Endpoint, Event};
    let engine = |key| {
        Authenticated::new(
            Serial::new(Pipe::default()),
            key,
            ENGINE,
            PLATFORM,
            Freshness::default(),
        )
    };
    let trigger = Message::Trigger {
        id: CommandId(5),
        command: Command::Perceive { l: LOC1 },
    };
    // On the platform's line: the engine's hello, then a trigger signed with the wrong key, one
    // bare, then the real one, all three with the header the platform's session expects first.
    let engine_hello = Message::Hello {
        hash: <Fetch as Domain>::HASH,
        session: ENGINE_SESSION,
        peer: PLATFORM_SESSION,
    };
    let first = Header {
        tag: session::tag(PLATFORM_SESSION, ENGINE_SESSION),
        seq: 0,
    };
    let mut real = engine(KEY);
    let mut line = Pipe::default();
    line.rx.extend(signed(&mut real, &engine_hello));
    real.bind(session::key(ENGINE_SESSION, PLATFORM_SESSION));
    line.rx
        .extend(signed_with(&mut engine(WRONG), first, &trigger));
    line.rx.extend(unkeyed_with(first, &trigger));
    line.rx.extend(signed_with(&mut real, first, &trigger));
    let secure = Authenticated::new(
        Serial::new(line),
        KEY,
        PLATFORM,
        ENGINE,
        Freshness::default(),
    );
    let mut end: Endpoint<Fetch, Secure, Recorder> =
        Endpoint::new(secure, Recorder::default()).with_session(PLATFORM_SESSION);
    assert_eq!(end.receive(), Some(Event::Hello(<Fetch as Domain>::HASH)));
    assert_eq!(end.peer(), Peer::Accepted);
    assert!(matches!(
        end.receive(),
        Some(Event::Trigger {
            id: CommandId(5),
            ..
        })
    ));
    assert_eq!(end.dropped(), 2, "the forged and the bare one");
    assert_eq!(
        end.platform().0,
        [CommandId(5)],
        "the platform was given one"
    );
    assert_eq!(end.receive(), None);
}

/// Whole frames handed over as they are, for feeding made-up bytes under the authentication.
#[derive(Default)]
struct Frames {
    rx: VecDeque<Vec<u8>>,
    last: Vec<u8>,
}

impl Transport for Frames {
    const MAX_MESSAGE: usize = 28;
    fn send(&mut self, _: &[u8]) -> Result<(), rae_core::ErrorKind> {
        Ok(())
    }
    fn receive(&mut self) -> Option<Result<&[u8], Dropped>> {
        self.last = self.rx.pop_front()?;
        Some(Ok(&self.last))
    }
}

#[test]
fn no_random_frame_passes_the_mac() {
    // A seeded xorshift: the same 200,000 frames on every run, some of them split halves.
    let mut seed = 0x9e37_79b9_7f4a_7c15u64;
    let mut next = move || {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        seed
    };
    let mut end = Authenticated::new(
        Frames::default(),
        KEY,
        ENGINE,
        PLATFORM,
        Freshness::default(),
    );
    let trials = 200_000;
    for _ in 0..trials {
        let len = (next() % 36) as usize;
        let mut frame: Vec<u8> = (0..len).map(|_| next() as u8).collect();
        if len == 1 + TRAILER && next() % 2 == 0 {
            frame[0] = SPLIT;
        }
        end.inner().rx.push_back(frame);
        while let Some(got) = end.receive() {
            assert!(got.is_err(), "a made-up frame was taken: {got:?}");
        }
    }
    assert_eq!(end.counters().authentic, 0);
    assert!(end.counters().forged > trials / 2);
    // The real peer is still heard after all of them.
    let mut peer = Authenticated::new(
        Capture::<28>::default(),
        KEY,
        PLATFORM,
        ENGINE,
        Freshness::default(),
    );
    transport::send(&mut peer, &hello()).unwrap();
    let real = peer.inner().0.pop().unwrap();
    end.inner().rx.push_back(real);
    assert_eq!(transport::receive::<Fetch, _>(&mut end), Some(Ok(hello())));
}

/// Issue 19's item 5: a board that resets loses its freshness counters (it has no flash to keep
/// them in), so frames recorded before its reset are fresh to it again. The MAC of a session's
/// messages covers the session's key, so those of the earlier session fail it. The worst case:
/// the rebooted engine's new number gives the same session tag as the old one, and each frame
/// carries the number the new session expects.
#[test]
fn a_rebooted_end_takes_no_frame_recorded_before_its_reset() {
    let (_old, mut platform) = secure_pair();
    let reborn = (ENGINE_SESSION + 1..)
        .find(|n| {
            session::tag(*n, PLATFORM_SESSION) == session::tag(ENGINE_SESSION, PLATFORM_SESSION)
        })
        .unwrap();
    let fact = Fact::Pos { c: C1, value: LOC1 };
    let task = Task::Fetch { r: R1, c: C2 };
    let first = Header {
        tag: session::tag(reborn, PLATFORM_SESSION),
        seq: 0,
    };
    // Recorded off the wire in the old session.
    let recorded = [
        signed_with(&mut platform, first, &Message::Fact(fact)),
        signed_with(&mut platform, first, &Message::Task(task)),
    ];
    // The engine boots again, counters from zero, under its next number; the platform, which
    // did not restart, answers its hello.
    let mut link: SecureLink = Link::new(Authenticated::new(
        Serial::new(Pipe::default()),
        KEY,
        ENGINE,
        PLATFORM,
        Freshness::default(),
    ))
    .with_session(reborn);
    let hello = Message::Hello {
        hash: <Fetch as Domain>::HASH,
        session: PLATFORM_SESSION,
        peer: reborn,
    };
    platform.bind(0);
    let bytes = signed(&mut platform, &hello);
    link.transport().inner().io().rx.extend(bytes);
    assert_eq!(link.poll(), None);
    assert!(link.session().is_open());
    for frame in &recorded {
        link.transport().inner().io().rx.extend(frame);
        assert_eq!(
            link.poll(),
            None,
            "a frame of the earlier session is not taken"
        );
    }
    assert_eq!(link.transport().counters().forged, 2);
    assert_eq!(
        expected(&link),
        first,
        "the session still expects its first"
    );
    // The control: the same message MACed in the new session is taken.
    platform.bind(session::key(reborn, PLATFORM_SESSION));
    let now = signed_with(&mut platform, first, &Message::Fact(fact));
    link.transport().inner().io().rx.extend(now);
    assert_eq!(link.poll(), Some(Input::Fact(fact)));
}
