//! The blocks world, planned hierarchically in the manner of Gupta and Nau's algorithm: move
//! every block that can go to its final place straight there, else put a block that is in the
//! way on the table, until every block is where the goal wants it.
//!
//! Tasks `move_blocks`, `move_one(b, dest)`, `get(b)`, `put(b, dest)`, and the four commands of
//! the classic domain with their descriptive models. A block's status is derived, as in
//! GTPyhop: `done(b)`, whether `b` and everything under it are in their goal places, is a
//! recursive derived function down the tower (GTPyhop's `is_done`), and `todo(b)`, clear and
//! not done, a block the methods may move. A problem gives the start (`pos`, `clear`) and the
//! goal, `goal(b)`, a state variable that no command changes.
//!
//! The macro keeps `done` in the state (a value per block, updated where a fact changes a
//! block's place), and, past 64 blocks, the witnesses of `m_move_blocks`' two quantifiers (a
//! bit per block), so a move no longer scans the blocks from the first: a node costs about the
//! same at 100 and at 400 blocks (the README's figures).
//!
//! A counted type's size is a constant of the domain, so the declarations are compiled once
//! per size: [`b10`], [`b100`], [`b400`]. [`upto400`] is compiled once for every size up to 400:
//! its `Block` is a capacity type (`type Block = ..=400;`) and each problem sets how many blocks
//! it has when it builds the state.

/// The blocks world over `$n` counted blocks, or up to `..= $n` blocks, with its problem
/// generator.
macro_rules! blocks {
    ($(#[$attr:meta])* $name:ident = $n:literal) => {
        blocks! { @domain $(#[$attr])* $name, [$n],
            /// A random problem of `$n` blocks from `seed`: the start and goal states (the
            /// goal is in `goal(b)`). Deterministic for a seed.
            pub fn problem(seed: u64) -> State {
                let mut s = State::default();
                fill::<$n>(&mut s, seed);
                s
            }
        }
    };
    ($(#[$attr:meta])* $name:ident = ..= $n:literal) => {
        blocks! { @domain $(#[$attr])* $name, [..= $n],
            /// A random problem of `N` blocks from `seed`, the first `N` of the capacity:
            /// the same problem as the exactly-sized domain's `problem(seed)` for `N` blocks.
            /// Refused if `N` is past the capacity.
            pub fn problem<const N: usize>(seed: u64) -> Result<State, BuildError> {
                let mut s = State::build(Counts { block: N }, &[])?;
                fill::<N>(&mut s, seed);
                Ok(s)
            }
        }
    };
    (@domain $(#[$attr:meta])* $name:ident, [$($objects:tt)+], $problem:item) => {
        $(#[$attr])*
        #[rae_macros::domain]
        pub mod $name {
            state! {
                /// The blocks.
                type Block = $($objects)+;
                /// What block `b` sits on: another block, the table, or the hand.
                pos(b: Block) -> Block | table | hand = table;
                /// Whether nothing is on block `b` (and it is not held).
                clear(b: Block) -> bool = true;
                /// The block in the hand.
                holding() -> Option<Block> = nil;
                /// Where block `b` must end (no command changes it).
                goal(b: Block) -> Block | table = table;
            }

            function! {
                /// Whether `b` and every block under it are in their goal places: down the
                /// tower, a loop of at most as many rounds as there are blocks.
                done(b: Block) -> bool = pos(b) == goal(b) && (goal(b) == table || done(goal(b)));
                /// Whether `b` is clear and not done: a block the methods may move.
                todo(b: Block) -> bool = clear(b) == true && !done(b);
            }

            action! {
                /// Take `b` from the table.
                pickup(b: Block)
                pre: pos(b) == table && clear(b) == true && holding() == nil
                eff { pos(b) = hand; clear(b) = false; holding() = b; }

                /// Take `b` from block `c`.
                unstack(b: Block, c: Block)
                pre: pos(b) == c && clear(b) == true && holding() == nil
                eff { pos(b) = hand; clear(b) = false; holding() = b; clear(c) = true; }

                /// Put the held `b` on the table.
                putdown(b: Block)
                pre: pos(b) == hand
                eff { pos(b) = table; clear(b) = true; holding() = nil; }

                /// Put the held `b` on the clear block `c`.
                stack(b: Block, c: Block)
                pre: pos(b) == hand && clear(c) == true
                eff { pos(b) = c; clear(b) = true; holding() = nil; clear(c) = false; }
            }

            task! {
                /// Move blocks until every one is in its goal place.
                move_blocks();
                /// Move `b` to `dest`.
                move_one(b: Block, dest: Block | table);
                /// Take `b` in the hand.
                get(b: Block);
                /// Put the held `b` on `dest`.
                put(b: Block, dest: Block | table);
            }

            method! {
                /// While some block is not done: a clear block whose goal place is ready (the
                /// table, or a clear block that is done) goes there; else a clear block that
                /// waits goes to the table.
                m_move_blocks() for move_blocks() {
                    loop {
                        if exists(|b: Block| todo(b)
                            && (goal(b) == table
                                || (goal(b) != table && done(goal(b)) && clear(goal(b)) == true)))
                        {
                            move_one(b, goal(b));
                        } else if exists(|b: Block| todo(b) && pos(b) != table) {
                            move_one(b, table);
                        } else {
                            break
                        }
                    }
                }

                /// Get it, then put it.
                m_move_one(b: Block, dest: Block | table) for move_one(b, dest) {
                    get(b);
                    put(b, dest)
                }

                /// From the table.
                m_get_pickup(b: Block) for get(b)
                pre: clear(b) == true && holding() == nil && pos(b) == table
                { pickup(b) }

                /// From the block under it.
                m_get_unstack(b: Block) for get(b)
                pre: clear(b) == true && holding() == nil && pos(b) != table
                { unstack(b, pos(b)) }

                /// On the table.
                m_put_down(b: Block, dest: Block | table) for put(b, dest)
                pre: holding() == b && dest == table
                { putdown(b) }

                /// On a block.
                m_put_stack(b: Block, dest: Block | table) for put(b, dest)
                pre: holding() == b && dest != table
                { stack(b, dest) }
            }

            $problem

            /// Sets the first `N` blocks of `s` to a random problem from `seed`: positions,
            /// clear and goals.
            fn fill<const N: usize>(s: &mut State, seed: u64) {
                let mut rng = super::Xorshift::new(seed);
                let start = super::towers::<N>(&mut rng);
                let goal = super::towers::<N>(&mut rng);
                let at = |i: usize| Block::nth(i).expect("in the type");
                for i in 0..N {
                    let b = at(i);
                    let on = |t: &[u16; N]| {
                        if t[i] == super::TABLE { TABLE } else { at(t[i] as usize) }
                    };
                    let _ = s.apply(&Fact::Pos { b, value: on(&start) });
                    let _ = s.apply(&Fact::Goal { b, value: on(&goal) });
                    let clear = !start.contains(&(i as u16));
                    let _ = s.apply(&Fact::Clear { b, value: clear });
                }
            }

            /// Whether every block is in its goal place in `s`.
            pub fn solved(s: &State) -> bool {
                Block::active(s).all(|b| s.pos(b) == s.goal(b))
            }
        }
    };
}

/// Marks "on the table" in a tower array.
const TABLE: u16 = u16::MAX;

/// A small deterministic generator (xorshift64*): problems are the same for a seed everywhere.
pub struct Xorshift(u64);

impl Xorshift {
    /// A generator from `seed` (0 is replaced: xorshift never leaves it).
    pub fn new(seed: u64) -> Self {
        Xorshift(if seed == 0 {
            0x9E37_79B9_7F4A_7C15
        } else {
            seed
        })
    }

    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        let mut x = self.0;
        x ^= x >> 12;
        x ^= x << 25;
        x ^= x >> 27;
        self.0 = x;
        x.wrapping_mul(0x2545_F491_4F6C_DD1D)
    }

    /// A number in `0..n` (`n` > 0).
    pub fn below(&mut self, n: usize) -> usize {
        (self.next_u64() % n as u64) as usize
    }
}

/// Random towers: the blocks shuffled, each put on the one before it with probability 0.7,
/// else on the table. Entry `i` is what block `i` sits on, or [`TABLE`].
fn towers<const N: usize>(rng: &mut Xorshift) -> [u16; N] {
    let mut order: [u16; N] = core::array::from_fn(|i| i as u16);
    for i in (1..N).rev() {
        order.swap(i, rng.below(i + 1));
    }
    let mut on = [TABLE; N];
    for k in 1..N {
        if rng.below(10) < 7 {
            on[order[k] as usize] = order[k - 1];
        }
    }
    on
}

blocks! {
    /// Ten blocks.
    b10 = 10
}

blocks! {
    /// A hundred blocks.
    b100 = 100
}

blocks! {
    /// Four hundred blocks.
    b400 = 400
}

blocks! {
    /// Up to four hundred blocks: a capacity type, whose problems set how many are active
    /// (`problem::<10>(seed)` is `b10::problem(seed)`). Scans, quantifiers and instances cost
    /// the active count, not the capacity.
    upto400 = ..= 400
}
