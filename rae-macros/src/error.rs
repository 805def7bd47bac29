//! What a failed check returns.

/// An error was found and pushed into the stage's collector: the caller stops the construct
/// at hand and goes on with the next, so that every error is reported in one run.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Reported;

/// A warning the generated code makes rustc give at `span`: what may be meant, unlike an
/// error, which is certain to be wrong.
#[derive(Clone)]
pub struct Warning {
    pub span: proc_macro2::Span,
    /// The name of the deprecated item that carries it: what the warning is about.
    pub item: &'static str,
    pub note: String,
}

/// Every warning's item name: what `#[allow(..)]` on a declaration may name (see `allow`).
pub const WARNINGS: &[&str] = &[
    "claim_written_by_hand",
    "command_that_cannot_apply_here",
    "concurrent_branches_that_are_the_same",
    "detour_tried_first",
    "effect_that_its_pre_makes_void",
    "event_the_wire_refuses",
    "frame_that_is_large",
    "goal_method_that_cannot_end_with_its_goal",
    "goal_that_nothing_can_make_hold",
    "goal_whose_callers_need_its_opposite",
    "hold_taken_and_not_given_back",
    "hold_taken_without_waiting",
    "method_after_which_its_caller_cannot_go_on",
    "method_copies_another",
    "method_that_needs_its_goal",
    "method_that_does_nothing",
    "method_that_hides_a_later_one",
    "new_symbol_near_a_known_one",
    "no_method_refines_this",
    "parameter_that_nothing_reads",
    "priority_that_cannot_matter",
    "race_between_concurrent_branches",
    "range_with_one_value",
    "recursion_without_a_way_out",
    "relation_that_always_holds",
    "rigid_data_that_looks_half_edited",
    "state_that_is_large",
    "step_after_its_goal_holds",
    "stop_that_nothing_can_change",
    "wait_for_what_only_this_method_changes",
    "test_whose_value_is_fixed",
    "timeout_that_cannot_matter",
    "steps_in_the_wrong_order",
    "value_that_nothing_writes",
    "wait_that_only_its_own_later_steps_end",
];
