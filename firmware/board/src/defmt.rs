//! A [`Trace`] that logs the engine's events through `defmt`, for a board debugged over RTT
//! (probe-rs reads the frames and prints them on the host). Enabled by the `defmt` feature;
//! the board's binary links a transport (`defmt-rtt`) and `defmt.x`.
//!
//! Numbers (stacks, depths, command ids) go as defmt's compact integers; the domain's tasks,
//! methods, commands and facts, and the core's statuses and outcomes, go through their
//! `Display` (`Display2Format`): formatted on the device, which costs flash and time, but a
//! debugging build pays that, not the deployed one.

use defmt::Display2Format as D2F;
use rae_core::{Domain, Event, Trace};

/// The engine's events as defmt log frames, at `debug` level (`info` for outcomes, `warn` for
/// failures and capacities that ran out).
pub struct Defmt;

impl<D: Domain> Trace<D> for Defmt {
    fn record(&mut self, event: &Event<'_, D>) {
        match event {
            Event::Read { task } => defmt::debug!("read {}", D2F(*task)),
            Event::Push {
                stack,
                depth,
                task,
                method,
                retry,
            } => defmt::debug!(
                "s{=u16} push {=usize} {} by {} (retry {=bool})",
                stack.0,
                depth,
                D2F(*task),
                D2F(*method),
                retry
            ),
            Event::Assign { stack, fact } => {
                defmt::debug!("s{=u16} assign {}", stack.0, D2F(*fact))
            }
            Event::Trigger { stack, id, command } => {
                defmt::debug!("s{=u16} trigger {} #{=u16}", stack.0, D2F(*command), id.0)
            }
            Event::Status { stack, id, status } => {
                defmt::debug!("s{=u16} #{=u16} {}", stack.0, id.0, D2F(status))
            }
            Event::TriggerFailed {
                stack,
                command,
                error,
            } => defmt::warn!(
                "s{=u16} trigger {} failed: {}",
                stack.0,
                D2F(*command),
                D2F(error)
            ),
            Event::Fail {
                stack,
                method,
                failure,
            } => defmt::warn!("s{=u16} {} failed: {}", stack.0, D2F(*method), D2F(failure)),
            Event::NoCandidate { stack, task } => {
                defmt::warn!("s{=u16} no candidate for {}", stack.0, D2F(*task))
            }
            Event::Retry {
                stack,
                task,
                failed,
                tried,
            } => defmt::debug!(
                "s{=u16} retry {} after {} ({=usize} tried)",
                stack.0,
                D2F(*task),
                D2F(*failed),
                tried
            ),
            Event::GoalReached { stack, task } => {
                defmt::debug!("s{=u16} goal {} holds", stack.0, D2F(*task))
            }
            Event::Cancel { stack, id } => defmt::debug!("s{=u16} cancel #{=u16}", stack.0, id.0),
            Event::Split {
                stack,
                first,
                count,
            } => defmt::debug!(
                "s{=u16} split into {=u8} from s{=u16}",
                stack.0,
                count,
                first.0
            ),
            Event::Joined { stack } => defmt::debug!("s{=u16} joined", stack.0),
            Event::Suspended { stack, suspended } => {
                defmt::debug!("s{=u16} suspended {=bool}", stack.0, suspended)
            }
            Event::Pop { stack, method } => defmt::debug!("s{=u16} pop {}", stack.0, D2F(*method)),
            Event::Outcome {
                stack,
                task,
                outcome,
            } => defmt::info!(
                "s{=u16} {} {}",
                stack.map_or(u16::MAX, |s| s.0),
                D2F(outcome),
                D2F(*task)
            ),
            Event::Capacity { stack, capacity } => {
                defmt::warn!("s{=u16} {}", stack.map_or(u16::MAX, |s| s.0), D2F(capacity))
            }
            Event::Fact { fact, result } => {
                defmt::debug!("fact {} applied {=bool}", D2F(*fact), result.is_ok())
            }
            Event::UnknownStatus { id } => defmt::warn!("status for unknown #{=u16}", id.0),
            _ => defmt::debug!("event"),
        }
    }
}
