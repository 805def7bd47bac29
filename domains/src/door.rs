//! The door domain of the slides: a robot opens doors of four kinds, hinged to open toward it
//! (latch turning left or right), hinged to open away from it, and sliding.
//!
//! `monitor_status` starts a process: while it runs, the platform keeps `door_status` up to
//! date; `end_monitor_status` ends it. The slides give the methods for one kind (toward, left);
//! the others are ours, in the same shape. `m0_opendoor` (ours too) makes a door that is already
//! open a done task, so when someone else opens the door, `Retry` finds it in the current state.

#[cfg(feature = "std")]
pub mod sim;

pub use model::*;

/// The declarations, compiled by `#[domain]`.
#[rae_macros::domain]
pub mod model {
    state! {
        /// The robots.
        type Robot = { r1 };
        /// The doors: hinged toward the hall turning left or right, hinged away from it, sliding.
        type Door = { toward_left, toward_right, away, sliding };
        /// Door handles.
        type Handle = { h1, h2, h3, h4 };
        /// Places.
        type Location = { hall, room };

        /// Where robot `r` is.
        loc(r: Robot) -> Location = hall;
        /// Whether `o` is close enough for `r` to grasp.
        reachable(r: Robot, o: Handle) -> bool = false;
        /// What the robot knows of door `d`.
        door_status(d: Door) -> closed | cracked | open | unknown = unknown;

        /// Location `l` is next to door `d`.
        rigid adjacent(l: Location, d: Door) = { (hall, toward_left), (hall, toward_right), (hall, away), (hall, sliding) };
        /// From `l`, door `d` opens toward the robot (the side of its hinges).
        rigid toward_side(l: Location, d: Door) = { (hall, toward_left), (hall, toward_right) };
        /// From `l`, door `d` opens away from the robot.
        rigid away_side(l: Location, d: Door) = { (hall, away) };
        /// `o` is the handle of `d`.
        rigid handle(d: Door, o: Handle) = { (toward_left, h1), (toward_right, h2), (away, h3), (sliding, h4) };
        /// Door `d` rotates on hinges.
        rigid rotates(d: Door) = { toward_left, toward_right, away };
        /// Door `d` slides.
        rigid slides(d: Door) = { sliding };
        /// Door `d`'s latch turns left (else right).
        rigid turns_left(d: Door) = { toward_left, away };
    }

    action! {
        /// `r` moves to where `o` is within reach.
        move_close(r: Robot, o: Handle);
        /// `r` moves by `dist` centimetres, forward or back.
        move_by(r: Robot, dist: i16 in -300..=300);
        /// `r` grasps `o`.
        grasp(r: Robot, o: Handle);
        /// `r` lets go of `o`.
        ungrasp(r: Robot, o: Handle);
        /// `r` turns the grasped `o` by `alpha` degrees.
        turn(r: Robot, o: Handle, alpha: i16 in -180..=180);
        /// `r` pulls its arm back by `dist` centimetres.
        pull(r: Robot, dist: i16 in 0..=100);
        /// `r` pushes its arm forward by `dist` centimetres.
        push(r: Robot, dist: i16 in 0..=100);
        /// `r` keeps `door_status(d)` up to date until `end_monitor_status`.
        monitor_status(r: Robot, d: Door) senses: door_status;
        /// `r` stops monitoring `d`.
        end_monitor_status(r: Robot, d: Door);
    }

    task! {
        /// Open door `d`.
        opendoor(r: Robot, d: Door);
        /// Release the latch of door `d`.
        unlatch(r: Robot, d: Door);
        /// Open the cracked door `d` all the way.
        throw_wide(r: Robot, d: Door);
    }

    method! {
        /// The door is open already.
        m0_opendoor(r: Robot, d: Door) for opendoor(r, d)
        pre: door_status(d) == open
        { }

        /// Move close to the handle, unlatch the door, throw it wide (the slides' m-opendoor).
        m_opendoor(r: Robot, d: Door, l: Location, h: Handle) for opendoor(r, d)
        pre: loc(r) == l && adjacent(l, d) && handle(d, h) && door_status(d) != open
        {
            while reachable(r, h) == false {
                move_close(r, h)
            }
            monitor_status(r, d);
            if door_status(d) == closed {
                unlatch(r, d)
            }
            throw_wide(r, d);
            end_monitor_status(r, d)
        }

        /// Hinged toward the robot, latch turning left (the slides' m1-unlatch).
        m1_unlatch(r: Robot, d: Door, l: Location, o: Handle) for unlatch(r, d)
        pre: loc(r) == l && toward_side(l, d) && turns_left(d) && rotates(d) && handle(d, o)
        {
            grasp(r, o);
            turn(r, o, -45);
            pull(r, 10);
            if door_status(d) == cracked { ungrasp(r, o) } else { fail }
        }

        /// Hinged toward the robot, latch turning right.
        m2_unlatch(r: Robot, d: Door, l: Location, o: Handle) for unlatch(r, d)
        pre: loc(r) == l && toward_side(l, d) && !turns_left(d) && rotates(d) && handle(d, o)
        {
            grasp(r, o);
            turn(r, o, 45);
            pull(r, 10);
            if door_status(d) == cracked { ungrasp(r, o) } else { fail }
        }

        /// Hinged away from the robot: turn, then push.
        m3_unlatch(r: Robot, d: Door, l: Location, o: Handle) for unlatch(r, d)
        pre: loc(r) == l && away_side(l, d) && rotates(d) && handle(d, o)
        {
            grasp(r, o);
            if turns_left(d) { turn(r, o, -45) } else { turn(r, o, 45) }
            push(r, 10);
            if door_status(d) == cracked { ungrasp(r, o) } else { fail }
        }

        /// Sliding: no latch, slide it ajar.
        m4_unlatch(r: Robot, d: Door, l: Location, o: Handle) for unlatch(r, d)
        pre: loc(r) == l && adjacent(l, d) && slides(d) && handle(d, o)
        {
            grasp(r, o);
            pull(r, 5);
            if door_status(d) == cracked { ungrasp(r, o) } else { fail }
        }

        /// Hinged toward the robot, cracked: pull it and back off (the slides' m1-throw-wide).
        m1_throw_wide(r: Robot, d: Door, l: Location, o: Handle) for throw_wide(r, d)
        pre: loc(r) == l && toward_side(l, d) && rotates(d) && handle(d, o) && door_status(d) == cracked
        {
            grasp(r, o);
            pull(r, 50);
            move_by(r, -100);
            ungrasp(r, o)
        }

        /// Hinged away: push it and follow.
        m2_throw_wide(r: Robot, d: Door, l: Location, o: Handle) for throw_wide(r, d)
        pre: loc(r) == l && away_side(l, d) && rotates(d) && handle(d, o) && door_status(d) == cracked
        {
            grasp(r, o);
            push(r, 50);
            move_by(r, 100);
            ungrasp(r, o)
        }

        /// Sliding: slide it all the way.
        m3_throw_wide(r: Robot, d: Door, l: Location, o: Handle) for throw_wide(r, d)
        pre: loc(r) == l && adjacent(l, d) && slides(d) && handle(d, o) && door_status(d) == cracked
        {
            grasp(r, o);
            pull(r, 90);
            ungrasp(r, o)
        }
    }
}
