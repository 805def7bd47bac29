//! A read-only view of what a [`Recorder`] has built: its tree nodes and its stacks, for
//! drawings other than the text tree.

use super::{Node, Recorder};
use rae_core::StackId;

/// What a tree node stands for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum NodeKind {
    /// A task, subtask, event or goal.
    Task,
    /// A method instance chosen for a task (or a branch of `concurrent!`).
    Method,
    /// A command, an assignment, or a note such as "no candidate".
    Leaf,
}

/// One node of a refinement tree as it stands now.
#[derive(Clone, Debug)]
pub struct TreeNode<'a> {
    /// What it stands for.
    pub kind: NodeKind,
    /// Its name, as the text tree writes it.
    pub label: &'a str,
    /// How it ended or stands (the text tree's bracketed tail), if known yet.
    pub tag: Option<String>,
    /// Its children, as node numbers.
    pub children: &'a [usize],
}

impl Recorder {
    /// How many tree nodes there are; they are numbered from 0 in the order they appeared.
    pub fn node_count(&self) -> usize {
        self.nodes.len()
    }

    /// Node `n` (`n < node_count()`).
    pub fn node(&self, n: usize) -> TreeNode<'_> {
        match &self.nodes[n] {
            Node::Task {
                label,
                outcome,
                children,
            } => TreeNode {
                kind: NodeKind::Task,
                label,
                tag: outcome.map(|o| o.to_string()),
                children,
            },
            Node::Method {
                label,
                end,
                children,
            } => TreeNode {
                kind: NodeKind::Method,
                label,
                tag: end.clone(),
                children,
            },
            Node::Leaf { label, status } => TreeNode {
                kind: NodeKind::Leaf,
                label,
                tag: status.clone(),
                children: &[],
            },
        }
    }

    /// The root of every stack's tree, in the order the stacks were created.
    pub fn roots(&self) -> &[(StackId, usize)] {
        &self.roots
    }

    /// The entries of every stack now, bottom first, as (task node, method node); a stack
    /// that is empty, or a branch that is over, has none.
    pub fn stacks(&self) -> impl Iterator<Item = (StackId, &[(usize, usize)])> + '_ {
        self.paths.iter().map(|(id, path)| {
            let base = self.bases.get(id).copied().unwrap_or(0).min(path.len());
            (*id, &path[base..])
        })
    }
}
