// Colour difference for the browser tests: CIELAB of sRGB bytes and CIEDE2000 (Sharma, Wu and
// Dalal, "The CIEDE2000 color-difference formula", 2005). view_test.mjs checks it against the
// paper's test pairs. And what the tests read of a canvas with it: the colours drawn around
// points, and whether a square's outline of a colour is there.
export function lab(rgb) {
  const lin = rgb.map((v) => { const c = v / 255; return c <= 0.04045 ? c / 12.92 : ((c + 0.055) / 1.055) ** 2.4; });
  const X = (0.4124 * lin[0] + 0.3576 * lin[1] + 0.1805 * lin[2]) / 0.9505;
  const Y = 0.2126 * lin[0] + 0.7152 * lin[1] + 0.0722 * lin[2];
  const Z = (0.0193 * lin[0] + 0.1192 * lin[1] + 0.9505 * lin[2]) / 1.089;
  const f = (t) => (t > (6 / 29) ** 3 ? Math.cbrt(t) : t / (3 * (6 / 29) ** 2) + 4 / 29);
  return [116 * f(Y) - 16, 500 * (f(X) - f(Y)), 200 * (f(Y) - f(Z))];
}
export function deltaE2000([L1, a1, b1], [L2, a2, b2]) {
  const rad = Math.PI / 180, p7 = 25 ** 7;
  const cm = (Math.hypot(a1, b1) + Math.hypot(a2, b2)) / 2;
  const G = 0.5 * (1 - Math.sqrt(cm ** 7 / (cm ** 7 + p7)));
  const ap1 = (1 + G) * a1, ap2 = (1 + G) * a2;
  const C1 = Math.hypot(ap1, b1), C2 = Math.hypot(ap2, b2);
  const hue = (b, a) => (a === 0 && b === 0 ? 0 : (Math.atan2(b, a) / rad + 360) % 360);
  const h1 = hue(b1, ap1), h2 = hue(b2, ap2);
  let dh = 0;
  if (C1 * C2 !== 0) { dh = h2 - h1; if (dh > 180) dh -= 360; else if (dh < -180) dh += 360; }
  const dH = 2 * Math.sqrt(C1 * C2) * Math.sin(dh * rad / 2);
  const L = (L1 + L2) / 2, C = (C1 + C2) / 2;
  let h = h1 + h2;
  if (C1 * C2 !== 0) h = Math.abs(h1 - h2) <= 180 ? h / 2 : (h < 360 ? (h + 360) / 2 : (h - 360) / 2);
  const T = 1 - 0.17 * Math.cos((h - 30) * rad) + 0.24 * Math.cos(2 * h * rad) +
            0.32 * Math.cos((3 * h + 6) * rad) - 0.2 * Math.cos((4 * h - 63) * rad);
  const RT = -Math.sin(2 * 30 * Math.exp(-(((h - 275) / 25) ** 2)) * rad) * 2 * Math.sqrt(C ** 7 / (C ** 7 + p7));
  const SL = 1 + 0.015 * (L - 50) ** 2 / Math.sqrt(20 + (L - 50) ** 2), SC = 1 + 0.045 * C, SH = 1 + 0.015 * C * T;
  const x = (L2 - L1) / SL, y = (C2 - C1) / SC, z = dH / SH;
  return Math.sqrt(x * x + y * y + z * z + RT * y * z);
}

// The colours of the graph's pixels around each of the page points (a box of 11 x 11 canvas
// pixels, device pixel ratio 1), as they are shown (the canvas #graph over #layer): per point,
// counts by "r,g,b".
export async function pixelsAround(page, points) {
  return page.evaluate((points) => {
    const canvas = document.getElementById("graph"), box = canvas.getBoundingClientRect();
    const shown = document.createElement("canvas");
    shown.width = canvas.width; shown.height = canvas.height;
    const ctx = shown.getContext("2d");
    ctx.drawImage(document.getElementById("layer"), 0, 0);
    ctx.drawImage(canvas, 0, 0);
    return points.map((p) => {
      const cx = Math.round(p.x - box.left), cy = Math.round(p.y - box.top), seen = {};
      const d = ctx.getImageData(cx - 5, cy - 5, 11, 11).data;
      for (let k = 0; k < d.length; k += 4) {
        const key = d[k] + "," + d[k + 1] + "," + d[k + 2];
        seen[key] = (seen[key] || 0) + 1;
      }
      return seen;
    });
  }, points);
}
export const hexRGB = (h) => [1, 3, 5].map((i) => parseInt(h.slice(i, i + 2), 16));
// Whether a square outlined in `rgb` is around the point: at least 12 of the pixels are the
// colour or its blend (half or more of it) with one of the dark colours `under` it, the partly
// covered pixels at an outline's edges.
export function squareAt(ring, rgb, under = ["#15171a", "#1f2125", "#23262b", "#313845"]) {
  let n = 0;
  for (const key in ring) {
    const p = key.split(",").map(Number);
    const blend = under.map(hexRGB).some((b) => {
      const d = rgb.map((v, i) => v - b[i]), e = p.map((v, i) => v - b[i]);
      const alpha = (d[0] * e[0] + d[1] * e[1] + d[2] * e[2]) / (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
      return alpha >= 0.5 && alpha <= 1.02 && Math.hypot(...e.map((v, i) => v - alpha * d[i])) <= 6;
    });
    if (blend) n += ring[key];
  }
  return n >= 12;
}
