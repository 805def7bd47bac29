#![deny(warnings)]

#[rae_macros::domain]
mod d {
    state! {
        /// Robots.
        type Robot = { r1 };
        /// Containers.
        type Container = { c1, c2 };
        /// Locations.
        type Location = { loc1, loc2 };
        /// Where robot `r` is.
        loc(r: Robot) -> Location = loc1;
        /// Where container `c` is.
        pos(c: Container) -> Location | Robot | unknown = unknown;
        /// Whether location `l` was seen.
        view(l: Location) -> bool = false;
        /// Battery of `r`.
        battery(r: Robot) -> u8 in 0..=100 = 100;
        /// Which locations are next to each other.
        rigid adjacent(a: Location, b: Location) = { (loc1, loc2) };
    }
    action! {
        /// Move `r` to `l`.
        move_to(r: Robot, l: Location);
        /// `r` takes `c` at `l`.
        take(r: Robot, c: Container, l: Location);
    }
    task! {
        /// Fetch `c`.
        fetch(r: Robot, c: Container);
        /// Tidy up: declared, never refined.
        tidy(r: Robot);
    }
    event! {
        /// An alarm at `l`.
        alarm(l: Location);
    }
    method! {
        /// Fetch it.
        m_fetch(r: Robot, c: Container) for fetch(r, c) { take(r, c, loc1) }
        /// Answer the alarm.
        m_alarm(r: Robot, l: Location) for alarm(l) { move_to(r, l) }
    }
}

fn main() {}
