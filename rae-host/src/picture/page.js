// Steps through a run's ticks: shows the tree nodes born by then in their colour at that
// moment, the stacks of the agenda, the log so far, and the chart's cursor.
"use strict";
(function () {
  var sections = Array.prototype.slice.call(document.querySelectorAll("section.run"));
  var runs = sections.map(function (section) {
    var data = JSON.parse(section.querySelector("script.data").textContent);
    var nodes = Array.prototype.slice.call(section.querySelectorAll("svg.trees g.node"));
    nodes.forEach(function (g) { g.dataset.kind = g.classList[1]; });
    return {
      section: section,
      data: data,
      frame: data.moments.length - 1,
      nodes: nodes,
      edges: Array.prototype.slice.call(section.querySelectorAll("svg.trees path.edge")),
      lines: Array.prototype.slice.call(section.querySelectorAll("ol.log li")),
      slider: section.querySelector("input[type=range]"),
      now: section.querySelector(".clock"),
      stacks: section.querySelector(".stacks"),
      chart: section.querySelector("svg.agenda"),
    };
  });
  var current = 0;

  // A node's tone and tag after `lines` log lines, and whether it changed at or after `since`.
  function stateOf(node, lines, since) {
    var tone = "open", tag = "", fresh = node.b >= since;
    node.c.forEach(function (c) {
      if (c[0] < lines) {
        tone = c[1];
        tag = c[2];
        if (c[0] >= since) { fresh = true; }
      }
    });
    return { tone: tone, tag: tag, fresh: fresh };
  }

  function el(tag, cls, text) {
    var e = document.createElement(tag);
    if (cls) { e.className = cls; }
    if (text !== undefined) { e.textContent = text; }
    return e;
  }

  function drawStacks(run, moment, lines) {
    var box = run.stacks;
    box.textContent = "";
    if (moment.s.length === 0) {
      box.appendChild(el("div", "empty", "empty: every task's stack is done"));
      return;
    }
    moment.s.forEach(function (s) {
      var card = el("div", "stack");
      card.appendChild(el("div", "id", s.id + (s.p ? " (suspended)" : "") + " · top first"));
      s.e.slice().reverse().forEach(function (entry) {
        var task = run.data.nodes[entry[0]], method = run.data.nodes[entry[1]];
        var row = el("div", "entry " + stateOf(method, lines, lines).tone);
        row.appendChild(el("span", "", task.l + " "));
        row.appendChild(el("span", "m", "← " + method.l));
        if (entry[2] > 0) { row.appendChild(el("span", "tried", " · tried " + entry[2])); }
        card.appendChild(row);
      });
      if (s.w) { card.appendChild(el("div", "wait", "waits for " + s.w)); }
      box.appendChild(card);
    });
  }

  function show(k, frame) {
    var run = runs[k];
    var moments = run.data.moments;
    if (moments.length === 0) { return; }
    frame = Math.max(0, Math.min(moments.length - 1, frame));
    run.frame = frame;
    var moment = moments[frame];
    var lines = moment.n;
    var since = frame > 0 ? moments[frame - 1].n : 0;
    var born = {};
    run.nodes.forEach(function (g) {
      var n = +g.dataset.n, node = run.data.nodes[n];
      var st = stateOf(node, lines, since);
      var alive = node.b < lines;
      born[n] = alive;
      g.setAttribute("class", "node " + g.dataset.kind + " " + st.tone +
        (st.fresh && alive ? " fresh" : "") + (alive ? "" : " unborn"));
      g.querySelector(".tag").textContent = st.tag;
      // A label alone sits in the middle of its box.
      g.querySelector(".label").setAttribute("y", +g.dataset.y + (st.tag ? 17 : 25));
    });
    run.edges.forEach(function (p) {
      p.setAttribute("class", "edge" + (born[+p.dataset.n] ? "" : " unborn"));
    });
    run.lines.forEach(function (li) {
      var i = +li.dataset.i;
      li.classList.toggle("future", i >= lines);
      li.classList.toggle("now", i >= since && i < lines);
    });
    var latest = run.lines[lines - 1];
    if (latest) { latest.parentNode.scrollTop = latest.offsetTop - latest.parentNode.offsetTop - 120; }
    drawStacks(run, moment, lines);
    run.slider.value = frame;
    run.now.textContent = "t = " + moment.t + "   (" + (frame + 1) + " of " + moments.length + ")";
    if (run.chart) {
      var x0 = +run.chart.dataset.x0, tw = +run.chart.dataset.tw;
      var x = x0 + moment.t * tw + tw / 2;
      var cursor = run.chart.querySelector(".cursor");
      cursor.setAttribute("x1", x);
      cursor.setAttribute("x2", x);
      var later = run.chart.querySelector(".later");
      later.setAttribute("x", x + tw / 2);
      later.setAttribute("width", Math.max(0, +run.chart.getAttribute("width") - x - tw / 2));
    }
    document.body.dataset.run = k;
    document.body.dataset.tick = moment.t;
  }

  // The last moment at or before tick `t`.
  function frameAt(run, t) {
    var f = 0;
    run.data.moments.forEach(function (m, i) { if (m.t <= t) { f = i; } });
    return f;
  }

  function select(k) {
    current = k;
    sections.forEach(function (s, i) { s.hidden = i !== k; });
    var pick = document.getElementById("run");
    if (pick) { pick.value = String(k); }
    show(k, runs[k].frame);
  }

  runs.forEach(function (run, k) {
    run.section.querySelectorAll("button[data-go]").forEach(function (b) {
      b.addEventListener("click", function () {
        var go = b.dataset.go, last = run.data.moments.length - 1;
        show(k, go === "first" ? 0 : go === "last" ? last : run.frame + (go === "next" ? 1 : -1));
      });
    });
    var tree = run.section.querySelector("svg.trees");
    tree.addEventListener("click", function () { tree.classList.toggle("full"); });
    run.slider.addEventListener("input", function () { show(k, +run.slider.value); });
    if (run.chart) {
      run.chart.addEventListener("click", function (e) {
        var r = run.chart.getBoundingClientRect();
        var scale = +run.chart.getAttribute("width") / r.width;
        var t = Math.floor(((e.clientX - r.left) * scale - +run.chart.dataset.x0) / +run.chart.dataset.tw);
        show(k, frameAt(run, t));
      });
    }
  });
  var pick = document.getElementById("run");
  if (pick) { pick.addEventListener("change", function () { select(+pick.value); }); }
  document.addEventListener("keydown", function (e) {
    var tag = e.target && e.target.tagName;
    if (tag === "INPUT" || tag === "SELECT") { return; }
    var run = runs[current], last = run.data.moments.length - 1;
    var to = { ArrowLeft: run.frame - 1, ArrowRight: run.frame + 1, Home: 0, End: last }[e.key];
    if (to !== undefined) { e.preventDefault(); show(current, to); }
  });

  // `#run=K&t=T` opens run K at tick T.
  var wanted = {};
  location.hash.slice(1).split("&").forEach(function (kv) {
    var p = kv.split("=");
    if (p.length === 2) { wanted[p[0]] = +p[1]; }
  });
  var k = wanted.run >= 0 && wanted.run < runs.length ? wanted.run : 0;
  if (runs.length > 0) {
    if (wanted.t >= 0) { runs[k].frame = frameAt(runs[k], wanted.t); }
    select(k);
  }
  // The page says it rendered, for readers and for tests.
  if (document.body.dataset.status !== "error") {
    document.body.dataset.status = "ok";
    document.title = document.querySelector("h1").textContent;
  }
})();
