//! The host plays a domain's simulated world for an engine that runs elsewhere (the firmware
//! under QEMU, or a thread in a test), in lockstep, through the core's platform-side
//! [`Endpoint`].
//!
//! Each step: the host sends the inputs due at this tick (new tasks, command statuses, facts) and
//! a `Sync`; the engine takes one step and answers with its triggers, its outcomes and a `Sync`.
//! So the run is the same, tick for tick, as the in-process one, and [`wire_lines`] of both can
//! be compared.

#[cfg(feature = "domains")]
use domains::fetch::sim::Scenario;
#[cfg(feature = "domains")]
use domains::fetch::Domain as Fetch;
use rae_core::acting::sim::World;
use rae_core::acting::sim::{Script, Sim};
use rae_core::wire::endpoint::{Endpoint, Event};
use rae_core::wire::{Dropped, Message, Transport, WireDomain};
use rae_core::{CommandId, Domain, ErrorKind, Input, Platform, Reason, Status};
use std::io::{self, Read, Write};
use std::time::{Duration, Instant};

/// An `embedded-io` view of a std stream that was set non-blocking.
pub struct StdIo<S> {
    stream: S,
    pending: Option<u8>,
}

impl<S> StdIo<S> {
    /// Wraps `stream`, which must already be non-blocking.
    pub fn new(stream: S) -> Self {
        StdIo {
            stream,
            pending: None,
        }
    }
}

impl<S> embedded_io::ErrorType for StdIo<S> {
    type Error = embedded_io::ErrorKind;
}

impl<S: Read> embedded_io::ReadReady for StdIo<S> {
    fn read_ready(&mut self) -> Result<bool, Self::Error> {
        if self.pending.is_some() {
            return Ok(true);
        }
        let mut b = [0u8; 1];
        match self.stream.read(&mut b) {
            Ok(1) => {
                self.pending = Some(b[0]);
                Ok(true)
            }
            Ok(_) => Err(embedded_io::ErrorKind::BrokenPipe),
            Err(e) if e.kind() == io::ErrorKind::WouldBlock => Ok(false),
            Err(_) => Err(embedded_io::ErrorKind::Other),
        }
    }
}

impl<S: Read> embedded_io::Read for StdIo<S> {
    fn read(&mut self, buf: &mut [u8]) -> Result<usize, Self::Error> {
        if buf.is_empty() {
            return Ok(0);
        }
        loop {
            if let Some(b) = self.pending.take() {
                buf[0] = b;
                return Ok(1);
            }
            if !embedded_io::ReadReady::read_ready(self)? {
                std::thread::yield_now();
            }
        }
    }
}

impl<S: Write> embedded_io::Write for StdIo<S> {
    fn write(&mut self, buf: &[u8]) -> Result<usize, Self::Error> {
        loop {
            match self.stream.write(buf) {
                Ok(n) => return Ok(n),
                Err(e) if e.kind() == io::ErrorKind::WouldBlock => std::thread::yield_now(),
                Err(_) => return Err(embedded_io::ErrorKind::Other),
            }
        }
    }
    fn flush(&mut self) -> Result<(), Self::Error> {
        self.stream
            .flush()
            .map_err(|_| embedded_io::ErrorKind::Other)
    }
}

/// The shortest time between two sendings of the same frame by the host's end of a
/// free-running run ([`Paced`]): five of the engine's ticks, so a frame lost on the way still
/// goes again ten times within the firmware's command timeout (50 ticks) and twenty within its
/// silence (100).
pub const PACE: Duration = Duration::from_millis(50);

/// A transport that says no frame again within [`PACE`] of saying it, so that what the host
/// says again cannot outrun a slow line. The platform's end says its window again at every
/// acknowledgement that does not move it on, and the engine acknowledges every repeat it
/// reads: on a line slower than that (QEMU's UART takes a byte per turn of its main loop, a few
/// bytes a millisecond on a loaded machine, and its socket holds whatever it has not taken),
/// each repeat read brought the window again behind it, the queue grew by the second, and a
/// command's status waited in it past the firmware's command timeout. A frame said again is the
/// same bytes (a sequenced one has its number), so one still on its way says all it would.
pub struct Paced<T> {
    inner: T,
    /// The frames said within the last [`PACE`], and when.
    said: Vec<(Vec<u8>, Instant)>,
}

impl<T> Paced<T> {
    /// Paces what is said over `inner`.
    pub fn new(inner: T) -> Self {
        Paced {
            inner,
            said: Vec::new(),
        }
    }
}

impl<T: Transport> Transport for Paced<T> {
    const MAX_MESSAGE: usize = T::MAX_MESSAGE;

    fn send(&mut self, message: &[u8]) -> Result<(), ErrorKind> {
        self.paced(message, |t, m| t.send(m))
    }

    fn receive(&mut self) -> Option<Result<&[u8], Dropped>> {
        self.inner.receive()
    }

    fn bind(&mut self, key: u16) {
        self.inner.bind(key);
    }

    fn send_bound(&mut self, message: &[u8]) -> Result<(), ErrorKind> {
        self.paced(message, |t, m| t.send_bound(m))
    }

    fn bound(&self) -> bool {
        self.inner.bound()
    }
}

impl<T: Transport> Paced<T> {
    /// Sends `message` through `send` unless the same bytes went out within [`PACE`].
    fn paced(
        &mut self,
        message: &[u8],
        send: impl FnOnce(&mut T, &[u8]) -> Result<(), ErrorKind>,
    ) -> Result<(), ErrorKind> {
        let now = Instant::now();
        self.said.retain(|(_, at)| now.duration_since(*at) < PACE);
        if self.said.iter().any(|(m, _)| m == message) {
            return Ok(());
        }
        send(&mut self.inner, message)?;
        self.said.push((message.to_vec(), now));
        Ok(())
    }
}

/// How long the host waits for the engine's answer before it says its hello or `Sync` again.
const RESEND: Duration = Duration::from_millis(250);

/// The host's tick while it waits: its window is sent again after one unanswered tick, and
/// it acknowledges what it has (asking for what is missing).
const TICK: Duration = Duration::from_millis(50);

/// What the host says again while it waits for the engine.
#[derive(Clone, Copy)]
enum Again {
    Hello,
    Sync(u32),
    End,
}

/// How long the host waits for the engine's answer to the end of a run; it also stops
/// waiting after [`GONE`] without a frame (an engine that answered and exited, its answer lost).
const END_WAIT: Duration = Duration::from_secs(5);

/// Silence after which an engine that was told the run is over is taken as gone: a live
/// engine sends a heartbeat every tick.
const GONE: Duration = Duration::from_secs(1);

/// One wait for the engine, with a deadline. What is said again and the host's ticks keep
/// their own time across the events that come meanwhile: a heartbeat is an event, and a wait
/// that started its timers over at each one would never say anything again (a lost end of
/// the run was waited for by the minute).
struct Wait {
    deadline: Instant,
    again: Again,
    said: Instant,
    ticked: Instant,
    /// With [`Wait::or_gone`]: the longest wait for one event (a live engine's heartbeat is
    /// one).
    gone: Option<Duration>,
}

impl Wait {
    /// A wait of at most `timeout`, saying `again` every [`RESEND`] without its answer.
    fn new(timeout: Duration, again: Again) -> Self {
        let now = Instant::now();
        Wait {
            deadline: now + timeout,
            again,
            said: now,
            ticked: now,
            gone: None,
        }
    }

    /// The wait, ending early after `silence` without an event.
    fn or_gone(mut self, silence: Duration) -> Self {
        self.gone = Some(silence);
        self
    }

    /// The next event from the engine.
    fn next<D: WireDomain, T: Transport, P: Platform<D>>(
        &mut self,
        end: &mut Endpoint<D, T, P>,
    ) -> io::Result<Event<D>> {
        let heard = Instant::now();
        loop {
            if let Some(event) = end.receive() {
                return Ok(event);
            }
            let now = Instant::now();
            if now > self.deadline || self.gone.is_some_and(|g| now - heard > g) {
                return Err(io::Error::new(
                    io::ErrorKind::TimedOut,
                    "the engine went quiet",
                ));
            }
            if now - self.ticked > TICK {
                sent(end.tick(1))?;
                self.ticked = now;
            }
            if now - self.said > RESEND {
                sent(match self.again {
                    Again::Hello => end.hello(),
                    Again::Sync(step) => end.sync(step),
                    Again::End => end.end(),
                })?;
                self.said = now;
            }
            std::thread::sleep(Duration::from_micros(100));
        }
    }
}

/// Tells the engine the run is over, again until it answers, it is gone or [`END_WAIT`] has
/// passed: the outcomes are all in by then, so a lost answer does not change the run.
fn say_end<D: WireDomain, T: Transport, P: Platform<D>>(
    end: &mut Endpoint<D, T, P>,
) -> io::Result<()> {
    sent(end.end())?;
    let mut wait = Wait::new(END_WAIT, Again::End).or_gone(GONE);
    while let Ok(event) = wait.next(end) {
        if matches!(event, Event::End) {
            break;
        }
    }
    Ok(())
}

/// A send's failure (the link's window full, the transport broken) as an `io::Error`.
pub fn sent(r: Result<(), rae_core::ErrorKind>) -> io::Result<()> {
    r.map_err(|e| io::Error::other(format!("send: {e}")))
}

/// Ticks a command whose domain declares no timeout may run before the engine fails it, as in
/// the firmware.
pub const COMMAND_TIMEOUT: u32 = 50;

/// A session number for this run of the host: the clock's low bits, so a host started again
/// is seen as a new session.
pub fn fresh_session() -> rae_core::wire::session::Incarnation {
    // Quarter seconds: a host started again later has a later number (for 2 hours at least;
    // past that the engine takes it once it has lost the old host, within its liveness bound).
    let quarters = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(1, |d| d.as_millis() / 250);
    (quarters as u16).max(1)
}

/// What a remote run showed on the wire.
#[derive(Debug, Default)]
pub struct WireReport {
    /// `(tick, line)` for each trigger and each outcome, as [`wire_lines`] writes them.
    pub lines: Vec<(u32, String)>,
    /// Steps the engine took.
    pub steps: u32,
    /// For each outcome line of a task whose command failed, why the latest one did, as the
    /// engine said.
    pub why: Vec<(String, Reason)>,
    /// For each time the engine was seen to start a new session (it restarted, or the ends lost
    /// each other), how many of [`WireReport::lines`] came before: the lines from one to the
    /// next are one engine session's.
    pub restarts: Vec<usize>,
}

/// Opens the session with the engine: hello, again until the engine's hello comes, for at most
/// `timeout`. An engine whose hello names another domain's hash is an error that says so.
pub fn open<D: WireDomain, T: Transport, P: Platform<D>>(
    end: &mut Endpoint<D, T, P>,
    timeout: Duration,
) -> io::Result<()> {
    sent(end.hello())?;
    // What comes before the engine's hello (a heartbeat of a session it still remembers, a
    // message resent after a loss) is not an answer: wait on, within the timeout.
    let mut wait = Wait::new(timeout, Again::Hello);
    loop {
        match wait.next(end)? {
            Event::Hello(hash) if hash == <D as Domain>::HASH => return Ok(()),
            Event::Hello(hash) => {
                return Err(io::Error::other(format!(
                    "engine runs another domain (hash {hash:#x})"
                )))
            }
            _ => {}
        }
    }
}

/// The platform's end for `scenario` over `transport`, its session open (within `timeout`)
/// and the facts known at the start sent.
pub fn start<'a, D: WireDomain, W: World<D> + Clone, T: Transport>(
    transport: T,
    scenario: &'a crate::scenario::Scenario<D, W>,
    timeout: Duration,
) -> io::Result<Endpoint<D, T, Sim<'a, D, W>>> {
    let sim: Sim<'_, D, W> = Sim::new(scenario.world.clone(), scenario.script())
        .map_err(|e| io::Error::other(format!("{e:?}")))?;
    let mut end = Endpoint::new(transport, sim).with_session(fresh_session());
    open(&mut end, timeout)?;
    sent(end.hello())?;
    for f in scenario.known {
        sent(end.send(&Message::Fact(f.clone())))?;
    }
    Ok(end)
}

#[cfg(feature = "domains")]
/// Plays the fetch `scenario` for the engine at the other end of `transport`, in lockstep,
/// for at most `max_ticks` ([`serve_scenario`]).
pub fn serve<T: Transport>(
    transport: T,
    scenario: &Scenario,
    max_ticks: u32,
) -> io::Result<WireReport> {
    serve_scenario(transport, &crate::scenario::fetch(scenario), max_ticks)
}

/// Plays `scenario` of any domain for the engine at the other end of `transport`, in
/// lockstep: the host says each tick and waits for the engine's step, for at most `max_ticks`.
pub fn serve_scenario<D: WireDomain, W: World<D> + Clone, T: Transport>(
    transport: T,
    scenario: &crate::scenario::Scenario<D, W>,
    max_ticks: u32,
) -> io::Result<WireReport> {
    let timeout = Duration::from_secs(20);
    let mut end = start(transport, scenario, timeout)?;
    let mut report = WireReport::default();
    for tick in 0..=max_ticks {
        sent(end.forward())?;
        sent(end.sync(tick))?;
        let mut wait = Wait::new(timeout, Again::Sync(tick));
        loop {
            match wait.next(&mut end)? {
                Event::Sync { step } if step == tick => break,
                event => record(&mut report, tick, event),
            }
        }
        report.steps += 1;
        let sim = end.platform();
        let (ok, failed) = sim.outcomes();
        if sim.is_finished() && (ok + failed) as usize == scenario.script.tasks.len() {
            say_end(&mut end)?;
            return Ok(report);
        }
        sim.tick();
    }
    Err(io::Error::other("the scenario did not finish in time"))
}

/// The host's tick in a free-running run.
pub const FREE_TICK: Duration = Duration::from_millis(10);

/// A free-running engine's clock on the host: a tick every [`FREE_TICK`] of the wall clock, as
/// a board's timer ticks (for an engine run on a thread: a test's, or a simulated board's).
pub struct WallClock(Instant);

impl WallClock {
    /// A clock whose first tick is [`FREE_TICK`] from now.
    pub fn new() -> Self {
        WallClock(Instant::now())
    }
}

impl Default for WallClock {
    fn default() -> Self {
        Self::new()
    }
}

impl rae_core::wire::free::Clock for WallClock {
    fn tick(&mut self) -> bool {
        let due = self.0.elapsed() >= FREE_TICK;
        if due {
            self.0 += FREE_TICK;
        }
        due
    }
}

#[cfg(feature = "domains")]
/// Plays the fetch `scenario` for a free-running engine at the other end of `transport`
/// ([`serve_free_scenario`]).
pub fn serve_free<T: Transport>(
    transport: T,
    scenario: &Scenario,
    max_ticks: u32,
) -> io::Result<WireReport> {
    serve_free_scenario(transport, &crate::scenario::fetch(scenario), max_ticks)
}

/// Plays `scenario` of any domain for a free-running engine at the other end of `transport`,
/// one simulator tick every [`FREE_TICK`], for at most `max_ticks`: the inputs due go out as
/// they come, and the engine's triggers and outcomes are answered when they arrive; nothing is
/// said again within [`PACE`] ([`Paced`]). Lines carry the host's ticks, which are not the
/// engine's: compare them with [`same_actions`].
pub fn serve_free_scenario<D: WireDomain, W: World<D> + Clone, T: Transport>(
    transport: T,
    scenario: &crate::scenario::Scenario<D, W>,
    max_ticks: u32,
) -> io::Result<WireReport> {
    let end = start(Paced::new(transport), scenario, Duration::from_secs(20))?;
    play_free_with(end, scenario.script.tasks.len(), max_ticks, &mut |_| Ok(()))
}

/// The free-running play for any domain, its session open: one simulator tick every
/// [`FREE_TICK`], the inputs due sent, the engine's events recorded as they arrive, until the
/// simulator has finished and heard the outcomes of its `tasks` tasks (then the end is said until
/// answered) or `max_ticks` pass.
pub fn play_free<D: WireDomain, T: Transport, W: World<D>>(
    end: Endpoint<D, T, Sim<'_, D, W>>,
    tasks: usize,
    max_ticks: u32,
) -> io::Result<WireReport> {
    play_free_with(end, tasks, max_ticks, &mut |_| Ok(()))
}

/// [`play_free`], calling `each` with the host's tick at the start of every tick (a run that
/// resets the engine at a tick of its choosing). A restart of the engine does not end the
/// run: the endpoint recovers by itself (the old session's commands cancelled, every fact told
/// so far told again, the latest of each state variable, then the open tasks asked again:
/// [`Endpoint`]). The run goes on until the outcomes are in or `max_ticks` pass.
pub fn play_free_with<D: WireDomain, T: Transport, W: World<D>>(
    mut end: Endpoint<D, T, Sim<'_, D, W>>,
    tasks: usize,
    max_ticks: u32,
    each: &mut dyn FnMut(u32) -> io::Result<()>,
) -> io::Result<WireReport> {
    let mut report = WireReport::default();
    let mut restarts = end.restarts();
    // The commands whose end (a final status) has been sent: a cancellation of one of them
    // crossed it on the wire.
    let mut ended: Vec<CommandId> = Vec::new();
    for tick in 0..=max_ticks {
        each(tick)?;
        let due = Instant::now() + FREE_TICK;
        forward(&mut end, &mut ended)?;
        while Instant::now() < due {
            let event = end.receive();
            if end.restarts() != restarts {
                restarts = end.restarts();
                report.restarts.push(report.lines.len());
            }
            match event {
                Some(Event::Cancel { id }) if ended.contains(&id) => {
                    report.lines.push((tick, format!("cancel {id}{CROSSED}")))
                }
                Some(event) => {
                    if let Event::Trigger { id, .. } = &event {
                        // An id used again is a new command.
                        ended.retain(|e| e != id);
                    }
                    record(&mut report, tick, event)
                }
                None => std::thread::sleep(Duration::from_micros(200)),
            }
        }
        sent(end.tick(2))?;
        if end.restarts() != restarts {
            restarts = end.restarts();
            report.restarts.push(report.lines.len());
        }
        report.steps += 1;
        let settled = end.session().is_settled();
        let sim = end.platform();
        let (ok, failed) = sim.outcomes();
        if settled && sim.is_finished() && (ok + failed) as usize == tasks {
            say_end(&mut end)?;
            return Ok(report);
        }
        sim.tick();
    }
    Err(io::Error::other("the scenario did not finish in time"))
}

/// What a cancellation's line ends with when the engine cancelled a command whose end the host
/// had already sent: the two crossed on the wire. The engine decided on what it had heard so
/// far, which a free-running engine may hear a step apart (a command's facts in one step, its
/// status the next: a goal that then holds cancels the command that made it hold), where the
/// in-process run hears them at once and has nothing left to cancel.
pub const CROSSED: &str = " (after its end)";

/// Whether a wire line is one of the engine's commands: a trigger or a cancellation.
pub fn is_command(line: &str) -> bool {
    line.starts_with("trigger ") || line.starts_with("cancel ")
}

/// Whether the commands a free-running run gave, `remote`, are the in-process run's, `local`,
/// in the same order. A cancellation that crossed its command's end ([`CROSSED`]) stands for
/// the same cancellation in `local` if that comes next (the in-process run cancelled the command
/// too, before its end), or for none (it heard the end with the rest and had nothing to cancel).
pub fn same_commands_in_order(remote: &[String], local: &[String]) -> bool {
    let mut local = local.iter().peekable();
    for r in remote {
        if let Some(cancel) = r.strip_suffix(CROSSED) {
            local.next_if(|l| *l == cancel);
        } else if local.next() != Some(r) {
            return false;
        }
    }
    local.next().is_none()
}

/// Sends the engine the inputs the platform has ready ([`Endpoint::forward_with`]), noting in
/// `ended` the commands whose final status went out.
fn forward<D: WireDomain, T: Transport, W: World<D>>(
    end: &mut Endpoint<D, T, Sim<'_, D, W>>,
    ended: &mut Vec<CommandId>,
) -> io::Result<()> {
    sent(end.forward_with(|input| match input {
        Input::Status(id, status) if *status != Status::Running && !ended.contains(id) => {
            ended.push(*id);
        }
        _ => {}
    }))
}

fn record<D: WireDomain>(report: &mut WireReport, tick: u32, event: Event<D>) {
    match event {
        Event::Cancel { id } => report.lines.push((tick, format!("cancel {id}"))),
        Event::Trigger { id, command } => {
            report.lines.push((tick, format!("trigger {command} {id}")))
        }
        Event::Outcome { task, outcome, why } => {
            let line = format!("{outcome} {task}");
            if let Some(why) = why {
                report.why.push((line.clone(), why));
            }
            report.lines.push((tick, line))
        }
        _ => {}
    }
}

#[cfg(feature = "domains")]
/// Whether a free-running run did what the in-process run did, timing aside: the same
/// outcomes, and the same commands in the same order. Where time decides what the engine sees
/// the commands are compared less: with several tasks on the agenda their commands interleave
/// as time falls (the same commands, ids aside, in any order); with facts or controls told at
/// a tick, what the engine had done by then differs (the outcomes alone); a cancellation that
/// crossed its command's end on the wire ([`CROSSED`]) may stand for one the in-process run
/// gave or for none ([`same_commands_in_order`]).
pub fn same_commands_and_outcomes(
    remote: &[(u32, String)],
    local: &[(u32, String)],
    scenario: &Scenario,
) -> bool {
    same_actions(remote, local, &scenario.script())
}

/// `same_commands_and_outcomes` (of a fetch scenario) for a scenario of any domain, given its
/// script.
pub fn same_actions<D: Domain>(
    remote: &[(u32, String)],
    local: &[(u32, String)],
    script: &Script<'_, D>,
) -> bool {
    let part = |l: &[(u32, String)], commands: bool| {
        l.iter()
            .filter(|(_, s)| is_command(s) == commands)
            .map(|(_, s)| s.clone())
            .collect::<Vec<_>>()
    };
    let sorted = |mut v: Vec<String>| {
        v.sort();
        v
    };
    if sorted(part(remote, false)) != sorted(part(local, false)) {
        return false;
    }
    if !script.facts.is_empty() || !script.controls.is_empty() {
        return true;
    }
    let (a, b) = (part(remote, true), part(local, true));
    if script.tasks.len() == 1 {
        return same_commands_in_order(&a, &b);
    }
    let unnumbered = |v: Vec<String>| {
        sorted(
            v.into_iter()
                .map(|s| {
                    s.rsplit_once(" #")
                        .map_or(s.clone(), |(c, _)| c.to_string())
                })
                .collect(),
        )
    };
    let (crossed, given): (Vec<_>, Vec<_>) = a.into_iter().partition(|s| s.ends_with(CROSSED));
    // The same commands, ids aside, but for cancellations the crossed ones may stand for.
    let mut left = unnumbered(b);
    for c in unnumbered(given) {
        match left.iter().position(|l| *l == c) {
            Some(k) => {
                left.remove(k);
            }
            None => return false,
        }
    }
    left.len() <= crossed.len() && left.iter().all(|l| l == "cancel")
}

#[cfg(feature = "domains")]
/// Runs the fetch engine free-running on its own thread over `engine` (a tick every
/// [`FREE_TICK`] of its own clock) while the host plays `scenario` over `host`; what the host
/// saw, and the in-process run's lines.
pub fn free_and_local<E, H>(
    engine: E,
    host: H,
    scenario: &Scenario,
) -> (WireReport, Vec<(u32, String)>)
where
    E: Transport + Send + 'static,
    H: Transport,
{
    let thread = std::thread::spawn(move || {
        let mut rae: rae_core::Rae<Fetch, 4, 16> =
            rae_core::Rae::with_default_timeout(Default::default(), COMMAND_TIMEOUT);
        let mut link: rae_core::wire::link::Link<Fetch, E, 32> =
            rae_core::wire::link::Link::new(engine)
                .with_retransmit(2)
                .with_silence(200);
        link.run_free(&mut rae, &mut (), &mut WallClock::new())
    });
    let report = serve_free(host, scenario, 500).expect("the host plays the scenario to its end");
    thread.join().expect("the engine thread ends");
    let local = crate::run::fetch(scenario, 200);
    (report, wire_lines(local.recorder.stamped()))
}

/// The lines of an in-process log that cross the wire, with their ticks and without stack
/// names: triggers, cancellations and outcomes.
pub fn wire_lines(log: &[(u32, String)]) -> Vec<(u32, String)> {
    log.iter()
        .filter_map(|(t, l)| {
            let l = match l.split_once(' ') {
                Some((s, rest))
                    if s.starts_with('s') && s[1..].chars().all(|c| c.is_ascii_digit()) =>
                {
                    rest
                }
                _ => l.as_str(),
            };
            let keep = l.starts_with("trigger ")
                || l.starts_with("cancel ")
                || l.starts_with("accomplished ")
                || l.starts_with("cancelled ")
                || l.starts_with("deadline missed ")
                || l.starts_with("failed to ");
            keep.then(|| (*t, l.to_string()))
        })
        .collect()
}

#[cfg(feature = "domains")]
/// Runs the fetch engine on its own thread over `engine` while the host plays `scenario` over
/// `host`: the two ends of one wire. Returns the engine's steps and what the host saw.
pub fn lockstep_pair<E, H>(engine: E, host: H, scenario: &Scenario) -> (u32, WireReport)
where
    E: Transport + Send + 'static,
    H: Transport,
{
    let thread = std::thread::spawn(move || {
        let mut rae: rae_core::Rae<Fetch, 4, 16> =
            rae_core::Rae::with_default_timeout(Default::default(), COMMAND_TIMEOUT);
        let mut link: rae_core::wire::link::Link<Fetch, E, 32> =
            rae_core::wire::link::Link::new(engine);
        link.run_lockstep(&mut rae, &mut ())
    });
    let report = serve(host, scenario, 200).expect("the host plays the scenario to its end");
    let steps = thread.join().expect("the engine thread ends");
    (steps, report)
}

#[cfg(feature = "domains")]
/// A lockstep run over `engine`/`host` ([`lockstep_pair`]) beside the in-process run of the
/// same scenario: what crossed the wire, and what the in-process run says should have.
pub fn remote_and_local<E, H>(
    engine: E,
    host: H,
    scenario: &Scenario,
) -> (WireReport, Vec<(u32, String)>)
where
    E: Transport + Send + 'static,
    H: Transport,
{
    let (steps, remote) = lockstep_pair(engine, host, scenario);
    assert_eq!(steps, remote.steps, "both ends count the same steps");
    let local = crate::run::fetch(scenario, 200);
    (remote, wire_lines(local.recorder.stamped()))
}

#[cfg(test)]
mod tests {
    use super::*;
    use domains::fetch::sim::{EMERGENCY, GOAL_SEARCH, SENSOR_FAILURE};
    use std::cell::Cell;
    use std::rc::Rc;

    /// An engine that beats every [`FREE_TICK`] and answers the end of the run only when told
    /// it a second time (the first was lost); how often it was told.
    struct Beating {
        ends: Rc<Cell<u32>>,
        key: u16,
        answered: bool,
        beat: Instant,
        buf: [u8; 32],
    }

    impl Transport for Beating {
        const MAX_MESSAGE: usize = 32;

        fn send(&mut self, bytes: &[u8]) -> Result<(), rae_core::ErrorKind> {
            if let Ok(Message::<Fetch>::End { key }) = Message::decode(bytes) {
                // Answered with the session's key, as an engine in the session would.
                self.key = key;
                self.ends.set(self.ends.get() + 1);
            }
            Ok(())
        }

        fn receive(&mut self) -> Option<Result<&[u8], Dropped>> {
            let m: Message<Fetch> = if self.ends.get() >= 2 && !self.answered {
                self.answered = true;
                Message::End { key: self.key }
            } else if self.beat.elapsed() >= FREE_TICK {
                self.beat = Instant::now();
                Message::Heartbeat { seq: 0 }
            } else {
                return None;
            };
            let n = m.encode(&mut self.buf).ok()?;
            Some(Ok(&self.buf[..n]))
        }
    }

    #[test]
    fn a_lost_end_of_the_run_is_said_again_while_the_engine_beats() {
        let ends = Rc::new(Cell::new(0));
        let engine = Beating {
            ends: ends.clone(),
            key: 0,
            answered: false,
            beat: Instant::now(),
            buf: [0; 32],
        };
        let s = &SENSOR_FAILURE;
        let sim: Sim<'_, Fetch, domains::fetch::sim::FetchWorld> =
            Sim::new(s.world(), s.script()).unwrap();
        let mut end = Endpoint::new(engine, sim);
        say_end(&mut end).unwrap();
        // Said again while heartbeats came, and no more once answered (a wait that went on
        // to its end would have said it every resend).
        assert_eq!(ends.get(), 2);
    }

    fn lines(v: &[&str]) -> Vec<(u32, String)> {
        v.iter().map(|l| (0, l.to_string())).collect()
    }

    /// goal-search as the firmware ran it on a loaded machine: pos(c2) heard a step before
    /// perceive(loc2)'s end, so the goal held and the perceive was cancelled after its end had
    /// been sent.
    const GOAL_SEARCH_CROSSED: &[&str] = &[
        "trigger move_to(r1, loc1) #0",
        "trigger perceive(loc1) #1",
        "trigger move_to(r1, loc2) #2",
        "trigger perceive(loc2) #3",
        "cancel #3 (after its end)",
        "trigger take(r1, c2, loc2) #4",
        "accomplished fetch_by_goal(r1, c2)",
    ];

    #[test]
    fn a_cancellation_that_crossed_its_commands_end_is_not_a_different_command() {
        let local = wire_lines(crate::run::fetch(&GOAL_SEARCH, 200).recorder.stamped());
        assert!(!local.iter().any(|(_, l)| l.starts_with("cancel ")));
        let crossed = lines(GOAL_SEARCH_CROSSED);
        assert!(same_commands_and_outcomes(&crossed, &local, &GOAL_SEARCH));
        // The same cancellation of a command the host had not ended is one the in-process
        // run did not give.
        let given: Vec<_> = crossed
            .iter()
            .map(|(t, l)| (*t, l.replace(CROSSED, "")))
            .collect();
        assert!(!same_commands_and_outcomes(&given, &local, &GOAL_SEARCH));
        // Nor does a crossed one excuse any other command.
        let mut other = crossed.clone();
        other[5].1 = "trigger take(r1, c2, loc3) #4".into();
        assert!(!same_commands_and_outcomes(&other, &local, &GOAL_SEARCH));
    }

    #[test]
    fn a_crossed_cancellation_stands_for_the_same_one_or_for_none() {
        let v = |l: &[&str]| l.iter().map(|s| s.to_string()).collect::<Vec<_>>();
        let remote = v(&["trigger a #0", "cancel #0 (after its end)", "trigger b #1"]);
        assert!(same_commands_in_order(
            &remote,
            &v(&["trigger a #0", "trigger b #1"])
        ));
        assert!(same_commands_in_order(
            &remote,
            &v(&["trigger a #0", "cancel #0", "trigger b #1"])
        ));
        // Not for another command's cancellation, nor does it take one's place.
        assert!(!same_commands_in_order(
            &remote,
            &v(&["trigger a #0", "cancel #1", "trigger b #1"])
        ));
        assert!(!same_commands_in_order(
            &v(&["trigger a #0", "trigger b #1"]),
            &v(&["trigger a #0", "cancel #0", "trigger b #1"])
        ));
        assert!(!same_commands_in_order(&remote, &v(&["trigger a #0"])));
    }

    #[test]
    fn with_several_tasks_a_crossed_cancellation_may_stand_for_one_and_no_more() {
        let local = wire_lines(crate::run::fetch(&EMERGENCY, 200).recorder.stamped());
        assert!(same_commands_and_outcomes(&local, &local, &EMERGENCY));
        let mut crossed = local.clone();
        crossed.insert(1, (0, "cancel #0 (after its end)".into()));
        assert!(same_commands_and_outcomes(&crossed, &local, &EMERGENCY));
        let mut given = local.clone();
        given.insert(1, (0, "cancel #0".into()));
        assert!(!same_commands_and_outcomes(&given, &local, &EMERGENCY));
        let mut missing = crossed.clone();
        missing.retain(|(_, l)| !l.starts_with("trigger take"));
        assert!(!same_commands_and_outcomes(&missing, &local, &EMERGENCY));
    }

    /// A transport that keeps what it is asked to send.
    #[derive(Default)]
    struct Kept(Vec<Vec<u8>>);

    impl Transport for Kept {
        const MAX_MESSAGE: usize = 32;

        fn send(&mut self, bytes: &[u8]) -> Result<(), rae_core::ErrorKind> {
            self.0.push(bytes.to_vec());
            Ok(())
        }

        fn receive(&mut self) -> Option<Result<&[u8], Dropped>> {
            None
        }
    }

    #[test]
    fn a_frame_is_said_again_only_after_the_pace() {
        let mut paced = Paced::new(Kept::default());
        for _ in 0..5 {
            paced.send(b"window").unwrap();
            paced.send(b"ack 3").unwrap();
        }
        paced.send(b"ack 4").unwrap();
        assert_eq!(paced.inner.0, [&b"window"[..], b"ack 3", b"ack 4"]);
        std::thread::sleep(PACE);
        paced.send(b"window").unwrap();
        assert_eq!(paced.inner.0.len(), 4);
    }
}
