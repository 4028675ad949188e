// The curves of a training log (/episodes of train.h5) on a 2-D canvas: return, arrivals and
// collisions per episode, each with its trailing mean; the evaluation episodes marked.
import { movingAverage } from "./geometry.js";

// Panels drawn; returned so that tests can count what is shown.
export function drawCurves(canvas, ep, { window = 20 } = {}) {
  const dpr = globalThis.devicePixelRatio || 1;
  const W = canvas.clientWidth, H = canvas.clientHeight;
  canvas.width = Math.max(1, Math.round(W * dpr));
  canvas.height = Math.max(1, Math.round(H * dpr));
  const g = canvas.getContext("2d");
  g.setTransform(dpr, 0, 0, dpr, 0, 0);
  g.fillStyle = "#10141c";
  g.fillRect(0, 0, W, H);
  const n = ep.episode.length;
  const evalIdx = [];
  for (let i = 0; i < n; i++) if (ep.eval[i]) evalIdx.push(i);
  const collisions = Float64Array.from(ep.collision);
  const panels = [
    { title: "return", v: ep.return, mean: movingAverage(ep.return, window) },
    { title: "arrivals", v: ep.arrivals, mean: movingAverage(ep.arrivals, window) },
    { title: `collisions (mean over ${window} episodes)`, v: collisions, mean: movingAverage(collisions, window), fixed: [0, 1] },
  ];
  const left = 60, right = 16, top = 26, gap = 34;
  const ph = (H - top - gap * (panels.length - 1) - 30) / panels.length;
  g.font = "12px system-ui, sans-serif";
  panels.forEach((p, k) => {
    const y0 = top + k * (ph + gap);
    let lo = Infinity, hi = -Infinity;
    for (const x of p.v) { if (x < lo) lo = x; if (x > hi) hi = x; }
    if (p.fixed) [lo, hi] = p.fixed;
    if (!(hi > lo)) { lo -= 1; hi += 1; }
    const X = (i) => left + ((W - left - right) * i) / Math.max(1, n - 1);
    const Y = (v) => y0 + ph - (ph * (v - lo)) / (hi - lo);
    g.strokeStyle = "#2b3342";
    g.strokeRect(left, y0, W - left - right, ph);
    g.fillStyle = "#8fa1b3";
    g.fillText(p.title, left, y0 - 6);
    g.fillText(hi.toPrecision(3), 4, y0 + 10);
    g.fillText(lo.toPrecision(3), 4, y0 + ph);
    // every training episode as a faint dot, the trailing mean as a line
    g.fillStyle = "rgba(136,192,208,0.35)";
    for (let i = 0; i < n; i++) if (!ep.eval[i] && !p.fixed) g.fillRect(X(i) - 1, Y(p.v[i]) - 1, 2, 2);
    g.strokeStyle = "#88c0d0";
    g.lineWidth = 1.5;
    g.beginPath();
    for (let i = 0; i < n; i++) (i ? g.lineTo : g.moveTo).call(g, X(i), Y(p.mean[i]));
    g.stroke();
    // evaluation episodes: orange diamonds at their value
    g.fillStyle = "#ebcb8b";
    for (const i of evalIdx) {
      const x = X(i), y = Y(p.v[i]);
      g.beginPath(); g.moveTo(x, y - 4); g.lineTo(x + 4, y); g.lineTo(x, y + 4); g.lineTo(x - 4, y); g.fill();
    }
  });
  g.fillStyle = "#8fa1b3";
  g.fillText(`episode (0 - ${n - 1}); ◆ evaluation episodes (${evalIdx.length}), line: mean over ${window}`, left, H - 8);
  return { panels: panels.length, episodes: n, evalEpisodes: evalIdx.length };
}
