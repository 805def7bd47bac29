use domains::fetch::{Domain, State};

fn main() {
    let _engine = rae_core::Rae::<Domain, 0, 16>::new(State::default());
}
