// The editor `animcurve edit` serves, in a real browser: headless Chromium (Debian's package)
// driven by puppeteer-core, with real mouse and keyboard input. Each part starts the server on
// a temporary copy of a sample (--no-browser --port 0, the address read from its output) and
// checks what the page saves against `animcurve eval` of the saved file.
//
//   node tests/browser/edit_test.mjs --cli BUILD/cli/animcurve --chromium /usr/bin/chromium \
//        --source . --out BUILD/tests/browser [--docs-image docs/images/edit.png]
//
// Exit status 0 when every check passed; missing tools are a failure that says to run
// scripts/setup, never a skip. Prints the measured figures (an edit's round trip, the frame
// rate while dragging) of a generated 200-channel scene.
import { execFileSync, spawn } from "node:child_process";
import fs from "node:fs";
import http from "node:http";
import path from "node:path";
import { deltaE2000, hexRGB, lab, pixelsAround, squareAt } from "./ciede2000.mjs";
import { args, bigScene, keyColourInPage, playbackRateInPage, zoomValuesToShow, check, chromium, cli, finish, out, puppeteer, source } from "./harness.mjs";


const work = path.join(out, "edit");
fs.rmSync(work, { recursive: true, force: true });
fs.mkdirSync(work, { recursive: true });
const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

// A copy of a sample (or of a text) to edit.
function copy(sample, name) {
  const file = path.join(work, name);
  fs.copyFileSync(path.join(source, "samples", sample), file);
  return file;
}

// `animcurve eval FILE --times ... --format json`: values by channel name.
function evalAt(file, times) {
  const json = execFileSync(cli, ["eval", file, "--times", times.map(String).join(","), "--format", "json"],
                            { encoding: "utf8", maxBuffer: 64 << 20 });
  const r = JSON.parse(json);
  const byName = {};
  for (const c of r.channels) byName[c.name] = c.values;
  return byName;
}

// The server on FILE: its address, token and process.
const servers = [];
async function serve(file, extra = []) {
  const proc = spawn(cli, ["edit", file, "--no-browser", "--port", "0", ...extra], { stdio: ["ignore", "pipe", "pipe"] });
  servers.push(proc);
  let text = "";
  proc.stderr.on("data", (d) => { text += d; });
  const url = await new Promise((resolve, reject) => {
    // Generous: a big scene on a machine busy with other builds takes seconds to read.
    const timer = setTimeout(() => reject(new Error("no address printed in 60 s: " + text)), 60000);
    proc.stdout.on("data", (d) => {
      text += d;
      const m = /(http:\/\/\S+#token=(\w+))/.exec(text);
      if (m) { clearTimeout(timer); resolve(m[1]); }
    });
    proc.on("exit", (code) => reject(new Error(`animcurve edit exited with ${code}: ${text}`)));
  });
  const u = new URL(url);
  return { url, token: /token=(\w+)/.exec(u.hash)[1], host: u.hostname, port: Number(u.port), proc };
}
async function stop(server) {
  if (server.proc.exitCode !== null) return server.proc.exitCode;
  const done = new Promise((r) => server.proc.on("exit", (code) => r(code)));
  server.proc.kill("SIGTERM");
  return done;
}

// A raw HTTP request (any header, any body size): {status, body}.
function request(server, method, p, headers, body) {
  return new Promise((resolve) => {
    const req = http.request({ host: server.host, port: server.port, method, path: p, headers }, (res) => {
      let data = "";
      res.on("data", (d) => { data += d; });
      res.on("end", () => resolve({ status: res.statusCode, body: data }));
    });
    req.on("error", (e) => resolve({ status: 0, body: e.message }));
    if (body !== undefined) req.end(body); else req.end();
  });
}

const browser = await puppeteer.launch({
  executablePath: chromium,
  headless: true,
  args: ["--no-sandbox", "--disable-dev-shm-usage", "--disable-gpu", "--lang=en-US"],
});
const problems = [];
const foreign = [];

async function open(server, width = 1200, height = 700) {
  const page = await browser.newPage();
  await page.setViewport({ width, height, deviceScaleFactor: 1 });
  const origin = `http://${server.host}:${server.port}/`;
  // Every request the page makes is seen (not intercepted: an intercepted request goes through
  // this process and back, which would add its own milliseconds to each edit's round trip).
  page.on("request", (req) => {
    if (!req.url().startsWith(origin)) foreign.push(req.url());
  });
  // The refusals the test provokes (403, 409, 413, 422) are logged by Chromium as failed loads.
  page.on("console", (m) => {
    if (m.type() === "error" && !/Failed to load resource: the server responded with a status of 4(09|22)/.test(m.text())) {
      problems.push(`console ${m.type()}: ${m.text()}`);
    }
  });
  page.on("pageerror", (e) => problems.push("page error: " + e.message));
  await page.goto(server.url, { waitUntil: "load" });
  await page.waitForFunction(() => window.animcurveEditor && window.animcurveEditor.ready, { timeout: 15000 });
  return page;
}
const ed = (page, fn, ...a) => page.evaluate(fn, ...a);
const idle = (page) => page.evaluate(() => window.animcurveEditor.idle());
async function selectChannel(page, name) {
  // The list groups channels by node: a row is found by its channel's index, not its place.
  const names = await page.evaluate(() => window.animcurveView.entries().map((e) => e.name));
  await page.click(`#channels li.channel[data-index="${names.indexOf(name)}"] .name`);
  await sleep(60);
}
// The page coordinates of point k of the entry named `name`.
async function pointXY(page, name, k) {
  const pts = await ed(page, () => window.animcurveEditor.drawnPoints());
  for (const id of Object.keys(pts)) {
    if (pts[id].name !== name) continue;
    const p = pts[id].points.find((q) => q.index === k);
    if (p) return p;
  }
  throw new Error(`point ${k} of ${name} is not drawn`);
}
async function clickPoint(page, name, k, modifiers = []) {
  const p = await pointXY(page, name, k);
  for (const m of modifiers) await page.keyboard.down(m);
  await page.mouse.click(p.x, p.y);
  for (const m of modifiers) await page.keyboard.up(m);
  await sleep(40);
}
async function drag(page, from, to, steps = 8) {
  await page.mouse.move(from.x, from.y);
  await page.mouse.down();
  await page.mouse.move(to.x, to.y, { steps });
  await page.mouse.up();
  await idle(page);
}
async function save(page) {
  await page.keyboard.down("Control");
  await page.keyboard.press("s");
  await page.keyboard.up("Control");
  await sleep(50);
  await idle(page);
}
async function undoKey(page, redo = false) {
  await page.keyboard.down("Control");
  if (redo) await page.keyboard.down("Shift");
  await page.keyboard.press("z");
  if (redo) await page.keyboard.up("Shift");
  await page.keyboard.up("Control");
  await sleep(30);
  await idle(page);
  await sleep(30);
  await idle(page);
}
const channelOf = (page, name) => ed(page, (n) => window.animcurveEditor.document().channels.find((c) => c.name === n), name);
const read = (file) => JSON.parse(fs.readFileSync(file, "utf8"));
// The engine's value of channel `name` the page reads out with the cursor at t.
async function readoutAt(page, t, name) {
  await ed(page, (t) => window.animcurveView.setCursor(t), t);
  await idle(page);
  const r = await ed(page, () => window.animcurveEditor.readout());
  return r.t === t ? r.values[name] : undefined;
}
function median(xs) {
  const s = xs.slice().sort((a, b) => a - b);
  return s.length ? (s.length % 2 ? s[(s.length - 1) / 2] : (s[s.length / 2 - 1] + s[s.length / 2]) / 2) : NaN;
}

try {
  // ---- 1. Drag a key with snapping, save, and compare with animcurve eval -------------------
  {
    const file = copy("dcc_curves.json", "drag.json");
    const original = read(file);
    const server = await serve(file);
    const page = await open(server);
    const name = "blender.auto_clamped";
    await selectChannel(page, name);
    check(await page.$eval("#snap", (e) => e.checked), "snapping to frames is on by default");
    const from = await pointXY(page, name, 1);
    const range = await ed(page, () => window.animcurveView.visibleRange());
    const rect = await ed(page, () => window.animcurveView.plotRect());
    const dx = 37, dy = 23, fps = original.fps;
    await drag(page, from, { x: from.x + dx, y: from.y + dy });
    const wantT = Math.round((0.5 + dx / rect.width * (range.t1 - range.t0)) * fps) / fps;
    const wantV = 3 + -dy / rect.height * (range.v1 - range.v0);
    const sel = await ed(page, () => window.animcurveEditor.selection());
    check(sel.name === name && JSON.stringify(Object.values(sel.keys)) === "[[1]]", "the dragged key is the selection",
          JSON.stringify(sel));
    check(await ed(page, () => window.animcurveEditor.unsaved()), "an edit marks the scene unsaved");
    check((await page.$eval("#unsaved", (e) => e.textContent)).includes("unsaved"), "the header shows the unsaved mark");
    await save(page);
    check(!(await ed(page, () => window.animcurveEditor.unsaved())), "Ctrl-S saves (no unsaved mark)");
    const saved = read(file);
    const key = saved.channels[0].keys[1];
    check(key.t === wantT && Math.abs(key.t * fps - Math.round(key.t * fps)) < 1e-9,
          `the key moved to a whole frame: t = ${wantT} (frame ${wantT * fps})`, key.t);
    check(Math.abs(key.v - wantV) <= 1e-12 * Math.max(1, Math.abs(wantV)),
          `the key's value moved by ${dy} px of the page's scale: ${wantV}`, key.v);
    const others = saved.channels[0].keys.filter((k, i) => i !== 1).map((k) => [k.t, k.v]);
    const before = original.channels[0].keys.filter((k, i) => i !== 1).map((k) => [k.t, k.v]);
    check(JSON.stringify(others) === JSON.stringify(before), "the other keys did not move");
    check(fs.existsSync(file + "~"), "the previous content is kept as FILE~");
    for (const t of [wantT, 0.9, 1.7]) {
      const got = await readoutAt(page, t, name);
      const want = evalAt(file, [t])[name][0];
      check(got === want, `the page's readout at t = ${t} is exactly animcurve eval of the saved file`,
            `${got} vs ${want}`);
    }
    const cell = await page.$eval('#channels li.channel[data-index="0"] .value', (e) => e.textContent);
    const want17 = evalAt(file, [1.7])[name][0];
    check(Math.abs(parseFloat(cell) - want17) <= 1e-5 * Math.max(1, Math.abs(want17)),
          "the channel list shows the engine's value at the cursor", `${cell} vs ${want17}`);
    // A key dragged past its neighbour takes its place in time order.
    const k2 = await pointXY(page, name, 2);
    const k1 = await pointXY(page, name, 1);
    await drag(page, k1, { x: k2.x + 30, y: k1.y }, 10);
    const ch = await channelOf(page, name);
    const times = ch.keys.map((k) => k.t);
    check(times.every((t, i) => i === 0 || t > times[i - 1]) && times.length === 6 && times[1] === 1.5,
          "a key dragged past its neighbour is put after it (keys in time order)", times.join(","));
    // A handle: the out handle of the key at t = 2 (drawn for the selected channel).
    const r2 = await ed(page, () => window.animcurveView.visibleRange());
    const toPage = (t, v) => ({ x: rect.left + (t - r2.t0) / (r2.t1 - r2.t0) * rect.width,
                                y: rect.top + rect.height - (v - r2.v0) / (r2.v1 - r2.v0) * rect.height });
    const h = (await ed(page, () => window.animcurveEditor.entries())).find((e) => e.name === name).handles;
    let seg = -1;
    for (let k = 0; k + 7 < h.length; k += 8) if (h[k] === 2) seg = k;
    check(seg >= 0, "the channel's data has the handles of the segment from t = 2");
    const hp = toPage(h[seg + 2], h[seg + 3]);
    const to = { x: hp.x + 20, y: hp.y - 15 };
    await drag(page, hp, to, 6);
    const th = r2.t0 + (to.x - rect.left) / rect.width * (r2.t1 - r2.t0);
    const vh = r2.v0 + (rect.top + rect.height - to.y) / rect.height * (r2.v1 - r2.v0);
    const kh = (await channelOf(page, name)).keys.find((k) => k.t === 2);
    const slope = (vh - kh.v) / (th - 2), width = Math.abs(th - 2);
    check(kh && typeof kh.out === "object" && Math.abs(kh.out.slope - slope) <= 1e-6 * Math.max(1, Math.abs(slope)) &&
          Math.abs(kh.out.width - width) <= 1e-6, `dragging the out handle sets the explicit tangent ` +
          `{slope ${slope.toFixed(4)}, width ${width.toFixed(4)}}`, JSON.stringify(kh && kh.out));
    check(kh && kh.in === "auto-clamped", "and leaves the in side's rule", JSON.stringify(kh && kh.in));
    await save(page);
    const saved2 = read(file).channels[0].keys.find((k) => k.t === 2);
    check(saved2 && JSON.stringify(saved2.out) === JSON.stringify(kh.out), "the saved file has that tangent",
          JSON.stringify(saved2 && saved2.out));
    const got2 = await readoutAt(page, 2.2, name);
    check(got2 === evalAt(file, [2.2])[name][0], "the readout after the handle drag is animcurve eval's", got2);
    // Box select with Ctrl over the whole plot: every key of the six key-form channels.
    await page.keyboard.down("Control");
    await page.mouse.move(rect.left + 2, rect.top + 2);
    await page.mouse.down();
    await page.mouse.move(rect.left + rect.width - 2, rect.top + rect.height - 2, { steps: 5 });
    await page.mouse.up();
    await page.keyboard.up("Control");
    await sleep(50);
    const boxed = await ed(page, () => window.animcurveEditor.selection());
    const total = (await ed(page, () => window.animcurveEditor.entries())).reduce((n, e) => n + e.points.length / 2, 0);
    const inBox = Object.values(boxed.keys).reduce((n, k) => n + k.length, 0);
    check(inBox === total, "Ctrl-drag selects every key inside the box", `${inBox} of ${total}`);
    await page.keyboard.down("Alt");
    await page.keyboard.press("a");
    await page.keyboard.up("Alt");
    check(Object.keys((await ed(page, () => window.animcurveEditor.selection())).keys).length === 0, "Alt-A selects none");
    await page.keyboard.press("a");
    const all = Object.values((await ed(page, () => window.animcurveEditor.selection())).keys)
      .reduce((n, k) => n + k.length, 0);
    check(all === total, "A selects every key", `${all} of ${total}`);
    // Points: all draws the squares of every channel, not only the selected one's. The squares
    // are listed as they are drawn, on the next animation frame after a change: each count
    // waits for two frames.
    const drawnCount = () => ed(page, () => new Promise((resolve) =>
      requestAnimationFrame(() => requestAnimationFrame(() =>
        resolve(Object.keys(window.animcurveEditor.drawnPoints()).length)))));
    const shown1 = await drawnCount();
    await page.keyboard.down("Alt");
    await page.keyboard.press("a");
    await page.keyboard.up("Alt");
    await page.click("#all-points");
    const shownAll = await drawnCount();
    await page.click("#all-points");
    const shownSel = await drawnCount();
    check(shown1 === 6 && shownAll === 6 && shownSel === 1,
          "squares: of the selected channel, of every channel with Points: all", `${shown1}, ${shownAll}, ${shownSel}`);
    await page.click("#graph", { offset: { x: 5, y: 5 } });
    // The keyboard map.
    await page.keyboard.press("?");
    const help = await page.$eval("#edit-help", (e) => (e.hidden ? "" : e.textContent));
    check(["Ctrl-S", "Delete or X", "Home", "Space", "Ctrl-Z"].every((k) => help.includes(k)), "? shows the keyboard map");
    await page.keyboard.press("Escape");
    check(await page.$eval("#edit-help", (e) => e.hidden), "Escape closes it");
    // Arrow keys step the cursor by one frame.
    await ed(page, () => window.animcurveView.setCursor(1));
    await page.keyboard.press("ArrowRight");
    await page.keyboard.press("ArrowRight");
    await page.keyboard.press("ArrowLeft");
    const stepped = await ed(page, () => window.animcurveView.readout().t);
    check(stepped === 25 / 24, "the arrow keys move the cursor by frames (right, right, left: frame 25)", stepped);
    await page.close();
    await stop(server);
  }

  // ---- 2. Insert, delete, interpolation, tangent, then undo everything ------------------------
  {
    const file = copy("dcc_curves.json", "undo.json");
    const originalText = fs.readFileSync(file, "utf8");
    const server = await serve(file);
    const page = await open(server);
    const name = "maya.tangents";
    const n0 = (await channelOf(page, name)).keys.length;
    await selectChannel(page, name);
    const rev0 = await ed(page, () => window.animcurveEditor.revision());
    // I: a key at the cursor's time (snapped to a frame), on the curve.
    const rect = await ed(page, () => window.animcurveView.plotRect());
    const x = await ed(page, () => window.animcurveView.timeToClientX(1.1));
    await page.mouse.move(x, rect.top + rect.height / 2);
    await sleep(50);
    const cursor = await ed(page, () => window.animcurveView.readout().t);
    const tKey = Math.round(cursor * 24) / 24;
    const vCurve = evalAt(file, [tKey])[name][0];
    await page.keyboard.press("i");
    await idle(page);
    let ch = await channelOf(page, name);
    const inserted = ch.keys.find((k) => k.t === tKey);
    check(ch.keys.length === n0 + 1 && inserted !== undefined, `I inserts a key at the cursor's frame t = ${tKey}`,
          ch.keys.map((k) => k.t).join(","));
    check(inserted && Math.abs(inserted.v - vCurve) <= 1e-9 * Math.max(1, Math.abs(vCurve)),
          "the inserted key lies on the curve (the server's value)", inserted && `${inserted.v} vs ${vCurve}`);
    // Delete: the selected key goes.
    await clickPoint(page, name, 4);
    await page.keyboard.press("Delete");
    await idle(page);
    ch = await channelOf(page, name);
    check(ch.keys.length === n0, "Delete removes the selected key", ch.keys.length);
    // T: the interpolation menu.
    await clickPoint(page, name, 0);
    await page.keyboard.press("t");
    await page.waitForSelector(".edit-menu button[data-value=linear]");
    await page.click(".edit-menu button[data-value=linear]");
    await idle(page);
    ch = await channelOf(page, name);
    check(ch.keys[0].interp === "linear", "T, linear: the key's interpolation is linear", ch.keys[0].interp);
    // V: the tangent menu.
    await clickPoint(page, name, 2);
    await page.keyboard.press("v");
    await page.waitForSelector(".edit-menu button[data-value=flat]");
    await page.click(".edit-menu button[data-value=flat]");
    await idle(page);
    ch = await channelOf(page, name);
    const k2 = ch.keys[2];
    check(k2.tangent === "flat" || (k2.in === "flat" && k2.out === "flat"), "V, flat: the key's tangents are flat",
          JSON.stringify(k2));
    // A drag: one undo entry.
    const p3 = await pointXY(page, name, 3);
    await drag(page, p3, { x: p3.x + 12, y: p3.y - 30 }, 6);
    // The side panel: the selected key's interpolation.
    await page.select("#edit-panel select[name=key-interp]", "quad");
    await idle(page);
    ch = await channelOf(page, name);
    check(ch.keys[3].interp === "quad", "the side panel sets the interpolation", ch.keys[3].interp);
    // Channels and the scene: add, duplicate, rename; the duration.
    await page.type("#edit-panel input[name=new-name]", "added.channel");
    await page.click("#edit-add");
    await idle(page);
    let names = (await ed(page, () => window.animcurveEditor.document())).channels.map((c) => c.name);
    const added = await channelOf(page, "added.channel");
    check(names.length === 7 && names[6] === "added.channel" && added.keys.length === 2,
          "Add: a new key-form channel with two keys at the end", names.join(","));
    check((await ed(page, () => window.animcurveEditor.selection())).name === "added.channel", "the new channel is selected");
    await page.click("#edit-duplicate");
    await idle(page);
    names = (await ed(page, () => window.animcurveEditor.document())).channels.map((c) => c.name);
    check(names.length === 8 && names[7] === "added.channel.copy", "Duplicate: a copy after it", names.join(","));
    await page.click("#edit-panel input[name=channel-name]", { clickCount: 3 });
    await page.keyboard.type("renamed.copy");
    await page.keyboard.press("Tab");
    await idle(page);
    names = (await ed(page, () => window.animcurveEditor.document())).channels.map((c) => c.name);
    check(names[7] === "renamed.copy", "rename in the side panel", names.join(","));
    check((await page.$$("#channels li.channel")).length === 8 &&
          (await page.$eval('#channels li.channel[data-index="7"] .name', (e) => e.textContent)) === "renamed.copy",
          "the channel list shows the new channels");
    await page.click("#edit-delete-channel");
    await idle(page);
    names = (await ed(page, () => window.animcurveEditor.document())).channels.map((c) => c.name);
    check(names.length === 7 && !names.includes("renamed.copy") && (await page.$$("#channels li.channel")).length === 7,
          "Delete channel removes it from the scene and the list", names.join(","));
    await page.click("#edit-panel input[name=scene-duration]", { clickCount: 3 });
    await page.keyboard.type("5");
    await page.keyboard.press("Tab");
    await idle(page);
    check((await ed(page, () => window.animcurveEditor.document())).header.duration === 5, "the scene's duration");
    const edits = 11;
    const rev1 = await ed(page, () => window.animcurveEditor.revision());
    check(rev1 > rev0, "every edit has a new revision", `${rev0} -> ${rev1}`);
    await page.click("#graph", { offset: { x: 5, y: 5 } });  // the focus back to the graph
    for (let i = 0; i < edits; i++) await undoKey(page);
    const back = await ed(page, () => window.animcurveEditor.document().channels);
    const orig = JSON.parse(originalText);
    const sameKeys = JSON.stringify(back.map((c) => c.keys.map((k) => [k.t, k.v, k.interp || "bezier"]))) ===
                     JSON.stringify(orig.channels.map((c) => c.keys.map((k) => [k.t, k.v, k.interp || "bezier"])));
    check(sameKeys && back.length === orig.channels.length, `${edits} undos give back the original channels and keys`);
    check((await ed(page, () => window.animcurveEditor.document())).header.duration === orig.duration,
          "and the original duration");
    check((await page.$$("#channels li.channel")).length === orig.channels.length, "and the original channel list");
    check(!(await ed(page, () => window.animcurveEditor.unsaved())), "undone to the saved state: no unsaved mark");
    // Redo and undo once more: the same state again.
    await undoKey(page, true);
    check((await channelOf(page, name)).keys.length === n0 + 1, "Ctrl-Shift-Z redoes the insertion");
    await undoKey(page);
    await save(page);
    const frames = [];
    for (let f = 0; f <= orig.duration * orig.fps; f++) frames.push(f / orig.fps);
    const reference = path.join(work, "undo_original.json");
    fs.writeFileSync(reference, originalText);
    const a = evalAt(file, frames), b = evalAt(reference, frames);
    let worst = 0;
    for (const c of Object.keys(b)) {
      for (let i = 0; i < frames.length; i++) if (a[c][i] !== b[c][i]) worst++;
    }
    check(Object.keys(a).length === Object.keys(b).length && worst === 0,
          `after undoing everything and saving, animcurve eval at all ${frames.length} frames equals the original's`,
          `${worst} values differ`);
    await page.close();
    await stop(server);
  }

  // ---- 3. A control point on a format-1 Bezier channel, dragged into a regression -------------
  {
    const file = copy("curve_gallery.json", "regression.json");
    const server = await serve(file);
    const page = await open(server);
    const name = "bezier";
    await selectChannel(page, name);
    const n0 = (await channelOf(page, name)).points.length;
    const rect = await ed(page, () => window.animcurveView.plotRect());
    const range = await ed(page, () => window.animcurveView.visibleRange());
    const at = { x: await ed(page, () => window.animcurveView.timeToClientX(2.5)),
                 y: rect.top + rect.height - (0 - range.v0) / (range.v1 - range.v0) * rect.height };
    await page.keyboard.down("Control");
    await page.mouse.click(at.x, at.y);
    await page.keyboard.up("Control");
    await idle(page);
    let ch = await channelOf(page, name);
    check(ch.points.length === n0 + 1 && ch.points[3][0] === 2.5 && Math.abs(ch.points[3][1]) < 0.05,
          "Ctrl-click adds a control point at the click, in t order", JSON.stringify(ch.points));
    const entry = async () => (await ed(page, () => window.animcurveEditor.entries())).find((e) => e.name === name);
    check((await entry()).repairs.length === 0, "no repair before the drag");
    // Dragging the new point (now a key) back before the previous handles: t(u) goes backwards.
    const p = await pointXY(page, name, 3);
    const x15 = await ed(page, () => window.animcurveView.timeToClientX(1.5));
    await drag(page, p, { x: x15, y: p.y }, 10);
    ch = await channelOf(page, name);
    check(ch.points.length === n0 + 1 && ch.points[3][0] === 1.5 && ch.points[2][0] === 2,
          "the point keeps its place in the list when dragged past a neighbour", JSON.stringify(ch.points));
    const repairs = (await entry()).repairs;
    check(repairs.length > 0, "the engine repairs the regressive segment", repairs.join("; "));
    const listed = await page.$$eval("#edit-panel .repairs li.repair", (els) => els.map((e) => e.textContent));
    check(listed.length === repairs.length && listed.every((t, i) => t === repairs[i]),
          "the page lists the repair", listed.join("; "));
    await save(page);
    const times = [];
    for (let i = 0; i < 50; i++) times.push(-0.5 + i * 7 / 49);
    const want = evalAt(file, times)[name];
    let bad = 0, first = "";
    for (let i = 0; i < times.length; i++) {
      const got = await readoutAt(page, times[i], name);
      if (got !== want[i]) { bad++; if (!first) first = `t = ${times[i]}: ${got} vs ${want[i]}`; }
    }
    check(bad === 0, "the page's readout at 50 times equals animcurve eval of the saved file", `${bad} differ; ${first}`);
    await page.close();
    await stop(server);
  }

  // ---- 4. Typed bad input: a located message, nothing changed, nothing saved ------------------
  {
    const file = copy("dcc_curves.json", "bad.json");
    const text = fs.readFileSync(file, "utf8");
    const server = await serve(file);
    const page = await open(server);
    const rev = await ed(page, () => window.animcurveEditor.revision());
    const doc0 = JSON.stringify(await ed(page, () => window.animcurveEditor.document()));
    async function typeInto(selector, value) {
      await page.click(selector, { clickCount: 3 });
      await page.keyboard.press("Backspace");
      if (value) await page.keyboard.type(value);
      await page.keyboard.press("Tab");
      await sleep(30);
      await idle(page);
    }
    async function expectRefused(what, pointer) {
      const msg = await ed(page, () => window.animcurveEditor.message());
      check(msg.includes(pointer), `${what}: the server's located message (${pointer}) in the page`, msg);
      check(await ed(page, () => window.animcurveEditor.revision()) === rev &&
            JSON.stringify(await ed(page, () => window.animcurveEditor.document())) === doc0,
            `${what}: nothing changed`);
    }
    await selectChannel(page, "blender.auto_clamped");
    await clickPoint(page, "blender.auto_clamped", 1);
    // Space in a text field types a space; it does not play.
    await page.click("#edit-panel input[name=key-t]");
    await page.keyboard.press("Space");
    check(!(await ed(page, () => window.animcurveView.playing())), "Space in a form field does not start playing");
    await typeInto("#edit-panel input[name=key-t]", "NaN");
    await expectRefused("a key time NaN", "/channels/0/keys/1/t");
    check(await page.$eval("#edit-panel input[name=key-t]", (e) => e.value) === "0.5",
          "the refused field shows the key's time again");
    await typeInto("#edit-panel input[name=channel-name]", "");
    await expectRefused("an empty channel name", "/channels/0/name");
    await typeInto("#edit-panel input[name=channel-name]", "maya.tangents");
    await expectRefused("a duplicate channel name", "/channels/");
    await selectChannel(page, "interp.mixed");
    await clickPoint(page, "interp.mixed", 0);
    await typeInto("#edit-panel input[name=out-width]", "-1");
    await expectRefused("a tangent width -1", "/channels/3/keys/0/out/width");
    // Deleting every key of a channel is refused by the page.
    await selectChannel(page, "interp.mixed");
    await page.click("#graph", { offset: { x: 5, y: 5 } });
    await page.keyboard.press("a");
    await page.keyboard.press("x");
    await idle(page);
    const msg = await ed(page, () => window.animcurveEditor.message());
    check(msg.includes("at least one key"), "deleting every key of a channel is refused", msg);
    check(await ed(page, () => window.animcurveEditor.revision()) === rev, "and nothing changed");
    check(!(await ed(page, () => window.animcurveEditor.unsaved())), "no edit: no unsaved mark");
    check(fs.readFileSync(file, "utf8") === text && !fs.existsSync(file + "~"), "the file is unchanged");
    await page.close();
    await stop(server);
  }

  // ---- 5. The API's guards, and a save refused when the file changed on disk ----------------
  {
    const file = copy("dcc_curves.json", "guard.json");
    const server = await serve(file);
    const origin = `http://${server.host}:${server.port}`;
    const ok = await request(server, "GET", "/api/scene", { "X-Animcurve-Token": server.token });
    check(ok.status === 200, "GET /api/scene with the token: 200", ok.status);
    const none = await request(server, "GET", "/api/scene", {});
    check(none.status === 403, "the API without the token: 403", none.status);
    const wrong = await request(server, "GET", "/api/scene", { "X-Animcurve-Token": (server.token[0] === "0" ? "1" : "0") + server.token.slice(1) });
    check(wrong.status === 403, "the API with a wrong token: 403", wrong.status);
    const evil = await request(server, "POST", "/api/values",
                               { "X-Animcurve-Token": server.token, Origin: "http://evil.example",
                                 "Content-Type": "application/json" }, '{"t": [0]}');
    check(evil.status === 403, "a foreign Origin: 403", evil.status);
    const own = await request(server, "POST", "/api/values",
                              { "X-Animcurve-Token": server.token, Origin: origin, "Content-Type": "application/json" },
                              '{"t": [0]}');
    check(own.status === 200, "the server's own Origin: 200", own.status);
    const big = "{\"t\": [" + "0,".repeat(8.5 * 1024 * 1024) + "0]}";
    const huge = await request(server, "POST", "/api/values",
                               { "X-Animcurve-Token": server.token, "Content-Type": "application/json" }, big);
    check(huge.status === 413, `a body of ${(big.length / 1048576).toFixed(1)} MiB: 413`, huge.status);

    const page = await open(server);
    const name = "easing.all";
    await selectChannel(page, name);
    const p = await pointXY(page, name, 2);
    await drag(page, p, { x: p.x, y: p.y - 25 }, 5);
    const changed = fs.readFileSync(file, "utf8").replace("\"duration\": 4", "\"duration\": 5");
    fs.writeFileSync(file, changed);
    await save(page);
    const dialog = await page.$eval(".edit-dialog", (e) => e.textContent).catch(() => "");
    check(/changed on disk/.test(dialog) && /Reload/.test(dialog) && /Overwrite/.test(dialog),
          "saving over a file changed on disk: a dialog with Reload and Overwrite", dialog);
    check(fs.readFileSync(file, "utf8") === changed, "the file changed on disk is untouched");
    check(await ed(page, () => window.animcurveEditor.unsaved()), "the edit is still unsaved");
    const version = JSON.parse(ok.body).version;
    const direct = await request(server, "POST", "/api/save",
                                 { "X-Animcurve-Token": server.token, "If-Match": version,
                                   "Content-Type": "application/json" }, '{"overwrite": false}');
    check(direct.status === 409, "POST /api/save over the changed file: 409", `${direct.status} ${direct.body}`);
    check(fs.readFileSync(file, "utf8") === changed, "and the file is still untouched");
    // Reload: the page shows the file as it is now.
    await page.click(".edit-dialog button:first-of-type");
    await sleep(50);
    await idle(page);
    const doc = await ed(page, () => window.animcurveEditor.document());
    check(doc.header.duration === 5 && !(await ed(page, () => window.animcurveEditor.unsaved())),
          "Reload reads the file again (duration 5, nothing unsaved)", JSON.stringify(doc.header));
    // Two tabs: an edit in one makes the other's next edit a conflict, and Reload resolves it.
    // (A background tab gets no animation frames: the tab in use is brought to the front.)
    const other = await open(server);
    await page.bringToFront();
    await selectChannel(page, name);
    const q = await pointXY(page, name, 3);
    await drag(page, q, { x: q.x, y: q.y + 20 }, 4);
    const mine = JSON.stringify((await ed(page, () => window.animcurveEditor.document())).channels);
    await other.bringToFront();
    await selectChannel(other, name);
    const q2 = await pointXY(other, name, 5);
    await drag(other, q2, { x: q2.x, y: q2.y - 20 }, 4);
    const conflict = await other.$eval(".edit-dialog", (e) => e.textContent).catch(() => "");
    check(/another tab/.test(conflict) && /Reload/.test(conflict), "an edit in a second tab after the first's: the conflict dialog",
          conflict);
    await other.click(".edit-dialog button:first-of-type");
    await sleep(50);
    await idle(other);
    check(JSON.stringify((await ed(other, () => window.animcurveEditor.document())).channels) === mine,
          "Reload in the second tab shows the first tab's edit");
    await other.close();
    await page.close();
    check(await stop(server) === 0, "the server stops on SIGTERM with exit status 0");
  }

  // ---- 6. A track's component, and a file that saves only with --save-as --------------------
  {
    const file = copy("tracks.json", "tracks.json");
    const original = read(file);
    const server = await serve(file);
    const page = await open(server);
    const name = "hips.translate.y";
    await selectChannel(page, name);
    const from = await pointXY(page, name, 1);
    const range = await ed(page, () => window.animcurveView.visibleRange());
    const rect = await ed(page, () => window.animcurveView.plotRect());
    await drag(page, from, { x: from.x, y: from.y - 20 }, 5);
    await save(page);
    const key = read(file).channels[0].keys[1], was = original.channels[0].keys[1];
    const wantV = was.v[1] + 20 / rect.height * (range.v1 - range.v0);
    check(key.t === was.t && key.v[0] === was.v[0] && key.v[2] === was.v[2] &&
          // Within a hundredth of a pixel: the layout may settle by a fraction of a pixel while the
          // track's channel is selected.
          Math.abs(key.v[1] - wantV) <= 0.01 / rect.height * (range.v1 - range.v0),
          "dragging a vec3 track's y key moves that component only", JSON.stringify(key.v) + " want y " + wantV);
    const t = 0.8, got = await readoutAt(page, t, name);
    const want = JSON.parse(execFileSync(cli, ["eval", file, "--times", String(t), "--format", "json"], { encoding: "utf8" }))
      .channels.find((c) => c.name === "hips.translate").values[0][1];
    check(got === want, "the readout of the component is animcurve eval's", `${got} vs ${want}`);
    await page.close();
    await stop(server);

    const glb = copy("robot_arm.glb", "robot_arm.glb");
    fs.copyFileSync(path.join(source, "samples/robot_arm.bin"), path.join(work, "robot_arm.bin"));
    const bytes = fs.readFileSync(glb);
    const gserver = await serve(glb);
    const gpage = await open(gserver);
    const note = await gpage.$eval("#edit-note", (e) => (e.hidden ? "" : e.textContent));
    check(/save-as/.test(note), "a glTF file: the header shows the server's note", note);
    await save(gpage);
    const msg = await ed(gpage, () => window.animcurveEditor.message());
    check(/save-as/.test(msg), "Save shows the note and writes nothing", msg);
    check(fs.readFileSync(glb).equals(bytes), "the glTF file is untouched");
    await gpage.close();
    await stop(gserver);
  }

  // ---- 7. robot_arm.glb: the quaternion readout and the channels' drawn colours -------------
  {
    const glb = copy("robot_arm.glb", "arm.glb");
    fs.copyFileSync(path.join(source, "samples/robot_arm.bin"), path.join(work, "robot_arm.bin"));
    const server = await serve(glb, ["--save-as", path.join(work, "arm.json")]);
    const page = await open(server);
    // The quaternion readout: `animcurve eval` of the glTF file, up to the sign of the whole
    // quaternion (each track's four components all equal, or all negated).
    const times = [];
    for (let k = 0; k < 19; k++) times.push(Math.round((-0.2 + k * 0.13) * 1e6) / 1e6);
    times.push(2);
    const evaluated = JSON.parse(execFileSync(cli, ["eval", glb, "--times", times.join(","), "--format", "json"],
                                              { encoding: "utf8" }));
    const quats = evaluated.channels.filter((c) => c.type === "quat");
    let bad = 0, first = "", negated = 0, compared = 0;
    for (let i = 0; i < times.length; i++) {
      await ed(page, (t) => window.animcurveView.setCursor(t), times[i]);
      await idle(page);
      const r = await ed(page, () => window.animcurveEditor.readout());
      if (r.t !== times[i]) { bad++; if (!first) first = `the readout is for t = ${r.t}, not ${times[i]}`; continue; }
      for (const q of quats) {
        const shown = [0, 1, 2, 3].map((c) => r.values[`${q.name}.${"xyzw"[c]}`]);
        const want = q.values[i];
        const within = (sign) => shown.every((v, c) => typeof v === "number" &&
                                            Math.abs(v - sign * want[c]) <= 1e-9 * Math.max(1, Math.abs(want[c])));
        compared++;
        if (within(1)) continue;
        if (within(-1)) { negated++; continue; }
        bad++;
        if (!first) first = `${q.name} at t = ${times[i]}: [${shown}] vs eval [${want}]`;
      }
    }
    check(quats.length === 3 && compared === 3 * times.length && bad === 0,
          `the editor's quaternion readout of robot_arm is animcurve eval's up to the sign at ${times.length} times ` +
          `(1e-9; ${negated} of ${compared} negated)`, `${quats.length} tracks, ${bad} differ; ${first}`);

    // Each of the first 24 channels alone and framed: the colour at the centres of its key
    // squares (filled with the channel's colour while it is not selected).
    const scene = JSON.parse((await request(server, "GET", "/api/scene", { "X-Animcurve-Token": server.token })).body);
    const colourOf = {};
    for (const d of scene.drawn) colourOf[d.data.name] = d.data.colour;
    const entries = await ed(page, () => window.animcurveEditor.entries());
    const names = (await ed(page, () => window.animcurveView.entries())).map((e) => e.name);
    const listed = (await ed(page, () => window.animcurveView.entries())).filter((e) => e.listed).map((e) => e.name);
    const count = Math.min(24, listed.length);
    const colours = [];
    check((await ed(page, () => window.animcurveEditor.selection())).name === null, "no channel is selected at first");
    for (let i = 0; i < count; i++) {
      const index = names.indexOf(listed[i]);
      await page.click("#none");
      await page.click(`#channels li.channel[data-index="${index}"] input[type=checkbox]`);
      await page.click("#frame-all");
      await sleep(50);
      const pts = entries.find((e) => e.name === listed[i]).points;
      const keys = [];
      for (let k = 0; k + 1 < pts.length; k += 2) keys.push([pts[k], pts[k + 1]]);
      colours.push(await ed(page, keyColourInPage, keys));
    }
    await page.click("#all");
    check(colours.every((c) => c !== null), `the squares of the first ${count} channels are drawn`,
          colours.map((c, i) => (c ? "" : listed[i])).join(" "));
    const hex = (c) => "#" + c.map((v) => v.toString(16).padStart(2, "0")).join("");
    const unlike = colours.map((c, i) => (c && hex(c) !== colourOf[listed[i]] ? `${listed[i]} ${hex(c)} vs ${colourOf[listed[i]]}` : ""))
      .filter(Boolean);
    check(unlike.length === 0, "each channel's squares are drawn in the colour the server's data give", unlike.join("; "));
    let worst = Infinity, worstPair = "";
    for (let i = 0; i < count; i++) {
      for (let j = 0; j < i; j++) {
        if (!colours[i] || !colours[j]) continue;
        const d = deltaE2000(lab(colours[i]), lab(colours[j]));
        if (d < worst) { worst = d; worstPair = `${listed[j]} rgb(${colours[j]}) and ${listed[i]} rgb(${colours[i]})`; }
      }
    }
    check(worst >= 10, `in the editor, any two of robot_arm's first ${count} channels' drawn colours differ by ` +
          `CIEDE2000 >= 10 (closest ${worst.toFixed(1)})`, `${worstPair}: ${worst}`);
    await page.close();
    await stop(server);
  }

  // ---- 8. A B-spline channel's de Boor points are drawn as squares ---------------------------
  {
    const file = copy("curve_gallery.json", "gallery.json");
    const spline = read(file).channels.find((c) => c.curve === "b-spline");
    const server = await serve(file);
    const page = await open(server);
    const scene = JSON.parse((await request(server, "GET", "/api/scene", { "X-Animcurve-Token": server.token })).body);
    const colour = scene.drawn.find((d) => d.data.name === spline.name).data.colour;
    const names = (await ed(page, () => window.animcurveView.entries())).map((e) => e.name);
    const index = names.indexOf(spline.name);
    await page.click("#none");
    await page.click(`#channels li.channel[data-index="${index}"] input[type=checkbox]`);
    await selectChannel(page, spline.name);
    await page.click("#frame-all");
    await sleep(60);
    // Frame All frames the curve; the de Boor points lie beyond it. Ctrl-wheel (values only)
    // zooms out about the plot's middle until every point is inside with a margin.
    const lo = Math.min(...spline.points.map((p) => p[1])), hi = Math.max(...spline.points.map((p) => p[1]));
    const rect = await zoomValuesToShow(page, lo, hi);
    await idle(page);
    const range = await ed(page, () => window.animcurveView.visibleRange());
    check(range.v0 < lo && range.v1 > hi, `Ctrl-wheel zooms the values out to show ${lo} .. ${hi}`,
          `${range.v0} .. ${range.v1}`);
    const toPage = ([t, v]) => ({ x: rect.left + (t - range.t0) / (range.t1 - range.t0) * rect.width,
                                  y: rect.top + rect.height - (v - range.v0) / (range.v1 - range.v0) * rect.height });
    const drawn = Object.values(await ed(page, () => window.animcurveEditor.drawnPoints()))
      .filter((e) => e.name === spline.name).flatMap((e) => e.points);
    const wanted = spline.points.map(toPage);
    const missing = spline.points.filter((p, k) => !drawn.some((q) => Math.hypot(q.x - wanted[k].x, q.y - wanted[k].y) <= 0.5));
    check(missing.length === 0, `the editor lists a drawn square at each of the ${spline.points.length} de Boor points ` +
          `of ${spline.name}`, `missing ${JSON.stringify(missing)}; drawn ${JSON.stringify(drawn)}`);
    const rings = await pixelsAround(page, wanted);
    const want = hexRGB(colour);
    const absent = spline.points.filter((p, k) => !squareAt(rings[k], want));
    check(absent.length === 0, `the editor's canvas has a square outlined in ${colour} at every de Boor point`,
          JSON.stringify(absent));
    // The curve does not pass through the inner de Boor points: the squares are not the curve's.
    const inner = spline.points.slice(1, -1);
    const values = evalAt(file, inner.map((p) => p[0]))[spline.name];
    const off = inner.filter((p, k) => Math.abs(toPage([p[0], values[k]]).y - toPage(p).y) > 8);
    check(off.length === inner.length, "the curve passes more than 8 px from each inner de Boor point",
          `${off.length} of ${inner.length}`);
    await page.close();
    await stop(server);
  }

  // ---- 9. A 500-channel x 50-key scene opens and plays --------------------------------------
  {
    const file = path.join(work, "big500.json");
    fs.writeFileSync(file, JSON.stringify(bigScene(500, 50)));
    const server = await serve(file);
    const opened = Date.now();
    const page = await open(server);
    await page.waitForFunction(() => window.animcurveEditor.stats().draws > 0, { timeout: 20000 });
    const openMs = Date.now() - opened;
    const drawnBig = await ed(page, () => window.animcurveView.drawn());
    check(drawnBig.length === 500, "every one of the 500 channels is drawn in the editor", drawnBig.length);
    await page.select("#speed", "4");
    if (!(await page.$eval("#loop", (e) => e.checked))) await page.click("#loop");
    await page.click("#graph", { offset: { x: 5, y: 5 } });
    await page.keyboard.press("Space");
    check(await ed(page, () => window.animcurveView.playing()), "Space plays the 500-channel scene");
    const measured = await ed(page, playbackRateInPage);
    await page.keyboard.press("Space");
    check(!(await ed(page, () => window.animcurveView.playing())), "Space again pauses");
    const rate = measured.frames / measured.seconds, drawRate = measured.draws / measured.seconds;
    console.log(`figure: the editor on 500 channels x 50 keys: first drawing ${openMs} ms after navigation; ` +
                `playing ${rate.toFixed(1)} frames/s (${drawRate.toFixed(1)} drawn/s) over ${measured.seconds.toFixed(1)} s`);
    check(rate >= 10 && drawRate >= 10, "the editor plays the 500 x 50 scene at 10 frames per second or more",
          `${rate.toFixed(1)} frames/s, ${drawRate.toFixed(1)} drawn/s`);
    await page.close();
    await stop(server);
  }

  // ---- Figures: a 200-channel scene, a 50-key channel ------------------------------------
  {
    const channels = [];
    for (let c = 0; c < 200; c++) {
      const n = c === 0 ? 50 : 12, keys = [];
      for (let k = 0; k < n; k++) keys.push({ t: k * 10 / (n - 1), v: Math.sin(k * 0.7 + c) * (1 + c % 5) });
      channels.push({ name: `bone${String(c).padStart(3, "0")}.rotate`, keys });
    }
    const file = path.join(work, "big.json");
    fs.writeFileSync(file, JSON.stringify({ animcurve: 2, name: "200 channels", duration: 10, fps: 30, channels }));
    const server = await serve(file);
    const page = await open(server);
    await selectChannel(page, "bone000.rotate");
    await page.click("#edit-panel input[name=channel-name]");
    await page.click("#graph", { offset: { x: 5, y: 5 } });
    const before = (await ed(page, () => window.animcurveEditor.stats())).edits.length;
    const wall = [];
    for (let i = 0; i < 20; i++) {
      const p = await pointXY(page, "bone000.rotate", 10 + i);
      const t0 = Date.now();
      await drag(page, p, { x: p.x, y: p.y - 4 }, 1);
      wall.push(Date.now() - t0);
    }
    const rt = (await ed(page, () => window.animcurveEditor.stats())).edits.slice(before);
    check(rt.length >= 20, "20 edits of the 50-key channel", rt.length);
    const applied = (await ed(page, () => window.animcurveEditor.stats())).apply.slice(before);
    console.log(`figure: of which applying the response in the page: median ${median(applied).toFixed(1)} ms`);
    console.log(`figure: an edit's round trip (200 channels, a 50-key channel): median ${median(rt).toFixed(1)} ms ` +
                `over ${rt.length} edits (request to applied response); a drag gesture ${median(wall).toFixed(0)} ms`);
    const p = await pointXY(page, "bone000.rotate", 25);
    await page.mouse.move(p.x, p.y);
    await page.mouse.down();
    const s0 = await ed(page, () => window.animcurveEditor.stats());
    const start = Date.now();
    for (let i = 1; i <= 90; i++) {
      await page.mouse.move(p.x + Math.sin(i / 9) * 40, p.y - Math.cos(i / 11) * 30 + 30);
      await sleep(12);
    }
    const s1 = await ed(page, () => window.animcurveEditor.stats());
    const seconds = (Date.now() - start) / 1000;
    await page.mouse.up();
    await idle(page);
    console.log(`figure: while dragging (200 channels): ${((s1.draws - s0.draws) / seconds).toFixed(1)} frames/s, ` +
                `${((s1.edits.length - s0.edits.length) / seconds).toFixed(1)} edits/s answered over ${seconds.toFixed(1)} s`);
    check(s1.draws > s0.draws && s1.edits.length > s0.edits.length, "the drag redraws from the server's responses");
    await page.close();
    await stop(server);
  }

  // ---- The docs' picture ----------------------------------------------------------------------
  if (args["docs-image"]) {
    const file = copy("dcc_curves.json", "picture.json");
    const server = await serve(file);
    const page = await open(server);
    await selectChannel(page, "interp.mixed");
    await clickPoint(page, "interp.mixed", 5);
    const x = await ed(page, () => window.animcurveView.timeToClientX(2.2));
    const r = await ed(page, () => window.animcurveView.plotRect());
    await page.mouse.move(x, r.top + r.height * 0.7);
    await sleep(100);
    await idle(page);
    await page.screenshot({ path: path.resolve(args["docs-image"]) });
    console.log("picture: " + path.resolve(args["docs-image"]));
    await page.close();
    await stop(server);
  }
} catch (e) {
  check(false, "the browser session ran to the end", e.stack || e);
} finally {
  await browser.close();
  for (const s of servers) if (s.exitCode === null) s.kill("SIGTERM");
}
check(problems.length === 0, "no console errors or page errors", problems.join("; "));
check(foreign.length === 0, "the page requested nothing from elsewhere", foreign.join(", "));
finish();
