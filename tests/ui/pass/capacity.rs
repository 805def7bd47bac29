//! A capacity type, `type Container = ..=64;`: the problem sets how many containers are active
//! when it builds the state, and objects past that count are in no scan, quantifier, instance
//! or accepted fact.

use rae_core::{Domain as _, Instances};

#[rae_macros::domain]
mod d {
    state! {
        /// Robots.
        type Robot = { r1, r2 };
        /// Up to 64 containers.
        type Container = ..=64;
        /// Where container `c` is.
        on(c: Container) -> Robot | nil = nil;
        /// Whether `c` is to be moved.
        todo(c: Container) -> bool = false;
        /// The container robot `r` moved last.
        last(r: Robot) -> Option<Container> = nil;
    }
    action! {
        /// `r` takes `c`.
        take(r: Robot, c: Container)
        pre: on(c) == nil
        eff { on(c) = r; todo(c) = false; last(r) = c; }
    }
    task! {
        /// Take every container that is to be moved.
        take_all(r: Robot);
        /// Take `c`.
        take_one(r: Robot, c: Container);
    }
    method! {
        /// One at a time, while one is to be moved.
        m_take_all(r: Robot) for take_all(r) {
            while exists(|c: Container| todo(c) == true) {
                take_one(r, c);
            }
        }
        /// Any container not on a robot: the free parameter `c` ranges over the active ones.
        m_take_one(r: Robot, c: Container) for take_one(r, c)
        pre: on(c) == nil
        { take(r, c) }
    }
    goal! {
        /// Every container is on robot `r`.
        all_on(r: Robot) = forall(|c: Container| on(c) == r);
    }
    method! {
        /// Take the first container not on `r` yet.
        m_all_on(r: Robot, c: Container) for all_on(r)
        pre: on(c) == nil
        { take(r, c); achieve(all_on(r)) }
    }
}

use d::*;

fn main() {
    assert_eq!(Container::COUNT, 64, "COUNT is the capacity");
    let s = State::build(Counts { container: 3 }, &[]).unwrap();
    assert_eq!(Container::count(&s), 3);
    assert_eq!(Container::active(&s).count(), 3);
    let c2 = Container::nth(2).unwrap();
    let c3 = Container::nth(3).unwrap();
    assert!(Container::live(&s, c2) && !Container::live(&s, c3));
    // The default state has every object of the capacity active.
    assert_eq!(Container::count(&State::default()), 64);

    // Counts past the capacity are refused with a value that names the type.
    let e = State::build(Counts { container: 65 }, &[]).unwrap_err();
    assert_eq!(
        e,
        BuildError::Count {
            ty: "Container",
            count: 65,
            capacity: 64
        }
    );
    assert_eq!(
        e.to_string(),
        "65 objects of `Container`, past its capacity of 64"
    );

    // A fact about a container past the count, or whose value is one, is refused.
    let mut s = s;
    assert!(s.apply(&Fact::Todo { c: c3, value: true }).is_err());
    assert!(s.apply(&Fact::Last { r: R1, value: c3 }).is_err());
    assert!(s.apply(&Fact::Todo { c: c2, value: true }).is_ok());

    // `forall` over the active containers only: all three on r1 is the goal holding.
    let mut all = s.clone();
    for c in Container::active(&s) {
        all.apply(&Fact::On { c, value: R1 }).unwrap();
    }
    assert!(Domain::holds(&Task::AllOn { r: R1 }, &all));
    assert!(!Domain::holds(&Task::AllOn { r: R1 }, &s));

    // Instances: the free parameter ranges over the 3 active containers, in order.
    let found: Vec<String> = Instances::<Domain>::new(&Task::AllOn { r: R1 }, &s)
        .map(|m| m.to_string())
        .collect();
    assert_eq!(
        found,
        [
            "m_all_on(r1, container0)",
            "m_all_on(r1, container1)",
            "m_all_on(r1, container2)"
        ]
    );
    // A task naming a container past the count has no instance.
    assert_eq!(
        Instances::<Domain>::new(&Task::TakeOne { r: R1, c: c3 }, &s).count(),
        0
    );
    assert_eq!(
        Instances::<Domain>::new(&Task::TakeOne { r: R1, c: c2 }, &s).count(),
        1
    );
}
