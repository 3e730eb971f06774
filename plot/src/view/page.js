// The view's script: draws the channels of the embedded data on a canvas and runs the channel
// list, zoom and pan, the time cursor and the play head. No network access, no libraries.
(function () {
  "use strict";

  // ---- Editor hook: start-up ----------------------------------------------------------------
  // The view starts at once from the embedded data; the editor's page embeds {"editor": true}
  // and its script (edit.js) calls window.animcurvePage.start(DATA) with the data it fetched,
  // which returns the page's internal object (see "Editor hook: the internal object").
  var embedded = JSON.parse(document.getElementById("animcurve-data").textContent);
  window.animcurvePage = { start: start };
  if (!embedded.editor) start(embedded);

  // The whole page, started from the data object D (the body is not indented).
  function start(D) {
  var hooks = {};  // the editor's hooks (see "Editor hook: the internal object")
  // ---- End of the editor hook ---------------------------------------------------------------
  var L = D.duration;
  var canvas = document.getElementById("graph");
  var ctx = canvas.getContext("2d");
  var listEl = document.getElementById("channels");
  var filterEl = document.getElementById("filter");
  var playEl = document.getElementById("play");
  var loopEl = document.getElementById("loop");
  var speedEl = document.getElementById("speed");
  var normaliseEl = document.getElementById("normalise");
  var timeEl = document.getElementById("time-readout");
  var startEl = document.getElementById("play-start");
  var endEl = document.getElementById("play-end");
  var sideEl = document.getElementById("side");
  var handleEl = document.getElementById("side-handle");
  var sideToggleEl = document.getElementById("side-toggle");
  var FPS = D.fps > 0 ? D.fps : 30;
  if (D.title) {
    document.title = D.title + " - animcurve view";
    document.getElementById("title").textContent = D.title;
  }

  var MARGIN = { left: 62, right: 14, top: 24, bottom: 30 };  // top: the frame ruler
  var SNAP_PX = 6;           // the cursor snaps to a key time this close
  var MANY = 3;              // more visible channels than this: handles of the selected only
  var KEY_PX = 3;            // keys closer than this on average are not drawn (but the selected's)
  var KEY_AREA = 64;         // nor when there are more than one per this many square pixels
  var CROWD = 64;            // more shown channels than this: the light drawing (drawCurve)
  var MAX_REPEATS = 400;     // repetitions drawn per channel and side at most
  var NARROW = 700;          // below this window width the channel list starts collapsed
  var SEAM_COLOURS = { discontinuous: "#ff5c5c", C0: "#ffa23a", C1: "#e8d44d", C2: "#5fd07a" };
  var SEAM_ORDER = ["discontinuous", "C0", "C1", "C2"];

  // ---- Channels: colours, the exact-value tables, normalisation ----------------------------

  // Each channel's colour comes with its data ("colour", from the palette in plot/, shared
  // with `animcurve plot --overlay`); a grey where an entry has none.
  function colour(c) { return c.colour || "#9aa0aa"; }

  function pairs(flat) {
    var out = [];
    for (var i = 0; i + 1 < flat.length; i += 2) out.push([flat[i], flat[i + 1]]);
    return out;
  }

  // The channel's table of exact samples: grid times and special times (keys: the channel's
  // own "st" when it has them, else the page's) merged in time order; at a jump the left limit
  // comes first, then the value at the time (right limit). Each sample has the value, and the
  // slope and curvature on the side the interpolation towards its neighbour uses.
  function buildTable(c) {
    var T = [], V = [], S = [], C = [];
    var g = D.grid, sp = c.st || D.specials, left = {};
    var cv = c.curvatures || [], sc = c.sc || [], xc = c.xc || [];
    (c.left || []).forEach(function (e) { left[e[0]] = e; });
    var k = g ? g.k0 : 0, kEnd = g ? g.k1 : -1, j = 0;
    function num(x) { return x === null || x === undefined ? NaN : x; }
    function push(t, v, s, q) { T.push(t); V.push(num(v)); S.push(num(s)); C.push(num(q)); }
    while (k <= kEnd || j < sp.length) {
      var tg = k <= kEnd ? (k * g.num) / g.den : Infinity;
      var ts = j < sp.length ? sp[j] : Infinity;
      if (ts <= tg) {
        if (left[j]) push(ts, left[j][1], left[j][2], left[j][3]);
        push(ts, c.sv[j], c.ss[j], sc[j]);
        if (ts === tg) k++;
        j++;
      } else {
        push(tg, c.values[k - g.k0], c.slopes[k - g.k0], cv[k - g.k0]);
        k++;
      }
    }
    // The samples that refine the table where interpolation would not be within the bound:
    // interval i (between samples i and i + 1) divided evenly into n parts, at the times
    // T[i] + ((T[i + 1] - T[i]) * m) / n that view.cpp computed them at.
    var xn = c.xn || [];
    if (xn.length) {
      var T2 = [], V2 = [], S2 = [], C2 = [], x = 0, q = 0;
      for (var i = 0; i < T.length; i++) {
        T2.push(T[i]); V2.push(V[i]); S2.push(S[i]); C2.push(C[i]);
        if (q < xn.length && xn[q] === i && i + 1 < T.length) {
          var n = xn[q + 1];
          for (var m = 1; m < n; m++, x++) {
            T2.push(T[i] + ((T[i + 1] - T[i]) * m) / n);
            V2.push(num(c.xv[x])); S2.push(num(c.xs[x])); C2.push(num(xc[x]));
          }
          q += 2;
        }
      }
      T = T2; V = V2; S = S2; C = C2;
    }
    c.T = T; c.V = V; c.S = S; c.C = C;
  }

  // Theta at t from the exact samples: the sample itself at a sample time (the right limit at a
  // jump), quintic Hermite interpolation of values and one-sided slopes and curvatures between
  // samples (cubic where a curvature is missing, linear where a slope is); null
  // outside the exported time range, except where the channel repeats by whole periods.
  function valueAt(c, t) {
    var v = tableValue(c, t);
    if (v !== null || !c.rep || !isFinite(t)) return v;
    var m = repetitionOf(c, t);
    if (m === null) return null;
    v = tableValue(c, m.x);
    return v === null ? null : v + m.offset;
  }

  // Where a time outside the exported range takes its value on a channel that repeats by
  // whole periods (wrap, cycle, cycle-offset: Channel::repetition): the time x of the keyed
  // range it repeats and the value offset, |k| times the first repetition's on its side.
  function repetitionOf(c, t) {
    var r = c.rep, k = Math.floor((t - r.a) / r.L);
    if (k === 0 || !isFinite(k)) return null;
    var first = k < 0 ? r.pre : r.post;
    if (first === null) return null;
    var x = Math.min(r.a + r.L, Math.max(r.a, r.a + ((t - r.a) - k * r.L)));
    return { x: x, offset: Math.abs(k) * first };
  }

  function tableValue(c, t) {
    var T = c.T, n = T.length;
    if (!n || !(t >= T[0] && t <= T[n - 1])) return null;
    var lo = 0, hi = n - 1;
    while (lo < hi) {  // the last index with T[i] <= t
      var mid = (lo + hi + 1) >> 1;
      if (T[mid] <= t) lo = mid; else hi = mid - 1;
    }
    var i = lo;
    if (T[i] === t || i === n - 1) return isFinite(c.V[i]) ? c.V[i] : null;
    var j = i + 1, h = T[j] - T[i], s = (t - T[i]) / h;
    var a = c.V[i], b = c.V[j];
    if (!isFinite(a) || !isFinite(b)) return null;
    var sa = c.S[i], sb = c.S[j], ca = c.C[i], cb = c.C[j];
    if (!isFinite(sa) || !isFinite(sb)) return a + (b - a) * s;
    var s2 = s * s, s3 = s2 * s;
    if (!isFinite(ca) || !isFinite(cb)) {
      return (2 * s3 - 3 * s2 + 1) * a + (s3 - 2 * s2 + s) * h * sa + (-2 * s3 + 3 * s2) * b +
             (s3 - s2) * h * sb;
    }
    var s4 = s3 * s, s5 = s4 * s, hh = h * h;
    return (1 - 10 * s3 + 15 * s4 - 6 * s5) * a + (s - 6 * s3 + 8 * s4 - 3 * s5) * h * sa +
           (s2 - 3 * s3 + 3 * s4 - s5) * 0.5 * hh * ca +
           (10 * s3 - 15 * s4 + 6 * s5) * b + (-4 * s3 + 7 * s4 - 3 * s5) * h * sb +
           (s3 - 2 * s4 + s5) * 0.5 * hh * cb;
  }

  // The time range of piece k: a cubic's end points, a polyline's first and last points.
  function pieceStart(p) { return p.c ? p.c[0] : p.p[0]; }
  function pieceEnd(p) { return p.c ? p.c[6] : p.p[p.p.length - 2]; }

  // (Editor hook: a named function, so that the editor's new entries are prepared alike.)
  function prepareChannel(c, i) {
    c.index = i;
    c.colour = colour(c);
    c.keyPts = pairs(c.keys);
    c.phantomPts = pairs(c.phantoms);
    c.visible = true;
    c.listed = true;
    c.rep = c.rep || null;
    // The node a channel belongs to: its name before the last '.' ("" for none).
    var dot = c.name.lastIndexOf(".");
    c.node = dot > 0 ? c.name.slice(0, dot) : "";
    buildTable(c);
    // Normalisation: the channel's values over its keyed range (all of them for a constant)
    // mapped to [-1, 1].
    var a = c.span[0], b = c.span[1], lo = Infinity, hi = -Infinity;
    for (var k = 0; k < c.T.length; k++) {
      if ((b > a && (c.T[k] < a || c.T[k] > b)) || !isFinite(c.V[k])) continue;
      lo = Math.min(lo, c.V[k]); hi = Math.max(hi, c.V[k]);
    }
    c.keyPts.forEach(function (p) { lo = Math.min(lo, p[1]); hi = Math.max(hi, p[1]); });
    if (!(hi >= lo)) { lo = hi = 0; }
    c.normMid = (lo + hi) / 2;
    c.normHalf = hi > lo ? (hi - lo) / 2 : 0;
    c.paths = null;
    c.pathKey = "";
    return c;
  }
  var channels = D.channels.map(prepareChannel);

  // ---- State ------------------------------------------------------------------------------

  var view = { t0: D.frame[0], t1: D.frame[1], v0: -1, v1: 1 };
  var lastFrameIndex = Math.max(0, Math.floor(L * FPS + 1e-9));
  var state = { normalise: false, selected: -1, cursor: null, snapped: false, playing: false,
                lastFrame: 0, playFrame: 0, playFrac: 0, drag: null, drawn: [],
                range: { start: 0, end: lastFrameIndex }, side: null, layerKey: "", layerDrawn: [],
                crowd: false,
                frames: 0, layers: 0, drawMs: 0, labels: [] };
  var plotW = 1, plotH = 1, dpr = 1, cssW = 0, cssH = 0;
  // Two canvases, one over the other: the layer (#layer: the axes and every channel but the
  // selected one, drawn again only when they change) and the graph (#graph, which takes the
  // pointer and the keys: the selected channel, the editor's overlay and the cursor, drawn
  // every frame), so that a frame never copies the layer's pixels.
  var layer = document.getElementById("layer");
  var lctx = layer.getContext("2d");

  function norm(c, v) {
    if (!state.normalise) return v;
    return c.normHalf > 0 ? (v - c.normMid) / c.normHalf : v - c.normMid;
  }
  function shown() { return channels.filter(function (c) { return c.visible && c.listed; }); }
  function X(t) { return MARGIN.left + (t - view.t0) / (view.t1 - view.t0) * plotW; }
  function Y(v) { return MARGIN.top + plotH - (v - view.v0) / (view.v1 - view.v0) * plotH; }
  function timeAt(x) { return view.t0 + (x - MARGIN.left) / plotW * (view.t1 - view.t0); }
  function valueAtY(y) { return view.v0 + (MARGIN.top + plotH - y) / plotH * (view.v1 - view.v0); }
  // The frame a time is on (frame f is at f / fps), for times on whole frames exactly.
  function frameOf(t) { return Math.round(t * FPS); }
  function onFrame(t) { return Math.abs(t * FPS - Math.round(t * FPS)) < 1e-9; }

  // ---- The channel list -------------------------------------------------------------------
  //
  // Channels are grouped by node (the name before the last '.'), each group in the order of its
  // first channel; a group collapses and expands, shows or hides all its channels at once, and
  // solos. Alt-click on a channel or a group solos it.

  var groups = [], groupOf = {};
  // (Editor hook: a function, run again when the editor changes the channel list.)
  function buildGroups() {
  groups = []; groupOf = {};
  channels.forEach(function (c) {
    c.group = null;
    if (!c.node) return;
    var g = groupOf[c.node];
    if (!g) {
      g = groupOf[c.node] = { name: c.node, members: [], collapsed: false };
      groups.push(g);
    }
    g.members.push(c);
  });
  // A node of one channel is no group: its channel is listed under its full name.
  groups = groups.filter(function (g) {
    if (g.members.length < 2) { delete groupOf[g.name]; return false; }
    g.members.forEach(function (c) { c.group = g; });
    return true;
  });
  }
  buildGroups();

  // Shows only `list`; soloing what is already shown alone shows every listed channel again.
  function solo(list) {
    var alone = channels.every(function (c) { return c.visible === (list.indexOf(c) >= 0) || !c.listed; });
    channels.forEach(function (c) {
      if (c.listed) c.visible = alone ? true : list.indexOf(c) >= 0;
    });
    refreshList(); redraw();
  }

  // Which rows are on screen (not scrolled out of the list, in an expanded group, the list
  // open): only those have their values updated.
  var rowObserver = window.IntersectionObserver ? new IntersectionObserver(function (entries) {
    var any = false;
    entries.forEach(function (e) {
      var c = channels[Number(e.target.dataset.index)];
      c.onscreen = e.isIntersecting;
      any = any || c.onscreen;
    });
    if (any) updateRows();
  }, { root: listEl }) : null;

  function channelRow(c) {
    var li = document.createElement("li");
    li.className = "channel";
    li.dataset.index = c.index;
    var box = document.createElement("input");
    box.type = "checkbox";
    box.checked = true;
    box.title = "Show or hide " + c.name + " (Alt-click the row: solo)";
    box.addEventListener("change", function () { c.visible = box.checked; refreshList(); redraw(); });
    var swatch = document.createElement("span");
    swatch.className = "swatch";
    swatch.style.background = c.colour;
    var name = document.createElement("span");
    name.className = "name";
    name.textContent = c.group ? c.name.slice(c.node.length + 1) : c.name;
    name.title = c.name + " (" + c.curve + (c.wraps ? ", wraps" : ", pre " + c.pre + ", post " + c.post) +
                 ", " + c.keyPts.length + (c.keyPts.length === 1 ? " key)" : " keys)");
    var value = document.createElement("span");
    value.className = "value";
    var valueText = document.createTextNode("");
    value.appendChild(valueText);
    var unit = document.createElement("span");
    unit.className = "unit";
    li.appendChild(box); li.appendChild(swatch); li.appendChild(name); li.appendChild(value);
    if (c.seam) {
      var badge = document.createElement("span");
      badge.className = "seam";
      badge.textContent = c.seam.continuity === "discontinuous" ? "pop" : c.seam.continuity;
      badge.style.background = SEAM_COLOURS[c.seam.continuity];
      badge.title = "Loop seam at t = " + L + ": " + c.seam.continuity + " (jumps: \u03b8 " +
                    c.seam.value_jump + ", \u03b8\u2032 " + c.seam.slope_jump + ", \u03b8\u2033 " +
                    c.seam.curvature_jump + ")";
      li.appendChild(badge);
    }
    li.addEventListener("click", function (e) {
      if (e.altKey) { e.preventDefault(); solo([c]); return; }
      if (e.target === box) return;
      state.selected = state.selected === c.index ? -1 : c.index;
      refreshList(); redraw();
    });
    c.li = li; c.box = box; c.valueEl = value; c.valueText = valueText; c.unitEl = unit;
    c.shownValue = null;
    c.onscreen = !rowObserver;
    if (rowObserver) rowObserver.observe(li);
    return li;
  }

  function groupRow(g) {
    var li = document.createElement("li");
    li.className = "group";
    li.dataset.node = g.name;
    var head = document.createElement("div");
    head.className = "group-head";
    var caret = document.createElement("button");
    caret.type = "button";
    caret.className = "caret";
    caret.title = "Collapse or expand " + g.name;
    var box = document.createElement("input");
    box.type = "checkbox";
    box.title = "Show or hide every channel of " + g.name;
    var name = document.createElement("span");
    name.className = "name";
    name.textContent = g.name;
    name.title = g.name + ": " + g.members.length + (g.members.length === 1 ? " channel" : " channels") +
                 " (Alt-click: solo)";
    var count = document.createElement("span");
    count.className = "count";
    count.textContent = String(g.members.length);
    var soloEl = document.createElement("button");
    soloEl.type = "button";
    soloEl.className = "solo";
    soloEl.textContent = "S";
    soloEl.title = "Solo " + g.name + ": show only its channels (again: show all)";
    head.appendChild(caret); head.appendChild(box); head.appendChild(name); head.appendChild(count);
    head.appendChild(soloEl);
    var members = document.createElement("ul");
    members.className = "members";
    g.members.forEach(function (c) { members.appendChild(channelRow(c)); });
    li.appendChild(head); li.appendChild(members);
    caret.addEventListener("click", function () { g.collapsed = !g.collapsed; refreshList(); updateReadout(); });
    box.addEventListener("change", function () {
      g.members.forEach(function (c) { if (c.listed) c.visible = box.checked; });
      refreshList(); redraw();
    });
    soloEl.addEventListener("click", function () { solo(g.members.filter(function (c) { return c.listed; })); });
    head.addEventListener("click", function (e) {
      if (e.target !== name && e.target !== head && e.target !== count) return;
      if (e.altKey) solo(g.members.filter(function (c) { return c.listed; }));
      else { g.collapsed = !g.collapsed; refreshList(); updateReadout(); }
    });
    g.li = li; g.box = box; g.caret = caret;
    return li;
  }

  // (Editor hook: a function, run again when the editor changes the channel list.)
  function fillList() {
    while (listEl.firstChild) listEl.removeChild(listEl.firstChild);
    if (rowObserver) rowObserver.disconnect();
    channels.forEach(function (c) {
      if (!c.group) listEl.appendChild(channelRow(c));
      else if (c.group.members[0] === c) listEl.appendChild(groupRow(c.group));
    });
  }
  fillList();

  function refreshList() {
    var words = filterEl.value.trim().toLowerCase().split(/\s+/).filter(Boolean);
    channels.forEach(function (c) {
      var lower = c.name.toLowerCase();
      c.listed = words.every(function (w) { return lower.indexOf(w) >= 0; }) && rotationShown(c);
      c.box.checked = c.visible;
      c.li.classList.toggle("filtered", !c.listed);
      c.li.classList.toggle("hidden", !c.visible);
      c.li.classList.toggle("selected", c.index === state.selected);
    });
    groups.forEach(function (g) {
      var listed = g.members.filter(function (c) { return c.listed; });
      var on = listed.filter(function (c) { return c.visible; }).length;
      g.li.classList.toggle("filtered", listed.length === 0);
      g.li.classList.toggle("collapsed", g.collapsed);
      g.li.classList.toggle("hidden", on === 0);
      g.box.checked = on > 0 && on === listed.length;
      g.box.indeterminate = on > 0 && on < listed.length;
      g.caret.textContent = g.collapsed ? "\u25b8" : "\u25be";
    });
  }
  filterEl.addEventListener("input", function () { refreshList(); redraw(); });
  function showListed(on) {
    channels.forEach(function (c) { if (c.listed) c.visible = on; });
    refreshList(); redraw();
  }
  document.getElementById("all").addEventListener("click", function () { showListed(true); });
  document.getElementById("none").addEventListener("click", function () { showListed(false); });

  (function legend() {
    var el = document.getElementById("legend");
    var row = document.createElement("div");
    row.className = "row";
    ["\u25a0 key", "\u25a1 phantom key", "- - - extrapolation", "window [0, " + L + "]"].forEach(function (t, k) {
      var s = document.createElement("span");
      if (k === 3) {
        var box = document.createElement("span");
        box.className = "window-swatch";
        s.appendChild(box);
      }
      s.appendChild(document.createTextNode(t));
      row.appendChild(s);
    });
    if (!D.editor && D.channels.some(function (c) { return c.control; })) {
      var cp = document.createElement("span");
      cp.textContent = "\u25a1 de Boor point (B-spline: the selected channel's, or all of up to " +
                       MANY + " shown)";
      row.appendChild(cp);
    }
    el.appendChild(row);
    if (D.loop) {
      row = document.createElement("div");
      row.className = "row";
      row.appendChild(document.createTextNode("Loop seam:"));
      SEAM_ORDER.forEach(function (k) {
        var s = document.createElement("span");
        s.className = "seam";
        s.style.background = SEAM_COLOURS[k];
        s.textContent = k === "discontinuous" ? "pop" : k;
        s.title = k;
        row.appendChild(s);
      });
      el.appendChild(row);
    }
    var help = document.createElement("div");
    help.className = "row help";
    help.textContent = "Wheel: zoom (Shift: time only, Ctrl: value only) \u00b7 drag: pan \u00b7 " +
                       "double-click or Home: frame all \u00b7 F: frame selected \u00b7 Space: play \u00b7 " +
                       "\u2190/\u2192: one frame \u00b7 click a name: select \u00b7 Alt-click: solo";
    el.appendChild(help);
  })();

  // ---- The side panel: resizable, collapsible ---------------------------------------------

  function sideWidth(w) {
    var max = Math.max(160, Math.min(700, window.innerWidth - 240));
    return Math.round(Math.max(160, Math.min(max, w)));
  }
  function setSideOpen(open) {
    document.body.classList.toggle("side-collapsed", !open);
    sideToggleEl.classList.toggle("on", open);
    sideToggleEl.setAttribute("aria-expanded", open ? "true" : "false");
    if (open) updateReadout();
  }
  function sideOpen() { return !document.body.classList.contains("side-collapsed"); }
  sideToggleEl.addEventListener("click", function () {
    state.side = !sideOpen();  // the user's choice holds from now on
    setSideOpen(state.side);
  });
  handleEl.addEventListener("pointerdown", function (e) {
    if (e.button !== 0) return;
    handleEl.setPointerCapture(e.pointerId);
    handleEl.classList.add("dragging");
    state.sideDrag = { x: e.clientX, width: sideEl.getBoundingClientRect().width };
    e.preventDefault();
  });
  handleEl.addEventListener("pointermove", function (e) {
    if (!handleEl.hasPointerCapture(e.pointerId) || !state.sideDrag) return;
    sideEl.style.width = sideWidth(state.sideDrag.width + e.clientX - state.sideDrag.x) + "px";
  });
  function endHandleDrag(e) {
    if (handleEl.hasPointerCapture(e.pointerId)) handleEl.releasePointerCapture(e.pointerId);
    handleEl.classList.remove("dragging");
  }
  handleEl.addEventListener("pointerup", endHandleDrag);
  handleEl.addEventListener("pointercancel", endHandleDrag);
  handleEl.addEventListener("dblclick", function () { state.side = false; setSideOpen(false); });
  function fitSide() {
    // A narrow window starts with the list collapsed and collapses it when it gets narrow,
    // until the user opens or closes it.
    if (state.side === null) setSideOpen(window.innerWidth >= NARROW);
    sideEl.style.width = sideWidth(sideEl.getBoundingClientRect().width || 300) + "px";
  }
  sideEl.style.width = sideWidth(Math.min(320, 0.3 * window.innerWidth)) + "px";
  fitSide();

  // ---- Quaternion tracks ------------------------------------------------------------------

  // The components of a quaternion track are its normalised rotation, drawn without the sign
  // flips of the stored keys: the note says that a stretch may be -q of what eval prints.
  (function rotationNote() {
    var tracks = [];
    D.channels.forEach(function (c) {
      if (c.rotation && tracks.indexOf(c.rotation.track) < 0) tracks.push(c.rotation.track);
    });
    if (!tracks.length) return;
    var row = document.createElement("div");
    row.className = "row rotation-note";
    row.id = "rotation-note";
    row.textContent = "Quaternions (" + tracks.join(", ") + "): the normalised rotation " +
                      "animcurve eval prints, drawn hemisphere-continuous, so a stretch may " +
                      "show -q where eval prints q (the same rotation).";
    document.getElementById("legend").appendChild(row);
  })();

  // Quaternion tracks as quaternions (their components) or as Euler angles in degrees in one of
  // six rotation orders, chosen in the header: the data carry each track's angles in every
  // order (entries with "euler": {track, order, axis}), computed in C++.
  var rotationMode = "quaternion";
  function rotationShown(c) {
    if (c.euler) return c.euler.order === rotationMode;
    return !c.rotation || rotationMode === "quaternion";
  }
  (function rotationSelect() {
    if (!D.channels.some(function (c) { return c.euler; })) return;
    var label = document.createElement("label");
    label.title = "Show quaternion tracks as their components or as Euler angles (degrees, " +
                  "the first axis applied first)";
    label.appendChild(document.createTextNode("Rotations "));
    var select = document.createElement("select");
    select.id = "rotation-mode";
    [["quaternion", "quaternion"], ["xyz", "Euler XYZ"], ["xzy", "Euler XZY"], ["yxz", "Euler YXZ"],
     ["yzx", "Euler YZX"], ["zxy", "Euler ZXY"], ["zyx", "Euler ZYX"]].forEach(function (o) {
      var option = document.createElement("option");
      option.value = o[0];
      option.textContent = o[1];
      select.appendChild(option);
    });
    select.addEventListener("change", function () {
      rotationMode = select.value;
      refreshList();
      frameAll();
    });
    label.appendChild(select);
    document.getElementById("bar").insertBefore(label, document.getElementById("time-readout"));
  })();

  // ---- Framing, zoom and pan --------------------------------------------------------------

  // The value range of the channels over the time range (their exact samples and keys).
  function valueRange(t0, t1, list) {
    var lo = Infinity, hi = -Infinity;
    (list || shown()).forEach(function (c) {
      for (var k = 0; k < c.T.length; k++) {
        if (c.T[k] < t0 || c.T[k] > t1 || !isFinite(c.V[k])) continue;
        var v = norm(c, c.V[k]);
        lo = Math.min(lo, v); hi = Math.max(hi, v);
      }
      c.keyPts.forEach(function (p) {
        if (p[0] >= t0 && p[0] <= t1) { var v = norm(c, p[1]); lo = Math.min(lo, v); hi = Math.max(hi, v); }
      });
    });
    if (!(hi >= lo)) { lo = -1; hi = 1; }
    var range = hi - lo, mag = Math.max(Math.abs(lo), Math.abs(hi));
    if (!(range > 1e-9 * mag) || !(range > 0)) {
      var half = mag > 0 ? 0.1 * mag : 1;
      lo -= half; hi += half; range = hi - lo;
    }
    return [lo - 0.08 * range, hi + 0.08 * range];
  }
  function frameAll() {
    view.t0 = D.frame[0]; view.t1 = D.frame[1];
    var r = valueRange(view.t0, view.t1);
    view.v0 = r[0]; view.v1 = r[1];
    redraw();
  }
  document.getElementById("frame-all").addEventListener("click", frameAll);
  // Frames the selected channel (else every shown one): its keys with a margin, its values.
  function frameSelected() {
    var sel = channels[state.selected];
    var list = sel && sel.visible && sel.listed ? [sel] : shown();
    var lo = Infinity, hi = -Infinity;
    list.forEach(function (c) {
      c.keyPts.forEach(function (p) { lo = Math.min(lo, p[0]); hi = Math.max(hi, p[0]); });
    });
    if (!(hi > lo)) { frameAll(); return; }
    var margin = 0.08 * (hi - lo);
    view.t0 = lo - margin; view.t1 = hi + margin;
    var r = valueRange(view.t0, view.t1, list);
    view.v0 = r[0]; view.v1 = r[1];
    redraw();
  }

  function zoomAbout(x, y, ft, fv) {
    var t = timeAt(x), v = valueAtY(y);
    var t0 = t - (t - view.t0) * ft, t1 = t + (view.t1 - t) * ft;
    var v0 = v - (v - view.v0) * fv, v1 = v + (view.v1 - v) * fv;
    // Keep the ranges representable: not thinner than a few ulps, not wider than 1e12 times
    // the initial frame.
    var w0 = D.frame[1] - D.frame[0];
    if (t1 - t0 > 1e-9 * w0 && t1 - t0 < 1e12 * w0 && isFinite(t0) && isFinite(t1)) {
      view.t0 = t0; view.t1 = t1;
    }
    var vs = Math.max(Math.abs(v0), Math.abs(v1));
    if (v1 - v0 > 1e-12 * Math.max(vs, 1e-300) && isFinite(v0) && isFinite(v1)) {
      view.v0 = v0; view.v1 = v1;
    }
  }

  function local(e) {
    var r = canvas.getBoundingClientRect();
    return { x: e.clientX - r.left, y: e.clientY - r.top };
  }
  canvas.addEventListener("wheel", function (e) {
    e.preventDefault();
    var p = local(e);
    var dy = e.deltaY * (e.deltaMode === 1 ? 30 : e.deltaMode === 2 ? 300 : 1);
    var f = Math.pow(1.0015, Math.max(-600, Math.min(600, dy)));
    // Shift: time only; Ctrl (or a pinch): value only; otherwise both.
    zoomAbout(p.x, p.y, e.ctrlKey ? 1 : f, e.shiftKey ? 1 : f);
    moveCursorTo(p.x);
    redraw();
  }, { passive: false });
  canvas.addEventListener("pointerdown", function (e) {
    if (e.button !== 0 && e.button !== 1) return;
    var p = local(e);
    if (hooks.pointerdown && hooks.pointerdown(e, p)) {  // editor hook: the editor's drag
      canvas.setPointerCapture(e.pointerId);
      canvas.focus();
      e.preventDefault();
      return;
    }
    state.drag = { x: p.x, y: p.y, t0: view.t0, t1: view.t1, v0: view.v0, v1: view.v1, moved: false };
    canvas.setPointerCapture(e.pointerId);
    canvas.focus();
    e.preventDefault();
  });
  canvas.addEventListener("pointermove", function (e) {
    var p = local(e);
    // Editor hook: the editor's drag (what it changes, it redraws).
    if (hooks.pointermove && hooks.pointermove(e, p)) { moveCursorTo(p.x); redrawCursor(); return; }
    var d = state.drag;
    if (d) {
      var dx = p.x - d.x, dy = p.y - d.y;
      if (Math.abs(dx) + Math.abs(dy) > 2) d.moved = true;
      var dt = dx / plotW * (d.t1 - d.t0), dv = dy / plotH * (d.v1 - d.v0);
      view.t0 = d.t0 - dt; view.t1 = d.t1 - dt;
      view.v0 = d.v0 + dv; view.v1 = d.v1 + dv;
      canvas.classList.toggle("dragging", d.moved);
      moveCursorTo(p.x);
      redraw();
    } else {
      moveCursorTo(p.x);
      redrawCursor();
    }
  });
  function endDrag(e) {
    if (hooks.pointerup && hooks.pointerup(e, local(e))) {  // editor hook: the editor's drag ended
      if (canvas.hasPointerCapture(e.pointerId)) canvas.releasePointerCapture(e.pointerId);
      return;
    }
    if (!state.drag) return;
    state.drag = null;
    canvas.classList.remove("dragging");
    if (canvas.hasPointerCapture(e.pointerId)) canvas.releasePointerCapture(e.pointerId);
  }
  canvas.addEventListener("pointerup", endDrag);
  canvas.addEventListener("pointercancel", endDrag);
  canvas.addEventListener("dblclick", frameAll);

  // Where typing goes to the element: Space and the arrows are its own there.
  function typing(el) {
    if (!el || !el.tagName) return false;
    if (el.isContentEditable || el.tagName === "TEXTAREA") return true;
    return el.tagName === "INPUT" && !/^(checkbox|radio|button|submit|reset|range|color)$/i.test(el.type);
  }
  document.addEventListener("keydown", function (e) {
    if (hooks.keydown && hooks.keydown(e)) return;  // editor hook: the editor's keys
    if (typing(e.target) || e.ctrlKey || e.metaKey) return;
    if (e.key === " ") {
      // Space plays even where a checkbox or button has the focus (which would toggle or
      // press it on the key's release, prevented below).
      e.preventDefault();
      if (!e.repeat) togglePlay();
      return;
    }
    if (e.altKey) return;
    if (e.key === "Home") { frameAll(); e.preventDefault(); }
    else if ((e.key === "f" || e.key === "F") && !e.shiftKey) { frameSelected(); e.preventDefault(); }
    else if ((e.key === "ArrowLeft" || e.key === "ArrowRight") && e.target.tagName !== "SELECT") {
      stepFrame(e.key === "ArrowLeft" ? -1 : 1);
      e.preventDefault();
    }
  });
  document.addEventListener("keyup", function (e) {
    if (e.key === " " && !typing(e.target)) e.preventDefault();
  });

  // ---- The time cursor and the play head --------------------------------------------------

  // The key times of the shown channels, for snapping.
  function snapTime(t, x) {
    var best = null, bestPx = SNAP_PX + 1;
    shown().forEach(function (c) {
      c.keyPts.forEach(function (p) {
        var px = Math.abs(X(p[0]) - x);
        if (px < bestPx) { bestPx = px; best = p[0]; }
      });
    });
    return best === null ? t : best;
  }
  function moveCursorTo(x) {
    if (state.playing) return;  // the play head owns the cursor
    if (x < MARGIN.left || x > MARGIN.left + plotW) return;
    var t = timeAt(x), s = snapTime(t, x);
    state.snapped = s !== t;
    setCursor(s);
  }
  function setCursor(t) {
    state.cursor = t;
    updateReadout();
  }
  // The Left and Right arrow keys: the cursor to the frame before or after the one it is on (or nearest).
  function stepFrame(d) {
    var f = state.cursor === null ? state.range.start : frameOf(state.cursor) + d;
    if (state.playing) {
      f = Math.max(state.range.start, Math.min(state.range.end, f));
      state.playFrame = f;
      state.playFrac = 0;
    }
    state.snapped = false;
    setCursor(f / FPS);
    redrawCursor();
  }

  function formatValue(v) {
    if (v === null) return "\u2013";
    if (v === 0) return "0";
    var a = Math.abs(v);
    if (a >= 1e6 || a < 1e-4) return v.toExponential(4).replace(/\.?0+e/, "e");
    return String(Number(v.toPrecision(6)));
  }
  function formatTime(t) {
    if (state.snapped || state.cursor === null) return String(t);
    if (onFrame(t)) return String(Number(t.toPrecision(12)));
    var per = (view.t1 - view.t0) / plotW;
    var digits = Math.max(0, Math.min(12, Math.ceil(-Math.log10(per)) + 1));
    return t.toFixed(digits);
  }
  function readout() {
    var t = state.cursor, values = {};
    shown().forEach(function (c) { values[c.name] = t === null ? null : valueAt(c, t); });
    return { t: t, values: values };
  }
  function updateReadout() {
    var t = state.cursor;
    if (t === null) { timeEl.textContent = "t = \u2013"; }
    else {
      var fr = onFrame(t) ? String(frameOf(t)) : (t * FPS).toFixed(2);
      timeEl.textContent = "t = " + formatTime(t) + " s \u00b7 frame " + fr +
                           (state.snapped ? " (key)" : "");
    }
    updateRows();
  }
  // The values in the list, in the rows on screen: the list catches up when it opens, a row
  // when it scrolls into view or its group expands.
  function updateRows() {
    var t = state.cursor;
    if (!sideOpen()) return;
    channels.forEach(function (c) {
      if (!c.onscreen || (c.group && c.group.collapsed)) return;
      var v = t === null || !c.visible || !c.listed ? null : valueAt(c, t);
      if (v === c.shownValue) return;
      c.shownValue = v;
      c.valueText.nodeValue = v === null ? "" : formatValue(v);
      if (v !== null && c.unit) {
        if (!c.unitEl.parentNode) { c.unitEl.textContent = c.unit; c.valueEl.appendChild(c.unitEl); }
      } else if (c.unitEl.parentNode) {
        c.valueEl.removeChild(c.unitEl);
      }
      if (!state.playing) c.valueEl.title = v === null ? "" : "\u03b8(" + t + ") = " + v + (c.unit ? " " + c.unit : "");
    });
  }

  // The play range: whole frames, from the start and end inputs.
  function readRange() {
    var a = Math.round(Number(startEl.value)), b = Math.round(Number(endEl.value));
    if (!isFinite(a)) a = 0;
    if (!isFinite(b)) b = lastFrameIndex;
    if (b < a) { var x = a; a = b; b = x; }
    state.range = { start: a, end: b };
    startEl.value = String(a); endEl.value = String(b);
    redraw();
  }
  startEl.value = "0";
  endEl.value = String(lastFrameIndex);
  startEl.addEventListener("change", readRange);
  endEl.addEventListener("change", readRange);

  function speed() { return Number(speedEl.value) || 1; }
  // Playback steps the cursor over whole frames of the play range at the scene's fps times
  // the speed, from the frame the cursor is on (the range's start when it is outside).
  function togglePlay() {
    state.playing = !state.playing;
    playEl.textContent = state.playing ? "Pause" : "Play";
    playEl.classList.toggle("on", state.playing);
    if (state.playing) {
      var r = state.range, f = state.cursor === null ? NaN : Math.floor(state.cursor * FPS + 1e-9);
      if (!(f >= r.start && f < r.end)) f = r.start;
      state.playFrame = f;
      state.playFrac = 0;
      state.snapped = false;
      setCursor(f / FPS);
      state.lastFrame = performance.now();
      redrawCursor();
      requestAnimationFrame(tick);
    } else {
      updateReadout();
    }
  }
  function tick(now) {
    if (!state.playing) return;
    var dt = Math.max(0, Math.min(0.25, (now - state.lastFrame) / 1000));
    state.lastFrame = now;
    state.playFrac += dt * speed() * FPS;
    var steps = Math.floor(state.playFrac);
    if (steps > 0) {
      state.playFrac -= steps;
      var r = state.range, f = state.playFrame + steps;
      if (f > r.end) {
        if (loopEl.checked) { f = r.start + (f - r.start) % (r.end - r.start + 1); }
        else { f = r.end; state.playFrame = f; setCursor(f / FPS); togglePlay(); redrawCursor(); return; }
      }
      state.playFrame = f;
      setCursor(f / FPS);
      drawFrame();
    }
    if (state.playing) requestAnimationFrame(tick);
  }
  playEl.addEventListener("click", togglePlay);
  loopEl.checked = !!D.loop;
  normaliseEl.addEventListener("change", function () {
    state.normalise = normaliseEl.checked;
    var r = valueRange(view.t0, view.t1);
    view.v0 = r[0]; view.v1 = r[1];
    redraw();
  });

  // ---- Drawing ----------------------------------------------------------------------------
  //
  // Two layers: the graph (grid, curves, keys), redrawn into an offscreen canvas only when the
  // view, the channels shown or the selection change, and the cursor drawn over a copy of it on
  // every frame. Each channel keeps its curve and keys as Path2D objects for the current view
  // transform, built from the pieces that are visible.

  function niceStep(range, target) {
    var raw = range / target, mag = Math.pow(10, Math.floor(Math.log10(raw))), n = raw / mag;
    return (n < 1.5 ? 1 : n < 3 ? 2 : n < 7 ? 5 : 10) * mag;
  }
  function ticks(lo, hi, target) {
    var step = niceStep(hi - lo, target), out = [];
    if (!(step > 0) || !isFinite(step)) return out;
    var first = Math.ceil(lo / step - 1e-9), last = Math.floor(hi / step + 1e-9);
    if (!(last - first < 200)) return out;
    var decimals = Math.max(0, Math.min(15, -Math.floor(Math.log10(step) + 1e-9)));
    for (var k = first; k <= last; k++) {
      var v = k * step, a = Math.abs(v);
      var label = k === 0 ? "0" : a >= 1e6 || decimals > 6 ? v.toPrecision(3) : v.toFixed(decimals);
      out.push({ v: v, label: label });
    }
    return out;
  }
  // Frame numbers: a step of 1, 2, 5, 10, ... frames at least `px` pixels apart.
  function frameTicks(px) {
    var perFrame = plotW / ((view.t1 - view.t0) * FPS), step = 1;
    while (step * perFrame < px && step < 1e12) {
      var d = String(step).charAt(0);
      step *= d === "2" ? 2.5 : 2;
    }
    var first = Math.ceil(view.t0 * FPS / step), last = Math.floor(view.t1 * FPS / step);
    var out = [];
    if (!(last - first < 400)) return { step: step, perFrame: perFrame, list: out };
    for (var k = first; k <= last; k++) out.push(k * step);
    return { step: step, perFrame: perFrame, list: out };
  }

  var redrawPending = false;
  // The whole picture again (the view, the channels or their data changed): the channels'
  // paths are built again too, so that a change to a channel's pieces shows.
  function redraw() {
    state.layerKey = "";
    channels.forEach(function (c) { c.pathKey = ""; });
    if (redrawPending) return;
    redrawPending = true;
    requestAnimationFrame(function () { redrawPending = false; drawFrame(); });
  }
  // The layer again, each channel's paths only where its key says they are stale (new
  // entries, another view): what the editor's rebuilt channels need.
  function redrawLayer() {
    state.layerKey = "";
    if (redrawPending) return;
    redrawPending = true;
    requestAnimationFrame(function () { redrawPending = false; drawFrame(); });
  }
  // Only what the graph canvas draws over the layer changed (the cursor, the selected channel,
  // the editor's overlay).
  function redrawCursor() {
    if (redrawPending) return;
    redrawPending = true;
    requestAnimationFrame(function () { redrawPending = false; drawFrame(); });
  }

  // The canvas's size, measured again only after the ResizeObserver or the window say it
  // may have changed (measuring forces a layout of the page, the list's included).
  var sizeDirty = true;
  function resize() {
    if (sizeDirty === false && (window.devicePixelRatio || 1) === dpr) return false;
    if (sizeDirty) sizeDirty = false;
    var r = canvas.getBoundingClientRect(), ratio = window.devicePixelRatio || 1;
    if (r.width === cssW && r.height === cssH && ratio === dpr) return false;
    cssW = r.width; cssH = r.height; dpr = ratio;
    canvas.width = layer.width = Math.max(1, Math.round(r.width * dpr));  // (clears both)
    canvas.height = layer.height = Math.max(1, Math.round(r.height * dpr));
    plotW = Math.max(10, r.width - MARGIN.left - MARGIN.right);
    plotH = Math.max(10, r.height - MARGIN.top - MARGIN.bottom);
    state.layerKey = "";
    return true;
  }

  function worstSeam(list) {
    var worst = null;
    list.forEach(function (c) {
      if (!c.seam) return;
      if (worst === null || SEAM_ORDER.indexOf(c.seam.continuity) < SEAM_ORDER.indexOf(worst)) {
        worst = c.seam.continuity;
      }
    });
    return worst;
  }

  function pieceVisible(t0, t1) { return t1 >= view.t0 && t0 <= view.t1; }
  function transformKey() {
    return [view.t0, view.t1, view.v0, view.v1, plotW, plotH, state.normalise].join(" ");
  }

  // The repetitions k != 0 of a channel's keyed range that the view shows, on the sides it
  // repeats by whole periods, at most MAX_REPEATS per side (those nearest the keyed range).
  function visibleRepeats(c) {
    var r = c.rep, out = [];
    if (!r || !(r.L > 0)) return out;
    var k0 = Math.floor((view.t0 - r.a) / r.L), k1 = Math.floor((view.t1 - r.a) / r.L);
    if (!isFinite(k0) || !isFinite(k1)) return out;
    var k, hi = Math.min(-1, k1), lo = Math.max(1, k0);
    if (r.pre !== null) for (k = hi; k >= Math.max(k0, hi - MAX_REPEATS + 1); k--) out.push(k);
    if (r.post !== null) for (k = lo; k <= Math.min(k1, lo + MAX_REPEATS - 1); k++) out.push(k);
    return out;
  }

  // A channel's paths in the current view: the curve inside its keyed range, the curve outside
  // (extrapolation and repetitions, dashed), the keys and the phantom keys.
  function channelPaths(c) {
    var key = transformKey();
    if (c.pathKey === key) return c.paths;
    var inside = new Path2D(), outside = new Path2D();
    var any = { inside: false, outside: false };
    var last = { inside: [NaN, NaN], outside: [NaN, NaN] };
    function add(which, p, dt, dv) {
      var path = which === "inside" ? inside : outside, end = last[which], q, x, y, k;
      if (p.c) {
        q = p.c;
        x = X(q[0] + dt); y = Y(norm(c, q[1] + dv));
        if (!(Math.abs(x - end[0]) < 0.01 && Math.abs(y - end[1]) < 0.01)) path.moveTo(x, y);
        end[0] = X(q[6] + dt); end[1] = Y(norm(c, q[7] + dv));
        path.bezierCurveTo(X(q[2] + dt), Y(norm(c, q[3] + dv)), X(q[4] + dt), Y(norm(c, q[5] + dv)), end[0], end[1]);
      } else {
        q = p.p;
        if (q.length < 4) return;
        x = X(q[0] + dt); y = Y(norm(c, q[1] + dv));
        if (!(Math.abs(x - end[0]) < 0.01 && Math.abs(y - end[1]) < 0.01)) path.moveTo(x, y);
        // Points closer than a quarter pixel to the last one drawn add nothing.
        var px = x, py = y;
        for (k = 2; k < q.length; k += 2) {
          x = X(q[k] + dt); y = Y(norm(c, q[k + 1] + dv));
          if (k + 2 < q.length && Math.abs(x - px) < 0.25 && Math.abs(y - py) < 0.25) continue;
          path.lineTo(x, y); px = x; py = y;
        }
        end[0] = px; end[1] = py;
      }
      any[which] = true;
    }
    var pieces = c.pieces;
    for (var i = 0; i < pieces.length; i++) {
      var p = pieces[i];
      if (!pieceVisible(pieceStart(p), pieceEnd(p))) continue;
      add(p.r === "i" ? "inside" : "outside", p, 0, 0);
    }
    visibleRepeats(c).forEach(function (k) {
      var dt = k * c.rep.L, dv = Math.abs(k) * (k < 0 ? c.rep.pre : c.rep.post);
      last.outside[0] = NaN;
      for (var j = 0; j < pieces.length; j++) {
        var p = pieces[j];
        if (p.r !== "i" || !pieceVisible(pieceStart(p) + dt, pieceEnd(p) + dt)) continue;
        add("outside", p, dt, dv);
      }
    });
    // Keys as small squares in one path; none where they would be closer than KEY_PX apart
    // on average (the selected channel's are drawn all the same).
    var keys = [], phantoms = [];
    c.keyPts.forEach(function (p) { if (pieceVisible(p[0], p[0])) keys.push([X(p[0]), Y(norm(c, p[1]))]); });
    c.phantomPts.forEach(function (p) { if (pieceVisible(p[0], p[0])) phantoms.push([X(p[0]), Y(norm(c, p[1]))]); });
    var spread = keys.length > 1 ? (keys[keys.length - 1][0] - keys[0][0]) / (keys.length - 1) : Infinity;
    c.paths = { inside: any.inside ? inside : null, outside: any.outside ? outside : null,
                keys: keys, phantoms: phantoms, dense: spread < KEY_PX };
    c.pathKey = key;
    return c.paths;
  }

  function squares(points, half) {
    var path = new Path2D();
    points.forEach(function (q) { path.rect(q[0] - half, q[1] - half, 2 * half, 2 * half); });
    return path;
  }

  // With many channels shown (crowd), curves are hairlines, extrapolation is faded rather than
  // dashed and keys are not outlined: the strokes that cost the most to draw.
  function drawCurve(g, c, selected, crowd) {
    var paths = channelPaths(c), n = 0;
    g.strokeStyle = c.colour;
    g.lineWidth = selected ? 2.6 : crowd ? 1 : 1.6;
    var dim = c.dim ? 0.35 : 1;  // c.dim: editor hook (another channel is selected)
    if (paths.inside) { g.globalAlpha = dim; g.setLineDash([]); g.stroke(paths.inside); n++; }
    if (paths.outside) {
      g.globalAlpha = (crowd && !selected ? 0.45 : 0.75) * dim;
      g.setLineDash(crowd && !selected ? [] : [6, 4]);
      g.stroke(paths.outside);
      n++;
    }
    g.globalAlpha = 1;
    g.setLineDash([]);
    return n;
  }

  function drawHandles(g, c) {
    var h = c.handles;
    g.lineWidth = 1;
    for (var k = 0; k + 7 < h.length; k += 8) {
      if (!pieceVisible(h[k], h[k + 6])) continue;
      var ax = X(h[k]), ay = Y(norm(c, h[k + 1])), bx = X(h[k + 2]), by = Y(norm(c, h[k + 3]));
      var cx = X(h[k + 4]), cy = Y(norm(c, h[k + 5])), dx = X(h[k + 6]), dy = Y(norm(c, h[k + 7]));
      g.strokeStyle = "rgba(220, 222, 226, 0.55)";
      g.beginPath(); g.moveTo(ax, ay); g.lineTo(bx, by); g.moveTo(dx, dy); g.lineTo(cx, cy); g.stroke();
      g.fillStyle = "#1f2125";
      g.strokeStyle = c.colour;
      [[bx, by], [cx, cy]].forEach(function (q) {
        g.beginPath(); g.arc(q[0], q[1], 3, 0, 2 * Math.PI); g.fill(); g.stroke();
      });
    }
  }

  // A B-spline's de Boor points (the file's points, off the curve): hollow squares joined by
  // their control polygon, as plot draws them.
  function drawControlPoints(g, c) {
    var p = c.points, line = new Path2D(), boxes = [];
    for (var k = 0; k + 1 < p.length; k += 2) {
      var x = X(p[k]), y = Y(norm(c, p[k + 1]));
      if (k === 0) line.moveTo(x, y); else line.lineTo(x, y);
      boxes.push([x, y]);
    }
    g.lineWidth = 1;
    g.strokeStyle = "rgba(220, 222, 226, 0.45)";
    g.setLineDash([3, 3]);
    g.stroke(line);
    g.setLineDash([]);
    var path = squares(boxes, 3.5);
    g.fillStyle = "#1f2125";
    g.fill(path);
    g.strokeStyle = c.colour;
    g.lineWidth = 1.6;
    g.stroke(path);
  }

  function drawKeys(g, c, selected, crowd) {
    var paths = channelPaths(c);
    if (paths.dense && !selected) return false;
    if (paths.phantoms.length) {
      g.globalAlpha = 0.4;
      g.strokeStyle = c.colour;
      g.lineWidth = 1.2;
      g.stroke(squares(paths.phantoms, 3));
      g.globalAlpha = 1;
    }
    if (!paths.keys.length) return false;
    var keys = squares(paths.keys, selected ? 3.8 : 3);
    g.fillStyle = selected ? "#ffffff" : c.colour;
    g.strokeStyle = selected ? c.colour : "#15171a";
    g.lineWidth = 1.2;
    g.fill(keys);
    if (!crowd || selected) g.stroke(keys);
    return true;
  }

  // A label centred on x, moved inside [lo, hi] so that it is never cut off.
  function labelAt(g, text, x, y, lo, hi, axis) {
    var w = g.measureText(text).width, at = Math.max(lo + w / 2, Math.min(hi - w / 2, x));
    g.fillText(text, at, y);
    state.labels.push({ axis: axis, text: text, at: x, left: at - w / 2, right: at + w / 2 });
  }

  // The value axis's name: the selected channel's unit, else the unit the shown channels share;
  // theta when there is none or they differ.
  function axisName(list, selected) {
    if (state.normalise) return "\u03b8 normalised";
    if (selected) return selected.unit || "\u03b8";
    var unit = list.length ? list[0].unit : "";
    for (var i = 1; i < list.length && unit; i++) if (list[i].unit !== unit) unit = "";
    return unit || "\u03b8";
  }

  // The graph layer: everything but the cursor.
  function drawLayer(g) {
    state.layers++;
    g.setTransform(dpr, 0, 0, dpr, 0, 0);
    var W = cssW, H = cssH;
    var px0 = MARGIN.left, px1 = MARGIN.left + plotW, py0 = MARGIN.top, py1 = MARGIN.top + plotH;
    var list = shown();
    var selected = list.filter(function (c) { return c.index === state.selected; })[0] || null;
    g.fillStyle = "#1f2125";
    g.fillRect(0, 0, W, H);
    g.fillStyle = "#23262b";
    g.fillRect(px0, py0, plotW, plotH);

    // The window [0, L].
    var wx0 = Math.max(px0, X(0)), wx1 = Math.min(px1, X(L));
    if (wx1 > wx0) { g.fillStyle = "#313845"; g.fillRect(wx0, py0, wx1 - wx0, plotH); }

    // Beyond the exported range the page has no curves or values for the channels that do not
    // repeat by whole periods there: hatched and labelled.
    var open = [list.some(function (c) { return !c.rep || c.rep.pre === null; }),
                list.some(function (c) { return !c.rep || c.rep.post === null; })];
    [[view.t0, D.range[0]], [D.range[1], view.t1]].forEach(function (r, side) {
      var a = Math.max(px0, X(r[0])), b = Math.min(px1, X(r[1]));
      if (!(b > a) || !open[side]) return;
      g.save();
      g.beginPath(); g.rect(a, py0, b - a, plotH); g.clip();
      g.fillStyle = "#1b1d21";
      g.fillRect(a, py0, b - a, plotH);
      g.strokeStyle = "rgba(255, 255, 255, 0.05)";
      g.lineWidth = 6;
      g.beginPath();
      for (var x = a - plotH; x < b; x += 18) { g.moveTo(x, py1); g.lineTo(x + plotH, py0); }
      g.stroke();
      g.font = "12px system-ui, -apple-system, 'Segoe UI', 'DejaVu Sans', sans-serif";
      var note = "not in this file (animcurve view --start/--end)";
      if (b - a > g.measureText(note).width + 16) {
        g.fillStyle = "#8a9099";
        g.textAlign = "center"; g.textBaseline = "middle";
        g.fillText(note, (a + b) / 2, py0 + plotH / 2);
      }
      g.restore();
    });

    // Grid and tick labels: seconds below the graph, frames in the ruler above it.
    g.font = "11px system-ui, -apple-system, 'Segoe UI', 'DejaVu Sans', sans-serif";
    g.lineWidth = 1;
    var tt = ticks(view.t0, view.t1, Math.max(2, plotW / 90));
    var vt = ticks(view.v0, view.v1, Math.max(2, plotH / 55));
    var ft = frameTicks(48);
    state.labels = [];
    g.strokeStyle = "rgba(255, 255, 255, 0.07)";
    g.beginPath();
    tt.forEach(function (k) { var x = Math.round(X(k.v)) + 0.5; g.moveTo(x, py0); g.lineTo(x, py1); });
    vt.forEach(function (k) { var y = Math.round(Y(k.v)) + 0.5; g.moveTo(px0, y); g.lineTo(px1, y); });
    g.stroke();
    g.strokeStyle = "rgba(255, 255, 255, 0.22)";
    g.beginPath();
    if (view.v0 < 0 && view.v1 > 0) { var y0 = Math.round(Y(0)) + 0.5; g.moveTo(px0, y0); g.lineTo(px1, y0); }
    [0, L].forEach(function (t) {
      if (t > view.t0 && t < view.t1) { var x = Math.round(X(t)) + 0.5; g.moveTo(x, py0); g.lineTo(x, py1); }
    });
    g.stroke();

    // The frame ruler: the play range, a tick per frame where frames are 5 px apart or more,
    // numbered every ft.step frames.
    g.fillStyle = "#262a30";
    g.fillRect(px0, 0, plotW, py0 - 1);
    var ra = Math.max(px0, X(state.range.start / FPS)), rb = Math.min(px1, X(state.range.end / FPS));
    if (rb >= ra) { g.fillStyle = "rgba(91, 156, 240, 0.28)"; g.fillRect(ra, py0 - 6, Math.max(1, rb - ra), 5); }
    g.strokeStyle = "rgba(255, 255, 255, 0.3)";
    g.beginPath();
    if (ft.perFrame >= 5) {
      for (var f = Math.ceil(view.t0 * FPS); f <= view.t1 * FPS; f++) {
        var fx = Math.round(X(f / FPS)) + 0.5;
        g.moveTo(fx, py0 - 1); g.lineTo(fx, py0 - 4);
      }
    }
    ft.list.forEach(function (f) { var x = Math.round(X(f / FPS)) + 0.5; g.moveTo(x, py0 - 1); g.lineTo(x, py0 - 8); });
    g.stroke();
    g.fillStyle = "#aab0ba";
    g.textAlign = "center"; g.textBaseline = "top";
    ft.list.forEach(function (f) {
      var x = X(f / FPS);
      if (x >= px0 - 1 && x <= px1 + 1) labelAt(g, String(f), x, 2, px0, W - 2, "frame");
    });
    tt.forEach(function (k) { labelAt(g, k.label, X(k.v), py1 + 5, px0 - MARGIN.left / 2, W - 2, "time"); });
    g.textAlign = "right"; g.textBaseline = "middle";
    vt.forEach(function (k) { g.fillText(k.label, px0 - 6, Y(k.v)); });
    g.textAlign = "left"; g.textBaseline = "top";
    g.fillText("t (s)", 6, py1 + 5);
    g.fillText("frame", 6, 2);
    g.save();
    g.translate(12, py0 + plotH / 2); g.rotate(-Math.PI / 2);
    g.textAlign = "center"; g.textBaseline = "middle";
    g.fillText(axisName(list, selected), 0, 0);
    g.restore();

    g.save();
    g.beginPath(); g.rect(px0, py0, plotW, plotH); g.clip();

    // The loop seam at L, coloured by its continuity (the selected channel's, else the worst).
    if (D.loop && list.length) {
      var cls = selected && selected.seam ? selected.seam.continuity : worstSeam(list);
      if (cls && L > view.t0 && L < view.t1) {
        var sx = Math.round(X(L)) + 0.5;
        g.strokeStyle = SEAM_COLOURS[cls];
        g.lineWidth = 2;
        g.setLineDash([3, 3]);
        g.beginPath(); g.moveTo(sx, py0); g.lineTo(sx, py1); g.stroke();
        g.setLineDash([]);
        var text = "seam " + (cls === "discontinuous" ? "pops" : cls) + (selected ? "" : " (worst)");
        g.font = "bold 11px system-ui, -apple-system, 'Segoe UI', 'DejaVu Sans', sans-serif";
        var w = g.measureText(text).width + 8;
        var bx = sx + 4 + w > px1 ? sx - 4 - w : sx + 4;
        g.fillStyle = SEAM_COLOURS[cls];
        g.fillRect(bx, py0 + 4, w, 16);
        g.fillStyle = "#111";
        g.textAlign = "left"; g.textBaseline = "middle";
        g.fillText(text, bx + 4, py0 + 12);
      }
    }

    // Every channel but the selected one, which each frame draws over the layer.
    var drawn = [];
    var order = list.filter(function (c) { return c !== selected; });
    var crowd = list.length > CROWD;
    order.forEach(function (c) {
      if (drawCurve(g, c, false, crowd) > 0 || c.keyPts.length) drawn.push(c.name);
    });
    order.forEach(function (c) {
      if (c.handles.length && list.length <= MANY) drawHandles(g, c);
      // (In the editor, its overlay draws every channel's points.)
      if (c.control && c.points && !D.editor && list.length <= MANY) drawControlPoints(g, c);
    });
    // Keys where they would cover the graph (more than one per KEY_AREA square pixels of it):
    // the selected channel's only.
    var keyCount = 0;
    list.forEach(function (c) { keyCount += channelPaths(c).keys.length; });
    var keysFit = keyCount * KEY_AREA <= plotW * plotH;
    if (keysFit) order.forEach(function (c) { drawKeys(g, c, false, crowd); });
    state.layerDrawn = drawn;
    state.crowd = crowd;
    g.restore();
    g.strokeStyle = "#454a53";
    g.lineWidth = 1;
    g.strokeRect(px0 + 0.5, py0 + 0.5, plotW - 1, plotH - 1);
  }

  // The selected channel, over the layer: its curve, handles, control points and keys.
  function drawSelected(g, selected) {
    var drawn = drawCurve(g, selected, true, state.crowd) > 0 || selected.keyPts.length > 0;
    if (selected.handles.length) drawHandles(g, selected);
    if (selected.control && selected.points && !D.editor) drawControlPoints(g, selected);
    drawKeys(g, selected, true, state.crowd);
    return drawn;
  }

  // What the layer shows of the selected channel (the axis's unit, the seam's class, its share
  // of the keys that decide whether the others' keys fit): the layer is drawn again when it
  // changes.
  function selectedKey() {
    var s = channels[state.selected];
    if (!s || !s.visible || !s.listed) return "-";
    return [s.index, s.unit, s.seam ? s.seam.continuity : "", channelPaths(s).keys.length].join(" ");
  }

  // One frame: the layer (drawn again when out of date), then the graph canvas: the selected
  // channel, the editor's overlay and the cursor.
  function drawFrame() {
    var started = performance.now();
    resize();
    var key = transformKey() + "|" + cssW + "x" + cssH + "|" + selectedKey();
    if (state.layerKey !== key) {
      drawLayer(lctx);
      state.layerKey = key;
    }
    ctx.setTransform(1, 0, 0, 1, 0, 0);
    ctx.clearRect(0, 0, canvas.width, canvas.height);
    ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
    var px0 = MARGIN.left, py0 = MARGIN.top, py1 = MARGIN.top + plotH;
    var selected = channels[state.selected];
    state.drawn = state.layerDrawn.slice();
    if (selected && selected.visible && selected.listed) {
      ctx.save();
      ctx.beginPath(); ctx.rect(px0, py0, plotW, plotH); ctx.clip();
      if (drawSelected(ctx, selected)) state.drawn.push(selected.name);
      ctx.restore();
    }
    if (hooks.overlay) {  // editor hook: the editor's drawing, in the plot, over the layer
      ctx.save();
      ctx.beginPath(); ctx.rect(px0, py0, plotW, plotH); ctx.clip();
      hooks.overlay(ctx);
      ctx.restore();
    }
    if (state.cursor !== null && state.cursor >= view.t0 && state.cursor <= view.t1) {
      var cx = X(state.cursor), list = shown();
      ctx.save();
      ctx.beginPath(); ctx.rect(px0, 0, plotW, py1); ctx.clip();
      ctx.strokeStyle = state.playing ? "#5b9cf0" : "rgba(255, 255, 255, 0.8)";
      ctx.lineWidth = 1.5;
      ctx.beginPath(); ctx.moveTo(cx, py0); ctx.lineTo(cx, py1); ctx.stroke();
      var few = list.length <= CROWD;
      list.forEach(function (c) {
        var v = valueAt(c, state.cursor);
        if (v === null) return;
        var y = Y(norm(c, v));
        if (!(y >= py0 - 4 && y <= py1 + 4)) return;
        ctx.fillStyle = c.colour;
        if (few) {
          ctx.strokeStyle = "#111";
          ctx.lineWidth = 1;
          ctx.beginPath(); ctx.arc(cx, y, 3, 0, 2 * Math.PI); ctx.fill(); ctx.stroke();
        } else {
          ctx.fillRect(cx - 2, y - 2, 4, 4);
        }
      });
      // The cursor's frame in the ruler, on a whole frame.
      if (onFrame(state.cursor)) {
        ctx.font = "bold 11px system-ui, -apple-system, 'Segoe UI', 'DejaVu Sans', sans-serif";
        var label = String(frameOf(state.cursor)), w = ctx.measureText(label).width + 8;
        var bx = Math.max(px0, Math.min(px0 + plotW - w, cx - w / 2));
        ctx.fillStyle = "#5b9cf0";
        ctx.fillRect(bx, 1, w, py0 - 3);
        ctx.fillStyle = "#0d1420";
        ctx.textAlign = "center"; ctx.textBaseline = "top";
        ctx.fillText(label, bx + w / 2, 2);
      }
      ctx.restore();
    }
    state.frames++;
    state.drawMs = performance.now() - started;
  }
  // The whole picture now (the hook's draw, and after data changes).
  function draw() {
    state.layerKey = "";
    channels.forEach(function (c) { c.pathKey = ""; });
    drawFrame();
  }

  if (window.ResizeObserver) new ResizeObserver(function () { sizeDirty = true; drawFrame(); }).observe(canvas);
  else sizeDirty = null;  // no observer: measure on every frame
  window.addEventListener("resize", function () { sizeDirty = true; fitSide(); redraw(); });

  // ---- A small hook for tests and scripts -------------------------------------------------

  window.animcurveView = {
    // The list entries in order: name, shown (checkbox), listed (matches the filter).
    entries: function () {
      return channels.map(function (c) { return { name: c.name, visible: c.visible, listed: c.listed }; });
    },
    // The channels whose curve or keys the last drawing drew.
    drawn: function () { return state.drawn.slice(); },
    setCursor: function (t) { state.snapped = false; setCursor(t); drawFrame(); },
    // The cursor's time and the value of every shown channel there (null outside the data).
    readout: readout,
    // The value of every channel (shown or not) at each of the times.
    valuesAt: function (times) {
      var out = {};
      channels.forEach(function (c) { out[c.name] = times.map(function (t) { return valueAt(c, t); }); });
      return out;
    },
    visibleRange: function () { return { t0: view.t0, t1: view.t1, v0: view.v0, v1: view.v1 }; },
    // The client (page) coordinates of a time on the time axis, and of the plot area.
    timeToClientX: function (t) { return canvas.getBoundingClientRect().left + X(t); },
    plotRect: function () {
      var r = canvas.getBoundingClientRect();
      return { left: r.left + MARGIN.left, top: r.top + MARGIN.top, width: plotW, height: plotH };
    },
    // The time range the data cover, and how each channel repeats beyond it.
    dataInfo: function () {
      return { range: D.range.slice(), channels: channels.map(function (c) { return { name: c.name, rep: c.rep }; }) };
    },
    playing: function () { return state.playing; },
    playRange: function () { return { start: state.range.start, end: state.range.end }; },
    fps: FPS,
    // The value axis's name as drawn.
    axisName: function () {
      var list = shown();
      return axisName(list, list.filter(function (c) { return c.index === state.selected; })[0] || null);
    },
    // The labels along the time axis as last drawn ("time": seconds, "frame": the frame ruler):
    // text, the time's x and the label's extent, in canvas pixels.
    axisLabels: function () { return state.labels.slice(); },
    canvasWidth: function () { return cssW; },
    // Drawing statistics: frames drawn, graph layers drawn, the last frame's time in ms.
    stats: function () { return { frames: state.frames, layers: state.layers, drawMs: state.drawMs }; },
    frameAll: frameAll,
    frameSelected: frameSelected,
    redraw: redraw,
    draw: draw
  };

  // ---- Editor hook: the internal object ----------------------------------------------------
  // What the editor (edit.js) uses: the entries, the view transform, drawing, and hooks it sets:
  // overlay(ctx) at the end of draw(); pointerdown/pointermove/pointerup(e, p) and keydown(e)
  // returning true to claim the event before the view's pan and keys.
  var internal = {
    hooks: hooks,
    data: D,
    canvas: canvas,
    channels: function () { return channels; },
    X: X, Y: Y, timeAt: timeAt, valueAtY: valueAtY, norm: norm,
    unnorm: function (c, v) {
      if (!state.normalise) return v;
      return c.normHalf > 0 ? v * c.normHalf + c.normMid : v + c.normMid;
    },
    plot: function () { return { left: MARGIN.left, top: MARGIN.top, width: plotW, height: plotH }; },
    local: local,
    shown: shown,
    // The editor's overlay changed (its selection of keys, a box, the points shown): a frame.
    redraw: redrawCursor,
    // The dimming changed: the layer again, each channel's paths kept while its data and the
    // view are the same (new entries come with none).
    redrawLayer: redrawLayer,
    draw: draw,
    frameAll: frameAll,
    selected: function () { return state.selected; },
    // (The channels' paths do not depend on the selection: the layer is drawn again when the
    // selected channel changes, with every path kept.)
    select: function (i) { if (i === state.selected) return; state.selected = i; refreshList(); redrawLayer(); },
    cursor: function () { return state.cursor; },
    setCursor: function (t) { state.snapped = false; setCursor(t); redraw(); },
    togglePlay: togglePlay,
    // The scene's header changed: duration, fps, loop, title.
    setHeader: function (h) {
      D.duration = L = h.duration; D.fps = h.fps; D.loop = h.loop; D.title = h.title;
      redraw();
    },
    // The entries, in order: the entries kept (the same objects) keep their rows and tables;
    // the others are prepared and get rows; previous[i] (or null) is the entry list[i]
    // replaces, whose shown/hidden state it takes over.
    setChannels: function (list, previous) {
      D.channels = list;
      // The same names in the same order: each new entry takes its old one's row and group;
      // otherwise the groups and the list are built again.
      var same = list.length === channels.length &&
                 list.every(function (c, i) { return c.name === channels[i].name; });
      list.forEach(function (c, i) {
        if (c.li) { c.index = i; return; }
        prepareChannel(c, i);
        if (previous && previous[i]) c.visible = previous[i].visible;
      });
      // Only the selected entry replaced (an edit of the selected channel): the layer, which
      // does not draw it, stays.
      var layerStays = same && list.every(function (c, i) { return c === channels[i] || i === state.selected; });
      if (same) {
        list.forEach(function (c, i) {
          var old = channels[i];
          if (c === old) return;
          c.group = old.group;
          if (c.group) c.group.members[c.group.members.indexOf(old)] = c;
          var li = channelRow(c);
          if (old.li && old.li.parentNode) {
            if (rowObserver) rowObserver.unobserve(old.li);
            old.li.parentNode.replaceChild(li, old.li);
          }
        });
        channels = list;
      } else {
        channels = list;
        buildGroups();
        fillList();
      }
      if (state.selected >= list.length) state.selected = -1;
      refreshList();
      updateReadout();
      if (layerStays) redrawCursor(); else redrawLayer();
    }
  };

  refreshList();
  resize();
  frameAll();
  draw();
  return internal;
  }
  // ---- End of the editor hook ---------------------------------------------------------------
})();
