use domains::fetch::{Domain, State};

fn main() {
    // fetch refines search: a stack needs two entries before m-search recurses.
    let _engine = rae_core::Rae::<Domain, 4, 1>::new(State::default());
}
