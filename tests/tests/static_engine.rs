//! An engine built at compile time: `Rae::new` is a `const fn`, so an engine whose domain has a
//! const initial state is a `static`'s initial value, and its state never passes through the
//! stack. The first domain here is written by hand, with a 64 KiB state, to show it; the
//! macro's domains have `State::INITIAL`, the state at its declared defaults, as that constant.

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
    const MAX_RESUME_OPS: u32 = 1;
    const MAX_INSTANCES: u32 = 1;
    type StacksFit<const STACKS: usize> = rae_core::AnyStacks<STACKS>;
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
    fn swap(_: &mut Big, _: &Unit) -> Result<Unit, RangeError> {
        Ok(Unit)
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

/// The slides' fetch domain at its declared defaults, evaluated at compile time.
static FETCH: Mutex<Rae<domains::fetch::Domain, 4, 16>> =
    Mutex::new(Rae::new(domains::fetch::State::INITIAL));

/// The large docks domain: a state of many arrays, as a constant too.
static DOCKS: Mutex<Rae<domains::docks::large::Domain, 4, 16>> =
    Mutex::new(Rae::new(domains::docks::large::State::INITIAL));

#[test]
fn a_generated_domains_initial_state_is_a_constant_at_its_defaults() {
    use domains::fetch::{State, LOC1, R1, UNKNOWN};
    assert_eq!(State::INITIAL, State::default());
    assert_eq!(State::INITIAL.loc(R1), Some(LOC1));
    assert_eq!(State::INITIAL.pos(domains::fetch::C2), Some(UNKNOWN));
    assert_eq!(
        DOCKS.lock().unwrap().state(),
        &domains::docks::large::State::default()
    );
}

#[test]
fn a_static_engine_of_a_generated_domain_acts_as_one_built_at_run_time() {
    use domains::fetch::sim::{FetchWorld, FOUND_LATER};
    use domains::fetch::Domain as Fetch;
    use rae_core::acting::sim::Sim;
    use rae_host::render::Recorder;
    let s = &FOUND_LATER;
    // The scenario starts from the declared defaults, as the static does.
    assert_eq!(s.initial_state(), domains::fetch::State::INITIAL);
    let mut in_static = FETCH.lock().unwrap();
    let mut on_stack: Rae<Fetch, 4, 16> = Rae::new(s.initial_state());
    let (mut a, mut b): (Sim<'_, Fetch, FetchWorld>, Sim<'_, Fetch, FetchWorld>) = (
        Sim::new(s.world(), s.script()).unwrap(),
        Sim::new(s.world(), s.script()).unwrap(),
    );
    let (mut ra, mut rb) = (Recorder::new(), Recorder::new());
    for _ in 0..100 {
        in_static.step(&mut a, &mut ra);
        on_stack.step(&mut b, &mut rb);
        if in_static.is_idle() && a.is_finished() {
            break;
        }
        a.tick();
        b.tick();
    }
    // c2 found at loc3 and taken, the same trace line for line.
    assert!(in_static.is_idle() && on_stack.is_idle());
    assert_eq!(a.outcomes(), (1, 0));
    assert_eq!(a.outcomes(), b.outcomes());
    assert!(!ra.lines().is_empty());
    assert_eq!(ra.lines(), rb.lines());
    assert_eq!(in_static.state(), on_stack.state());
}
