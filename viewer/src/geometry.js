// The page's arithmetic, free of three.js and the DOM so that node's test runner checks it
// (viewer/test/). World frame ENU, z up, water is z < 0 (docs/hdf5_schema.md).

export const OUTCOMES = ["arrived", "collision", "time-out"];
export const CAUSES = ["none", "range", "floor", "ceiling", "contact"];
export const MEDIUM_COLOURS = [
  [1.0, 0.62, 0.1],  // air: orange
  [0.15, 0.55, 1.0], // water: blue
];

// v rotated by the unit quaternion q = [w, x, y, z] (body FLU -> world, as the file stores it).
export function quatRotate(q, v) {
  const [w, x, y, z] = q;
  // t = 2 q_vec x v; v' = v + w t + q_vec x t
  const tx = 2 * (y * v[2] - z * v[1]);
  const ty = 2 * (z * v[0] - x * v[2]);
  const tz = 2 * (x * v[1] - y * v[0]);
  return [
    v[0] + w * tx + (y * tz - z * ty),
    v[1] + w * ty + (z * tx - x * tz),
    v[2] + w * tz + (x * ty - y * tx),
  ];
}

// The beam angles of the range scan (lib/sim/simulator.cpp): `beams` evenly spaced from
// fov_min to fov_max, in the body's x-y plane, radians.
export function beamAngles(sensor) {
  const n = sensor.beams;
  const out = [];
  for (let i = 0; i < n; i++) {
    const deg = n === 1 ? sensor.fov_min_deg : sensor.fov_min_deg + (i * (sensor.fov_max_deg - sensor.fov_min_deg)) / (n - 1);
    out.push((deg * Math.PI) / 180);
  }
  return out;
}

// The beams of one step: origin (mount point), unit direction, end point and whether it hit.
// A reading of no_return (20) is no hit: the beam is drawn to the medium's range_max. A reading
// of 0 means closer than range_min: a hit drawn at the origin.
export function beamRays(pos, quat, ranges, sensor, rangeMax) {
  const ex = quatRotate(quat, [1, 0, 0]);
  const ey = quatRotate(quat, [0, 1, 0]);
  const ez = quatRotate(quat, [0, 0, 1]);
  const h = sensor.mount_height;
  const o = [pos[0] + h * ez[0], pos[1] + h * ez[1], pos[2] + h * ez[2]];
  return beamAngles(sensor).map((a, i) => {
    const c = Math.cos(a), s = Math.sin(a);
    const d = [c * ex[0] + s * ey[0], c * ex[1] + s * ey[1], c * ex[2] + s * ey[2]];
    const r = ranges[i];
    const hit = r < sensor.no_return;
    const len = hit ? r : rangeMax;
    return { origin: o, dir: d, range: r, hit, end: [o[0] + len * d[0], o[1] + len * d[1], o[2] + len * d[2]] };
  });
}

// Row index of step k inside rows [start, start + count) whose step numbers are `steps`
// (increasing; a decimated trial keeps every stride-th step and its last): the last row whose
// step is <= k, so scrubbing to a dropped step shows the one before it.
export function rowAtStep(steps, start, count, k) {
  let lo = start, hi = start + count - 1;
  if (k <= steps[lo]) return lo;
  if (k >= steps[hi]) return hi;
  while (hi - lo > 1) {
    const mid = (lo + hi) >> 1;
    if (steps[mid] <= k) lo = mid; else hi = mid;
  }
  return lo;
}

// Vertex colours (r, g, b per row) of rows [start, start + count): each vertex its medium's.
export function mediumColours(medium, start, count, dim = 1) {
  const out = new Float32Array(count * 3);
  for (let i = 0; i < count; i++) {
    const c = MEDIUM_COLOURS[medium[start + i] ? 1 : 0];
    out[3 * i] = c[0] * dim; out[3 * i + 1] = c[1] * dim; out[3 * i + 2] = c[2] * dim;
  }
  return out;
}

// Runs of equal medium: [[firstRow, lastRow, medium], ...] over rows [start, start + count).
export function mediumRuns(medium, start, count) {
  const runs = [];
  for (let i = start; i < start + count; i++) {
    const m = medium[i] ? 1 : 0;
    if (runs.length && runs[runs.length - 1][2] === m) runs[runs.length - 1][1] = i;
    else runs.push([i, i, m]);
  }
  return runs;
}

// The Airy surface of lib/sim/medium/waves.hpp: eta = A cos(k (x cos d + y sin d) - w t),
// w = 2 pi / T, deep water k = w^2 / g.
export function waveHeight(waves, x, y, t) {
  if (!waves || !(waves.amplitude > 0)) return 0;
  const w = (2 * Math.PI) / waves.period;
  const k = (w * w) / waves.gravity;
  return waves.amplitude * Math.cos(k * (x * Math.cos(waves.direction) + y * Math.sin(waves.direction)) - w * t);
}

// Success fraction 0..1 -> colour from red (0) through yellow to green (1).
export function successColour(f) {
  const x = Math.min(1, Math.max(0, f));
  return x < 0.5 ? [0.85, 0.15 + 1.3 * x, 0.1] : [0.85 - 1.5 * (x - 0.5), 0.8, 0.1 + 0.2 * (x - 0.5)];
}

// Trailing mean over `window` values (fewer at the start), for the training curves.
export function movingAverage(v, window) {
  const out = new Float64Array(v.length);
  let s = 0;
  for (let i = 0; i < v.length; i++) {
    s += v[i];
    if (i >= window) s -= v[i - window];
    out[i] = s / Math.min(i + 1, window);
  }
  return out;
}

// Outcome text of one trial, as the list shows it.
export function outcomeText(outcome, cause) {
  const o = OUTCOMES[outcome] ?? `outcome ${outcome}`;
  return outcome === 1 ? `${o} (${CAUSES[cause] ?? cause})` : o;
}
