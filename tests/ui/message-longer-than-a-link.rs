//! A command whose message is longer than a link's buffer cannot go over any transport, CAN's
//! segments included: the error names the sizes and what to change.
use rae_core::wire::link::Link;

#[rae_macros::domain]
mod d {
    state! {
        /// Arms.
        type Arm = { a1 };
    }
    action! {
        /// Move the joints to these angles.
        pose(
            a: Arm,
            j1: i16 in -180..=180, j2: i16 in -180..=180, j3: i16 in -180..=180,
            j4: i16 in -180..=180, j5: i16 in -180..=180, j6: i16 in -180..=180,
            j7: i16 in -180..=180, j8: i16 in -180..=180, j9: i16 in -180..=180,
            j10: i16 in -180..=180, j11: i16 in -180..=180, j12: i16 in -180..=180,
            j13: i16 in -180..=180, j14: i16 in -180..=180
        );
    }
}

struct Nothing;
impl embedded_can::nb::Can for Nothing {
    type Frame = rae_core::wire::can::CanFrame;
    type Error = embedded_can::ErrorKind;
    fn transmit(&mut self, _: &Self::Frame) -> nb::Result<Option<Self::Frame>, Self::Error> {
        Ok(None)
    }
    fn receive(&mut self) -> nb::Result<Self::Frame, Self::Error> {
        Err(nb::Error::WouldBlock)
    }
}

fn main() {
    let bus = rae_core::wire::can::CanBus::new(Nothing, 1);
    let _: Link<d::Domain, _> = Link::new(bus);
}
