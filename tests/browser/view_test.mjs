// The page `animcurve view` writes, in a real browser: headless Chromium (Debian's package)
// driven by puppeteer-core, with real mouse and keyboard input where the point is interaction.
//
//   node tests/browser/view_test.mjs --cli BUILD/cli/animcurve --chromium /usr/bin/chromium \
//        --source . --out BUILD/tests/browser [--docs-image docs/images/view.png]
//
// Exit status 0 when every check passed; missing tools are a failure that says to run
// scripts/setup, never a skip.
import { execFileSync } from "node:child_process";
import fs from "node:fs";
import path from "node:path";
import { pathToFileURL } from "node:url";
import { deltaE2000, hexRGB, lab, pixelsAround, squareAt } from "./ciede2000.mjs";
import { args, bigScene, keyColourInPage, playbackRateInPage, zoomValuesToShow, check, chromium, cli, finish, out, puppeteer, source } from "./harness.mjs";


const scene = path.join(source, "samples/walk_cycle.json");
fs.mkdirSync(out, { recursive: true });
const html = path.join(out, "walk_cycle.html");
fs.rmSync(html, { force: true });
execFileSync(cli, ["view", scene, "-o", html], { stdio: ["ignore", "inherit", "inherit"] });

// The file: small, self-contained.
const text = fs.readFileSync(html, "utf8");
check(fs.statSync(html).size < 2 * 1024 * 1024, "the page is under 2 MB", fs.statSync(html).size);
for (const url of ["http://", "https://", "//cdn"]) {
  check(!text.includes(url), `the page holds no "${url}"`);
}

// The reference values: what `animcurve eval` prints, at the given times.
function evalAt(times, file = scene) {
  const json = execFileSync(cli, ["eval", file, "--times", times.map(String).join(","), "--format", "json"],
                            { encoding: "utf8", maxBuffer: 1 << 28 });
  const r = JSON.parse(json);
  const byName = {};
  for (const c of r.channels) byName[c.name] = c.values;
  return { names: r.channels.map((c) => c.name), values: byName };
}
const sceneNames = evalAt([0]).names;

const browser = await puppeteer.launch({
  executablePath: chromium,
  headless: true,
  // Root in CI: Chromium's sandbox needs a user namespace it may not get.
  args: ["--no-sandbox", "--disable-dev-shm-usage", "--disable-gpu", "--lang=en-US"],
});
const problems = [];
const requests = [];
const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

async function open(width, height, file = html) {
  const page = await browser.newPage();
  await page.setViewport({ width, height, deviceScaleFactor: 1 });
  await page.setRequestInterception(true);
  const url = pathToFileURL(file).href;
  page.on("request", (req) => {
    if (req.url() === url) return req.continue();
    requests.push(req.url());
    return req.abort();
  });
  page.on("console", (m) => { if (m.type() === "error") problems.push(`console ${m.type()}: ${m.text()}`); });
  page.on("pageerror", (e) => problems.push("page error: " + e.message));
  await page.goto(url, { waitUntil: "load" });
  await page.waitForFunction(() => window.animcurveView !== undefined, { timeout: 10000 });
  return page;
}
const hook = (page, fn, ...a) => page.evaluate(fn, ...a);

try {
  const page = await open(1200, 700);

  // One list entry per channel, in the scene's order, each drawn.
  const entries = await hook(page, () => window.animcurveView.entries());
  check(entries.length === 17 && sceneNames.length === 17, "one entry per channel (17)", entries.length);
  check(JSON.stringify(entries.map((e) => e.name)) === JSON.stringify(sceneNames),
        "the entries are the scene's channels in order");
  check((await page.$$("#channels li.channel")).length === 17, "the list shows 17 rows");
  let drawn = await hook(page, () => window.animcurveView.drawn());
  check(drawn.length === 17, "every channel is drawn", drawn.length);

  // Hiding a channel by clicking its checkbox removes its drawing; All brings it back.
  const canvas = await page.$("#graph");
  const before = await canvas.screenshot({ encoding: "base64" });
  const target = sceneNames[5];
  await page.click(`#channels li.channel[data-index="5"] input[type=checkbox]`);
  await sleep(100);
  drawn = await hook(page, () => window.animcurveView.drawn());
  check(drawn.length === 16 && !drawn.includes(target), `hiding ${target} removes its curve`, drawn.join(","));
  const after = await canvas.screenshot({ encoding: "base64" });
  check(before !== after, "the picture changes when a channel is hidden");
  await page.click("#none");
  await sleep(100);
  drawn = await hook(page, () => window.animcurveView.drawn());
  check(drawn.length === 0, "None hides every channel", drawn.length);
  await page.click("#all");
  await sleep(100);
  drawn = await hook(page, () => window.animcurveView.drawn());
  check(drawn.length === 17, "All shows every channel again", drawn.length);

  // The filter box: only the matching channels are listed and drawn.
  await page.type("#filter", "knee");
  await sleep(100);
  const listed = (await hook(page, () => window.animcurveView.entries())).filter((e) => e.listed).map((e) => e.name);
  drawn = await hook(page, () => window.animcurveView.drawn());
  check(JSON.stringify(listed) === JSON.stringify(["knee_l.rotate_x", "knee_r.rotate_x"]),
        "typing 'knee' lists the two knees", listed.join(","));
  check(drawn.length === 2, "and draws only them", drawn.join(","));
  await page.click("#filter", { clickCount: 3 });
  await page.keyboard.press("Backspace");
  await sleep(100);
  drawn = await hook(page, () => window.animcurveView.drawn());
  check(drawn.length === 17, "clearing the filter draws every channel", drawn.length);

  // The cursor follows the pointer; at a key time it snaps to the key and reads out exactly
  // what `animcurve eval` prints there.
  const rect = await hook(page, () => window.animcurveView.plotRect());
  const midY = rect.top + rect.height / 2;
  const keyTimes = [0.25, 0.5];
  const reference = evalAt(keyTimes);
  for (let i = 0; i < keyTimes.length; i++) {
    const t = keyTimes[i];
    const x = await hook(page, (t) => window.animcurveView.timeToClientX(t), t);
    await page.mouse.move(Math.round(x) + 2, midY);
    await sleep(50);
    const r = await hook(page, () => window.animcurveView.readout());
    check(r.t === t, `the pointer near t = ${t} puts the cursor on the key time`, r.t);
    let worst = 0, worstName = "";
    for (const name of sceneNames) {
      const want = reference.values[name][i], got = r.values[name];
      const err = got === null || got === undefined ? Infinity : Math.abs(got - want);
      if (err > worst) { worst = err; worstName = name; }
    }
    check(worst <= 1e-9, `the readout at t = ${t} equals animcurve eval (17 channels, 1e-9)`,
          `${worstName} differs by ${worst}`);
    const shown = await page.$eval("#time-readout", (e) => e.textContent);
    check(shown.includes("t = " + t + " s"), `the time readout shows t = ${t}`, shown);
    const cell = await page.$eval("#channels li.channel[data-index=\"2\"] .value", (e) => e.textContent);
    const want = reference.values[sceneNames[2]][i];
    check(Math.abs(parseFloat(cell) - want) <= 1e-4 * Math.max(1, Math.abs(want)),
          `the list shows ${sceneNames[2]} = ${want} at t = ${t}`, cell);
  }
  // Between samples the readout interpolates the exact samples (values and slopes).
  {
    const x = await hook(page, () => window.animcurveView.timeToClientX(0.4321));
    await page.mouse.move(x, midY);
    await sleep(50);
    const r = await hook(page, () => window.animcurveView.readout());
    const ref = evalAt([r.t]);
    let worst = 0;
    for (const name of sceneNames) worst = Math.max(worst, Math.abs(r.values[name] - ref.values[name][0]));
    check(Math.abs(r.t - 0.4321) < 0.01 && worst < 1e-5,
          "between keys the readout is within 1e-5 of animcurve eval", `t ${r.t}, error ${worst}`);
  }

  // Wheel zoom about the pointer narrows the time range; dragging pans it; Frame all restores.
  const range0 = await hook(page, () => window.animcurveView.visibleRange());
  const cx = rect.left + rect.width / 2, cy = midY;
  await page.mouse.move(cx, cy);
  const tUnder = await hook(page, () => window.animcurveView.readout().t);
  await page.mouse.wheel({ deltaY: -400 });
  await sleep(100);
  const range1 = await hook(page, () => window.animcurveView.visibleRange());
  check(range1.t1 - range1.t0 < 0.7 * (range0.t1 - range0.t0), "wheel up zooms in (narrower time range)",
        `${range0.t1 - range0.t0} -> ${range1.t1 - range1.t0}`);
  const tUnder1 = await hook(page, () => window.animcurveView.readout().t);
  check(Math.abs(tUnder1 - tUnder) < 2 * (range1.t1 - range1.t0) / rect.width,
        "the time under the pointer stays put while zooming", `${tUnder} -> ${tUnder1}`);
  await page.mouse.wheel({ deltaY: 300 });
  await sleep(100);
  const range2 = await hook(page, () => window.animcurveView.visibleRange());
  check(range2.t1 - range2.t0 > range1.t1 - range1.t0, "wheel down zooms out");
  await page.mouse.move(cx, cy);
  await page.mouse.down();
  await page.mouse.move(cx + 100, cy, { steps: 5 });
  await page.mouse.move(cx + 200, cy + 40, { steps: 5 });
  await page.mouse.up();
  await sleep(100);
  const range3 = await hook(page, () => window.animcurveView.visibleRange());
  const perPx = (range2.t1 - range2.t0) / rect.width;
  check(Math.abs((range2.t0 - range3.t0) - 200 * perPx) < 2 * perPx, "dragging right by 200 px pans back in time",
        `${range2.t0} -> ${range3.t0}`);
  check(range3.v0 > range2.v0, "dragging down pans to higher values");
  await page.click("#frame-all");
  await sleep(100);
  const range4 = await hook(page, () => window.animcurveView.visibleRange());
  check(range4.t0 === range0.t0 && range4.t1 === range0.t1, "Frame all shows the initial time range again");

  // Normalise: every visible channel in [-1, 1].
  await page.click("#normalise");
  await sleep(100);
  const rangeN = await hook(page, () => window.animcurveView.visibleRange());
  check(rangeN.v0 >= -1.6 && rangeN.v1 <= 1.6 && rangeN.v0 < -0.9 && rangeN.v1 > 0.9,
        "normalise frames the channels in about [-1, 1]", `${rangeN.v0} .. ${rangeN.v1}`);
  await page.click("#normalise");

  // Play advances the cursor over [0, L] at the chosen speed; pause stops it. The cursor
  // starts at t = 0.1 and plays at a quarter of real time, so a slow machine does not reach L.
  const x01 = await hook(page, () => window.animcurveView.timeToClientX(0.1));
  await page.mouse.move(x01, midY);
  await page.select("#speed", "0.25");
  const t0 = await hook(page, () => window.animcurveView.readout().t);
  const start = Date.now();
  await page.click("#play");
  await sleep(400);
  const t1 = await hook(page, () => window.animcurveView.readout().t);
  const elapsed = (Date.now() - start) / 1000;
  const playing = await hook(page, () => window.animcurveView.playing());
  check(Math.abs(t0 - 0.1) < 0.01, "the cursor starts where the pointer put it", t0);
  check(playing && t1 > t0 + 0.02 && t1 <= t0 + 0.25 * elapsed + 0.02,
        "Play advances the cursor at a quarter of real time", `${t0} -> ${t1} in ${elapsed} s`);
  check((await page.$eval("#play", (e) => e.textContent)) === "Pause", "the play button turns into Pause");
  await page.click("#play");
  const t2 = await hook(page, () => window.animcurveView.readout().t);
  await sleep(200);
  const t3 = await hook(page, () => window.animcurveView.readout().t);
  check(!(await hook(page, () => window.animcurveView.playing())) && t2 === t3, "Pause stops the cursor");

  // Without Loop the play head stops at L; with Loop it starts again at 0 and keeps playing.
  const x09 = await hook(page, () => window.animcurveView.timeToClientX(0.9));
  await page.mouse.move(x09, midY);
  await page.select("#speed", "4");
  if (await page.$eval("#loop", (e) => e.checked)) await page.click("#loop");
  await page.click("#play");
  await sleep(300);
  const end = await hook(page, () => window.animcurveView.readout().t);
  check(end === 1 && !(await hook(page, () => window.animcurveView.playing())),
        "without Loop the play head stops at L", end);
  await page.mouse.move(x09, midY);
  await page.click("#loop");
  await page.click("#play");
  let wrapped = false;
  for (let k = 0; k < 200 && !wrapped; k++) {
    await sleep(10);
    const t = await hook(page, () => window.animcurveView.readout().t);
    wrapped = t < 0.85 && (await hook(page, () => window.animcurveView.playing()));
  }
  check(wrapped, "with Loop the play head starts again at 0");
  await page.click("#play");

  await page.screenshot({ path: path.join(out, "view.png") });
  console.log("screenshot: " + path.join(out, "view.png"));
  await page.close();

  // ---- Time in frames ----------------------------------------------------------------------
  {
    const p = await open(1200, 700);
    const fps = JSON.parse(fs.readFileSync(scene, "utf8")).fps;
    const r = await hook(p, () => window.animcurveView.plotRect());
    const y = r.top + r.height / 2;
    // The frame ruler: frame numbers at their times (frame f at f / fps), and no label on
    // either axis cut off at the canvas's edges.
    const labels = await hook(p, () => window.animcurveView.axisLabels());
    const width = await hook(p, () => window.animcurveView.canvasWidth());
    const frameLabels = labels.filter((l) => l.axis === "frame");
    let misplaced = 0;
    for (const l of frameLabels) {
      const want = (await hook(p, (t) => window.animcurveView.timeToClientX(t), Number(l.text) / fps)) -
                   (await p.$eval("#graph", (e) => e.getBoundingClientRect().left));
      if (!(Math.abs(want - l.at) < 0.5)) misplaced++;
    }
    check(frameLabels.length >= 5 && misplaced === 0 && frameLabels.some((l) => l.text === String(fps)),
          `the frame ruler numbers frames at t = frame / ${fps}`, `${frameLabels.length} labels, ${misplaced} misplaced`);
    check(labels.every((l) => l.left >= 0 && l.right <= width), "no tick label is cut off at the edges",
          JSON.stringify(labels.filter((l) => l.left < 0 || l.right > width)));
    // The pointer between frames, then the arrow keys: one frame after the nearest, then back.
    const x = await hook(p, () => window.animcurveView.timeToClientX(0.4321));
    await p.mouse.move(x, y);
    await p.mouse.click(x, y);
    const near = Math.round((await hook(p, () => window.animcurveView.readout().t)) * fps);
    await p.keyboard.press("ArrowRight");
    await sleep(50);
    let t = (await hook(p, () => window.animcurveView.readout())).t;
    check(t === (near + 1) / fps, `ArrowRight puts the cursor on frame ${near + 1}`, t);
    await p.keyboard.press("ArrowLeft");
    await p.keyboard.press("ArrowLeft");
    await sleep(50);
    const back = await hook(p, () => window.animcurveView.readout());
    check(back.t === (near - 1) / fps, `ArrowLeft twice puts it on frame ${near - 1}`, back.t);
    const text = await p.$eval("#time-readout", (e) => e.textContent);
    check(text.includes("frame " + (near - 1)) && !/frame \d+\.\d/.test(text), "the readout names the whole frame", text);
    const ref = evalAt([(near - 1) / fps]);
    let worst = 0;
    for (const name of sceneNames) worst = Math.max(worst, Math.abs(back.values[name] - ref.values[name][0]));
    check(worst <= 1e-9, "the values on that frame are animcurve eval's", worst);

    // Playback at 1x: the cursor only ever on whole frames, advancing at the scene's fps.
    await p.select("#speed", "1");
    if (!(await p.$eval("#loop", (e) => e.checked))) await p.click("#loop");
    await p.click("#play");
    const startedAt = Date.now();
    const seen = [];
    let offFrame = [];
    while (Date.now() - startedAt < 900) {
      const now = await hook(p, () => [window.animcurveView.readout().t, document.getElementById("time-readout").textContent]);
      const f = now[0] * fps;
      if (Math.abs(f - Math.round(f)) > 1e-9 || /frame \d+\.\d/.test(now[1])) offFrame.push(now[1]);
      seen.push(Math.round(f));
      await sleep(15);
    }
    const elapsed = (Date.now() - startedAt) / 1000;
    await p.click("#play");
    check(offFrame.length === 0, "during playback the cursor is on whole frames only", offFrame.slice(0, 3).join("; "));
    // Frames advanced, counting the loop from the range's last frame back to its first.
    const length = (await hook(p, () => window.animcurveView.playRange().end)) + 1;
    let advanced = 0;
    for (let i = 1; i < seen.length; i++) advanced += (seen[i] - seen[i - 1] + length) % length;
    check(advanced >= 0.4 * fps * elapsed && advanced <= fps * elapsed + 2,
          `playback advances about ${fps} frames per second`, `${advanced} frames in ${elapsed} s`);

    // A play range typed into the header: playback loops within it.
    for (const [id, value] of [["#play-start", "10"], ["#play-end", "15"]]) {
      await p.click(id, { clickCount: 3 });
      await p.keyboard.type(value);
      await p.keyboard.press("Tab");
    }
    const range = await hook(p, () => window.animcurveView.playRange());
    check(range.start === 10 && range.end === 15, "the play range is frames 10 to 15", JSON.stringify(range));
    await p.click("#play");
    const inRange = [];
    const t0 = Date.now();
    while (Date.now() - t0 < 1000) {
      inRange.push(Math.round((await hook(p, () => window.animcurveView.readout().t)) * fps));
      await sleep(15);
    }
    await p.click("#play");
    const outside = inRange.filter((f) => f < 10 || f > 15);
    const wrappedBack = inRange.some((f, i) => i > 0 && f < inRange[i - 1]);
    check(outside.length === 0 && wrappedBack && new Set(inRange).size >= 4,
          "playback loops within the play range", inRange.join(","));

    // Space toggles play with the Loop checkbox focused (and leaves it as it was); in the
    // filter box it types a space.
    await p.focus("#loop");
    const loopBefore = await p.$eval("#loop", (e) => e.checked);
    await p.keyboard.press("Space");
    await sleep(50);
    const playingNow = await hook(p, () => window.animcurveView.playing());
    const loopAfter = await p.$eval("#loop", (e) => e.checked);
    await p.keyboard.press("Space");
    await sleep(50);
    check(playingNow && loopAfter === loopBefore && !(await hook(p, () => window.animcurveView.playing())),
          "Space plays and pauses with a checkbox focused, leaving the checkbox alone",
          `playing ${playingNow}, checkbox ${loopBefore} -> ${loopAfter}`);
    await p.click("#filter");
    await p.keyboard.press("Space");
    await sleep(50);
    check(!(await hook(p, () => window.animcurveView.playing())) && (await p.$eval("#filter", (e) => e.value)) === " ",
          "Space in the filter box types a space and does not play");
    await p.keyboard.press("Backspace");
    await p.close();
  }

  // ---- Groups, solo, frame selected, the value axis's unit ------------------------------
  {
    const p = await open(1200, 700);
    const sceneJson = JSON.parse(fs.readFileSync(scene, "utf8"));
    const units = sceneJson.extras.units;
    const unitOf = (name) => {
      const attribute = name.slice(name.lastIndexOf(".") + 1);
      let best = "";
      for (const key of Object.keys(units)) if (attribute.startsWith(key) && key.length > best.length) best = key;
      return best ? units[best] : "";
    };
    const node = (name) => name.slice(0, name.lastIndexOf("."));
    const hips = sceneNames.filter((n) => node(n) === "hips");
    const hipsGroup = `#channels li.group[data-node="hips"]`;
    check((await p.$$(`${hipsGroup} li.channel`)).length === hips.length, `the hips group lists its ${hips.length} channels`);
    await p.click(`${hipsGroup} .solo`);
    await sleep(100);
    let drawnNow = await hook(p, () => window.animcurveView.drawn());
    check(JSON.stringify(drawnNow.slice().sort()) === JSON.stringify(hips.slice().sort()), "solo on hips draws only hips",
          drawnNow.join(","));
    await p.click(`${hipsGroup} .solo`);
    await sleep(100);
    drawnNow = await hook(p, () => window.animcurveView.drawn());
    check(drawnNow.length === sceneNames.length, "solo again draws every channel", drawnNow.length);
    const knee = sceneNames.indexOf("knee_l.rotate_x");
    await p.keyboard.down("Alt");
    await p.click(`#channels li.channel[data-index="${knee}"] .name`);
    await p.keyboard.up("Alt");
    await sleep(100);
    drawnNow = await hook(p, () => window.animcurveView.drawn());
    check(drawnNow.length === 1 && drawnNow[0] === "knee_l.rotate_x", "Alt-click solos one channel", drawnNow.join(","));
    await p.click("#all");
    await p.click(`${hipsGroup} .caret`);
    await sleep(50);
    const shownRows = await p.$$eval(`${hipsGroup} li.channel`, (l) => l.filter((e) => e.offsetParent !== null).length);
    check(shownRows === 0, "collapsing a group hides its rows", shownRows);
    await p.click(`${hipsGroup} .caret`);

    // The value axis: theta while units differ, the selected channel's unit when one is.
    check((await hook(p, () => window.animcurveView.axisName())) === "\u03b8", "the value axis is theta while units differ");
    await p.click(`#channels li.channel[data-index="${knee}"] .name`);
    await sleep(50);
    check((await hook(p, () => window.animcurveView.axisName())) === unitOf("knee_l.rotate_x"),
          `with knee_l.rotate_x selected the value axis is in ${unitOf("knee_l.rotate_x")}`);
    // F frames the selected channel: its keys (the points of a Catmull-Rom curve) and values.
    await p.focus("#graph");
    await p.keyboard.press("f");
    await sleep(100);
    const keys = sceneJson.channels.find((c) => c.name === "knee_l.rotate_x").points;
    const kt = keys.map((k) => k[0]), kv = keys.map((k) => k[1]);
    const fr = await hook(p, () => window.animcurveView.visibleRange());
    const span = Math.max(...kt) - Math.min(...kt);
    check(fr.t0 <= Math.min(...kt) && fr.t1 >= Math.max(...kt) && fr.t1 - fr.t0 < 1.5 * span &&
          fr.v0 <= Math.min(...kv) && fr.v1 >= Math.max(...kv),
          "F frames the selected channel's keys", JSON.stringify(fr));
    await p.close();
  }

  // ---- Layout at small windows -----------------------------------------------------------
  for (const [w, h] of [[800, 500], [500, 400]]) {
    const p = await open(w, h);
    const geometry = () => hook(p, () => {
      const bar = document.getElementById("bar");
      const right = Math.max(...Array.from(bar.querySelectorAll("*")).map((e) => e.getBoundingClientRect().right));
      const g = document.getElementById("graph").getBoundingClientRect();
      return { barScroll: bar.scrollWidth, barClient: bar.clientWidth, right, width: innerWidth,
               graphW: g.width, graphH: g.height,
               side: document.getElementById("side").getBoundingClientRect().width };
    });
    const g = await geometry();
    check(g.barScroll <= g.barClient && g.right <= g.width, `at ${w}x${h} the header does not overflow`,
          `scroll ${g.barScroll} client ${g.barClient}, rightmost ${g.right}`);
    const edgeLabels = await hook(p, () => {
      const v = window.animcurveView, width = v.canvasWidth();
      return v.axisLabels().filter((l) => l.left < 0 || l.right > width);
    });
    check(edgeLabels.length === 0, `at ${w}x${h} no tick label is cut off`, JSON.stringify(edgeLabels));
    if (w >= 700) {
      check(g.graphW >= 0.6 * w && g.side > 100, `at ${w}x${h} the list is open and the graph ${g.graphW} px wide (>= 60 %)`);
      // Drag the handle 60 px to the left: the list narrows by as much.
      const handle = await (await p.$("#side-handle")).boundingBox();
      const hx = handle.x + handle.width / 2, hy = handle.y + handle.height / 2;
      await p.mouse.move(hx, hy);
      await p.mouse.down();
      await p.mouse.move(hx - 30, hy, { steps: 4 });
      await p.mouse.move(hx - 60, hy, { steps: 4 });
      await p.mouse.up();
      await sleep(100);
      const g2 = await geometry();
      check(Math.abs(g.side - 60 - g2.side) <= 1 && Math.abs(g2.graphW - g.graphW - 60) <= 1,
            "dragging the handle 60 px left narrows the list and widens the graph by 60 px",
            `${g.side} -> ${g2.side}, graph ${g.graphW} -> ${g2.graphW}`);
      await p.click("#side-toggle");
      await sleep(100);
      const g3 = await geometry();
      check(g3.side === 0 && g3.graphW === w, "the Channels button collapses the list", `${g3.side}, ${g3.graphW}`);
    } else {
      check(g.side === 0 && g.graphW === w, `at ${w}x${h} the list starts collapsed and the graph is ${w} px wide`,
            `side ${g.side}, graph ${g.graphW}`);
      check(g.graphH >= 0.5 * h, `at ${w}x${h} the graph is ${g.graphH} px high`);
      await p.click("#side-toggle");
      await sleep(100);
      const g2 = await geometry();
      check(g2.side > 100 && g2.graphW > 150, "the Channels button opens the list", `side ${g2.side}, graph ${g2.graphW}`);
    }
    await p.close();
  }

  // ---- The readout between samples: the engine's value within the documented bound -------
  for (const file of [path.join(source, "samples/curve_gallery.json"), scene]) {
    const name = path.basename(file, ".json");
    const page = path.join(out, name + "_readout.html");
    execFileSync(cli, ["view", file, "-o", page], { stdio: ["ignore", "inherit", "inherit"] });
    const p = await open(1200, 700, page);
    const info = await hook(p, () => window.animcurveView.dataInfo());
    // 200 random times over the exported range and beyond (a repeating channel repeats there).
    let seed = 12345;
    const random = () => ((seed = (seed * 1103515245 + 12345) % 2147483648) / 2147483648);
    const [r0, r1] = info.range, widen = r1 - r0;
    const times = [];
    for (let k = 0; k < 200; k++) times.push(r0 - widen + random() * 3 * widen);
    const ref = evalAt(times, file);
    const got = await hook(p, (t) => window.animcurveView.valuesAt(t), times);
    let worst = 0, where = "", compared = 0, missing = 0;
    for (const c of info.channels) {
      const want = ref.values[c.name];
      const scale = Math.max(...want) - Math.min(...want) || 1;
      for (let k = 0; k < times.length; k++) {
        const inside = times[k] >= r0 && times[k] <= r1;
        const repeats = c.rep !== null && ((times[k] < r0 && c.rep.pre !== null) || (times[k] > r1 && c.rep.post !== null));
        const v = got[c.name][k];
        if (!inside && !repeats) continue;
        if (v === null) { missing++; continue; }
        compared++;
        const err = Math.abs(v - want[k]) / Math.max(Math.abs(want[k]), scale);
        if (err > worst) { worst = err; where = `${c.name} at t = ${times[k]}: ${v} vs ${want[k]}`; }
      }
    }
    console.log(`     ${name}: ${compared} values compared, worst relative error ${worst.toExponential(2)}`);
    check(missing === 0 && compared >= 200 && worst <= 1e-9,
          `${name}: the readout at 200 random times is animcurve eval's within 1e-9 (relative)`,
          `${missing} missing, worst ${worst} (${where})`);
    await p.close();
  }

  // ---- A big scene: 500 channels x 50 keys -----------------------------------------------
  {
    const big = path.join(out, "big_scene.json");
    const bigHtml = path.join(out, "big_scene.html");
    const channelsWanted = 500, keysPer = 50;
    fs.writeFileSync(big, JSON.stringify(bigScene(channelsWanted, keysPer)));
    execFileSync(cli, ["view", big, "-o", bigHtml], { stdio: ["ignore", "inherit", "inherit"] });
    const opened = Date.now();
    const p = await open(1200, 700, bigHtml);
    await hook(p, () => new Promise((r) => requestAnimationFrame(() => r())));
    const openMs = Date.now() - opened;
    const drawnBig = await hook(p, () => window.animcurveView.drawn());
    check(drawnBig.length === channelsWanted, `every one of the ${channelsWanted} channels is drawn`, drawnBig.length);
    // Playback at 4x (120 frames a second asked for: a new frame on every display frame),
    // counted by requestAnimationFrame over 3 s.
    await p.select("#speed", "4");
    if (!(await p.$eval("#loop", (e) => e.checked))) await p.click("#loop");
    await p.click("#play");
    const measured = await hook(p, playbackRateInPage);
    await p.click("#play");
    const rate = measured.frames / measured.seconds, drawRate = measured.draws / measured.seconds;
    // One full redraw (the graph layer: every curve and key), for the figures.
    const full = await hook(p, () => {
      const t0 = performance.now();
      for (let k = 0; k < 5; k++) window.animcurveView.draw();
      return (performance.now() - t0) / 5;
    });
    const size = fs.statSync(bigHtml).size;
    console.log(`     big scene (${channelsWanted} x ${keysPer} keys, ${(size / 1e6).toFixed(1)} MB): opens in ` +
                `${openMs} ms; playing: ${rate.toFixed(1)} frames/s (${drawRate.toFixed(1)} drawn/s, ` +
                `${measured.layers} graph redraws); a full redraw ${full.toFixed(1)} ms`);
    check(rate >= 10 && drawRate >= 10, "the 500 x 50 scene plays at 10 frames per second or more",
          `${rate.toFixed(1)} frames/s, ${drawRate.toFixed(1)} drawn/s`);
    check(openMs <= 10000, "the 500 x 50 scene's page opens", `${openMs} ms`);
    await p.close();
  }

  // The README's picture: a fresh page, one channel selected, the cursor on a time.
  if (args["docs-image"]) {
    const p = await open(1200, 700);
    await p.click("#channels li.channel[data-index=\"5\"] .name");
    const x = await hook(p, () => window.animcurveView.timeToClientX(0.3));
    const r = await hook(p, () => window.animcurveView.plotRect());
    await p.mouse.move(x, r.top + r.height * 0.6);
    await sleep(100);
    await p.screenshot({ path: path.resolve(args["docs-image"]) });
    console.log("picture: " + path.resolve(args["docs-image"]));
    await p.close();
  }
  await robotArm();
  await splinePoints();
} catch (e) {
  check(false, "the browser session ran to the end", e.stack || e);
} finally {
  await browser.close();
}
check(problems.length === 0, "no console errors or page errors", problems.join("; "));

// ---- robot_arm.glb: the colours the page draws, and its quaternion readout ----------------

async function robotArm() {
  // ΔE itself, on pairs of Sharma, Wu and Dalal's Table 1.
  const pairs = [[[50, 2.6772, -79.7751], [50, 0, -82.7485], 2.0425], [[50, 2.49, -0.001], [50, -2.49, 0.0009], 7.1792],
                 [[50, 2.5, 0], [73, 25, -18], 27.1492], [[60.2574, -34.0099, 36.2677], [60.4626, -34.1751, 39.4387], 1.2644],
                 [[2.0776, 0.0795, -1.135], [0.9033, -0.0636, -0.5514], 0.9082]];
  check(pairs.every(([a, b, d]) => Math.abs(deltaE2000(a, b) - d) < 5e-5), "CIEDE2000 gives Sharma's test values");

  const arm = path.join(source, "samples/robot_arm.glb");
  const armHtml = path.join(out, "robot_arm.html");
  fs.rmSync(armHtml, { force: true });
  execFileSync(cli, ["view", arm, "-o", armHtml], { stdio: ["ignore", "inherit", "inherit"] });
  const page = await open(1200, 700, armHtml);
  // The channels listed at first (the quaternions as components; the Euler entries hidden).
  const names = (await hook(page, () => window.animcurveView.entries())).filter((e) => e.listed).map((e) => e.name);
  const data = JSON.parse(fs.readFileSync(armHtml, "utf8").match(
    /<script type="application\/json" id="animcurve-data">([\s\S]*?)<\/script>/)[1]);

  // Each of the first 24 channels alone, framed: the colour at the centres of its key dots.
  const count = Math.min(24, names.length);
  const drawnColours = [];
  for (let i = 0; i < count; i++) {
    await page.click("#none");
    await page.click(`#channels li.channel[data-index="${i}"] input[type=checkbox]`);  // rows grouped by node
    await page.click("#frame-all");
    await sleep(50);
    const keys = [];
    for (let k = 0; k + 1 < data.channels[i].keys.length; k += 2) keys.push([data.channels[i].keys[k], data.channels[i].keys[k + 1]]);
    const rgb = await hook(page, keyColourInPage, keys);
    drawnColours.push(rgb);
  }
  await page.click("#all");
  check(drawnColours.every((c) => c !== null), `the key dots of the first ${count} channels are drawn`,
        drawnColours.map((c, i) => (c ? "" : names[i])).join(" "));
  const hex = (c) => "#" + c.map((v) => v.toString(16).padStart(2, "0")).join("");
  const unlike = drawnColours.map((c, i) => (c && hex(c) !== data.channels[i].colour ? names[i] : "")).filter(Boolean);
  check(unlike.length === 0, "each channel is drawn in the colour its data give", unlike.join(" "));
  let worst = Infinity, worstPair = "";
  for (let i = 0; i < count; i++) {
    for (let j = 0; j < i; j++) {
      if (!drawnColours[i] || !drawnColours[j]) continue;
      const d = deltaE2000(lab(drawnColours[i]), lab(drawnColours[j]));
      if (d < worst) { worst = d; worstPair = `${names[j]} rgb(${drawnColours[j]}) and ${names[i]} rgb(${drawnColours[i]})`; }
    }
  }
  check(worst >= 10, `any two of robot_arm's first ${count} channels' drawn colours differ by CIEDE2000 >= 10`,
        `${worstPair}: ${worst}`);
  const background = lab([0x23, 0x26, 0x2b]);
  const faint = drawnColours.filter((c) => c && deltaE2000(lab(c), background) < 25);
  check(faint.length === 0, "every channel's colour stands out from the plot area (#23262b, dE >= 25)", faint.join(" "));

  // The quaternion readout: what `animcurve eval` prints, up to the sign of the whole quaternion.
  const times = [];
  for (let k = 0; k < 19; k++) times.push(Math.round((-0.2 + k * 0.13) * 1e6) / 1e6);
  times.push(2);
  const evaluated = JSON.parse(execFileSync(cli, ["eval", arm, "--times", times.join(","), "--format", "json"], { encoding: "utf8" }));
  const quats = evaluated.channels.filter((c) => c.type === "quat");
  let worstQ = 0, worstWhere = "", flipped = 0;
  for (let i = 0; i < times.length; i++) {
    await hook(page, (t) => window.animcurveView.setCursor(t), times[i]);
    const r = await hook(page, () => window.animcurveView.readout());
    for (const q of quats) {
      const shown = [0, 1, 2, 3].map((c) => r.values[q.name + "." + "xyzw"[c]]);
      const want = q.values[i];
      const dot = shown.reduce((s, v, c) => s + v * want[c], 0);
      const sign = dot < 0 ? -1 : 1;
      flipped += sign < 0;
      for (let c = 0; c < 4; c++) {
        const err = Math.abs(shown[c] - sign * want[c]);
        if (!(err <= worstQ)) { worstQ = err; worstWhere = `${q.name}.${"xyzw"[c]} at t = ${times[i]}: ${shown[c]} vs ${want[c]}`; }
      }
    }
  }
  check(quats.length === 3 && worstQ <= 1e-6,
        `robot_arm's quaternion readout equals animcurve eval up to the sign at ${times.length} times (1e-6)`,
        `${quats.length} tracks; ${worstWhere} (${worstQ})`);
  check(flipped > 0, "the readout draws shoulder.rotation at t = 2 on the hemisphere before it (-q of eval)", flipped);
  const note = await page.$eval("#rotation-note", (e) => e.textContent).catch(() => "");
  check(/-q/.test(note) && /shoulder\.rotation/.test(note), "the page says the drawn quaternion may be -q", note);

  // Rotations as Euler angles: each order lists its three angles per track instead of the
  // components, and the angles read out compose (first axis applied first) to eval's rotation.
  const mul = (a, b) => [a[3] * b[0] + a[0] * b[3] + a[1] * b[2] - a[2] * b[1],
                         a[3] * b[1] - a[0] * b[2] + a[1] * b[3] + a[2] * b[0],
                         a[3] * b[2] + a[0] * b[1] - a[1] * b[0] + a[2] * b[3],
                         a[3] * b[3] - a[0] * b[0] - a[1] * b[1] - a[2] * b[2]];  // [x, y, z, w]
  for (const order of ["xyz", "xzy", "yxz", "yzx", "zxy", "zyx"]) {
    await page.select("#rotation-mode", order);
    await sleep(30);
    const listed = (await hook(page, () => window.animcurveView.entries())).filter((e) => e.listed).map((e) => e.name);
    const wantListed = names.filter((n) => !/\.rotation\.[xyzw]$/.test(n)).concat(
      quats.flatMap((q) => ["x", "y", "z"].map((a) => `${q.name}.euler_${order}.${a}`)));
    check(JSON.stringify([...listed].sort()) === JSON.stringify([...wantListed].sort()),
          `Rotations: Euler ${order.toUpperCase()} lists each track's three angles instead of its components`, listed.join(","));
    let worstE = 0, where = "";
    for (let i = 0; i < times.length; i += 3) {
      await hook(page, (t) => window.animcurveView.setCursor(t), times[i]);
      const r = await hook(page, () => window.animcurveView.readout());
      for (const q of quats) {
        let composed = [0, 0, 0, 1];
        for (const axis of order) {
          const angle = r.values[`${q.name}.euler_${order}.${axis}`] * Math.PI / 180;
          const unit = [0, 0, 0, Math.cos(angle / 2)];
          unit["xyz".indexOf(axis)] = Math.sin(angle / 2);
          composed = mul(unit, composed);
        }
        const dot = Math.abs(composed.reduce((sum, v, c) => sum + v * q.values[i][c], 0));
        if (!(1 - dot <= worstE)) { worstE = 1 - dot; where = `${q.name} at t = ${times[i]}`; }
      }
    }
    check(worstE <= 1e-6, `the Euler ${order.toUpperCase()} readout composes to eval's rotation`, `${where}: 1 - |dot| = ${worstE}`);
  }
  await page.select("#rotation-mode", "quaternion");
  await page.close();
}
// ---- curve_gallery.json: a B-spline channel shows its de Boor points ----------------------

// The page's hook lists the drawn channels, not their squares: the squares are found on the
// canvas, at the page positions of the scene file's own points.
async function splinePoints() {
  const gallery = path.join(source, "samples/curve_gallery.json");
  const spline = JSON.parse(fs.readFileSync(gallery, "utf8")).channels.find((c) => c.curve === "b-spline");
  const galleryHtml = path.join(out, "curve_gallery.html");
  fs.rmSync(galleryHtml, { force: true });
  execFileSync(cli, ["view", gallery, "-o", galleryHtml], { stdio: ["ignore", "inherit", "inherit"] });
  const data = JSON.parse(fs.readFileSync(galleryHtml, "utf8").match(
    /<script type="application\/json" id="animcurve-data">([\s\S]*?)<\/script>/)[1]);
  const colour = data.channels.find((c) => c.name === spline.name).colour;
  const page = await open(1200, 700, galleryHtml);
  const index = (await hook(page, () => window.animcurveView.entries())).findIndex((e) => e.name === spline.name);
  await page.click("#none");
  await page.click(`#channels li.channel[data-index="${index}"] input[type=checkbox]`);
  await page.click("#frame-all");
  // Ctrl-wheel (values only) about the plot's middle until every point is inside with a margin.
  const lo = Math.min(...spline.points.map((q) => q[1])), hi = Math.max(...spline.points.map((q) => q[1]));
  const rect = await zoomValuesToShow(page, lo, hi);
  await sleep(60);
  const range = await hook(page, () => window.animcurveView.visibleRange());
  check(range.v0 < lo && range.v1 > hi, `Ctrl-wheel zooms the values out to show ${lo} .. ${hi}`, `${range.v0} .. ${range.v1}`);
  const toPage = ([t, v]) => ({ x: rect.left + (t - range.t0) / (range.t1 - range.t0) * rect.width,
                                y: rect.top + rect.height - (v - range.v0) / (range.v1 - range.v0) * rect.height });
  const rings = await pixelsAround(page, spline.points.map(toPage));
  const absent = spline.points.filter((q, k) => !squareAt(rings[k], hexRGB(colour)));
  check(absent.length === 0, `the view draws a square in ${colour} at each of the ${spline.points.length} de Boor ` +
        `points of ${spline.name}`, `none at ${JSON.stringify(absent)}`);
  // The curve does not pass through the inner de Boor points: a square there is not the curve.
  const inner = spline.points.slice(1, -1);
  const values = evalAt(inner.map((q) => q[0]), gallery).values[spline.name];
  const off = inner.filter((q, k) => Math.abs(toPage([q[0], values[k]]).y - toPage(q).y) > 8);
  check(off.length === inner.length, "the curve passes more than 8 px from each inner de Boor point",
        `${off.length} of ${inner.length}`);
  await page.close();
}
check(requests.length === 0, "the page requested nothing", requests.join(", "));
finish();
