// The view's script: draws the channels of the embedded data on a canvas and runs the channel
// list, zoom and pan, the time cursor and the play head. No network access, no libraries.
(function () {
  "use strict";

  var D = JSON.parse(document.getElementById("animcurve-data").textContent);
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
  if (D.title) {
    document.title = D.title + " - animcurve view";
    document.getElementById("title").textContent = D.title;
  }

  var MARGIN = { left: 62, right: 14, top: 10, bottom: 30 };
  var SNAP_PX = 6;           // the cursor snaps to a key time this close
  var MANY = 3;              // more visible channels than this: handles of the selected only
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
  // comes first, then the value at the time (right limit).
  function buildTable(c) {
    var T = [], V = [], S = [];
    var g = D.grid, sp = c.st || D.specials, left = {};
    (c.left || []).forEach(function (e) { left[e[0]] = e; });
    var k = g ? g.k0 : 0, kEnd = g ? g.k1 : -1, j = 0;
    function num(x) { return x === null ? NaN : x; }
    function push(t, v, s) { T.push(t); V.push(num(v)); S.push(num(s)); }
    while (k <= kEnd || j < sp.length) {
      var tg = k <= kEnd ? (k * g.num) / g.den : Infinity;
      var ts = j < sp.length ? sp[j] : Infinity;
      if (ts <= tg) {
        if (left[j]) push(ts, left[j][1], left[j][2]);
        push(ts, c.sv[j], c.ss[j]);
        if (ts === tg) k++;
        j++;
      } else {
        push(tg, c.values[k - g.k0], c.slopes[k - g.k0]);
        k++;
      }
    }
    c.T = T; c.V = V; c.S = S;
  }

  // Theta at t from the exact samples: the sample itself at a sample time (the right limit at a
  // jump), cubic Hermite interpolation of values and slopes between samples; null outside the
  // exported time range.
  function valueAt(c, t) {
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
    var sa = c.S[i], sb = c.S[j];
    if (!isFinite(sa) || !isFinite(sb)) return a + (b - a) * s;
    var s2 = s * s, s3 = s2 * s;
    return (2 * s3 - 3 * s2 + 1) * a + (s3 - 2 * s2 + s) * h * sa + (-2 * s3 + 3 * s2) * b +
           (s3 - s2) * h * sb;
  }

  var channels = D.channels.map(function (c, i) {
    c.index = i;
    c.colour = colour(c);
    c.keyPts = pairs(c.keys);
    c.phantomPts = pairs(c.phantoms);
    c.visible = true;
    c.listed = true;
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
    return c;
  });

  // ---- State ------------------------------------------------------------------------------

  var view = { t0: D.frame[0], t1: D.frame[1], v0: -1, v1: 1 };
  var state = { normalise: false, selected: -1, cursor: null, snapped: false, playing: false,
                lastFrame: 0, drag: null, drawn: [] };
  var plotW = 1, plotH = 1, dpr = 1;

  function norm(c, v) {
    if (!state.normalise) return v;
    return c.normHalf > 0 ? (v - c.normMid) / c.normHalf : v - c.normMid;
  }
  function shown() { return channels.filter(function (c) { return c.visible && c.listed; }); }
  function X(t) { return MARGIN.left + (t - view.t0) / (view.t1 - view.t0) * plotW; }
  function Y(v) { return MARGIN.top + plotH - (v - view.v0) / (view.v1 - view.v0) * plotH; }
  function timeAt(x) { return view.t0 + (x - MARGIN.left) / plotW * (view.t1 - view.t0); }
  function valueAtY(y) { return view.v0 + (MARGIN.top + plotH - y) / plotH * (view.v1 - view.v0); }

  // ---- The channel list -------------------------------------------------------------------

  channels.forEach(function (c) {
    var li = document.createElement("li");
    li.dataset.index = c.index;
    var box = document.createElement("input");
    box.type = "checkbox";
    box.checked = true;
    box.title = "Show or hide " + c.name;
    box.addEventListener("change", function () { c.visible = box.checked; refreshList(); redraw(); });
    var swatch = document.createElement("span");
    swatch.className = "swatch";
    swatch.style.background = c.colour;
    var name = document.createElement("span");
    name.className = "name";
    name.textContent = c.name;
    name.title = c.name + " (" + c.curve + (c.wraps ? ", wraps" : ", pre " + c.pre + ", post " + c.post) +
                 ", " + c.keyPts.length + (c.keyPts.length === 1 ? " key)" : " keys)");
    var value = document.createElement("span");
    value.className = "value";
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
      if (e.target === box) return;
      state.selected = state.selected === c.index ? -1 : c.index;
      refreshList(); redraw();
    });
    c.li = li; c.box = box; c.valueEl = value;
    listEl.appendChild(li);
  });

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
    ["\u25cf key", "\u25cb phantom key", "- - - extrapolation", "window [0, " + L + "]"].forEach(function (t, k) {
      var s = document.createElement("span");
      if (k === 3) {
        var box = document.createElement("span");
        box.className = "window-swatch";
        s.appendChild(box);
      }
      s.appendChild(document.createTextNode(t));
      row.appendChild(s);
    });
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
                       "double-click or Home: frame all \u00b7 Space: play \u00b7 click a name: select";
    el.appendChild(help);
  })();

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

  // The value range of the shown channels over the time range (their exact samples and keys).
  function valueRange(t0, t1) {
    var lo = Infinity, hi = -Infinity;
    shown().forEach(function (c) {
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
    state.drag = { x: p.x, y: p.y, t0: view.t0, t1: view.t1, v0: view.v0, v1: view.v1, moved: false };
    canvas.setPointerCapture(e.pointerId);
    canvas.focus();
    e.preventDefault();
  });
  canvas.addEventListener("pointermove", function (e) {
    var p = local(e);
    var d = state.drag;
    if (d) {
      var dx = p.x - d.x, dy = p.y - d.y;
      if (Math.abs(dx) + Math.abs(dy) > 2) d.moved = true;
      var dt = dx / plotW * (d.t1 - d.t0), dv = dy / plotH * (d.v1 - d.v0);
      view.t0 = d.t0 - dt; view.t1 = d.t1 - dt;
      view.v0 = d.v0 + dv; view.v1 = d.v1 + dv;
      canvas.classList.toggle("dragging", d.moved);
    }
    moveCursorTo(p.x);
    redraw();
  });
  function endDrag(e) {
    if (!state.drag) return;
    state.drag = null;
    canvas.classList.remove("dragging");
    if (canvas.hasPointerCapture(e.pointerId)) canvas.releasePointerCapture(e.pointerId);
  }
  canvas.addEventListener("pointerup", endDrag);
  canvas.addEventListener("pointercancel", endDrag);
  canvas.addEventListener("dblclick", frameAll);
  document.addEventListener("keydown", function (e) {
    if (e.target === filterEl) return;
    if (e.key === "Home") { frameAll(); e.preventDefault(); }
    if (e.key === " ") { togglePlay(); e.preventDefault(); }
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

  function formatValue(v) {
    if (v === null) return "\u2013";
    if (v === 0) return "0";
    var a = Math.abs(v);
    if (a >= 1e6 || a < 1e-4) return v.toExponential(4).replace(/\.?0+e/, "e");
    return String(Number(v.toPrecision(6)));
  }
  function formatTime(t) {
    if (state.snapped || state.cursor === null) return String(t);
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
      var frame = t * D.fps;
      var fr = Math.abs(frame - Math.round(frame)) < 1e-9 ? String(Math.round(frame)) : frame.toFixed(2);
      timeEl.textContent = "t = " + formatTime(t) + " s \u00b7 frame " + fr +
                           (state.snapped ? " (key)" : "");
    }
    channels.forEach(function (c) {
      var v = t === null || !c.visible || !c.listed ? null : valueAt(c, t);
      c.valueEl.textContent = v === null ? "" : formatValue(v);
      if (v !== null && c.unit) {
        var u = document.createElement("span");
        u.className = "unit";
        u.textContent = c.unit;
        c.valueEl.appendChild(u);
      }
      c.valueEl.title = v === null ? "" : "\u03b8(" + t + ") = " + v + (c.unit ? " " + c.unit : "");
    });
  }

  function speed() { return Number(speedEl.value) || 1; }
  function togglePlay() {
    state.playing = !state.playing;
    playEl.textContent = state.playing ? "Pause" : "Play";
    playEl.classList.toggle("on", state.playing);
    if (state.playing) {
      if (state.cursor === null || !(state.cursor >= 0 && state.cursor < L)) state.cursor = 0;
      state.snapped = false;
      state.lastFrame = performance.now();
      requestAnimationFrame(tick);
    }
  }
  function tick(now) {
    if (!state.playing) return;
    var dt = Math.max(0, Math.min(0.25, (now - state.lastFrame) / 1000));
    state.lastFrame = now;
    var t = state.cursor + dt * speed();
    if (t >= L) {
      if (loopEl.checked) { t = L > 0 ? t % L : 0; }
      else { t = L; togglePlay(); }
    }
    setCursor(t);
    redraw();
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

  var redrawPending = false;
  function redraw() {
    if (redrawPending) return;
    redrawPending = true;
    requestAnimationFrame(function () { redrawPending = false; draw(); });
  }

  function resize() {
    var r = canvas.getBoundingClientRect();
    dpr = window.devicePixelRatio || 1;
    canvas.width = Math.max(1, Math.round(r.width * dpr));
    canvas.height = Math.max(1, Math.round(r.height * dpr));
    plotW = Math.max(10, r.width - MARGIN.left - MARGIN.right);
    plotH = Math.max(10, r.height - MARGIN.top - MARGIN.bottom);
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

  // The curve of one channel: cubic pieces as Bezier commands, the rest as polylines; the
  // part inside the keyed range solid, extrapolation dashed.
  function drawCurve(c, selected) {
    var pathsDrawn = 0;
    [false, true].forEach(function (outside) {
      ctx.beginPath();
      var any = false, lastX = NaN, lastY = NaN;
      c.pieces.forEach(function (p) {
        if ((p.r !== "i") !== outside) return;
        if (p.c) {
          var q = p.c;
          if (!pieceVisible(q[0], q[6])) return;
          var x0 = X(q[0]), y0 = Y(norm(c, q[1]));
          if (!(Math.abs(x0 - lastX) < 0.01 && Math.abs(y0 - lastY) < 0.01)) ctx.moveTo(x0, y0);
          lastX = X(q[6]); lastY = Y(norm(c, q[7]));
          ctx.bezierCurveTo(X(q[2]), Y(norm(c, q[3])), X(q[4]), Y(norm(c, q[5])), lastX, lastY);
          any = true;
        } else {
          var pts = p.p, n = pts.length;
          if (n < 4 || !pieceVisible(pts[0], pts[n - 2])) return;
          var sx = X(pts[0]), sy = Y(norm(c, pts[1]));
          if (!(Math.abs(sx - lastX) < 0.01 && Math.abs(sy - lastY) < 0.01)) ctx.moveTo(sx, sy);
          for (var k = 2; k < n; k += 2) ctx.lineTo(X(pts[k]), Y(norm(c, pts[k + 1])));
          lastX = X(pts[n - 2]); lastY = Y(norm(c, pts[n - 1]));
          any = true;
        }
      });
      if (!any) return;
      ctx.strokeStyle = c.colour;
      ctx.globalAlpha = outside ? 0.75 : 1;
      ctx.lineWidth = selected ? 2.6 : 1.6;
      ctx.setLineDash(outside ? [6, 4] : []);
      ctx.stroke();
      pathsDrawn++;
    });
    ctx.globalAlpha = 1;
    ctx.setLineDash([]);
    return pathsDrawn;
  }

  function drawHandles(c) {
    var h = c.handles;
    ctx.lineWidth = 1;
    for (var k = 0; k + 7 < h.length; k += 8) {
      if (!pieceVisible(h[k], h[k + 6])) continue;
      var ax = X(h[k]), ay = Y(norm(c, h[k + 1])), bx = X(h[k + 2]), by = Y(norm(c, h[k + 3]));
      var cx = X(h[k + 4]), cy = Y(norm(c, h[k + 5])), dx = X(h[k + 6]), dy = Y(norm(c, h[k + 7]));
      ctx.strokeStyle = "rgba(220, 222, 226, 0.55)";
      ctx.beginPath(); ctx.moveTo(ax, ay); ctx.lineTo(bx, by); ctx.moveTo(dx, dy); ctx.lineTo(cx, cy); ctx.stroke();
      ctx.fillStyle = "#1f2125";
      ctx.strokeStyle = c.colour;
      [[bx, by], [cx, cy]].forEach(function (q) {
        ctx.beginPath(); ctx.arc(q[0], q[1], 3, 0, 2 * Math.PI); ctx.fill(); ctx.stroke();
      });
    }
  }

  function drawKeys(c, selected) {
    c.phantomPts.forEach(function (p) {
      if (!pieceVisible(p[0], p[0])) return;
      ctx.globalAlpha = 0.4;
      ctx.strokeStyle = c.colour;
      ctx.lineWidth = 1.2;
      ctx.beginPath(); ctx.arc(X(p[0]), Y(norm(c, p[1])), 3.6, 0, 2 * Math.PI); ctx.stroke();
      ctx.globalAlpha = 1;
    });
    c.keyPts.forEach(function (p) {
      if (!pieceVisible(p[0], p[0])) return;
      var x = X(p[0]), y = Y(norm(c, p[1]));
      ctx.fillStyle = selected ? "#ffffff" : c.colour;
      ctx.strokeStyle = selected ? c.colour : "#15171a";
      ctx.lineWidth = 1.2;
      ctx.beginPath(); ctx.arc(x, y, selected ? 4.2 : 3.4, 0, 2 * Math.PI); ctx.fill(); ctx.stroke();
    });
  }

  function draw() {
    resize();
    ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
    var W = canvas.width / dpr, H = canvas.height / dpr;
    var px0 = MARGIN.left, px1 = MARGIN.left + plotW, py0 = MARGIN.top, py1 = MARGIN.top + plotH;
    ctx.fillStyle = "#1f2125";
    ctx.fillRect(0, 0, W, H);
    ctx.fillStyle = "#23262b";
    ctx.fillRect(px0, py0, plotW, plotH);

    // The window [0, L].
    var wx0 = Math.max(px0, X(0)), wx1 = Math.min(px1, X(L));
    if (wx1 > wx0) { ctx.fillStyle = "#313845"; ctx.fillRect(wx0, py0, wx1 - wx0, plotH); }

    // Beyond the exported range the page has no curves or values: hatched and labelled.
    [[view.t0, D.range[0]], [D.range[1], view.t1]].forEach(function (r) {
      var a = Math.max(px0, X(r[0])), b = Math.min(px1, X(r[1]));
      if (!(b > a)) return;
      ctx.save();
      ctx.beginPath(); ctx.rect(a, py0, b - a, plotH); ctx.clip();
      ctx.fillStyle = "#1b1d21";
      ctx.fillRect(a, py0, b - a, plotH);
      ctx.strokeStyle = "rgba(255, 255, 255, 0.05)";
      ctx.lineWidth = 6;
      ctx.beginPath();
      for (var x = a - plotH; x < b; x += 18) { ctx.moveTo(x, py1); ctx.lineTo(x + plotH, py0); }
      ctx.stroke();
      if (b - a > 120) {
        ctx.fillStyle = "#8a9099";
        ctx.font = "12px system-ui, -apple-system, 'Segoe UI', 'DejaVu Sans', sans-serif";
        ctx.textAlign = "center"; ctx.textBaseline = "middle";
        ctx.fillText("not in this file (animcurve view --start/--end)", (a + b) / 2, py0 + plotH / 2);
      }
      ctx.restore();
    });

    // Grid and tick labels.
    ctx.font = "11px system-ui, -apple-system, 'Segoe UI', 'DejaVu Sans', sans-serif";
    ctx.lineWidth = 1;
    var tt = ticks(view.t0, view.t1, Math.max(2, plotW / 90));
    var vt = ticks(view.v0, view.v1, Math.max(2, plotH / 55));
    ctx.strokeStyle = "rgba(255, 255, 255, 0.07)";
    ctx.beginPath();
    tt.forEach(function (k) { var x = Math.round(X(k.v)) + 0.5; ctx.moveTo(x, py0); ctx.lineTo(x, py1); });
    vt.forEach(function (k) { var y = Math.round(Y(k.v)) + 0.5; ctx.moveTo(px0, y); ctx.lineTo(px1, y); });
    ctx.stroke();
    ctx.strokeStyle = "rgba(255, 255, 255, 0.22)";
    ctx.beginPath();
    if (view.v0 < 0 && view.v1 > 0) { var y0 = Math.round(Y(0)) + 0.5; ctx.moveTo(px0, y0); ctx.lineTo(px1, y0); }
    [0, L].forEach(function (t) {
      if (t > view.t0 && t < view.t1) { var x = Math.round(X(t)) + 0.5; ctx.moveTo(x, py0); ctx.lineTo(x, py1); }
    });
    ctx.stroke();
    ctx.fillStyle = "#aab0ba";
    ctx.textAlign = "center"; ctx.textBaseline = "top";
    tt.forEach(function (k) { ctx.fillText(k.label, X(k.v), py1 + 5); });
    ctx.textAlign = "right"; ctx.textBaseline = "middle";
    vt.forEach(function (k) { ctx.fillText(k.label, px0 - 6, Y(k.v)); });
    ctx.textAlign = "left"; ctx.textBaseline = "top";
    ctx.fillText("t (s)", 6, py1 + 5);
    ctx.save();
    ctx.translate(12, py0 + plotH / 2); ctx.rotate(-Math.PI / 2);
    ctx.textAlign = "center"; ctx.textBaseline = "middle";
    ctx.fillText(state.normalise ? "\u03b8 normalised" : "\u03b8", 0, 0);
    ctx.restore();

    ctx.save();
    ctx.beginPath(); ctx.rect(px0, py0, plotW, plotH); ctx.clip();

    var list = shown();
    var selected = list.filter(function (c) { return c.index === state.selected; })[0] || null;

    // The loop seam at L, coloured by its continuity (the selected channel's, else the worst).
    if (D.loop && list.length) {
      var cls = selected && selected.seam ? selected.seam.continuity : worstSeam(list);
      if (cls && L > view.t0 && L < view.t1) {
        var sx = Math.round(X(L)) + 0.5;
        ctx.strokeStyle = SEAM_COLOURS[cls];
        ctx.lineWidth = 2;
        ctx.setLineDash([3, 3]);
        ctx.beginPath(); ctx.moveTo(sx, py0); ctx.lineTo(sx, py1); ctx.stroke();
        ctx.setLineDash([]);
        var text = "seam " + (cls === "discontinuous" ? "pops" : cls) + (selected ? "" : " (worst)");
        ctx.font = "bold 11px system-ui, -apple-system, 'Segoe UI', 'DejaVu Sans', sans-serif";
        var w = ctx.measureText(text).width + 8;
        var bx = sx + 4 + w > px1 ? sx - 4 - w : sx + 4;
        ctx.fillStyle = SEAM_COLOURS[cls];
        ctx.fillRect(bx, py0 + 4, w, 16);
        ctx.fillStyle = "#111";
        ctx.textAlign = "left"; ctx.textBaseline = "middle";
        ctx.fillText(text, bx + 4, py0 + 12);
      }
    }

    var drawn = [];
    var order = list.filter(function (c) { return c !== selected; });
    if (selected) order.push(selected);
    order.forEach(function (c) {
      if (drawCurve(c, c === selected) > 0 || c.keyPts.length) drawn.push(c.name);
    });
    order.forEach(function (c) {
      if (c.handles.length && (list.length <= MANY || c === selected)) drawHandles(c);
    });
    order.forEach(function (c) { drawKeys(c, c === selected); });
    state.drawn = drawn;

    // The cursor: a line and a dot on every shown curve.
    if (state.cursor !== null && state.cursor >= view.t0 && state.cursor <= view.t1) {
      var cx = X(state.cursor);
      ctx.strokeStyle = state.playing ? "#5b9cf0" : "rgba(255, 255, 255, 0.8)";
      ctx.lineWidth = 1.5;
      ctx.beginPath(); ctx.moveTo(cx, py0); ctx.lineTo(cx, py1); ctx.stroke();
      list.forEach(function (c) {
        var v = valueAt(c, state.cursor);
        if (v === null) return;
        ctx.fillStyle = c.colour;
        ctx.strokeStyle = "#111";
        ctx.lineWidth = 1;
        ctx.beginPath(); ctx.arc(cx, Y(norm(c, v)), 3, 0, 2 * Math.PI); ctx.fill(); ctx.stroke();
      });
    }
    ctx.restore();
    ctx.strokeStyle = "#454a53";
    ctx.lineWidth = 1;
    ctx.strokeRect(px0 + 0.5, py0 + 0.5, plotW - 1, plotH - 1);
  }

  if (window.ResizeObserver) new ResizeObserver(function () { draw(); }).observe(canvas);
  window.addEventListener("resize", redraw);

  // ---- A small hook for tests and scripts -------------------------------------------------

  window.animcurveView = {
    // The list entries in order: name, shown (checkbox), listed (matches the filter).
    entries: function () {
      return channels.map(function (c) { return { name: c.name, visible: c.visible, listed: c.listed }; });
    },
    // The channels whose curve or keys the last drawing drew.
    drawn: function () { return state.drawn.slice(); },
    setCursor: function (t) { state.snapped = false; setCursor(t); draw(); },
    // The cursor's time and the value of every shown channel there (null outside the data).
    readout: readout,
    visibleRange: function () { return { t0: view.t0, t1: view.t1, v0: view.v0, v1: view.v1 }; },
    // The client (page) coordinates of a time on the time axis, and of the plot area.
    timeToClientX: function (t) { return canvas.getBoundingClientRect().left + X(t); },
    plotRect: function () {
      var r = canvas.getBoundingClientRect();
      return { left: r.left + MARGIN.left, top: r.top + MARGIN.top, width: plotW, height: plotH };
    },
    playing: function () { return state.playing; },
    frameAll: frameAll,
    draw: draw
  };

  refreshList();
  resize();
  frameAll();
  draw();
})();
