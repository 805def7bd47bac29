// The slides' docks open two branches in one `concurrent!`: with the body's stack, an
// engine needs 3 stacks, and 2 fail to compile (`Rae::new_narrow` would build it anyway).
use domains::docks::slides::{Domain, State};

fn main() {
    let _engine = rae_core::Rae::<Domain, 2, 16>::new(State::default());
}
