//! The wire: message encoding, serial framing, the engine's `Link`, and a whole lockstep run
//! over a socket that must match the in-process run.

use domains::fetch::sim::SCENARIOS;
use domains::fetch::{Command, Domain as Fetch, Fact, Task, C2, LOC1, LOC3, R1};
use rae_core::wire::frame::{self, Accumulator, Feed, FrameError};
use rae_core::wire::link::Link;
use rae_core::wire::serial::Serial;
use rae_core::wire::session;
use rae_core::wire::{DecodeError, Header, Message, Peer};
use rae_core::{CommandId, Domain, Input, Outcome, Platform, Status};
use rae_host::remote::{remote_and_local, StdIo};
use rae_tests::Pipe;
use std::os::unix::net::UnixStream;

fn all_messages() -> Vec<Message<Fetch>> {
    vec![
        Message::Hello {
            hash: <Fetch as Domain>::HASH,
            session: 9,
            peer: 4,
        },
        Message::Trigger {
            id: CommandId(7),
            command: Command::Take {
                r: R1,
                o: C2,
                l: LOC3,
            },
        },
        Message::Trigger {
            id: CommandId(8),
            command: Command::AddressEmergency { l: LOC1, i: 200 },
        },
        Message::Status {
            id: CommandId(7),
            status: Status::Running,
        },
        Message::Status {
            id: CommandId(7),
            status: Status::Done,
        },
        Message::Status {
            id: CommandId(7),
            status: Status::Failed(rae_core::Reason::Platform(3)),
        },
        Message::Fact(Fact::Pos { c: C2, value: LOC3 }),
        Message::Fact(Fact::View {
            l: LOC1,
            value: true,
        }),
        Message::Task(Task::Fetch { r: R1, c: C2 }),
        Message::Task(Task::Emergency { l: LOC1, i: 9 }),
        Message::Outcome {
            task: Task::Fetch { r: R1, c: C2 },
            outcome: Outcome::Accomplished,
            why: None,
        },
        Message::Outcome {
            task: Task::Fetch { r: R1, c: C2 },
            outcome: Outcome::FailedToAccomplish,
            why: Some(rae_core::Reason::LinkLost),
        },
        Message::Outcome {
            task: Task::Emergency { l: LOC1, i: 9 },
            outcome: Outcome::FailedToAccomplish,
            why: Some(rae_core::Reason::Platform(3)),
        },
        Message::Ack { tag: 3, next: 17 },
        Message::Cancel { id: CommandId(1) },
        Message::Heartbeat { seq: 5 },
        Message::Sync { step: 99, next: 4 },
        Message::End { key: 0x1234 },
        Message::Deadline {
            at: 70_000,
            task: Task::Fetch { r: R1, c: C2 },
        },
    ]
}

#[test]
fn every_message_round_trips_within_its_maximum_size() {
    for m in all_messages() {
        let mut buf = [0u8; 64];
        let n = m.encode(&mut buf).unwrap();
        assert!(n <= Message::<Fetch>::MAX_SIZE, "{m:?} took {n} bytes");
        assert_eq!(Message::<Fetch>::decode(&buf[..n]), Ok(m));
    }
}

#[test]
fn decoding_refuses_what_is_not_a_message_of_the_domain() {
    let mut buf = [0u8; 64];
    let n = Message::<Fetch>::Trigger {
        id: CommandId(1),
        command: Command::MoveTo { r: R1, l: LOC1 },
    }
    .encode(&mut buf)
    .unwrap();
    // An object of the wrong type where a robot must be.
    let mut wrong = buf;
    wrong[5] = LOC1.0;
    assert_eq!(
        Message::<Fetch>::decode(&wrong[..n]),
        Err(DecodeError::BadFields(2))
    );
    // An unknown command number.
    let mut unknown = buf;
    unknown[4] = 200;
    assert_eq!(
        Message::<Fetch>::decode(&unknown[..n]),
        Err(DecodeError::BadFields(2))
    );
    assert_eq!(
        Message::<Fetch>::decode(&buf[..n - 1]),
        Err(DecodeError::BadFields(2))
    );
    assert_eq!(
        Message::<Fetch>::decode(&[buf[..n].to_vec(), vec![0]].concat()),
        Err(DecodeError::TrailingBytes(2))
    );
    assert_eq!(
        Message::<Fetch>::decode(&[77]),
        Err(DecodeError::UnknownKind(77))
    );
    assert_eq!(
        Message::<Fetch>::decode(&[]),
        Err(DecodeError::BadFields(0))
    );
}

fn framed(m: &Message<Fetch>) -> Vec<u8> {
    let (mut raw, mut out) = ([0u8; 64], [0u8; 64]);
    let len = m.encode(&mut raw).unwrap();
    let n = frame::encode(&raw[..len], &mut out).unwrap();
    out[..n].to_vec()
}

fn feed_all<const N: usize>(
    acc: &mut Accumulator<N>,
    bytes: &[u8],
) -> Vec<Result<Vec<u8>, FrameError>> {
    let mut out = Vec::new();
    for &b in bytes {
        match acc.feed(b) {
            Feed::Consumed => {}
            Feed::Frame(p) => out.push(Ok(p.to_vec())),
            Feed::Dropped(e) => out.push(Err(e)),
        }
    }
    out
}

#[test]
fn frames_survive_noise_and_bad_frames_are_dropped() {
    let m = Message::<Fetch>::Task(Task::Fetch { r: R1, c: C2 });
    let good = framed(&m);
    assert!(good.len() <= frame::max_frame::<Fetch>());
    assert_eq!(*good.last().unwrap(), 0, "a frame ends with its delimiter");
    assert!(
        !good[..good.len() - 1].contains(&0),
        "COBS leaves no zero inside"
    );

    let mut corrupt = good.clone();
    corrupt[2] ^= 0x10;
    let mut acc: Accumulator<32> = Accumulator::new();
    let mut stream = vec![0, 0];
    stream.extend(&corrupt);
    stream.extend([5, 6, 0]); // truncated: too short for a CRC
    stream.extend(vec![9u8; 40]); // oversize
    stream.push(0);
    stream.extend(&good);
    let got = feed_all(&mut acc, &stream);
    assert_eq!(got.len(), 4, "{got:?}");
    assert!(matches!(
        got[0],
        Err(FrameError::Crc) | Err(FrameError::Cobs)
    ));
    assert!(matches!(
        got[1],
        Err(FrameError::Truncated) | Err(FrameError::Cobs)
    ));
    assert_eq!(got[2], Err(FrameError::Oversize));
    let Ok(payload) = &got[3] else {
        panic!("{got:?}")
    };
    assert_eq!(Message::<Fetch>::decode(payload), Ok(m));
}

fn sent(pipe: &mut Pipe) -> Vec<Message<Fetch>> {
    let bytes = std::mem::take(&mut pipe.tx);
    rae_tests::payloads(&bytes)
        .iter()
        .map(|p| Message::decode(p).unwrap())
        .collect()
}

type PipeLink = Link<Fetch, Serial<Pipe>>;

/// The test's end of a session with a link of session 1: its own number, and its sequenced
/// messages numbered in turn.
struct Remote {
    session: u16,
    seq: u8,
}

impl Remote {
    fn new(session: u16) -> Self {
        Remote { session, seq: 0 }
    }

    /// Its hello to a link of session 1, which it knows.
    fn hello(&self) -> Vec<u8> {
        framed(&Message::Hello {
            hash: <Fetch as Domain>::HASH,
            session: self.session,
            peer: 1,
        })
    }

    /// `m` framed, numbered if it is sequenced.
    fn framed(&mut self, m: &Message<Fetch>) -> Vec<u8> {
        let header = Header {
            tag: session::tag(1, self.session),
            seq: self.seq,
        };
        if m.is_sequenced() {
            self.seq = (self.seq + 1) % 32;
        }
        let (mut raw, mut out) = ([0u8; 64], [0u8; 64]);
        let len = m.encode_with(header, &mut raw).unwrap();
        let key = if m.is_session() {
            session::key(1, self.session)
        } else {
            0
        };
        let n = frame::encode_bound(&raw[..len], key, &mut out).unwrap();
        out[..n].to_vec()
    }
}

fn accepted_link() -> (PipeLink, Remote) {
    let mut link: PipeLink = Link::new(Serial::new(Pipe::default()));
    let remote = Remote::new(0x40);
    link.transport().io().rx.extend(remote.hello());
    assert_eq!(link.poll(), None);
    assert_eq!(link.peer(), Peer::Accepted);
    sent(link.transport().io());
    (link, remote)
}

#[test]
fn a_peer_of_another_domain_is_refused() {
    let mut link: PipeLink = Link::new(Serial::new(Pipe::default()));
    link.transport().io().rx.extend(framed(&Message::Hello {
        hash: 0xdead_beef,
        session: 7,
        peer: 0,
    }));
    link.transport()
        .io()
        .rx
        .extend(framed(&Message::Task(Task::Fetch { r: R1, c: C2 })));
    assert_eq!(link.poll(), None, "its task is not taken");
    assert_eq!(link.peer(), Peer::Foreign(0xdead_beef));
    assert_eq!(link.counters().refused, 1);
    assert!(link
        .trigger(CommandId(0), &Command::Perceive { l: LOC1 })
        .is_err());
}

/// Ticks from the trigger of the engine's first command to its cancellation by timeout, the
/// engine running over `link` (accepted by `remote`) with a default timeout of `timeout` ticks,
/// for `ticks` ticks, and a peer that acknowledges everything every tick but never finishes a
/// command. Also how many commands the link failed on its own (none, it has no timeout).
fn engine_timeout_over(mut link: PipeLink, mut remote: Remote, timeout: u32) -> (u32, u32) {
    let task = Task::Fetch { r: R1, c: C2 };
    link.transport()
        .io()
        .rx
        .extend(remote.framed(&Message::Task(task)));
    let mut rae: rae_core::Rae<Fetch, 4, 16> =
        rae_core::Rae::with_default_timeout(Default::default(), timeout);
    let (mut triggered, mut cancelled) = (None, None);
    for tick in 0..4 * timeout {
        rae.step(&mut link, &mut ());
        link.tick();
        for m in sent(link.transport().io()) {
            match m {
                Message::Trigger { id, .. } if triggered.is_none() => triggered = Some((tick, id)),
                Message::Cancel { id }
                    if cancelled.is_none() && Some(id) == triggered.map(|t| t.1) =>
                {
                    cancelled = Some(tick)
                }
                _ => {}
            }
        }
        // The peer is alive: it acknowledges all the link sent, every tick.
        let next = link.session().next_tx();
        link.transport()
            .io()
            .rx
            .extend(remote.framed(&Message::Ack {
                tag: session::tag(1, 0x40),
                next,
            }));
    }
    let (at, _) = triggered.expect("the task triggered a command");
    let end = cancelled.expect("the engine timed the command out");
    (end - at, link.counters().silences)
}

#[test]
fn a_command_without_an_answer_fails_by_the_engines_timeout_the_link_has_none() {
    let (link, remote) = accepted_link();
    assert_eq!(
        engine_timeout_over(link, remote, 5),
        (5, 0),
        "cancelled 5 ticks after its trigger, the link alive throughout"
    );
}

#[test]
fn an_outcome_is_repeated_until_acknowledged() {
    let (mut link, _) = accepted_link();
    let task = Task::Fetch { r: R1, c: C2 };
    link.report(&task, Outcome::Accomplished);
    // The link is down: the first copy is lost.
    sent(link.transport().io());
    link.tick();
    let again = sent(link.transport().io());
    assert!(
        again.contains(&Message::Outcome {
            task,
            outcome: Outcome::Accomplished,
            why: None
        }),
        "{again:?}"
    );
    link.transport()
        .io()
        .rx
        .extend(Remote::new(0x40).framed(&Message::Ack {
            tag: session::tag(1, 0x40),
            next: 1,
        }));
    assert_eq!(link.poll(), None);
    link.tick();
    assert!(!sent(link.transport().io())
        .iter()
        .any(|m| matches!(m, Message::Outcome { .. })));
}

#[test]
fn garbage_on_the_line_is_counted_and_skipped() {
    let (mut link, mut remote) = accepted_link();
    link.transport().io().rx.extend([1, 2, 3, 0, 0xff, 0xff, 0]);
    link.transport()
        .io()
        .rx
        .extend(remote.framed(&Message::Fact(Fact::View {
            l: LOC1,
            value: true,
        })));
    assert_eq!(
        link.poll(),
        Some(Input::Fact(Fact::View {
            l: LOC1,
            value: true
        }))
    );
    assert_eq!(link.counters().corrupt, 2);
}

#[test]
fn a_lockstep_run_over_a_socket_matches_the_in_process_run() {
    for scenario in SCENARIOS {
        let (engine_end, host_end) = UnixStream::pair().unwrap();
        engine_end.set_nonblocking(true).unwrap();
        host_end.set_nonblocking(true).unwrap();
        let engine: Serial<StdIo<UnixStream>> = Serial::new(StdIo::new(engine_end));
        let host: Serial<StdIo<UnixStream>> = Serial::new(StdIo::new(host_end));
        let (remote, local) = remote_and_local(engine, host, scenario);
        assert_eq!(remote.lines, local, "scenario {}", scenario.name);
    }
}

#[test]
fn control_messages_round_trip_and_become_inputs() {
    use rae_core::wire::Control;
    let task = Task::Fetch { r: R1, c: C2 };
    for control in [
        Some(Control::Cancel),
        Some(Control::Suspend),
        Some(Control::Resume),
        None,
    ] {
        // A deadline is a message of its own.
        let m = match control {
            Some(control) => Message::<Fetch>::Control { control, task },
            None => Message::Deadline { at: 70_000, task },
        };
        let mut buf = [0u8; 64];
        let n = m.encode(&mut buf).unwrap();
        assert!(n <= Message::<Fetch>::MAX_SIZE);
        assert_eq!(Message::<Fetch>::decode(&buf[..n]), Ok(m.clone()));
        let (mut link, mut remote) = accepted_link();
        link.transport().io().rx.extend(remote.framed(&m));
        let expected = match control {
            Some(Control::Cancel) => Input::Cancel(task),
            Some(Control::Suspend) => Input::Suspend(task),
            Some(Control::Resume) => Input::Resume(task),
            None => Input::Deadline(task, 70_000),
        };
        assert_eq!(link.poll(), Some(expected));
    }
}

#[test]
fn a_task_cancelled_over_the_wire_is_cancelled_on_the_engine() {
    use domains::fetch::sim::FOUND_LATER;
    // The same cancel as the in-process control test, played over a socket.
    let mut s = FOUND_LATER;
    const CONTROLS: [(u32, Input<Fetch>); 1] = [(6, Input::Cancel(Task::Fetch { r: R1, c: C2 }))];
    s.controls = &CONTROLS;
    let (engine_end, host_end) = UnixStream::pair().unwrap();
    engine_end.set_nonblocking(true).unwrap();
    host_end.set_nonblocking(true).unwrap();
    let engine: Serial<StdIo<UnixStream>> = Serial::new(StdIo::new(engine_end));
    let host: Serial<StdIo<UnixStream>> = Serial::new(StdIo::new(host_end));
    let (remote, local) = remote_and_local(engine, host, &s);
    assert_eq!(remote.lines, local);
    assert_eq!(
        remote.lines.last().map(|(t, l)| (*t, l.as_str())),
        Some((6, "cancelled fetch(r1, c2)"))
    );
}

/// Every frame the accumulator delivers from `bytes`.
fn delivered(bytes: &[u8]) -> Vec<Vec<u8>> {
    let mut acc: Accumulator<64> = Accumulator::new();
    feed_all(&mut acc, bytes)
        .into_iter()
        .filter_map(|f| f.ok())
        .collect()
}

/// Whether an edited stream delivered a frame that is not the original payload.
fn misread(edited: &[u8], payload: &[u8]) -> bool {
    delivered(edited).iter().any(|p| p != payload)
}

/// Every stream one byte away from `frame`: each byte dropped, each byte replaced by every
/// other value, every value inserted at every place.
fn single_byte_edits(frame: &[u8]) -> Vec<Vec<u8>> {
    let mut out = Vec::new();
    for k in 0..frame.len() {
        let mut v = frame.to_vec();
        v.remove(k);
        out.push(v);
        for b in 0..=255u8 {
            if b != frame[k] {
                let mut v = frame.to_vec();
                v[k] = b;
                out.push(v);
            }
        }
    }
    for k in 0..=frame.len() {
        for b in 0..=255u8 {
            let mut v = frame.to_vec();
            v.insert(k, b);
            out.push(v);
        }
    }
    out
}

#[test]
fn the_frame_check_catches_every_single_byte_drop_insertion_and_flip() {
    let (mut edits, mut undetected) = (0u64, 0u64);
    for m in all_messages() {
        let frame = framed(&m);
        let mut raw = [0u8; 64];
        let n = m.encode(&mut raw).unwrap();
        for edited in single_byte_edits(&frame) {
            edits += 1;
            undetected += misread(&edited, &raw[..n]) as u64;
        }
    }
    println!("single-byte edits: {edits}, undetected {undetected}");
    assert!(edits > 50_000);
    assert_eq!(undetected, 0, "a single-byte edit passed the frame check");
}

#[test]
fn the_undetected_rate_of_random_multi_byte_edits_is_that_of_a_16_bit_check() {
    // A seeded xorshift: the same sample on every run.
    let mut seed = 0x2545_f491_4f6c_dd1du64;
    let mut next = move |below: usize| {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        (seed % below as u64) as usize
    };
    let messages = all_messages();
    let (trials, mut undetected) = (200_000u64, 0u64);
    for _ in 0..trials {
        let m = &messages[next(messages.len())];
        let mut raw = [0u8; 64];
        let n = m.encode(&mut raw).unwrap();
        let mut v = framed(m);
        for _ in 0..2 + next(3) {
            let k = next(v.len());
            match next(3) {
                0 if v.len() > 1 => {
                    v.remove(k);
                }
                1 => v.insert(k, next(256) as u8),
                _ => v[k] ^= 1 + next(255) as u8,
            }
        }
        undetected += misread(&v, &raw[..n]) as u64;
    }
    let rate = undetected as f64 / trials as f64;
    println!("random 2-4 byte edits: {trials}, undetected {undetected} (rate {rate:.2e})");
    // 2^-16 is 1.5e-5; four times that leaves room for the sample's spread.
    assert!(rate < 4.0 / 65536.0, "undetected rate {rate:.2e}");
}

#[test]
fn a_flood_of_inputs_before_a_sync_does_not_stall_the_lockstep_harness() {
    let mut link: Link<Fetch, Serial<Pipe>, 4> = Link::new(Serial::new(Pipe::default()));
    let mut remote = Remote::new(0x40);
    let rx = &mut link.transport().io().rx;
    rx.extend(remote.hello());
    for _ in 0..32 {
        rx.extend(remote.framed(&Message::Fact(Fact::Pos { c: C2, value: LOC3 })));
    }
    // The Sync comes after all 32: the engine steps on it though only 4 were taken, since
    // its inbox can take no more (the other 28 are not acknowledged, so they would come again).
    rx.extend(framed(&Message::Sync { step: 0, next: 0 }));
    let key = session::key(1, 0x40);
    rx.extend(remote.framed(&Message::End { key }));
    let mut rae: rae_core::Rae<Fetch, 4, 16> = rae_core::Rae::new(Default::default());
    let steps = link.run_lockstep(&mut rae, &mut ());
    assert_eq!(steps, 1, "the step's Sync got through");
    assert_eq!(
        link.counters().dropped,
        28,
        "what the inbox could not hold is counted"
    );
}

#[test]
fn command_timeouts_fire_across_the_clock_wrap() {
    // The link's clock, which the engine reads, two ticks before its wrap.
    let mut link: PipeLink = Link::new(Serial::new(Pipe::default())).at(u32::MAX - 1);
    let remote = Remote::new(0x40);
    link.transport().io().rx.extend(remote.hello());
    assert_eq!(link.poll(), None);
    sent(link.transport().io());
    assert_eq!(engine_timeout_over(link, remote, 5), (5, 0));
}

#[test]
fn a_silent_peer_is_lost_in_time_across_the_clock_wrap() {
    let mut link: PipeLink = Link::new(Serial::new(Pipe::default()))
        .at(u32::MAX - 1)
        .with_silence(3);
    link.transport().io().rx.extend(Remote::new(0x40).hello());
    assert_eq!(link.poll(), None);
    let mut lost_at = None;
    for tick in 1..=6 {
        link.tick();
        if lost_at.is_none() && link.peer() == Peer::Unknown {
            lost_at = Some(tick);
        }
    }
    assert_eq!(
        lost_at,
        Some(3),
        "three ticks of silence, the clock wrapping at the second"
    );
}

/// A transport that loses some of the messages of one kind it is given to send: the `k`-th,
/// for each `k` in `lose`, counted from 0.
struct LosesSyncs<T> {
    inner: T,
    kind: u8,
    lose: &'static [u32],
    syncs: u32,
}

impl<T: rae_core::wire::Transport> rae_core::wire::Transport for LosesSyncs<T> {
    const MAX_MESSAGE: usize = T::MAX_MESSAGE;

    fn send(&mut self, message: &[u8]) -> Result<(), rae_core::ErrorKind> {
        if message.first() == Some(&self.kind) {
            self.syncs += 1;
            if self.lose.contains(&(self.syncs - 1)) {
                return Ok(());
            }
        }
        self.inner.send(message)
    }

    fn receive(&mut self) -> Option<Result<&[u8], rae_core::wire::Dropped>> {
        self.inner.receive()
    }
}

#[test]
fn a_lost_sync_or_its_lost_answer_is_said_again_and_no_step_is_taken_twice() {
    for scenario in SCENARIOS {
        let (engine_end, host_end) = UnixStream::pair().unwrap();
        engine_end.set_nonblocking(true).unwrap();
        host_end.set_nonblocking(true).unwrap();
        // The engine loses its answers to steps 1 and 4; the host loses its Sync for step 2.
        let engine = LosesSyncs {
            inner: Serial::<_>::new(StdIo::new(engine_end)),
            kind: rae_core::wire::kind::SYNC,
            lose: &[1, 4],
            syncs: 0,
        };
        let host = LosesSyncs {
            inner: Serial::<_>::new(StdIo::new(host_end)),
            kind: rae_core::wire::kind::SYNC,
            lose: &[2],
            syncs: 0,
        };
        let (remote, local) = remote_and_local(engine, host, scenario);
        assert_eq!(remote.lines, local, "scenario {}", scenario.name);
    }
}

#[test]
fn a_status_after_done_cannot_overwrite_it() {
    let (mut link, mut remote) = accepted_link();
    let id = CommandId(7);
    link.trigger(id, &Command::MoveTo { r: R1, l: LOC1 })
        .unwrap();
    for status in [
        Status::Done,
        Status::Failed(rae_core::Reason::Platform(1)),
        Status::Running,
        Status::Done,
    ] {
        link.transport()
            .io()
            .rx
            .extend(remote.framed(&Message::Status { id, status }));
    }
    assert_eq!(link.poll(), Some(Input::Status(id, Status::Done)));
    assert_eq!(link.poll(), None, "the later statuses are dropped");
    assert_eq!(link.counters().stale, 3);
    // The same id triggered again is a new command, whose statuses arrive.
    link.trigger(id, &Command::MoveTo { r: R1, l: LOC1 })
        .unwrap();
    link.transport()
        .io()
        .rx
        .extend(remote.framed(&Message::Status {
            id,
            status: Status::Failed(rae_core::Reason::Platform(1)),
        }));
    assert_eq!(
        link.poll(),
        Some(Input::Status(
            id,
            Status::Failed(rae_core::Reason::Platform(1))
        ))
    );
}

#[test]
fn a_silent_peer_is_lost_in_time_and_its_commands_fail_with_a_named_reason() {
    let mut link: PipeLink = Link::new(Serial::new(Pipe::default())).with_silence(3);
    link.transport().io().rx.extend(Remote::new(0x40).hello());
    assert_eq!(link.poll(), None);
    let id = CommandId(4);
    link.trigger(id, &Command::MoveTo { r: R1, l: LOC1 })
        .unwrap();
    // The peer's acknowledgement of the trigger at the second tick puts the limit off.
    link.tick();
    link.tick();
    link.transport()
        .io()
        .rx
        .extend(Remote::new(0x40).framed(&Message::Ack {
            tag: session::tag(1, 0x40),
            next: 1,
        }));
    assert_eq!(link.poll(), None);
    link.tick();
    link.tick();
    assert_eq!(link.poll(), None, "heard two ticks ago");
    assert_eq!(link.peer(), Peer::Accepted);
    link.tick();
    assert_eq!(
        link.poll(),
        Some(Input::Status(
            id,
            Status::Failed(rae_core::Reason::LinkLost)
        ))
    );
    assert_eq!(link.peer(), Peer::Unknown);
    assert_eq!(link.counters().silences, 1);
    assert_eq!(
        link.trigger(CommandId(5), &Command::MoveTo { r: R1, l: LOC1 }),
        Err(rae_core::ErrorKind::Link),
        "no trigger goes out to a lost peer"
    );
}

#[test]
fn a_peer_that_talks_but_never_acknowledges_is_lost_in_time_too() {
    let mut link: PipeLink = Link::new(Serial::new(Pipe::default())).with_silence(3);
    link.transport().io().rx.extend(Remote::new(0x40).hello());
    assert_eq!(link.poll(), None);
    let id = CommandId(4);
    link.trigger(id, &Command::MoveTo { r: R1, l: LOC1 })
        .unwrap();
    let mut lost_at = None;
    for tick in 1..=5 {
        // Heard every tick, but the trigger is never acknowledged: it restarted, say, and
        // its hello was lost.
        link.transport()
            .io()
            .rx
            .extend(framed(&Message::Heartbeat { seq: 0 }));
        link.pump();
        assert_eq!(link.counters().frames, 1 + tick, "the heartbeat was read");
        link.tick();
        if lost_at.is_none() && link.peer() == Peer::Unknown {
            lost_at = Some(tick);
        }
    }
    assert_eq!(lost_at, Some(3), "the trigger waited the whole bound");
    assert_eq!(
        link.poll(),
        Some(Input::Status(
            id,
            Status::Failed(rae_core::Reason::LinkLost)
        ))
    );
}

#[test]
fn a_silent_peer_ends_the_engines_task_with_a_reported_failure() {
    let mut link: PipeLink = Link::new(Serial::new(Pipe::default())).with_silence(3);
    let mut remote = Remote::new(0x40);
    let rx = &mut link.transport().io().rx;
    rx.extend(remote.hello());
    rx.extend(remote.framed(&Message::Task(Task::Fetch { r: R1, c: C2 })));
    let mut rae: rae_core::Rae<Fetch, 4, 16> = rae_core::Rae::new(Default::default());
    let mut out = Vec::new();
    for _ in 0..20 {
        rae.step(&mut link, &mut ());
        link.tick();
        out.extend(sent(link.transport().io()));
    }
    assert!(
        out.iter().any(|m| matches!(m, Message::Trigger { .. })),
        "the engine acted before the peer fell silent"
    );
    assert_eq!(link.counters().silences, 1);
    let is_outcome = |m: &Message<Fetch>| matches!(m, Message::Outcome { .. });
    // The outcome waits for the peer: sent to no session, it would be a frame any session
    // with the same tag could take.
    assert!(
        !out.iter().any(is_outcome),
        "nothing sequenced goes to a lost peer"
    );
    assert!(link.session().pending().any(is_outcome));
    // The peer comes back: the outcome is told.
    link.transport().io().rx.extend(remote.hello());
    link.pump();
    link.tick();
    out.extend(sent(link.transport().io()));
    let outcome = out.iter().find_map(|m| match m {
        Message::Outcome { task, outcome, .. } if *task == (Task::Fetch { r: R1, c: C2 }) => {
            Some(*outcome)
        }
        _ => None,
    });
    assert!(
        matches!(outcome, Some(o) if o != Outcome::Accomplished),
        "the task ended in a failure, reported: {outcome:?}"
    );
}

/// A platform that records the commands it is asked to start.
#[derive(Default)]
struct Recorder(Vec<CommandId>);

impl Platform<Fetch> for Recorder {
    type Error = rae_core::ErrorKind;
    fn trigger(&mut self, id: CommandId, _: &Command) -> Result<(), Self::Error> {
        self.0.push(id);
        Ok(())
    }
    fn poll(&mut self) -> Option<Input<Fetch>> {
        None
    }
}

#[test]
fn a_duplicated_trigger_reaches_the_platform_once() {
    use rae_core::wire::endpoint::{Endpoint, Event};
    let mut pipe = Pipe::default();
    let take = Command::MoveTo { r: R1, l: LOC1 };
    let mut engine = Remote::new(0x40);
    pipe.rx.extend(engine.hello());
    let first = engine.framed(&Message::Trigger {
        id: CommandId(1),
        command: take,
    });
    // The same frame twice: a duplicate on the way.
    pipe.rx.extend(&first);
    pipe.rx.extend(&first);
    pipe.rx.extend(engine.framed(&Message::Trigger {
        id: CommandId(2),
        command: take,
    }));
    let mut end: Endpoint<Fetch, Serial<Pipe>, Recorder> =
        Endpoint::new(Serial::new(pipe), Recorder::default());
    let mut events = Vec::new();
    while let Some(e) = end.receive() {
        if !matches!(e, Event::Hello(_)) {
            events.push(e);
        }
    }
    assert_eq!(
        events,
        [
            Event::Trigger {
                id: CommandId(1),
                command: take
            },
            Event::Trigger {
                id: CommandId(2),
                command: take
            }
        ]
    );
    assert_eq!(end.platform().0, [CommandId(1), CommandId(2)]);
}

#[test]
fn a_lost_hello_is_said_again() {
    let scenario = &SCENARIOS[0];
    let (engine_end, host_end) = UnixStream::pair().unwrap();
    engine_end.set_nonblocking(true).unwrap();
    host_end.set_nonblocking(true).unwrap();
    // The engine's first two hellos are lost, and the host's first.
    let engine = LosesSyncs {
        inner: Serial::<_>::new(StdIo::new(engine_end)),
        kind: rae_core::wire::kind::HELLO,
        lose: &[0, 1],
        syncs: 0,
    };
    let host = LosesSyncs {
        inner: Serial::<_>::new(StdIo::new(host_end)),
        kind: rae_core::wire::kind::HELLO,
        lose: &[0],
        syncs: 0,
    };
    let (remote, local) = remote_and_local(engine, host, scenario);
    assert_eq!(remote.lines, local, "scenario {}", scenario.name);
}

#[test]
fn a_full_inbox_takes_and_acknowledges_only_what_it_holds_and_the_rest_comes_again_in_order() {
    let mut link: Link<Fetch, Serial<Pipe>, 4> = Link::new(Serial::new(Pipe::default()));
    let mut remote = Remote::new(0x40);
    link.transport().io().rx.extend(remote.hello());
    assert_eq!(link.poll(), None);
    sent(link.transport().io());
    let facts: Vec<Message<Fetch>> = [LOC1, LOC3]
        .iter()
        .cycle()
        .take(8)
        .map(|&value| Message::Fact(Fact::Pos { c: C2, value }))
        .collect();
    let frames: Vec<Vec<u8>> = facts.iter().map(|m| remote.framed(m)).collect();
    for f in &frames {
        link.transport().io().rx.extend(f);
    }
    link.pump();
    let acks = |link: &mut Link<Fetch, Serial<Pipe>, 4>| -> Vec<u8> {
        sent(link.transport().io())
            .into_iter()
            .filter_map(|m| match m {
                Message::Ack { next, .. } => Some(next),
                _ => None,
            })
            .collect()
    };
    assert_eq!(
        acks(&mut link),
        [4],
        "four taken, the inbox full: the rest is not acknowledged"
    );
    assert_eq!(
        link.counters().dropped,
        1,
        "the pump stopped reading at the one it could not take"
    );
    // The engine drains the inbox; the peer sends what was not acknowledged again.
    let mut got = Vec::new();
    while let Some(input) = link.poll() {
        got.push(input);
    }
    for f in &frames[4..] {
        link.transport().io().rx.extend(f);
    }
    while let Some(input) = link.poll() {
        got.push(input);
    }
    let want: Vec<Input<Fetch>> = facts.into_iter().filter_map(Message::into_input).collect();
    assert_eq!(got, want, "every fact once, in the sender's order");
    assert_eq!(acks(&mut link).last(), Some(&8));
}

#[test]
fn a_flood_of_frames_cannot_keep_the_engine_from_its_step() {
    let mut link: PipeLink = Link::new(Serial::new(Pipe::default()));
    let mut remote = Remote::new(0x40);
    let rx = &mut link.transport().io().rx;
    rx.extend(remote.hello());
    rx.extend(remote.framed(&Message::Task(Task::Fetch { r: R1, c: C2 })));
    // Far more frames than one pump reads: heartbeats, and damaged frames between them.
    let beat = framed(&Message::Heartbeat { seq: 1 });
    let mut damaged = beat.clone();
    damaged[1] ^= 0x40;
    for _ in 0..5_000 {
        rx.extend(&beat);
        rx.extend(&damaged);
    }
    let flood = rx.len();
    let mut rae: rae_core::Rae<Fetch, 4, 16> = rae_core::Rae::new(Default::default());
    let mut out = Vec::new();
    for _ in 0..2 {
        rae.step(&mut link, &mut ());
        out.extend(sent(link.transport().io()));
    }
    let c = link.counters();
    let read = c.frames + c.corrupt;
    assert!(
        read <= 2 * 4 * PipeLink::PUMP_FRAMES as u32,
        "a step reads a bounded number of frames, not the flood: {read}"
    );
    assert!(
        out.iter().any(|m| matches!(m, Message::Trigger { .. })),
        "the engine took the task before the flood and acted on it in its second step, as \
         in-process: {out:?}"
    );
    assert!(
        link.transport().io().rx.len() > flood * 9 / 10,
        "the flood waits for later steps"
    );
}

/// The modules of `wire/` (a file each; `live/event.rs` is `live/event`, a folder's `mod.rs` the
/// folder) and, for each, the modules its code names (`crate::wire::...` paths, comments
/// left out, and the modules a folder declares).
fn wire_imports() -> std::collections::BTreeMap<String, std::collections::BTreeSet<String>> {
    use std::collections::{BTreeMap, BTreeSet};
    use std::path::Path;
    fn files(dir: &Path, out: &mut Vec<std::path::PathBuf>) {
        for entry in std::fs::read_dir(dir).expect("wire/ is readable") {
            let path = entry.expect("an entry").path();
            if path.is_dir() {
                files(&path, out);
            } else if path.extension().is_some_and(|e| e == "rs") {
                out.push(path);
            }
        }
    }
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../rae-core/src/wire");
    let mut paths = Vec::new();
    files(&root, &mut paths);
    let node = |path: &Path| {
        let rel = path
            .strip_prefix(&root)
            .expect("under wire/")
            .with_extension("");
        let name = rel.to_string_lossy().replace('\\', "/");
        match name.strip_suffix("mod") {
            Some(folder) => folder.trim_end_matches('/').to_string(),
            None => name,
        }
    };
    let nodes: BTreeSet<String> = paths.iter().map(|p| node(p)).collect();
    // The deepest module a path's segments name.
    let resolve = |segments: &[&str]| {
        (1..=segments.len())
            .rev()
            .map(|n| segments[..n].join("/"))
            .find(|m| nodes.contains(m))
            .unwrap_or_default()
    };
    let ident = |c: char| c.is_alphanumeric() || c == '_';
    let mut graph = BTreeMap::new();
    for path in &paths {
        let from = node(path);
        let text = std::fs::read_to_string(path).expect("a source file");
        let code: String = text
            .lines()
            .map(|l| l.split("//").next().unwrap_or(""))
            .collect::<Vec<_>>()
            .join("\n");
        let mut to = BTreeSet::new();
        for (at, _) in code.match_indices("crate::wire::") {
            let rest = &code[at + "crate::wire::".len()..];
            // A group (`crate::wire::{a::b, c}`): each of its items.
            let items: Vec<&str> = match rest.strip_prefix('{') {
                Some(group) => group.split('}').next().unwrap_or("").split(',').collect(),
                None => vec![rest],
            };
            for item in items {
                let path: String = item
                    .trim()
                    .chars()
                    .take_while(|&c| ident(c) || c == ':')
                    .collect();
                let segments: Vec<&str> = path.split("::").filter(|s| !s.is_empty()).collect();
                to.insert(resolve(&segments));
            }
        }
        // A folder's `mod x;` lines: it names its children.
        if path.file_name().is_some_and(|f| f == "mod.rs") {
            for line in code.lines() {
                let line = line.trim().trim_start_matches("pub ");
                if let Some(child) = line.strip_prefix("mod ").and_then(|l| l.strip_suffix(';')) {
                    let prefix = if from.is_empty() {
                        String::new()
                    } else {
                        format!("{from}/")
                    };
                    to.insert(format!("{prefix}{child}"));
                }
            }
        }
        to.remove(&from);
        graph.insert(from, to);
    }
    graph
}

/// The first circle of imports found in `graph`, as the modules along it.
fn a_circle(
    graph: &std::collections::BTreeMap<String, std::collections::BTreeSet<String>>,
) -> Option<Vec<String>> {
    fn visit(
        graph: &std::collections::BTreeMap<String, std::collections::BTreeSet<String>>,
        at: &str,
        path: &mut Vec<String>,
        done: &mut std::collections::BTreeSet<String>,
    ) -> Option<Vec<String>> {
        if let Some(k) = path.iter().position(|p| p == at) {
            let mut circle = path[k..].to_vec();
            circle.push(at.to_string());
            return Some(circle);
        }
        if !done.insert(at.to_string()) {
            return None;
        }
        path.push(at.to_string());
        for next in graph.get(at).into_iter().flatten() {
            if let Some(c) = visit(graph, next, path, done) {
                return Some(c);
            }
        }
        path.pop();
        None
    }
    let mut done = std::collections::BTreeSet::new();
    graph
        .keys()
        .find_map(|m| visit(graph, m, &mut Vec::new(), &mut done))
}

#[test]
fn the_modules_of_wire_import_no_circle() {
    let graph = wire_imports();
    // The check sees the imports it should: a graph it reads wrongly would pass for ever.
    for (from, to) in [
        ("link", "session"),
        ("session", "message"),
        ("message", "codec"),
    ] {
        assert!(graph[from].contains(to), "{from} imports {to}: {graph:?}");
    }
    let mut circled = graph.clone();
    circled
        .get_mut("message")
        .expect("message")
        .insert("link".into());
    assert!(a_circle(&circled).is_some(), "a circle added is found");
    assert_eq!(a_circle(&graph), None, "wire/ imports in a circle");
}

#[test]
fn an_end_of_another_session_or_unbound_ends_no_run() {
    let (mut link, mut remote) = accepted_link();
    let rx = &mut link.transport().io().rx;
    // Another session's key, framed under this session's: refused by what it carries.
    rx.extend(remote.framed(&Message::End {
        key: session::key(1, 0x41),
    }));
    // This session's key in a frame not bound to it (as a CAN frame is not): refused by the
    // serial frame's check.
    rx.extend(framed(&Message::End {
        key: session::key(1, 0x40),
    }));
    let mut over = false;
    link.pump_with(|m| {
        over |= matches!(m, Message::End { .. });
        false
    });
    assert!(!over, "an end not of this session was taken");
    assert!(link.counters().stale >= 2, "{:?}", link.counters());
    // The session's own end is taken.
    let rx = &mut link.transport().io().rx;
    rx.extend(remote.framed(&Message::End {
        key: session::key(1, 0x40),
    }));
    link.pump_with(|m| {
        over |= matches!(m, Message::End { .. });
        over
    });
    assert!(over, "the session's end was not taken");
}
