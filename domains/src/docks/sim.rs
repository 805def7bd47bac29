//! The docks domain's problems: the slides' initial state, a generator of larger problems, and
//! the scenario where acting with lookahead avoids what plain RAE runs into.

use super::{large, slides};

/// The slides' s0: r1 at d1; c1 alone in p1 at d1; c3 under c2 in p2 at d2; p3 at d2 empty;
/// every dock adjacent to every other.
pub fn slides_s0() -> slides::State {
    use slides::*;
    let mut s = State::default();
    let facts = [
        Fact::Loc { r: R1, value: D1 },
        Fact::Occupied { d: D1, value: true },
        Fact::Pos { c: C2, value: C3 },
        Fact::Pile { c: C1, value: P1 },
        Fact::Pile { c: C2, value: P2 },
        Fact::Pile { c: C3, value: P2 },
        Fact::Top { p: P1, value: C1 },
        Fact::Top { p: P2, value: C2 },
        Fact::At { p: P1, value: D1 },
        Fact::At { p: P2, value: D2 },
        Fact::At { p: P3, value: D2 },
    ];
    for f in facts {
        s.apply(&f).expect("s0 is in range");
    }
    for d in Dock::iter() {
        for e in Dock::iter().filter(|e| *e != d) {
            s.apply(&Fact::Adjacent { d, e, value: true })
                .expect("in range");
        }
    }
    s
}

/// The IRT example: c1 alone in p1 at d1, c2 alone in p2 at d2, p3 at d3; r1 at d1 and r2 at
/// d2. Moving c1 to p2 and c2 to p1 needs each robot at the other's dock: one after the other it
/// cannot be done, interleaved it can.
pub fn swap_s0() -> slides::State {
    use slides::*;
    let mut s = State::default();
    let facts = [
        Fact::Loc { r: R1, value: D1 },
        Fact::Loc { r: R2, value: D2 },
        Fact::Occupied { d: D1, value: true },
        Fact::Occupied { d: D2, value: true },
        Fact::Pile { c: C1, value: P1 },
        Fact::Pile { c: C2, value: P2 },
        Fact::Pile { c: C3, value: P3 },
        Fact::Top { p: P1, value: C1 },
        Fact::Top { p: P2, value: C2 },
        Fact::Top { p: P3, value: C3 },
        Fact::At { p: P1, value: D1 },
        Fact::At { p: P2, value: D2 },
        Fact::At { p: P3, value: D3 },
    ];
    for f in facts {
        s.apply(&f).expect("in range");
    }
    for d in Dock::iter() {
        for e in Dock::iter().filter(|e| *e != d) {
            s.apply(&Fact::Adjacent { d, e, value: true })
                .expect("in range");
        }
    }
    s
}

/// The size of a generated problem.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Size {
    /// Containers, at most 48.
    pub containers: usize,
    /// Piles, at most 12.
    pub piles: usize,
    /// Docks, at most 6, every one adjacent to every other.
    pub docks: usize,
    /// Robots, at most 3 and at most `docks`.
    pub robots: usize,
}

/// Why a size cannot be generated.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct TooLarge;

/// A problem of `size` for the [`large`] domain: pile `i` at dock `i mod docks`; container `j`
/// stacked on pile `j mod piles`, in order; robot `i` at dock `docks - 1 - i`, hands free (so
/// the docks of the first piles stay free while there are more docks than robots).
pub fn generate(size: Size) -> Result<large::State, TooLarge> {
    use large::*;
    if size.containers > Container::COUNT
        || size.piles > Pile::COUNT
        || size.docks > Dock::COUNT
        || size.robots > Robot::COUNT
        || size.robots > size.docks
        || size.piles == 0
        || size.docks == 0
    {
        return Err(TooLarge);
    }
    let nth = |n: Option<Obj>| n.ok_or(TooLarge);
    let mut s = State::default();
    let mut set = |f: Fact| s.apply(&f).map_err(|_| TooLarge);
    for i in 0..size.piles {
        set(Fact::At {
            p: nth(Pile::nth(i))?,
            value: nth(Dock::nth(i % size.docks))?,
        })?;
    }
    let mut tops = vec![Obj::NIL; size.piles];
    for j in 0..size.containers {
        let (c, k) = (nth(Container::nth(j))?, j % size.piles);
        let p = nth(Pile::nth(k))?;
        set(Fact::Pos { c, value: tops[k] })?;
        set(Fact::Pile { c, value: p })?;
        tops[k] = c;
        set(Fact::Top { p, value: c })?;
    }
    for i in 0..size.robots {
        let d = nth(Dock::nth(size.docks - 1 - i))?;
        set(Fact::Loc {
            r: nth(Robot::nth(i))?,
            value: d,
        })?;
        set(Fact::Occupied { d, value: true })?;
    }
    for a in 0..size.docks {
        for b in (0..size.docks).filter(|b| *b != a) {
            set(Fact::Adjacent {
                d: nth(Dock::nth(a))?,
                e: nth(Dock::nth(b))?,
                value: true,
            })?;
        }
    }
    Ok(s)
}

/// The bottom container of pile 0 in a generated problem: the deepest one to move.
pub fn bottom_of_first_pile() -> large::Obj {
    large::Container::nth(0).unwrap_or(large::Obj::NIL)
}

/// What [`blocked_dock`] shows.
pub const BLOCKED_DOCK_ABOUT: &str =
    "put container0 into pile1 at dock1, where robot1 stands; robot0 comes first but cannot get there";

/// The lookahead scenario, on 3 docks: container0 alone in pile0 at dock0, pile1 at dock1;
/// robot0 at dock2 and robot1 at dock1. The task: put container0 into pile1. Robot0 comes first
/// in the default order, but once it holds the container it cannot reach dock1, where robot1
/// stands; robot1 can do it all.
pub fn blocked_dock() -> (large::State, large::Task) {
    use large::*;
    let mut s = generate(Size {
        containers: 1,
        piles: 2,
        docks: 3,
        robots: 0,
    })
    .unwrap_or_default();
    let robot = |i| Robot::nth(i).unwrap_or(Obj::NIL);
    let dock = |i| Dock::nth(i).unwrap_or(Obj::NIL);
    for (r, d) in [(robot(0), dock(2)), (robot(1), dock(1))] {
        let _ = s.apply(&Fact::Loc { r, value: d });
        let _ = s.apply(&Fact::Occupied { d, value: true });
    }
    let task = Task::PutInPile {
        c: bottom_of_first_pile(),
        p: Pile::nth(1).unwrap_or(Obj::NIL),
    };
    (s, task)
}
