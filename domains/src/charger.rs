//! A chargeable robot, after the authors' benchmark (a summary is in the project's notes on
//! UPOM): a robot whose battery holds 4 units brings an object to a location; a move costs its
//! distance in battery, and a robot short of charge cannot move. The charger stands somewhere;
//! going there first and charging is the choice first-applicable does not weigh. Positions are
//! known here (no sensing), and moves fail one time in ten. Each problem brings its own map:
//! the distances are a rigid function given when the state is built ([`map`]), fixed once
//! acting starts.

#[cfg(feature = "std")]
pub mod sim;

/// The domain.
#[rae_macros::domain]
pub mod model {
    state! {
        /// The robots.
        type Robot = { r1 };
        /// The objects: one to fetch, and the charger.
        type Item = { o1, charger };
        /// The locations.
        type Location = { l1, l2, l3, l4, l5 };
        /// Where robot `r` is.
        loc(r: Robot) -> Option<Location> = nil;
        /// Units of charge robot `r` has left.
        battery(r: Robot) -> u8 in 0..=4 = 4;
        /// Where item `i` is: at a location or on a robot.
        pos(i: Item) -> Location | Robot | nil = nil;
        /// What robot `r` holds.
        load(r: Robot) -> Option<Item> = nil;
        /// The battery a move from `a` to `b` uses: each problem brings its own map and
        /// gives the distances on it when it builds the state (see [`sim::generate`]); no
        /// command or fact changes them.
        rigid dist(a: Location, b: Location) -> u8 in 0..=4 = 0;
    }

    action! {
        /// `r` moves from `from` to `to`, using their distance in battery; it fails one time in
        /// ten.
        move_to(r: Robot, from: Location, to: Location)
        pre: loc(r) == from && battery(r) >= dist(from, to)
        eff 0.9 { loc(r) = to; battery(r) = battery(r) - dist(from, to); } | 0.1 fail

        /// `r` charges its battery full where the charger is.
        charge(r: Robot, l: Location) cost 2
        pre: loc(r) == l && pos(charger) == l
        eff { battery(r) = 4; }

        /// `r` picks up `o` at `l`.
        take(r: Robot, o: Item, l: Location)
        pre: loc(r) == l && pos(o) == l && load(r) == nil
        eff { pos(o) = r; load(r) = o; }

        /// `r` puts `o` down at `l`.
        put(r: Robot, o: Item, l: Location)
        pre: loc(r) == l && pos(o) == r
        eff { pos(o) = l; load(r) = nil; }
    }

    task! {
        /// Bring `o` to `l`.
        fetch(r: Robot, o: Item, l: Location);
        /// Take `r` to `l`.
        goto(r: Robot, l: Location);
    }

    method! {
        /// Go where `o` is, take it, bring it.
        m_fetch(r: Robot, o: Item, l: Location, e: Location) for fetch(r, o, l)
        pre: pos(o) == e && load(r) == nil
        {
            goto(r, e);
            take(r, o, e);
            goto(r, l);
            put(r, o, l)
        }

        /// `r` is there.
        m_here(r: Robot, l: Location) for goto(r, l)
        pre: loc(r) == l
        { }

        /// Straight there.
        m_go(r: Robot, l: Location) for goto(r, l)
        pre: loc(r) != l
        {
            move_to(r, loc(r), l)
        }

        /// By the charger at `c`: charge, then on.
        m_recharge(r: Robot, l: Location, c: Location) for goto(r, l)
        pre: loc(r) != l && pos(charger) == c
        {
            if loc(r) != c { move_to(r, loc(r), c) }
            charge(r, c);
            if c != l { move_to(r, c, l) }
        }
    }
}

pub use model::*;

/// The distances of a map of locations (`edges`: pairs of location indexes, each a move of one
/// unit either way) as the entries [`State::build`] takes: the fewest moves between two
/// locations, capped at the battery's 4 units (so locations not connected are 4 apart).
pub fn map(edges: &[(usize, usize)]) -> [Given; 25] {
    const N: usize = Location::COUNT;
    let mut d = [[4u8; N]; N];
    for (k, row) in d.iter_mut().enumerate() {
        row[k] = 0;
    }
    for &(a, b) in edges {
        if a < N && b < N && a != b {
            d[a][b] = 1;
            d[b][a] = 1;
        }
    }
    // Floyd-Warshall over five locations.
    for k in 0..N {
        for a in 0..N {
            for b in 0..N {
                d[a][b] = d[a][b].min(d[a][k].saturating_add(d[k][b]));
            }
        }
    }
    let at = |k: usize| Location::nth(k).unwrap_or(Obj::NIL);
    core::array::from_fn(|i| Given::Dist {
        a: at(i / N),
        b: at(i % N),
        value: i32::from(d[i / N][i % N]),
    })
}
