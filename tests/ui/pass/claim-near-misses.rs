//! What the check of claims written by hand must not report: a claim with `reserves:`, a mark
//! set after another step, a value the `pre:` still accepts, and a parameter the task binds.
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
        /// Jobs robot `r` did.
        done(r: Robot) -> u8 in 0..=9 = 0;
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
        /// Do `j` with `r`.
        #[external]
        job_with(j: Job, r: Robot);
    }
    method! {
        /// Held from the choice on.
        m_job(j: Job, r: Robot) for job(j) reserves: r pre: !busy(r) {
            busy(r) = true;
            work(r, j);
        }
        /// A step before the mark: a hand claim that is not the method's first step.
        m_job_later(j: Job, r: Robot) for job(j) pre: !busy(r) && done(r) < 9 {
            work(r, j);
            busy(r) = true;
        }
        /// The count the `pre:` reads still passes after the step.
        m_count(j: Job, r: Robot) for job(j) pre: done(r) < 5 {
            done(r) = 1;
            work(r, j);
        }
        /// The task names the robot: nothing is chosen.
        m_with(j: Job, r: Robot) for job_with(j, r) pre: !busy(r) {
            busy(r) = true;
            work(r, j);
        }
    }
}

fn main() {}
