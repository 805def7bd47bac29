//! Pictures of runs: the refinement trees and the agenda over time as SVG, and one
//! self-contained HTML page that steps through the ticks (see [`page`]).
//!
//! The trees keep one layout for the whole run, drawn at the end; the page hides the nodes not
//! born yet and recolours the others as it steps, so nothing moves while one steps.

use crate::history::{History, Kind};
use crate::render::NodeKind;
use std::fmt::Write as _;

pub mod page;

/// One run to draw.
#[derive(Clone, Debug)]
pub struct Run {
    /// What it was: the domain, the scenario and what it is about.
    pub title: String,
    /// Its figures, in words.
    pub metrics: String,
    /// What it did.
    pub history: History,
}

/// The styles the SVG pictures use; the page includes them too.
pub const STYLE: &str = include_str!("picture/style.css");

// Sizes in pixels. The labels are monospace so a box's width follows from its text.
const LABEL_CHAR: f64 = 7.8;
const TAG_CHAR: f64 = 6.6;
const BOX_H: f64 = 40.0;
const LEVEL: f64 = 68.0;
const GAP: f64 = 16.0;
const TOP: f64 = 30.0;

/// Escapes text for XML and HTML.
pub fn escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&#39;"),
            c => out.push(c),
        }
    }
    out
}

/// Where each node's box goes: its centre's x, its top, its width.
struct Layout {
    boxes: Vec<Option<(f64, f64, f64)>>,
    width: f64,
    height: f64,
    /// Each root's stack caption and where it goes.
    captions: Vec<(String, f64)>,
}

fn box_width(h: &History, n: usize) -> f64 {
    let seen = &h.nodes[n];
    let tag = seen
        .changes
        .iter()
        .map(|(_, t, _)| t.chars().count())
        .max()
        .unwrap_or(0);
    (seen.label.chars().count() as f64 * LABEL_CHAR).max(tag as f64 * TAG_CHAR) + 20.0
}

/// The width a node's subtree takes, its children's first.
fn measure(h: &History, n: usize, widths: &mut [f64], span: &mut [f64]) {
    widths[n] = box_width(h, n);
    let kids = &h.nodes[n].children;
    let mut sum = GAP * kids.len().saturating_sub(1) as f64;
    for c in kids {
        measure(h, *c, widths, span);
        sum += span[*c];
    }
    span[n] = widths[n].max(sum);
}

fn layout(h: &History) -> Layout {
    let count = h.nodes.len();
    let mut widths = vec![0.0; count];
    let mut span = vec![0.0; count];
    let mut deepest = 0;
    let mut boxes = vec![None; count];
    let mut captions = Vec::new();
    let mut left = 12.0;
    for (stack, root) in &h.roots {
        measure(h, *root, &mut widths, &mut span);
        let caption = if stack.0 == u16::MAX {
            "not on the agenda".to_string()
        } else {
            format!("stack {stack}")
        };
        captions.push((caption, left));
        let mut todo = vec![(*root, left, 0usize)];
        while let Some((n, l, depth)) = todo.pop() {
            deepest = deepest.max(depth);
            let kids = &h.nodes[n].children;
            let sum: f64 = kids.iter().map(|c| span[*c]).sum::<f64>()
                + GAP * kids.len().saturating_sub(1) as f64;
            // Children side by side, centred under their parent.
            let mut x = l + (span[n] - sum) / 2.0;
            for c in kids {
                todo.push((*c, x, depth + 1));
                x += span[*c] + GAP;
            }
            boxes[n] = Some((l + span[n] / 2.0, TOP + depth as f64 * LEVEL, widths[n]));
        }
        left += span[*root] + 3.0 * GAP;
    }
    Layout {
        boxes,
        width: (left - 2.0 * GAP).max(200.0),
        height: TOP + deepest as f64 * LEVEL + BOX_H + 12.0,
        captions,
    }
}

fn kind_class(kind: NodeKind) -> &'static str {
    match kind {
        NodeKind::Task => "task",
        NodeKind::Method => "method",
        NodeKind::Leaf => "leaf",
    }
}

/// The refinement trees at the end of a run as an SVG element; `standalone` puts the styles
/// inside it, for an element shown on its own.
pub fn trees_svg(h: &History, standalone: bool) -> String {
    let lay = layout(h);
    let mut out = String::new();
    let _ = write!(
        out,
        r#"<svg xmlns="http://www.w3.org/2000/svg" class="trees" width="{w:.0}" height="{ht:.0}" viewBox="0 0 {w:.0} {ht:.0}">"#,
        w = lay.width,
        ht = lay.height
    );
    if standalone {
        let _ = write!(out, "<style>{STYLE}</style>");
    }
    for (caption, x) in &lay.captions {
        let _ = write!(
            out,
            r#"<text class="caption" x="{x:.1}" y="14">{}</text>"#,
            escape(caption)
        );
    }
    out.push_str(r#"<g class="edges">"#);
    for (n, seen) in h.nodes.iter().enumerate() {
        let Some((px, py, _)) = lay.boxes[n] else {
            continue;
        };
        for c in &seen.children {
            let Some((cx, cy, _)) = lay.boxes[*c] else {
                continue;
            };
            let (y0, y1) = (py + BOX_H, cy);
            let mid = (y0 + y1) / 2.0;
            let _ = write!(
                out,
                r#"<path class="edge" data-n="{c}" d="M{px:.1} {y0:.1} C{px:.1} {mid:.1} {cx:.1} {mid:.1} {cx:.1} {y1:.1}"/>"#
            );
        }
    }
    out.push_str("</g>");
    for (n, seen) in h.nodes.iter().enumerate() {
        // A node no stack's tree reaches is not drawn.
        let Some((cx, y, w)) = lay.boxes[n] else {
            continue;
        };
        let (tag, tone) = seen.last();
        let _ = write!(
            out,
            r#"<g class="node {} {}" data-n="{n}" data-label="{}" data-y="{y:.1}"><title>{}</title><rect x="{:.1}" y="{y:.1}" width="{w:.1}" height="{BOX_H}" rx="{}"/><text class="label" x="{cx:.1}" y="{:.1}">{}</text><text class="tag" x="{cx:.1}" y="{:.1}">{}</text></g>"#,
            kind_class(seen.kind),
            tone.class(),
            escape(&seen.label),
            escape(&seen.label),
            cx - w / 2.0,
            if seen.kind == NodeKind::Leaf { 3 } else { 10 },
            // A label alone sits in the middle of its box.
            y + if tag.is_empty() { 25.0 } else { 17.0 },
            escape(&seen.label),
            y + 32.0,
            escape(tag),
        );
    }
    out.push_str("</svg>");
    out
}

// The agenda chart's sizes.
const LANE_LABEL: f64 = 56.0;
const ROW: f64 = 20.0;
const MARKS: f64 = 14.0;
const AXIS: f64 = 22.0;

/// The pixels per tick of the agenda chart of a run that lasted `ticks`.
fn tick_width(ticks: u32) -> f64 {
    (900.0 / (ticks + 1) as f64).clamp(6.0, 90.0)
}

/// The agenda over time as an SVG element: one lane per stack, one row per depth, a bar for
/// each method instance from its push to its pop, coloured by how it ended; above each lane,
/// a mark at each tick where something was read, retried, failed or reached.
pub fn agenda_svg(h: &History, standalone: bool) -> String {
    let chart = Chart::of(h);
    let (width, height, tw) = (chart.width, chart.height, chart.tw);
    let mut out = String::new();
    let _ = write!(
        out,
        r#"<svg xmlns="http://www.w3.org/2000/svg" class="agenda" width="{width:.0}" height="{height:.0}" viewBox="0 0 {width:.0} {height:.0}" data-x0="{LANE_LABEL}" data-tw="{tw:.3}">"#
    );
    if standalone {
        let _ = write!(out, "<style>{STYLE}</style>");
    }
    chart.axis(&mut out, h);
    chart.marks(&mut out, h);
    chart.lanes(&mut out, h);
    chart.gaps(&mut out, h);
    // The cursor, and a veil over the ticks after it; the page moves both.
    let x = LANE_LABEL + h.last_tick as f64 * tw + tw / 2.0;
    let _ = write!(
        out,
        r#"<rect class="later" x="{:.1}" y="{:.1}" width="0" height="{:.1}"/><line class="cursor" x1="{x:.1}" x2="{x:.1}" y1="{:.1}" y2="{height:.1}"/></svg>"#,
        x + tw / 2.0,
        AXIS - 4.0,
        height - AXIS + 4.0,
        AXIS - 4.0
    );
    out
}

/// The agenda chart's layout: the pixels per tick, each stack's lane (its rows and top), the
/// chart's size.
struct Chart {
    tw: f64,
    lanes: Vec<(rae_core::StackId, usize)>,
    tops: Vec<f64>,
    width: f64,
    height: f64,
}

impl Chart {
    /// The layout of `h`'s chart: a lane per stack, as deep as its deepest span.
    fn of(h: &History) -> Self {
        let tw = tick_width(h.last_tick);
        let mut lanes: Vec<(rae_core::StackId, usize)> = Vec::new();
        for s in &h.spans {
            match lanes.iter_mut().find(|(id, _)| *id == s.stack) {
                Some((_, rows)) => *rows = (*rows).max(s.depth + 1),
                None => lanes.push((s.stack, s.depth + 1)),
            }
        }
        let mut tops = Vec::new();
        let mut y = AXIS + MARKS + 6.0;
        for (_, rows) in &lanes {
            tops.push(y);
            y += *rows as f64 * ROW + 12.0;
        }
        Chart {
            tw,
            lanes,
            tops,
            width: LANE_LABEL + (h.last_tick + 1) as f64 * tw + 12.0,
            height: y.max(AXIS + MARKS + 30.0),
        }
    }

    /// The tick axis, labelled often enough to read and sparsely enough not to overlap.
    fn axis(&self, out: &mut String, h: &History) {
        let (tw, height) = (self.tw, self.height);
        let every = ((34.0 / tw).ceil() as u32).max(1);
        let every = [1, 2, 5, 10, 20, 50, 100, 200, 500]
            .into_iter()
            .find(|k| *k >= every)
            .unwrap_or(1000);
        for t in (0..=h.last_tick).step_by(every as usize) {
            let x = LANE_LABEL + t as f64 * tw;
            let _ = write!(
                out,
                r#"<line class="tickline" x1="{x:.1}" x2="{x:.1}" y1="{:.1}" y2="{height:.1}"/><text class="axis" x="{:.1}" y="14">{t}</text>"#,
                AXIS - 4.0,
                x + tw / 2.0
            );
        }
    }

    /// A mark at each tick where something was read, retried, failed or reached, side by side
    /// when several kinds happened at one tick.
    fn marks(&self, out: &mut String, h: &History) {
        let mut marked: Vec<(u32, Kind)> = h
            .events
            .iter()
            .filter(|e| {
                matches!(
                    e.kind,
                    Kind::Read | Kind::Retry | Kind::Failure | Kind::Goal
                )
            })
            .map(|e| (e.tick, e.kind))
            .collect();
        marked.dedup();
        let mut last = (u32::MAX, 0);
        for (t, kind) in marked {
            let k = if last.0 == t { last.1 + 1 } else { 0 };
            last = (t, k);
            let _ = write!(
                out,
                r#"<circle class="mark {}" cx="{:.1}" cy="{:.1}" r="3.5"><title>t={t}: {}</title></circle>"#,
                kind.class(),
                LANE_LABEL + t as f64 * self.tw + self.tw / 2.0 + k as f64 * 7.0,
                AXIS + MARKS / 2.0,
                kind.class()
            );
        }
    }

    /// Each lane under its stack's name, and a bar in it for each span.
    fn lanes(&self, out: &mut String, h: &History) {
        for ((id, rows), top) in self.lanes.iter().zip(&self.tops) {
            let _ = write!(
                out,
                r#"<text class="lane" x="6" y="{:.1}">{id}</text><rect class="lane" x="{LANE_LABEL}" y="{top:.1}" width="{:.1}" height="{:.1}"/>"#,
                top + 14.0,
                (h.last_tick + 1) as f64 * self.tw,
                *rows as f64 * ROW
            );
        }
        for s in &h.spans {
            let Some(k) = self.lanes.iter().position(|(id, _)| *id == s.stack) else {
                continue;
            };
            let seen = &h.nodes[s.method];
            let (_, tone) = seen.last();
            let x = LANE_LABEL + s.from as f64 * self.tw;
            let w = (s.to - s.from + 1) as f64 * self.tw - 1.0;
            let y = self.tops[k] + s.depth as f64 * ROW + 1.0;
            let _ = write!(
                out,
                r#"<g class="span {}"><title>{} (t={}..{})</title><rect x="{x:.1}" y="{y:.1}" width="{w:.1}" height="{:.1}" rx="2"/>"#,
                tone.class(),
                escape(&seen.label),
                s.from,
                s.to,
                ROW - 2.0
            );
            // A label only where it fits.
            let fits = ((w - 6.0) / 6.6) as usize;
            if fits >= 4 {
                let label: String = if seen.label.chars().count() <= fits {
                    seen.label.clone()
                } else {
                    let mut l: String = seen.label.chars().take(fits - 1).collect();
                    l.push('…');
                    l
                };
                let _ = write!(
                    out,
                    r#"<text x="{:.1}" y="{:.1}">{}</text>"#,
                    x + 4.0,
                    y + 13.0,
                    escape(&label)
                );
            }
            out.push_str("</g>");
        }
    }

    /// Where a live view missed events: a hatched band over the ticks of the hole, under its
    /// count.
    fn gaps(&self, out: &mut String, h: &History) {
        for g in &h.gaps {
            let x = LANE_LABEL + g.from as f64 * self.tw;
            let w = (g.to.saturating_sub(g.from) + 1) as f64 * self.tw;
            let _ = write!(
                out,
                r#"<g class="gap"><title>t={}..{}: {}</title><rect x="{x:.1}" y="{:.1}" width="{w:.1}" height="{:.1}"/></g>"#,
                g.from,
                g.to,
                escape(&g.describe()),
                AXIS - 4.0,
                self.height - AXIS + 4.0
            );
        }
    }
}

/// Several runs' trees in one SVG file, each under its title.
pub fn trees_file(runs: &[Run]) -> String {
    stacked(runs, |h| trees_svg(h, false))
}

/// Several runs' agenda charts in one SVG file, each under its title.
pub fn agenda_file(runs: &[Run]) -> String {
    stacked(runs, |h| agenda_svg(h, false))
}

/// Runs' pictures one under the other, each as a nested `<svg>` below its title.
fn stacked(runs: &[Run], draw: impl Fn(&History) -> String) -> String {
    let mut body = String::new();
    let (mut y, mut width) = (8.0, 300.0f64);
    for run in runs {
        let svg = draw(&run.history);
        let (w, h) = size_of(&svg);
        let _ = write!(
            body,
            r#"<text class="title" x="8" y="{:.1}">{}</text>"#,
            y + 16.0,
            escape(&run.title)
        );
        let _ = write!(
            body,
            r#"<svg x="0" y="{:.1}"{}"#,
            y + 26.0,
            svg.trim_start_matches("<svg")
        );
        y += 26.0 + h + 18.0;
        width = width
            .max(w)
            .max(run.title.chars().count() as f64 * 8.0 + 16.0);
    }
    format!(
        r#"<?xml version="1.0" encoding="UTF-8"?>
<svg xmlns="http://www.w3.org/2000/svg" width="{width:.0}" height="{y:.0}" viewBox="0 0 {width:.0} {y:.0}"><style>{STYLE}</style><rect class="paper" width="100%" height="100%"/>{body}</svg>
"#
    )
}

/// The width and height an `<svg ...>` element written here declares.
fn size_of(svg: &str) -> (f64, f64) {
    let attr = |name: &str| {
        svg.split(&format!(" {name}=\""))
            .nth(1)
            .and_then(|r| r.split('"').next())
            .and_then(|v| v.parse().ok())
            .unwrap_or(0.0)
    };
    (attr("width"), attr("height"))
}
