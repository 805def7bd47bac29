//! The chargeable robot as the UPOM authors wrote it (Patra et al., their `fetch` domain in
//! `patras91/rae_release`, `domains/fetch/domain_fetch.py`), with their problems as they are
//! ([`problems`], converted from their files by `scripts/cr/convert.py`).
//!
//! Where [`crate::charger`] is a domain of the project's design after theirs, this one keeps
//! their tasks, their methods one for one (in their order, none with a precondition, so every
//! method of a task is a candidate, as in their RAE) and their commands' semantics: up to ten
//! locations on the problem's map, a move using the fewest edges between its ends in battery
//! (4 units full), none while the robot carries the charger `c1`; `perceive(l)` shows what is
//! at `l`; an emergency makes the robot drop what it holds, go there and address it, while its
//! other moves wait (a `wait`) or fail (a `move` during an emergency). Each problem brings its
//! map ([`Given::Dist`]) and its command durations, which are the commands' costs
//! ([`Given::Duration`], read by each command's `cost duration(..)`). The outcome chances are
//! theirs (`FetchEnv.commandProb`).
//!
//! What is written differently, and why (the behaviour is theirs):
//! - Their `move(r, l1, l2, dist)` decides at its start whether it uses the battery (not while
//!   carrying `c1`) and succeeds at once when `l1 == l2`. A command's model here has one
//!   outcome, so those are three commands the method picks between just before the move:
//!   `move_on` (on the battery), `haul` (carrying the charger) and `stay` (already there), each
//!   costing their `move`'s duration with their `move`'s chance (`stay` is sure, as theirs is).
//!   Their `moveToEmergency` likewise is `move_to_emergency` or `stay_for_emergency`.
//! - What their commands do on a failure (a move short of charge empties the battery, a failed
//!   `moveToEmergency` or `addressEmergency` ends the emergency) is the world's
//!   ([`problems::CrWorld`]); a rollout ends at a failure anyway.
//! - Their `wait(r)` blocks until the emergency is over, and when they plan it ends the
//!   emergency at once. Here `wait(r)` is a command whose model ends the emergency (what their
//!   planner imagines) and whose world does nothing, followed by a `wait_until` the emergency's
//!   end satisfies while acting.

#[cfg(feature = "std")]
pub mod problems;

/// The domain.
#[rae_macros::domain]
pub mod model {
    state! {
        /// The robots: `r1` fetches; `r2`, in some problems, holds the charger.
        type Robot = { r1, r2 };
        /// The object to fetch, and the charger.
        type Item = { o1, c1 };
        /// The locations: each problem says how many (their problems have 4, 8 or 10).
        type Location = ..=10;
        /// The commands whose duration a problem gives: their `DURATION.COUNTER` keys.
        type Act = { k_put, k_take, k_perceive, k_charge, k_move, k_move_to_emergency, k_address_emergency, k_wait };
        /// Where robot `r` is.
        loc(r: Robot) -> Location;
        /// Units of charge robot `r` has left (their `charge`).
        battery(r: Robot) -> u8 in 0..=4 = 4;
        /// What robot `r` holds.
        load(r: Robot) -> Option<Item> = nil;
        /// Where item `i` is: at a location, on a robot, or not known.
        pos(i: Item) -> Location | Robot | unknown = unknown;
        /// Whether location `l` has been looked at.
        view(l: Location) -> bool = false;
        /// Whether robot `r` is handling an emergency.
        emergency_handling(r: Robot) -> bool = false;
        /// The fewest edges between `a` and `b` on the problem's map (their `GETDISTANCE`).
        rigid dist(a: Location, b: Location) -> u8 in 0..=9 = 0;
        /// What a command of kind `k` costs in the problem (their `DURATION.COUNTER`).
        rigid duration(k: Act) -> u8 in 1..=20 = 1;
    }

    action! {
        /// `r` puts `o` down where it stands.
        put(r: Robot, o: Item) cost duration(k_put)
        pre: pos(o) == r
        eff 0.99 { pos(o) = loc(r); load(r) = nil; } | 0.01 fail

        /// `r` picks up `o`, which is where it stands.
        take(r: Robot, o: Item) cost duration(k_take)
        pre: load(r) == nil && pos(o) == loc(r)
        eff 0.9 { pos(o) = r; load(r) = o; } | 0.1 fail

        /// Look at `l` (what it shows, the world tells; a rollout imagines it with [`sense`]).
        perceive(l: Location) cost duration(k_perceive)
        senses: pos
        eff { view(l) = true; }

        /// `r` charges its battery full from `c`, there or carried.
        charge(r: Robot, c: Item) cost duration(k_charge)
        pre: loc(r) == pos(c) || pos(c) == r
        eff 0.9 { battery(r) = 4; } | 0.1 fail

        /// Their `move` on the battery: not during an emergency.
        move_on(r: Robot, from: Location, to: Location) cost duration(k_move)
        pre: emergency_handling(r) == false && loc(r) == from && battery(r) >= dist(from, to)
        eff 0.95 { loc(r) = to; battery(r) = battery(r) - dist(from, to); } | 0.05 fail

        /// Their `move` carrying the charger, which powers it.
        haul(r: Robot, from: Location, to: Location) cost duration(k_move)
        pre: emergency_handling(r) == false && loc(r) == from
        eff 0.95 { loc(r) = to; } | 0.05 fail

        /// Their `move` to where the robot is: sure, but not during an emergency.
        stay(r: Robot, l: Location) cost duration(k_move)
        pre: emergency_handling(r) == false && loc(r) == l
        eff { }

        /// `r` hurries from `from` to `to` for an emergency, on its battery.
        move_to_emergency(r: Robot, from: Location, to: Location) cost duration(k_move_to_emergency)
        pre: loc(r) == from && battery(r) >= dist(from, to)
        eff 0.99 { loc(r) = to; battery(r) = battery(r) - dist(from, to); } | 0.01 fail

        /// Their `moveToEmergency` to where the robot is: sure.
        stay_for_emergency(r: Robot, l: Location) cost duration(k_move_to_emergency)
        pre: loc(r) == l
        eff { }

        /// `r` deals with emergency `i` at `l`, which ends it.
        address_emergency(r: Robot, l: Location, i: u8 in 0..=9) cost duration(k_address_emergency)
        pre: loc(r) == l
        eff 0.98 { emergency_handling(r) = false; } | 0.02 fail

        /// `r` waits for its emergency to end (in a rollout, it ends: their planner's `wait`).
        wait(r: Robot) cost duration(k_wait)
        eff { emergency_handling(r) = false; }
    }

    task! {
        /// Find `o` and take it.
        fetch(r: Robot, o: Item);
        /// Look for `o` where no one has looked, and take it.
        search(r: Robot, o: Item);
        /// Charge `r`'s battery from `c`.
        recharge(r: Robot, c: Item);
        /// Take `r` to `l`.
        move_to(r: Robot, l: Location);
        /// Move `r` from `l1` to `l2` once no emergency holds it.
        non_emergency_move(r: Robot, l1: Location, l2: Location);
    }

    event! {
        /// Emergency `i` at `l`, for robot `r`.
        emergency(r: Robot, l: Location, i: u8 in 0..=9);
    }

    method! {
        /// Their `Fetch_Method1`: search, or go where `o` is and take it.
        fetch_go(r: Robot, o: Item) for fetch(r, o) {
            if pos(o) == unknown {
                search(r, o)
            } else if exists(|l: Location| pos(o) == l) {
                if loc(r) != l { move_to(r, l) }
                if load(r) != nil { put(r, load(r)) }
                take(r, o)
            } else {
                fail
            }
        }

        /// Their `Fetch_Method2`: the same, recharging before the move.
        fetch_charged(r: Robot, o: Item) for fetch(r, o) {
            if pos(o) == unknown {
                search(r, o)
            } else if exists(|l: Location| pos(o) == l) {
                if loc(r) != l {
                    recharge(r, c1);
                    move_to(r, l)
                }
                if load(r) != nil { put(r, load(r)) }
                take(r, o)
            } else {
                fail
            }
        }

        /// Their `Search_Method1`: go to the first location not looked at, look; take `o`
        /// there or search on.
        search_go(r: Robot, o: Item) for search(r, o) {
            if pos(o) == unknown {
                if exists(|l: Location| view(l) == false) {
                    move_to(r, l);
                    perceive(l);
                    if pos(o) == l {
                        if load(r) != nil { put(r, load(r)) }
                        take(r, o)
                    } else {
                        search(r, o)
                    }
                } else {
                    fail
                }
            }
        }

        /// Their `Search_Method2`: the same, recharging before the leg.
        search_charged(r: Robot, o: Item) for search(r, o) {
            if pos(o) == unknown {
                if exists(|l: Location| view(l) == false) {
                    recharge(r, c1);
                    move_to(r, l);
                    perceive(l);
                    if pos(o) == l {
                        if load(r) != nil { put(r, load(r)) }
                        take(r, o)
                    } else {
                        search(r, o)
                    }
                } else {
                    fail
                }
            }
        }

        /// Their `Recharge_Method1`: charge; a robot that lent the charger takes it back.
        recharge_lent(r: Robot, c: Item) for recharge(r, c) {
            if loc(r) != pos(c) && pos(c) != r {
                if exists(|l: Location| pos(c) == l) {
                    move_to(r, l);
                    charge(r, c)
                } else if exists(|o: Robot| pos(c) == o) {
                    put(o, c);
                    move_to(r, loc(o));
                    charge(r, c);
                    take(o, c)
                } else {
                    fail
                }
            } else {
                charge(r, c)
            }
        }

        /// Their `Recharge_Method2`: charge and leave the charger.
        recharge_leave(r: Robot, c: Item) for recharge(r, c) {
            if loc(r) != pos(c) && pos(c) != r {
                if exists(|l: Location| pos(c) == l) {
                    move_to(r, l);
                    charge(r, c)
                } else if exists(|o: Robot| pos(c) == o) {
                    put(o, c);
                    move_to(r, loc(o));
                    charge(r, c)
                } else {
                    fail
                }
            } else {
                charge(r, c)
            }
        }

        /// Their `Recharge_Method3`: charge and carry the charger.
        recharge_carry(r: Robot, c: Item) for recharge(r, c) {
            if loc(r) != pos(c) && pos(c) != r {
                if exists(|l: Location| pos(c) == l) {
                    move_to(r, l);
                    charge(r, c);
                    take(r, c)
                } else if exists(|o: Robot| pos(c) == o) {
                    put(o, c);
                    move_to(r, loc(o));
                    charge(r, c);
                    take(r, c)
                } else {
                    fail
                }
            } else {
                charge(r, c);
                take(r, c)
            }
        }

        /// Their `MoveTo_Method1`: move if the battery allows (or the charger is carried);
        /// else the battery is emptied and the move fails.
        move_to_go(r: Robot, l: Location) for move_to(r, l) {
            if battery(r) >= dist(loc(r), l) || load(r) == c1 {
                non_emergency_move(r, loc(r), l)
            } else {
                battery(r) = 0;
                fail
            }
        }

        /// Their `NonEmergencyMove_Method1`: wait out an emergency, then move.
        non_emergency_move_go(r: Robot, l1: Location, l2: Location) for non_emergency_move(r, l1, l2) {
            if emergency_handling(r) == true {
                wait(r);
                wait_until(emergency_handling(r) == false);
            }
            if l1 == l2 {
                stay(r, l1)
            } else if load(r) == c1 {
                haul(r, l1, l2)
            } else {
                move_on(r, l1, l2)
            }
        }

        /// Their `Emergency_Method1`: drop what it holds, hurry there, address it.
        emergency_go(r: Robot, l: Location, i: u8 in 0..=9) for emergency(r, l, i) {
            if emergency_handling(r) == false {
                emergency_handling(r) = true;
                if load(r) != nil { put(r, load(r)) }
                if loc(r) == l {
                    stay_for_emergency(r, l)
                } else {
                    move_to_emergency(r, loc(r), l)
                }
                address_emergency(r, l, i)
            } else {
                fail
            }
        }
    }
}

pub use model::*;

/// What the rest of a UPOM rollout cut off before its end is worth ([`rae_core::plan::Upom::heuristic`]),
/// as the authors' `domainSpecific` heuristic for `fetch` and `search` has it: an efficiency of
/// five times the robot's charge, so a robot with charge left is nearly done (the rest costs
/// `1 / (5 · battery)`) and one without has failed. Their default run (`--heuristic h2`)
/// declares none for this domain; for the other tasks they declare none either, and this
/// says 0, as no heuristic does.
pub fn heuristic(task: &Task, s: &State) -> f32 {
    match *task {
        Task::Fetch { r, .. } | Task::Search { r, .. } => {
            5.0 * f32::from(s.battery(r).unwrap_or(0))
        }
        _ => 0.0,
    }
}

/// What a rollout imagines `perceive(l)` shows, as their planner's `SenseObjects` draws it: each
/// object not seen yet is at `l` with one chance in the number of locations not looked at
/// before (`l` among them).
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
    let unseen = 1 + Location::active(s)
        .filter(|&k| s.view(k) == Some(false))
        .count() as u32;
    for i in Item::iter() {
        if imagined.state().pos(i) == Some(UNKNOWN) && rng.below(unseen) == 0 {
            let _ = imagined.apply(&Fact::Pos { i, value: l });
        }
    }
}
