// COSMOS replay page: the 3-D view of a recorded run (three.js) and its plots (plain canvas),
// linked by one time slider. Reads the scene JSON from #replay-data (format in README.md).
// Bundled with three.js into one classic script by esbuild at build time (see README.md).
import * as THREE from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';
import { ARROW_LENGTH, addConstraints, arrowLayer } from './forces.js';

const data = JSON.parse(document.getElementById('replay-data').textContent);
if (data.format !== 'cosmos-replay' || data.version !== 1) {
  throw new Error(`replay data: expected format cosmos-replay version 1, got ${data.format} ${data.version}`);
}

const $ = (id) => document.getElementById(id);
const PALETTE = ['#4e79a7', '#f28e2b', '#e15759', '#76b7b2', '#59a14f', '#edc948', '#b07aa1',
  '#ff9da7', '#9c755f', '#bab0ac'];
const EVENT_COLOURS = {
  goal_reached: '#2e8b57', replan: '#6a5acd', saturation: '#d2691e', collision: '#c0392b',
  stall: '#7f8c8d',
};
const viewTimes = data.view.times;
const frameCount = viewTimes.length;
const rho0 = data.rho0;

// ---- header ---------------------------------------------------------------------------------
document.title = `${data.title} — COSMOS replay`;
$('title').textContent = data.title;
$('summary').textContent = `${data.duration.toFixed(3)} s recorded in ${data.ticks} ticks · ` +
  `3-D view ${frameCount} frames (≤ ${data.view.rate} Hz) · plots ${data.plots.times.length} ` +
  `points (${data.plots.rate} Hz buckets, min and max kept) · ρ0 = ${rho0} m · ` +
  `${data.events.length} events`;
if (data.minClearance) {
  $('min-clearance').textContent = data.minClearance.text;
  $('min-clearance').dataset.value = String(data.minClearance.value);
  $('min-clearance-where').textContent =
    `(${data.minClearance.link} at t = ${data.minClearance.time.toFixed(3)} s)`;
} else {
  $('min-clearance').textContent = `none within the query range`;
}
$('pair-legend-range').textContent = `0 … ρ0 = ${rho0} m`;

// ---- 3-D scene ------------------------------------------------------------------------------
const canvas = $('view-canvas');
// Without WebGL (some headless or locked-down browsers) the page still shows the plots.
let renderer = null;
try {
  renderer = new THREE.WebGLRenderer({ canvas, antialias: true });
  renderer.setPixelRatio(window.devicePixelRatio || 1);
} catch (e) {
  const note = document.createElement('p');
  note.id = 'no-webgl';
  note.textContent = `The 3-D view needs WebGL, which this browser could not start (${e.message}). ` +
    'The plots below still work.';
  $('view').appendChild(note);
}
const scene = new THREE.Scene();
scene.background = new THREE.Color(0xf7f8fa);
const camera = new THREE.PerspectiveCamera(40, 1, 0.01, 200);
camera.up.set(0, 0, 1);  // z up, as the world
const controls = new OrbitControls(camera, canvas);
scene.add(new THREE.HemisphereLight(0xffffff, 0x9098a8, 2.2));
const sun = new THREE.DirectionalLight(0xffffff, 1.8);
sun.position.set(2, -3, 4);
scene.add(sun);
const grid = new THREE.GridHelper(4, 40, 0xb8bec8, 0xdde1e6);
grid.rotation.x = Math.PI / 2;  // into the x-y plane
scene.add(grid);
scene.add(new THREE.AxesHelper(0.25));

function setPose(object, flat, at) {
  object.position.set(flat[at], flat[at + 1], flat[at + 2]);
  object.quaternion.set(flat[at + 4], flat[at + 5], flat[at + 6], flat[at + 3]);  // [w x y z]
}

// Shapes in cosmos conventions: box sizes are half-extents; cylinder, capsule and cone have
// their axis along z and are centred; three.js builds those along y, hence the rotation.
function geometryFor(shape) {
  const s = shape.size;
  switch (shape.type) {
    case 'sphere': return new THREE.SphereGeometry(s[0], 32, 16);
    case 'box': return new THREE.BoxGeometry(2 * s[0], 2 * s[1], 2 * s[2]);
    case 'cylinder': return new THREE.CylinderGeometry(s[0], s[0], s[2], 32).rotateX(Math.PI / 2);
    case 'capsule': return new THREE.CapsuleGeometry(s[0], s[2], 8, 24).rotateX(Math.PI / 2);
    case 'cone': return new THREE.ConeGeometry(s[0], s[2], 32).rotateX(Math.PI / 2);
    case 'half-space': return new THREE.PlaneGeometry(4, 4);  // its boundary z = 0
    case 'mesh': {
      const g = new THREE.BufferGeometry();
      g.setAttribute('position', new THREE.Float32BufferAttribute(shape.vertices, 3));
      g.setIndex(shape.triangles);
      g.computeVertexNormals();
      return g;
    }
    default: throw new Error(`unknown shape type ${shape.type}`);
  }
}

const bodyColours = [0x9aa3b2, 0xe8a33d, 0x6f8fbf, 0xe8a33d, 0x6f8fbf, 0xe8a33d, 0x6f8fbf];
const bodies = data.bodies.map((body, i) => {
  const group = new THREE.Group();
  const material = new THREE.MeshStandardMaterial({
    color: bodyColours[i % bodyColours.length], roughness: 0.55, metalness: 0.1,
  });
  for (const part of body.parts) {
    const mesh = new THREE.Mesh(geometryFor(part.shape), material);
    setPose(mesh, part.placement, 0);
    group.add(mesh);
  }
  scene.add(group);
  return { group, poses: body.poses, drawn: body.parts.length > 0 };
});

const obstacleMaterial = new THREE.MeshStandardMaterial({
  color: 0xd64541, roughness: 0.6, transparent: true, opacity: 0.55, depthWrite: false,
});
const planeMaterial = new THREE.MeshStandardMaterial({
  color: 0x8c96a3, transparent: true, opacity: 0.25, side: THREE.DoubleSide, depthWrite: false,
});
const openMeshMaterial = obstacleMaterial.clone();  // a mesh need not be closed: show both sides
openMeshMaterial.side = THREE.DoubleSide;
const obstacleMaterials = { 'half-space': planeMaterial, mesh: openMeshMaterial };
const obstacles = data.obstacles.map((o) => {
  const mesh = new THREE.Mesh(geometryFor(o.shape), obstacleMaterials[o.shape.type] || obstacleMaterial);
  setPose(mesh, o.poses, 0);
  scene.add(mesh);
  return { mesh, poses: o.poses, moving: o.moving };
});

// Occupancy maps: one unit cube instanced per occupied leaf, scaled to its edge (one draw call per
// map); the map's pose on the whole. cells = [i j k n …]: centre unit·(i, j, k), edge unit·n.
const voxelMaps = data.voxels.map((v) => {
  const count = v.cells.length / 4;
  const c = v.cells, u = v.unit;
  const cubes = new THREE.InstancedMesh(new THREE.BoxGeometry(1, 1, 1),
    new THREE.MeshStandardMaterial({ color: 0x8e6c8a, roughness: 0.8 }), count);
  const m = new THREE.Matrix4(), at = new THREE.Vector3(), size = new THREE.Vector3();
  const unrotated = new THREE.Quaternion();
  for (let k = 0; k < count; ++k) {
    at.set(u * c[4 * k], u * c[4 * k + 1], u * c[4 * k + 2]);
    size.setScalar(u * c[4 * k + 3]);
    cubes.setMatrixAt(k, m.compose(at, unrotated, size));
  }
  cubes.instanceMatrix.needsUpdate = true;
  cubes.computeBoundingSphere();
  setPose(cubes, v.poses, 0);
  scene.add(cubes);
  return { mesh: cubes, poses: v.poses, moving: v.moving };
});

const goals = data.goals.map((g) => {
  const group = new THREE.Group();
  const material = new THREE.MeshStandardMaterial({
    color: g.intermediate ? 0xe0b020 : 0x2e9d5b, transparent: true, opacity: 0.45,
  });
  group.add(new THREE.Mesh(new THREE.SphereGeometry(g.intermediate ? 0.015 : 0.022, 24, 12), material));
  if (g.orientation) {
    const axes = new THREE.AxesHelper(0.08);
    axes.quaternion.set(g.orientation[1], g.orientation[2], g.orientation[3], g.orientation[0]);
    group.add(axes);
  }
  group.position.set(g.position[0], g.position[1], g.position[2]);
  scene.add(group);
  return { group, material };
});

// The hand's trace: the whole path faint, the part travelled so far solid.
const tracePositions = new Float32Array(data.endEffector);
const traceGeometry = new THREE.BufferGeometry();
traceGeometry.setAttribute('position', new THREE.BufferAttribute(tracePositions, 3));
const travelled = new THREE.Line(traceGeometry, new THREE.LineBasicMaterial({ color: 0x1f3a93 }));
const wholePath = new THREE.Line(traceGeometry, new THREE.LineBasicMaterial({
  color: 0x1f3a93, transparent: true, opacity: 0.18,
}));
scene.add(wholePath, travelled);
const hand = new THREE.Mesh(new THREE.SphereGeometry(0.012, 16, 8),
  new THREE.MeshBasicMaterial({ color: 0x1f3a93 }));
scene.add(hand);

// Proximity pairs: one segment per pair, link point to obstacle point, coloured by distance
// from red (touching) through yellow to green (at ρ0, where the field vanishes).
const maxPairs = Math.max(1, ...data.pairs.map((p) => p.length / 7));
const pairPositions = new Float32Array(maxPairs * 6);
const pairColours = new Float32Array(maxPairs * 6);
const pairGeometry = new THREE.BufferGeometry();
pairGeometry.setAttribute('position', new THREE.BufferAttribute(pairPositions, 3));
pairGeometry.setAttribute('color', new THREE.BufferAttribute(pairColours, 3));
const pairLines = new THREE.LineSegments(pairGeometry,
  new THREE.LineBasicMaterial({ vertexColors: true, depthTest: false }));
pairLines.renderOrder = 10;
scene.add(pairLines);
const colour = new THREE.Color();

// Forces as arrows (forces.js): the plant's contact forces (magenta) and the constraint forces
// (red), each set scaled to the run's largest force; the legend says what that length means.
const forceLegend = document.createElement('div');
forceLegend.id = 'force-legend';
$('view').appendChild(forceLegend);
function forceArrows(frames, hex, what) {
  const layer = arrowLayer(scene, frames, hex);
  if (frames.length) {
    const item = document.createElement('span');
    item.style.color = `#${hex.toString(16).padStart(6, '0')}`;
    item.textContent = `${what}: ${ARROW_LENGTH} m = ${formatValue(layer.largest)} N`;
    forceLegend.appendChild(item);
  }
  return layer.show;
}
const showContacts = forceArrows(data.contacts, 0xe020e0, 'contact force');
const showConstraintForces = forceArrows(data.constraintForces, 0xe00000, 'constraint force');

// Camera: look at the middle of what moves, from a distance that shows all of it.
const bounds = new THREE.Box3();
for (let k = 0; k < tracePositions.length; k += 3) {
  bounds.expandByPoint(new THREE.Vector3(tracePositions[k], tracePositions[k + 1], tracePositions[k + 2]));
}
for (const b of bodies) {
  for (let k = 0; k < b.poses.length; k += 7) {
    bounds.expandByPoint(new THREE.Vector3(b.poses[k], b.poses[k + 1], b.poses[k + 2]));
  }
}
if (bounds.isEmpty()) bounds.set(new THREE.Vector3(-0.5, -0.5, 0), new THREE.Vector3(0.5, 0.5, 1));
const centre = bounds.getCenter(new THREE.Vector3());
const radius = Math.max(0.4, bounds.getSize(new THREE.Vector3()).length() / 2);
controls.target.copy(centre);
camera.position.copy(centre).add(new THREE.Vector3(1.6, -2.2, 1.1).normalize().multiplyScalar(radius * 3.2));
controls.update();

// The constraints (forces.js), as far as the run reaches; drawn after the camera's bounds, which
// they do not widen.
addConstraints(scene, data.constraints, radius);
document.documentElement.dataset.constraints = String(data.constraints.length);

// ---- plots (plain canvas) -------------------------------------------------------------------
const plotTimes = data.plots.times;
const tStart = plotTimes.length ? plotTimes[0] : 0;
const tEnd = plotTimes.length ? plotTimes[plotTimes.length - 1] : 1;
const margin = { left: 58, right: 12, top: 8, bottom: 20 };

function niceTicks(lo, hi, count) {
  const span = hi - lo;
  const step0 = span / count;
  const mag = Math.pow(10, Math.floor(Math.log10(step0)));
  const step = [1, 2, 5, 10].map((f) => f * mag).find((s) => s >= step0) || step0;
  const ticks = [];
  for (let v = Math.ceil(lo / step) * step; v <= hi + 1e-12 * span; v += step) ticks.push(v);
  return ticks;
}

function formatValue(v) {
  if (v === null || !Number.isFinite(v)) return '—';
  const a = Math.abs(v);
  return a !== 0 && (a < 1e-3 || a >= 1e4) ? v.toExponential(2) : v.toPrecision(4);
}

// Index of the last plot point at or before time t.
function plotIndexAt(t) {
  let lo = 0, hi = plotTimes.length - 1;
  if (hi < 0 || t <= plotTimes[0]) return 0;
  while (lo < hi) {
    const mid = (lo + hi + 1) >> 1;
    if (plotTimes[mid] <= t) lo = mid; else hi = mid - 1;
  }
  return lo;
}

const plots = data.plots.list.map((p) => {
  const box = document.createElement('div');
  box.className = 'plot';
  box.id = `plot-${p.id}`;
  const head = document.createElement('div');
  head.className = 'plot-head';
  const title = document.createElement('span');
  title.className = 'plot-title';
  title.textContent = `${p.title} [${p.unit}]`;
  head.appendChild(title);
  const readouts = p.series.map((s, i) => {
    const item = document.createElement('span');
    item.className = 'legend';
    const swatch = document.createElement('i');
    swatch.style.background = PALETTE[i % PALETTE.length];
    const value = document.createElement('b');
    item.append(swatch, document.createTextNode(s.name), value);
    head.appendChild(item);
    return value;
  });
  // The lowest value the plot draws, with where it is (on the clearance plot: the recorded
  // minimum clearance, which the envelope decimation keeps).
  let min = null;
  p.series.forEach((s) => s.values.forEach((v, k) => {
    if (v !== null && (min === null || v < min.value)) min = { value: v, time: plotTimes[k], series: s.name };
  }));
  if (p.reference !== null || p.id === 'clearance') {
    const m = document.createElement('span');
    m.className = 'plot-min';
    if (min) {
      m.dataset.value = String(min.value);
      m.textContent = `lowest ${formatValue(min.value)} ${p.unit} (${min.series}, t = ${min.time.toFixed(3)} s)`;
    } else {
      m.textContent = 'no value in range';
    }
    head.appendChild(m);
  }
  const area = document.createElement('div');
  area.className = 'plot-canvas';
  const base = document.createElement('canvas');
  const overlay = document.createElement('canvas');
  area.append(base, overlay);
  box.append(head, area);
  $('plots').appendChild(box);

  let lo = Infinity, hi = -Infinity;
  const take = (v) => { if (v !== null && Number.isFinite(v)) { lo = Math.min(lo, v); hi = Math.max(hi, v); } };
  p.series.forEach((s) => { s.values.forEach(take); take(s.lower); take(s.upper); });
  take(p.reference);
  if (!(lo < hi)) { lo = (Number.isFinite(lo) ? lo : 0) - 1; hi = lo + 2; }
  const pad = 0.06 * (hi - lo);
  return { spec: p, base, overlay, area, readouts, min, lo: lo - pad, hi: hi + pad };
});

function plotGeometry(plot) {
  const w = plot.area.clientWidth, h = plot.area.clientHeight;
  const x = (t) => margin.left + (w - margin.left - margin.right) * (t - tStart) / Math.max(1e-9, tEnd - tStart);
  const y = (v) => margin.top + (h - margin.top - margin.bottom) * (plot.hi - v) / (plot.hi - plot.lo);
  return { w, h, x, y };
}

function sizeCanvas(c, w, h) {
  const r = window.devicePixelRatio || 1;
  c.width = Math.round(w * r);
  c.height = Math.round(h * r);
  const g = c.getContext('2d');
  g.setTransform(r, 0, 0, r, 0, 0);
  return g;
}

function drawPlotBase(plot) {
  const { w, h, x, y } = plotGeometry(plot);
  const g = sizeCanvas(plot.base, w, h);
  sizeCanvas(plot.overlay, w, h);
  g.font = '11px system-ui, sans-serif';
  g.fillStyle = '#5c6577';
  g.strokeStyle = '#e3e6eb';
  g.lineWidth = 1;
  for (const v of niceTicks(plot.lo, plot.hi, 4)) {
    g.beginPath(); g.moveTo(margin.left, y(v)); g.lineTo(w - margin.right, y(v)); g.stroke();
    g.textAlign = 'right'; g.textBaseline = 'middle';
    g.fillText(formatValue(v), margin.left - 6, y(v));
  }
  for (const t of niceTicks(tStart, tEnd, 10)) {
    g.textAlign = 'center'; g.textBaseline = 'top';
    g.fillText(`${+t.toFixed(3)}`, x(t), h - margin.bottom + 4);
  }
  g.save();
  g.beginPath();
  g.rect(margin.left, margin.top, w - margin.left - margin.right, h - margin.top - margin.bottom);
  g.clip();
  for (const e of data.events) {
    g.strokeStyle = EVENT_COLOURS[e.kind] || '#444';
    g.globalAlpha = 0.7;
    g.beginPath(); g.moveTo(x(e.time), margin.top); g.lineTo(x(e.time), h - margin.bottom); g.stroke();
  }
  g.globalAlpha = 1;
  g.setLineDash([5, 4]);
  plot.spec.series.forEach((s, i) => {
    g.strokeStyle = PALETTE[i % PALETTE.length];
    g.globalAlpha = 0.55;
    for (const limit of [s.lower, s.upper]) {
      if (limit === null) continue;
      g.beginPath(); g.moveTo(margin.left, y(limit)); g.lineTo(w - margin.right, y(limit)); g.stroke();
    }
  });
  g.globalAlpha = 1;
  if (plot.spec.reference !== null) {
    g.strokeStyle = '#1d2330';
    g.lineWidth = 1.5;
    const yr = y(plot.spec.reference);
    g.beginPath(); g.moveTo(margin.left, yr); g.lineTo(w - margin.right, yr); g.stroke();
    g.fillStyle = '#1d2330'; g.textAlign = 'left'; g.textBaseline = 'bottom';
    g.fillText(`${plot.spec.referenceLabel} = ${plot.spec.reference} ${plot.spec.unit}`, margin.left + 4, yr - 2);
  }
  g.setLineDash([]);
  g.lineWidth = 1.4;
  plot.spec.series.forEach((s, i) => {
    g.strokeStyle = PALETTE[i % PALETTE.length];
    g.beginPath();
    let pen = false;
    s.values.forEach((v, k) => {
      if (v === null) { pen = false; return; }
      if (pen) g.lineTo(x(plotTimes[k]), y(v)); else g.moveTo(x(plotTimes[k]), y(v));
      pen = true;
    });
    g.stroke();
  });
  if (plot.min && plot.spec.id === 'clearance') {
    g.fillStyle = '#c0392b';
    g.beginPath(); g.arc(x(plot.min.time), y(plot.min.value), 4, 0, 2 * Math.PI); g.fill();
  }
  g.restore();
  for (const e of data.events) {
    g.fillStyle = EVENT_COLOURS[e.kind] || '#444';
    g.textAlign = 'center'; g.textBaseline = 'top';
    g.fillText('▾', x(e.time), 0);
  }
}

function drawPlotCursor(plot, t) {
  const { w, h, x, y } = plotGeometry(plot);
  const g = plot.overlay.getContext('2d');
  g.clearRect(0, 0, w, h);
  g.strokeStyle = '#1d2330';
  g.lineWidth = 1;
  g.beginPath(); g.moveTo(x(t), margin.top); g.lineTo(x(t), h - margin.bottom); g.stroke();
  const k = plotIndexAt(t);
  plot.spec.series.forEach((s, i) => {
    const v = s.values[k];
    plot.readouts[i].textContent = formatValue(v);
    if (v === null) return;
    g.fillStyle = PALETTE[i % PALETTE.length];
    g.beginPath(); g.arc(x(t), y(v), 2.5, 0, 2 * Math.PI); g.fill();
  });
}

// ---- time and playback ----------------------------------------------------------------------
const slider = $('slider');
slider.max = String(Math.max(0, frameCount - 1));
let frame = 0;
let playing = false;
let playTime = viewTimes.length ? viewTimes[0] : 0;
let lastClock = 0;
const follow = $('follow');

function frameAt(t) {  // last frame at or before t
  let k = 0;
  while (k + 1 < frameCount && viewTimes[k + 1] <= t + 1e-9) ++k;
  return k;
}

function render() { if (renderer) renderer.render(scene, camera); }

function showFrame(k) {
  frame = Math.min(Math.max(0, k), Math.max(0, frameCount - 1));
  if (frameCount === 0) { render(); return; }
  const t = viewTimes[frame];
  for (const b of bodies) if (b.drawn) setPose(b.group, b.poses, 7 * frame);
  for (const o of obstacles) if (o.moving) setPose(o.mesh, o.poses, 7 * frame);
  for (const v of voxelMaps) if (v.moving) setPose(v.mesh, v.poses, 7 * frame);
  const active = data.activeGoal[frame];
  goals.forEach((g, i) => {
    g.material.opacity = i === active ? 1 : 0.35;
    g.group.scale.setScalar(i === active ? 1.4 : 1);
  });
  travelled.geometry.setDrawRange(0, frame + 1);
  hand.position.set(tracePositions[3 * frame], tracePositions[3 * frame + 1], tracePositions[3 * frame + 2]);
  if (follow.checked) {
    const delta = hand.position.clone().sub(controls.target);
    controls.target.add(delta);
    camera.position.add(delta);
    controls.update();
  }
  const p = data.pairs[frame];
  const n = p.length / 7;
  for (let k = 0; k < n; ++k) {
    pairPositions.set(p.slice(7 * k, 7 * k + 6), 6 * k);
    const ratio = Math.min(1, Math.max(0, p[7 * k + 6] / rho0));
    colour.setHSL(0.33 * ratio, 0.9, 0.45);
    for (const at of [6 * k, 6 * k + 3]) colour.toArray(pairColours, at);
  }
  pairGeometry.setDrawRange(0, 2 * n);
  document.documentElement.dataset.contacts = String(showContacts(frame));
  document.documentElement.dataset.constraintForces = String(showConstraintForces(frame));
  pairGeometry.attributes.position.needsUpdate = true;
  pairGeometry.attributes.color.needsUpdate = true;
  slider.value = String(frame);
  $('time').textContent = `t = ${t.toFixed(3)} s`;
  document.documentElement.dataset.frame = String(frame);
  document.documentElement.dataset.time = String(t);
  for (const plot of plots) drawPlotCursor(plot, t);
  render();
}

function setPlaying(on) {
  playing = on && frameCount > 1;
  $('play').textContent = playing ? '❚❚' : '▶︎';
  if (playing) {
    if (frame >= frameCount - 1) showFrame(0);
    playTime = viewTimes[frame];
    lastClock = performance.now();
    requestAnimationFrame(tick);
  }
}

function tick(now) {
  if (!playing) return;
  playTime += (now - lastClock) / 1000 * Number($('speed').value);
  lastClock = now;
  const k = frameAt(playTime);
  if (k !== frame) showFrame(k);
  if (frame >= frameCount - 1) { setPlaying(false); return; }
  requestAnimationFrame(tick);
}

$('play').addEventListener('click', () => setPlaying(!playing));
$('step-back').addEventListener('click', () => { setPlaying(false); showFrame(frame - 1); });
$('step-forward').addEventListener('click', () => { setPlaying(false); showFrame(frame + 1); });
slider.addEventListener('input', () => { showFrame(Number(slider.value)); playTime = viewTimes[frame]; });
follow.addEventListener('change', () => showFrame(frame));
controls.addEventListener('change', render);
window.addEventListener('keydown', (e) => {
  if (e.target instanceof HTMLInputElement && e.target.type !== 'range' && e.target.type !== 'checkbox') return;
  if (e.key === ' ') { e.preventDefault(); setPlaying(!playing); }
  if (e.key === 'ArrowLeft') { e.preventDefault(); setPlaying(false); showFrame(frame - 1); }
  if (e.key === 'ArrowRight') { e.preventDefault(); setPlaying(false); showFrame(frame + 1); }
});
for (const plot of plots) {  // click or drag on a plot to move the time
  const seek = (e) => {
    const { x } = plotGeometry(plot);
    const r = plot.area.getBoundingClientRect();
    const t = tStart + (e.clientX - r.left - x(tStart)) / (x(tEnd) - x(tStart)) * (tEnd - tStart);
    showFrame(frameAt(t));
    playTime = viewTimes[frame];
  };
  plot.area.addEventListener('pointerdown', (e) => { plot.area.setPointerCapture(e.pointerId); seek(e); });
  plot.area.addEventListener('pointermove', (e) => { if (e.buttons) seek(e); });
}

const rows = $('event-rows');
for (const e of data.events) {
  const row = rows.insertRow();
  row.insertCell().textContent = e.time.toFixed(3);
  const kind = row.insertCell();
  kind.textContent = e.kind;
  kind.style.color = EVENT_COLOURS[e.kind] || '#444';
  row.insertCell().textContent = e.text;
  row.addEventListener('click', () => { setPlaying(false); showFrame(frameAt(e.time)); });
}
if (!data.events.length) $('events').hidden = true;

function layout() {
  const w = canvas.clientWidth, h = canvas.clientHeight;
  if (renderer) renderer.setSize(w, h, false);
  camera.aspect = w / Math.max(1, h);
  camera.updateProjectionMatrix();
  for (const plot of plots) drawPlotBase(plot);
  const r = canvas.getBoundingClientRect();
  canvas.dataset.rect = [r.left, r.top, r.width, r.height].map(Math.round).join(',');
  showFrame(frame);
}
new ResizeObserver(layout).observe($('view'));

// #t=SECONDS opens the page paused at that time (links from reports, the headless test).
function fromHash() {
  const m = /(?:^#|&)t=([-+0-9.eE]+)/.exec(location.hash);
  if (m) { setPlaying(false); showFrame(frameAt(Number(m[1]))); }
}
window.addEventListener('hashchange', fromHash);
layout();
fromHash();
document.documentElement.dataset.ready = 'true';
document.documentElement.dataset.loadMs = String(Math.round(performance.now()));  // since navigation
