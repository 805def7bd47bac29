//! The pictures' data and files for the slides' fetch trace, without a browser.

use domains::fetch::sim::{GOAL_SEARCH, SENSOR_FAILURE};
use rae_core::StackId;
use rae_host::history::Tone;
use rae_host::picture::{self, page, Run};

fn slides() -> Run {
    let report = rae_host::run::fetch(&SENSOR_FAILURE, 200);
    Run {
        title: "fetch / sensor-failure".into(),
        metrics: report.recorder.metrics.to_string(),
        history: report.history,
    }
}

#[test]
fn the_history_follows_the_slides_tick_by_tick() {
    let h = slides().history;
    let ticks: Vec<u32> = h.moments.iter().map(|m| m.tick).collect();
    assert_eq!(ticks, [0, 1, 2, 3, 4]);
    assert_eq!(h.events.len(), 11, "one entry per log line");
    let node = |label: &str| {
        h.nodes
            .iter()
            .position(|n| n.label == label)
            .unwrap_or_else(|| panic!("no node {label}"))
    };
    let perceive = &h.nodes[node("perceive(loc1)")];
    assert_eq!(h.events[perceive.born].text, "s0 trigger perceive(loc1) #1");
    assert_eq!(perceive.last().1, Tone::Failed);
    let move_to = &h.nodes[node("move_to(r1, loc1)")];
    let tags: Vec<&str> = move_to.changes.iter().map(|(_, t, _)| t.as_str()).collect();
    assert_eq!(tags, ["running", "done"]);
    // At tick 1 the stack holds search over fetch and waits for move_to.
    let t1 = &h.moments[1].stacks;
    assert_eq!(t1.len(), 1);
    let labels: Vec<(&str, &str)> = t1[0]
        .entries
        .iter()
        .map(|(t, m, _)| (h.nodes[*t].label.as_str(), h.nodes[*m].label.as_str()))
        .collect();
    assert_eq!(
        labels,
        [
            ("fetch(r1, c2)", "m_fetch(r1, c2)"),
            ("search(r1, c2)", "m_search(r1, c2)")
        ]
    );
    assert_eq!(
        t1[0].waiting.as_deref(),
        Some("move_to(r1, loc1) #0 triggered")
    );
    assert!(
        h.moments[4].stacks.is_empty(),
        "both entries popped by Retry"
    );
    let spans: Vec<(usize, u32, u32)> = h.spans.iter().map(|s| (s.depth, s.from, s.to)).collect();
    assert_eq!(spans, [(0, 0, 4), (1, 0, 4)]);
    assert!(h.spans.iter().all(|s| s.stack == StackId(0)));
}

#[test]
fn the_page_loads_nothing_from_outside() {
    let html = page::html("rae · fetch", &[slides()]);
    for outside in ["src=", "href=", "url(", "@import", "<link"] {
        assert!(!html.contains(outside), "the page has {outside}");
    }
    // The only address is the SVG namespace, which names and loads nothing.
    assert_eq!(
        html.matches("http").count(),
        html.matches("xmlns=\"http://www.w3.org/2000/svg\"").count()
    );
    assert!(html.contains("data-label=\"perceive(loc1)\""));
}

#[test]
fn the_svg_files_hold_every_node_and_every_instance() {
    let runs = [slides()];
    let trees = picture::trees_file(&runs);
    assert!(trees.starts_with("<?xml"));
    for label in [
        "fetch(r1, c2)",
        "m_fetch(r1, c2)",
        "search(r1, c2)",
        "m_search(r1, c2)",
        "move_to(r1, loc1)",
        "perceive(loc1)",
    ] {
        assert!(trees.contains(&format!(">{label}</text>")), "{label}");
    }
    assert!(trees.contains("class=\"node leaf failed\""));
    let agenda = picture::agenda_file(&runs);
    assert_eq!(agenda.matches("<g class=\"span failed\">").count(), 2);
    assert!(agenda.contains(">m_search(r1, c2)</text>"));
}

#[test]
fn a_goal_that_holds_is_coloured_as_a_goal_and_no_longer_waited_on() {
    let h = rae_host::run::fetch(&GOAL_SEARCH, 200).history;
    let goal = h
        .nodes
        .iter()
        .find(|n| n.label == "known(c2)")
        .expect("the goal's node");
    assert_eq!(goal.last(), ("goal reached", Tone::Goal));
    let reached = h
        .events
        .iter()
        .position(|e| e.text.contains("goal known(c2) holds"))
        .expect("the goal is reached");
    let moment = h
        .moments
        .iter()
        .find(|m| m.lines > reached)
        .expect("a moment after the goal");
    assert!(moment.stacks.iter().all(|s| s.waiting.is_none()));
}
