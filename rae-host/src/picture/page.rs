//! One self-contained HTML page for a set of runs: the trees and the agenda chart as inline
//! SVG, the log, the run's history as JSON, and a little plain JavaScript that steps through
//! the ticks. It loads nothing from anywhere.

use super::{agenda_svg, escape, trees_svg, Run, STYLE};
use crate::history::History;
use std::fmt::Write as _;

const PAGE_STYLE: &str = include_str!("page.css");
const SCRIPT: &str = include_str!("page.js");

/// A JSON string literal, safe inside a `<script>` element too.
fn json_str(s: &str) -> String {
    let mut out = String::from("\"");
    for c in s.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            '\n' => out.push_str("\\n"),
            // `<` escaped so no `</script>` can end the element early.
            '<' => out.push_str("\\u003c"),
            c if (c as u32) < 0x20 => {
                let _ = write!(out, "\\u{:04x}", c as u32);
            }
            c => out.push(c),
        }
    }
    out.push('"');
    out
}

/// What the script needs of a run: each node's birth, label and changes, each moment's stacks.
fn run_json(h: &History) -> String {
    let mut out = String::from("{\"nodes\":[");
    for (n, seen) in h.nodes.iter().enumerate() {
        if n > 0 {
            out.push(',');
        }
        let _ = write!(
            out,
            "{{\"b\":{},\"l\":{},\"c\":[",
            seen.born,
            json_str(&seen.label)
        );
        for (k, (at, tag, tone)) in seen.changes.iter().enumerate() {
            if k > 0 {
                out.push(',');
            }
            let _ = write!(out, "[{at},{},{}]", json_str(tone.class()), json_str(tag));
        }
        out.push_str("]}");
    }
    out.push_str("],\"moments\":[");
    for (k, m) in h.moments.iter().enumerate() {
        if k > 0 {
            out.push(',');
        }
        let _ = write!(out, "{{\"t\":{},\"n\":{},\"s\":[", m.tick, m.lines);
        for (j, s) in m.stacks.iter().enumerate() {
            if j > 0 {
                out.push(',');
            }
            let _ = write!(out, "{{\"id\":{},\"e\":[", json_str(&s.id.to_string()));
            for (i, (task, method, tried)) in s.entries.iter().enumerate() {
                if i > 0 {
                    out.push(',');
                }
                let _ = write!(out, "[{task},{method},{tried}]");
            }
            let waiting = s
                .waiting
                .as_deref()
                .map(json_str)
                .unwrap_or_else(|| "null".into());
            let _ = write!(out, "],\"w\":{waiting},\"p\":{}}}", s.suspended);
        }
        out.push_str("]}");
    }
    out.push_str("]}");
    out
}

/// The page for `runs`, under the heading `heading`.
pub fn html(heading: &str, runs: &[Run]) -> String {
    let mut out = String::new();
    let _ = write!(
        out,
        r#"<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8">
<meta name="viewport" content="width=device-width, initial-scale=1">
<title>{}</title>
<style>{STYLE}
{PAGE_STYLE}</style>
<script>
// Errors are written into the page, where a reader and a headless browser both see them.
window.onerror = function (message, source, line) {{
  var e = document.getElementById("errors");
  if (e) {{ e.hidden = false; e.textContent += message + " (line " + line + ")\n"; }}
  if (document.body) {{ document.body.dataset.status = "error"; }}
  document.title = "rae: error";
}};
</script>
</head><body>
<header><h1>{}</h1>"#,
        escape(heading),
        escape(heading)
    );
    if runs.len() > 1 {
        out.push_str(r#"<label class="pick">run <select id="run">"#);
        for (k, run) in runs.iter().enumerate() {
            let _ = write!(
                out,
                r#"<option value="{k}">{}</option>"#,
                escape(&run.title)
            );
        }
        out.push_str("</select></label>");
    }
    out.push_str(
        r#"<p class="legend"><span class="chip open">under way</span><span class="chip running">running</span><span class="chip ok">done</span><span class="chip failed">failed</span><span class="chip goal">goal</span><span class="chip retry">retry</span> <span class="keys">← → step · Home End · click the chart for a tick, a tree for its full size</span></p></header>
<pre id="errors" hidden></pre>
"#,
    );
    for (k, run) in runs.iter().enumerate() {
        let h = &run.history;
        let _ = write!(
            out,
            r#"<section class="run" data-run="{k}"{}>
<h2>{}</h2><p class="metrics">{}</p>
<div class="controls"><button data-go="first" title="first tick (Home)">|◀</button><button data-go="prev" title="previous tick (←)">◀</button><input type="range" min="0" max="{}" value="{}" aria-label="tick"><button data-go="next" title="next tick (→)">▶</button><button data-go="last" title="last tick (End)">▶|</button><span class="clock"></span></div>
<div class="grid">
<div class="pane trees"><h3>Refinement trees</h3><div class="scroll">{}</div></div>
<div class="side"><div class="pane"><h3>Agenda</h3><div class="stacks"></div></div>
<div class="pane"><h3>Log</h3><ol class="log">"#,
            if k == 0 { "" } else { " hidden" },
            escape(&run.title),
            escape(&run.metrics),
            h.moments.len().saturating_sub(1),
            h.moments.len().saturating_sub(1),
            trees_svg(h, false),
        );
        for (i, e) in h.events.iter().enumerate() {
            let _ = write!(
                out,
                r#"<li class="{}" data-i="{i}"><span class="t">t={}</span> {}</li>"#,
                e.kind.class(),
                e.tick,
                escape(&e.text)
            );
        }
        let _ = write!(
            out,
            r#"</ol></div></div></div>
<div class="pane chart"><h3>Agenda over time</h3><div class="scroll">{}</div></div>
<script type="application/json" class="data">{}</script>
</section>
"#,
            agenda_svg(h, false),
            run_json(h)
        );
    }
    let _ = write!(out, "<script>\n{SCRIPT}</script>\n</body></html>\n");
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn json_strings_are_escaped_and_cannot_end_the_script() {
        assert_eq!(
            json_str("a\"b\\c\n</script>"),
            r#""a\"b\\c\n\u003c/script>""#
        );
        assert_eq!(json_str("\u{1}"), r#""\u0001""#);
    }
}
