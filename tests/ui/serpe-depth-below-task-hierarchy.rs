use domains::fetch::Domain;
use rae_core::plan::Serpe;

fn main() {
    // fetch refines search: a plan's stack needs two entries before m_search recurses.
    let _planner = Serpe::<Domain, 1, 8>::new();
}
