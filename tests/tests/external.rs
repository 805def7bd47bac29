//! Tasks declared `#[external]` are the only ones a peer may start or control over the wire;
//! a domain that declares none takes every one, as before.

use rae_core::wire::{link::Link, Peer};
use rae_core::wire::{Control, Dropped, Header, Message, Transport};
use rae_core::{Domain, ErrorKind, Input, Platform};
use std::collections::VecDeque;

#[rae_macros::domain]
mod guarded {
    state! {
        /// Robots.
        type Robot = { r1 };
        /// Locations.
        type Location = { loc1, loc2 };
        /// Where robot `r` is.
        loc(r: Robot) -> Location = loc1;
    }
    action! {
        /// Move `r` to `l`.
        move_to(r: Robot, l: Location);
    }
    task! {
        /// Go to `l`: the platform may ask for it.
        #[external]
        go(r: Robot, l: Location);
        /// One leg of going, for the methods only.
        leg(r: Robot, l: Location);
    }
    method! {
        /// One leg.
        m_go(r: Robot, l: Location) for go(r, l) {
            leg(r, l);
        }
        /// Move.
        m_leg(r: Robot, l: Location) for leg(r, l) {
            move_to(r, l);
        }
    }
}

/// Whole messages in and out, no framing.
#[derive(Default)]
struct Queue {
    rx: VecDeque<Vec<u8>>,
    last: Vec<u8>,
}

impl Transport for Queue {
    const MAX_MESSAGE: usize = 32;
    fn send(&mut self, _: &[u8]) -> Result<(), ErrorKind> {
        Ok(())
    }
    fn receive(&mut self) -> Option<Result<&[u8], Dropped>> {
        self.last = self.rx.pop_front()?;
        Some(Ok(&self.last))
    }
}

/// Queues `m` for `link`, a sequenced one with the header the link's session expects next
/// (the messages pushed before it all taken).
fn push<D: rae_core::wire::WireDomain>(link: &mut Link<D, Queue>, m: Message<D>) {
    let pending = link.transport().rx.iter().filter(|f| f[0] != 1).count() as u8;
    let header = Header {
        tag: link.session().tag(),
        seq: link.session().next_rx().wrapping_add(pending) & rae_core::wire::message::SEQ_MASK,
    };
    let mut buf = [0u8; 32];
    let n = m.encode_with(header, &mut buf).unwrap();
    link.transport().rx.push_back(buf[..n].to_vec());
}

fn accepted<D: rae_core::wire::WireDomain>() -> Link<D, Queue> {
    let mut link: Link<D, Queue> = Link::new(Queue::default());
    let hello = Message::<D>::Hello {
        hash: D::HASH,
        session: 2,
        peer: link.session().number(),
    };
    push(&mut link, hello);
    assert!(link.poll().is_none());
    assert_eq!(link.peer(), Peer::Accepted);
    link
}

#[test]
fn an_internal_task_from_the_wire_is_refused() {
    use guarded::{Domain as G, Task, LOC2, R1};
    let (go, leg) = (Task::Go { r: R1, l: LOC2 }, Task::Leg { r: R1, l: LOC2 });
    let mut link = accepted::<G>();
    push(&mut link, Message::<G>::Task(leg));
    push(
        &mut link,
        Message::<G>::Control {
            control: Control::Suspend,
            task: leg,
        },
    );
    assert_eq!(link.poll(), None);
    assert_eq!(link.counters().refused, 2);
    push(&mut link, Message::<G>::Task(go));
    push(
        &mut link,
        Message::<G>::Control {
            control: Control::Cancel,
            task: go,
        },
    );
    assert_eq!(link.poll(), Some(Input::Task(go)));
    assert_eq!(link.poll(), Some(Input::Cancel(go)));
    assert_eq!(link.counters().refused, 2);
}

#[test]
fn a_domain_that_declares_nothing_external_takes_every_task() {
    use domains::fetch::{Domain as Fetch, Task, C2, R1};
    let search = Task::Search { r: R1, c: C2 };
    assert!(<Fetch as Domain>::external(&search));
    let mut link = accepted::<Fetch>();
    push(&mut link, Message::<Fetch>::Task(search));
    assert_eq!(link.poll(), Some(Input::Task(search)));
}
