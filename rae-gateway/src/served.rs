//! The platform a controller's engine acts through, at the gateway: a simulated world (the
//! domain's [`World`]) whose external tasks are not scripted but arrive while it runs, from
//! Zenoh ([`Served::give`]). What the engine does is seen by the gateway at the endpoint that
//! serves this platform over the link (`fleet`), so the platform itself only carries commands
//! out and delivers their ends.

use rae_core::acting::sim::World;
use rae_core::{CommandId, Domain, ErrorKind, Input, Platform, Status};
use std::collections::VecDeque;

/// A world served to an engine, its tasks given at run time.
pub struct Served<D: Domain, W> {
    world: W,
    now: u32,
    /// Commands carried out, with the tick their end is due.
    running: Vec<(CommandId, D::Command, u32)>,
    inbox: VecDeque<Input<D>>,
}

impl<D: Domain, W: World<D>> Served<D, W> {
    /// `world` served from tick 0, the engine told `known` first.
    pub fn new(world: W, known: &[D::Fact]) -> Self {
        Served {
            world,
            now: 0,
            running: Vec::new(),
            inbox: known.iter().cloned().map(Input::Fact).collect(),
        }
    }

    /// A new external task, for the engine.
    pub fn give(&mut self, task: D::Task) {
        self.inbox.push_back(Input::Task(task));
    }

    /// Moves time on by one tick.
    pub fn tick(&mut self) {
        self.now = self.now.saturating_add(1);
    }

    /// Whether a command runs or an input waits: the world has something to do.
    pub fn busy(&self) -> bool {
        !self.running.is_empty() || !self.inbox.is_empty()
    }

    /// The ends of the commands due now, in trigger order: their facts, then their status.
    fn deliver_due(&mut self) {
        while let Some(k) = self.running.iter().position(|r| r.2 <= self.now) {
            let (id, command, _) = self.running.remove(k);
            let Served { world, inbox, .. } = self;
            let status = match world.finish(&command, &mut |f| inbox.push_back(Input::Fact(f))) {
                Ok(()) => Status::Done,
                Err(reason) => Status::Failed(reason),
            };
            self.inbox.push_back(Input::Status(id, status));
        }
    }
}

impl<D: Domain, W: World<D>> Platform<D> for Served<D, W> {
    type Error = ErrorKind;

    fn trigger(&mut self, id: CommandId, command: &D::Command) -> Result<(), ErrorKind> {
        let due = self.now.saturating_add(self.world.duration(command).max(1));
        self.running.push((id, command.clone(), due));
        Ok(())
    }

    fn poll(&mut self) -> Option<Input<D>> {
        self.deliver_due();
        self.inbox.pop_front()
    }

    fn cancel(&mut self, id: CommandId) {
        self.running.retain(|(i, ..)| *i != id);
    }

    fn now(&self) -> Option<u32> {
        Some(self.now)
    }
}
