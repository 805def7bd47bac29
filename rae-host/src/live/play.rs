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
use rae_core::wire::transport::{Dropped, Transport};
use rae_core::wire::{Message, WireDomain};
use rae_core::ErrorKind;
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

/// A transport that hands the trace messages it receives to a live view on their way (a damaged
/// frame is told it too), and calls `draw` at most every `every` while new events come.
pub struct Tap<'a, D: WireDomain, T> {
    inner: &'a mut T,
    view: &'a mut LiveView<D>,
    draw: Draw<'a, D>,
    every: Duration,
    drawn: Instant,
    /// Events taken since the view was last drawn.
    dirty: bool,
}

impl<'a, D: WireDomain, T: Transport> Tap<'a, D, T> {
    /// `inner`, its trace messages handed to `view`, drawn with `draw` at most every `every`.
    pub fn new(
        inner: &'a mut T,
        view: &'a mut LiveView<D>,
        draw: Draw<'a, D>,
        every: Duration,
    ) -> Self {
        Tap {
            inner,
            view,
            draw,
            every,
            drawn: Instant::now() - every,
            dirty: false,
        }
    }

    /// Reads what comes until the wire has been quiet for [`DRAIN_QUIET`] (at most
    /// [`DRAIN_MAX`]): the events an engine sends after the run's end.
    pub fn drain(&mut self) {
        let (mut quiet, end) = (Instant::now(), Instant::now() + DRAIN_MAX);
        while quiet.elapsed() < DRAIN_QUIET && Instant::now() < end {
            match self.receive() {
                Some(_) => quiet = Instant::now(),
                None => std::thread::sleep(Duration::from_millis(1)),
            }
        }
    }
}

impl<D: WireDomain, T: Transport> Transport for Tap<'_, D, T> {
    const MAX_MESSAGE: usize = T::MAX_MESSAGE;

    fn send(&mut self, message: &[u8]) -> Result<(), ErrorKind> {
        self.inner.send(message)
    }

    fn bind(&mut self, key: u16) {
        self.inner.bind(key);
    }

    fn send_bound(&mut self, message: &[u8]) -> Result<(), ErrorKind> {
        self.inner.send_bound(message)
    }

    fn bound(&self) -> bool {
        self.inner.bound()
    }

    fn receive(&mut self) -> Option<Result<&[u8], Dropped>> {
        let got = self.inner.receive()?;
        match &got {
            // Trace messages are not bound to the session: they are never acknowledged.
            Ok(bytes) => {
                if let Ok((None, m @ Message::Trace(_))) = Message::<D>::decode_with(bytes) {
                    self.dirty |= self.view.message(&m);
                }
            }
            Err(Dropped::Corrupt) => self.view.damaged(),
            Err(_) => {}
        }
        if self.dirty && self.drawn.elapsed() >= self.every {
            (self.draw)(self.view);
            self.drawn = Instant::now();
            self.dirty = false;
        }
        Some(got)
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
    let tap = Tap::new(&mut transport, &mut *view, &mut *draw, every);
    let report = if free {
        serve_free_scenario(tap, scenario, 1000)
    } else {
        serve_scenario(tap, scenario, 500)
    };
    Tap::new(&mut transport, &mut *view, &mut *draw, every).drain();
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
