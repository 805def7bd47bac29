//! A robot chosen by `pre: !busy(r)` and claimed by the body's first step: two stacks that
//! choose in the same tick take the same robot; `reserves: r` makes it one step.
#![deny(warnings)]

#[rae_macros::domain]
mod d {
    state! {
        /// Robots.
        type Robot = { r1, r2 };
        /// Jobs.
        type Job = { j1, j2 };
        /// Whether robot `r` has a job.
        busy(r: Robot) -> bool = false;
    }
    action! {
        /// `r` does `j`, and is free again.
        work(r: Robot, j: Job)
        eff { busy(r) = false; }
    }
    task! {
        /// Do `j`.
        #[external]
        job(j: Job);
    }
    method! {
        /// A free robot does it.
        m_job(j: Job, r: Robot) for job(j) pre: !busy(r) {
            busy(r) = true;
            work(r, j);
        }
    }
}

fn main() {}
