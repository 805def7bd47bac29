//! A large `bool` relation is stored a bit per cell: a 2,048 × 2,048 relation takes 512 KiB of
//! the state, not 4 MiB, and reads, facts, `Domain::swap` (the planners' undo trail), the wire
//! encoding, `State::build` and the copy of the active objects work as they do on bytes.

use rae_core::wire::{Codec, Reader, Writer};
use rae_core::Domain as _;

#[rae_macros::domain]
mod graph {
    state! {
        /// The nodes: up to 2,048 per problem.
        type Node = ..=2048;
        /// Whether there is an edge from `a` to `b`: 2,048 × 2,048 cells.
        #[allow(state_that_is_large)]
        edge(a: Node, b: Node) -> bool = false;
        /// Whether `a` is still to visit: 2,048 cells, each true at first.
        open(a: Node) -> bool = true;
        /// Whether the walk has begun: one cell, a byte.
        begun() -> bool = false;
        /// The nodes a problem marks, given when the state is built.
        rigid marked(a: Node);
    }
    action! {
        /// Draws the edge from `a` to `b`.
        connect(a: Node, b: Node) eff { edge(a, b) = true; }
    }
    task! {
        /// Joins `a` to `b`.
        join(a: Node, b: Node);
    }
    method! {
        m_join(a: Node, b: Node) for join(a, b) pre: marked(a) && open(b) { connect(a, b) }
    }
}

use graph::*;

/// Runs `f` on a thread with room for a few states of half a MiB on its stack.
fn roomy(f: impl FnOnce() + Send + 'static) {
    std::thread::Builder::new()
        .stack_size(64 << 20)
        .spawn(f)
        .expect("a thread")
        .join()
        .expect("the check passes");
}

#[test]
fn the_relations_take_a_bit_per_cell() {
    let edge = 2048 * 2048 / 8;
    let bits = edge + 2048 * 2 / 8;
    let size = std::mem::size_of::<State>();
    // The relations' bits, the one byte of `begun` and the active count: a few bytes more,
    // nowhere near the 4 MiB of a byte per cell.
    assert!(size >= bits && size <= bits + 16, "{size} bytes");
    assert_eq!(Domain::STATE_BYTES, size);
}

#[test]
fn facts_swap_and_the_wire_read_and_write_single_cells() {
    roomy(|| {
        let counts = Counts { node: 2048 };
        let (a, b) = (Node::nth(2047).unwrap(), Node::nth(5).unwrap());
        let mut s = State::build(counts, &[Given::Marked { a }]).unwrap();
        assert_eq!(s.marked(a), Some(true));
        assert_eq!(s.marked(b), Some(false));
        assert_eq!(s.open(b), Some(true));
        assert_eq!(s.begun(), Some(false));
        let fact = Fact::Edge { a, b, value: true };
        let undo = Domain::swap(&mut s, &fact).unwrap();
        assert_eq!(undo, Fact::Edge { a, b, value: false });
        assert_eq!(s.edge(a, b), Some(true));
        // Only that cell: its neighbours in the same byte and the transposed cell are unset.
        assert_eq!(s.edge(b, a), Some(false));
        assert_eq!(s.edge(a, Node::nth(4).unwrap()), Some(false));
        assert_eq!(s.edge(a, Node::nth(6).unwrap()), Some(false));
        Domain::swap(&mut s, &undo).unwrap();
        assert_eq!(s.edge(a, b), Some(false));
        // A fact's encoding is its parameters and value, whatever the storage.
        let mut buf = [0u8; 16];
        let mut w = Writer::new(&mut buf);
        fact.encode(&mut w).unwrap();
        let n = w.len();
        let decoded = Fact::decode(&mut Reader::new(&buf[..n])).unwrap();
        assert_eq!(decoded, fact);
        s.apply(&decoded).unwrap();
        assert_eq!(s.edge(a, b), Some(true));
        s.apply(&Fact::Open { a: b, value: false }).unwrap();
        assert_eq!(s.open(b), Some(false));
        assert_eq!(s.open(a), Some(true));
    });
}

#[test]
fn build_refuses_a_tuple_given_twice_and_copies_only_active_cells() {
    roomy(|| {
        let a = Node::nth(3).unwrap();
        let twice = State::build(
            Counts { node: 8 },
            &[Given::Marked { a }, Given::Marked { a }],
        );
        assert!(matches!(
            twice,
            Err(BuildError::Twice {
                first: 0,
                again: 1,
                ..
            })
        ));
        let mut small = State::build(Counts { node: 8 }, &[]).unwrap();
        let mut large = State::build(Counts { node: 100 }, &[Given::Marked { a }]).unwrap();
        let (x, y) = (Node::nth(99).unwrap(), Node::nth(7).unwrap());
        large
            .apply(&Fact::Edge {
                a: x,
                b: y,
                value: true,
            })
            .unwrap();
        large
            .apply(&Fact::Edge {
                a: y,
                b: x,
                value: true,
            })
            .unwrap();
        small.clone_from(&large);
        assert_eq!(small, large);
        assert_eq!(small.edge(x, y), Some(true));
        let mut back = State::build(Counts { node: 8 }, &[]).unwrap();
        large.clone_from(&back);
        assert_eq!(large, back);
        back.clone_from(&State::build(Counts { node: 8 }, &[]).unwrap());
        assert_eq!(large.edge(y, x), Some(false));
    });
}
