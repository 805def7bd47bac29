//! The task-graph depth analysis: how deep the methods can nest tasks.

use super::*;
use crate::analyse::Model;

/// The longest chain of tasks the bodies can nest without repeating one, counted in entries:
/// the least `DEPTH` a stack needs before recursion starts. `Rae` checks it at compile time.
pub fn min_depth(m: &Model, lowered: &[Lowered]) -> usize {
    let n = m.tasks.len();
    let mut edges = vec![std::collections::BTreeSet::new(); n];
    for (mi, l) in m.methods.iter().zip(lowered) {
        for b in &l.blocks {
            if let Term::Task { task, .. } = b.term {
                edges[mi.target].insert(task);
            }
        }
    }
    fn longest(
        t: usize,
        edges: &[std::collections::BTreeSet<usize>],
        seen: &mut Vec<bool>,
    ) -> usize {
        seen[t] = true;
        let mut below = 0;
        for &u in &edges[t] {
            if !seen[u] {
                below = below.max(longest(u, edges, seen));
            }
        }
        seen[t] = false;
        1 + below
    }
    let min_depth = |t| longest(t, &edges, &mut vec![false; n]);
    (0..n).map(min_depth).max().unwrap_or(1)
}
