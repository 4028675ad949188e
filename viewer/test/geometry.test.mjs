// node --test: the page's geometry (beams, attitude, step lookup, colours, waves).
import { test } from "node:test";
import assert from "node:assert/strict";
import * as G from "../src/geometry.js";

const close = (a, b, tol = 1e-12) => a.forEach((x, i) => assert.ok(Math.abs(x - b[i]) <= tol, `${a} vs ${b}`));
// the sensor of configs (lib/config/params.hpp SensorParams defaults)
const sensor = { beams: 20, fov_min_deg: -135, fov_max_deg: 135, mount_height: 0.05, range_min: 0.5, range_max: 10, range_max_water: 10, no_return: 20 };

test("quatRotate: identity, and 90 degrees about z takes x to y", () => {
  close(G.quatRotate([1, 0, 0, 0], [1, 2, 3]), [1, 2, 3]);
  const h = Math.SQRT1_2;
  close(G.quatRotate([h, 0, 0, h], [1, 0, 0]), [0, 1, 0], 1e-15);
  // 180 degrees about x: z -> -z, y -> -y
  close(G.quatRotate([0, 1, 0, 0], [0, 1, 1]), [0, -1, -1]);
});

test("beam angles as lib/sim/simulator.cpp: 20 beams from -135 to 135 degrees", () => {
  const a = G.beamAngles(sensor);
  assert.equal(a.length, 20);
  close([a[0], a[19]], [(-135 * Math.PI) / 180, (135 * Math.PI) / 180]);
  // evenly spaced: 270 / 19 degrees apart
  close([a[1] - a[0]], [((270 / 19) * Math.PI) / 180]);
  // the fan is symmetric about the body x axis
  for (let i = 0; i < 20; i++) close([a[i]], [-a[19 - i]], 1e-15);
});

test("beam rays: origin at the mount point, hit point at the range, no return drawn to range_max", () => {
  const ranges = new Array(20).fill(20);
  ranges[9] = 3; ranges[0] = 0;
  const pos = [1, 2, -0.5];
  const rays = G.beamRays(pos, [1, 0, 0, 0], ranges, sensor, 10);
  close(rays[0].origin, [1, 2, -0.45]);
  // beam 9 at -135 + 9 * 270/19 degrees in the x-y plane, hit 3 m away
  const a = ((-135 + (9 * 270) / 19) * Math.PI) / 180;
  assert.equal(rays[9].hit, true);
  close(rays[9].end, [1 + 3 * Math.cos(a), 2 + 3 * Math.sin(a), -0.45], 1e-12);
  assert.equal(rays[5].hit, false);
  close([Math.hypot(rays[5].end[0] - 1, rays[5].end[1] - 2)], [10]);
  // 0 = closer than range_min: a hit at the origin
  assert.equal(rays[0].hit, true);
  close(rays[0].end, rays[0].origin);
  // a vehicle rolled 90 degrees about x: the mount point is beside it, the fan vertical
  const h = Math.SQRT1_2;
  const r2 = G.beamRays([0, 0, 0], [h, h, 0, 0], ranges, sensor, 10);
  close(r2[0].origin, [0, -0.05, 0], 1e-15);
  close([r2[9].dir[1]], [0], 1e-15);
  close([r2[9].dir[2]], [Math.sin(a)], 1e-15);
});

test("rowAtStep: exact steps, and a dropped step shows the row before it", () => {
  // rows 10..15 of a decimated trial: steps 0, 5, 10, 15, 20, 23 (its last)
  const steps = new Int32Array(20);
  [0, 5, 10, 15, 20, 23].forEach((s, i) => (steps[10 + i] = s));
  assert.equal(G.rowAtStep(steps, 10, 6, 0), 10);
  assert.equal(G.rowAtStep(steps, 10, 6, 15), 13);
  assert.equal(G.rowAtStep(steps, 10, 6, 17), 13);
  assert.equal(G.rowAtStep(steps, 10, 6, 23), 15);
  assert.equal(G.rowAtStep(steps, 10, 6, 99), 15);
  assert.equal(G.rowAtStep(steps, 10, 6, -3), 10);
  // undecimated: row = start + k
  const full = Int32Array.from({ length: 501 }, (_, i) => i);
  for (const k of [0, 1, 250, 499, 500]) assert.equal(G.rowAtStep(full, 0, 501, k), k);
});

test("medium colours and runs", () => {
  const m = new Uint8Array([0, 0, 1, 1, 1, 0]);
  assert.deepEqual(G.mediumRuns(m, 0, 6), [[0, 1, 0], [2, 4, 1], [5, 5, 0]]);
  assert.deepEqual(G.mediumRuns(m, 2, 3), [[2, 4, 1]]);
  const c = G.mediumColours(m, 1, 2);
  close(Array.from(c.subarray(0, 3)), G.MEDIUM_COLOURS[0], 1e-7);
  close(Array.from(c.subarray(3, 6)), G.MEDIUM_COLOURS[1], 1e-7);
});

test("waves: lib/sim/medium/waves.hpp's Airy surface", () => {
  const w = { amplitude: 0.1, period: 2, direction: 0, gravity: 9.81 };
  assert.equal(G.waveHeight({ amplitude: 0 }, 1, 2, 3), 0);
  close([G.waveHeight(w, 0, 0, 0)], [0.1]);
  // half a period later the crest is a trough
  close([G.waveHeight(w, 0, 0, 1)], [-0.1], 1e-15);
  // one wavelength g T^2 / (2 pi) along the direction: the same height
  const L = (9.81 * 4) / (2 * Math.PI);
  close([G.waveHeight(w, L, 5, 0.3)], [G.waveHeight(w, 0, 0, 0.3)], 1e-12);
});

test("success colour runs red -> green; moving average; outcome text", () => {
  const r = G.successColour(0), g = G.successColour(1);
  assert.ok(r[0] > r[1] && g[1] > g[0]);
  close(Array.from(G.movingAverage([1, 2, 3, 4], 2)), [1, 1.5, 2.5, 3.5]);
  assert.equal(G.outcomeText(0, 0), "arrived");
  assert.equal(G.outcomeText(1, 2), "collision (floor)");
  assert.equal(G.outcomeText(2, 0), "time-out");
});
