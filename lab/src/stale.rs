//! How often a frame of an earlier session passes for one of the current session, per
//! transport (`cargo run --release -p lab -- stale`).
//!
//! Each try draws the two ends' numbers of an old session, restarts one end under another
//! number (drawn at random, or the next one, as a boot counter gives it), and sends a
//! sequenced message recorded in the old session (tagged and, where the transport binds,
//! bound to the old session's key) to the other end's transport, which holds the current
//! session's key. The frame is *accepted* when it decodes whole, passes the transport's check
//! under the current key and carries the current session's tag: what a link takes for a frame
//! of its session (whether it is then the number expected next is a matter of sequence numbers,
//! one in 32). The code is the real one: the transports, the frame check, [`tag`] and [`key`].

use domains::fetch::Domain;
use rae_core::acting::platform::{CommandId, Status};
use rae_core::wire::message::{Header, Incarnation, Message};
use rae_core::wire::session::{key, tag};
use rae_core::wire::transport::{receive_with, send_with, Transport};
use rae_host::faults::channel::{Channel, Fault, Rng, Shared, Side};
use rae_host::faults::harness::{CanWire, Medium, SerialWire, SlcanWire};
use std::cell::RefCell;
use std::rc::Rc;

/// How the restarted end's new number is drawn.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Draw {
    /// Any other number (an RNG, a clock).
    Random,
    /// The number after the old one (a boot counter).
    Next,
}

/// The frames of `tries` old sessions replayed at a current one over `M`, and how many were
/// accepted.
pub fn accepted<M: Medium>(tries: u64, draw: Draw, seed: u64) -> u64 {
    let channel: Shared<M::Unit> = Rc::new(RefCell::new(Channel::new(Fault::Drop, 0.0, seed)));
    let mut platform = M::end(&channel, Side::Platform);
    let mut engine = M::end(&channel, Side::Engine);
    let mut rng = Rng::new(seed);
    let number = |rng: &mut Rng| (rng.below(u16::MAX as u32) + 1) as Incarnation;
    let mut taken = 0;
    for i in 0..tries {
        let (a, b) = (number(&mut rng), number(&mut rng));
        let renew = |n: Incarnation, rng: &mut Rng| match draw {
            Draw::Next => n.wrapping_add(1).max(1),
            Draw::Random => loop {
                let m = number(rng);
                if m != n {
                    break m;
                }
            },
        };
        // Either end restarted: the engine's number (a) or the platform's (b) is new.
        let (a2, b2) = if i % 2 == 0 {
            (renew(a, &mut rng), b)
        } else {
            (a, renew(b, &mut rng))
        };
        platform.bind(key(a, b));
        engine.bind(key(a2, b2));
        let old = Header {
            tag: tag(a, b),
            seq: rng.below(32) as u8,
        };
        let status = Message::<Domain>::Status {
            id: CommandId(rng.below(8) as u16),
            status: Status::Done,
        };
        let _ = send_with(&mut platform, old, &status);
        while let Some(got) = receive_with::<Domain, _>(&mut engine) {
            if let Ok((Some(h), _)) = got {
                if engine.bound() && h.tag == tag(a2, b2) {
                    taken += 1;
                }
            }
        }
    }
    taken
}

/// A line per transport and draw: `stale: serial random tries N, accepted A`.
pub fn report(tries: u64, seed: u64) -> String {
    let mut out = String::new();
    for draw in [Draw::Random, Draw::Next] {
        let rows = [
            ("serial", accepted::<SerialWire>(tries, draw, seed)),
            ("can", accepted::<CanWire>(tries, draw, seed)),
            ("slcan", accepted::<SlcanWire>(tries, draw, seed)),
        ];
        let name = match draw {
            Draw::Random => "random",
            Draw::Next => "next",
        };
        for (wire, n) in rows {
            out += &format!(
                "stale: {wire:<6} {name:<6} tries {tries}, accepted {n} ({:.4}%)\n",
                100.0 * n as f64 / tries as f64
            );
        }
    }
    out
}
