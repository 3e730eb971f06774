// The editor's script (animcurve edit): appended to the view's script in the page the edit
// server serves. It fetches the scene from the server's API (/api/...), starts the view's page
// with it and edits the channel objects of the scene. It never evaluates a curve: every value,
// drawn piece and repair comes from the server's responses.
(function () {
  "use strict";

  if (!window.animcurvePage) return;
  var embedded = JSON.parse(document.getElementById("animcurve-data").textContent);
  if (!embedded.editor) return;

  var TOKEN = decodeURIComponent((/[#&]token=([^&]*)/.exec(location.hash) || [])[1] || "");
  var HIT_PX = 6;              // a point or handle this close to the pointer is under it
  var MOVE_PX = 3;             // a press that moves less than this is a click
  var MANY = 3;                // as the view: more shown channels, handles of the selected only
  var INTERPS = ["held", "held-next", "linear", "bezier", "hermite", "sine", "quad", "cubic",
                 "quart", "quint", "expo", "circ", "back", "bounce", "elastic"];
  var EASINGS = ["sine", "quad", "cubic", "quart", "quint", "expo", "circ", "back", "bounce", "elastic"];
  var EASES = ["auto", "in", "out", "in-out"];
  var RULES = ["flat", "linear", "auto", "auto-clamped", "spline", "auto-ease", "monotone"];
  var CURVES = ["linear", "step", "bezier", "b-spline", "catmull-rom", "c2-interpolating", "hermite"];
  var EXTRAPOLATIONS = ["hold", "linear", "cycle", "cycle-offset", "oscillate"];
  var REGRESSIONS = ["keep-ratio", "contain", "keep-start", "error"];
  var KEYMAP = [
    ["Click", "select a key or point (Shift: add or remove it)"],
    ["Drag a key or point", "move the selected ones (Shift: along one axis)"],
    ["Drag a handle", "set that side's tangent (explicit slope and width)"],
    ["Ctrl-drag or B, drag", "box select (Shift: add to the selection)"],
    ["Ctrl-click", "add a control point there (curve channels)"],
    ["Drag empty space", "pan; wheel: zoom"],
    ["A / Alt-A", "select every key / none"],
    ["I", "insert a key at the cursor's time (selected channel)"],
    ["Delete or X", "delete the selected keys or points"],
    ["T", "interpolation menu (selected keys)"],
    ["V", "tangent menu (selected keys)"],
    ["Home", "frame all"],
    ["Space", "play / pause"],
    ["\u2190 / \u2192", "cursor one frame back / on"],
    ["Ctrl-Z", "undo"],
    ["Ctrl-Shift-Z or Ctrl-Y", "redo"],
    ["Ctrl-S", "save"],
    ["?", "this list"],
    ["Escape", "close a menu or this list; cancel a drag"]
  ];

  var P = null;                // the view page's internal object
  var doc = { file: "", revision: 0, version: "", saveable: true, note: null,
              header: { name: "", duration: 1, fps: 30, loop: false }, objects: [] };
  var entryById = {};          // drawn channel id -> the page's entry (the server's data object)
  var sel = { channel: null, keys: {} };  // selected entry id; entry id -> {index: true}
  var history = { stack: [], pos: 0, saved: 0 };
  var flags = { snap: true, allPoints: false, boxMode: false };
  var drag = null;             // the editor's drag: points, handle or box
  var press = null;            // a press the view pans with (a click on empty space deselects)
  var inflight = 0;            // requests in flight
  var idleWaiters = [];
  var queue = [];              // edits waiting to be sent: {ops, record, coalesce, resolve}
  var editing = false;         // an edit request is in flight
  var values = { t: null, ids: [], values: [], asked: null, busy: false };
  var drawnPoints = {};
  var stats = { edits: [], apply: [], draws: 0 };
  var ui = {};

  function clone(x) { return JSON.parse(JSON.stringify(x)); }
  function isKeyForm(ch) { return !!ch && Array.isArray(ch.keys); }
  function objectIdOf(entryId) { return String(entryId).slice(0, String(entryId).lastIndexOf(".")); }
  function componentOf(entryId) { return Number(String(entryId).slice(String(entryId).lastIndexOf(".") + 1)); }
  function objectIndexOf(entryId) {
    var oid = objectIdOf(entryId);
    for (var i = 0; i < doc.objects.length; i++) if (String(doc.objects[i].id) === oid) return i;
    return -1;
  }
  function objectOf(entryId) { var i = objectIndexOf(entryId); return i < 0 ? null : doc.objects[i]; }
  function entries() { return P ? P.channels() : []; }
  function selectedEntry() { return sel.channel === null ? null : entryById[sel.channel] || null; }
  function fps() { return doc.header.fps > 0 ? doc.header.fps : 30; }
  function snapT(t) { return flags.snap ? Math.round(t * fps()) / fps() : t; }
  function el(tag, cls, text) {
    var e = document.createElement(tag);
    if (cls) e.className = cls;
    if (text !== undefined) e.textContent = text;
    return e;
  }
  // A typed number: a number when the text is one, otherwise the text itself, which the server
  // refuses with a located message (so "NaN", "" or "abc" reach the page as the server's error).
  function typed(text) {
    var s = String(text).trim();
    if (/^[-+]?(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?$/.test(s)) {
      var x = Number(s);
      if (isFinite(x)) return x;
    }
    return s;
  }
  function fmt(v) {
    if (v === null || v === undefined) return "\u2013";
    if (typeof v !== "number") return String(v);
    if (v === 0) return "0";
    var a = Math.abs(v);
    if (a >= 1e6 || a < 1e-4) return v.toExponential(4).replace(/\.?0+e/, "e");
    return String(Number(v.toPrecision(6)));
  }

  // ---- Requests ---------------------------------------------------------------------------

  function settle() {
    if (inflight === 0 && !queue.length) {
      var w = idleWaiters; idleWaiters = [];
      w.forEach(function (f) { f(); });
    }
  }
  function whenIdle() {
    return new Promise(function (resolve) { idleWaiters.push(resolve); settle(); });
  }
  // A request to the API: resolves to {status, body} (body: the parsed JSON, or {error}).
  function api(method, path, body, headers) {
    inflight++;
    var h = { "X-Animcurve-Token": TOKEN };
    if (body !== undefined) h["Content-Type"] = "application/json";
    Object.keys(headers || {}).forEach(function (k) { h[k] = headers[k]; });
    return fetch(path, { method: method, headers: h, body: body === undefined ? undefined : JSON.stringify(body) })
      .then(function (r) {
        return r.text().then(function (text) {
          var parsed;
          try { parsed = text ? JSON.parse(text) : {}; } catch (e) { parsed = { error: text || ("HTTP " + r.status) }; }
          return { status: r.status, body: parsed };
        });
      }, function (e) { return { status: 0, body: { error: "the server does not answer (" + e.message + ")" } }; })
      .then(function (r) { inflight--; setTimeout(settle, 0); return r; });
  }

  // An edit: the ops are sent after the ones queued before. record: push an undo entry when
  // it succeeds. coalesce: a key; a queued edit with the same key is replaced by this one
  // (a drag sends its latest state when the previous response is back).
  function submit(ops, options) {
    options = options || {};
    return new Promise(function (resolve) {
      var last = queue[queue.length - 1];
      if (options.coalesce && last && last.coalesce === options.coalesce) {
        last.resolve({ superseded: true });
        queue.pop();
      }
      queue.push({ ops: ops, record: !!options.record, coalesce: options.coalesce, resolve: resolve,
                   label: options.label || "" });
      pump();
    });
  }
  function pump() {
    if (editing || !queue.length) return;
    var item = queue.shift();
    var undo = item.record ? inverse(item.ops) : null;
    editing = true;
    var sent = performance.now();
    api("POST", "/api/edit", { revision: doc.revision, ops: item.ops }).then(function (r) {
      editing = false;
      if (r.status === 200) {
        var received = performance.now();
        applyResult(r.body);
        stats.edits.push(performance.now() - sent);
        stats.apply.push(performance.now() - received);
        if (undo) pushHistory({ undo: undo, redo: item.ops, label: item.label });
        if (!drag) clearMessage();
        askValues(true);  // (while dragging: once the drag ends)
      } else {
        showError(r);
        if (r.status === 409) offerReload(r.body.error || "the scene was changed by another tab");
      }
      item.resolve({ ok: r.status === 200, status: r.status, body: r.body });
      pump();
    });
  }

  // The ops undoing `ops` on the current document (computed when they are sent).
  function inverse(ops) {
    var list = doc.objects.map(function (o) { return o.channel; });
    var header = doc.header, inv = [];
    ops.forEach(function (op) {
      if (op.op === "set") {
        inv.unshift({ op: "set", index: op.index, channel: list[op.index] });
        list[op.index] = op.channel;
      } else if (op.op === "insert") {
        inv.unshift({ op: "delete", index: op.index });
        list.splice(op.index, 0, op.channel);
      } else if (op.op === "delete") {
        inv.unshift({ op: "insert", index: op.index, channel: list[op.index] });
        list.splice(op.index, 1);
      } else if (op.op === "scene") {
        var old = { op: "scene" };
        Object.keys(op).forEach(function (k) { if (k !== "op") old[k] = header[k]; });
        inv.unshift(old);
      } else if (op.op === "insert-key") {
        inv.unshift({ op: "set", index: op.index, channel: list[op.index] });
      }
    });
    return inv;
  }

  function pushHistory(entry) {
    history.stack.length = history.pos;
    if (history.saved > history.pos) history.saved = -1;
    history.stack.push(entry);
    history.pos++;
    updateUnsaved();
  }
  function undo() {
    whenIdle().then(function () {
      if (drag || history.pos === 0) { if (history.pos === 0) message("nothing to undo"); return; }
      var e = history.stack[history.pos - 1];
      submit(clone(e.undo)).then(function (r) {
        if (r.ok) { history.pos--; updateUnsaved(); message("undone: " + e.label); }
      });
    });
  }
  function redo() {
    whenIdle().then(function () {
      if (drag || history.pos >= history.stack.length) { message("nothing to redo"); return; }
      var e = history.stack[history.pos];
      submit(clone(e.redo)).then(function (r) {
        if (r.ok) { history.pos++; updateUnsaved(); message("redone: " + e.label); }
      });
    });
  }
  function unsaved() { return history.pos !== history.saved; }
  function updateUnsaved() {
    if (!ui.unsaved) return;
    ui.unsaved.textContent = unsaved() ? "\u25cf unsaved" : "saved";
    ui.unsaved.classList.toggle("dirty", unsaved());
    ui.undo.disabled = history.pos === 0;
    ui.redo.disabled = history.pos >= history.stack.length;
  }

  // ---- The document and the page's entries ------------------------------------------------

  // A response's objects and drawn channels (only the changed ones carry their content).
  function applyResult(r) {
    if (r.revision !== undefined) doc.revision = r.revision;
    // The header comes with every response; the page redraws everything only when its timing
    // changed (a redraw of every channel's paths is most of an edit's time in a big scene).
    var h = doc.header || {};
    if (r.header && (r.header.duration !== h.duration || r.header.fps !== h.fps ||
                     r.header.loop !== h.loop)) {
      doc.header = r.header;
      P.setHeader({ duration: r.header.duration, fps: r.header.fps, loop: r.header.loop,
                    title: P.data.title });
    } else if (r.header) {
      doc.header = r.header;
    }
    if (r.objects) {
      var old = {};
      doc.objects.forEach(function (o) { old[o.id] = o; });
      doc.objects = r.objects.map(function (o) {
        return { id: o.id, channel: o.channel !== undefined ? o.channel : old[o.id].channel };
      });
    }
    if (r.drawn) {
      var previous = [], list = [], byId = {};
      r.drawn.forEach(function (d) {
        var entry = d.data ? d.data : entryById[d.id];
        if (!entry) return;
        entry.id = d.id;
        list.push(entry);
        previous.push(d.data ? entryById[d.id] || null : null);
        byId[d.id] = entry;
      });
      entryById = byId;
      P.setChannels(list, previous);
      // Selections of entries that are gone are dropped; the selected entry keeps its place.
      Object.keys(sel.keys).forEach(function (id) { if (!byId[id]) delete sel.keys[id]; });
      if (sel.channel !== null && !byId[sel.channel]) sel.channel = null;
      syncSelection();
    }
    refreshPanel();
  }

  function loadScene(r) {
    doc.file = r.file; doc.version = r.version; doc.saveable = r.saveable !== false;
    doc.note = r.note || null; doc.revision = r.revision;
    var d = r.header || r.document || {};
    doc.header = { name: d.name, duration: d.duration, fps: d.fps, loop: d.loop };
    doc.objects = (r.objects || []).map(function (o) { return { id: o.id, channel: o.channel }; });
    var list = (r.drawn || []).map(function (x) { x.data.id = x.id; return x.data; });
    if (!r.drawn) list = r.data.channels;
    var data = r.data;
    data.channels = list;
    if (!data.title) data.title = doc.file;
    entryById = {};
    list.forEach(function (e) { entryById[e.id] = e; });
    if (!P) {
      P = window.animcurvePage.start(data);
      install();
    } else {
      P.setHeader({ duration: data.duration, fps: data.fps, loop: data.loop, title: data.title });
      P.setChannels(list, list.map(function () { return null; }));
    }
    sel = { channel: null, keys: {} };
    P.select(-1);
    history = { stack: [], pos: 0, saved: 0 };
    updateUnsaved();
    ui.note.textContent = doc.note || "";
    ui.note.hidden = !doc.note;
    var title = document.getElementById("title");
    title.textContent = String(doc.file).split("/").pop();
    title.title = doc.file + (doc.header.name ? " \u2013 " + doc.header.name : "");
    document.title = title.textContent + " - animcurve edit";
    refreshPanel();
    askValues(true);
  }

  // ---- Selection --------------------------------------------------------------------------

  // The page's selected entry (a click in the list changes it) and the entries' dimming.
  function syncSelection() {
    var list = entries();
    var i = P.selected();
    var pageId = i >= 0 && list[i] ? list[i].id : null;
    if (sel.channel !== null && pageId !== sel.channel) {
      var want = list.indexOf(entryById[sel.channel]);
      if (want >= 0) P.select(want); else sel.channel = null;
    }
    list.forEach(function (c) { c.dim = sel.channel !== null && c.id !== sel.channel; });
  }
  function pageSelectionChanged() {
    var list = entries();
    var i = P.selected();
    var id = i >= 0 && list[i] ? list[i].id : null;
    if (id === sel.channel) return false;
    sel.channel = id;
    list.forEach(function (c) { c.dim = id !== null && c.id !== id; });
    refreshPanel();
    return true;
  }
  function selectChannel(id) {
    sel.channel = id;
    var list = entries();
    P.select(id === null ? -1 : list.indexOf(entryById[id]));
    list.forEach(function (c) { c.dim = id !== null && c.id !== id; });
    refreshPanel();
  }
  function selectedIndices(id) {
    return Object.keys(sel.keys[id] || {}).map(Number).sort(function (a, b) { return a - b; });
  }
  function anySelected() { return Object.keys(sel.keys).some(function (id) { return selectedIndices(id).length; }); }
  function clearKeys() { sel.keys = {}; refreshPanel(); P.redraw(); }
  function toggleKey(id, i, on) {
    var s = sel.keys[id] || (sel.keys[id] = {});
    if (on === undefined) on = !s[i];
    if (on) s[i] = true; else delete s[i];
  }
  // The selected keys grouped by channel object: [{index, object, keys: {i: [components]}}].
  function selectionByObject() {
    var groups = {};
    Object.keys(sel.keys).forEach(function (id) {
      var oi = objectIndexOf(id);
      if (oi < 0) return;
      var g = groups[oi] || (groups[oi] = { index: oi, object: doc.objects[oi], keys: {} });
      selectedIndices(id).forEach(function (k) { (g.keys[k] = g.keys[k] || []).push(componentOf(id)); });
    });
    return Object.keys(groups).map(function (k) { return groups[k]; })
      .filter(function (g) { return Object.keys(g.keys).length; });
  }

  // ---- Geometry: what is drawn where ------------------------------------------------------

  function squaresShown(c) {
    return flags.allPoints || c.id === sel.channel || selectedIndices(c.id).length > 0;
  }
  // The points the pointer can take: every shown key-form channel's keys, and the control
  // points of the curve channels whose squares are drawn.
  function hitPoints(c) {
    var o = objectOf(c.id);
    return (o && isKeyForm(o.channel)) || squaresShown(c);
  }
  function pointXY(c, k) { return [P.X(c.points[2 * k]), P.Y(P.norm(c, c.points[2 * k + 1]))]; }
  function pointAt(p) {
    var best = null, bestD = HIT_PX + 1;
    P.shown().forEach(function (c) {
      if (!c.points || !hitPoints(c)) return;
      for (var k = 0; 2 * k + 1 < c.points.length; k++) {
        var q = pointXY(c, k), d = Math.max(Math.abs(q[0] - p.x), Math.abs(q[1] - p.y));
        // The selected channel's points come first at equal distance.
        if (d < bestD || (d === bestD && c.id === sel.channel)) { bestD = d; best = { entry: c, index: k, distance: d }; }
      }
    });
    return best;
  }
  // A Bezier handle of a key-form channel under the pointer: {entry, key, side, anchor}.
  function handleAt(p) {
    var list = P.shown(), best = null, bestD = HIT_PX + 1;
    list.forEach(function (c) {
      if (!c.handles || !c.handles.length || !(list.length <= MANY || c.id === sel.channel)) return;
      var o = objectOf(c.id);
      if (!o || !isKeyForm(o.channel)) return;
      var h = c.handles;
      for (var k = 0; k + 7 < h.length; k += 8) {
        [[2, "out", 0], [4, "in", 6]].forEach(function (s) {
          var x = P.X(h[k + s[0]]), y = P.Y(P.norm(c, h[k + s[0] + 1]));
          var d = Math.hypot(x - p.x, y - p.y);
          if (d < bestD) {
            var key = keyOfSegment(o.channel, h[k], h[k + 6], s[1]);
            if (key < 0) return;
            bestD = d;
            best = { entry: c, key: key, side: s[1], anchor: [h[k + s[2]], h[k + s[2] + 1]], segment: k, distance: d };
          }
        });
      }
    });
    return best;
  }
  // The key a handle belongs to: the key the segment from t0 to t1 starts at (its out
  // handle) or ends at (its in handle; the first key for the segment across a wrap's seam).
  function keyOfSegment(ch, t0, t1, side) {
    var keys = ch.keys, a = -1;
    for (var i = 0; i < keys.length; i++) if (keys[i].t === t0) { a = i; break; }
    if (a < 0) return -1;
    if (side === "out") return a;
    if (a + 1 < keys.length && keys[a + 1].t === t1) return a + 1;
    return a + 1 < keys.length ? a + 1 : 0;
  }

  // ---- Drawing: the points, the selection, the box ----------------------------------------

  function overlay(ctx) {
    stats.draws++;
    if (pageSelectionChanged()) P.redrawLayer();
    var rect = P.canvas.getBoundingClientRect();
    drawnPoints = {};
    var plot = P.plot();
    P.shown().forEach(function (c) {
      if (!c.points || !squaresShown(c)) return;
      var s = sel.keys[c.id] || {}, list = [];
      for (var k = 0; 2 * k + 1 < c.points.length; k++) {
        var q = pointXY(c, k);
        if (!isFinite(q[0]) || !isFinite(q[1])) continue;
        if (q[0] < plot.left - 4 || q[0] > plot.left + plot.width + 4 ||
            q[1] < plot.top - 4 || q[1] > plot.top + plot.height + 4) continue;
        var on = !!s[k];
        ctx.fillStyle = on ? "#ffd24a" : "#15171a";
        ctx.strokeStyle = on ? "#ffffff" : c.colour;
        ctx.lineWidth = 1.4;
        var r = on ? 4.5 : 3.5;
        ctx.fillRect(q[0] - r, q[1] - r, 2 * r, 2 * r);
        ctx.strokeRect(q[0] - r, q[1] - r, 2 * r, 2 * r);
        list.push({ x: rect.left + q[0], y: rect.top + q[1], index: k });
      }
      drawnPoints[c.id] = { name: c.name, points: list };
    });
    if (drag && drag.kind === "box" && drag.moved) {
      var x0 = Math.min(drag.x0, drag.x1), y0 = Math.min(drag.y0, drag.y1);
      ctx.fillStyle = "rgba(91, 156, 240, 0.12)";
      ctx.strokeStyle = "rgba(91, 156, 240, 0.9)";
      ctx.lineWidth = 1;
      ctx.setLineDash([4, 3]);
      ctx.fillRect(x0, y0, Math.abs(drag.x1 - drag.x0), Math.abs(drag.y1 - drag.y0));
      ctx.strokeRect(x0 + 0.5, y0 + 0.5, Math.abs(drag.x1 - drag.x0), Math.abs(drag.y1 - drag.y0));
      ctx.setLineDash([]);
    }
    if (P.cursor() !== values.t || values.stale) askValues(false);
  }

  // ---- Pointer ----------------------------------------------------------------------------

  function pointerdown(e, p) {
    closeMenu();
    if (e.button !== 0) return false;
    var plot = P.plot();
    if (p.x < plot.left || p.x > plot.left + plot.width || p.y < plot.top || p.y > plot.top + plot.height) return false;
    var boxing = e.ctrlKey || e.metaKey || flags.boxMode;
    var h = boxing ? null : handleAt(p);
    var hit = boxing ? null : pointAt(p);
    // A key over its own handle (a zero width) is the key.
    if (h && hit && hit.distance <= h.distance) h = null;
    if (h) {
      selectChannel(h.entry.id);
      drag = { kind: "handle", x0: p.x, y0: p.y, handle: h, moved: false, index: objectIndexOf(h.entry.id),
               before: clone(objectOf(h.entry.id).channel), last: null };
      return true;
    }
    if (hit) {
      var id = hit.entry.id;
      if (e.shiftKey) {
        toggleKey(id, hit.index);
        if (sel.channel !== id) selectChannel(id); else refreshPanel();
        P.redraw();
        drag = { kind: "none" };
        return true;
      }
      if (!(sel.keys[id] && sel.keys[id][hit.index])) { sel.keys = {}; toggleKey(id, hit.index, true); }
      selectChannel(id);
      startPointsDrag(p);
      drag.clicked = { id: id, index: hit.index };
      P.redraw();
      return true;
    }
    if (boxing) {
      drag = { kind: "box", x0: p.x, y0: p.y, x1: p.x, y1: p.y, moved: false, add: e.shiftKey,
               ctrl: e.ctrlKey || e.metaKey };
      flags.boxMode = false;
      return true;
    }
    press = { x: p.x, y: p.y };
    return false;
  }

  function startPointsDrag(p) {
    var groups = selectionByObject().map(function (g) {
      return { index: g.index, id: g.object.id, keys: g.keys, base: clone(g.object.channel),
               keyForm: isKeyForm(g.object.channel) };
    });
    drag = { kind: "points", x0: p.x, y0: p.y, moved: false, groups: groups, last: null };
  }
  function viewRange() { return window.animcurveView.visibleRange(); }

  function pointermove(e, p) {
    if (!drag) return false;
    if (drag.kind === "none") return true;
    var dx = p.x - drag.x0, dy = p.y - drag.y0;
    if (Math.abs(dx) + Math.abs(dy) >= MOVE_PX) drag.moved = true;
    if (drag.kind === "box") { drag.x1 = p.x; drag.y1 = p.y; P.redraw(); return true; }
    if (!drag.moved) return true;
    if (drag.kind === "points") movePoints(dx, dy, e.shiftKey);
    else if (drag.kind === "handle") moveHandle(p);
    return true;
  }

  // The selected keys or points moved by (dx, dy) pixels from where the drag started.
  function movePoints(dx, dy, oneAxis) {
    if (oneAxis) { if (Math.abs(dx) >= Math.abs(dy)) dy = 0; else dx = 0; }
    var r = viewRange(), plot = P.plot();
    var dt = dx / plot.width * (r.t1 - r.t0);
    var dvView = -dy / plot.height * (r.v1 - r.v0);
    var ops = [], refused = null, newSel = {};
    drag.groups.forEach(function (g) {
      var ch = clone(g.base);
      var entryOf = function (comp) { return entryById[g.id + "." + comp]; };
      var shift = function (comp, v) {
        var c = entryOf(comp);
        return c ? P.unnorm(c, P.norm(c, v) + dvView) : v + dvView;
      };
      if (g.keyForm) {
        var order = ch.keys.map(function (k, i) { return i; });
        Object.keys(g.keys).forEach(function (k) {
          var key = ch.keys[k];
          if (dx !== 0) key.t = snapT(g.base.keys[k].t + dt);
          if (dy !== 0) {
            g.keys[k].forEach(function (comp) {
              if (Array.isArray(key.v)) {
                key.v[comp] = shift(comp, g.base.keys[k].v[comp]);
                if (Array.isArray(key.v_in)) key.v_in[comp] = key.v_in[comp] + (key.v[comp] - g.base.keys[k].v[comp]);
              } else {
                key.v = shift(comp, g.base.keys[k].v);
                if (typeof key.v_in === "number") key.v_in = key.v_in + (key.v - g.base.keys[k].v);
              }
            });
          }
        });
        // Keys dragged past a neighbour take their place in time order; two at one time: no.
        order.sort(function (a, b) { return ch.keys[a].t - ch.keys[b].t || a - b; });
        for (var j = 1; j < order.length; j++) {
          if (ch.keys[order[j]].t === ch.keys[order[j - 1]].t) {
            refused = "two keys of " + ch.name + " at t = " + ch.keys[order[j]].t + ": a key moves past its neighbour, not onto it";
          }
        }
        var place = {};
        order.forEach(function (orig, pos) { place[orig] = pos; });
        ch.keys = order.map(function (i) { return ch.keys[i]; });
        Object.keys(g.keys).forEach(function (k) {
          g.keys[k].forEach(function (comp) {
            var id = g.id + "." + comp;
            (newSel[id] = newSel[id] || {})[place[k]] = true;
          });
        });
      } else {
        var n = ch.points.length, segs = Math.floor((n - 1) / 3);
        Object.keys(g.keys).forEach(function (k) {
          var i = Number(k), q = g.base.points[i];
          var isKey = ch.curve === "b-spline" ? false : ch.curve !== "bezier" || i % 3 === 0 || i > 3 * segs;
          var t = q[0] + dt;
          ch.points[i] = [dx === 0 ? q[0] : isKey ? snapT(t) : t, dy === 0 ? q[1] : shift(0, q[1])];
          (newSel[g.id + ".0"] = newSel[g.id + ".0"] || {})[i] = true;
        });
      }
      ops.push({ op: "set", index: g.index, channel: ch });
    });
    if (refused) { message(refused); return; }
    sel.keys = newSel;
    sendDrag(ops);
  }

  // A handle at the pointer: that side of the key gets the explicit tangent {slope, width}.
  function moveHandle(p) {
    var h = drag.handle, c = h.entry, ch = clone(drag.before);
    var t = P.timeAt(p.x), v = P.unnorm(c, P.valueAtY(p.y));
    var dt = h.side === "out" ? t - h.anchor[0] : h.anchor[0] - t;
    var dv = h.side === "out" ? v - h.anchor[1] : h.anchor[1] - v;
    if (!(Math.abs(dt) > 0)) return;
    var slope = dv / dt, width = Math.abs(dt);
    var key = ch.keys[h.key], comp = componentOf(c.id);
    var explicit = { slope: slope, width: width };
    if (Array.isArray(key.v)) {
      var slopes = trackSlopes(drag.before, h.key, h.side, c.id);
      if (!slopes) { message("this side's tangent of the other components is not known: set the tangent with V first"); return; }
      slopes[comp] = slope;
      explicit.slope = slopes;
    }
    splitTangent(key);
    key[h.side] = explicit;
    sendDrag([{ op: "set", index: drag.index, channel: ch }]);
  }
  // The slopes of every component on one side of a track's key: from its explicit tangent,
  // else from the components' drawn handles.
  function trackSlopes(ch, k, side, entryId) {
    var key = ch.keys[k], tan = key[side] !== undefined ? key[side] : key.tangent;
    if (tan && typeof tan === "object" && Array.isArray(tan.slope)) return tan.slope.slice();
    var oid = objectIdOf(entryId), out = [];
    for (var comp = 0; comp < key.v.length; comp++) {
      var c = entryById[oid + "." + comp], found = null;
      if (!c || !c.handles) return null;
      for (var j = 0; j + 7 < c.handles.length; j += 8) {
        var h = c.handles;
        if (keyOfSegment(ch, h[j], h[j + 6], side) !== k) continue;
        if (side === "out" && h[j] === key.t) found = (h[j + 3] - h[j + 1]) / (h[j + 2] - h[j]);
        if (side === "in" && (h[j + 6] === key.t || k === 0)) found = (h[j + 7] - h[j + 5]) / (h[j + 6] - h[j + 4]);
      }
      if (found === null || !isFinite(found)) return null;
      out.push(found);
    }
    return out;
  }
  // A key's "tangent" (both sides) written as "in" and "out", so that one side can change.
  function splitTangent(key) {
    if (key.tangent === undefined) return;
    key["in"] = clone(key.tangent);
    key.out = clone(key.tangent);
    delete key.tangent;
  }

  function sendDrag(ops) {
    drag.last = ops;
    submit(ops, { coalesce: "drag" });
    P.redraw();
  }

  function pointerup(e, p) {
    if (!drag) {
      if (press && Math.abs(p.x - press.x) + Math.abs(p.y - press.y) < MOVE_PX && anySelected()) clearKeys();
      press = null;
      return false;
    }
    var d = drag;
    drag = null;
    if (d.kind === "box") {
      if (!d.moved) {
        if (d.ctrl) addCurvePoint(p);
        else if (!d.add) clearKeys();
      } else {
        boxSelect(d);
      }
      P.redraw();
      return true;
    }
    if (d.kind === "points" && !d.moved && d.clicked) {
      // A click on one of several selected keys selects that one.
      sel.keys = {};
      toggleKey(d.clicked.id, d.clicked.index, true);
      refreshPanel();
      P.redraw();
    }
    if (d.kind === "points" || d.kind === "handle") finishDrag(d);
    askValues(true);
    return true;
  }
  function cancelDrag() {
    if (!drag) return;
    var d = drag;
    drag = null;
    if (d.kind === "points" || d.kind === "handle") {
      var ops = d.kind === "points"
        ? d.groups.map(function (g) { return { op: "set", index: g.index, channel: g.base }; })
        : [{ op: "set", index: d.index, channel: d.before }];
      if (d.last) submit(ops, { coalesce: "drag" });
      message("drag cancelled");
    }
    P.redraw();
  }
  // A drag is one undo entry: from the channels before it to the ones the server accepted last.
  function finishDrag(d) {
    if (!d.last) return;
    var before = d.kind === "points"
      ? d.groups.map(function (g) { return { index: g.index, id: g.id, channel: g.base }; })
      : [{ index: d.index, id: objectOf(d.handle.entry.id).id, channel: d.before }];
    whenIdle().then(function () {
      var undoOps = [], redoOps = [];
      before.forEach(function (b) {
        var i = -1;
        doc.objects.forEach(function (o, k) { if (o.id === b.id) i = k; });
        if (i < 0) return;
        if (JSON.stringify(doc.objects[i].channel) === JSON.stringify(b.channel)) return;
        undoOps.push({ op: "set", index: i, channel: b.channel });
        redoOps.push({ op: "set", index: i, channel: doc.objects[i].channel });
      });
      if (undoOps.length) pushHistory({ undo: undoOps, redo: redoOps, label: d.kind === "handle" ? "handle drag" : "move" });
      refreshPanel();
    });
  }

  function boxSelect(d) {
    if (!d.add) sel.keys = {};
    var x0 = Math.min(d.x0, d.x1), x1 = Math.max(d.x0, d.x1), y0 = Math.min(d.y0, d.y1), y1 = Math.max(d.y0, d.y1);
    var first = null;
    P.shown().forEach(function (c) {
      if (!c.points || !hitPoints(c)) return;
      for (var k = 0; 2 * k + 1 < c.points.length; k++) {
        var q = pointXY(c, k);
        if (q[0] >= x0 && q[0] <= x1 && q[1] >= y0 && q[1] <= y1) {
          toggleKey(c.id, k, true);
          if (first === null) first = c.id;
        }
      }
    });
    if (first !== null && (sel.channel === null || !sel.keys[sel.channel])) selectChannel(first);
    else refreshPanel();
  }

  // Ctrl-click on a curve channel: a control point at the click, in t order in its points.
  function addCurvePoint(p) {
    var c = selectedEntry(), o = c && objectOf(c.id);
    if (!o || isKeyForm(o.channel)) {
      message("Ctrl-click adds a control point to the selected curve channel (key-form channels: I inserts a key)");
      return;
    }
    var t = snapT(P.timeAt(p.x)), v = P.unnorm(c, P.valueAtY(p.y));
    var ch = clone(o.channel), at = ch.points.length;
    for (var i = 0; i < ch.points.length; i++) if (ch.points[i][0] > t) { at = i; break; }
    ch.points.splice(at, 0, [t, v]);
    if (Array.isArray(ch.slopes)) ch.slopes.splice(at, 0, 0);
    var oi = objectIndexOf(c.id);
    submit([{ op: "set", index: oi, channel: ch }], { record: true, label: "add point" }).then(function (r) {
      if (!r.ok) return;
      sel.keys = {};
      toggleKey(c.id, at, true);
      refreshPanel();
      P.redraw();
    });
  }

  // ---- Commands ---------------------------------------------------------------------------

  function deleteSelected() {
    var groups = selectionByObject();
    if (!groups.length) { message("nothing selected to delete"); return; }
    var ops = [];
    for (var g = 0; g < groups.length; g++) {
      var ch = clone(groups[g].object.channel), gone = groups[g].keys;
      var list = isKeyForm(ch) ? "keys" : "points";
      var kept = ch[list].filter(function (x, i) { return gone[i] === undefined; });
      if (!kept.length) {
        message(ch.name + ": a channel keeps at least one " + (list === "keys" ? "key" : "point") +
                " (delete the channel instead)");
        return;
      }
      if (list === "points" && Array.isArray(ch.slopes)) ch.slopes = ch.slopes.filter(function (x, i) { return gone[i] === undefined; });
      ch[list] = kept;
      ops.push({ op: "set", index: groups[g].index, channel: ch });
    }
    submit(ops, { record: true, label: "delete" }).then(function (r) {
      if (r.ok) { sel.keys = {}; refreshPanel(); P.redraw(); }
    });
  }

  function insertKey() {
    var c = selectedEntry();
    if (!c) { message("select a channel first (click its name or a key)"); return; }
    var t = P.cursor();
    if (t === null) { message("put the cursor on a time first (move the pointer over the graph)"); return; }
    t = snapT(t);
    var oi = objectIndexOf(c.id);
    submit([{ op: "insert-key", index: oi, t: t }], { record: true, label: "insert key" }).then(function (r) {
      if (!r.ok) return;
      var o = doc.objects[oi], list = isKeyForm(o.channel) ? o.channel.keys.map(function (k) { return k.t; })
                                                          : o.channel.points.map(function (q) { return q[0]; });
      sel.keys = {};
      var at = list.indexOf(t);
      if (at >= 0) toggleKey(c.id, at, true);
      refreshPanel();
      P.redraw();
    });
  }

  // The selected keys of key-form channels changed by f(key, channel, index, components,
  // object id); keys whose typed times pass a neighbour are then put in time order (the
  // selection follows them).
  function editKeys(label, f, only) {
    var groups = selectionByObject().filter(function (g) { return isKeyForm(g.object.channel); });
    if (only) {
      // One key: the one the side panel shows.
      groups = groups.filter(function (g) { return String(g.object.id) === objectIdOf(only.id); });
      groups.forEach(function (g) {
        var keys = {};
        keys[only.index] = g.keys[only.index] || [componentOf(only.id)];
        g.keys = keys;
      });
    }
    if (!groups.length) { message("select keys of a key-form channel first"); return Promise.resolve({ ok: false }); }
    var orders = [];
    var ops = groups.map(function (g) {
      var ch = clone(g.object.channel);
      Object.keys(g.keys).forEach(function (k) { f(ch.keys[k], ch, Number(k), g.keys[k], g.object.id); });
      if (ch.keys.every(function (k) { return typeof k.t === "number"; })) {
        var order = ch.keys.map(function (k, i) { return i; });
        order.sort(function (a, b) { return ch.keys[a].t - ch.keys[b].t || a - b; });
        if (order.some(function (o, i) { return o !== i; })) {
          ch.keys = order.map(function (i) { return ch.keys[i]; });
          orders.push({ id: String(g.object.id), order: order });
        }
      }
      return { op: "set", index: g.index, channel: ch };
    });
    return submit(ops, { record: true, label: label }).then(function (r) {
      if (r.ok && orders.length) {
        orders.forEach(function (o) {
          Object.keys(sel.keys).forEach(function (id) {
            if (objectIdOf(id) !== o.id) return;
            var moved = {};
            selectedIndices(id).forEach(function (k) { moved[o.order.indexOf(k)] = true; });
            sel.keys[id] = moved;
          });
        });
        refreshPanel();
        P.redraw();
      }
      return r;
    });
  }
  function setInterp(name) {
    editKeys("interpolation " + name, function (key) {
      key.interp = name;
      if (EASINGS.indexOf(name) < 0) delete key.ease;
      if (name !== "back") delete key.back;
      if (name !== "elastic") { delete key.amplitude; delete key.period; }
    });
  }
  function setEase(name) {
    editKeys("ease " + name, function (key) {
      if (EASINGS.indexOf(key.interp) >= 0) key.ease = name;
    });
  }
  // A tangent rule on both sides of the selected keys; "free": each side explicit, from the
  // handle drawn now (sides without a handle keep their tangent).
  function setTangent(rule) {
    editKeys("tangent " + rule, function (key, ch, k, comps, oid) {
      if (rule !== "free") {
        delete key["in"]; delete key.out;
        key.tangent = rule;
        return;
      }
      splitTangent(key);
      ["in", "out"].forEach(function (side) {
        var e = entryById[oid + "." + comps[0]];
        var s = e ? sideHandle(e, ch, k, side) : null;
        if (!s) return;
        if (Array.isArray(key.v)) {
          var slopes = trackSlopes(ch, k, side, e.id);
          if (!slopes) return;
          key[side] = { slope: slopes, width: s.width };
        } else {
          key[side] = { slope: s.slope, width: s.width };
        }
      });
    });
  }
  // The slope and width of one side of key k from the entry's drawn handles.
  function sideHandle(c, ch, k, side) {
    var h = c.handles || [];
    for (var j = 0; j + 7 < h.length; j += 8) {
      if (keyOfSegment(ch, h[j], h[j + 6], side) !== k) continue;
      if (side === "out" && h[j] === ch.keys[k].t) {
        var dt = h[j + 2] - h[j];
        if (dt !== 0) return { slope: (h[j + 3] - h[j + 1]) / dt, width: Math.abs(dt) };
      }
      if (side === "in") {
        var di = h[j + 6] - h[j + 4];
        if (di !== 0) return { slope: (h[j + 7] - h[j + 5]) / di, width: Math.abs(di) };
      }
    }
    return null;
  }

  function selectAll() {
    sel.keys = {};
    P.shown().forEach(function (c) {
      if (!c.points || !hitPoints(c)) return;
      for (var k = 0; 2 * k + 1 < c.points.length; k++) toggleKey(c.id, k, true);
    });
    refreshPanel();
    P.redraw();
  }

  function stepFrame(n) {
    var t = P.cursor();
    var f = t === null ? 0 : Math.round(t * fps());
    P.setCursor((f + n) / fps());
  }

  // ---- Channels and the scene -------------------------------------------------------------

  function names() { return doc.objects.map(function (o) { return o.channel.name; }); }
  function uniqueName(base) {
    var taken = names(), name = base, k = 2;
    while (taken.indexOf(name) >= 0) name = base + "." + k++;
    return name;
  }
  function newChannel(name, kind) {
    var L = doc.header.duration > 0 ? doc.header.duration : 1;
    if (kind === "keys") return { name: name, keys: [{ t: 0, v: 0 }, { t: L, v: 1 }] };
    return { name: name, curve: kind, points: [[0, 0], [L, 1]] };
  }
  function addChannel() {
    var name = ui.newName.value, kind = ui.newKind.value;
    submit([{ op: "insert", index: doc.objects.length, channel: newChannel(name, kind) }],
           { record: true, label: "add channel" }).then(function (r) {
      if (!r.ok) return;
      ui.newName.value = "";
      var o = doc.objects[doc.objects.length - 1];
      if (o) selectChannel(o.id + ".0");
    });
  }
  function duplicateChannel() {
    var c = selectedEntry(), oi = c ? objectIndexOf(c.id) : -1;
    if (oi < 0) { message("select a channel to duplicate"); return; }
    var ch = clone(doc.objects[oi].channel);
    ch.name = uniqueName(ch.name + ".copy");
    submit([{ op: "insert", index: oi + 1, channel: ch }], { record: true, label: "duplicate" }).then(function (r) {
      if (r.ok && doc.objects[oi + 1]) selectChannel(doc.objects[oi + 1].id + ".0");
    });
  }
  function deleteChannel() {
    var c = selectedEntry(), oi = c ? objectIndexOf(c.id) : -1;
    if (oi < 0) { message("select a channel to delete"); return; }
    submit([{ op: "delete", index: oi }], { record: true, label: "delete channel" }).then(function (r) {
      if (r.ok) { sel.keys = {}; selectChannel(null); }
    });
  }
  // The selected channel object changed by f(channel) (one undo entry).
  function editChannel(label, f) {
    var c = selectedEntry(), oi = c ? objectIndexOf(c.id) : -1;
    if (oi < 0) { message("select a channel first"); return Promise.resolve({ ok: false }); }
    var ch = clone(doc.objects[oi].channel);
    f(ch);
    return submit([{ op: "set", index: oi, channel: ch }], { record: true, label: label }).then(function (r) {
      if (!r.ok) refreshPanel();
      return r;
    });
  }
  function setScene(member, value) {
    var op = { op: "scene" };
    op[member] = value;
    submit([op], { record: true, label: "scene " + member }).then(function (r) { if (!r.ok) refreshPanel(); });
  }

  // ---- Values at the cursor ---------------------------------------------------------------

  // The engine's values at the cursor (POST /api/values), one request at a time; force: ask
  // again at the same time (the curves changed).
  function askValues(force) {
    if (!P) return;
    if (force) values.stale = true;
    var t = P.cursor();
    // (While an edit is in flight or dragging, the values would be of a document about to
    // change: they are asked for when the edit's response is applied, or the drag ends.)
    if (values.busy || editing || queue.length || (drag && drag.kind !== "none")) return;
    if (t === null) { values.t = null; values.stale = false; return; }
    if (t === values.t && !values.stale) return;
    values.busy = true;
    values.stale = false;
    var ids = entries().map(function (c) { return c.id; });
    api("POST", "/api/values", { t: [t] }).then(function (r) {
      values.busy = false;
      if (r.status === 200 && r.body.values) {
        values.t = t;
        values.ids = ids;
        values.values = r.body.values.map(function (v) { return v[0]; });
        showValues();
      } else {
        values.t = t;
        showError(r);
      }
      if (P.cursor() !== values.t || values.stale) askValues(false);
    });
  }
  function showValues() {
    values.ids.forEach(function (id, i) {
      var c = entryById[id];
      if (!c || !c.valueEl) return;
      var v = values.values[i];
      var title = "\u03b8(" + values.t + ") = " + v + " (the engine's value)";
      if (c.valueEl.title === title && c.valueEl.classList.contains("engine")) return;  // (unchanged)
      c.valueEl.textContent = fmt(v);
      c.valueEl.title = title;
      c.valueEl.classList.add("engine");
    });
  }
  function readout() {
    var byName = {}, byId = {};
    values.ids.forEach(function (id, i) {
      byId[id] = values.values[i];
      if (entryById[id]) byName[entryById[id].name] = values.values[i];
    });
    return { t: values.t, values: byName, ids: byId };
  }

  // ---- Save and reload --------------------------------------------------------------------

  function save(overwrite) {
    closeDialog();
    return whenIdle().then(function () {
      if (!doc.saveable) { message(doc.note || "this file cannot be saved here"); return { ok: false }; }
      return api("POST", "/api/save", { overwrite: !!overwrite }, { "If-Match": doc.version }).then(function (r) {
        if (r.status === 200) {
          doc.version = r.body.version || doc.version;
          history.saved = history.pos;
          updateUnsaved();
          message("saved " + (r.body.file || doc.file));
          return { ok: true };
        }
        showError(r);
        if (r.status === 409) {
          dialog((r.body.error || "the file changed") + (r.body.conflict === "version" ? " (by another tab)" : ""),
                 [["Reload", reload], ["Overwrite", function () { save(true); }], ["Cancel", closeDialog]]);
        }
        return { ok: false, status: r.status, body: r.body };
      });
    });
  }
  function reload() {
    closeDialog();
    return whenIdle().then(function () {
      return api("POST", "/api/reload", {}).then(function (r) {
        if (r.status === 200) { loadScene(r.body); message("reloaded " + doc.file); } else showError(r);
      });
    });
  }
  // Another tab changed the server's document: the page takes it as the server has it (the
  // other tab's edits are not saved yet, so the page counts them as unsaved).
  function offerReload(text) {
    dialog(text, [["Reload", resync], ["Cancel", closeDialog]]);
  }
  function resync() {
    closeDialog();
    return whenIdle().then(function () {
      return api("GET", "/api/scene").then(function (r) {
        if (r.status !== 200) { showError(r); return; }
        loadScene(r.body);
        history.saved = -1;
        updateUnsaved();
        message("the scene as the other tab left it (not saved)");
      });
    });
  }

  // ---- Messages, menus, dialogs, help -----------------------------------------------------

  function message(text, lines, bad) {
    ui.message.textContent = "";
    ui.message.hidden = !text;
    ui.message.classList.toggle("bad", !!bad);
    if (!text) return;
    ui.message.appendChild(el("div", "head", text));
    (lines || []).forEach(function (l) { ui.message.appendChild(el("div", "line", l)); });
    var close = el("button", "close", "\u00d7");
    close.type = "button";
    close.title = "Dismiss";
    close.addEventListener("click", clearMessage);
    ui.message.appendChild(close);
  }
  function clearMessage() { message(""); }
  function showError(r) {
    var b = r.body || {};
    var lines = (b.errors || []).map(function (e) { return e.text || ((e.pointer || "") + ": " + e.message); });
    var head = b.error || ("HTTP " + r.status);
    if (lines.length === 1 && lines[0].indexOf(head) >= 0) head = "refused (nothing changed):";
    message(head, lines, true);
  }

  function closeMenu() { if (ui.menu) { ui.menu.remove(); ui.menu = null; } }
  // A menu at the pointer: groups of [label, action, current].
  function menu(title, groups) {
    closeMenu();
    var m = el("div", "edit-menu");
    m.appendChild(el("div", "title", title));
    groups.forEach(function (g) {
      var row = el("div", "group");
      if (g.label) row.appendChild(el("span", "label", g.label));
      g.items.forEach(function (it) {
        var b = el("button", it[2] ? "on" : "", it[0]);
        b.type = "button";
        b.dataset.value = it[0];
        b.addEventListener("click", function () { closeMenu(); it[1](); });
        row.appendChild(b);
      });
      m.appendChild(row);
    });
    document.body.appendChild(m);
    var x = Math.min(lastPointer.x, window.innerWidth - m.offsetWidth - 8);
    var y = Math.min(lastPointer.y, window.innerHeight - m.offsetHeight - 8);
    m.style.left = Math.max(4, x) + "px";
    m.style.top = Math.max(4, y) + "px";
    ui.menu = m;
  }
  function firstSelectedKey() {
    var g = selectionByObject().filter(function (x) { return isKeyForm(x.object.channel); })[0];
    if (!g) return null;
    return g.object.channel.keys[Object.keys(g.keys)[0]];
  }
  function interpMenu() {
    var k = firstSelectedKey();
    if (!k) { message("T: select keys of a key-form channel first"); return; }
    var cur = k.interp || "bezier";
    menu("Interpolation", [
      { items: INTERPS.map(function (n) { return [n, function () { setInterp(n); }, n === cur]; }) },
      { label: "ease", items: EASES.map(function (n) { return [n, function () { setEase(n); }, n === (k.ease || "auto") && EASINGS.indexOf(cur) >= 0]; }) }
    ]);
  }
  function tangentMenu() {
    if (!firstSelectedKey()) { message("V: select keys of a key-form channel first"); return; }
    menu("Tangent (both sides)", [
      { items: RULES.concat(["free"]).map(function (n) { return [n, function () { setTangent(n); }, false]; }) }
    ]);
  }

  function closeDialog() { if (ui.dialog) { ui.dialog.remove(); ui.dialog = null; } }
  function dialog(text, buttons) {
    closeDialog();
    var d = el("div", "edit-dialog");
    d.setAttribute("role", "dialog");
    d.appendChild(el("div", "text", text));
    var row = el("div", "buttons");
    buttons.forEach(function (b) {
      var x = el("button", "", b[0]);
      x.type = "button";
      x.addEventListener("click", b[1]);
      row.appendChild(x);
    });
    d.appendChild(row);
    document.body.appendChild(d);
    ui.dialog = d;
  }

  function toggleHelp(on) {
    if (on === undefined) on = ui.help.hidden;
    ui.help.hidden = !on;
  }

  // ---- Keys -------------------------------------------------------------------------------

  function isFormControl(t) {
    return t && (t.tagName === "INPUT" || t.tagName === "SELECT" || t.tagName === "TEXTAREA" ||
                 t.tagName === "BUTTON" || t.isContentEditable);
  }
  function keydown(e) {
    var ctrl = e.ctrlKey || e.metaKey, key = e.key, lower = key.length === 1 ? key.toLowerCase() : key;
    if (ctrl && lower === "s") { e.preventDefault(); save(false); return true; }
    if (isFormControl(e.target)) {
      if (key === "Escape") e.target.blur();
      // Buttons take Enter and Space themselves; a text field keeps every key.
      return true;
    }
    if (key === "Escape") {
      if (drag) cancelDrag();
      closeMenu(); closeDialog(); toggleHelp(false);
      return true;
    }
    if (ctrl && (lower === "z" || lower === "y")) {
      e.preventDefault();
      if (lower === "y" || e.shiftKey) redo(); else undo();
      return true;
    }
    if (ctrl || drag) return false;
    var handled = true;
    if (key === "Delete" || key === "Backspace" || lower === "x") deleteSelected();
    else if (lower === "i") insertKey();
    else if (lower === "t") interpMenu();
    else if (lower === "v") tangentMenu();
    else if (e.code === "KeyA" && e.altKey) clearKeys();
    else if (lower === "a") selectAll();
    else if (lower === "b") { flags.boxMode = true; message("box select: drag a rectangle"); }
    else if (key === "ArrowLeft") stepFrame(-1);
    else if (key === "ArrowRight") stepFrame(1);
    else if (key === "?") toggleHelp();
    else handled = false;
    if (handled) e.preventDefault();
    return handled;
  }

  // ---- The side panel ---------------------------------------------------------------------

  function field(parent, label, input, title) {
    var row = el("label", "field");
    row.appendChild(el("span", "label", label));
    row.appendChild(input);
    if (title) row.title = title;
    parent.appendChild(row);
    return input;
  }
  function textInput(name, onChange) {
    var i = el("input");
    i.type = "text";
    i.name = name;
    i.spellcheck = false;
    i.autocomplete = "off";
    i.addEventListener("change", function () { onChange(i.value); });
    return i;
  }
  function selectInput(name, options, onChange) {
    var s = el("select");
    s.name = name;
    options.forEach(function (o) { var x = el("option", "", o); x.value = o; s.appendChild(x); });
    s.addEventListener("change", function () { onChange(s.value); });
    return s;
  }
  function setValue(input, v) { if (document.activeElement !== input) input.value = v === undefined || v === null ? "" : String(v); }

  // The key side's tangent editor: a rule, or "explicit" with slope and width (a row of the
  // grid `parent`).
  function tangentRow(parent, side) {
    var rule = selectInput(side + "-rule", RULES.concat(["explicit"]), function () { applyTangent(side); });
    var slope = textInput(side + "-slope", function () { applyTangent(side); });
    var width = textInput(side + "-width", function () { applyTangent(side); });
    rule.title = "The " + side + " side's tangent: a rule, or explicit (slope and width)";
    slope.title = "d\u03b8/dt per second (explicit tangents)";
    width.title = "the handle's length in seconds (empty: a third of the interval)";
    parent.appendChild(el("span", "label", side));
    parent.appendChild(rule);
    parent.appendChild(slope);
    parent.appendChild(width);
    return { rule: rule, slope: slope, width: width };
  }
  function applyTangent(side) {
    var f = ui.key[side];
    editKeys(side + " tangent", function (key, ch, k, comps) {
      splitTangent(key);
      if (f.rule.value !== "explicit") { key[side] = f.rule.value; return; }
      var t = { slope: typed(f.slope.value) };
      if (f.width.value.trim() !== "") t.width = typed(f.width.value);
      if (Array.isArray(key.v)) {
        var old = key[side] && typeof key[side] === "object" && Array.isArray(key[side].slope) ? key[side].slope.slice() : key.v.map(function () { return 0; });
        old[comps[0]] = t.slope;
        t.slope = old;
      }
      key[side] = t;
    }).then(function (r) { if (!r.ok) refreshPanel(); });
  }

  function buildPanel() {
    var side = document.getElementById("side");
    var panel = el("div", "");
    panel.id = "edit-panel";
    side.insertBefore(panel, document.getElementById("legend"));
    ui.panel = panel;

    // The selected key of a key-form channel.
    var keyBox = el("section", "edit-section");
    keyBox.appendChild(el("h3", "", "Key"));
    ui.key = { box: keyBox };
    // Typed numbers change the key the panel shows (the first selected one).
    var keyNum = function (member) {
      return function (text) {
        var c = selectedEntry(), first = c ? selectedIndices(c.id)[0] : undefined;
        if (first === undefined) return;
        editKeys(member, function (key, ch, k, comps) {
          var x = typed(text);
          if (member === "v_in" && String(text).trim() === "") { delete key.v_in; return; }
          if (member === "t") { key.t = x; return; }
          if (Array.isArray(key.v)) {
            if (member === "v_in" && !Array.isArray(key.v_in)) key.v_in = key.v.slice();
            key[member][comps[0]] = x;
          } else {
            key[member] = x;
          }
        }, { id: c.id, index: first }).then(function (r) { if (!r.ok) refreshPanel(); });
      };
    };
    var grid = el("div", "grid");
    ui.key.t = field(grid, "t", textInput("key-t", keyNum("t")), "the key's time in seconds");
    ui.key.v = field(grid, "v", textInput("key-v", keyNum("v")), "the value at the key");
    ui.key.v_in = field(grid, "v_in", textInput("key-v_in", keyNum("v_in")), "the value arriving from the left (empty: none)");
    keyBox.appendChild(grid);
    var grid2 = el("div", "grid");
    ui.key.interp = field(grid2, "interp", selectInput("key-interp", INTERPS, setInterp));
    ui.key.ease = field(grid2, "ease", selectInput("key-ease", EASES, setEase));
    keyBox.appendChild(grid2);
    var tangents = el("div", "tangents");
    ["", "tangent", "slope", "width"].forEach(function (h) { tangents.appendChild(el("span", "head", h)); });
    ui.key["in"] = tangentRow(tangents, "in");
    ui.key.out = tangentRow(tangents, "out");
    keyBox.appendChild(tangents);
    panel.appendChild(keyBox);

    // The selected point of a curve channel.
    var pointBox = el("section", "edit-section");
    pointBox.appendChild(el("h3", "", "Point"));
    ui.point = { box: pointBox };
    var pointNum = function (which) {
      return function (text) {
        var c = selectedEntry(), k = c ? selectedIndices(c.id)[0] : undefined;
        if (k === undefined) return;
        editChannel("point " + (which ? "v" : "t"), function (ch) { ch.points[k][which] = typed(text); });
      };
    };
    var pg = el("div", "grid");
    ui.point.t = field(pg, "t", textInput("point-t", pointNum(0)));
    ui.point.v = field(pg, "v", textInput("point-v", pointNum(1)));
    pointBox.appendChild(pg);
    panel.appendChild(pointBox);

    // The selected channel.
    var chBox = el("section", "edit-section");
    chBox.appendChild(el("h3", "", "Channel"));
    ui.ch = { box: chBox };
    ui.ch.name = field(chBox, "name", textInput("channel-name", function (v) {
      editChannel("rename", function (ch) { ch.name = v; });
    }));
    var cg = el("div", "grid");
    ui.ch.curve = field(cg, "curve", selectInput("channel-curve", CURVES, function (v) {
      editChannel("curve " + v, function (ch) {
        ch.curve = v;
        if (v !== "catmull-rom") delete ch.tension;
        if (v !== "hermite") delete ch.slopes;
      });
    }));
    ui.ch.tension = field(cg, "tension", textInput("channel-tension", function (v) {
      editChannel("tension", function (ch) { if (String(v).trim() === "") delete ch.tension; else ch.tension = typed(v); });
    }), "Catmull-Rom tension, 0 to 1");
    var wrap = el("input");
    wrap.type = "checkbox";
    wrap.name = "channel-wrap";
    wrap.addEventListener("change", function () {
      editChannel("wrap", function (ch) {
        ch.wrap = wrap.checked;
        if (wrap.checked) { delete ch.pre; delete ch.post; }
      });
    });
    ui.ch.wrap = field(cg, "wrap", wrap, "periodic with the scene's duration");
    ["pre", "post"].forEach(function (m) {
      ui.ch[m] = field(cg, m, selectInput("channel-" + m, EXTRAPOLATIONS, function (v) {
        editChannel(m + " " + v, function (ch) { ch[m] = v; if (ch.wrap) ch.wrap = false; });
      }));
    });
    ui.ch.regression = field(cg, "regression", selectInput("channel-regression", REGRESSIONS, function (v) {
      editChannel("regression " + v, function (ch) { ch.regression = v; });
    }));
    chBox.appendChild(cg);
    var buttons = el("div", "buttons");
    [["Duplicate", duplicateChannel, "edit-duplicate"], ["Delete channel", deleteChannel, "edit-delete-channel"]].forEach(function (b) {
      var x = el("button", "", b[0]);
      x.type = "button";
      x.id = b[2];
      x.addEventListener("click", b[1]);
      buttons.appendChild(x);
    });
    chBox.appendChild(buttons);
    ui.ch.repairs = el("ul", "repairs");
    chBox.appendChild(ui.ch.repairs);
    panel.appendChild(chBox);

    // A new channel.
    var addBox = el("section", "edit-section");
    addBox.appendChild(el("h3", "", "New channel"));
    var ag = el("div", "row");
    ui.newName = el("input");
    ui.newName.type = "text";
    ui.newName.name = "new-name";
    ui.newName.placeholder = "name";
    ui.newKind = selectInput("new-kind", ["keys"].concat(CURVES), function () {});
    var add = el("button", "", "Add");
    add.type = "button";
    add.id = "edit-add";
    add.addEventListener("click", addChannel);
    ag.appendChild(ui.newName); ag.appendChild(ui.newKind); ag.appendChild(add);
    addBox.appendChild(ag);
    panel.appendChild(addBox);

    // The scene.
    var sceneBox = el("section", "edit-section");
    sceneBox.appendChild(el("h3", "", "Scene"));
    var sg = el("div", "grid");
    ui.scene = {};
    ui.scene.name = field(sg, "name", textInput("scene-name", function (v) { setScene("name", v); }));
    ui.scene.duration = field(sg, "duration", textInput("scene-duration", function (v) { setScene("duration", typed(v)); }), "seconds");
    ui.scene.fps = field(sg, "fps", textInput("scene-fps", function (v) { setScene("fps", typed(v)); }));
    var loop = el("input");
    loop.type = "checkbox";
    loop.name = "scene-loop";
    loop.addEventListener("change", function () { setScene("loop", loop.checked); });
    ui.scene.loop = field(sg, "loop", loop);
    sceneBox.appendChild(sg);
    panel.appendChild(sceneBox);
  }

  function refreshPanel() {
    if (!ui.panel) return;
    var c = selectedEntry(), o = c ? objectOf(c.id) : null, ch = o ? o.channel : null;
    var keyForm = isKeyForm(ch);
    var idx = c ? selectedIndices(c.id) : [];
    // Key.
    ui.key.box.hidden = !(keyForm && idx.length);
    if (keyForm && idx.length) {
      var key = ch.keys[idx[0]], comp = componentOf(c.id);
      ui.key.box.querySelector("h3").textContent = idx.length === 1 ? "Key " + idx[0] + " of " + ch.name
                                                                     : idx.length + " keys of " + ch.name + " (the first shown)";
      setValue(ui.key.t, key.t);
      setValue(ui.key.v, Array.isArray(key.v) ? key.v[comp] : key.v);
      setValue(ui.key.v_in, key.v_in === undefined ? "" : Array.isArray(key.v_in) ? key.v_in[comp] : key.v_in);
      setValue(ui.key.interp, key.interp || "bezier");
      ui.key.ease.disabled = EASINGS.indexOf(key.interp) < 0;
      setValue(ui.key.ease, key.ease || "auto");
      ["in", "out"].forEach(function (side) {
        var tan = key[side] !== undefined ? key[side] : key.tangent;
        var f = ui.key[side];
        if (tan === undefined) tan = "auto-clamped";
        if (typeof tan === "string") {
          setValue(f.rule, tan === "vector" ? "linear" : tan);
          var s = sideHandle(c, ch, idx[0], side);
          f.slope.value = s ? fmt(s.slope) : "";
          f.width.value = s ? fmt(s.width) : "";
          f.slope.disabled = f.width.disabled = true;
        } else {
          setValue(f.rule, "explicit");
          setValue(f.slope, Array.isArray(tan.slope) ? tan.slope[comp] : tan.slope);
          setValue(f.width, tan.width === undefined ? "" : tan.width);
          f.slope.disabled = f.width.disabled = false;
        }
      });
    }
    // Point.
    ui.point.box.hidden = !(ch && !keyForm && idx.length);
    if (ch && !keyForm && idx.length) {
      var q = ch.points[idx[0]];
      ui.point.box.querySelector("h3").textContent = "Point " + idx[0] + " of " + ch.name;
      if (q) { setValue(ui.point.t, q[0]); setValue(ui.point.v, q[1]); }
    }
    // Channel.
    ui.ch.box.hidden = !ch;
    if (ch) {
      setValue(ui.ch.name, ch.name);
      ui.ch.curve.parentNode.hidden = keyForm;
      setValue(ui.ch.curve, ch.curve);
      ui.ch.tension.parentNode.hidden = ch.curve !== "catmull-rom";
      setValue(ui.ch.tension, ch.tension === undefined ? "" : ch.tension);
      ui.ch.wrap.checked = ch.wrap === true || (ch.wrap === undefined && ch.pre === undefined && ch.post === undefined && !!doc.header.loop);
      setValue(ui.ch.pre, ch.pre || "hold");
      setValue(ui.ch.post, ch.post || "hold");
      setValue(ui.ch.regression, ch.regression || "keep-ratio");
      ui.ch.repairs.textContent = "";
      var notes = [];
      entries().forEach(function (e) {
        if (objectIdOf(e.id) !== String(o.id)) return;
        (e.repairs || []).forEach(function (r) { notes.push(["repair", (e.name !== ch.name ? e.name + ": " : "") + r]); });
        (e.warnings || []).concat(e.notes || []).forEach(function (r) { notes.push(["note", r]); });
      });
      notes.forEach(function (n) { ui.ch.repairs.appendChild(el("li", n[0], n[1])); });
      if (!notes.length) ui.ch.repairs.appendChild(el("li", "none", "no repairs"));
    }
    // Scene.
    setValue(ui.scene.name, doc.header.name || "");
    setValue(ui.scene.duration, doc.header.duration);
    setValue(ui.scene.fps, doc.header.fps);
    ui.scene.loop.checked = !!doc.header.loop;
  }

  // ---- The header, the message area, the help -----------------------------------------------

  var lastPointer = { x: 100, y: 100 };
  function buildHeader() {
    var bar = document.getElementById("bar"), before = document.getElementById("time-readout");
    var group = el("span", "group edit-group");
    function checkbox(id, label, on, title, f) {
      var l = el("label");
      var b = el("input");
      b.type = "checkbox"; b.id = id; b.checked = on;
      b.addEventListener("change", function () { f(b.checked); });
      l.appendChild(b); l.appendChild(document.createTextNode(" " + label));
      l.title = title;
      group.appendChild(l);
      return b;
    }
    function button(id, label, title, f) {
      var b = el("button", "", label);
      b.type = "button"; b.id = id; b.title = title;
      // The focus stays where it was (the graph's keys, Space to play, keep working).
      b.addEventListener("mousedown", function (e) { e.preventDefault(); });
      b.addEventListener("click", f);
      group.appendChild(b);
      return b;
    }
    ui.snap = checkbox("snap", "Snap", true, "Key times rounded to whole frames at the scene's fps", function (on) { flags.snap = on; });
    ui.allPoints = checkbox("all-points", "Points: all", false, "Control points of every channel, not only the selected one",
                            function (on) { flags.allPoints = on; P.redraw(); });
    ui.undo = button("undo", "Undo", "Undo (Ctrl-Z)", undo);
    ui.redo = button("redo", "Redo", "Redo (Ctrl-Shift-Z, Ctrl-Y)", redo);
    ui.save = button("save", "Save", "Save to the file (Ctrl-S)", function () { save(false); });
    ui.unsaved = el("span", "unsaved", "saved");
    ui.unsaved.id = "unsaved";
    group.appendChild(ui.unsaved);
    button("help-button", "?", "Keyboard map (?)", function () { toggleHelp(); });
    bar.insertBefore(group, before);
    ui.note = el("span", "edit-note");
    ui.note.id = "edit-note";
    ui.note.hidden = true;
    bar.insertBefore(ui.note, group);

    var plot = document.getElementById("plot");
    ui.message = el("div", "");
    ui.message.id = "edit-message";
    ui.message.setAttribute("role", "status");
    ui.message.hidden = true;
    plot.appendChild(ui.message);

    ui.help = el("div", "");
    ui.help.id = "edit-help";
    ui.help.hidden = true;
    var box = el("div", "box");
    box.appendChild(el("h2", "", "Keyboard and mouse"));
    var table = el("table");
    KEYMAP.forEach(function (r) {
      var tr = el("tr");
      tr.appendChild(el("th", "", r[0]));
      tr.appendChild(el("td", "", r[1]));
      table.appendChild(tr);
    });
    box.appendChild(table);
    ui.help.appendChild(box);
    ui.help.addEventListener("click", function () { toggleHelp(false); });
    document.body.appendChild(ui.help);
  }

  function install() {
    document.body.classList.add("editor");
    buildHeader();
    buildPanel();
    P.hooks.overlay = overlay;
    P.hooks.pointerdown = pointerdown;
    P.hooks.pointermove = pointermove;
    P.hooks.pointerup = pointerup;
    P.hooks.keydown = keydown;
    document.addEventListener("pointermove", function (e) { lastPointer = { x: e.clientX, y: e.clientY }; });
    document.addEventListener("pointerdown", function (e) {
      if (ui.menu && !ui.menu.contains(e.target)) closeMenu();
    }, true);
    window.addEventListener("beforeunload", function (e) {
      if (!unsaved()) return undefined;
      e.preventDefault();
      e.returnValue = "";
      return "";
    });
  }

  // ---- The test hook ----------------------------------------------------------------------

  window.animcurveEditor = {
    ready: false,
    selection: function () {
      var keys = {};
      Object.keys(sel.keys).forEach(function (id) { var s = selectedIndices(id); if (s.length) keys[id] = s; });
      var c = selectedEntry();
      return { channel: sel.channel, name: c ? c.name : null, keys: keys };
    },
    revision: function () { return doc.revision; },
    pending: function () { return inflight + queue.length; },
    drawnPoints: function () { return clone(drawnPoints); },
    readout: readout,
    idle: function () { return whenIdle(); },
    unsaved: unsaved,
    // The channel objects of the document, and the drawn entries' ids and names in order.
    document: function () { return clone({ header: doc.header, channels: doc.objects.map(function (o) { return o.channel; }) }); },
    entries: function () {
      return entries().map(function (c) {
        return { id: c.id, name: c.name, repairs: (c.repairs || []).slice(), points: (c.points || []).slice(),
                 handles: (c.handles || []).slice() };
      });
    },
    // The round trip of each edit so far (ms, request to applied response) and the number of
    // drawings.
    stats: function () { return { edits: stats.edits.slice(), apply: stats.apply.slice(), draws: stats.draws }; },
    message: function () { return ui.message.hidden ? "" : ui.message.textContent; }
  };

  api("GET", "/api/scene").then(function (r) {
    if (r.status !== 200) {
      document.getElementById("title").textContent = "animcurve edit: " + (r.body.error || "HTTP " + r.status);
      return;
    }
    loadScene(r.body);
    window.animcurveEditor.ready = true;
  });
})();
