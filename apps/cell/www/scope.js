// The scope: the `motion` topic's samples of the three axes in a ring of the
// last 10 s (at up to 1 kHz), drawn at the display's frame rate; pause, a
// time window (zoom), a capture of ±2 s around each fault that stays until
// dismissed, and CSV export of what is shown or captured.
import { COLOURS, fit } from "./canvas.js";

const CAP = 12000;  // samples: 10 s at 1 kHz and a margin
// Columns: t, then per axis position [mm], velocity [mm/s], torque, model torque [N·m], following error [µm].
const FIELDS = ["position", "velocity", "torque", "torque_model", "following_error"];
const SCALE = [1e3, 1e3, 1, 1, 1e6];
const NCOL = 1 + 3 * FIELDS.length;
export const PLOTS = [
  { title: "slider position [mm]", cols: [[0]] },
  { title: "slider velocity [mm/s]", cols: [[1]] },
  { title: "motor torque [N·m] (dashed: model)", cols: [[2], [3, "dash"]] },
  { title: "following error [µm]", cols: [[4]] },
];
const col = (axis, field) => 1 + axis * FIELDS.length + field;

export class Ring {
  constructor(cap = CAP) {
    this.cap = cap;
    this.data = new Float64Array(cap * NCOL);
    this.n = 0;     // samples held
    this.head = 0;  // next write
  }
  push(m) {
    const o = this.head * NCOL;
    this.data[o] = m.t;
    for (let a = 0; a < 3; ++a) {
      const d = m.drives[a];
      for (let f = 0; f < FIELDS.length; ++f) {
        const v = d[FIELDS[f]];
        this.data[o + col(a, f)] = v === null || v === undefined ? NaN : v * SCALE[f];
      }
    }
    this.head = (this.head + 1) % this.cap;
    this.n = Math.min(this.n + 1, this.cap);
  }
  at(i, c) {  // i: 0 = oldest
    return this.data[((this.head - this.n + i + this.cap) % this.cap) * NCOL + c];
  }
  get last() {
    return this.n ? this.at(this.n - 1, 0) : NaN;
  }
  // Index of the first sample with t >= t0 (binary search; times increase).
  lower(t0) {
    let lo = 0, hi = this.n;
    while (lo < hi) {
      const mid = (lo + hi) >> 1;
      if (this.at(mid, 0) < t0) lo = mid + 1;
      else hi = mid;
    }
    return lo;
  }
  // A copy of [t0, t1] as rows (arrays of NCOL numbers).
  slice(t0, t1) {
    const rows = [];
    for (let i = this.lower(t0); i < this.n && this.at(i, 0) <= t1; ++i) {
      const r = new Array(NCOL);
      for (let c = 0; c < NCOL; ++c) r[c] = this.at(i, c);
      rows.push(r);
    }
    return rows;
  }
}

export function csv(rows) {
  const head = ["t_s"];
  const units = ["mm", "mm_s", "Nm", "Nm", "um"];
  for (let a = 1; a <= 3; ++a) FIELDS.forEach((f, k) => head.push(`${f}${a}_${units[k]}`));
  const lines = [head.join(",")];
  for (const r of rows) lines.push(r.map((v, c) => (Number.isNaN(v) ? "" : c === 0 ? v.toFixed(4) : v.toPrecision(7))).join(","));
  return lines.join("\n") + "\n";
}

// Round grid values (1, 2, 5 × 10^k apart) over [lo, hi], and the decimals they need.
function ticks(lo, hi) {
  const raw = (hi - lo) / 4, p = 10 ** Math.floor(Math.log10(raw)), m = raw / p;
  const step = (m < 1.5 ? 1 : m < 3 ? 2 : m < 7 ? 5 : 10) * p;
  const out = [];
  for (let v = Math.ceil(lo / step) * step; v <= hi; v += step) out.push(Math.abs(v) < step * 1e-6 ? 0 : v);
  return [out, Math.max(0, -Math.floor(Math.log10(step) + 1e-9))];
}

// Draws rows (or the ring's window) into one plot's canvas.
function drawPlot(canvas, plot, get, n, t0, t1) {
  const [g, w, h] = fit(canvas);
  let lo = Infinity, hi = -Infinity;
  const stride = Math.max(1, Math.ceil(n / w));  // about one sample per pixel column
  for (let i = 0; i < n; i += stride)
    for (const [f] of plot.cols)
      for (let a = 0; a < 3; ++a) {
        const v = get(i, col(a, f));
        if (v < lo) lo = v;
        if (v > hi) hi = v;
      }
  if (!(hi >= lo)) lo = -1, hi = 1;
  if (hi - lo < 1e-9) lo -= 0.5, hi += 0.5;
  const pad = (hi - lo) * 0.08;
  lo -= pad, hi += pad;
  const X = (t) => 44 + ((t - t0) / (t1 - t0)) * (w - 50);
  const Y = (v) => h - 14 - ((v - lo) / (hi - lo)) * (h - 30);
  g.font = "11px sans-serif";
  g.fillStyle = "#9aa4b2";
  g.strokeStyle = "#2b3442";
  g.lineWidth = 1;
  const [vs, digits] = ticks(lo, hi);
  for (const v of vs) {
    const y = Y(v);
    g.beginPath(), g.moveTo(44, y), g.lineTo(w - 6, y), g.stroke();
    g.fillText(v.toFixed(digits), 2, y + 4);
  }
  g.fillText(plot.title, 48, 11);
  for (const [f, style] of plot.cols)
    for (let a = 0; a < 3; ++a) {
      g.strokeStyle = COLOURS[a];
      g.lineWidth = style ? 1 : 1.6;
      g.setLineDash(style ? [5, 4] : []);
      g.beginPath();
      let pen = false;
      for (let i = 0; i < n; i += stride) {
        const v = get(i, col(a, f));
        if (Number.isNaN(v)) { pen = false; continue; }
        const x = X(get(i, 0)), y = Y(v);
        if (pen) g.lineTo(x, y);
        else g.moveTo(x, y), (pen = true);
      }
      g.stroke();
    }
  g.setLineDash([]);
}

export class Scope {
  constructor(canvases) {
    this.canvases = canvases;
    this.ring = new Ring();
    this.window = 10;     // [s] shown
    this.paused = false;
    this.end = NaN;       // paused: the time shown last
    this.frames = 0;
  }
  push(m) {
    this.ring.push(m);
  }
  setPaused(p) {
    this.paused = p;
    this.end = this.ring.last;
  }
  shown() {
    const t1 = this.paused ? this.end : this.ring.last;
    return [t1 - this.window, t1];
  }
  draw() {
    const [t0, t1] = this.shown();
    const i0 = this.ring.lower(t0);
    let n = this.ring.n - i0;
    if (this.paused) n = this.ring.lower(t1 + 1e-9) - i0;
    const get = (i, c) => this.ring.at(i0 + i, c);
    PLOTS.forEach((p, k) => drawPlot(this.canvases[k], p, get, Math.max(0, n), t0, Number.isFinite(t1) ? t1 : t0 + 1));
    ++this.frames;
  }
  csvShown() {
    const [t0, t1] = this.shown();
    return csv(this.ring.slice(t0, t1));
  }
}

// A fault's capture: ±2 s of samples around it, taken once 2 s have passed.
export class Capture {
  constructor(fault, canvas) {
    this.fault = fault;
    this.canvas = canvas;
    this.rows = null;
  }
  ready() {
    return this.rows !== null;
  }
  // Takes the rows once the ring holds 2 s past the fault (or `force`: what is there).
  take(ring, force = false) {
    if (this.rows || !(ring.last >= this.fault.t + 2 || force)) return false;
    this.rows = ring.slice(this.fault.t - 2, this.fault.t + 2);
    return true;
  }
  draw() {
    const r = this.rows || [];
    const t0 = this.fault.t - 2, t1 = this.fault.t + 2;
    drawPlot(this.canvas, { title: "torque [N·m] ±2 s around the fault (dashed: model)", cols: [[2], [3, "dash"]] },
             (i, c) => r[i][c], r.length, t0, t1);
    const g = this.canvas.getContext("2d"), w = this.canvas.clientWidth, x = 44 + 0.5 * (w - 50);
    g.strokeStyle = "#ff4d4f";
    g.setLineDash([2, 3]);
    g.beginPath(), g.moveTo(x, 14), g.lineTo(x, this.canvas.clientHeight - 14), g.stroke();
    g.setLineDash([]);
  }
}
