//! The chargeable robot, after the authors' benchmark (their `fetch` domain; a summary is in
//! the project's notes on UPOM): a robot whose battery holds 4 units finds an object and takes
//! it. A move uses its distance in battery, unless the robot carries the charger, which powers
//! it; a robot short of charge cannot move. Where the object is may be unknown: `perceive`
//! shows what is at a location. The charger stands somewhere or is held by another robot, who
//! can lend it. An emergency makes the robot drop what it holds, go there and address it,
//! while its other moves wait. Commands fail with the authors' chances (a move one time in
//! twenty, a take or a charge one in ten), and cost their durations (a move 10, a charge 5).
//!
//! The choices first-applicable does not weigh: whether to recharge before a leg of the fetch
//! or the search, and whether to take the charger along.
//!
//! Each problem brings its own map: the distances are a rigid function given when the state
//! is built ([`map`]), fixed once acting starts.

#[cfg(feature = "std")]
pub mod sim;

/// The domain.
#[rae_macros::domain]
pub mod model {
    state! {
        /// The robots: `r1` fetches; `r2` may hold the charger.
        type Robot = { r1, r2 };
        /// The objects: one to fetch, and the charger.
        type Item = { o1, charger };
        /// The locations.
        type Location = { l1, l2, l3, l4, l5 };
        /// Where robot `r` is.
        loc(r: Robot) -> Location = l1;
        /// Units of charge robot `r` has left.
        battery(r: Robot) -> u8 in 0..=4 = 4;
        /// Where item `i` is: at a location, on a robot, or not known.
        pos(i: Item) -> Location | Robot | unknown = unknown;
        /// What robot `r` holds.
        load(r: Robot) -> Option<Item> = nil;
        /// Whether location `l` has been looked at.
        view(l: Location) -> bool = false;
        /// Whether robot `r` is handling an emergency (its other moves wait).
        emergency_handling(r: Robot) -> bool = false;
        /// The battery a move from `a` to `b` uses: each problem brings its own map and
        /// gives the distances on it when it builds the state (see `charger::sim::generate`); no
        /// command or fact changes them.
        rigid dist(a: Location, b: Location) -> u8 in 0..=4 = 0;
    }

    action! {
        /// `r` moves from `from` to `to` on its battery; it fails one time in twenty.
        move_to(r: Robot, from: Location, to: Location) cost 10
        pre: loc(r) == from && load(r) != charger && emergency_handling(r) == false
            && battery(r) >= dist(from, to)
        eff 0.95 { loc(r) = to; battery(r) = battery(r) - dist(from, to); } | 0.05 fail

        /// `r`, carrying the charger, moves on its power.
        haul(r: Robot, from: Location, to: Location) cost 10
        pre: loc(r) == from && load(r) == charger && emergency_handling(r) == false
        eff 0.95 { loc(r) = to; } | 0.05 fail

        /// `r` hurries from `from` to `to` for an emergency, on its battery.
        move_to_emergency(r: Robot, from: Location, to: Location) cost 5
        pre: loc(r) == from && battery(r) >= dist(from, to)
        eff 0.99 { loc(r) = to; battery(r) = battery(r) - dist(from, to); } | 0.01 fail

        /// `r` deals with emergency `i` at `l`.
        address_emergency(r: Robot, l: Location, i: u8 in 0..=9) cost 10
        pre: loc(r) == l
        eff 0.98 { emergency_handling(r) = false; } | 0.02 fail

        /// `r` charges its battery full from the charger, there at `l` or carried.
        charge(r: Robot, l: Location) cost 5
        pre: loc(r) == l && (pos(charger) == l || pos(charger) == r)
        eff 0.9 { battery(r) = 4; } | 0.1 fail

        /// `r` picks up `o` at `l`; it fails one time in ten.
        take(r: Robot, o: Item, l: Location) cost 2
        pre: loc(r) == l && pos(o) == l && load(r) == nil
        eff 0.9 { pos(o) = r; load(r) = o; } | 0.1 fail

        /// `r` puts `o` down at `l`.
        put(r: Robot, o: Item, l: Location) cost 2
        pre: loc(r) == l && pos(o) == r
        eff 0.99 { pos(o) = l; load(r) = nil; } | 0.01 fail

        /// Look at what is at `l` (which the model cannot say: the world tells).
        perceive(l: Location) cost 3
        senses: pos
        eff { view(l) = true; }
    }

    task! {
        /// Find `o` and take it.
        fetch(r: Robot, o: Item);
        /// Look for `o` where it has not been looked for, and take it.
        search(r: Robot, o: Item);
        /// Charge `r`'s battery.
        recharge(r: Robot);
        /// Take `r` to `l`.
        goto(r: Robot, l: Location);
    }

    event! {
        /// Emergency `i` at `l`, for robot `r`.
        emergency(r: Robot, l: Location, i: u8 in 0..=9);
    }

    method! {
        /// `o` is at `l`: go there and take it.
        m_fetch(r: Robot, o: Item, l: Location) for fetch(r, o)
        pre: pos(o) == l
        {
            goto(r, l);
            if load(r) != nil { put(r, load(r), l) }
            take(r, o, l)
        }

        /// `o` is at `l`, away: recharge first, then go and take it.
        m_fetch_charged(r: Robot, o: Item, l: Location) for fetch(r, o)
        pre: pos(o) == l && loc(r) != l
        {
            recharge(r);
            goto(r, l);
            if load(r) != nil { put(r, load(r), l) }
            take(r, o, l)
        }

        /// Where `o` is is not known: search.
        m_fetch_search(r: Robot, o: Item) for fetch(r, o)
        pre: pos(o) == unknown
        {
            search(r, o)
        }

        /// Go to the first location not looked at, look; take `o` there, or search on.
        m_search(r: Robot, o: Item) for search(r, o)
        pre: pos(o) == unknown
        {
            if exists(|l: Location| view(l) == false) {
                goto(r, l);
                perceive(l);
                if pos(o) == l {
                    if load(r) != nil { put(r, load(r), l) }
                    take(r, o, l)
                } else {
                    search(r, o)
                }
            } else {
                fail
            }
        }

        /// The same, recharging before the leg.
        m_search_charged(r: Robot, o: Item) for search(r, o)
        pre: pos(o) == unknown
        {
            if exists(|l: Location| view(l) == false) {
                recharge(r);
                goto(r, l);
                perceive(l);
                if pos(o) == l {
                    if load(r) != nil { put(r, load(r), l) }
                    take(r, o, l)
                } else {
                    search(r, o)
                }
            } else {
                fail
            }
        }

        /// Go to the charger at `c`, charge, and leave it there.
        m_charge(r: Robot, c: Location) for recharge(r)
        pre: pos(charger) == c
        {
            goto(r, c);
            charge(r, c)
        }

        /// Go to the charger at `c`, charge, and take it along.
        m_charge_carry(r: Robot, c: Location) for recharge(r)
        pre: pos(charger) == c && load(r) == nil
        {
            goto(r, c);
            charge(r, c);
            take(r, charger, c)
        }

        /// Robot `o` holds the charger at `c`: it puts it down, `r` comes and charges, `o`
        /// takes it back.
        m_charge_borrow(r: Robot, o: Robot, c: Location) for recharge(r)
        pre: pos(charger) == o && o != r && loc(o) == c
        {
            put(o, charger, c);
            goto(r, c);
            charge(r, c);
            take(o, charger, c)
        }

        /// `r` carries the charger: charge where it stands.
        m_charge_held(r: Robot) for recharge(r)
        pre: pos(charger) == r
        {
            charge(r, loc(r))
        }

        /// `r` is there.
        m_here(r: Robot, l: Location) for goto(r, l)
        pre: loc(r) == l
        { }

        /// On the battery, once no emergency holds the robot; short of charge, it fails.
        m_move(r: Robot, l: Location) for goto(r, l)
        pre: loc(r) != l && load(r) != charger
        {
            wait_until(emergency_handling(r) == false);
            if battery(r) < dist(loc(r), l) { fail }
            move_to(r, loc(r), l)
        }

        /// Carrying the charger, once no emergency holds the robot.
        m_haul(r: Robot, l: Location) for goto(r, l)
        pre: loc(r) != l && load(r) == charger
        {
            wait_until(emergency_handling(r) == false);
            haul(r, loc(r), l)
        }

        /// Drop what it holds, hurry to `l`, address the emergency.
        m_emergency(r: Robot, l: Location, i: u8 in 0..=9) for emergency(r, l, i)
        pre: emergency_handling(r) == false
        {
            emergency_handling(r) = true;
            if load(r) != nil { put(r, load(r), loc(r)) }
            if loc(r) != l { move_to_emergency(r, loc(r), l) }
            address_emergency(r, l, i)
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

/// What a rollout imagines a `perceive(l)` shows: an object not seen yet is at `l` with one
/// chance in the number of locations not looked at before (the authors' `SenseObjects`).
pub fn sense(
    command: &Command,
    imagined: &mut rae_core::plan::Imagined<'_, Domain>,
    rng: &mut rae_core::plan::Rng,
) {
    let Command::Perceive { l } = *command else {
        return;
    };
    let s = imagined.state();
    // The model has set view(l) already: l counts among the unseen it was drawn from.
    let unseen = 1 + Location::iter()
        .filter(|&k| s.view(k) == Some(false))
        .count() as u32;
    for i in Item::iter() {
        if imagined.state().pos(i) == Some(UNKNOWN) && rng.below(unseen) == 0 {
            let _ = imagined.apply(&Fact::Pos { i, value: l });
        }
    }
}
