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
import { fileURLToPath, pathToFileURL } from "node:url";

const here = path.dirname(fileURLToPath(import.meta.url));
const args = {};
for (let i = 2; i < process.argv.length; i += 2) args[process.argv[i].replace(/^--/, "")] = process.argv[i + 1];
const source = path.resolve(args.source || path.join(here, "../.."));
const out = path.resolve(args.out || ".");
const cli = args.cli;
const chromium = args.chromium || "/usr/bin/chromium";

let passed = 0, failed = 0;
function check(ok, what, detail) {
  if (ok) {
    passed++;
    console.log("ok   " + what);
  } else {
    failed++;
    console.log("FAIL " + what + (detail === undefined ? "" : ": " + detail));
  }
  return ok;
}
function finish() {
  console.log(`${passed} passed, ${failed} failed`);
  process.exit(failed ? 1 : 0);
}
function setupMissing(what) {
  console.log(`FAIL ${what}: run scripts/setup (it installs Debian's chromium and, with npm, ` +
              `tests/browser/node_modules/puppeteer-core)`);
  failed++;
  finish();
}

if (!cli || !fs.existsSync(cli)) setupMissing(`the animcurve command '${cli}' is missing (build it first)`);
if (!fs.existsSync(chromium)) setupMissing(`Chromium is not installed at ${chromium}`);
let puppeteer;
try {
  puppeteer = (await import("puppeteer-core")).default;
} catch (e) {
  setupMissing(`puppeteer-core cannot be loaded from ${path.join(here, "node_modules")} (${e.message})`);
}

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
function evalAt(times) {
  const json = execFileSync(cli, ["eval", scene, "--times", times.map(String).join(","), "--format", "json"],
                            { encoding: "utf8" });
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

async function open(width, height) {
  const page = await browser.newPage();
  await page.setViewport({ width, height, deviceScaleFactor: 1 });
  await page.setRequestInterception(true);
  const url = pathToFileURL(html).href;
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
  check((await page.$$("#channels li")).length === 17, "the list shows 17 rows");
  let drawn = await hook(page, () => window.animcurveView.drawn());
  check(drawn.length === 17, "every channel is drawn", drawn.length);

  // Hiding a channel by clicking its checkbox removes its drawing; All brings it back.
  const canvas = await page.$("#graph");
  const before = await canvas.screenshot({ encoding: "base64" });
  const target = sceneNames[5];
  await page.click(`#channels li:nth-child(6) input[type=checkbox]`);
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
    const cell = await page.$eval("#channels li:nth-child(3) .value", (e) => e.textContent);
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

  // The README's picture: a fresh page, one channel selected, the cursor on a time.
  if (args["docs-image"]) {
    const p = await open(1200, 700);
    await p.click("#channels li:nth-child(6) .name");
    const x = await hook(p, () => window.animcurveView.timeToClientX(0.3));
    const r = await hook(p, () => window.animcurveView.plotRect());
    await p.mouse.move(x, r.top + r.height * 0.6);
    await sleep(100);
    await p.screenshot({ path: path.resolve(args["docs-image"]) });
    console.log("picture: " + path.resolve(args["docs-image"]));
    await p.close();
  }
} catch (e) {
  check(false, "the browser session ran to the end", e.stack || e);
} finally {
  await browser.close();
}
check(problems.length === 0, "no console errors or page errors", problems.join("; "));
check(requests.length === 0, "the page requested nothing", requests.join(", "));
finish();
