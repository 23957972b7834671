// origami-spring studio page: controls -> server (validated there) -> 3D view, flat pattern, readouts, curves.
// Every number comes from the server (the library); the page only draws. Units: mm, N, rad (shown in degrees).
import * as THREE from "three";
import { OrbitControls } from "three/addons/controls/OrbitControls.js";

const RIBBON_COLOURS = [0x4e79a7, 0xf28e2b, 0x59a14f, 0xe15759, 0x76b7b2, 0xedc948, 0xb07aa1, 0xff9da7, 0x9c755f, 0xbab0ac, 0x86bcb6, 0xd37295];
const HIGHLIGHT = new THREE.Color(0xffff33);
const CREASE = { 0: [0.25, 0.25, 0.25], 1: [0.85, 0.1, 0.1], 2: [0.1, 0.25, 0.9] }; // B, M, V
const $ = (id) => document.getElementById(id);
const client = (() => {
  let id = sessionStorage.getItem("studio-client");
  if (!id) {
    const b = new Uint8Array(12);
    crypto.getRandomValues(b);
    id = Array.from(b, (x) => x.toString(16).padStart(2, "0")).join("");
    sessionStorage.setItem("studio-client", id);
  }
  return id;
})();

// ---- binary messages (studio/packing.py) -------------------------------------------------
const TYPED = { float32: Float32Array, int32: Int32Array, uint8: Uint8Array };
function unpack(buffer) {
  const n = new DataView(buffer).getUint32(0, true);
  const header = JSON.parse(new TextDecoder().decode(new Uint8Array(buffer, 4, n)));
  const base = 4 + n;
  const arrays = {};
  for (const e of header.arrays) {
    const count = e.shape.reduce((a, b) => a * b, 1);
    arrays[e.name] = { data: new TYPED[e.dtype](buffer, base + e.offset, count), shape: e.shape };
  }
  return { header, arrays };
}

// ---- state ---------------------------------------------------------------------------------
const S = {
  mesh: null, curves: null, state: null, seq: 0, drawnSeq: 0, hovered: -1, mode: "model",
  sim: { runId: null, source: null, points: [], z0: null, frame: null },
  frameTimes: [], pendingInput: new Map(), errors: 0,
};
window.studio = S; // read by the browser tests and the benchmark

function designParams() {
  const p = new URLSearchParams();
  p.set("type", $("type").value.trim());
  p.set("r0", $("r0").value);
  p.set("cells", $("cells").value);
  p.set("youngs_modulus", $("youngs_modulus").value);
  p.set("poisson", $("poisson").value);
  p.set("thickness", $("thickness").value);
  p.set("description", $("description").value);
  p.set("z", $("z").value);
  return p;
}

function showError(message) {
  const el = $("error");
  if (message) { el.textContent = message; el.hidden = false; S.errors += 1; } else { el.textContent = ""; el.hidden = true; }
}

async function fetchChecked(url, options) {
  const r = await fetch(url, options);
  if (!r.ok) {
    let detail = `${r.status} ${r.statusText}`;
    try { detail = (await r.json()).detail; } catch (e) { /* not JSON */ }
    throw new Error(detail);
  }
  return r;
}

// ---- 3D view -------------------------------------------------------------------------------
const view = $("view3d");
const renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
renderer.setPixelRatio(window.devicePixelRatio || 1);
view.appendChild(renderer.domElement);
const scene = new THREE.Scene();
scene.background = new THREE.Color(0xffffff);
const camera = new THREE.PerspectiveCamera(35, 1, 0.1, 1e5);
camera.up.set(0, 0, 1);
const controls = new OrbitControls(camera, renderer.domElement);
scene.add(new THREE.AmbientLight(0xffffff, 1.2));
const sun = new THREE.DirectionalLight(0xffffff, 1.8);
sun.position.set(1, -2, 3);
scene.add(sun);
const surface = new THREE.Mesh(
  new THREE.BufferGeometry(),
  new THREE.MeshLambertMaterial({ vertexColors: true, side: THREE.DoubleSide, polygonOffset: true, polygonOffsetFactor: 1, polygonOffsetUnits: 1 }),
);
const creases = new THREE.LineSegments(new THREE.BufferGeometry(), new THREE.LineBasicMaterial({ vertexColors: true }));
scene.add(surface, creases);
let tri = null; // {face: Int32Array per triangle, corners: Int32Array (T*3) polygon corner -> (face, m)}

function resize() {
  const w = view.clientWidth, h = view.clientHeight;
  renderer.setSize(w, h, false);
  renderer.domElement.style.width = w + "px";
  renderer.domElement.style.height = h + "px";
  camera.aspect = w / h;
  camera.updateProjectionMatrix();
  requestDraw();
}

let drawQueued = false;
function requestDraw() {
  if (drawQueued) return;
  drawQueued = true;
  requestAnimationFrame((t) => {
    drawQueued = false;
    controls.update();
    renderer.render(scene, camera);
    const seq = S.drawnSeq;
    const t0 = S.pendingInput.get(seq);
    if (t0 !== undefined) { S.frameTimes.push(t - t0); S.pendingInput.delete(seq); }
  });
}
controls.addEventListener("change", requestDraw);

function buildSurface(mesh) {
  const fv = mesh.arrays.faces_vertices, F = fv.shape[0], P = fv.shape[1];
  const T = F * (P - 2);
  const face = new Int32Array(T), corner = new Int32Array(T * 3);
  let t = 0;
  for (let f = 0; f < F; f++) for (let m = 1; m < P - 1; m++, t++) {
    face[t] = f;
    corner[3 * t] = f * P; corner[3 * t + 1] = f * P + m; corner[3 * t + 2] = f * P + m + 1;
  }
  tri = { face, corner, F, P };
  const g = new THREE.BufferGeometry();
  g.setAttribute("position", new THREE.BufferAttribute(new Float32Array(T * 9), 3));
  g.setAttribute("color", new THREE.BufferAttribute(new Float32Array(T * 9), 3));
  surface.geometry.dispose();
  surface.geometry = g;
  const ev = mesh.arrays.edges_vertices.data, E = mesh.arrays.edges_vertices.shape[0];
  const lg = new THREE.BufferGeometry();
  lg.setAttribute("position", new THREE.BufferAttribute(new Float32Array(E * 6), 3));
  const lc = new Float32Array(E * 6), asg = mesh.arrays.edges_assignment.data;
  for (let e = 0; e < E; e++) { const c = CREASE[asg[e]]; lc.set(c, 6 * e); lc.set(c, 6 * e + 3); }
  lg.setAttribute("color", new THREE.BufferAttribute(lc, 3));
  creases.geometry.dispose();
  creases.geometry = lg;
  creases.userData.edges = ev;
}

function faceColour(f, energy, maxEnergy) {
  if (f === S.hovered) return HIGHLIGHT;
  if (energy) return viridis(maxEnergy > 0 ? energy[f] / maxEnergy : 0);
  return new THREE.Color(RIBBON_COLOURS[S.mesh.arrays.faces_ribbon.data[f] % RIBBON_COLOURS.length]);
}

function paintSurface() {
  const col = surface.geometry.getAttribute("color");
  const energy = S.mode === "simulated" && S.sim.frame ? S.sim.frame.energy : null;
  let maxE = 0;
  if (energy) for (const v of energy) maxE = Math.max(maxE, v);
  const cache = new Map();
  for (let t = 0; t < tri.face.length; t++) {
    const f = tri.face[t];
    let c = cache.get(f);
    if (!c) { c = faceColour(f, energy, maxE); cache.set(f, c); }
    for (let j = 0; j < 3; j++) col.setXYZ(3 * t + j, c.r, c.g, c.b);
  }
  col.needsUpdate = true;
}

// positions: coords (V*3 floats) and per-facet vertex ids (F*P ints)
function placeSurface(coords, facesVertices) {
  const pos = surface.geometry.getAttribute("position"), arr = pos.array;
  for (let i = 0; i < tri.corner.length; i++) {
    const v = facesVertices[tri.corner[i]];
    arr[3 * i] = coords[3 * v]; arr[3 * i + 1] = coords[3 * v + 1]; arr[3 * i + 2] = coords[3 * v + 2];
  }
  pos.needsUpdate = true;
  surface.geometry.computeVertexNormals();
  surface.geometry.computeBoundingSphere();
}

function placeCreases(coords) {
  const ev = creases.userData.edges, arr = creases.geometry.getAttribute("position").array;
  for (let i = 0; i < ev.length; i++) {
    const v = ev[i];
    arr[3 * i] = coords[3 * v]; arr[3 * i + 1] = coords[3 * v + 1]; arr[3 * i + 2] = coords[3 * v + 2];
  }
  creases.geometry.getAttribute("position").needsUpdate = true;
  creases.geometry.computeBoundingSphere();
}

function showModelFrame(coords) {
  S.mode = "model";
  creases.visible = true;
  placeSurface(coords, S.mesh.arrays.faces_vertices.data);
  placeCreases(coords);
  paintSurface();
}

function springHeight(c) {
  let zmax = 0, rmax = 0;
  for (let i = 0; i < c.length; i += 3) { zmax = Math.max(zmax, c[i + 2]); rmax = Math.max(rmax, Math.hypot(c[i], c[i + 1])); }
  return [zmax, rmax];
}

// Fit the view to the spring; on a slider move (keep = true) only when it outgrew or shrank a lot, keeping the view direction.
function fitCamera(coords, keep) {
  const [zmax, rmax] = springHeight(coords);
  if (keep && S.fitHeight && zmax < S.fitHeight * 1.2 && zmax > S.fitHeight * 0.5) return;
  S.fitHeight = Math.max(zmax, 1e-6);
  const size = Math.max(zmax * 1.05, rmax * 3, 30);
  const dir = keep ? camera.position.clone().sub(controls.target).normalize() : new THREE.Vector3(0.9, -1.3, 0.6).normalize();
  controls.target.set(0, 0, zmax / 2);
  camera.position.copy(controls.target).addScaledVector(dir, size * 1.68);
  camera.near = size / 100; camera.far = size * 20;
  camera.updateProjectionMatrix();
}

// ---- flat crease pattern (2D canvas, the same facet ids) ----------------------------------------
const flat = $("flat");
let flatFit = null;
function drawFlat() {
  if (!S.mesh) return;
  const dpr = window.devicePixelRatio || 1;
  const w = flat.clientWidth, h = flat.clientHeight;
  flat.width = Math.round(w * dpr); flat.height = Math.round(h * dpr);
  const ctx = flat.getContext("2d");
  ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
  ctx.clearRect(0, 0, w, h);
  const xy = S.mesh.arrays.flat_vertices_coords.data, fv = S.mesh.arrays.flat_faces_vertices;
  let x0 = Infinity, y0 = Infinity, x1 = -Infinity, y1 = -Infinity;
  for (let i = 0; i < xy.length; i += 2) { x0 = Math.min(x0, xy[i]); x1 = Math.max(x1, xy[i]); y0 = Math.min(y0, xy[i + 1]); y1 = Math.max(y1, xy[i + 1]); }
  const s = Math.min((w - 10) / (x1 - x0), (h - 10) / (y1 - y0));
  flatFit = { s, ox: 5 - x0 * s, oy: h - 5 + y0 * s };
  const X = (i) => flatFit.ox + xy[2 * i] * s, Y = (i) => flatFit.oy - xy[2 * i + 1] * s;
  const F = fv.shape[0], P = fv.shape[1], ribbon = S.mesh.arrays.faces_ribbon.data;
  for (let f = 0; f < F; f++) {
    ctx.beginPath();
    for (let m = 0; m < P; m++) { const v = fv.data[f * P + m]; m ? ctx.lineTo(X(v), Y(v)) : ctx.moveTo(X(v), Y(v)); }
    ctx.closePath();
    ctx.fillStyle = f === S.hovered ? "#ffff33" : "#" + new THREE.Color(RIBBON_COLOURS[ribbon[f] % RIBBON_COLOURS.length]).lerp(new THREE.Color(1, 1, 1), 0.55).getHexString();
    ctx.fill();
  }
  const ev = S.mesh.arrays.flat_edges_vertices.data, asg = S.mesh.arrays.edges_assignment.data;
  for (let e = 0; e < asg.length; e++) {
    const c = CREASE[asg[e]];
    ctx.strokeStyle = `rgb(${c.map((v) => Math.round(v * 255)).join(",")})`;
    ctx.setLineDash(asg[e] === 1 ? [6, 3] : asg[e] === 2 ? [2, 2] : []);
    ctx.lineWidth = asg[e] ? 1.2 : 1;
    ctx.beginPath(); ctx.moveTo(X(ev[2 * e]), Y(ev[2 * e])); ctx.lineTo(X(ev[2 * e + 1]), Y(ev[2 * e + 1])); ctx.stroke();
  }
  ctx.setLineDash([]);
}

function flatFaceAt(px, py) {
  if (!flatFit) return -1;
  const x = (px - flatFit.ox) / flatFit.s, y = (flatFit.oy - py) / flatFit.s;
  const xy = S.mesh.arrays.flat_vertices_coords.data, fv = S.mesh.arrays.flat_faces_vertices;
  const F = fv.shape[0], P = fv.shape[1];
  for (let f = 0; f < F; f++) {
    let inside = false;
    for (let m = 0, n = P - 1; m < P; n = m++) {
      const a = fv.data[f * P + m], b = fv.data[f * P + n];
      const ya = xy[2 * a + 1], yb = xy[2 * b + 1];
      if ((ya > y) !== (yb > y) && x < ((xy[2 * b] - xy[2 * a]) * (y - ya)) / (yb - ya) + xy[2 * a]) inside = !inside;
    }
    if (inside) return f;
  }
  return -1;
}

function setHovered(f) {
  if (f === S.hovered || !S.mesh) return;
  S.hovered = f;
  const k = S.mesh.header.k;
  $("hover").textContent = f < 0 ? "facet: –" : `facet ${f}: ribbon ${S.mesh.arrays.faces_ribbon.data[f]}, polygon ${Math.floor(f / k)} of its ribbon`;
  paintSurface();
  drawFlat();
  requestDraw();
}
flat.addEventListener("mousemove", (ev) => { const r = flat.getBoundingClientRect(); setHovered(flatFaceAt(ev.clientX - r.left, ev.clientY - r.top)); });
flat.addEventListener("mouseleave", () => setHovered(-1));
const raycaster = new THREE.Raycaster();
renderer.domElement.addEventListener("mousemove", (ev) => {
  if (!tri) return;
  const r = renderer.domElement.getBoundingClientRect();
  const p = new THREE.Vector2(((ev.clientX - r.left) / r.width) * 2 - 1, -((ev.clientY - r.top) / r.height) * 2 + 1);
  raycaster.setFromCamera(p, camera);
  const hit = raycaster.intersectObject(surface, false)[0];
  setHovered(hit ? tri.face[hit.faceIndex] : -1);
});
renderer.domElement.addEventListener("mouseleave", () => setHovered(-1));

// ---- readouts and curves -------------------------------------------------------------------
const DEG = 180 / Math.PI;
const fmt = (v, d = 3) => (v === null || v === undefined ? "–" : Number(v).toFixed(d));
function showReadouts(st) {
  const m = st.mechanics;
  const rows = [
    ["type", `${st.type}, n = ${st.cells}, r0 = ${fmt(st.r0_mm, 2)} mm`],
    ["z~", fmt(st.z, 3)],
    ["radius r, mm", fmt(st.radius_mm, 3)],
    ["twist per cell (paper), °", fmt(st.twist_per_cell_rad.paper * DEG, 2)],
    ["twist per cell (geometric), °", fmt(st.twist_per_cell_rad.geometric * DEG, 2)],
    ["total twist (paper), °", fmt(st.twist_rad.paper * DEG, 2)],
    ["total twist (geometric), °", fmt(st.twist_rad.geometric * DEG, 2)],
    ["length (paper), mm", fmt(st.length_mm.paper, 2)],
    ["length (geometric), mm", fmt(st.length_mm.geometric, 2)],
    [`force (${st.description}), N`, m ? fmt(m.force_N, 4) : "–"],
    [`stiffness (${st.description}), N/mm`, m ? fmt(m.stiffness_N_per_mm, 4) : "–"],
    [`stored energy from z~0 (${st.description}), mJ`, m ? fmt(m.energy_mJ, 3) : "–"],
    ["mass, g", fmt(st.mass_g, 3)],
  ];
  const body = $("readouts").tBodies[0];
  body.replaceChildren(...rows.map(([k, v]) => { const tr = document.createElement("tr"); tr.innerHTML = `<td>${k}</td><td></td>`; tr.lastChild.textContent = v; return tr; }));
  body.rows[5].lastChild.id = "twist-total-paper";
  body.rows[6].lastChild.id = "twist-total-geometric";
  $("mechanics-note").textContent = st.mechanics_note;
}

// The z~ -> stretch map comes from the server (Design.length_scale_mm, Eq. 5): x = z~ * dz/dz~.
function toAxis(z) { return $("axis").value === "mm" ? z * S.mesh.header.length_scale_mm[$("description").value] : z; }

function plot(canvasId, title, series, marker) {
  const cv = $(canvasId), ctx = cv.getContext("2d"), W = cv.width, H = cv.height, L = 48, R = 8, T = 18, B = 26;
  ctx.clearRect(0, 0, W, H);
  let xs = [], ys = [];
  for (const s of series) for (let i = 0; i < s.x.length; i++) if (s.y[i] !== null) { xs.push(s.x[i]); ys.push(s.y[i]); }
  if (!xs.length) { ctx.fillText(title + ": no model for this type", L, H / 2); return; }
  let x0 = Math.min(...xs), x1 = Math.max(...xs), y0 = Math.min(...ys, 0), y1 = Math.max(...ys);
  if (y1 === y0) y1 = y0 + 1;
  const X = (x) => L + ((x - x0) / (x1 - x0 || 1)) * (W - L - R), Y = (y) => H - B - ((y - y0) / (y1 - y0)) * (H - T - B);
  ctx.strokeStyle = "#999"; ctx.lineWidth = 1; ctx.strokeRect(L, T, W - L - R, H - T - B);
  ctx.fillStyle = "#222"; ctx.font = "11px system-ui";
  ctx.fillText(title, L, 12);
  ctx.fillText(fmt(y1, 2), 2, T + 8); ctx.fillText(fmt(y0, 2), 2, H - B);
  ctx.fillText(fmt(x0, 2), L, H - 8); ctx.fillText(fmt(x1, 2), W - R - 30, H - 8);
  ctx.fillText($("axis").value === "mm" ? "stretch, mm" : "z~", W / 2, H - 8);
  for (const s of series) {
    ctx.strokeStyle = s.colour; ctx.fillStyle = s.colour; ctx.lineWidth = s.dots ? 1 : 1.6;
    ctx.beginPath();
    let pen = false;
    for (let i = 0; i < s.x.length; i++) {
      if (s.y[i] === null) { pen = false; continue; }
      if (s.dots) { ctx.fillRect(X(s.x[i]) - 2, Y(s.y[i]) - 2, 4, 4); continue; }
      pen ? ctx.lineTo(X(s.x[i]), Y(s.y[i])) : ctx.moveTo(X(s.x[i]), Y(s.y[i]));
      pen = true;
    }
    if (!s.dots) ctx.stroke();
  }
  if (marker && marker.y !== null) { ctx.fillStyle = "#000"; ctx.beginPath(); ctx.arc(X(marker.x), Y(marker.y), 4, 0, 2 * Math.PI); ctx.fill(); }
}

function interp(zs, ys, z) {
  for (let i = 1; i < zs.length; i++) if (zs[i] >= z) { const t = (z - zs[i - 1]) / (zs[i] - zs[i - 1]); return ys[i - 1] === null || ys[i] === null ? null : ys[i - 1] + t * (ys[i] - ys[i - 1]); }
  return ys[ys.length - 1];
}

function drawPlots() {
  const c = S.curves, st = S.state;
  if (!c || !st || !S.mesh) return;
  const desc = $("description").value, x = c.z.map(toAxis), xm = toAxis(st.z);
  const tw = (a) => a.map((v) => (v === null ? null : v * DEG));
  const twistSeries = [
    { x, y: tw(c.twist_rad.paper), colour: "#1f77b4" },
    { x, y: tw(c.twist_rad.geometric), colour: "#9467bd" },
  ];
  const forceSeries = c.force_N ? [{ x, y: c.force_N[desc], colour: "#d62728" }] : [];
  const pts = S.sim.points;
  if (pts.length) {
    const base = interp(c.z, c.twist_rad[desc], S.sim.z0); // the solver's twist is counted from the free state
    twistSeries.push({ x: pts.map((p) => toAxis(p.z)), y: pts.map((p) => (p.twist_rad + base) * DEG), colour: "#ff7f0e", dots: true });
    forceSeries.push({ x: pts.map((p) => toAxis(p.z)), y: pts.map((p) => p.force_N), colour: "#2ca02c", dots: true });
  }
  plot("plot-twist", "total twist, ° (paper blue, geometric purple, simulated orange)", twistSeries, { x: xm, y: st.twist_rad[desc] * DEG });
  plot("plot-radius", "radius r, mm", [{ x, y: c.radius_mm, colour: "#17becf" }], { x: xm, y: st.radius_mm });
  plot("plot-force", `force, N (model ${desc} red, simulated green)`, forceSeries, st.mechanics ? { x: xm, y: st.mechanics.force_N } : null);
}

function updateSliderLabel() {
  const z = Number($("z").value);
  $("slider-label").textContent = $("axis").value === "mm" ? "stretch, mm" : "z~";
  $("z-value").textContent = S.mesh && $("axis").value === "mm" ? `${toAxis(z).toFixed(2)} mm (z~ = ${z.toFixed(3)})` : z.toFixed(3);
}

function updateDownloads() {
  const p = designParams().toString();
  const formats = ["svg", "dxf", "pdf", "fold", "glb", "stl", "csv"];
  $("downloads").replaceChildren(...formats.map((f) => { const a = document.createElement("a"); a.href = `/api/downloads/${f}?${p}`; a.textContent = f.toUpperCase(); a.download = ""; a.id = `download-${f}`; return a; }));
}

// ---- loading ---------------------------------------------------------------------------------
async function loadDesign() {
  const seq = ++S.seq, p = designParams();
  try {
    const [meshR, curvesR, stateR] = await Promise.all([
      fetchChecked(`/api/mesh?${p}`), fetchChecked(`/api/curves?${p}`), fetchChecked(`/api/state?${p}`),
    ]);
    const [buf, curves, st] = [await meshR.arrayBuffer(), await curvesR.json(), await stateR.json()];
    if (seq !== S.seq) return;
    showError(null);
    S.mesh = unpack(buf); S.curves = curves; S.state = st; S.hovered = -1;
    buildSurface(S.mesh);
    showModelFrame(S.mesh.arrays.vertices_coords.data);
    fitCamera(S.mesh.arrays.vertices_coords.data, false);
    S.drawnSeq = seq;
    showReadouts(st); drawFlat(); drawPlots(); updateSliderLabel(); updateDownloads();
    requestDraw();
    $("status").textContent = `${st.type}: ${S.mesh.arrays.faces_vertices.shape[0]} facets`;
  } catch (e) {
    if (seq === S.seq) showError(e.message);
  }
}

async function moveSlider(t0) {
  const seq = ++S.seq, p = designParams();
  S.pendingInput.set(seq, t0);
  updateSliderLabel();
  // the geometry is drawn as soon as its frame arrives; the readouts follow with their own request
  const readouts = fetchChecked(`/api/state?${p}`).then((r) => r.json());
  try {
    const fr = unpack(await (await fetchChecked(`/api/frame?${p}`)).arrayBuffer());
    if (seq !== S.seq) { S.pendingInput.delete(seq); return; }
    showModelFrame(fr.arrays.vertices_coords.data);
    fitCamera(fr.arrays.vertices_coords.data, true);
    S.drawnSeq = seq;
    requestDraw();
    const st = await readouts;
    if (seq !== S.seq) return;
    showError(null);
    S.state = st;
    showReadouts(st); drawPlots(); updateDownloads();
  } catch (e) {
    S.pendingInput.delete(seq);
    readouts.catch(() => null);
    if (seq === S.seq) showError(e.message);
  }
}

// ---- simulate ----------------------------------------------------------------------------------
function simBody() {
  return JSON.stringify({
    type: $("type").value.trim(), r0: Number($("r0").value), cells: Number($("sim-cells").value),
    youngs_modulus: Number($("youngs_modulus").value), poisson: Number($("poisson").value), thickness: Number($("thickness").value),
    z_target: Number($("sim-z").value), steps: Number($("sim-steps").value),
  });
}

function simEnded(text) {
  $("simulate").disabled = false; $("cancel").disabled = true;
  $("sim-status").textContent = text;
  if (S.sim.source) { S.sim.source.close(); S.sim.source = null; }
}

async function simulate() {
  if (S.sim.source) S.sim.source.close();
  $("sim-status").textContent = "starting…";
  S.sim = { runId: null, source: null, points: [], z0: null, frame: null, started: performance.now(), firstProgress: null, firstPoint: null };
  $("scrub").disabled = true; $("sim-progress").value = 0;
  drawPlots();
  let run;
  try {
    run = await (await fetchChecked(`/api/runs?client=${client}`, { method: "POST", headers: { "Content-Type": "application/json" }, body: simBody() })).json();
  } catch (e) { showError(e.message); return; }
  showError(null);
  S.sim.runId = run.run_id; S.sim.z0 = run.z0;
  $("simulate").disabled = true; $("cancel").disabled = false; $("sim-status").textContent = "running…";
  const src = new EventSource(`/api/runs/${run.run_id}/events?client=${client}`);
  S.sim.source = src;
  src.addEventListener("progress", (ev) => {
    if (S.sim.firstProgress === null) S.sim.firstProgress = performance.now() - S.sim.started;
    $("sim-progress").value = JSON.parse(ev.data).fraction;
  });
  src.addEventListener("point", (ev) => {
    if (S.sim.firstPoint === null) S.sim.firstPoint = performance.now() - S.sim.started;
    S.sim.points.push(JSON.parse(ev.data));
    $("scrub").max = S.sim.points.length - 1;
    drawPlots();
  });
  src.addEventListener("done", (ev) => {
    const d = JSON.parse(ev.data);
    $("sim-progress").value = 1;
    simEnded(d.complete ? `done: ${d.points} points` : `stopped early (${d.points} converged points kept): ${d.message}`);
    $("scrub").disabled = false; $("scrub").value = $("scrub").max;
    scrub();
  });
  src.addEventListener("error", (ev) => {
    if (ev.data) { simEnded("error"); showError(JSON.parse(ev.data).message); }
  });
  src.addEventListener("cancelled", () => simEnded("cancelled"));
}

async function cancel() {
  if (!S.sim.runId) return;
  try { await fetchChecked(`/api/runs/${S.sim.runId}?client=${client}`, { method: "DELETE" }); } catch (e) { showError(e.message); }
  simEnded("cancelled");
}

async function scrub() {
  const i = Number($("scrub").value), pt = S.sim.points[i];
  if (!pt || !S.sim.runId) return;
  $("scrub-value").textContent = `point ${i}: z~ = ${pt.z.toFixed(3)}, F = ${pt.force_N.toFixed(3)} N`;
  try {
    const fr = unpack(await (await fetchChecked(`/api/runs/${S.sim.runId}/frames/${i}?client=${client}`)).arrayBuffer());
    const fn = fr.arrays.facet_nodes;
    if (!tri || fn.shape[0] !== tri.F) { $("scrub-value").textContent += " (load the simulated design to view it: cells = sim cells)"; return; }
    S.mode = "simulated"; S.sim.frame = { energy: fr.arrays.energy.data };
    creases.visible = false;
    placeSurface(fr.arrays.x.data, fn.data);
    paintSurface();
    requestDraw();
  } catch (e) { showError(e.message); }
}

function viridis(t) {
  const stops = [[0.267, 0.005, 0.329], [0.229, 0.322, 0.546], [0.128, 0.567, 0.551], [0.369, 0.789, 0.383], [0.993, 0.906, 0.144]];
  const x = Math.min(Math.max(t, 0), 1) * (stops.length - 1), i = Math.min(Math.floor(x), stops.length - 2), f = x - i;
  const a = stops[i], b = stops[i + 1];
  return new THREE.Color(a[0] + f * (b[0] - a[0]), a[1] + f * (b[1] - a[1]), a[2] + f * (b[2] - a[2]));
}

// ---- wiring ------------------------------------------------------------------------------------
for (const id of ["type", "r0", "cells", "youngs_modulus", "poisson", "thickness"]) $(id).addEventListener("change", loadDesign);
$("description").addEventListener("change", () => moveSlider(performance.now()));
$("axis").addEventListener("change", () => { updateSliderLabel(); drawPlots(); });
$("z").addEventListener("input", (ev) => moveSlider(ev.timeStamp));
$("simulate").addEventListener("click", simulate);
$("cancel").addEventListener("click", cancel);
$("scrub").addEventListener("input", scrub);
window.addEventListener("resize", () => { resize(); drawFlat(); });
resize();
loadDesign().then(() => { S.ready = true; });
