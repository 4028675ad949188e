// The page's frame: the side panel, the 3-D view and the play bar (docs/viewer.md).
import { CSS } from "./style.js";

export function layout() {
  const style = document.createElement("style");
  style.textContent = CSS;
  document.head.appendChild(style);
  document.body.innerHTML = `
<div id="app">
  <div id="side">
    <header><h1>huauv view</h1><select id="file"></select></header>
    <div id="info"></div>
    <div id="filters"></div>
    <div id="toggles">
      <label><input type="checkbox" id="overlay" checked> all trials</label>
      <label><input type="checkbox" id="follow"> follow</label>
      <label><input type="checkbox" id="beams" checked> beams</label>
      <label title="the vehicle is 0.47 m across: drawn 3 times its size unless unchecked"><input type="checkbox" id="big" checked> vehicle ×3</label>
      <select id="direction" style="display:none"></select>
    </div>
    <div id="list"></div>
  </div>
  <div id="view"><div id="hud"></div><div id="legend"></div><canvas id="curves"></canvas></div>
  <div id="bar">
    <button id="back" title="step back (,)">&#9664;&#9646;</button>
    <button id="play" title="play / pause (space)">&#9654;</button>
    <button id="fwd" title="step forward (.)">&#9646;&#9654;</button>
    <select id="speed" title="speed">${[0.25, 0.5, 1, 2, 4, 8, 16].map((s) => `<option value="${s}"${s === 4 ? " selected" : ""}>${s}x</option>`).join("")}</select>
    <input type="range" id="slider" min="0" max="0" value="0" step="1">
    <span id="steplabel"></span>
  </div>
</div>`;
}
