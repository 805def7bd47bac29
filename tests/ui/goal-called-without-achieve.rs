#[rae_macros::domain]
mod d {
    state! {
        /// Lamps.
        type Lamp = { l1 };
        /// Whether `l` is on.
        on(l: Lamp) -> bool = false;
    }
    task! {
        /// Light up.
        light(l: Lamp);
    }
    goal! {
        /// `l` is on.
        lit(l: Lamp) = on(l) == true;
    }
    method! {
        /// Reach the goal.
        m_light(l: Lamp) for light(l) { lit(l) }
    }
}

fn main() {}
