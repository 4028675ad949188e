// The three.js scene of the page (docs/viewer.md): renderer, camera, the tank with its walls,
// risers and surface, the markers and the vehicle with its beams, in layers main.js toggles.
import * as THREE from "three";
import { OrbitControls } from "three/examples/jsm/controls/OrbitControls.js";
import * as G from "./geometry.js";

const $ = (id) => document.getElementById(id);
const BG = 0x10141c;

// What main.js reads: renderer, scene, camera, controls, vehicle, beamObjs, water.
export const V = { renderer: null, scene: null, camera: null, controls: null, vehicle: null, beamObjs: null, water: null };

const layers = {}; // name -> THREE.Group
export function layer(name) {
  if (!layers[name]) { layers[name] = new THREE.Group(); layers[name].name = name; V.scene.add(layers[name]); }
  return layers[name];
}
export function clearLayer(name) {
  const g = layer(name);
  for (const c of [...g.children]) {
    g.remove(c);
    c.traverse((o) => { o.geometry?.dispose(); o.material?.dispose?.(); });
  }
  return g;
}

// onResize: what the page redraws when the view changes size.
export function initThree(onResize) {
  const view = $("view");
  const renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
  renderer.setPixelRatio(window.devicePixelRatio || 1);
  renderer.setClearColor(BG);
  view.prepend(renderer.domElement);
  const scene = new THREE.Scene();
  const camera = new THREE.PerspectiveCamera(50, 1, 0.05, 200);
  camera.up.set(0, 0, 1); // ENU: z up, as the files
  const controls = new OrbitControls(camera, renderer.domElement);
  controls.enableDamping = false;
  scene.add(new THREE.AmbientLight(0xffffff, 0.9));
  const sun = new THREE.DirectionalLight(0xffffff, 1.6);
  sun.position.set(4, -6, 10);
  scene.add(sun);
  Object.assign(V, { renderer, scene, camera, controls });
  const resize = () => {
    const w = view.clientWidth, h = view.clientHeight;
    renderer.setSize(w, h);
    camera.aspect = w / Math.max(1, h);
    camera.updateProjectionMatrix();
    onResize();
  };
  resize();
  window.addEventListener("resize", resize);
}

export function buildTank(sc) {
  const g = clearLayer("tank");
  const hw = sc.tank_half_width, th = sc.wall_thickness;
  const floorMat = new THREE.MeshStandardMaterial({ color: 0x4c566a, roughness: 0.9 });
  const floor = new THREE.Mesh(new THREE.BoxGeometry(2 * (hw + th), 2 * (hw + th), 0.1), floorMat);
  floor.position.set(0, 0, sc.floor_z - 0.05);
  g.add(floor);
  const grid = new THREE.GridHelper(2 * hw, Math.round(2 * hw), 0x6b778c, 0x56627a);
  grid.rotation.x = Math.PI / 2;
  grid.position.z = sc.floor_z + 0.005;
  g.add(grid);
  // Walls: faint faces and their edges, so that the flights inside stay visible.
  const zlo = sc.floor_z, zhi = sc.wall_z_max, hz = zhi - zlo;
  const wallMat = new THREE.MeshStandardMaterial({ color: 0x8fa1b3, transparent: true, opacity: 0.07, depthWrite: false, side: THREE.DoubleSide });
  const edgeMat = new THREE.LineBasicMaterial({ color: 0x6b778c });
  for (const [x, y, sx, sy] of [[hw + th / 2, 0, th, 2 * hw + 2 * th], [-hw - th / 2, 0, th, 2 * hw + 2 * th],
                                [0, hw + th / 2, 2 * hw, th], [0, -hw - th / 2, 2 * hw, th]]) {
    const geo = new THREE.BoxGeometry(sx, sy, hz);
    const m = new THREE.Mesh(geo, wallMat);
    m.position.set(x, y, zlo + hz / 2);
    g.add(m);
    const e = new THREE.LineSegments(new THREE.EdgesGeometry(geo), edgeMat);
    e.position.copy(m.position);
    g.add(e);
  }
  // The ceiling: no geometry in the simulator, an episode ends above it: a dashed outline.
  const c = sc.ceiling_z;
  const ceil = new THREE.LineLoop(new THREE.BufferGeometry().setFromPoints(
    [[-hw, -hw], [hw, -hw], [hw, hw], [-hw, hw]].map(([x, y]) => new THREE.Vector3(x, y, c))),
    new THREE.LineDashedMaterial({ color: 0x5e81ac, dashSize: 0.3, gapSize: 0.2 }));
  ceil.computeLineDistances();
  g.add(ceil);
  const riserMat = new THREE.MeshStandardMaterial({ color: 0xb48ead, roughness: 0.6 });
  for (const [x, y, r, z0, z1] of sc.risers) {
    const m = new THREE.Mesh(new THREE.CylinderGeometry(r, r, z1 - z0, 32), riserMat);
    m.rotation.x = Math.PI / 2; // three's cylinders run along y
    m.position.set(x, y, (z0 + z1) / 2);
    g.add(m);
  }
  const wgeo = new THREE.PlaneGeometry(2 * hw, 2 * hw, 48, 48);
  const wmat = new THREE.MeshStandardMaterial({ color: 0x2e6fd8, transparent: true, opacity: 0.22, depthWrite: false, side: THREE.DoubleSide, roughness: 0.3 });
  const wm = new THREE.Mesh(wgeo, wmat);
  g.add(wm);
  V.water = { mesh: wm, rest: Float32Array.from(wgeo.attributes.position.array), waves: sc.waves, t: null };
  setWaterTime(0);
}

export function setWaterTime(t) {
  const water = V.water;
  if (!water || !(water.waves?.amplitude > 0) || water.t === t) return;
  water.t = t;
  const p = water.mesh.geometry.attributes.position;
  for (let i = 0; i < p.count; i++) p.array[3 * i + 2] = G.waveHeight(water.waves, water.rest[3 * i], water.rest[3 * i + 1], t);
  p.needsUpdate = true;
  water.mesh.geometry.computeVertexNormals();
}

function marker(pos, color, radius) {
  const m = new THREE.Mesh(new THREE.SphereGeometry(radius, 24, 16), new THREE.MeshStandardMaterial({ color, emissive: color, emissiveIntensity: 0.5 }));
  m.position.set(pos[0], pos[1], pos[2]);
  return m;
}

export function buildMarkers(start, target, sc) {
  const g = clearLayer("markers");
  g.add(marker(start, 0x3fbf6f, 0.12));
  const t = marker(target, 0xff3b3b, Math.max(0.15, sc.arrival_radius));
  t.name = "target";
  g.add(t);
}

// The vehicle (drawn `big`: 3 times its size) and its range beams.
export function buildVehicle(sc, big) {
  const g = clearLayer("vehicle");
  const v = new THREE.Group();
  const [bx, by, bz] = sc.collision_box;
  const dark = new THREE.MeshStandardMaterial({ color: 0xe5e9f0, roughness: 0.5 });
  v.add(new THREE.Mesh(new THREE.BoxGeometry(bx * 0.35, by * 0.35, bz), dark));
  for (const [x, y, z, dir] of sc.rotors) {
    // an arm from the centre to the rotor, the rotor as a disc coloured by its spin
    const len = Math.hypot(x, y);
    const arm = new THREE.Mesh(new THREE.BoxGeometry(len, 0.03, 0.02), dark);
    arm.position.set(x / 2, y / 2, z / 2);
    arm.rotation.z = Math.atan2(y, x);
    v.add(arm);
    const disc = new THREE.Mesh(new THREE.CylinderGeometry(0.1, 0.1, 0.01, 24),
      new THREE.MeshStandardMaterial({ color: dir > 0 ? 0x88c0d0 : 0xd08770, transparent: true, opacity: 0.8 }));
    disc.rotation.x = Math.PI / 2;
    disc.position.set(x, y, z);
    v.add(disc);
  }
  // the nose (body +x, forward)
  const nose = new THREE.Mesh(new THREE.ConeGeometry(0.05, 0.18, 12), new THREE.MeshStandardMaterial({ color: 0xff5050 }));
  nose.rotation.z = -Math.PI / 2;
  nose.position.set(0.17, 0, 0);
  v.add(nose);
  v.scale.setScalar(big ? 3 : 1);
  g.add(v);
  V.vehicle = v;
  const beams = clearLayer("beams");
  const n = sc.sensor.beams;
  const lg = new THREE.BufferGeometry();
  lg.setAttribute("position", new THREE.BufferAttribute(new Float32Array(n * 6), 3));
  lg.setAttribute("color", new THREE.BufferAttribute(new Float32Array(n * 6), 3));
  const lines = new THREE.LineSegments(lg, new THREE.LineBasicMaterial({ vertexColors: true, transparent: true, opacity: 0.85 }));
  lines.frustumCulled = false;
  const pg = new THREE.BufferGeometry();
  pg.setAttribute("position", new THREE.BufferAttribute(new Float32Array(n * 3), 3));
  const pts = new THREE.Points(pg, new THREE.PointsMaterial({ color: 0xffe066, size: 6, sizeAttenuation: false }));
  pts.frustumCulled = false;
  beams.add(lines, pts);
  V.beamObjs = { lines, pts };
}
