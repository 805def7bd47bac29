//! The generated instance enumeration against a brute-force one: for the docks domain (whose
//! methods have free parameters that preconditions fix by equalities, `pile(c) == from`), in
//! many random states, `Instances` hands out exactly the ground instances whose precondition
//! holds, in instance-number order; a walk started past an instance (how a planner resumes and
//! how a planner skips a tried one) hands out the rest, every number is below the task's
//! `instances_end`, and `first_untried` (how `FirstApplicable` chooses) hands out the first not
//! in a given `tried`.
//!
//! The oracle enumerates every ground instance in mixed radix over the free parameters (the
//! first the most significant), as the numbering is defined, and tests the preconditions as
//! written in `domains/src/docks.rs`, a read outside its variable failing the test.

use rae_core::{Coroutine, Domain, Instances};

/// A small deterministic generator (xorshift), so a failure is reproducible from its seed.
struct Rng(u64);

impl Rng {
    fn below(&mut self, n: usize) -> usize {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        (self.0 % n as u64) as usize
    }
}

/// The oracle and the comparison for one compiled docks module.
macro_rules! check_module {
    ($name:ident, $module:path, $states:expr) => {
        #[test]
        fn $name() {
            use d::{Container, Dock, Fact, Obj, Pile, Robot, State, Task};
            use $module as d;

            fn all<const N: usize>(nth: fn(usize) -> Option<Obj>) -> Vec<Obj> {
                (0..N).map_while(nth).collect()
            }
            let robots = all::<{ Robot::COUNT }>(Robot::nth);
            let containers = all::<{ Container::COUNT }>(Container::nth);
            let piles = all::<{ Pile::COUNT }>(Pile::nth);
            let docks = all::<{ Dock::COUNT }>(Dock::nth);
            let nil = Obj::NIL;

            // A random state: every variable at a random value of its range, some left at nil.
            let random_state = |rng: &mut Rng| {
                let mut s = State::default();
                let pick = |rng: &mut Rng, of: &[&[Obj]]| {
                    let all: Vec<Obj> = of.iter().flat_map(|v| v.iter().copied()).collect();
                    all[rng.below(all.len())]
                };
                let mut facts = Vec::new();
                for &r in &robots {
                    facts.push(Fact::Loc {
                        r,
                        value: pick(rng, &[&[nil], &docks]),
                    });
                    facts.push(Fact::Cargo {
                        r,
                        value: pick(rng, &[&[nil], &containers]),
                    });
                }
                for &c in &containers {
                    let value = pick(rng, &[&[nil], &containers, &robots]);
                    facts.push(Fact::Pos { c, value });
                    facts.push(Fact::Pile {
                        c,
                        value: pick(rng, &[&[nil], &piles]),
                    });
                }
                for &p in &piles {
                    facts.push(Fact::Top {
                        p,
                        value: pick(rng, &[&[nil], &containers]),
                    });
                    facts.push(Fact::At {
                        p,
                        value: pick(rng, &[&[nil], &docks]),
                    });
                }
                for &a in &docks {
                    facts.push(Fact::Occupied {
                        d: a,
                        value: rng.below(2) == 1,
                    });
                    for &b in &docks {
                        let value = rng.below(3) == 0;
                        facts.push(Fact::Adjacent { d: a, e: b, value });
                    }
                }
                for f in &facts {
                    s.apply(f).expect("in range");
                }
                s
            };

            // The applicable instances of `task` by brute force, shown as the frames show them.
            let oracle = |s: &State, task: &Task| -> Vec<String> {
                let show = |name: &str, args: &[Obj]| {
                    let args: Vec<String> = args.iter().map(|a| a.to_string()).collect();
                    format!("{name}({})", args.join(", "))
                };
                let mut out = Vec::new();
                match *task {
                    Task::PutInPile { c, p } => {
                        if s.pile(c) == Some(p) {
                            out.push(show("m1_put_in_pile", &[c, p]));
                        }
                        for &r in &robots {
                            for &from in &piles {
                                for &dk in &docks {
                                    for &e in &docks {
                                        let pre = (|| {
                                            Some(
                                                s.pile(c)? == from
                                                    && s.at(from)? == dk
                                                    && s.at(p)? == e
                                                    && from != p
                                                    && s.cargo(r)? == nil,
                                            )
                                        })();
                                        if pre == Some(true) {
                                            out.push(show(
                                                "m2_put_in_pile",
                                                &[r, c, from, dk, p, e],
                                            ));
                                        }
                                    }
                                }
                            }
                        }
                        for &r in &robots {
                            for &e in &docks {
                                let pre = (|| Some(s.pos(c)? == r && s.at(p)? == e))();
                                if pre == Some(true) {
                                    out.push(show("m3_put_in_pile", &[r, c, p, e]));
                                }
                            }
                        }
                    }
                    Task::Uncover { c } => {
                        let pre = (|| Some(s.pile(c)? != nil && s.top(s.pile(c)?)? == c))();
                        if pre == Some(true) {
                            out.push(show("m1_uncover", &[c]));
                        }
                        for &r in &robots {
                            for &p in &piles {
                                for &other in &piles {
                                    for &dk in &docks {
                                        let pre = (|| {
                                            Some(
                                                s.pile(c)? == p
                                                    && s.top(p)? != c
                                                    && s.at(p)? == dk
                                                    && s.at(other)? == dk
                                                    && other != p
                                                    && s.loc(r)? == dk
                                                    && s.cargo(r)? == nil,
                                            )
                                        })();
                                        if pre == Some(true) {
                                            out.push(show("m2_uncover", &[r, c, p, other, dk]));
                                        }
                                    }
                                }
                            }
                        }
                    }
                    Task::Navigate { r, d: to } => {
                        if s.loc(r) == Some(to) {
                            out.push(show("m1_navigate", &[r, to]));
                        }
                        let pre = (|| {
                            let at = s.loc(r)?;
                            Some(at != to && at != nil && s.adjacent(at, to)?)
                        })();
                        if pre == Some(true) {
                            out.push(show("m2_navigate", &[r, to]));
                        }
                        for &via in &docks {
                            let pre = (|| {
                                let at = s.loc(r)?;
                                Some(at != to && via != to && at != nil && s.adjacent(at, via)?)
                            })();
                            if pre == Some(true) {
                                out.push(show("m3_navigate", &[r, via, to]));
                            }
                        }
                    }
                    Task::Both { .. } => unreachable!("not checked here"),
                }
                out
            };

            let mut tasks = Vec::new();
            for &c in &containers {
                tasks.push(Task::Uncover { c });
                for &p in &piles {
                    tasks.push(Task::PutInPile { c, p });
                }
            }
            for &r in &robots {
                for &to in &docks {
                    tasks.push(Task::Navigate { r, d: to });
                }
            }

            let mut rng = Rng(0x5eed_1234_abcd_9876);
            let mut found = 0usize;
            for _ in 0..$states {
                let s = random_state(&mut rng);
                for task in &tasks {
                    let want = oracle(&s, task);
                    let got: Vec<d::Method> = Instances::<d::Domain>::new(task, &s).collect();
                    let shown: Vec<String> = got.iter().map(|m| m.to_string()).collect();
                    assert_eq!(shown, want, "{task} in {s:?}");
                    found += got.len();
                    // Numbers ascend, and a walk started past each one hands out the rest.
                    for (k, m) in got.iter().enumerate() {
                        let id = m.instance();
                        assert_eq!(m.task(), *task);
                        // Below the end a planner stops asking for a second candidate at.
                        let end = <d::Domain as Domain>::instances_end(task);
                        assert!(u32::from(id.0) < end, "{task}: {id:?} past {end}");
                        let rest: Vec<String> =
                            Instances::<d::Domain>::starting_at(task, &s, id.0 + 1)
                                .map(|m| m.to_string())
                                .collect();
                        assert_eq!(rest, want[k + 1..], "{task} past {id:?}");
                        let again = <d::Domain as Domain>::next_instance(task, &s, id.0)
                            .map(|(n, m)| (n, m.to_string()));
                        assert_eq!(again, Some((id, want[k].clone())));
                    }
                    // `first_untried` (how `FirstApplicable` chooses in one walk) hands out the
                    // first instance not in `tried`: tried, a random choice of those handed out
                    // and a number no instance of the task has.
                    let ids: Vec<rae_core::InstanceId> = got.iter().map(|m| m.instance()).collect();
                    let mut tried: Vec<rae_core::InstanceId> =
                        ids.iter().copied().filter(|_| rng.below(2) == 0).collect();
                    tried.push(rae_core::InstanceId(u16::MAX));
                    let first = <d::Domain as Domain>::first_untried(task, &s, 0, &tried)
                        .map(|(n, m)| (n, m.to_string()));
                    let expected = ids
                        .iter()
                        .zip(&want)
                        .find(|(id, _)| !tried.contains(id))
                        .map(|(id, m)| (*id, m.clone()));
                    assert_eq!(first, expected, "{task} in {s:?}, tried {tried:?}");
                }
            }
            // The states must reach applicable instances for the comparison to say much.
            assert!(found > $states, "{found} instances in {} states", $states);
        }
    };
}

check_module!(
    the_slides_docks_scan_as_brute_force_does,
    domains::docks::slides,
    400
);
check_module!(
    the_large_docks_scan_as_brute_force_does,
    domains::docks::large,
    6
);
