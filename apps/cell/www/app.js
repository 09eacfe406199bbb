// The operator page of `lindelta_ctrl serve`: a client of the same JSON-RPC
// methods and topics as any other (docs/serve.md), nothing private. It reads
// `status` five times a second, subscribes to state, motion (250 Hz), done
// and fault, and sends what the operator asks, showing every refusal.
import { Rpc } from "./rpc.js";
import { Scope, Capture, csv } from "./scope.js";
import { drawWorkspace, drawLatency, statusWords } from "./views.js";

const $ = (id) => document.getElementById(id);
// Text written only when it changed: each write costs a layout, at 20–60 Hz.
function setText(el, text) {
  const t = String(text);
  if (el.textContent !== t) el.textContent = t;
}
const token = new URLSearchParams(location.search).get("token");
const url = `${location.protocol === "https:" ? "wss" : "ws"}://${location.host}/rpc${token ? `?token=${encodeURIComponent(token)}` : ""}`;

// What each group state accepts (docs/serve.md, "Which methods each state accepts").
const ACCEPTS = {
  disabled: ["enable", "home", "override", "stop"],
  standby: ["disable", "move", "pick_place", "jog", "override", "stop"],
  moving: ["disable", "move", "pick_place", "jog", "override", "stop"],
  stopping: ["disable", "override", "stop"],
  homing: ["override", "stop"],
  error_stop: ["reset", "override"],
};
const WORDS = { enable: "enable", disable: "disable", home: "home", reset: "reset the fault", move: "queue a move",
  pick_place: "queue a pick & place", jog: "jog", override: "set the override", stop: "stop" };

// Everything the page knows, readable by tests and from the console as window.lindelta.
const page = { connected: false, state: "unknown", status: null, robot: null, session: null, motion: null,
  trail: [], faults: [], captures: [], done: [], picks: [], rates: { samples: 0, frames: 0 }, samples: 0, messages: [] };
window.lindelta = page;
const scope = new Scope([...document.querySelectorAll(".plot")]);
page.scope = scope;

const rpc = new Rpc(url, {
  open: onOpen,
  close: onClose,
  note: onNote,
});

async function onOpen() {
  page.connected = true;
  $("conn").textContent = "connected";
  $("conn").dataset.up = "true";
  $("banner").hidden = true;
  try {
    await rpc.call("subscribe", { topics: ["state", "motion", "done", "fault"], rate: 250 });
    page.session = await rpc.call("session");
    page.robot = await rpc.call("robot");
    apply(await rpc.call("status"));
    const lf = page.status && page.status.last_fault;
    if (lf && !page.faults.some((f) => f.t === lf.t)) addFault(lf, false);
  } catch (e) {
    say(`connecting: ${e.message}`, true);
  }
}

function onClose() {
  page.connected = false;
  jogEnd(false);
  $("conn").textContent = "not connected";
  $("conn").dataset.up = "false";
  $("banner").textContent = "Connection to the controller lost — reconnecting… (a jog stops by itself)";
  $("banner").hidden = false;
}

function onNote(topic, p) {
  if (topic === "motion") {
    scope.push(p);
    page.motion = p;
    ++page.samples;
    if (page.samples % 5 === 0 && p.platform) {
      page.trail.push(p.platform);
      if (page.trail.length > 100) page.trail.shift();
    }
  } else if (topic === "state") {
    page.state = p.state;
    renderState();
  } else if (topic === "done") {
    page.done.unshift(p);
    if (page.done.length > 50) page.done.pop();
    if (p.kind === "pick_place" && p.outcome === "reached") page.picks.push(p.t_end);
    renderDone();
    renderPicks();
  } else if (topic === "fault") {
    addFault(p, true);
  }
}

// ---- status ----

function apply(st) {
  page.status = st;
  page.state = st.state;
  renderState();
  renderDrives();
  renderJobs();
  const l = st.latency_us;
  if (l) {
    drawLatency($("latency"), l.hist);
    $("latency-text").textContent = `p50 ${l.p50} µs · p99 ${l.p99} µs · max ${l.max} µs · ${l.count} cycles (standby and moving, since start)`;
  }
  const slider = $("override");
  if (document.activeElement !== slider && ovPending === null && !ovTimer) {
    slider.value = Math.round(st.override * 100);
    $("override-value").textContent = `${slider.value} %`;
  }
}

setInterval(() => {
  if (rpc.open) rpc.call("status").then(apply, () => {});
}, 200);

function accepts(m) {
  return page.connected && (ACCEPTS[page.state] || []).includes(m);
}

function renderState() {
  const st = page.state, s = page.status;
  $("state").textContent = st.replace("_", " ");
  $("state").dataset.state = st;
  $("mode").textContent = s && s.mode ? `mode ${s.mode}` : "";
  const mine = page.session && s && s.holder === page.session.id;
  $("holder").textContent = !s ? "" : s.holder === null ? "control: nobody" : mine ? "control: this page" : `control: session ${s.holder}`;
  $("btn-control").textContent = mine ? "Release control" : "Take control";
  $("can-do").textContent = page.connected ? `In ${st.replace("_", " ")}: ${(ACCEPTS[st] || []).map((m) => WORDS[m]).join(", ")}.` : "";
  const incremental = s && s.drives.some((d) => d.homed !== null);
  $("btn-enable").disabled = !accepts("enable");
  $("btn-disable").disabled = !accepts("disable");
  $("btn-home").disabled = !accepts("home") || !incremental;
  $("btn-home").title = incremental ? "" : "every axis has an absolute encoder: nothing to home";
  $("btn-reset").disabled = !accepts("reset");
  $("btn-move").disabled = $("btn-pick").disabled = !accepts("move");
  for (const b of document.querySelectorAll(".jog-btn")) b.disabled = !accepts("jog");
  $("btn-control").disabled = !page.connected;
  if (st === "error_stop" && s && s.last_fault) {
    $("banner").textContent = `ERROR STOP — ${s.last_fault.text} — reset to go on`;
    $("banner").hidden = false;
  } else if (page.connected) {
    $("banner").hidden = true;
  }
}

// A number for the eye: "–" when there is none, no "-0.00".
const fmt = (v, k, digits = 2) => {
  if (v === null || v === undefined || Number.isNaN(v)) return "–";
  const t = (v * k).toFixed(digits);
  return Number(t) === 0 ? (0).toFixed(digits) : t;
};

function renderDrives() {
  const s = page.status;
  if (!s) return;
  const m = page.motion;
  const cells = (row) => document.querySelectorAll(`#drives tr[data-row="${row}"] td`);
  s.drives.forEach((d, i) => {
    setText(cells("node")[i], d.node);
    setText(cells("cia402")[i], d.cia402);
    const bits = cells("bits")[i], key = `${d.statusword}/${page.state === "homing"}`;
    if (bits.dataset.key !== key) {
      bits.dataset.key = key;
      bits.innerHTML = "";
      for (const w of statusWords(d.statusword, page.state === "homing")) {
        const b = document.createElement("span");
        b.className = /^[A-Z]/.test(w) ? "bit bad" : "bit";
        b.textContent = w;
        bits.append(b);
      }
      bits.title = `0x${d.statusword.toString(16).padStart(4, "0")}`;
    }
    setText(cells("homed")[i], d.homed === null ? "absolute encoder" : d.homed ? "yes" : "NO");
    setText(cells("position")[i], fmt(d.position, 1e3, 3));
    setText(cells("velocity")[i], fmt(d.velocity, 1e3, 1));
    setText(cells("torque")[i], fmt(d.torque, 1, 3));
    setText(cells("ferr")[i], m ? fmt(m.drives[i].following_error, 1e6, 1) : "–");
  });
  $("payload").textContent = fmt(s.payload, 1, 3);
}

function renderJobs() {
  const s = page.status, j = s && s.job;
  $("queue").textContent = s ? s.queue : 0;
  if (j) {
    const done = (j.part - 1 + j.progress) / j.parts;
    $("job-now").textContent = `job ${j.id}: ${j.kind.replace("_", " ")} to (${j.target.map((v) => (v * 1e3).toFixed(1)).join(", ")}) mm` +
      (j.parts > 1 ? `, part ${j.part} of ${j.parts}` : "") + `, ${Math.round(done * 100)} %`;
    $("job-progress").value = done;
  } else {
    $("job-now").textContent = "none under way";
    $("job-progress").value = 0;
  }
  renderPicks();
}

// Pick-and-places reached in the last minute of the controller's clock (the latest it told).
function renderPicks() {
  const now = Math.max(page.status ? page.status.t : 0, page.motion ? page.motion.t : 0);
  page.picks = page.picks.filter((t) => now - t <= 60);
  setText($("ppm"), page.picks.length);
}

function renderDone() {
  const ol = $("done");
  ol.innerHTML = "";
  for (const d of page.done.slice(0, 20)) {
    const li = document.createElement("li");
    li.textContent = `job ${d.id} ${d.kind.replace("_", " ")}: ${d.outcome}` +
      (d.error !== null ? `, ${(d.error * 1e6).toFixed(0)} µm from the target` : "") +
      (d.t_start !== null ? `, ${(d.t_end - d.t_start).toFixed(2)} s` : "");
    ol.append(li);
  }
  $("done-count").textContent = page.done.length;
}

// ---- faults and their captures ----

function addFault(f, live) {
  page.faults.unshift(f);
  const ul = $("faults");
  ul.querySelector(".none")?.remove();
  const li = document.createElement("li");
  li.className = "fault";
  const code = f.code ? `EMCY 0x${f.code.toString(16).padStart(4, "0")} · ` : "";
  li.innerHTML = `<b></b><div></div><div class="when"></div>`;
  li.children[0].textContent = `node ${f.node} · ${code}${f.cause}`;
  li.children[1].textContent = f.text;
  li.children[2].textContent = `t = ${f.t.toFixed(3)} s (controller clock), in ${f.state}` +
    (live ? `, seen ${new Date().toLocaleTimeString()}` : ", before this page opened");
  ul.prepend(li);
  if (!live) return;
  const box = document.createElement("div");
  box.className = "capture";
  box.innerHTML = `<div class="row"><b></b><button class="quiet csv">CSV</button><button class="quiet dismiss">Dismiss</button></div><canvas></canvas>`;
  box.querySelector("b").textContent = `capture: node ${f.node} ${f.cause} at t = ${f.t.toFixed(3)} s (±2 s)`;
  const cap = new Capture(f, box.querySelector("canvas"));
  cap.box = box;
  cap.seen = performance.now();
  box.querySelector(".dismiss").onclick = () => {
    box.remove();
    page.captures = page.captures.filter((c) => c !== cap);
  };
  box.querySelector(".csv").onclick = () => download(csv(cap.rows || []), `lindelta-fault-node${f.node}-${f.t.toFixed(3)}.csv`);
  $("captures").prepend(box);
  page.captures.push(cap);
}

function download(text, name) {
  const a = document.createElement("a");
  a.href = URL.createObjectURL(new Blob([text], { type: "text/csv" }));
  a.download = name;
  document.body.append(a);
  a.click();
  a.remove();
  setTimeout(() => URL.revokeObjectURL(a.href), 5000);
}

// ---- commands ----

function say(text, refused = false) {
  const m = $("message");
  m.textContent = text;
  m.classList.toggle("refused", refused);
  page.messages.push({ text, refused, at: performance.now() });
}

async function command(method, params = {}, label = method) {
  try {
    return await rpc.call(method, params);
  } catch (e) {
    const text = e.message.startsWith(`${method} refused`) ? e.message : `${label} refused: ${e.message}`;
    say(`${text}${e.code ? ` (code ${e.code})` : ""}`, true);
    throw e;
  }
}
const quietly = (p) => p.catch(() => {});

$("btn-stop").onclick = () => quietly(command("stop").then((r) => say(`stopped at (${r.at ? r.at.map((v) => (v * 1e3).toFixed(1)).join(", ") : "–"}) mm`)));
// Escape anywhere is STOP, as the button (a keyboard at the panel reaches it without aiming).
document.addEventListener("keydown", (ev) => {
  if (ev.key === "Escape") $("btn-stop").click();
});
$("btn-enable").onclick = () => quietly(command("enable").then(() => say("enabled: standby")));
$("btn-disable").onclick = () => quietly(command("disable").then(() => say("disabled: power off")));
$("btn-home").onclick = () => quietly(command("home").then(() => say("homed")));
$("btn-reset").onclick = () => quietly(command("reset").then(() => say("fault reset: disabled")));
$("btn-control").onclick = () => {
  const mine = page.session && page.status && page.status.holder === page.session.id;
  quietly(command("control", { take: !mine }, mine ? "release control" : "take control"));
};

function mm(id) {
  const v = Number($(id).value.replace(",", "."));
  if (!Number.isFinite(v)) throw { code: 0, message: `${$(id).getAttribute("aria-label") || id}: not a number` };
  return v / 1000;
}

$("move-form").onsubmit = (ev) => {
  ev.preventDefault();
  try {
    const to = [mm("move-x"), mm("move-y"), mm("move-z")];
    quietly(command("move", { to, profile: $("move-profile").value }).then((r) => say(`move queued: job ${r.id}, ${r.duration.toFixed(2)} s`)));
  } catch (e) {
    say(`move refused: ${e.message}`, true);
  }
};

$("pick-form").onsubmit = async (ev) => {
  ev.preventDefault();
  try {
    const pick = [mm("pick-x"), mm("pick-y"), mm("pick-z")], place = [mm("place-x"), mm("place-y"), mm("place-z")];
    const payload = Number($("pick-payload").value), n = Math.max(1, Math.min(100, Math.round(Number($("pick-count").value)) || 1));
    for (let k = 0; k < n; ++k) {
      const r = await command("pick_place", { pick, place, payload: Number.isFinite(payload) ? payload : 0, profile: $("move-profile").value });
      say(`pick & place queued: job ${r.id}, ${r.duration.toFixed(2)} s${n > 1 ? ` (${k + 1} of ${n})` : ""}`);
    }
  } catch (e) {
    if (e.code === 0) say(`pick & place refused: ${e.message}`, true);
  }
};

// Override: at most one call per 60 ms while the slider moves, the last value always sent.
let ovPending = null, ovTimer = null;
function sendOverride() {
  const f = ovPending;
  ovPending = null;
  if (f !== null) quietly(command("override", { factor: f }));
}
$("override").addEventListener("input", () => {
  $("override-value").textContent = `${$("override").value} %`;
  ovPending = Number($("override").value) / 100;
  if (ovTimer) return;
  sendOverride();
  ovTimer = setTimeout(function again() {
    ovTimer = null;
    if (ovPending !== null) {
      sendOverride();
      ovTimer = setTimeout(again, 60);
    }
  }, 60);
});

// Jog, press and hold: renewed every 50 ms (the controller's dead-man is
// 0.2 s); releasing, the pointer leaving, the page hidden or the connection
// lost stops it.
let jog = null;
function jogStart(el) {
  jogEnd(false);
  const v = [0, 0, 0];
  v[Number(el.dataset.axis)] = Number(el.dataset.dir) * Number($("jog-speed").value);
  const me = { el, timer: 0 };
  jog = me;
  el.classList.add("held");
  const send = () => rpc.call("jog", { velocity: v }).catch((e) => {
    if (jog !== me) return;
    say(`${e.message.startsWith("jog refused") ? "" : "jog refused: "}${e.message}${e.code ? ` (code ${e.code})` : ""}`, true);
    jogEnd(false);
  });
  send();
  me.timer = setInterval(send, 50);
}
function jogEnd(sendStop = true) {
  if (!jog) return;
  clearInterval(jog.timer);
  jog.el.classList.remove("held");
  jog = null;
  if (sendStop && rpc.open) rpc.call("jog", { velocity: [0, 0, 0] }).catch(() => {});
}
for (const b of document.querySelectorAll(".jog-btn")) {
  b.addEventListener("pointerdown", (ev) => {
    if (b.disabled) return;
    ev.preventDefault();
    b.setPointerCapture?.(ev.pointerId);
    jogStart(b);
  });
  for (const e of ["pointerup", "pointercancel", "lostpointercapture"]) b.addEventListener(e, () => jog && jog.el === b && jogEnd());
  b.addEventListener("keydown", (ev) => {
    if ((ev.key === " " || ev.key === "Enter") && !ev.repeat) ev.preventDefault(), jogStart(b);
  });
  b.addEventListener("keyup", () => jog && jog.el === b && jogEnd());
  b.addEventListener("contextmenu", (ev) => ev.preventDefault());
}
window.addEventListener("blur", () => jogEnd());
// Leaving the page closes its connection at once (its control and any jog
// end with it), also when the browser keeps the page in its back-forward cache.
window.addEventListener("pagehide", () => {
  jogEnd();
  rpc.close();
});
window.addEventListener("pageshow", (ev) => ev.persisted && rpc.connect());
document.addEventListener("visibilitychange", () => document.hidden && jogEnd());

// ---- scope controls ----

$("btn-pause").onclick = () => {
  scope.setPaused(!scope.paused);
  $("btn-pause").textContent = scope.paused ? "Run" : "Pause";
};
$("scope-window").onchange = () => (scope.window = Number($("scope-window").value));
$("btn-export").onclick = () => download(scope.csvShown(), `lindelta-scope-${Date.now()}.csv`);

// ---- drawing, once per display frame ----

let second = performance.now(), samples0 = 0, frames0 = 0;
function frame(now) {
  const t0 = performance.now();
  scope.draw();
  page.drawMs = 0.9 * (page.drawMs || 0) + 0.1 * (performance.now() - t0);  // the scope's cost per frame, smoothed
  const m = page.motion;
  if (m && m.platform && scope.frames % 3 === 0) {  // digits at 20 Hz: nobody reads them faster, and each costs a layout
    setText($("pos-x"), fmt(m.platform[0], 1e3, 2));
    setText($("pos-y"), fmt(m.platform[1], 1e3, 2));
    setText($("pos-z"), fmt(m.platform[2], 1e3, 2));
  }
  if (scope.frames % 4 === 0) {
    const j = page.status && page.status.job;
    drawWorkspace($("view-top"), $("view-side"), page.robot,
                  { platform: m && m.platform, ref: m && m.ref && m.ref.every((v) => v !== null) ? m.ref : null, target: j && j.target, trail: page.trail });
  }
  for (const c of page.captures)
    if (c.take(scope.ring, now - c.seen > 3000)) c.draw();
  if (now - second >= 1000) {
    page.rates = { samples: ((page.samples - samples0) * 1000) / (now - second), frames: ((scope.frames - frames0) * 1000) / (now - second) };
    (second = now), (samples0 = page.samples), (frames0 = scope.frames);
    setText($("scope-rate"), `${page.rates.samples.toFixed(0)} samples/s, ${page.rates.frames.toFixed(0)} frames/s`);
  }
  requestAnimationFrame(frame);
}
requestAnimationFrame(frame);
