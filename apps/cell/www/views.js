// What the page draws besides the scope: the platform in a top and a side
// view of the workspace (sections from the `robot` method), the wake-up
// latency histogram, and a CiA 402 statusword in words.

import { COLOURS, fit } from "./canvas.js";

// A section's extent: rows [v, [lo, hi], ...] of constant v.
function extent(rows) {
  let u0 = Infinity, u1 = -Infinity, v0 = Infinity, v1 = -Infinity;
  for (const [v, ...iv] of rows)
    for (const [lo, hi] of iv) (u0 = Math.min(u0, lo)), (u1 = Math.max(u1, hi)), (v0 = Math.min(v0, v)), (v1 = Math.max(v1, v));
  return [u0, u1, v0, v1];
}

// One view: `u` right, `v` up; pts: {platform, ref, target, trail} projected with `proj`.
function drawView(canvas, title, rows, step, rails, proj, pts) {
  const [g, w, h] = fit(canvas);
  if (!rows || !rows.length) return;
  let [u0, u1, v0, v1] = extent(rows);
  for (const r of rails) for (const p of [r.from, r.to]) {
    const [u, v] = proj(p);
    (u0 = Math.min(u0, u)), (u1 = Math.max(u1, u)), (v0 = Math.min(v0, v)), (v1 = Math.max(v1, v));
  }
  const m = 0.03, k = Math.min((w - 20) / (u1 - u0 + 2 * m), (h - 30) / (v1 - v0 + 2 * m));
  const cu = (u0 + u1) / 2, cv = (v0 + v1) / 2;
  const X = (u) => w / 2 + (u - cu) * k, Y = (v) => 10 + (h - 20) / 2 - (v - cv) * k;
  g.fillStyle = "rgba(80, 160, 255, 0.18)";
  for (const [v, ...iv] of rows)
    for (const [lo, hi] of iv) g.fillRect(X(lo - step / 2), Y(v + step / 2), (hi - lo + step) * k, step * k + 0.5);
  g.lineWidth = 3;
  rails.forEach((r, i) => {
    const [a, b] = [proj(r.from), proj(r.to)];
    g.strokeStyle = COLOURS[i];
    g.beginPath(), g.moveTo(X(a[0]), Y(a[1])), g.lineTo(X(b[0]), Y(b[1])), g.stroke();
  });
  g.lineWidth = 1;
  g.strokeStyle = "#9aa4b2";
  g.beginPath();
  pts.trail.forEach((p, i) => {
    const [u, v] = proj(p);
    if (i) g.lineTo(X(u), Y(v));
    else g.moveTo(X(u), Y(v));
  });
  g.stroke();
  if (pts.target) {
    const [u, v] = proj(pts.target);
    g.strokeStyle = "#f5c542";
    g.beginPath(), g.moveTo(X(u) - 6, Y(v) - 6), g.lineTo(X(u) + 6, Y(v) + 6), g.moveTo(X(u) + 6, Y(v) - 6), g.lineTo(X(u) - 6, Y(v) + 6), g.stroke();
  }
  if (pts.ref) {
    const [u, v] = proj(pts.ref);
    g.strokeStyle = "#ffffff";
    g.beginPath(), g.arc(X(u), Y(v), 7, 0, 2 * Math.PI), g.stroke();
  }
  if (pts.platform) {
    const [u, v] = proj(pts.platform);
    g.fillStyle = "#ffffff";
    g.beginPath(), g.arc(X(u), Y(v), 4.5, 0, 2 * Math.PI), g.fill();
  }
  g.fillStyle = "#9aa4b2";
  g.font = "11px sans-serif";
  g.fillText(title, 6, 12);
}

export function drawWorkspace(top, side, robot, pts) {
  if (!robot) return;
  const z = pts.platform ? pts.platform[2] : robot.top.length ? robot.top[robot.top.length >> 1].z : 0;
  let level = robot.top[0];
  for (const s of robot.top) if (Math.abs(s.z - z) < Math.abs(level.z - z)) level = s;
  drawView(top, `top (x right, y up), section at z = ${(level ? level.z * 1e3 : 0).toFixed(0)} mm`, level ? level.rows : [],
           robot.step, robot.rails, (p) => [p[0], p[1]], pts);
  drawView(side, "side (x right, z up), section at y = 0", robot.side.rows, robot.step, robot.rails, (p) => [p[0], p[2]], pts);
}

// Counts per bin since the controller started (or since `base`, a previous reading), bars on a log scale.
export function drawLatency(canvas, hist, base) {
  const [g, w, h] = fit(canvas);
  if (!hist) return;
  const n = hist.counts.length;
  const counts = hist.counts.map((c, i) => c - (base ? base.counts[i] : 0));
  const top = Math.max(1, ...counts);
  const bw = (w - 20) / n;
  g.font = "10px sans-serif";
  for (let i = 0; i < n; ++i) {
    const f = counts[i] > 0 ? Math.log10(counts[i] + 1) / Math.log10(top + 1) : 0;
    const bh = f * (h - 36);
    g.fillStyle = hist.edges_us[i] >= 1000 ? "#ff7a45" : hist.edges_us[i] >= 100 ? "#f5c542" : "#52c41a";
    g.fillRect(10 + i * bw + 1, h - 22 - bh, bw - 2, bh);
    g.fillStyle = "#c9d1d9";
    if (counts[i]) g.fillText(String(counts[i]), 10 + i * bw + 2, h - 26 - bh);
    g.fillStyle = "#9aa4b2";
    const e = hist.edges_us[i];
    g.fillText(e >= 1000 ? `${e / 1000}ms` : `${e}`, 10 + i * bw + 2, h - 8);
  }
  g.fillText("wake-up latency [µs], count per bin (log scale)", 10, 11);
}

// CiA 402 statusword (0x6041) bits that are set, in words; bits 12/13 depend on the mode.
export function statusWords(sw, homing) {
  const words = [];
  const bit = (b) => (sw >> b) & 1;
  const names = {
    0: "ready to switch on", 1: "switched on", 2: "operation enabled", 3: "FAULT", 4: "voltage enabled",
    6: "switch on disabled", 7: "warning", 9: "remote", 10: homing ? "target reached / at rest" : "target reached",
    11: "internal limit active",
  };
  for (const b of [0, 1, 2, 3, 4, 6, 7, 9, 10, 11]) if (bit(b)) words.push(names[b]);
  if (!bit(5) && (bit(1) || bit(2))) words.push("QUICK STOP active");
  if (homing) {
    if (bit(12)) words.push("homing attained");
    if (bit(13)) words.push("HOMING ERROR");
  } else {
    if (bit(12)) words.push("following the command");
    if (bit(13)) words.push("FOLLOWING ERROR");
  }
  return words;
}
