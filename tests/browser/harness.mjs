// What the browser tests share: their command line (--cli, --chromium, --source, --out and
// the rest as `args`), the "ok"/"FAIL" lines and the exit status, the failure that names a
// missing tool (never a skip), puppeteer-core, and the generated big scene.
import fs from "node:fs";
import path from "node:path";
import { fileURLToPath } from "node:url";

export const here = path.dirname(fileURLToPath(import.meta.url));
export const args = {};
for (let i = 2; i < process.argv.length; i += 2) args[process.argv[i].replace(/^--/, "")] = process.argv[i + 1];
export const source = path.resolve(args.source || path.join(here, "../.."));
export const out = path.resolve(args.out || ".");
export const cli = args.cli;
export const chromium = args.chromium || "/usr/bin/chromium";

let passed = 0, failed = 0;
export function check(ok, what, detail) {
  if (ok) {
    passed++;
    console.log("ok   " + what);
  } else {
    failed++;
    console.log("FAIL " + what + (detail === undefined ? "" : ": " + detail));
  }
  return ok;
}
export function finish() {
  console.log(`${passed} passed, ${failed} failed`);
  process.exit(failed ? 1 : 0);
}
export function setupMissing(what) {
  console.log(`FAIL ${what}: run scripts/setup (it installs Debian's chromium and, with npm, ` +
              `tests/browser/node_modules/puppeteer-core)`);
  failed++;
  finish();
}

if (!cli || !fs.existsSync(cli)) setupMissing(`the animcurve command '${cli}' is missing (build it first)`);
if (!fs.existsSync(chromium)) setupMissing(`Chromium is not installed at ${chromium}`);
let loaded;
try {
  loaded = (await import("puppeteer-core")).default;
} catch (e) {
  setupMissing(`puppeteer-core cannot be loaded from ${path.join(here, "node_modules")} (${e.message})`);
}
export const puppeteer = loaded;

// A generated scene of `channels` channels of `keys` keys: the five interpolating curves in
// turn, keys 4 to 7 frames apart at 30 fps, ten channels a node.
export function bigScene(channels, keys) {
  const fps = 30, duration = 10;
  const curves = ["bezier", "catmull-rom", "linear", "c2-interpolating", "hermite"];
  let seed = 7;
  const random = () => ((seed = (seed * 1103515245 + 12345) % 2147483648) / 2147483648);
  const list = [];
  for (let i = 0; i < channels; i++) {
    const points = [];
    let frame = Math.floor(random() * 3);
    for (let k = 0; k < keys; k++) {
      points.push([frame / fps, Math.round((Math.sin(k * 0.7 + i) * 40 + (random() - 0.5) * 20) * 1000) / 1000]);
      frame += 4 + Math.floor(random() * 4);
    }
    list.push({ name: `node${String(Math.floor(i / 10)).padStart(2, "0")}.attr_${i % 10}`,
                curve: curves[i % curves.length], points });
  }
  return { animcurve: 1, name: "big scene", duration, fps, channels: list };
}

// Run in the page (page.evaluate(keyColourInPage, keys)): the colour drawn most often at the
// canvas pixels of the given (t, value) points, as [r, g, b], or null when none is on the
// canvas. The view's hook gives the transform. The pixels are the page's two canvases as they
// are shown, #graph over #layer.
export const keyColourInPage = (keys) => {
  const v = window.animcurveView, r = v.plotRect(), range = v.visibleRange();
  const canvas = document.getElementById("graph"), box = canvas.getBoundingClientRect();
  const shown = document.createElement("canvas");
  shown.width = canvas.width; shown.height = canvas.height;
  const ctx = shown.getContext("2d"), seen = {};
  ctx.drawImage(document.getElementById("layer"), 0, 0);
  ctx.drawImage(canvas, 0, 0);
  for (const [t, value] of keys) {
    const x = v.timeToClientX(t) - box.left;
    const y = r.top - box.top + r.height - (value - range.v0) / (range.v1 - range.v0) * r.height;
    if (!(x >= 0 && y >= 0 && x < canvas.width && y < canvas.height)) continue;
    const d = ctx.getImageData(Math.round(x), Math.round(y), 1, 1).data;
    const key = d[0] + "," + d[1] + "," + d[2];
    seen[key] = (seen[key] || 0) + 1;
  }
  let best = null;
  for (const k in seen) if (best === null || seen[k] > seen[best]) best = k;
  return best === null ? null : best.split(",").map(Number);
};

// Zooms the page's values out with Ctrl + wheel (values only) about the plot's middle until
// [lo, hi] is inside with a margin of 5 %, at most 20 steps; the plot's rectangle and the range
// shown then.
export async function zoomValuesToShow(page, lo, hi) {
  const view = (f) => page.evaluate(f);
  const rect = await view(() => window.animcurveView.plotRect());
  let range = await view(() => window.animcurveView.visibleRange());
  for (let k = 0; k < 20; k++) {
    const margin = 0.05 * (range.v1 - range.v0);
    if (range.v0 <= lo - margin && range.v1 >= hi + margin) break;
    await page.mouse.move(rect.left + rect.width / 2, rect.top + rect.height / 2);
    await page.keyboard.down("Control");
    await page.mouse.wheel({ deltaY: 120 });
    await page.keyboard.up("Control");
    await new Promise((r) => setTimeout(r, 40));
    range = await view(() => window.animcurveView.visibleRange());
  }
  return rect;
}

// Run in the page (page.evaluate(playbackRateInPage)): display frames, the view's drawings and
// layer drawings counted by requestAnimationFrame over 3 s of whatever plays.
export const playbackRateInPage = () => new Promise((resolve) => {
  const s0 = window.animcurveView.stats();
  let frames = 0;
  const t0 = performance.now();
  function count(now) {
    frames++;
    if (now - t0 < 3000) requestAnimationFrame(count);
    else {
      const s1 = window.animcurveView.stats();
      resolve({ seconds: (now - t0) / 1000, frames, draws: s1.frames - s0.frames, layers: s1.layers - s0.layers });
    }
  }
  requestAnimationFrame(count);
});
