//! An engine built at compile time: `Rae::new` is a `const fn`, so an engine whose domain has a
//! const initial state is a `static`'s initial value, and its state never passes through the
//! stack. The domain here is written by hand, with a 64 KiB state, to show it.

use rae_core::wire::{Codec, Full, Reader, Writer};
use rae_core::{CommandId, Input, Outcome, Platform, Rae};
use rae_core::{Coroutine, Domain, InstanceId, Kind, ModelError, RangeError, Step};
use std::convert::Infallible;
use std::fmt;
use std::sync::Mutex;

/// A state too large for a small controller's stack.
#[derive(Clone, Debug, PartialEq)]
struct Big([u8; 1 << 16]);

impl Big {
    const INITIAL: Big = Big([0; 1 << 16]);
}

impl Default for Big {
    fn default() -> Self {
        Big::INITIAL
    }
}

/// The one task, the one fact and the one method instance of the domain.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Unit;

impl fmt::Display for Unit {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("unit")
    }
}

impl Codec for Unit {
    const MAX_SIZE: usize = 0;
    fn encode(&self, _: &mut Writer<'_>) -> Result<(), Full> {
        Ok(())
    }
    fn decode(_: &mut Reader<'_>) -> Option<Self> {
        Some(Unit)
    }
}

/// The method: its body is done at once.
impl Coroutine<Tiny> for Unit {
    fn resume(&mut self, _: &Big) -> Step<Tiny> {
        Step::Done
    }
    fn resume_branch(&mut self, _: u8, _: &Big) -> Step<Tiny> {
        Step::Done
    }
    fn stopped(&self, _: &Big) -> bool {
        false
    }
    fn has_stop(&self) -> bool {
        false
    }
    fn task(&self) -> Unit {
        Unit
    }
    fn instance(&self) -> InstanceId {
        InstanceId(0)
    }
}

struct Tiny;

impl Domain for Tiny {
    const NAME: &'static str = "tiny";
    const HASH: u32 = 0;
    const MIN_DEPTH: usize = 1;
    const MAX_EFFECTS: usize = 0;
    type State = Big;
    type Task = Unit;
    type Command = Unit;
    type Fact = Unit;
    type Method = Unit;
    fn kind(_: &Unit) -> Kind {
        Kind::Task
    }
    fn priority(_: &Unit) -> u8 {
        0
    }
    fn holds(_: &Unit, _: &Big) -> bool {
        false
    }
    fn next_instance(_: &Unit, _: &Big, from: u16) -> Option<(InstanceId, Unit)> {
        (from == 0).then_some((InstanceId(0), Unit))
    }
    fn model(_: &Unit, _: &Big, _: &mut dyn FnMut(Unit)) -> Result<(), ModelError> {
        Err(ModelError::NoModel)
    }
    fn apply(_: &mut Big, _: &Unit) -> Result<(), RangeError> {
        Ok(())
    }
}

/// Evaluated at compile time: the engine and its 64 KiB state are the static's initial bytes.
static ENGINE: Mutex<Rae<Tiny, 1, 1>> = Mutex::new(Rae::new(Big::INITIAL));

/// One task, then silence; remembers the outcome.
struct Once(Option<Unit>, Option<Outcome>);

impl Platform<Tiny> for Once {
    type Error = Infallible;
    fn trigger(&mut self, _: CommandId, _: &Unit) -> Result<(), Infallible> {
        Ok(())
    }
    fn poll(&mut self) -> Option<Input<Tiny>> {
        self.0.take().map(Input::Task)
    }
    fn report(&mut self, _: &Unit, outcome: Outcome) {
        self.1 = Some(outcome);
    }
}

#[test]
fn an_engine_in_a_static_acts_in_place() {
    let mut rae = ENGINE.lock().unwrap();
    let mut platform = Once(Some(Unit), None);
    // Read and pushed; the body is done at the first Progress.
    rae.step(&mut platform, &mut ());
    assert_eq!(platform.1, Some(Outcome::Accomplished));
    assert!(rae.is_idle());
    assert_eq!(rae.state(), &Big::INITIAL);
}
