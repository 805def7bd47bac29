//! A command whose message is longer than a classic CAN frame goes over `CanBus` as segments:
//! the link builds, and the trigger arrives whole at the other end.
use rae_core::wire::can::{CanBus, CanFrame};
use rae_core::wire::{link, transport, Message};
use rae_core::CommandId;
use std::cell::RefCell;
use std::collections::VecDeque;
use std::rc::Rc;

#[rae_macros::domain]
mod d {
    state! {
        /// Arms.
        type Arm = { a1 };
    }
    action! {
        /// Move the joints to these angles.
        pose(a: Arm, j1: i16 in -180..=180, j2: i16 in -180..=180, j3: i16 in -180..=180, j4: i16 in -180..=180);
    }
}

/// Both ends of one bus: what one transmits, the other receives.
#[derive(Clone, Default)]
struct Wire(Rc<RefCell<VecDeque<CanFrame>>>);

impl embedded_can::nb::Can for Wire {
    type Frame = CanFrame;
    type Error = embedded_can::ErrorKind;
    fn transmit(&mut self, f: &CanFrame) -> nb::Result<Option<CanFrame>, Self::Error> {
        self.0.borrow_mut().push_back(*f);
        Ok(None)
    }
    fn receive(&mut self) -> nb::Result<CanFrame, Self::Error> {
        self.0.borrow_mut().pop_front().ok_or(nb::Error::WouldBlock)
    }
}

fn main() {
    let wire = Wire::default();
    let _: link::Link<d::Domain, _> = link::Link::new(CanBus::new(wire.clone(), 1));
    let (mut tx, mut rx) = (CanBus::new(wire.clone(), 1), CanBus::new(wire.clone(), 2));
    let m: Message<d::Domain> = Message::Trigger {
        id: CommandId(1),
        command: d::Command::Pose { a: d::A1, j1: -180, j2: 90, j3: 0, j4: 180 },
    };
    transport::send(&mut tx, &m).unwrap();
    assert!(wire.0.borrow().len() > 1, "more than one frame");
    assert_eq!(transport::receive::<d::Domain, _>(&mut rx), Some(Ok(m)));
}
