//! The later constructs compile and mean what they say: command models, goals with `achieve`,
//! `concurrent!`, `wait_until`, `stop:` and priorities.

#[rae_macros::domain]
mod d {
    state! {
        /// Lamps.
        type Lamp = { l1, l2 };
        /// Brightness.
        level(l: Lamp) -> u8 in 0..=3 = 0;
        /// Whether the power is on.
        power() -> bool = true;
    }
    action! {
        /// One step brighter.
        brighter(l: Lamp) pre: level(l) < 3 && power() eff { level(l) = level(l) + 1; }
        /// Without a model.
        blink(l: Lamp);
    }
    task! {
        /// Light both lamps.
        light_both() priority 2;
    }
    goal! {
        /// `l` is bright.
        bright(l: Lamp) = level(l) >= 2;
    }
    method! {
        /// Both at once.
        m_both() for light_both() {
            concurrent! {
                { achieve(bright(l1)) }
                { achieve(bright(l2)); blink(l2) }
            }
            wait_until(power() == true)
        }
        /// Brighten until bright; stop if the power goes.
        m_bright(l: Lamp) for bright(l) stop: power() == false {
            brighter(l);
            brighter(l);
            brighter(l)
        }
    }
}

use d::*;
use rae_core::plan::{PlanOutcome, Serpe};
use rae_core::{Domain as _, Kind};

fn main() {
    assert_eq!(Domain::kind(&Task::Bright { l: L1 }), Kind::Goal);
    assert_eq!(Domain::priority(&Task::LightBoth {}), 2);
    let mut s = State::default();
    assert!(!Domain::holds(&Task::Bright { l: L1 }, &s));
    s.apply(&Fact::Level { l: L1, value: 2 }).unwrap();
    assert!(Domain::holds(&Task::Bright { l: L1 }, &s));
    // SeRPE plans a goal, stopping once it holds.
    let mut serpe: Serpe<Domain, 4, 8> = Serpe::new();
    assert_eq!(serpe.run(&Task::Bright { l: L2 }, &State::default(), &[], 100), PlanOutcome::Found);
    assert_eq!(serpe.plan().len(), 2);
    // It refuses the concurrent branches, which IRT follows until it meets `blink`.
    assert_eq!(serpe.run(&Task::LightBoth {}, &State::default(), &[], 100), PlanOutcome::Concurrent);
    let mut irt: Serpe<Domain, 4, 16, 3> = Serpe::new();
    assert_eq!(irt.run_interleaved(&Task::LightBoth {}, &State::default(), false, 100), PlanOutcome::NoModel(Command::Blink { l: L2 }));
}
