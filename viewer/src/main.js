// The page of `huauv view` (docs/viewer.md): a 3-D replay of eval files, the success map of
// grid files and the curves of training logs. State for tests: window.huauvView.
import * as THREE from "three";
import { decodeData, row } from "./decode.js";
import * as G from "./geometry.js";
import { drawCurves } from "./curves.js";
import { layout } from "./layout.js";
import { V, buildMarkers, buildTank, buildVehicle, clearLayer, initThree, layer, setWaterTime } from "./scene.js";

const t0 = performance.now();
const $ = (id) => document.getElementById(id);
const el = (tag, attrs = {}, text = "") => {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs)) e.setAttribute(k, v);
  if (text) e.textContent = text;
  return e;
};
const fmt = (x, d = 1) => (x === null || x === undefined || Number.isNaN(x) ? "-" : Number(x).toFixed(d));

const api = { ready: false, error: null };
window.huauvView = api;

// ---------------------------------------------------------------- state
const S = {
  data: null, fileIdx: 0, file: null,
  trial: 0,          // index into the file's trial rows (/eval or the grid pair's /trials)
  step: 0,           // step number in the file (0 = reset state)
  frac: 0,           // fractional step while playing
  playing: false, speed: 4, filter: "all", overlay: true, follow: false, showBeams: true, bigVehicle: true,
  direction: 0, pair: -1, trialRows: [],
  gridIdx: -1,       // the grid file whose map is shown (also while a pair of it is replayed)
};

// The grid file of the map: the current file, or the grid whose pair is being replayed.
function gridFile() {
  const f = S.file;
  return f.kind === "grid" ? f : f.gridIdx !== undefined ? S.data.files[f.gridIdx] : null;
}

function filterOk(outcome) {
  return S.filter === "all" || ["arrived", "collision", "time-out"][outcome] === S.filter;
}

// The trajectory run [start, count] of trial index `i` of the current eval file, or null.
function runOf(f, i) {
  const tr = f.trajectory;
  if (!tr) return null;
  const id = f.eval.trial[i];
  return f.runByTrial.get(id) ?? null;
}

function selectFile(i) {
  S.fileIdx = i;
  const f = S.data.files[i];
  S.file = f;
  S.trial = 0; S.step = 0; S.frac = 0; S.playing = false; S.pair = -1;
  S.gridIdx = f.kind === "grid" ? i : -1;
  $("file").value = String(i);
  $("curves").style.display = f.kind === "train" ? "block" : "none";
  V.renderer.domElement.style.display = f.kind === "train" ? "none" : "block";
  $("direction").style.display = f.kind === "grid" ? "" : "none";
  $("hud").style.display = f.kind === "train" ? "none" : "";
  $("bar").style.visibility = f.kind === "train" ? "hidden" : "visible";
  if (f.kind === "train") { clearLayer("paths"); clearLayer("cells"); renderInfo(); showCurves(); renderList(); return; }
  buildTank(f.scene);
  buildVehicle(f.scene, S.bigVehicle);
  S.beamObjs = V.beamObjs;
  const hw = f.scene.tank_half_width;
  V.camera.position.set(1.25 * hw, -2.55 * hw, 1.75 * hw);
  V.controls.target.set(0, 0, -0.3);
  V.controls.update();
  if (f.kind === "eval") {
    buildMarkers(f.scene.start, f.scene.target, f.scene);
    clearLayer("cells");
    buildPaths();
    selectTrial(0);
  } else {
    clearLayer("paths");
    buildGrid(f);
    selectPair(-1);
  }
  renderInfo();
}

// Every trial's path (dim, when "all trials" is on and its outcome passes the filter), and the
// selected trial's: its whole path and, brighter, the part flown up to the current step.
function buildPaths() {
  const f = S.file;
  const g = clearLayer("paths");
  S.pathObjs = [];
  if (!f.trajectory) return;
  const tr = f.trajectory;
  const n = f.eval.trial.length;
  for (let i = 0; i < n; i++) {
    const run = runOf(f, i);
    if (!run) { S.pathObjs.push(null); continue; }
    const [start, count] = run;
    const geo = new THREE.BufferGeometry();
    geo.setAttribute("position", new THREE.BufferAttribute(tr.position.subarray(3 * start, 3 * (start + count)), 3));
    geo.setAttribute("color", new THREE.BufferAttribute(G.mediumColours(tr.medium, start, count, 0.45), 3));
    const line = new THREE.Line(geo, new THREE.LineBasicMaterial({ vertexColors: true, transparent: true, opacity: 0.55 }));
    line.userData.trial = i;
    g.add(line);
    S.pathObjs.push(line);
  }
  const cur = new THREE.Line(new THREE.BufferGeometry(), new THREE.LineBasicMaterial({ vertexColors: true }));
  cur.name = "current";
  cur.frustumCulled = false;
  g.add(cur);
  S.curPath = cur;
}

function updatePathVisibility() {
  const f = S.file;
  if (!S.pathObjs || f.kind !== "eval") return;
  S.pathObjs.forEach((l, i) => { if (l) l.visible = S.overlay && filterOk(f.eval.outcome[i]) && i !== S.trial; });
}

function selectTrial(i) {
  const f = S.file;
  S.trial = i; S.step = 0; S.frac = 0;
  if (f.kind === "eval") {
    const run = runOf(f, i);
    if (run && S.curPath) {
      const [start, count] = run;
      const tr = f.trajectory;
      const geo = new THREE.BufferGeometry();
      geo.setAttribute("position", new THREE.BufferAttribute(tr.position.subarray(3 * start, 3 * (start + count)), 3));
      geo.setAttribute("color", new THREE.BufferAttribute(G.mediumColours(tr.medium, start, count, 1), 3));
      S.curPath.geometry.dispose();
      S.curPath.geometry = geo;
      S.curPath.visible = true;
    } else if (S.curPath) S.curPath.visible = false;
    updatePathVisibility();
  }
  const steps = maxStep();
  $("slider").max = String(steps);
  renderList();
  setStep(0);
}

function maxStep() {
  const f = S.file;
  if (f.kind === "eval") return f.eval.steps[S.trial] ?? 0;
  return 0;
}

// Puts the vehicle, the beams, the surface and the HUD at step k (fractional while playing).
function setStep(k) {
  const f = S.file;
  const maxk = maxStep();
  k = Math.max(0, Math.min(maxk, k));
  S.step = Math.floor(k);
  S.frac = k;
  $("slider").value = String(S.step);
  const run = f.kind === "eval" ? runOf(f, S.trial) : null;
  let hud = "";
  if (!run) {
    const p = f.kind === "grid" && S.pair >= 0 ? row(f.grid.pairs.start, S.pair) : f.scene.start;
    V.vehicle.position.set(p[0], p[1], p[2]);
    V.vehicle.quaternion.setFromAxisAngle(new THREE.Vector3(0, 0, 1), f.scene.start_yaw || 0);
    S.vehicleRow = -1;
    S.beamObjs.lines.visible = S.beamObjs.pts.visible = false;
    hud = f.kind === "eval" ? "no trajectories in this file\n(written with --no-trajectories):\noutcomes only" : "";
  } else {
    const tr = f.trajectory;
    const [start, count] = run;
    const r = G.rowAtStep(tr.step, start, count, S.step);
    S.vehicleRow = r;
    const P = tr.position, Q = tr.orientation;
    let px = P[3 * r], py = P[3 * r + 1], pz = P[3 * r + 2];
    const q = new THREE.Quaternion(Q[4 * r + 1], Q[4 * r + 2], Q[4 * r + 3], Q[4 * r]);
    // between two rows while playing: interpolated, so that playback is smooth
    const r2 = Math.min(r + 1, start + count - 1);
    if (S.playing && r2 > r && k > tr.step[r]) {
      const a = (k - tr.step[r]) / (tr.step[r2] - tr.step[r]);
      px += a * (P[3 * r2] - px); py += a * (P[3 * r2 + 1] - py); pz += a * (P[3 * r2 + 2] - pz);
      q.slerp(new THREE.Quaternion(Q[4 * r2 + 1], Q[4 * r2 + 2], Q[4 * r2 + 3], Q[4 * r2]), a);
    }
    const before = V.vehicle.position.clone();
    V.vehicle.position.set(px, py, pz);
    V.vehicle.quaternion.copy(q);
    if (S.follow) {
      const d = V.vehicle.position.clone().sub(before);
      V.camera.position.add(d);
      V.controls.target.add(d);
    }
    updateBeams(f, r);
    setWaterTime(tr.time[r]);
    S.curPath.geometry.setDrawRange(0, r - start + 1);
    const med = tr.medium[r] ? "water" : "air";
    hud = `trial ${f.eval.trial[S.trial]}  step ${tr.step[r]} / ${f.eval.steps[S.trial]}   t ${fmt(tr.time[r], 1)} s\n` +
      `x ${fmt(P[3 * r], 2)}  y ${fmt(P[3 * r + 1], 2)}  z ${fmt(P[3 * r + 2], 2)} m   ${med}\n` +
      `distance to target ${fmt(tr.distance[r], 2)} m` + (tr.reward ? `   reward ${fmt(tr.reward[r], 2)}` : "") +
      (tr.linear_velocity ? `\nspeed ${fmt(Math.hypot(tr.linear_velocity[3 * r], tr.linear_velocity[3 * r + 1], tr.linear_velocity[3 * r + 2]), 2)} m/s` : "") +
      `   min range ${fmt(Math.min(...row(tr.ranges, r)), 2)} m`;
    if (tr.step[r] === f.eval.steps[S.trial]) hud += `\nend: ${G.outcomeText(f.eval.outcome[S.trial], f.eval.collision_cause[S.trial])}`;
  }
  $("hud").textContent = hud;
  $("steplabel").textContent = f.kind === "eval" ? `step ${S.step} / ${maxk}` : "";
  $("play").innerHTML = S.playing ? "&#10074;&#10074;" : "&#9654;";
}

function updateBeams(f, r) {
  const tr = f.trajectory;
  const sc = f.scene;
  const { lines, pts } = S.beamObjs;
  const pos = row(tr.position, r), quat = row(tr.orientation, r), ranges = row(tr.ranges, r);
  const rangeMax = tr.medium[r] ? sc.sensor.range_max_water : sc.sensor.range_max;
  const rays = G.beamRays(pos, quat, ranges, sc.sensor, rangeMax);
  const lp = lines.geometry.attributes.position.array, lc = lines.geometry.attributes.color.array;
  const pp = pts.geometry.attributes.position.array;
  let nh = 0;
  rays.forEach((b, i) => {
    lp.set(b.origin, 6 * i); lp.set(b.end, 6 * i + 3);
    const c = b.hit ? [1, 0.88, 0.4] : [0.35, 0.4, 0.5];
    lc.set(c, 6 * i); lc.set(c, 6 * i + 3);
    if (b.hit) { pp.set(b.end, 3 * nh); nh++; }
  });
  lines.geometry.attributes.position.needsUpdate = true;
  lines.geometry.attributes.color.needsUpdate = true;
  pts.geometry.attributes.position.needsUpdate = true;
  pts.geometry.setDrawRange(0, nh);
  lines.visible = pts.visible = S.showBeams;
  S.beamHits = nh;
}

// ---------------------------------------------------------------- grid files
function buildGrid(f) {
  const g = clearLayer("cells");
  const P = f.grid.pairs;
  const n = P.pair.length;
  const dirs = f.grid.directions.split(",").filter(Boolean);
  const sel = $("direction");
  sel.innerHTML = dirs.map((d, i) => `<option value="${i}">${d.replace("_", " → ")}</option>`).join("");
  S.direction = Math.max(0, [...new Set(P.direction)].sort()[0] ?? 0);
  sel.value = String(dirs.indexOf(["air_water", "water_air"][S.direction]));
  const size = (f.grid.spacing > 0 ? f.grid.spacing : 1) * 0.86;
  S.cellObjs = [];
  for (let i = 0; i < n; i++) {
    const [cx, cy] = row(P.cell, i);
    // the cell sits at the z of the pair's end that the grid varies
    const s = row(P.start, i), t = row(P.target, i);
    const end = Math.hypot(s[0] - cx, s[1] - cy) < Math.hypot(t[0] - cx, t[1] - cy) ? s : t;
    const c = G.successColour(P.success_fraction[i]);
    const m = new THREE.Mesh(new THREE.PlaneGeometry(size, size),
      new THREE.MeshBasicMaterial({ color: new THREE.Color(c[0], c[1], c[2]), transparent: true, opacity: 0.85, side: THREE.DoubleSide }));
    m.position.set(cx, cy, end[2]);
    m.userData.pair = i;
    g.add(m);
    S.cellObjs.push(m);
  }
  updateCells();
}

function updateCells() {
  const P = gridFile().grid.pairs;
  const replaying = S.file.kind === "eval";
  S.cellObjs.forEach((m, i) => {
    m.visible = P.direction[i] === S.direction;
    m.scale.setScalar(i === S.pair ? 1.12 : 1);
    // dimmer under a replay, so that the flights show through; still clickable
    m.material.opacity = replaying && i !== S.pair ? 0.3 : 0.85;
  });
}

// A click on cell i: with the grid's flights embedded (huauv view flew its pairs again), the
// cell's trials are replayed as an eval file's; otherwise they are listed with the command that
// flies them. i = -1: back to the map.
function selectPair(i) {
  const f = gridFile();
  if (i >= 0 && f.grid.replay) { showPair(i); return; }
  if (S.file !== f) { S.file = f; S.playing = false; clearLayer("paths"); }
  S.pair = i;
  const P = f.grid.pairs, T = f.grid.trials;
  S.trialRows = [];
  if (i >= 0) {
    for (let k = 0; k < T.pair.length; k++) if (T.pair[k] === P.pair[i]) S.trialRows.push(k);
    buildMarkers(row(P.start, i), row(P.target, i), f.scene);
  } else {
    clearLayer("markers");
  }
  updateCells();
  S.trial = 0;
  renderList();
  renderInfo();
  setStep(0);
}

// An eval file given beside the grid that flew exactly this pair with the same seeds replays
// its trials; otherwise the page gives the command that flies them.
function matchingEval(i) {
  const f = gridFile(), P = f.grid.pairs;
  const s = row(P.start, i), t = row(P.target, i);
  const near = (a, b) => a.every((x, k) => Math.abs(x - b[k]) < 1e-9);
  return S.data.files.findIndex((e) => e.kind === "eval" && e.trajectory && e.seed === f.seed && e.method === f.method &&
    near(e.scene.start, s) && near(e.scene.target, t));
}

// Pair i of the grid as an eval file: its /trials rows (the grid's own outcomes and times) and
// their flights, which huauv view flew again and checked against them (lib/view/grid_replay.hpp).
function pairFile(g, i) {
  const P = g.grid.pairs, T = g.grid.trials, R = g.grid.replay;
  if (!g.replayRuns) g.replayRuns = new Map(R.runs.map(([k, s, n]) => [k, [s, n]]));
  const rows = [];
  for (let k = 0; k < T.pair.length; k++) if (T.pair[k] === P.pair[i]) rows.push(k);
  const ev = {};
  for (const c of ["trial", "success", "outcome", "collision_cause", "t_air", "t_under", "steps", "final_distance"])
    ev[c] = rows.map((k) => T[c][k]);
  return {
    ...g, kind: "eval", name: `${g.name} pair ${P.pair[i]}`, gridIdx: S.data.files.indexOf(g), gridPair: i, trialRowsOf: rows,
    scene: { ...g.scene, start: row(P.start, i), target: row(P.target, i), test: "" },
    eval: ev, trajectory: R, runByTrial: new Map(rows.map((k, j) => [ev.trial[j], g.replayRuns.get(k)])),
  };
}

function showPair(i) {
  const g = gridFile();
  const f = pairFile(g, i);
  S.file = f; S.pair = i; S.trialRows = f.trialRowsOf; S.playing = false;
  buildMarkers(f.scene.start, f.scene.target, f.scene);
  buildPaths();
  updateCells();
  selectTrial(0);
  renderInfo();
}

// ---------------------------------------------------------------- side panel
function renderInfo() {
  const f = S.file;
  const info = $("info");
  info.innerHTML = "";
  const add = (text, cls) => info.appendChild(el("div", cls ? { class: cls } : {}, text));
  add(`${f.name}: ${f.kind}, ${f.method}, ${f.scenario}${f.scene.test ? ", test " + f.scene.test : ""}, seed ${f.seed}`);
  if (!f.complete) add("incomplete run (complete = 0): what it wrote before it stopped", "note");
  if (f.gridIdx !== undefined) {
    const g = S.data.files[f.gridIdx], P = g.grid.pairs, i = f.gridPair;
    const s = row(P.start, i), t = row(P.target, i);
    add(`pair ${P.pair[i]}: ${P.successes[i]} / ${P.trials[i]} arrived\nstart ${s.map((x) => fmt(x, 2)).join(", ")}  target ${t.map((x) => fmt(x, 2)).join(", ")}`);
    add(`Replay: huauv view flew this grid's pairs again (its config, ${g.checkpoint ? "the policy " + g.checkpoint : "the Lee baseline"}, trial i with seed ${g.seed} + i); every trial's outcome and steps equal the grid file's. Click another cell for its trials.`, "note");
    const tr = f.trajectory;
    if (tr.stride > 1)
      add(`Decimated: every ${tr.stride}th step of each trial (and its last) is shown, ${tr.rows} of ${tr.rows_in_file} rows of the grid's flights (--max-rows ${S.data.max_rows}).`, "note");
    const b = el("button", {}, "back to the map");
    b.onclick = () => selectPair(-1);
    info.appendChild(b);
    add(`path colour: air orange, water blue`);
  } else if (f.kind === "eval") {
    const n = f.eval.trial.length;
    const ok = f.eval.success.reduce((a, b) => a + b, 0);
    add(`${n} trials, ${ok} arrived (${fmt((100 * ok) / Math.max(1, n), 1)} %)`);
    if (!f.trajectory) add("This file was written with --no-trajectories: no flights to replay, the outcomes only.", "note");
    else if (f.trajectory.stride > 1)
      add(`Decimated: every ${f.trajectory.stride}th step of each trial (and its last) is shown, ${f.trajectory.rows} of ${f.trajectory.rows_in_file} rows (--max-rows ${S.data.max_rows}).`, "note");
    add(`path colour: air orange, water blue`);
  } else if (f.kind === "grid") {
    const P = f.grid.pairs;
    add(`${P.pair.length} pairs (cells × directions), ${f.grid.trials_per_pair} trials each. Cell colour: success, red 0 → green 1. Click a cell${f.grid.replay ? " to replay its trials" : ""}.`);
    if (f.grid.replay) {
      add(`huauv view flew this grid's pairs again, from its config and ${f.checkpoint ? "policy " + f.checkpoint : "the Lee baseline"}: every trial's outcome and steps equal the file's.` +
        (f.grid.replay.stride > 1 ? ` Decimated: every ${f.grid.replay.stride}th step of each trial (and its last), ${f.grid.replay.rows} of ${f.grid.replay.rows_in_file} rows (--max-rows ${S.data.max_rows}).` : ""), "note");
    } else {
      add(`No replay of the cells: ${f.grid.replay_note}.`, "note");
    }
    if (S.pair >= 0) {
      const i = S.pair;
      const s = row(P.start, i), t = row(P.target, i);
      add(`pair ${P.pair[i]}: ${P.successes[i]} / ${P.trials[i]} arrived\nstart ${s.map((x) => fmt(x, 2)).join(", ")}  target ${t.map((x) => fmt(x, 2)).join(", ")}`);
      const m = matchingEval(i);
      if (m >= 0) {
        const b = el("button", {}, `replay these trials (${S.data.files[m].name})`);
        b.onclick = () => selectFile(m);
        info.appendChild(b);
      } else {
        const src = !f.checkpoint ? "" : f.checkpoint.endsWith(".policy") ? " --policy " + f.checkpoint : " --checkpoint " + f.checkpoint;
        add(`Grid files keep no trajectories, and this page has no flights of this one. To replay this pair:\nhuauv eval CONFIG${src} --start ${s.join(",")} --target ${t.join(",")} --trials ${f.grid.trials_per_pair} --seed ${f.seed} --out pair${P.pair[i]}.h5\nhuauv view ${f.name} pair${P.pair[i]}.h5`, "note");
      }
    }
  } else {
    const n = f.episodes.episode.length;
    add(`${n} episodes${f.episodes_requested > 0 ? " of " + f.episodes_requested : ""}`);
  }
}

function renderFilters() {
  const box = $("filters");
  box.innerHTML = "";
  const f = S.file;
  const outcomes = f.kind === "eval" ? f.eval.outcome : f.kind === "grid" ? S.trialRows.map((k) => f.grid.trials.outcome[k]) : [];
  for (const name of ["all", "arrived", "collision", "time-out"]) {
    const n = name === "all" ? outcomes.length : Array.from(outcomes).filter((o) => G.OUTCOMES[o] === name).length;
    const b = el("button", S.filter === name ? { class: "on" } : {}, `${name} ${n}`);
    b.onclick = () => { S.filter = name; renderList(); updatePathVisibility(); };
    box.appendChild(b);
  }
}

function renderList() {
  const f = S.file;
  renderFilters();
  const list = $("list");
  list.innerHTML = "";
  if (f.kind === "train") return;
  const tab = el("table");
  tab.innerHTML = "<thead><tr><th>trial</th><th>outcome</th><th>t_air s</th><th>t_under s</th><th>steps</th></tr></thead>";
  const body = el("tbody");
  const src = f.kind === "eval" ? f.eval : f.grid.trials;
  const rows = f.kind === "eval" ? Array.from(f.eval.trial, (_, i) => i) : S.trialRows;
  S.listed = 0;
  rows.forEach((k, i) => {
    if (!filterOk(src.outcome[k])) return;
    S.listed++;
    const tr = el("tr", i === S.trial && f.kind === "eval" ? { class: "sel" } : {});
    tr.innerHTML = `<td>${src.trial[k]}</td><td class="o${src.outcome[k]}">${G.outcomeText(src.outcome[k], src.collision_cause[k])}</td>` +
      `<td>${fmt(src.t_air[k])}</td><td>${fmt(src.t_under[k])}</td><td>${src.steps[k]}</td>`;
    if (f.kind === "eval") tr.onclick = () => selectTrial(i);
    body.appendChild(tr);
  });
  tab.appendChild(body);
  list.appendChild(tab);
  list.querySelector("tr.sel")?.scrollIntoView({ block: "nearest" });
}

function showCurves() {
  const c = $("curves");
  S.curves = drawCurves(c, S.file.episodes);
}

function legend() {
  $("legend").innerHTML =
    `<span class="sw" style="background:#ff9e1a"></span>air <span class="sw" style="background:#268cff"></span>water ` +
    `<span class="sw" style="background:#3fbf6f"></span>start <span class="sw" style="background:#ff3b3b"></span>target ` +
    `<span class="sw" style="background:#ffe066"></span>beam hits`;
}

// ---------------------------------------------------------------- controls and loop
function wire() {
  $("file").innerHTML = S.data.files.map((f, i) => `<option value="${i}">${f.name} (${f.kind})</option>`).join("");
  $("file").onchange = (e) => selectFile(Number(e.target.value));
  $("overlay").onchange = (e) => { S.overlay = e.target.checked; updatePathVisibility(); };
  $("follow").onchange = (e) => { S.follow = e.target.checked; if (S.follow) { V.controls.target.copy(V.vehicle.position); V.controls.update(); } };
  $("beams").onchange = (e) => { S.showBeams = e.target.checked; setStep(S.step); };
  $("big").onchange = (e) => { S.bigVehicle = e.target.checked; V.vehicle.scale.setScalar(S.bigVehicle ? 3 : 1); };
  $("direction").onchange = (e) => {
    const d = gridFile().grid.directions.split(",")[Number(e.target.value)];
    S.direction = d === "water_air" ? 1 : 0;
    selectPair(-1);
  };
  $("play").onclick = () => (S.playing ? pause() : play());
  $("back").onclick = () => { pause(); setStep(S.step - 1); };
  $("fwd").onclick = () => { pause(); setStep(S.step + 1); };
  $("speed").onchange = (e) => { S.speed = Number(e.target.value); };
  $("slider").oninput = (e) => { pause(); setStep(Number(e.target.value)); };
  window.addEventListener("keydown", (e) => {
    if (e.target.tagName === "SELECT" || e.target.tagName === "INPUT" || e.target.tagName === "BUTTON") return;
    if (e.key === " ") { e.preventDefault(); S.playing ? pause() : play(); }
    if (e.key === "," || e.key === "ArrowLeft") { pause(); setStep(S.step - 1); }
    if (e.key === "." || e.key === "ArrowRight") { pause(); setStep(S.step + 1); }
  });
  // A click (not a drag) on a grid cell selects its pair.
  let down = null;
  V.renderer.domElement.addEventListener("pointerdown", (e) => { down = [e.clientX, e.clientY]; });
  V.renderer.domElement.addEventListener("pointerup", (e) => {
    if (!down || Math.hypot(e.clientX - down[0], e.clientY - down[1]) > 4 || !gridFile()) return;
    const r = V.renderer.domElement.getBoundingClientRect();
    const ray = new THREE.Raycaster();
    ray.setFromCamera(new THREE.Vector2(((e.clientX - r.left) / r.width) * 2 - 1, -((e.clientY - r.top) / r.height) * 2 + 1), V.camera);
    const hit = ray.intersectObjects(S.cellObjs.filter((m) => m.visible))[0];
    if (hit) selectPair(hit.object.userData.pair);
  });
}

function play() {
  if (S.file.kind !== "eval" || !runOf(S.file, S.trial)) return;
  if (S.step >= maxStep()) setStep(0);
  S.playing = true;
  S.last = performance.now();
  setStep(S.frac);
}
function pause() {
  if (!S.playing) return;
  S.playing = false;
  setStep(S.step);
}

function frame(now) {
  if (S.playing) {
    const dt = (now - S.last) / 1000;
    S.last = now;
    const k = S.frac + (dt * S.speed) / S.file.scene.step_duration; // 1x: real time
    if (k >= maxStep()) { S.playing = false; setStep(maxStep()); } else setStep(k);
  }
  if (S.file && S.file.kind !== "train") {
    if (!S.file.trajectory && V.water?.waves?.amplitude > 0) setWaterTime(now / 1000);
    V.controls.update();
    V.renderer.render(V.scene, V.camera);
  }
  requestAnimationFrame(frame);
}

// ---------------------------------------------------------------- test interface
function state() {
  const f = S.file;
  const st = { file: S.fileIdx, kind: f.kind, trial: S.trial, step: S.step, playing: S.playing, speed: S.speed, filter: S.filter };
  if (f.kind === "eval") {
    Object.assign(st, {
      trials: f.eval.trial.length, steps: f.eval.steps[S.trial], row: S.vehicleRow,
      trajectoryRows: f.trajectory ? f.trajectory.rows : 0, hasTrajectories: !!f.trajectory,
      stride: f.trajectory ? f.trajectory.stride : 1, listed: S.listed, beamHits: S.beamHits ?? 0,
      pathsVisible: (S.pathObjs || []).filter((l) => l && l.visible).length,
    });
  }
  st.cameraTarget = V.controls ? [V.controls.target.x, V.controls.target.y, V.controls.target.z] : null;
  st.waves = V.water?.waves?.amplitude ?? 0;
  st.surfaceTime = V.water?.t ?? null;
  st.vehicle = V.vehicle ? [V.vehicle.position.x, V.vehicle.position.y, V.vehicle.position.z] : null;
  st.quaternion = V.vehicle ? [V.vehicle.quaternion.w, V.vehicle.quaternion.x, V.vehicle.quaternion.y, V.vehicle.quaternion.z] : null;
  const g = gridFile();
  if (g) {
    const byDir = {};
    for (const d of g.grid.pairs.direction) byDir[d] = (byDir[d] || 0) + 1;
    Object.assign(st, {
      cellsBuilt: S.cellObjs.length, cellsVisible: S.cellObjs.filter((m) => m.visible).length,
      cellsByDirection: byDir, direction: S.direction, pair: S.pair, trialsListed: S.listed,
      replayFile: S.pair >= 0 ? matchingEval(S.pair) : -1,
      // the cell's trials replayed from the flights huauv view embedded (pairFile)
      replaying: f.gridIdx !== undefined, gridReplay: !!g.grid.replay, replayNote: g.grid.replay_note,
      gridTrialRows: f.trialRowsOf ?? null,
    });
  }
  if (f.kind === "train") Object.assign(st, S.curves);
  return st;
}

function project(p) {
  V.camera.updateMatrixWorld();
  const v = new THREE.Vector3(p[0], p[1], p[2]).project(V.camera);
  const r = V.renderer.domElement.getBoundingClientRect();
  return [r.left + ((v.x + 1) / 2) * r.width, r.top + ((1 - v.y) / 2) * r.height, v.z];
}

function expose() {
  Object.assign(api, {
    files: S.data.files.map((f) => ({ name: f.name, kind: f.kind, path: f.path })),
    state, project,
    selectFile, selectTrial, setStep: (k) => { pause(); setStep(k); }, play, pause,
    stepBy: (d) => { pause(); setStep(S.step + d); },
    setSpeed: (x) => { S.speed = x; },
    setFilter: (name) => { S.filter = name; renderList(); updatePathVisibility(); },
    setDirection: (d) => { S.direction = d; selectPair(-1); },
    selectPair, replayPair: () => { const m = matchingEval(S.pair); if (m >= 0) selectFile(m); },
    backToMap: () => selectPair(-1),
    setFollow: (on) => { $("follow").checked = on; $("follow").onchange({ target: { checked: on } }); },
    setLayer: (name, on) => { layer(name).visible = on; },
    // camera placement for screenshots: from `eye` looking at `at`
    lookAt: (eye, at) => { V.camera.position.set(...eye); V.controls.target.set(...at); V.controls.update(); },
    // the point of trial i's path at step k, from the embedded data
    pathPoint: (i, k) => {
      const run = runOf(S.file, i);
      const r = G.rowAtStep(S.file.trajectory.step, run[0], run[1], k);
      return row(S.file.trajectory.position, r);
    },
    cellCentre: (i) => { const m = S.cellObjs[i]; return [m.position.x, m.position.y, m.position.z]; },
    renderNow: () => { V.controls.update(); V.renderer.render(V.scene, V.camera); },
  });
}

function main() {
  const text = document.getElementById("huauv-data")?.textContent; // before layout() replaces the body
  layout();
  try {
    if (!text) throw new Error("no flight data in this page (no <script id=huauv-data>)");
    S.data = decodeData(text);
    for (const f of S.data.files) {
      if (f.kind === "eval" && f.trajectory) f.runByTrial = new Map(f.trajectory.runs.map(([t, s, n]) => [t, [s, n]]));
    }
    initThree(() => { if (S.file?.kind === "train") showCurves(); });
    wire();
    legend();
    selectFile(0);
    expose();
    api.openMs = performance.now() - t0;
    api.ready = true;
    requestAnimationFrame(frame);
  } catch (e) {
    api.error = String(e && e.stack ? e.stack : e);
    document.body.appendChild(el("pre", { class: "err" }, "huauv view: " + api.error));
    console.error(e);
  }
}

main();
