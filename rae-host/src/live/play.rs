//! The platform and the live view over one connection: a board has one UART, and QEMU's serial
//! socket takes one connection, so the host that plays a scenario for an engine is also the one
//! that draws its trees. The engine's trace messages come on the link beside its own; a [`Tap`]
//! hands each to a [`LiveView`] on its way to the platform's end, which passes them by as not
//! its own. `platform --live` of a user's CLI ([`crate::tools`]) is [`platform_live_for`].

use super::LiveView;
use crate::connect::place::Where;
use crate::connect::port::{self, Carry, Options};
use crate::remote::{serve_free_scenario, serve_scenario, WireReport};
use crate::scenario::Scenario;
use rae_core::acting::sim::World;
use rae_core::wire::transport::{Dropped, Seen, Transport, Watch, Watched};
use rae_core::wire::{Message, WireDomain};
use std::io;
use std::time::{Duration, Instant};

/// How long the wire must be quiet after the run's end before the engine's last trace events
/// are taken as all in: it sends what its ring still holds once the end is agreed
/// (`Link::run_live`), a tick's budget a tick.
pub const DRAIN_QUIET: Duration = Duration::from_millis(200);

/// How long those last events are waited for at most.
pub const DRAIN_MAX: Duration = Duration::from_secs(2);

/// What draws a view: called with it at most every so often while new events come, and once at
/// the end.
pub type Draw<'a, D> = &'a mut dyn FnMut(&LiveView<D>);

/// What hands the trace messages a link receives to a live view on their way (a damaged frame
/// is told it too), and calls `draw` at most every `every` while new events come: the watch of
/// a [`Watched`] transport.
pub struct Tap<'a, D: WireDomain> {
    view: &'a mut LiveView<D>,
    draw: Draw<'a, D>,
    every: Duration,
    drawn: Instant,
    /// Events taken since the view was last drawn.
    dirty: bool,
}

impl<'a, D: WireDomain> Tap<'a, D> {
    /// Trace messages handed to `view`, drawn with `draw` at most every `every`.
    pub fn new(view: &'a mut LiveView<D>, draw: Draw<'a, D>, every: Duration) -> Self {
        Tap {
            view,
            draw,
            every,
            drawn: Instant::now() - every,
            dirty: false,
        }
    }
}

impl<D: WireDomain> Watch for Tap<'_, D> {
    /// A trace message received goes to the view.
    fn see(&mut self, seen: Seen<'_>) {
        match seen {
            // Trace messages are not bound to the session: they are never acknowledged.
            Seen::Received(Ok(bytes)) => {
                if let Ok((None, m @ Message::Trace(_))) = Message::<D>::decode_with(bytes) {
                    self.dirty |= self.view.message(&m);
                }
            }
            Seen::Received(Err(Dropped::Corrupt)) => self.view.damaged(),
            _ => {}
        }
        if self.dirty && self.drawn.elapsed() >= self.every {
            (self.draw)(self.view);
            self.drawn = Instant::now();
            self.dirty = false;
        }
    }
}

/// Reads what comes on `transport` until it has been quiet for [`DRAIN_QUIET`] (at most
/// [`DRAIN_MAX`]): the events an engine sends after the run's end.
pub fn drain<T: Transport>(transport: &mut T) {
    let (mut quiet, end) = (Instant::now(), Instant::now() + DRAIN_MAX);
    while quiet.elapsed() < DRAIN_QUIET && Instant::now() < end {
        match transport.receive() {
            Some(_) => quiet = Instant::now(),
            None => std::thread::sleep(Duration::from_millis(1)),
        }
    }
}

/// Plays `scenario` for the engine at the other end of `transport` (in real time when `free`,
/// else in lockstep) while its trace events build `view`, drawn with `draw` at most every
/// `every` and once at the end; after the run, the events the engine still sends are read too.
/// Returns what crossed the wire, as [`serve_free_scenario`] and [`serve_scenario`] do.
pub fn play<D: WireDomain, W: World<D> + Clone, T: Transport>(
    mut transport: T,
    scenario: &Scenario<D, W>,
    free: bool,
    view: &mut LiveView<D>,
    every: Duration,
    draw: Draw<'_, D>,
) -> io::Result<WireReport> {
    let mut watched = Watched::new(&mut transport, Tap::new(&mut *view, &mut *draw, every));
    let report = if free {
        serve_free_scenario(&mut watched, scenario, 1000)
    } else {
        serve_scenario(&mut watched, scenario, 500)
    };
    drain(&mut watched);
    draw(view);
    report
}

/// [`play`] for the engine at `place`: plays `scenario` as its platform and builds `view` from
/// its trace events, over the one connection.
pub fn platform_live_for<D: WireDomain, W: World<D> + Clone>(
    place: &Where,
    scenario: &Scenario<D, W>,
    options: &Options,
    free: bool,
    view: &mut LiveView<D>,
    every: Duration,
    draw: Draw<'_, D>,
) -> io::Result<WireReport> {
    struct Play<'a, 'd, D: WireDomain, W> {
        scenario: &'a Scenario<D, W>,
        free: bool,
        view: &'a mut LiveView<D>,
        every: Duration,
        draw: Draw<'d, D>,
    }
    impl<D: WireDomain, W: World<D> + Clone> Carry for Play<'_, '_, D, W> {
        type Output = io::Result<WireReport>;
        fn carry<T: Transport>(self, transport: T) -> Self::Output {
            let Play {
                scenario,
                free,
                view,
                every,
                draw,
            } = self;
            play(transport, scenario, free, view, every, draw)
        }
    }
    port::open(place, options)?.0.carry(Play {
        scenario,
        free,
        view,
        every,
        draw,
    })
}
