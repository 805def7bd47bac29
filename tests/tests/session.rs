//! Sessions and reliable delivery: duplicates act once, losses are sent again, the sender's
//! order is kept, a restarted peer is noticed, and whole runs over a faulty wire still match
//! the in-process runs.

use domains::fetch::sim::SCENARIOS;
use domains::fetch::{Command, Domain as Fetch, Task, C2, LOC1, R1};
use rae_core::wire::frame;
use rae_core::wire::serial::Serial;
use rae_core::wire::{kind, session, Dropped, Header, Message, Transport};
use rae_core::wire::{link::Link, Peer};
use rae_core::{CommandId, Domain, ErrorKind, Input, Outcome, Platform, Reason, Status};
use rae_host::remote::{remote_and_local, StdIo};
use rae_tests::Pipe;
use std::os::unix::net::UnixStream;

/// The test's end of a session with a link of session 1.
struct Remote {
    session: u16,
    seq: u8,
}

impl Remote {
    fn new(session: u16) -> Self {
        Remote { session, seq: 0 }
    }

    fn hello(&self, peer: u16) -> Vec<u8> {
        self.framed(&Message::Hello {
            hash: <Fetch as Domain>::HASH,
            session: self.session,
            peer,
        })
    }

    fn header(&self) -> Header {
        Header {
            tag: session::tag(1, self.session),
            seq: self.seq,
        }
    }

    fn framed(&self, m: &Message<Fetch>) -> Vec<u8> {
        let (mut raw, mut out) = ([0u8; 64], [0u8; 64]);
        let len = m.encode_with(self.header(), &mut raw).unwrap();
        let key = if m.is_session() {
            session::key(1, self.session)
        } else {
            0
        };
        let n = frame::encode_bound(&raw[..len], key, &mut out).unwrap();
        out[..n].to_vec()
    }

    /// `m` framed and numbered: the next sequenced message of this end.
    fn next(&mut self, m: &Message<Fetch>) -> Vec<u8> {
        let f = self.framed(m);
        self.seq = (self.seq + 1) % 32;
        f
    }
}

/// Every message the link wrote since the last call, with its header.
fn sent(pipe: &mut Pipe) -> Vec<(Option<Header>, Message<Fetch>)> {
    let bytes = std::mem::take(&mut pipe.tx);
    rae_tests::payloads(&bytes)
        .iter()
        .map(|p| Message::decode_with(p).unwrap())
        .collect()
}

type PipeLink = Link<Fetch, Serial<Pipe>>;

fn link_with(remote: &Remote) -> PipeLink {
    let mut link: PipeLink = Link::new(Serial::new(Pipe::default()));
    link.transport().io().rx.extend(remote.hello(1));
    assert_eq!(link.poll(), None);
    assert!(link.session().is_open());
    sent(link.transport().io());
    link
}

#[test]
fn a_duplicated_task_frame_runs_once() {
    let mut remote = Remote::new(0x40);
    let mut link = link_with(&remote);
    let task = Task::Fetch { r: R1, c: C2 };
    let frame = remote.next(&Message::Task(task));
    link.transport().io().rx.extend(&frame);
    link.transport().io().rx.extend(&frame);
    assert_eq!(link.poll(), Some(Input::Task(task)));
    assert_eq!(link.poll(), None, "the copy is dropped");
    assert_eq!(link.counters().repeats, 1);
    // Both were acknowledged with the number expected next, so the sender stops sending.
    let acks: Vec<_> = sent(link.transport().io())
        .into_iter()
        .filter_map(|(_, m)| match m {
            Message::Ack { next, .. } => Some(next),
            _ => None,
        })
        .collect();
    assert_eq!(acks, [1]);
}

#[test]
fn one_repeated_frame_then_a_quiet_peer_that_only_acknowledges_keeps_the_session() {
    // A task frame the wire doubled, then for twice the liveness bound a peer that has nothing
    // new to send: it acknowledges each tick (a heartbeat) and sends no numbered frame. One
    // repeat is no run of frames out of step, so the session stays, and so would a command.
    let mut remote = Remote::new(0x40);
    let mut link = link_with(&remote).with_silence(20);
    let frame = remote.next(&Message::Task(Task::Fetch { r: R1, c: C2 }));
    link.transport().io().rx.extend(&frame);
    link.transport().io().rx.extend(&frame);
    assert!(matches!(link.poll(), Some(Input::Task(_))));
    assert_eq!(link.poll(), None);
    assert_eq!(link.counters().repeats, 1);
    // The peer's heartbeat once paired: an acknowledgement of all (the link sent nothing
    // numbered).
    let beat = remote.framed(&Message::Ack {
        tag: session::tag(1, 0x40),
        next: 0,
    });
    for _ in 0..40 {
        link.transport().io().rx.extend(&beat);
        link.pump();
        link.tick();
    }
    assert_eq!(link.counters().silences, 0, "taken as lost, or as astray");
    assert!(link.session().is_open());
}

#[test]
fn frames_out_of_step_all_along_for_a_quarter_of_the_bound_reopen_the_session() {
    // The other side of the rule: the same frame repeated at every tick (a peer whose window
    // never moves on because the two ends number different sessions) is astray within a
    // quarter of the bound, long before the bound itself.
    let mut remote = Remote::new(0x40);
    let mut link = link_with(&remote).with_silence(20);
    let frame = remote.next(&Message::Task(Task::Fetch { r: R1, c: C2 }));
    link.transport().io().rx.extend(&frame);
    assert!(matches!(link.poll(), Some(Input::Task(_))));
    let mut lost_at = None;
    for tick in 1..=20 {
        link.transport().io().rx.extend(&frame);
        link.pump();
        link.tick();
        if link.counters().silences > 0 {
            lost_at = Some(tick);
            break;
        }
    }
    let at = lost_at.expect("never taken as astray");
    assert!(
        (5..=7).contains(&at),
        "astray at tick {at}, the bound's quarter is 5"
    );
}

#[test]
fn a_task_asked_again_is_taken_only_if_the_engine_no_longer_has_it() {
    let mut remote = Remote::new(0x40);
    let mut link = link_with(&remote);
    let task = Task::Fetch { r: R1, c: C2 };
    link.transport()
        .io()
        .rx
        .extend(remote.next(&Message::Task(task)));
    assert_eq!(link.poll(), Some(Input::Task(task)));
    // Open: asked again (after a loss), it is not taken twice.
    link.transport()
        .io()
        .rx
        .extend(remote.next(&Message::TaskAgain(task)));
    assert_eq!(link.poll(), None, "still open, not taken again");
    assert_eq!(link.counters().repeats, 1);
    // Its outcome waits unacknowledged: asked again, still not taken.
    link.report(&task, Outcome::Accomplished);
    link.transport()
        .io()
        .rx
        .extend(remote.next(&Message::TaskAgain(task)));
    assert_eq!(link.poll(), None, "its outcome is on its way");
    // Once that outcome is acknowledged the task is the platform's again: a new ask is new.
    link.transport()
        .io()
        .rx
        .extend(remote.framed(&Message::Ack {
            tag: remote.header().tag,
            next: 1,
        }));
    assert_eq!(link.poll(), None);
    assert!(link.session().is_settled());
    link.transport()
        .io()
        .rx
        .extend(remote.next(&Message::TaskAgain(task)));
    assert_eq!(link.poll(), Some(Input::Task(task)));
}

#[test]
fn an_engine_restart_mid_run_fails_its_commands_and_its_outcome_comes_in_the_new_session() {
    let old = Remote::new(0x40);
    let mut link = link_with(&old);
    let task = Task::Fetch { r: R1, c: C2 };
    link.trigger(CommandId(3), &Command::MoveTo { r: R1, l: LOC1 })
        .unwrap();
    link.report(&task, Outcome::Accomplished);
    sent(link.transport().io());
    // The peer starts again as session 0x41: it knows no number of ours yet.
    let new = Remote::new(0x41);
    link.transport().io().rx.extend(new.hello(0));
    assert_eq!(
        link.poll(),
        Some(Input::Status(
            CommandId(3),
            Status::Failed(Reason::LinkLost)
        ))
    );
    assert_eq!(link.counters().restarts, 1);
    let answer = sent(link.transport().io());
    assert!(
        answer.iter().any(|(_, m)| matches!(
            m,
            Message::Hello {
                session: 1,
                peer: 0x41,
                ..
            }
        )),
        "the link answers the new session: {answer:?}"
    );
    // A status of the old session, late on the wire, is not taken in the new one.
    let late = old.framed(&Message::Status {
        id: CommandId(3),
        status: Status::Done,
    });
    link.transport().io().rx.extend(late);
    assert_eq!(link.poll(), None);
    assert_eq!(
        link.counters().corrupt,
        1,
        "bound to the old session's key, it fails the new one's check"
    );
    // The outcome was never acknowledged: it is sent again, numbered in the new session; the
    // trigger of the old session is not.
    link.tick();
    let again = sent(link.transport().io());
    let sequenced: Vec<_> = again.iter().filter(|(h, _)| h.is_some()).collect();
    assert_eq!(
        sequenced,
        [&(
            Some(Header {
                tag: session::tag(1, 0x41),
                seq: 0
            }),
            Message::Outcome {
                outcome: Outcome::Accomplished,
                task,
                why: None
            }
        )]
    );
}

#[test]
fn a_peer_restart_mid_run_ends_the_task_with_its_outcome_reported() {
    let mut old = Remote::new(0x40);
    let mut link = link_with(&old);
    let task = Task::Fetch { r: R1, c: C2 };
    link.transport()
        .io()
        .rx
        .extend(old.next(&Message::Task(task)));
    let mut rae: rae_core::Rae<Fetch, 4, 16> = rae_core::Rae::new(Default::default());
    let mut out = Vec::new();
    for k in 0..60 {
        if k == 3 {
            link.transport().io().rx.extend(Remote::new(0x41).hello(1));
        }
        rae.step(&mut link, &mut ());
        link.tick();
        out.extend(sent(link.transport().io()));
    }
    assert_eq!(link.counters().restarts, 1);
    let outcome = out.iter().find_map(|(h, m)| match m {
        Message::Outcome {
            task: t, outcome, ..
        } if *t == task => Some((*h, *outcome)),
        _ => None,
    });
    let Some((Some(header), outcome)) = outcome else {
        panic!("no outcome reported: {out:?}")
    };
    assert_eq!(header.tag, session::tag(1, 0x41), "in the new session");
    assert_ne!(
        outcome,
        Outcome::Accomplished,
        "its commands never finished"
    );
}

/// A transport that changes what it is given to send, by kind: loses the `k`-th message of
/// `kind` for each `k` in `lose`, sends each one twice if `twice`, or holds it back until the
/// next message has gone if `late`.
struct Faulty<T> {
    inner: T,
    kind: u8,
    lose: &'static [u32],
    twice: bool,
    late: bool,
    count: u32,
    held: Option<Vec<u8>>,
}

impl<T> Faulty<T> {
    fn new(inner: T, kind: u8) -> Self {
        Faulty {
            inner,
            kind,
            lose: &[],
            twice: false,
            late: false,
            count: 0,
            held: None,
        }
    }
}

impl<T: Transport> Transport for Faulty<T> {
    const MAX_MESSAGE: usize = T::MAX_MESSAGE;

    fn send(&mut self, message: &[u8]) -> Result<(), ErrorKind> {
        if message.first() != Some(&self.kind) {
            self.inner.send(message)?;
            return match self.held.take() {
                Some(h) => self.inner.send(&h),
                None => Ok(()),
            };
        }
        self.count += 1;
        if self.lose.contains(&(self.count - 1)) {
            return Ok(());
        }
        if self.late && self.held.is_none() {
            self.held = Some(message.to_vec());
            return Ok(());
        }
        self.inner.send(message)?;
        if self.twice {
            self.inner.send(message)?;
        }
        Ok(())
    }

    fn receive(&mut self) -> Option<Result<&[u8], Dropped>> {
        self.inner.receive()
    }
}

/// One end of a socket pair, as a serial transport.
type Wire = Serial<StdIo<UnixStream>>;

fn pair() -> (Wire, Wire) {
    let (a, b) = UnixStream::pair().unwrap();
    a.set_nonblocking(true).unwrap();
    b.set_nonblocking(true).unwrap();
    (Serial::new(StdIo::new(a)), Serial::new(StdIo::new(b)))
}

/// Which end's messages a fault touches.
#[derive(Clone, Copy)]
enum End {
    Engine,
    Host,
}

/// Every fetch scenario, run over a socket pair whose `end` sends its messages of `kind`
/// through `fault`, gives the in-process run's triggers and outcomes.
fn every_scenario_matches(end: End, kind: u8, fault: fn(&mut Faulty<Wire>)) {
    for scenario in SCENARIOS {
        let (engine, host) = pair();
        let (mut engine, mut host) = (Faulty::new(engine, kind), Faulty::new(host, kind));
        match end {
            End::Engine => fault(&mut engine),
            End::Host => fault(&mut host),
        }
        let (remote, local) = remote_and_local(engine, host, scenario);
        assert_eq!(remote.lines, local, "scenario {}", scenario.name);
    }
}

#[test]
fn a_duplicated_trigger_runs_its_command_once() {
    every_scenario_matches(End::Engine, kind::TRIGGER, |f| f.twice = true);
}

#[test]
fn a_lost_trigger_is_sent_again_and_the_run_matches_the_in_process_run() {
    every_scenario_matches(End::Engine, kind::TRIGGER, |f| f.lose = &[0, 2]);
}

#[test]
fn a_fact_delayed_behind_the_done_after_it_is_still_applied_before_it() {
    every_scenario_matches(End::Host, kind::FACT, |f| f.late = true);
}

#[test]
fn lost_statuses_and_facts_are_sent_again_and_the_run_matches() {
    every_scenario_matches(End::Host, kind::STATUS, |f| f.lose = &[0, 1, 3]);
}

#[test]
fn a_lost_outcome_is_sent_again() {
    every_scenario_matches(End::Engine, kind::OUTCOME, |f| f.lose = &[0]);
}

#[test]
fn the_engine_says_hello_again_with_a_backoff_until_answered() {
    let mut link: PipeLink = Link::new(Serial::new(Pipe::default()));
    let mut at = Vec::new();
    for tick in 1..=40u32 {
        link.tick();
        if sent(link.transport().io())
            .iter()
            .any(|(_, m)| matches!(m, Message::Hello { .. }))
        {
            at.push(tick);
        }
    }
    assert_eq!(at, [1, 2, 4, 8, 16, 32], "1, 2, 4 … 16 ticks apart");
    let remote = Remote::new(0x40);
    link.transport().io().rx.extend(remote.hello(1));
    assert_eq!(link.poll(), None);
    assert_eq!(link.peer(), Peer::Accepted);
    link.tick();
    assert!(!sent(link.transport().io())
        .iter()
        .any(|(_, m)| matches!(m, Message::Hello { .. })));
}

#[test]
fn a_free_running_engine_acts_every_scenario_as_the_in_process_run_does() {
    use rae_host::remote::{free_and_local, same_commands_and_outcomes};
    for scenario in SCENARIOS {
        let (engine, host) = pair();
        let (remote, local) = free_and_local(engine, host, scenario);
        assert!(
            same_commands_and_outcomes(&remote.lines, &local, scenario),
            "scenario {}: {:?} against {local:?}",
            scenario.name,
            remote.lines
        );
        assert!(!remote.lines.is_empty());
    }
}

#[test]
fn a_free_running_engine_recovers_lost_triggers_and_statuses() {
    use rae_host::remote::{free_and_local, same_commands_and_outcomes};
    for scenario in SCENARIOS {
        let (engine, host) = pair();
        let mut engine = Faulty::new(engine, kind::TRIGGER);
        engine.lose = &[1];
        let mut host = Faulty::new(host, kind::STATUS);
        host.lose = &[0, 2];
        let (remote, local) = free_and_local(engine, host, scenario);
        assert!(
            same_commands_and_outcomes(&remote.lines, &local, scenario),
            "scenario {}: {:?} against {local:?}",
            scenario.name,
            remote.lines
        );
    }
}

/// A platform that records the commands it is asked to start.
#[derive(Default)]
struct Recorder(Vec<CommandId>);

impl Platform<Fetch> for Recorder {
    type Error = ErrorKind;
    fn trigger(&mut self, id: CommandId, _: &Command) -> Result<(), Self::Error> {
        self.0.push(id);
        Ok(())
    }
    fn poll(&mut self) -> Option<Input<Fetch>> {
        None
    }
}

#[test]
fn the_platforms_end_notices_an_engine_restart_and_takes_nothing_of_the_old_session() {
    use rae_core::wire::endpoint::Endpoint;
    let mut pipe = Pipe::default();
    let move_to = Command::MoveTo { r: R1, l: LOC1 };
    let mut old = Remote::new(0x40);
    pipe.rx.extend(old.hello(1));
    pipe.rx.extend(old.next(&Message::Trigger {
        id: CommandId(1),
        command: move_to,
    }));
    // Numbered 0 as the new session's first is: only its tag tells it from one of the new.
    let late = Remote::new(0x40).next(&Message::Trigger {
        id: CommandId(2),
        command: move_to,
    });
    // The engine starts again as 0x41, and a trigger of its old life comes late.
    let mut new = Remote::new(0x41);
    pipe.rx.extend(new.hello(1));
    pipe.rx.extend(&late);
    pipe.rx.extend(new.next(&Message::Trigger {
        id: CommandId(1),
        command: move_to,
    }));
    let mut end: Endpoint<Fetch, Serial<Pipe>, Recorder> =
        Endpoint::new(Serial::new(pipe), Recorder::default());
    while end.receive().is_some() {}
    assert_eq!(end.restarts(), 1);
    assert_eq!(
        end.platform().0,
        [CommandId(1), CommandId(1)],
        "the first trigger of each session, not the late one"
    );
}

#[test]
fn a_task_sent_before_the_engine_is_known_waits_for_its_number() {
    use rae_core::wire::endpoint::Endpoint;
    // An engine still in session with the platform's previous incarnation (1 and 2), and the
    // platform restarted as 3 with a task to send before it hears the engine: under a tag of
    // its own number alone the engine would take the task as its old session's, and again
    // once the session is renumbered (found by `lab explore`).
    assert_eq!(
        session::tag(3, 0),
        session::tag(1, 2),
        "the collision this is about"
    );
    let mut end: Endpoint<Fetch, Serial<Pipe>, Recorder> =
        Endpoint::new(Serial::new(Pipe::default()), Recorder::default()).with_session(3);
    let task = Message::Task(Task::Fetch { r: R1, c: C2 });
    end.send(&task).unwrap();
    end.tick(1).unwrap();
    end.tick(1).unwrap();
    let before = sent(end.transport().io());
    assert!(
        before.iter().all(|(_, m)| !m.is_sequenced()),
        "nothing sequenced goes out before the engine's number is known: {:?}",
        before.iter().map(|(_, m)| m.kind()).collect::<Vec<_>>()
    );
    // The engine's hello: the task goes out, bound to both numbers.
    end.transport().io().rx.extend(Remote::new(1).hello(0));
    while end.receive().is_some() {}
    end.tick(1).unwrap();
    let after = sent(end.transport().io());
    let tags: Vec<u8> = after
        .iter()
        .filter(|(_, m)| *m == task)
        .filter_map(|(h, _)| h.map(|h| h.tag))
        .collect();
    assert!(
        !tags.is_empty(),
        "the task is sent once the engine is heard"
    );
    assert!(tags.iter().all(|t| *t == session::tag(3, 1)), "{tags:?}");
}

#[test]
fn a_peer_lost_to_silence_that_comes_back_without_restarting_is_accepted_again() {
    use rae_core::wire::endpoint::Endpoint;
    let (engine, platform) = pair();
    let mut link: Link<Fetch, _> = Link::new(engine)
        .with_session(1)
        .with_retransmit(2)
        .with_silence(5);
    let mut end: Endpoint<Fetch, _, Recorder> =
        Endpoint::new(platform, Recorder::default()).with_session(2);
    let _ = link.hello();
    let _ = end.hello();
    // Both ends step; the platform's end falls silent from tick 10 to 30.
    let mut accepted_at = Vec::new();
    for tick in 0..80 {
        link.tick();
        while link.poll().is_some() {}
        let awake = !(10..30).contains(&tick);
        if awake {
            while end.receive().is_some() {}
            let _ = end.tick(2);
        }
        accepted_at.push(link.peer() == Peer::Accepted);
    }
    assert_eq!(link.counters().silences, 1, "the silence was noticed");
    assert_eq!(
        link.counters().restarts,
        0,
        "and no restart was taken for it"
    );
    assert!(!accepted_at[25], "lost while silent");
    assert!(
        accepted_at[60..].iter().all(|a| *a),
        "the engine's hello after the silence names no peer, so the platform answers it"
    );
}

#[test]
fn a_lost_peer_is_taken_back_only_by_its_hello_in_a_new_session() {
    let remote = Remote::new(0x40);
    let mut link = link_with(&remote).with_silence(5);
    for _ in 0..6 {
        link.tick();
    }
    assert_eq!(link.peer(), Peer::Unknown, "lost to silence");
    assert_eq!(
        link.session().number(),
        2,
        "a loss opens a new session under the engine's next number"
    );
    // The old session's acknowledgement (tagged with the old numbers) no longer counts.
    link.transport()
        .io()
        .rx
        .extend(remote.framed(&Message::Ack {
            tag: remote.header().tag,
            next: 0,
        }));
    assert_eq!(link.poll(), None);
    assert_eq!(
        link.peer(),
        Peer::Unknown,
        "a frame of the old session is refused"
    );
    sent(link.transport().io());
    // The peer's hello, which still names the old number, takes it back, and is answered
    // with the new one.
    link.transport().io().rx.extend(remote.hello(1));
    assert_eq!(link.poll(), None);
    assert_eq!(link.peer(), Peer::Accepted);
    let answer = sent(link.transport().io());
    assert!(
        answer.iter().any(|(_, m)| matches!(
            m,
            Message::Hello {
                session: 2,
                peer: 0x40,
                ..
            }
        )),
        "{answer:?}"
    );
}

/// A platform with one task to ask, and nothing else to say.
struct Asker(Option<Task>);

impl Platform<Fetch> for Asker {
    type Error = ErrorKind;
    fn trigger(&mut self, _: CommandId, _: &Command) -> Result<(), Self::Error> {
        Ok(())
    }
    fn poll(&mut self) -> Option<Input<Fetch>> {
        self.0.take().map(Input::Task)
    }
}

/// The tick at which the platform's end, with liveness bound 5, first counts the engine lost;
/// `engine` says what reaches it at each tick.
fn platform_lost_at(mut engine: impl FnMut(u32, &mut Pipe)) -> Option<u32> {
    use rae_core::wire::endpoint::Endpoint;
    let task = Task::Fetch { r: R1, c: C2 };
    let mut end: Endpoint<Fetch, Serial<Pipe>, Asker> =
        Endpoint::new(Serial::new(Pipe::default()), Asker(Some(task)))
            .with_session(0x40)
            .with_silence(5);
    let _ = end.hello();
    for tick in 1..=12 {
        engine(tick, end.transport().io());
        while end.receive().is_some() {}
        let _ = end.forward();
        let _ = end.tick(1);
        if end.losses() > 0 {
            return Some(tick);
        }
    }
    None
}

#[test]
fn the_platforms_end_reports_an_engine_that_never_answers_within_the_bound() {
    assert_eq!(
        platform_lost_at(|_, _| {}),
        Some(5),
        "nothing heard for 5 ticks"
    );
}

#[test]
fn the_platforms_end_reports_a_session_that_cannot_be_opened_though_the_engine_talks() {
    // The engine's heartbeats arrive, its hello never does: the task waits unacknowledged.
    let beat = Remote::new(1).framed(&Message::Heartbeat { seq: 0 });
    assert_eq!(
        platform_lost_at(|_, io| io.rx.extend(&beat)),
        Some(5),
        "the task asked at the first tick waited the whole bound"
    );
}

#[test]
fn the_platforms_end_keeps_an_engine_that_opens_the_session_and_acknowledges() {
    // Session 1's hello naming the platform's 0x40, then an acknowledgement of all every tick.
    let lost = platform_lost_at(|tick, io| {
        // Framed in the session of 1 and 0x40 (a key is the same from either end).
        let engine = Remote {
            session: 0x40,
            seq: 0,
        };
        let hello = engine.framed(&Message::Hello {
            hash: <Fetch as Domain>::HASH,
            session: 1,
            peer: 0x40,
        });
        if tick == 1 {
            io.rx.extend(hello);
        }
        io.rx.extend(engine.framed(&Message::Ack {
            tag: session::tag(1, 0x40),
            next: 1,
        }));
    });
    assert_eq!(lost, None);
}

/// A platform with one task to ask, which records what it is told.
#[derive(Default)]
struct Ledgered {
    task: Option<Task>,
    cancelled: Vec<CommandId>,
    outcomes: Vec<(Task, Outcome, Option<Reason>)>,
}

impl Platform<Fetch> for Ledgered {
    type Error = ErrorKind;
    fn trigger(&mut self, _: CommandId, _: &Command) -> Result<(), Self::Error> {
        Ok(())
    }
    fn poll(&mut self) -> Option<Input<Fetch>> {
        self.task.take().map(Input::Task)
    }
    fn cancel(&mut self, id: CommandId) {
        self.cancelled.push(id);
    }
    fn report(&mut self, task: &Task, outcome: Outcome) {
        self.outcomes.push((*task, outcome, None));
    }
    fn report_why(&mut self, task: &Task, outcome: Outcome, why: Option<Reason>) {
        self.outcomes.push((*task, outcome, why));
    }
}

type LedgerEnd = rae_core::wire::endpoint::Endpoint<Fetch, Serial<Pipe>, Ledgered>;

/// An endpoint (session 1) that asked `task` of an engine numbered 0x40, which triggered
/// command 1 for it.
fn asked(task: Task) -> (LedgerEnd, Remote) {
    let platform = Ledgered {
        task: Some(task),
        ..Ledgered::default()
    };
    let mut end = LedgerEnd::new(Serial::new(Pipe::default()), platform);
    let mut engine = Remote::new(0x40);
    end.transport().io().rx.extend(engine.hello(1));
    while end.receive().is_some() {}
    end.forward().unwrap();
    assert!(sent(end.transport().io())
        .iter()
        .any(|(_, m)| *m == Message::Task(task)));
    end.transport()
        .io()
        .rx
        .extend(engine.next(&Message::Trigger {
            id: CommandId(1),
            command: Command::MoveTo { r: R1, l: LOC1 },
        }));
    while end.receive().is_some() {}
    (end, engine)
}

#[test]
fn after_an_engine_restart_the_platforms_end_cancels_the_old_commands_and_asks_the_task_again() {
    let task = Task::Fetch { r: R1, c: C2 };
    let (mut end, _) = asked(task);
    let mut new = Remote::new(0x41);
    end.transport().io().rx.extend(new.hello(0));
    while end.receive().is_some() {}
    assert_eq!(end.restarts(), 1);
    assert_eq!(end.platform().cancelled, [CommandId(1)]);
    end.forward().unwrap();
    assert!(
        sent(end.transport().io())
            .iter()
            .any(|(_, m)| *m == Message::TaskAgain(task)),
        "the open task is asked again"
    );
    // The new engine's outcome closes it; the same outcome again (its copy sent across a
    // loss) is dropped: one outcome a task.
    let outcome = Message::Outcome {
        outcome: Outcome::Accomplished,
        task,
        why: None,
    };
    end.transport().io().rx.extend(new.next(&outcome));
    end.transport().io().rx.extend(new.next(&outcome));
    while end.receive().is_some() {}
    assert_eq!(
        end.platform().outcomes,
        [(task, Outcome::Accomplished, None)]
    );
    assert_eq!(end.repeats(), 1);
    assert_eq!(end.open_tasks().count(), 0);
}

#[test]
fn a_task_whose_engine_keeps_restarting_is_given_up_with_a_named_reason() {
    let task = Task::Fetch { r: R1, c: C2 };
    let (end, _) = asked(task);
    let mut end = end.with_asks(1);
    for number in [0x41, 0x42] {
        end.transport().io().rx.extend(Remote::new(number).hello(0));
        while end.receive().is_some() {}
        end.forward().unwrap();
    }
    assert_eq!(end.restarts(), 2);
    assert_eq!(
        end.platform().outcomes,
        [(task, Outcome::FailedToAccomplish, Some(Reason::Restarted))],
        "asked again once, then given up"
    );
    assert_eq!(end.open_tasks().count(), 0);
}

/// Frames of an earlier session, replayed or come late, against a link in a later one: each
/// try takes a session between the link's number 1 and a random earlier number of the peer's,
/// frames a task numbered as the link expects next (the worst case: only the session tells it
/// apart), and feeds it to a link now in session with another number. Over serial the frame's
/// check is bound to the session's key, so none is taken. `RAE_STALE_TRIES` sets the tries
/// (10^6 unless set). Beside the count, how many carried the link's own session tag, which is
/// all that guards a transport with no check of its own (CAN).
#[test]
fn stale_frames_of_an_earlier_session_are_never_taken() {
    let tries: u32 = std::env::var("RAE_STALE_TRIES")
        .ok()
        .and_then(|t| t.parse().ok())
        .unwrap_or(1_000_000);
    let now = Remote::new(0x4242);
    let mut link = link_with(&now);
    let task = Task::Fetch { r: R1, c: C2 };
    let mut x: u64 = 0x9E37_79B9_7F4A_7C15;
    let (mut taken, mut same_tag) = (0, 0);
    for _ in 0..tries {
        // xorshift64: a spread of earlier numbers, the one before included.
        x ^= x << 13;
        x ^= x >> 7;
        x ^= x << 17;
        let earlier = match x % 4 {
            0 => 0x4241,
            _ => (x >> 16) as u16 | 1,
        };
        if earlier == 0x4242 {
            continue;
        }
        let mut old = Remote::new(earlier);
        old.seq = link.session().next_rx();
        same_tag += u32::from(old.header().tag == link.session().tag());
        link.transport()
            .io()
            .rx
            .extend(old.framed(&Message::Task(task)));
        taken += u32::from(link.poll().is_some());
    }
    println!("stale frames taken: {taken} of {tries} ({same_tag} with the session's tag)");
    assert_eq!(taken, 0);
    assert_eq!(link.peer(), Peer::Accepted, "nor did they cut the session");
}

#[test]
fn a_restarted_engine_is_told_again_the_latest_fact_of_each_variable_before_its_tasks() {
    use domains::fetch::{Fact, C1, LOC2, LOC3};
    let task = Task::Fetch { r: R1, c: C2 };
    let (mut end, _) = asked(task);
    for f in [
        Fact::Pos { c: C1, value: LOC2 },
        Fact::Pos { c: C2, value: LOC2 },
        Fact::Pos { c: C1, value: LOC3 },
    ] {
        end.send(&Message::Fact(f)).unwrap();
    }
    sent(end.transport().io());
    let new = Remote::new(0x41);
    end.transport().io().rx.extend(new.hello(0));
    while end.receive().is_some() {}
    end.forward().unwrap();
    let again: Vec<Message<Fetch>> = sent(end.transport().io())
        .into_iter()
        .filter(|(h, _)| h.is_some())
        .map(|(_, m)| m)
        .collect();
    assert_eq!(
        again,
        [
            Message::Fact(Fact::Pos { c: C2, value: LOC2 }),
            Message::Fact(Fact::Pos { c: C1, value: LOC3 }),
            Message::TaskAgain(task),
        ],
        "the latest of each variable, then the task"
    );
}

#[test]
fn a_frame_of_an_earlier_session_never_passes_on_serial_nor_on_can() {
    // `lab stale` in small: serial's frame check and a CAN frame's extended identifier are both
    // bound to the session key, so a restart under a random other number refuses every frame
    // recorded before it (by the 3-bit tag alone, one in eight would pass).
    use lab::stale::{accepted, Draw};
    use rae_host::faults::harness::{CanWire, SerialWire};
    assert_eq!(accepted::<SerialWire>(20_000, Draw::Random, 3), 0);
    assert_eq!(accepted::<CanWire>(20_000, Draw::Random, 3), 0);
    assert_eq!(accepted::<CanWire>(20_000, Draw::Next, 3), 0);
}
