// `huauv view` in a real browser (docs/viewer.md): real eval, grid and training files written
// by huauv, their pages opened in Debian's headless Chromium (WebGL through SwiftShader) with
// puppeteer-core, and compared with the files' own datasets, read by h5py (h5_facts.py).
//   node view_check.mjs HUAUV_BIN WORK_DIR [--screenshot PNG] [--big]
// --big instead times a page of 100 trials x 500 steps and checks decimation (docs/viewer.md's
// figures; its own CTest, so that the two run side by side).
import { spawnSync } from "node:child_process";
import { mkdirSync, rmSync, writeFileSync, readFileSync, existsSync, statSync, mkdtempSync, copyFileSync, readdirSync } from "node:fs";
import { dirname, join, resolve } from "node:path";
import { fileURLToPath } from "node:url";
import assert from "node:assert/strict";

const here = dirname(fileURLToPath(import.meta.url));
const root = resolve(here, "../..");
const ppPath = join(root, "viewer/node_modules/puppeteer-core/lib/esm/puppeteer/puppeteer-core.js");
if (!existsSync(ppPath)) { console.error("view_check: no viewer/node_modules/puppeteer-core: run scripts/install_deps.sh (npm ci in viewer/)"); process.exit(1); }
const puppeteer = (await import(ppPath)).default;

const [binArg, work, ...rest] = process.argv.slice(2);
const bin = binArg && resolve(binArg);
if (!binArg || !work) { console.error("usage: view_check.mjs HUAUV_BIN WORK_DIR [--screenshot PNG] [--big]"); process.exit(2); }
const shotOut = rest.includes("--screenshot") ? rest[rest.indexOf("--screenshot") + 1] : null;
const big = rest.includes("--big");
const chromium = process.env.CHROMIUM || "/usr/bin/chromium";
if (!existsSync(chromium)) { console.error(`view_check: no ${chromium} (apt-get install chromium; scripts/install_deps.sh does)`); process.exit(1); }
rmSync(work, { recursive: true, force: true });
mkdirSync(work, { recursive: true });
const W = (f) => join(work, f);
const t00 = Date.now();
const log = (...a) => console.log(`[${((Date.now() - t00) / 1000).toFixed(1)} s]`, ...a);

function run(args, { expect = 0 } = {}) {
  const r = spawnSync(bin, args, { encoding: "utf8", cwd: work });
  if (expect !== null && r.status !== expect)
    throw new Error(`huauv ${args.join(" ")}: exit ${r.status}, expected ${expect}\n${r.stdout}\n${r.stderr}`);
  return r;
}
// h5py's facts of several files in one python run: {name: [picks]} -> {name: facts}
function facts(files) {
  const spec = Object.fromEntries(Object.entries(files).map(([f, p]) => [W(f), p]));
  const r = spawnSync("/usr/bin/python3", [join(here, "h5_facts.py"), "--multi", JSON.stringify(spec)], { encoding: "utf8" });
  if (r.status !== 0) throw new Error(`h5_facts: ${r.stderr}`);
  const out = JSON.parse(r.stdout);
  return Object.fromEntries(Object.keys(files).map((f) => [f, out[W(f)]]));
}
function py(code) {
  const r = spawnSync("/usr/bin/python3", ["-c", code], { encoding: "utf8", cwd: work });
  if (r.status !== 0) throw new Error(`python: ${r.stderr}`);
}

// ---------------------------------------------------------------- the browser
function launch() {
  return puppeteer.launch({
    executablePath: chromium, headless: true, userDataDir: mkdtempSync(join(work, "chromium-")),
    args: ["--no-sandbox", "--use-angle=swiftshader", "--enable-unsafe-swiftshader", "--disable-background-networking",
           "--disable-component-update", "--disable-sync", "--no-first-run", "--disable-extensions"],
  });
}
// Opens a page and waits for it to be ready; counts its errors and any request off file://.
function opener(browser) {
  return async (file) => {
    const page = await browser.newPage();
    const errors = [];
    page.on("pageerror", (e) => errors.push(String(e)));
    page.on("console", (m) => { if (m.type() === "error") errors.push(m.text()); });
    page.on("request", (r) => { if (!r.url().startsWith("file:") && !r.url().startsWith("data:")) errors.push("network request " + r.url()); });
    await page.setViewport({ width: 1100, height: 640 });
    const t = Date.now();
    await page.goto("file://" + resolve(file));
    await page.waitForFunction(() => window.huauvView && (window.huauvView.ready || window.huauvView.error), { timeout: 60000 });
    const err = await page.evaluate(() => window.huauvView.error);
    assert.equal(err, null, `${file}: the page failed: ${err}`);
    return { page, errors, ms: Date.now() - t, inPage: await page.evaluate(() => window.huauvView.openMs) };
  };
}
const S = (page) => page.evaluate(() => window.huauvView.state());

// ---------------------------------------------------------------- --big: size and speed
async function bigCheck(open) {
  // 100 trials that all run to the 500-step limit: Lee at a target it never comes within
  // an arrival radius of 1 micrometre of, under the wind.
  run(["eval", "default", "--trials", "100", "--set", "task.arrival_radius=1e-6", "--out", "big.h5"]);
  const bf = facts({ "big.h5": ["0:6"] })["big.h5"];
  run(["view", "big.h5", "--out", "big.html"]);
  const b = await open(W("big.html"));
  const bs = await S(b.page);
  assert.equal(bs.trajectoryRows, bf.rows);
  assert.equal(bf.rows, 100 * 501, "not 100 trials of 500 steps");
  // "a few seconds" (the issue), with room for SwiftShader on a loaded 2-core machine
  assert.ok(b.ms < 15000, `the 100 x 500 page took ${b.ms} ms to open`);
  // decimated: 50 100 rows over --max-rows 10 000 keep every 6th step (ceil(50100 / 10000))
  // and each trial's last, 84 + 1 rows a trial; step 7 shows step 6
  run(["view", "big.h5", "--max-rows", "10000", "--out", "dec.html"]);
  const d6 = bf.positions["0:6"];
  const dp = await open(W("dec.html"));
  await dp.page.evaluate(() => window.huauvView.setStep(7));
  const ds = await S(dp.page);
  assert.equal(ds.stride, 6);
  assert.equal(ds.trajectoryRows, 100 * 85);
  d6.forEach((x, c) => assert.ok(Math.abs(ds.vehicle[c] - x) <= 4.8e-7, `decimated step 7: ${ds.vehicle} vs step 6 ${d6}`));
  assert.match(await dp.page.$eval("#info", (e) => e.textContent), /Decimated: every 6th step/);
  log(`big: ${bf.trials} trials, ${bf.rows} rows, ${(statSync(W("big.html")).size / 1e6).toFixed(2)} MB, open in ${b.ms} ms (script ${b.inPage.toFixed(0)} ms)`);
}
if (big) {
  const browser = await launch();
  let ok = true;
  try {
    await bigCheck(opener(browser));
  } catch (e) {
    ok = false;
    console.error(e);
  } finally {
    await browser.close();
  }
  if (!ok) process.exit(1);
  log("view_check --big: all passed");
  process.exit(0);
}

// ---------------------------------------------------------------- the files
log("writing files");
run(["eval", "default", "--trials", "4", "--seed", "0", "--out", "lee.h5"]);
run(["eval", "--policy", join(root, "models/ddpg_env1_s2.policy"), "--test", "water_air", "--trials", "3", "--seed", "1000", "--out", "ddpg.h5"]);
run(["eval", "default", "--trials", "3", "--no-trajectories", "--out", "nt.h5"]);
run(["eval", "default", "--trials", "1", "--set", "medium.waves={amplitude: 0.2, period: 3}", "--out", "waves.h5"]);
run(["eval", "default", "--grid", "{spacing: 3, trials: 1}", "--out", "grid.h5"]);
// an agent's grid (a shipped policy): 20 pairs of 2 trials, in a second
const policy = join(root, "models/ddpg_env1_s2.policy");
run(["eval", "--policy", policy, "--grid", "{spacing: 3.0}", "--trials", "2", "--seed", "1000", "--out", "agrid.h5"]);
run(["train", "quick", "--episodes", "4", "--set", "train.eval_every=2", "--out", "train_run"]);
log("files written");

// ---------------------------------------------------------------- bad input: exit 2, no page
writeFileSync(W("text.h5"), "not an HDF5 file\n");
const leeBytes = readFileSync(W("lee.h5"));
writeFileSync(W("truncated.h5"), leeBytes.subarray(0, Math.floor(leeBytes.length / 2)));
copyFileSync(W("lee.h5"), W("lacking.h5"));
py("import h5py, numpy\nwith h5py.File('lacking.h5','a') as f: del f['eval/outcome']\n" +
   "with h5py.File('foreign.h5','w') as f: f['x'] = numpy.arange(3)");
const bad = [
  ["text.h5", /text\.h5: not a readable HDF5 file/],
  ["truncated.h5", /truncated\.h5: not a readable HDF5 file \(not a huauv file, or truncated\)/],
  ["lacking.h5", /lacking\.h5: lacks the dataset \/eval\/outcome/],
  ["foreign.h5", /foreign\.h5: not a huauv file/],
  ["missing.h5", /missing\.h5: no such file/],
];
for (const [f, msg] of bad) {
  // a good file first: the bad one must still refuse the whole page
  const r = run(["view", "lee.h5", f, "--out", "bad.html"], { expect: 2 });
  assert.match(r.stderr, msg, `${f}: ${r.stderr}`);
  assert.ok(!existsSync(W("bad.html")), `${f}: a page was written`);
  assert.deepEqual(readdirSync(work).filter((x) => x.startsWith("bad.html")), [], `${f}: a temporary was left`);
}
log("bad inputs refused (exit 2, no page)");

// ---------------------------------------------------------------- the pages
const { "grid.h5": grid, "agrid.h5": agrid } = facts({ "grid.h5": [], "agrid.h5": [] });

run(["view", "lee.h5", "ddpg.h5", "nt.h5", "--out", "out/replay.html"]);
// The agent grid's first pair flown directly by `huauv eval`, trial i with seed S + i as in the
// grid: the page's replay of that cell must be these flights.
const a0 = agrid.pair0;
run(["eval", "--policy", policy, "--start", a0.start.join(","), "--target", a0.target.join(","), "--trials", String(agrid.trials_per_pair),
     "--seed", String(agrid.seed), "--out", "apair.h5"]);
const F = facts({ "lee.h5": ["0:0", "0:1", "1:7", "0:mid", "0:last"], "ddpg.h5": [], "nt.h5": [],
                  "train_run/train.h5": [], "waves.h5": ["0:10"], "apair.h5": ["0:0", "0:1", "0:mid", "0:last", "1:5", "1:mid", "1:last"] });
const [lee, ddpg, nt, train, waves, apair] = ["lee.h5", "ddpg.h5", "nt.h5", "train_run/train.h5", "waves.h5", "apair.h5"].map((f) => F[f]);
assert.deepEqual(apair.outcome, a0.outcome);
assert.deepEqual(apair.steps, a0.steps);
let vr = run(["view", "grid.h5", "--out", "grid.html"]);
assert.match(vr.stdout, /grid\.h5: grid, \d+ trials in \d+ pairs, flown again in [\d.]+ s for the replay/, vr.stdout);
vr = run(["view", "agrid.h5", "--out", "agrid.html"]);
assert.match(vr.stdout, /flown again in [\d.]+ s for the replay/, vr.stdout);
// Its policy moved away: no replay (stderr and the page say why), the map and the listing as
// before, and an eval of the pair given beside it is offered instead.
copyFileSync(W("agrid.h5"), W("moved.h5"));
py("import h5py\nwith h5py.File('moved.h5','a') as f: f.attrs['checkpoint'] = 'models/moved_away.policy'");
vr = run(["view", "moved.h5", "apair.h5", "--out", "moved.html"]);
assert.match(vr.stderr, /moved\.h5: its cells cannot be replayed: its policy source models\/moved_away\.policy \(the checkpoint attribute\) is not found/, vr.stderr);
// A trial that differs from the file's (here the file altered): no replay either.
copyFileSync(W("grid.h5"), W("altered.h5"));
py("import h5py\nwith h5py.File('altered.h5','a') as f:\n d = f['trials/steps']; a = d[...]; a.flat[-1] += 1; d[...] = a");
vr = run(["view", "altered.h5", "--out", "altered.html"]);
assert.match(vr.stderr, /altered\.h5: its cells cannot be replayed: pair \d+ trial 0 flown again: outcome \d, \d+ steps, .*; the file's: outcome \d, \d+ steps/, vr.stderr);
run(["view", "train_run/train.h5", "--out", "train.html"]);

const browser = await launch();
const open = opener(browser);
let failed = false;
try {
  // --- eval: counts, scrubbing, playback, filters
  const { page, errors, ms, inPage } = await open(W("out/replay.html"));
  log(`replay.html (${(statSync(W("out/replay.html")).size / 1e6).toFixed(2)} MB) open in ${ms} ms (script ${inPage.toFixed(0)} ms)`);
  let s = await S(page);
  assert.equal(s.kind, "eval");
  assert.equal(s.trials, lee.trials);
  assert.equal(s.trajectoryRows, lee.rows);
  assert.equal(s.stride, 1);
  for (let i = 0; i < lee.trials; i++) {
    await page.evaluate((i) => window.huauvView.selectTrial(i), i);
    s = await S(page);
    assert.equal(s.steps, lee.steps[i], `trial ${i} steps`);
  }
  // The file's float64 positions against the page's float32: within float32 rounding, half an
  // ulp, 2.4e-7 m below 4 m and 4.8e-7 m below 8 m (the tank is 4.9 m either side).
  for (const [key, want] of Object.entries(lee.positions)) {
    const [i, k] = key.split(":").map(Number);
    await page.evaluate((i, k) => { window.huauvView.selectTrial(i); window.huauvView.setStep(k); }, i, k);
    s = await S(page);
    assert.equal(s.step, k);
    want.forEach((x, c) => assert.ok(Math.abs(s.vehicle[c] - x) <= 4.8e-7, `trial ${i} step ${k}: ${s.vehicle} vs ${want}`));
    assert.equal(s.beamHits, lee.hits[key], `trial ${i} step ${k}: hit points`);
  }
  // follow: the camera's target moves with the vehicle
  await page.evaluate(() => { const h = window.huauvView; h.selectTrial(0); h.setStep(3); h.setFollow(true); h.setStep(40); });
  s = await S(page);
  s.vehicle.forEach((x, c) => assert.ok(Math.abs(s.cameraTarget[c] - x) < 1e-9, `follow: camera at ${s.cameraTarget}, vehicle ${s.vehicle}`));
  await page.evaluate(() => { window.huauvView.setFollow(false); window.huauvView.selectFile(0); });  // the camera back
  await page.evaluate(() => { window.huauvView.selectTrial(0); window.huauvView.setStep(5); window.huauvView.stepBy(1); });
  assert.equal((await S(page)).step, 6);
  await page.evaluate(() => window.huauvView.stepBy(-2));
  assert.equal((await S(page)).step, 4);
  await page.evaluate(() => window.huauvView.setStep(1e9));
  assert.equal((await S(page)).step, lee.steps[0]);
  await page.evaluate(() => { window.huauvView.setStep(0); window.huauvView.setSpeed(16); window.huauvView.play(); });
  await new Promise((r) => setTimeout(r, 1500));
  s = await S(page);
  await page.evaluate(() => window.huauvView.pause());
  assert.ok(s.step > 0, `playing did not advance (step ${s.step})`);
  const arrived = lee.outcome.filter((o) => o === 0).length;
  await page.evaluate(() => window.huauvView.setFilter("arrived"));
  assert.equal((await S(page)).listed, arrived);
  await page.evaluate(() => window.huauvView.setFilter("collision"));
  assert.equal((await S(page)).listed, lee.outcome.filter((o) => o === 1).length);
  await page.evaluate(() => window.huauvView.setFilter("all"));
  assert.equal((await S(page)).listed, lee.trials);
  // the second file, and the one without trajectories
  await page.evaluate(() => window.huauvView.selectFile(1));
  s = await S(page);
  assert.equal(s.trials, ddpg.trials);
  assert.equal(s.trajectoryRows, ddpg.rows);
  await page.evaluate(() => window.huauvView.selectFile(2));
  s = await S(page);
  assert.equal(s.hasTrajectories, false);
  assert.equal(s.listed, nt.trials);
  assert.match(await page.$eval("#info", (e) => e.textContent), /--no-trajectories/);
  log("eval pages: counts, positions, scrub, step, play, filters, --no-trajectories");

  // --- screenshot: drawn pixels where the target and a path project. The same view with the
  // paths and markers hidden must differ there (so it is the path and target that are drawn).
  await page.evaluate((mid) => { const h = window.huauvView; h.selectFile(0); h.selectTrial(0); h.setStep(mid); }, Math.floor(lee.steps[0] * 0.8));
  const pathAt = Math.floor(lee.steps[0] * 0.4);
  const pts = await page.evaluate((t, k) => {
    const h = window.huauvView;
    h.renderNow();
    return { target: h.project(t), path: h.project(h.pathPoint(0, k)) };
  }, lee.target, pathAt);
  const shotA = await page.screenshot({ encoding: "base64" });
  await page.evaluate(() => { const h = window.huauvView; h.setLayer("paths", false); h.setLayer("markers", false); h.renderNow(); });
  const shotB = await page.screenshot({ encoding: "base64" });
  await page.evaluate(() => { const h = window.huauvView; h.setLayer("paths", true); h.setLayer("markers", true); h.renderNow(); });
  const px = await page.evaluate(async (a, b, pts) => {
    const load = async (s) => {
      const img = new Image();
      img.src = "data:image/png;base64," + s;
      await img.decode();
      const c = document.createElement("canvas");
      c.width = img.width; c.height = img.height;
      const g = c.getContext("2d");
      g.drawImage(img, 0, 0);
      return g.getImageData(0, 0, c.width, c.height);
    };
    const A = await load(a), B = await load(b);
    const count = ([x, y], r) => {
      let n = 0, bg = 0;
      for (let dy = -r; dy <= r; dy++) for (let dx = -r; dx <= r; dx++) {
        const i = 4 * (Math.round(y + dy) * A.width + Math.round(x + dx));
        const d = Math.abs(A.data[i] - B.data[i]) + Math.abs(A.data[i + 1] - B.data[i + 1]) + Math.abs(A.data[i + 2] - B.data[i + 2]);
        if (d > 40) n++;
        if (A.data[i] === 0x10 && A.data[i + 1] === 0x14 && A.data[i + 2] === 0x1c) bg++;
      }
      return { changed: n, background: bg };
    };
    return { target: count(pts.target, 3), path: count(pts.path, 2), width: A.width };
  }, shotA, shotB, pts);
  assert.equal(px.width, 1100);
  assert.ok(px.target.changed >= 40 && px.target.background === 0, `target not drawn at ${pts.target}: ${JSON.stringify(px.target)}`);
  assert.ok(px.path.changed >= 1, `path not drawn at ${pts.path}: ${JSON.stringify(px.path)}`);
  writeFileSync(W("replay.png"), Buffer.from(shotA, "base64"));
  if (shotOut) copyFileSync(W("replay.png"), shotOut);
  log(`screenshot: target ${px.target.changed}/49 pixels drawn, path ${px.path.changed}/25`);
  assert.deepEqual(errors, []);

  // --- waves: the surface moves with the trial's simulated time
  run(["view", "waves.h5", "--out", "waves.html"]);
  const wp = await open(W("waves.html"));
  await wp.page.evaluate(() => window.huauvView.setStep(10));
  s = await S(wp.page);
  assert.equal(s.waves, 0.2);
  assert.ok(Math.abs(s.surfaceTime - waves.time["0:10"]) < 1e-6, `surface at t ${s.surfaceTime}, step 10 at ${waves.time["0:10"]}`);
  assert.deepEqual(wp.errors, []);
  await wp.page.close();

  // --- grid: as many cells as the file has pairs; a click on a cell replays its trials
  const gp = await open(W("grid.html"));
  s = await S(gp.page);
  assert.equal(s.cellsBuilt, grid.pairs);
  assert.deepEqual(s.cellsByDirection, grid.pairs_by_direction);
  assert.equal(s.cellsVisible, grid.pairs_by_direction[String(s.direction)]);
  assert.equal(s.gridReplay, true, s.replayNote);
  await gp.page.evaluate(() => window.huauvView.setDirection(1));
  assert.equal((await S(gp.page)).cellsVisible, grid.pairs_by_direction["1"]);
  assert.deepEqual(gp.errors, []);
  await gp.page.close();

  // The agent's grid: a mouse click on cell 0 replays pair 0's trials, the flights that huauv
  // view flew again, and at step k they are where `huauv eval` of the pair put the vehicle.
  const ap = await open(W("agrid.html"));
  s = await S(ap.page);
  assert.equal(s.cellsBuilt, agrid.pairs);
  const c0 = await ap.page.evaluate(() => { const h = window.huauvView; h.renderNow(); return h.project(h.cellCentre(0)); });
  await ap.page.mouse.click(c0[0], c0[1]);
  s = await S(ap.page);
  assert.equal(s.pair, 0, "a click on cell 0 did not select it");
  assert.equal(s.replaying, true, "a click on cell 0 did not replay its trials");
  assert.equal(s.kind, "eval");
  assert.equal(s.trials, agrid.trials_per_pair);
  assert.equal(s.listed, agrid.trials_per_pair);
  assert.equal(s.steps, apair.steps[0]);
  for (const [key, want] of Object.entries(apair.positions)) {
    const [i, k] = key.split(":").map(Number);
    await ap.page.evaluate((i, k) => { window.huauvView.selectTrial(i); window.huauvView.setStep(k); }, i, k);
    s = await S(ap.page);
    assert.equal(s.step, k);
    assert.equal(s.steps, apair.steps[i]);
    want.forEach((x, c) => assert.ok(Math.abs(s.vehicle[c] - x) <= 4.8e-7, `replayed pair 0 trial ${i} step ${k}: ${s.vehicle} vs huauv eval's ${want}`));
    assert.equal(s.beamHits, apair.hits[key], `replayed pair 0 trial ${i} step ${k}: hit points`);
  }
  assert.match(await ap.page.$eval("#info", (e) => e.textContent), /flew this grid's pairs again/);
  await ap.page.evaluate(() => window.huauvView.backToMap());
  s = await S(ap.page);
  assert.equal(s.kind, "grid");
  assert.equal(s.pair, -1);
  assert.deepEqual(ap.errors, []);
  await ap.page.close();

  // No replay (the policy moved): the page says why, a click lists the cell's trials, and the
  // eval of the pair given beside it is offered as the replay.
  const mp = await open(W("moved.html"));
  s = await S(mp.page);
  assert.equal(s.gridReplay, false);
  assert.match(await mp.page.$eval("#info", (e) => e.textContent), /No replay of the cells: its policy source models\/moved_away\.policy/);
  const m0 = await mp.page.evaluate(() => { const h = window.huauvView; h.renderNow(); return h.project(h.cellCentre(0)); });
  await mp.page.mouse.click(m0[0], m0[1]);
  s = await S(mp.page);
  assert.equal(s.pair, 0, "a click on cell 0 did not select it");
  assert.equal(s.replaying, false);
  assert.equal(s.trialsListed, agrid.trials_per_pair);
  assert.equal(s.replayFile, 1, "the eval of cell 0's pair is not offered as its replay");
  await mp.page.evaluate(() => window.huauvView.replayPair());
  s = await S(mp.page);
  assert.equal(s.kind, "eval");
  assert.equal(s.trials, agrid.trials_per_pair);
  assert.equal(s.steps, a0.steps[0]);
  assert.deepEqual(mp.errors, []);
  log(`grid pages: ${grid.pairs} + ${agrid.pairs} cells; a click replays the agent's pair 0 as huauv eval flies it ` +
      `(agrid.html ${(statSync(W("agrid.html")).size / 1e6).toFixed(2)} MB); without its policy, the listing and the eval beside it`);

  // --- training log: episodes and evaluation episodes
  const tp = await open(W("train.html"));
  s = await S(tp.page);
  assert.equal(s.episodes, train.episodes);
  assert.equal(s.evalEpisodes, train.eval_episodes);
  assert.equal(s.panels, 3);
  assert.deepEqual(tp.errors, []);
  log(`train page: ${train.episodes} episodes, ${train.eval_episodes} evaluation episodes`);

} catch (e) {
  failed = true;
  console.error(e);
} finally {
  await browser.close();
}
if (failed) process.exit(1);
log("view_check: all passed");
