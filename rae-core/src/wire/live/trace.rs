//! The live trace: a [`Trace`] that encodes each event into a fixed ring of bytes, and sends what
//! the ring holds once a tick, within a [`Budget`].

use crate::acting::domain::Domain;
use crate::acting::platform::ErrorKind;
use crate::acting::trace::{Event, Trace};
use crate::wire::codec::WireDomain;
use crate::wire::live::event::{live_event, Live, LiveEvent, LiveEventOf, MAX_AFTER};
use crate::wire::message::Message;
use crate::wire::transport::{Transport, MAX_MESSAGE};
use heapless::Deque;

/// How much of the link a live trace may take a tick. A message larger than `bytes` is dropped
/// (and counted) rather than sent, so `bytes` should be at least the domain's largest message
/// ([`Message::MAX_SIZE`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Budget {
    /// The most events sent a tick.
    pub events: u16,
    /// The most bytes of encoded messages sent a tick (before framing).
    pub bytes: u16,
}

impl Budget {
    /// No limit beyond the ring's size.
    pub const UNLIMITED: Budget = Budget {
        events: u16::MAX,
        bytes: u16::MAX,
    };
}

/// What one [`LiveTrace::flush`] did.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Flushed {
    /// Events sent.
    pub events: u16,
    /// Bytes of encoded messages sent.
    pub bytes: u16,
    /// Events left in the ring for later ticks.
    pub waiting: u16,
}

/// A [`Trace`] that sends the engine's events over a link (see the
/// [module](crate::wire::live)): `RING` bytes of encoded messages wait to be sent, each behind
/// its length byte.
pub struct LiveTrace<D: Domain, const RING: usize = 64> {
    ring: Deque<u8, RING>,
    /// Events in the ring.
    queued: u16,
    budget: Budget,
    /// The clock, as the last [`Trace::tick`] said.
    now: u32,
    /// The tick of the last event put in the ring.
    last: u32,
    /// Events dropped since the last [`LiveEvent::Lost`] went into the ring.
    pending_lost: u16,
    /// Events dropped in all.
    dropped: u32,
    /// Events put in the ring in all.
    recorded: u32,
    /// The tick and what the budget has spent of it.
    spent: (u32, Flushed),
    _domain: core::marker::PhantomData<fn() -> D>,
}

impl<D: WireDomain, const RING: usize> Default for LiveTrace<D, RING> {
    fn default() -> Self {
        Self::new(Budget::UNLIMITED)
    }
}

impl<D: WireDomain, const RING: usize> LiveTrace<D, RING> {
    /// An empty trace that sends at most `budget` a tick.
    pub const fn new(budget: Budget) -> Self {
        const {
            assert!(
                Message::<D>::MAX_SIZE < 256 && RING > Message::<D>::MAX_SIZE,
                "the ring must hold the largest message and its length byte"
            )
        };
        LiveTrace {
            ring: Deque::new(),
            queued: 0,
            budget,
            now: 0,
            last: 0,
            pending_lost: 0,
            dropped: 0,
            recorded: 0,
            spent: (
                0,
                Flushed {
                    events: 0,
                    bytes: 0,
                    waiting: 0,
                },
            ),
            _domain: core::marker::PhantomData,
        }
    }

    /// Events dropped so far: the ring was full, or a send failed.
    pub fn dropped(&self) -> u32 {
        self.dropped
    }

    /// Events put in the ring so far (the stream's own `Tick` and `Lost` included).
    pub fn recorded(&self) -> u32 {
        self.recorded
    }

    /// Events waiting in the ring.
    pub fn waiting(&self) -> u16 {
        self.queued
    }

    /// Encodes `event` into `buf`, returning its length.
    fn encode(after: u8, event: LiveEventOf<D>, buf: &mut [u8]) -> Option<usize> {
        Message::<D>::Trace(Live { after, event }).encode(buf).ok()
    }

    /// Puts one encoded message in the ring (the caller made sure it has room).
    fn push(&mut self, bytes: &[u8]) {
        let _ = self.ring.push_back(bytes.len() as u8);
        for &b in bytes {
            let _ = self.ring.push_back(b);
        }
        self.queued = self.queued.saturating_add(1);
        self.recorded = self.recorded.wrapping_add(1);
    }

    /// Puts `event` in the ring with what must come before it (a long wait's `Tick`, the count
    /// of events dropped), or drops and counts it if they do not all fit. With no event, puts
    /// the count alone, if there is one and room for it.
    fn put(&mut self, event: Option<LiveEventOf<D>>) {
        let delta = self.now.wrapping_sub(self.last);
        let tick = (delta > u32::from(MAX_AFTER)).then_some(LiveEvent::Tick { now: self.now });
        let lost = (self.pending_lost > 0).then_some(LiveEvent::Lost {
            count: self.pending_lost,
        });
        let mut after = if tick.is_some() { 0 } else { delta as u8 };
        // The tick and the count are small: their own little buffers; the event gets one of the
        // largest message's size, and the ring takes all three or none.
        let (mut small, mut big) = ([[0u8; 8]; 2], [0u8; MAX_MESSAGE]);
        let mut lens = [0usize; 3];
        for (k, part) in [tick, lost].into_iter().enumerate() {
            if let (Some(part), Some(buf)) = (part, small.get_mut(k)) {
                match Self::encode(after, part, buf) {
                    Some(n) => lens[k] = n,
                    None => return self.lose(u16::from(event.is_some())),
                }
                after = 0;
            }
        }
        let has_event = event.is_some();
        if let Some(event) = event {
            match Self::encode(after, event, &mut big) {
                Some(n) => lens[2] = n,
                None => return self.lose(1),
            }
        }
        let need: usize = lens.iter().filter(|n| **n > 0).map(|n| n + 1).sum();
        if (!has_event && self.pending_lost == 0) || RING - self.ring.len() < need {
            return self.lose(u16::from(has_event));
        }
        for (k, buf) in [&small[0][..], &small[1][..], &big[..]]
            .into_iter()
            .enumerate()
        {
            if let Some(bytes) = lens
                .get(k)
                .and_then(|n| buf.get(..*n))
                .filter(|b| !b.is_empty())
            {
                self.push(bytes);
            }
        }
        self.pending_lost = 0;
        self.last = self.now;
    }

    fn lose(&mut self, count: u16) {
        self.pending_lost = self.pending_lost.saturating_add(count);
        self.dropped = self.dropped.saturating_add(u32::from(count));
    }

    /// Sends what the ring holds over `transport`, oldest first, as far as this tick's budget
    /// allows (several calls in one tick share it); the rest waits for the next tick. A send
    /// that fails drops its event, counted; nothing is ever sent twice.
    pub fn flush<T: Transport>(&mut self, transport: &mut T) -> Flushed {
        if self.spent.0 != self.now {
            self.spent = (self.now, Flushed::default());
        }
        let mut spent = self.spent.1;
        let mut buf = [0u8; MAX_MESSAGE];
        while let Some(&len) = self.ring.front() {
            let len = usize::from(len);
            let bytes = u16::try_from(len).unwrap_or(u16::MAX);
            let over = spent.bytes.saturating_add(bytes) > self.budget.bytes;
            if spent.events >= self.budget.events || (over && bytes <= self.budget.bytes) {
                break;
            }
            let _ = self.ring.pop_front();
            for slot in buf.iter_mut().take(len) {
                *slot = self.ring.pop_front().unwrap_or(0);
            }
            self.queued = self.queued.saturating_sub(1);
            // What no tick's budget could ever send is dropped, so the stream goes on.
            let sent = if bytes > self.budget.bytes {
                Err(ErrorKind::Busy)
            } else {
                transport.send(buf.get(..len).unwrap_or(&[]))
            };
            match sent {
                Ok(()) => {
                    spent.events += 1;
                    spent.bytes = spent.bytes.saturating_add(bytes);
                }
                Err(_) => self.lose(1),
            }
        }
        // Drops are told even when no event follows them.
        if self.pending_lost > 0 {
            self.put(None);
        }
        spent.waiting = self.queued;
        self.spent.1 = spent;
        spent
    }
}

impl<D: WireDomain, const RING: usize> Trace<D> for LiveTrace<D, RING> {
    fn record(&mut self, event: &Event<'_, D>) {
        if let Some(e) = live_event(event) {
            self.put(Some(e));
        }
    }

    fn tick(&mut self, now: u32) {
        self.now = now;
    }
}
