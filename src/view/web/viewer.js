// The page of `topomap view`: two linked 3-D panels (source, target), the fundamental domain,
// homotopy controls and feature picking. Data come from the server as binary arrays
// (meshdata.js parseBlob); nothing is loaded from the network.
import * as THREE from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';
import { parseBlob, fitting, fitted, adjacency, shortestPath, faceDistortion, vertexMean, heat } from './meshdata.js';

const $ = (id) => document.getElementById(id);

// Every first request starts at once, before the WebGL contexts are made (which takes a while
// with a software renderer); the map's arrays arrive meanwhile.
const moduleStart = performance.now() / 1000;
const prefetched = new Map(['/api/state', '/api/input/source.bin', '/api/input/target.bin', '/api/metamesh.bin'].map((u) => [u, fetch(u)]));
// Times are seconds since the navigation started (performance.now()'s origin).
const stats = { phases: {}, frames: 0, loadSeconds: null, hoverFrames: 0, hoverMsMax: 0, hoverMsTotal: 0, renders: 0, errors: [] };
let state = null;      // /api/state
let inputs = null;     // [source, target]: {positions, faces, file_vertex, fit, shown, adj, byFile}
let map = null;        // {source, target, color, faces, domain, heat, ...}
let cuts = null;       // cuts.json
let display = 'map';   // 'map' or 'inputs'
let morph = 1;

function setStatus(text, error = false) {
  const s = $('status');
  s.textContent = text;
  s.classList.toggle('error', error);
}

async function fetchOk(url, options) {
  const early = !options && prefetched.get(url);
  if (early) prefetched.delete(url);
  const r = await (early || fetch(url, options));
  if (!r.ok) throw new Error((await r.text()).trim() || `${url}: HTTP ${r.status}`);
  return r;
}

// ---------------------------------------------------------------- panels
// One WebGL canvas under both panels (one context: making one is slow with a software renderer),
// one camera: the panels' views are linked by construction. Each panel draws its own scene into
// its half; overlays (cursor markers) are 2-D canvases per panel.
const glCanvas = $('gl');
const renderer = new THREE.WebGLRenderer({ canvas: glCanvas, antialias: false, preserveDrawingBuffer: true });
renderer.setPixelRatio(1);
renderer.setClearColor(0xffffff);
const camera = new THREE.PerspectiveCamera(35, 1, 0.05, 50);
camera.position.set(0, 0, 4.2);
const controls = new OrbitControls(camera, glCanvas);
controls.enableDamping = false;

class Panel {
  constructor(element, side) {
    this.element = element;
    this.side = side;
    this.overlay = element.querySelector('canvas.overlay');
    this.scene = new THREE.Scene();
    this.scene.add(new THREE.HemisphereLight(0xffffff, 0x555555, 2.2));
    this.light = new THREE.DirectionalLight(0xffffff, 1.2);
    this.scene.add(this.light);
    this.group = new THREE.Group();
    this.scene.add(this.group);
    this.pickScene = new THREE.Scene();
    this.pickTarget = null;
    this.ids = null;        // the id buffer: provoking vertex + 1 per pixel (0: background)
    this.idsStale = true;
    this.shown = null;      // {positions, faces, byLast}: what the panel shows
    this.x = 0;             // its left edge in the canvas
    this.width = 1;
    this.height = 1;
  }

  resize() {
    this.x = this.element.offsetLeft;
    this.width = Math.max(1, this.element.clientWidth);
    this.height = Math.max(1, this.element.clientHeight);
    this.overlay.width = this.width;
    this.overlay.height = this.height;
    this.idsStale = true;
  }

  render() {
    camera.aspect = this.width / this.height;
    camera.updateProjectionMatrix();
    this.light.position.copy(camera.position).add(new THREE.Vector3(1, 2, 0).applyQuaternion(camera.quaternion));
    renderer.setViewport(this.x, 0, this.width, this.height);
    renderer.setScissor(this.x, 0, this.width, this.height);
    renderer.setScissorTest(true);
    renderer.render(this.scene, camera);
    renderer.setScissorTest(false);
    stats.renders += 1;
    this.idsStale = true;
  }

  // What is under every pixel, rendered once per view (hovering then costs a lookup).
  pickIds() {
    if (!this.idsStale && this.ids) return this.ids;
    const w = this.width, h = this.height;
    if (!this.pickTarget || this.pickTarget.width !== w || this.pickTarget.height !== h) {
      if (this.pickTarget) this.pickTarget.dispose();
      this.pickTarget = new THREE.WebGLRenderTarget(w, h);
      this.ids = new Uint8Array(4 * w * h);
    }
    camera.aspect = w / h;
    camera.updateProjectionMatrix();
    renderer.setRenderTarget(this.pickTarget);
    renderer.setClearColor(0x000000, 0);
    renderer.clear();
    renderer.render(this.pickScene, camera);
    renderer.readRenderTargetPixels(this.pickTarget, 0, 0, w, h, this.ids);
    renderer.setRenderTarget(null);
    renderer.setClearColor(0xffffff, 1);
    this.idsStale = false;
    return this.ids;
  }

  // The face under pixel (x, y), or -1: of the faces sharing the pixel's provoking vertex, the
  // one the ray meets first (the nearest to the ray when rounding misses them all).
  faceAt(x, y) {
    const ids = this.pickIds();
    const w = this.width, h = this.height;
    if (!this.shown || x < 0 || y < 0 || x >= w || y >= h) return -1;
    const i = 4 * ((h - 1 - Math.floor(y)) * w + Math.floor(x));
    const v = (ids[i] | (ids[i + 1] << 8) | (ids[i + 2] << 16) | (ids[i + 3] << 24)) - 1;
    if (v < 0) return -1;
    const { start, list } = this.shown.byLast;
    if (start[v + 1] - start[v] === 1) return list[start[v]];
    const ray = this.ray(x + 0.5, y + 0.5);
    let best = -1, bestDistance = Infinity, fallback = list[start[v]], fallbackDistance = Infinity;
    const hit = new THREE.Vector3();
    for (let k = start[v]; k < start[v + 1]; ++k) {
      const tri = this.triangle(list[k]);
      if (ray.intersectTriangle(tri[0], tri[1], tri[2], false, hit)) {
        const d = hit.distanceTo(ray.origin);
        if (d < bestDistance) [best, bestDistance] = [list[k], d];
      } else {
        const c = tri[0].clone().add(tri[1]).add(tri[2]).multiplyScalar(1 / 3);
        const d = ray.distanceSqToPoint(c);
        if (d < fallbackDistance) [fallback, fallbackDistance] = [list[k], d];
      }
    }
    return best >= 0 ? best : fallback;
  }

  // Corner positions of a face as shown in this panel.
  triangle(face) {
    const { positions: P, faces: F } = this.shown;
    return [0, 1, 2].map((k) => {
      const v = F[3 * face + k];
      return new THREE.Vector3(P[3 * v], P[3 * v + 1], P[3 * v + 2]);
    });
  }

  toScreen(p) {
    camera.aspect = this.width / this.height;
    camera.updateProjectionMatrix();
    const v = new THREE.Vector3(p[0], p[1], p[2]).project(camera);
    return [((v.x + 1) / 2) * this.width, ((1 - v.y) / 2) * this.height, v.z];
  }

  ray(x, y) {
    camera.aspect = this.width / this.height;
    camera.updateProjectionMatrix();
    const ndc = new THREE.Vector2((x / this.width) * 2 - 1, 1 - (y / this.height) * 2);
    const r = new THREE.Raycaster();
    r.setFromCamera(ndc, camera);
    return r.ray;
  }
}

const panels = [new Panel($('panel-source'), 0), new Panel($('panel-target'), 1)];
const panelsMade = performance.now() / 1000;
controls.addEventListener('change', () => requestRender());

// The panel under a pointer event, and the point in its coordinates.
function panelAt(e) {
  const r = glCanvas.getBoundingClientRect();
  const x = e.clientX - r.left, y = e.clientY - r.top;
  const p = panels.find((q) => x >= q.x && x < q.x + q.width) || panels[panels.length - 1];
  return { panel: p, x: x - p.x, y };
}

let renderQueued = false;
function requestRender() {
  if (renderQueued) return;
  renderQueued = true;
  requestAnimationFrame(() => {
    renderQueued = false;
    for (const p of panels) p.render();
    drawCursor();
  });
}

function resize() {
  renderer.setSize(glCanvas.clientWidth, glCanvas.clientHeight, false);
  for (const p of panels) p.resize();
}

window.addEventListener('resize', () => {
  resize();
  requestRender();
});

// ---------------------------------------------------------------- geometry
// Picking: the id pass draws the shown geometry itself (indexed, so no larger than the shaded
// pass) with each pixel carrying its triangle's provoking vertex (WebGL's flat varyings come from
// a triangle's last corner; in an indexed draw gl_VertexID is that corner's index). The faces
// whose last corner it is (two on average) are then told apart by intersecting the ray.
const pickMaterial = new THREE.ShaderMaterial({
  glslVersion: THREE.GLSL3,
  side: THREE.DoubleSide,
  vertexShader: `
    flat out int id;
    void main() {
      id = gl_VertexID + 1;
      gl_Position = projectionMatrix * modelViewMatrix * vec4(position, 1.0);
    }`,
  fragmentShader: `
    precision highp int;
    flat in int id; out vec4 colour;
    void main() { colour = vec4(float(id & 255), float((id >> 8) & 255), float((id >> 16) & 255), float((id >> 24) & 255)) / 255.0; }`,
});

// Per vertex, the faces whose last corner it is (compressed rows).
function facesByLastCorner(faces, vertices) {
  const start = new Uint32Array(vertices + 1);
  for (let f = 0; f < faces.length; f += 3) start[faces[f + 2] + 1] += 1;
  for (let v = 0; v < vertices; ++v) start[v + 1] += start[v];
  const next = start.slice(0, vertices), list = new Uint32Array(faces.length / 3);
  for (let f = 0; f < faces.length; f += 3) list[next[faces[f + 2]]++] = f / 3;
  return { start, list };
}

function surfaceMesh(positions, faces, colors) {
  const g = new THREE.BufferGeometry();
  g.setAttribute('position', new THREE.BufferAttribute(positions, 3));
  g.setIndex(new THREE.BufferAttribute(faces, 1));
  if (colors) g.setAttribute('color', new THREE.BufferAttribute(colors, 3, colors instanceof Uint8Array));
  const m = new THREE.MeshLambertMaterial({ vertexColors: !!colors, color: colors ? 0xffffff : 0xd8d4cc, flatShading: true, side: THREE.DoubleSide });
  const mesh = new THREE.Mesh(g, m);
  mesh.frustumCulled = false;  // (the morph moves its vertices in place)
  return mesh;
}

// Polylines as tubes (WebGL lines are one pixel wide), single points as balls.
function tubes(polylines, color, radius = 0.006) {
  const group = new THREE.Group();
  const material = new THREE.MeshLambertMaterial({ color });
  for (const points of polylines) {
    if (points.length === 1) {
      const s = new THREE.Mesh(new THREE.SphereGeometry(3 * radius, 12, 8), material);
      s.position.set(...points[0]);
      group.add(s);
    } else if (points.length > 1) {
      const path = new THREE.CurvePath();
      for (let i = 0; i + 1 < points.length; ++i) path.add(new THREE.LineCurve3(new THREE.Vector3(...points[i]), new THREE.Vector3(...points[i + 1])));
      group.add(new THREE.Mesh(new THREE.TubeGeometry(path, Math.min(4000, 2 * points.length), radius, 6, false), material));
    }
  }
  return group;
}

// ---------------------------------------------------------------- loading
async function loadInputs() {
  inputs = [];
  for (const side of ['source', 'target']) {
    const b = parseBlob(await (await fetchOk(`/api/input/${side}.bin`)).arrayBuffer());
    const fit = fitting(b.positions);
    const byFile = new Map();
    b.file_vertex.forEach((n, v) => byFile.set(n, v));
    inputs.push({ ...b, fit, shown: fitted(b.positions, fit), byFile, adj: null });
  }
}

async function loadMap() {
  map = null;
  cuts = null;
  const response = await fetchOk('/api/metamesh.bin');
  if (response.status === 204 || !state.map || state.map_error) return;
  const b = parseBlob(await response.arrayBuffer());
  const fitS = fitting(b.source), fitT = fitting(b.target);
  map = { ...b, fits: [fitS, fitT], shown: [fitted(b.source, fitS), fitted(b.target, fitT)], heat: null };
  if (state.has_cuts) cuts = await (await fetchOk(`/files/${state.map}/cuts.json`)).json();
}

function distortionColors() {
  if (!map.heat) {
    const V = map.meta.vertices;
    const perVertex = vertexMean(faceDistortion(map.source, map.target, map.faces), map.faces, V);
    const c = new Float32Array(3 * V);
    for (let v = 0; v < V; ++v) c.set(heat(perVertex[v]), 3 * v);
    map.heat = c;
  }
  return map.heat;
}

// The feature curves of the report (file vertex numbers) and the picked ones, as polylines.
function featurePolylines(side, fit) {
  const out = [];
  const list = state.report?.feature_curves_list || [];
  const inp = inputs[side];
  for (const c of list) {
    const ids = side === 0 ? c.source_vertices : c.target_vertices;
    out.push(ids.map((n) => inp.byFile.get(n)).filter((v) => v !== undefined).map((v) => scaled(inp.positions, v, fit)));
  }
  return out;
}

function scaled(positions, v, fit) {
  return [0, 1, 2].map((k) => (positions[3 * v + k] - fit.centre[k]) * fit.scale);
}

// Frees what a panel's group holds on the GPU (the id pass shares the surface's geometry).
function dispose(group) {
  group.traverse((o) => {
    if (o.geometry) o.geometry.dispose();
    if (o.material && o.material !== pickMaterial) o.material.dispose();
  });
  group.clear();
}

function rebuild() {
  for (const p of panels) {
    dispose(p.group);
    p.pickScene.clear();
    p.shown = null;
  }
  const showMap = display === 'map' && map;
  if (showMap) {
    const colours = $('layer-distortion').checked ? distortionColors() : map.color;
    map.byLast ||= facesByLastCorner(map.faces, map.meta.vertices);
    for (const p of panels) {
      const positions = p.side === 0 ? map.shown[0] : mixed(map.shown[0], map.shown[1], morph);
      show(p, surfaceMesh(positions, map.faces, colours), { positions, faces: map.faces, byLast: map.byLast });
    }
  } else if (inputs) {
    for (const p of panels) {
      const inp = inputs[p.side];
      inp.byLast ||= facesByLastCorner(inp.faces, inp.meta.vertices);
      show(p, surfaceMesh(inp.shown, inp.faces, null), { positions: inp.shown, faces: inp.faces, byLast: inp.byLast });
    }
  }
  const cutColours = [0xd62728, 0x1f77b4, 0x2ca02c, 0x9467bd, 0xff7f0e, 0x8c564b, 0xe377c2, 0x17becf];
  for (const p of panels) {
    const onTarget = p.side === 1;
    const visible = !onTarget || !showMap || morph === 1;
    if (!visible) continue;
    const fit = showMap ? map.fits[p.side] : inputs[p.side].fit;
    if ($('layer-cuts').checked && cuts) {
      const side = onTarget ? cuts.target : cuts.source;
      side.cuts.forEach((c, k) => {
        const pts = [];
        for (let i = 0; i < c.points.length; i += 3) pts.push([0, 1, 2].map((j) => (c.points[i + j] - fit.centre[j]) * fit.scale));
        p.group.add(tubes([pts], cutColours[k % cutColours.length]));
      });
    }
    if ($('layer-features').checked && inputs) {
      p.group.add(tubes(featurePolylines(p.side, fit), 0x222222, 0.008));
      p.group.add(tubes(pickedPolylines(p.side, fit), 0xff00aa, 0.008));
    }
  }
  $('target-label').textContent = showMap && morph < 1 ? `morph t = ${morph.toFixed(2)}` : 'target';
  requestRender();
}

// Adds a surface to a panel, and the same geometry to its id pass.
function show(panel, mesh, shown) {
  panel.group.add(mesh);
  const pick = new THREE.Mesh(mesh.geometry, pickMaterial);
  pick.frustumCulled = false;
  panel.pickScene.add(pick);
  panel.shown = shown;
}

function mixed(a, b, t) {
  if (t === 1) return b;
  const out = new Float32Array(a.length);
  for (let i = 0; i < a.length; ++i) out[i] = (1 - t) * a[i] + t * b[i];
  return out;
}

// ---------------------------------------------------------------- hovering: the linked cursor
let pointer = null;  // {panel, x, y}
let cursor = null;   // {side, face, bary}

function barycentric(tri, point) {
  const t = new THREE.Triangle(tri[0], tri[1], tri[2]);
  const b = new THREE.Vector3();
  t.getBarycoord(point, b);
  return [b.x, b.y, b.z];
}

function locate(panel, x, y) {
  const face = panel.faceAt(x, y);
  if (face < 0) return null;
  const tri = panel.triangle(face);
  const ray = panel.ray(x, y);
  const hit = new THREE.Vector3();
  if (!ray.intersectTriangle(tri[0], tri[1], tri[2], false, hit)) {
    const plane = new THREE.Plane().setFromCoplanarPoints(tri[0], tri[1], tri[2]);
    if (!ray.intersectPlane(plane, hit)) return null;
  }
  return { side: panel.side, face, bary: barycentric(tri, hit) };
}

function pointOf(side, face, bary) {
  const tri = panels[side].triangle(face);
  return [0, 1, 2].map((j) => bary[0] * tri[0].getComponent(j) + bary[1] * tri[1].getComponent(j) + bary[2] * tri[2].getComponent(j));
}

function marker(ctx, x, y, visible, colour) {
  ctx.beginPath();
  ctx.arc(x, y, 6, 0, 2 * Math.PI);
  ctx.lineWidth = 2.5;
  ctx.strokeStyle = colour;
  if (visible) {
    ctx.fillStyle = 'rgba(255,255,255,0.8)';
    ctx.fill();
  } else {
    ctx.setLineDash([3, 3]);
  }
  ctx.stroke();
  ctx.setLineDash([]);
}

function drawCursor() {
  for (const p of panels) p.overlay.getContext('2d').clearRect(0, 0, p.overlay.width, p.overlay.height);
  drawDomainCursor();
  if (!cursor) return;
  const linked = display === 'map' && map;
  for (const p of panels) {
    if (p.side !== cursor.side && !linked) continue;
    const q = pointOf(p.side, cursor.face, cursor.bary);
    const [x, y] = p.toScreen(q);
    const visible = p.side === cursor.side || shows(p, x, y, q);
    marker(p.overlay.getContext('2d'), x, y, visible, p.side === cursor.side ? '#111' : '#e6007e');
    if (p.side !== cursor.side) cursor.image = { x, y, visible };
  }
}

// Whether the surface point q (projected to x, y) is what the panel shows there, not hidden behind.
function shows(panel, x, y, q) {
  const face = panel.faceAt(x, y);
  if (face < 0) return false;
  const tri = panel.triangle(face);
  const c = tri[0].clone().add(tri[1]).add(tri[2]).multiplyScalar(1 / 3);
  return c.distanceTo(new THREE.Vector3(...q)) < 0.05;
}

glCanvas.addEventListener('pointermove', (e) => (pointer = panelAt(e)));
glCanvas.addEventListener('pointerleave', () => {
  pointer = null;
  cursor = null;
  drawCursor();
});

// Hover work happens once per animation frame, on the latest pointer position.
function frame() {
  stats.frames += 1;
  if (pointer) {
    const { panel, x, y } = pointer;
    pointer = null;
    const start = performance.now();
    cursor = locate(panel, x, y);
    drawCursor();
    const ms = performance.now() - start;
    stats.hoverMsMax = Math.max(stats.hoverMsMax, ms);
    stats.hoverMsTotal += ms;
    stats.hoverFrames += 1;
  }
  requestAnimationFrame(frame);
}
requestAnimationFrame(frame);

// ---------------------------------------------------------------- the fundamental domain
// Both cut disks in the polygon, drawn with WebGL once per map; the cursor on a 2-D overlay.
const domain = { renderer: null, at: null };

function drawDomain() {
  const canvas = $('domain');
  domain.renderer ||= new THREE.WebGLRenderer({ canvas, antialias: true, preserveDrawingBuffer: true });
  domain.renderer.setClearColor(0xffffff);
  domain.at = null;
  $('domain-note').textContent = '';
  if (!cuts || !map) {
    domain.renderer.clear();
    $('domain-note').textContent = map ? 'mapped on the sphere: no polygon' : 'no map yet';
    drawDomainCursor();
    return;
  }
  const xs = cuts.corners.map((c) => c[0]), ys = cuts.corners.map((c) => c[1]);
  const lo = [Math.min(...xs), Math.min(...ys)], hi = [Math.max(...xs), Math.max(...ys)];
  const half = 0.54 * Math.max(hi[0] - lo[0], hi[1] - lo[1]), cx = (lo[0] + hi[0]) / 2, cy = (lo[1] + hi[1]) / 2;
  const camera = new THREE.OrthographicCamera(cx - half, cx + half, cy + half, cy - half, -1, 1);
  const scene = new THREE.Scene();
  const edges = (side, colour, opacity) => {
    const t = side.triangles, uv = side.uv;
    const p = new Float32Array(18 * (t.length / 3));
    for (let f = 0, o = 0; f < t.length; f += 3)
      for (let k = 0; k < 3; ++k) {
        const a = t[f + k], b = t[f + (k + 1) % 3];
        p.set([uv[2 * a], uv[2 * a + 1], 0, uv[2 * b], uv[2 * b + 1], 0], o);
        o += 6;
      }
    const g = new THREE.BufferGeometry();
    g.setAttribute('position', new THREE.BufferAttribute(p, 3));
    scene.add(new THREE.LineSegments(g, new THREE.LineBasicMaterial({ color: colour, transparent: true, opacity })));
  };
  edges(cuts.source, 0x1f77b4, 0.5);
  edges(cuts.target, 0xd62728, 0.35);
  const outline = new THREE.BufferGeometry().setFromPoints([...cuts.corners, cuts.corners[0]].map((c) => new THREE.Vector3(c[0], c[1], 0)));
  scene.add(new THREE.Line(outline, new THREE.LineBasicMaterial({ color: 0x000000 })));
  domain.renderer.render(scene, camera);
  const s = canvas.width / (2 * half);
  domain.at = (u, v) => [canvas.width / 2 + s * (u - cx), canvas.height / 2 - s * (v - cy)];
  drawDomainCursor();
}

function drawDomainCursor() {
  const overlay = $('domain-overlay');
  const ctx = overlay.getContext('2d');
  ctx.clearRect(0, 0, overlay.width, overlay.height);
  if (!domain.at || !cursor || display !== 'map' || !map?.domain) return;
  // The hovered point's place in the polygon: its face's corners interpolated, unless the face
  // straddles the cut (then the nearest corner's place).
  const uv = [0, 1, 2].map((k) => {
    const v = map.faces[3 * cursor.face + k];
    return [map.domain[2 * v], map.domain[2 * v + 1]];
  });
  const spread = Math.max(...[0, 1, 2].map((k) => Math.hypot(uv[k][0] - uv[(k + 1) % 3][0], uv[k][1] - uv[(k + 1) % 3][1])));
  let p;
  if (spread < 0.1) p = [0, 1].map((j) => cursor.bary[0] * uv[0][j] + cursor.bary[1] * uv[1][j] + cursor.bary[2] * uv[2][j]);
  else p = uv[cursor.bary.indexOf(Math.max(...cursor.bary))];
  const [x, y] = domain.at(p[0], p[1]);
  marker(ctx, x, y, true, '#e6007e');
  cursor.domain = p;
}

// ---------------------------------------------------------------- feature picking
const picking = { curves: [], current: -1, history: [] };

function pickedPolylines(side, fit) {
  return picking.curves.map((c) => c.vertices[side].map((v) => scaled(inputs[side].positions, v, fit)));
}

function newCurve() {
  const name = $('curve-name').value.trim() || `feature ${picking.curves.length + 1}`;
  picking.curves.push({ name, vertices: [[], []] });
  picking.current = picking.curves.length - 1;
  picking.history.push({ kind: 'curve' });
  $('curve-name').value = '';
  showCurves();
}

function pickVertex(side, v) {
  if (picking.current < 0) newCurve();
  const curve = picking.curves[picking.current];
  const list = curve.vertices[side];
  const inp = inputs[side];
  let added = [v];
  if (list.length) {
    if (list[list.length - 1] === v) return;
    inp.adj ||= adjacency(inp.faces, inp.meta.vertices);
    const path = shortestPath(inp.adj, inp.positions, list[list.length - 1], v);
    if (!path) {
      $('pick-status').textContent = 'no edge path to that vertex';
      return;
    }
    added = path.slice(1);
  }
  list.push(...added);
  picking.history.push({ kind: 'pick', curve: picking.current, side, count: added.length });
  showCurves();
  rebuild();
}

function undo() {
  const last = picking.history.pop();
  if (!last) return;
  if (last.kind === 'curve') {
    picking.curves.pop();
    picking.current = picking.curves.length - 1;
  } else {
    picking.curves[last.curve].vertices[last.side].splice(-last.count);
  }
  showCurves();
  rebuild();
}

function featureFile() {
  const file = (side, vs) => vs.map((v) => inputs[side].file_vertex[v]);
  return {
    features: picking.curves
      .filter((c) => c.vertices[0].length && c.vertices[1].length)
      .map((c) => ({ name: c.name, source: { vertices: file(0, c.vertices[0]) }, target: { vertices: file(1, c.vertices[1]) } })),
  };
}

function showCurves() {
  const ol = $('curves');
  ol.innerHTML = '';
  picking.curves.forEach((c, k) => {
    const li = document.createElement('li');
    li.textContent = `${c.name}: ${c.vertices[0].length} source, ${c.vertices[1].length} target vertices`;
    if (k === picking.current) li.className = 'current';
    ol.appendChild(li);
  });
  const blob = new Blob([JSON.stringify(featureFile(), null, 1)], { type: 'application/json' });
  const a = $('download');
  if (a.href.startsWith('blob:')) URL.revokeObjectURL(a.href);
  a.href = URL.createObjectURL(blob);
  $('pick-status').textContent = '';
}

{
  let down = null;
  glCanvas.addEventListener('pointerdown', (e) => (down = [e.clientX, e.clientY]));
  glCanvas.addEventListener('pointerup', (e) => {
    if (!$('pick').checked || !down || Math.hypot(e.clientX - down[0], e.clientY - down[1]) > 4) return;
    const { panel, x, y } = panelAt(e);
    const hit = locate(panel, x, y);
    if (!hit) return;
    // The face's corner nearest the point clicked.
    const k = hit.bary.indexOf(Math.max(...hit.bary));
    pickVertex(panel.side, inputs[panel.side].faces[3 * hit.face + k]);
  });
}

async function saveFeatures() {
  const body = featureFile();
  if (!body.features.length) throw new Error('pick at least one curve on both surfaces first');
  const r = await fetchOk('/api/features', { method: 'POST', headers: { 'Content-Type': 'application/json' }, body: JSON.stringify(body) });
  const { file } = await r.json();
  await refreshState();
  $('features-file').value = file;
  setStatus(`saved ${file}`);
  return file;
}

// ---------------------------------------------------------------- computing maps
async function compute(options) {
  const r = await fetchOk('/api/map', { method: 'POST', headers: { 'Content-Type': 'application/json' }, body: JSON.stringify(options) });
  const { run } = await r.json();
  $('compute').disabled = true;
  for (;;) {
    await new Promise((ok) => setTimeout(ok, 250));
    const p = await (await fetchOk('/api/progress')).json();
    $('progress').textContent = `map ${run}: ${p.status}, ${p.seconds.toFixed(1)} s`;
    if (p.status === 'running') continue;
    $('compute').disabled = false;
    if (p.status === 'failed') throw new Error(p.error || 'the map failed');
    break;
  }
  await refreshState();
  await loadMap();
  display = 'map';
  $('show-map').checked = true;
  drawDomain();
  rebuild();
  setStatus(`map ${run} loaded`);
}

function classOptions() {
  if ($('auto').checked) return { homotopy: 'auto', ...($('features-file').value ? { features: $('features-file').value } : {}) };
  const o = {};
  const num = (id) => Number.parseInt($(id).value || '0', 10);
  if (num('rotate')) o.rotate = num('rotate');
  // (feature maps use the bases routed clear of the features: no basis choice with them)
  if ($('features-file').value) o.features = $('features-file').value;
  else {
    if (num('source-basis')) o.source_basis = num('source-basis');
    if (num('target-basis')) o.target_basis = num('target-basis');
  }
  if (!$('relax').checked) o.relax = false;
  return o;
}

async function refreshState() {
  state = await (await fetchOk('/api/state')).json();
  $('files').textContent = `${state.source} → ${state.target}`;
  const select = $('features-file');
  const chosen = select.value;
  const own = state.map_features ? [new Option(`${state.map_features} (this map's)`, ':map')] : [];
  select.replaceChildren(new Option('none', ''), ...own, ...state.feature_files.map((f) => new Option(f, f)));
  // The shown map's own features stay chosen unless another file was.
  select.value = state.feature_files.includes(chosen) || (chosen === ':map' && own.length) ? chosen : own.length ? ':map' : '';
  showReport();
}

function showReport() {
  const r = state.report;
  if (!r) {
    $('report').textContent = state.map_error || 'no map yet: compute one';
    return;
  }
  const d = r.distortion || {};
  const sd = d.symmetric_dirichlet || {};
  const lines = [
    `folder: ${state.map}`,
    `genus ${r.genus}, rotate ${r.rotate}, bases ${r.source_basis}/${r.target_basis}`,
    `f* = ${JSON.stringify(r.homology_matrix_measured)}`,
    `certificate: ${r.certificate?.valid ? 'valid' : 'NOT valid'}`,
    `meta-mesh: ${r.metamesh?.vertices} vertices (${r.metamesh?.ratio_to_inputs?.toFixed(2)}× the inputs)`,
    `symmetric Dirichlet: mean ${sd.mean?.toFixed(3)}, p95 ${sd.p95?.toFixed(3)}, max ${sd.max?.toFixed(1)}`,
    `relaxation: ${r.relaxation?.status}`,
    r.features !== undefined ? `features: ${r.features} (g' = ${r.genus_after_features})` : '',
    `time: ${r.timings_s?.total?.toFixed(2)} s`,
  ];
  $('report').textContent = lines.filter(Boolean).join('\n');
  $('rotate').value = r.rotate ?? 0;
  $('source-basis').value = r.source_basis ?? 0;
  $('target-basis').value = r.target_basis ?? 0;
}

function guard(f) {
  return async (...args) => {
    try {
      return await f(...args);
    } catch (e) {
      setStatus(e.message, true);
      $('compute').disabled = false;
    }
  };
}

$('compute').addEventListener('click', guard(() => compute(classOptions())));
$('new-curve').addEventListener('click', newCurve);
$('undo').addEventListener('click', undo);
$('save-features').addEventListener('click', guard(saveFeatures));
$('map-features').addEventListener('click', guard(async () => compute({ features: await saveFeatures(), ...($('relax').checked ? {} : { relax: false }) })));
$('pick').addEventListener('change', () => {
  if ($('pick').checked) {
    display = 'inputs';
    $('show-inputs').checked = true;
    rebuild();
  }
});
for (const id of ['show-map', 'show-inputs'])
  $(id).addEventListener('change', () => {
    display = $('show-map').checked ? 'map' : 'inputs';
    rebuild();
  });
for (const id of ['layer-cuts', 'layer-features', 'layer-distortion']) $(id).addEventListener('change', rebuild);
// Moving the slider rewrites the target panel's positions in place; the overlays (drawn on the
// target only at t = 1) are rebuilt when t reaches or leaves 1.
$('morph').addEventListener('input', () => {
  const before = morph;
  morph = Number($('morph').value);
  $('morph-value').textContent = morph.toFixed(2);
  const p = panels[1];
  if (display !== 'map' || !map || before === 1 || morph === 1 || !p.shown) return rebuild();
  const out = p.shown.positions, a = map.shown[0], b = map.shown[1];
  for (let i = 0; i < out.length; ++i) out[i] = (1 - morph) * a[i] + morph * b[i];
  p.group.children[0].geometry.attributes.position.needsUpdate = true;
  $('target-label').textContent = `morph t = ${morph.toFixed(2)}`;
  p.idsStale = true;
  requestRender();
});

// For the browser tests: what the page knows, and where a vertex is on the screen.
window.topomapView = {
  stats: () => ({ ...stats }),
  state: () => state,
  cursor: () => cursor && { side: cursor.side, face: cursor.face, image: cursor.image, domain: cursor.domain },
  display: () => display,
  picked: () => featureFile(),
  position: (side, v) => scaled(inputs[side].positions, v, inputs[side].fit),
  fileVertex: (side, v) => inputs[side].file_vertex[v],
  screenOfVertex(side, v) {
    const p = panels[side];
    const [x, y] = p.toScreen(scaled(inputs[side].positions, v, inputs[side].fit));
    const r = glCanvas.getBoundingClientRect();
    return { x: r.left + p.x + x, y: r.top + y };
  },
  // A vertex of the input whose own face is what the id buffer shows near its projection.
  visibleVertices(side, count) {
    const p = panels[side], inp = inputs[side], out = [];
    const F = inp.faces.length / 3;
    for (let f = 0; f < F && out.length < count; f += Math.max(1, Math.floor(F / (50 * count)))) {
      const v = inp.faces[3 * f];
      const [x, y] = p.toScreen(scaled(inp.positions, v, inp.fit));
      const hit = locate(p, x, y);
      if (hit && inp.faces[3 * hit.face + hit.bary.indexOf(Math.max(...hit.bary))] === v && !out.includes(v)) out.push(v);
    }
    return out;
  },
};

window.addEventListener('error', (e) => stats.errors.push(String(e.message)));

(async function start() {
  try {
    const phase = (name) => (stats.phases[name] = performance.now() / 1000);
    stats.phases.module = moduleStart;
    stats.phases.contexts = panelsMade;
    await refreshState();
    phase('state');
    await loadInputs();
    phase('inputs');
    await loadMap();
    phase('map');
    if (!map) display = 'inputs';
    $(display === 'map' ? 'show-map' : 'show-inputs').checked = true;
    resize();
    rebuild();
    phase('scene');
    await new Promise((ok) => requestAnimationFrame(() => requestAnimationFrame(ok)));
    // (rendering is asynchronous: reading a pixel back waits until both panels are drawn)
    {
      const gl = renderer.getContext();
      gl.readPixels(0, 0, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, new Uint8Array(4));
    }
    phase('rendered');
    for (const p of panels) p.pickIds();
    phase('ids');
    drawDomain();
    {
      const gl = domain.renderer.getContext();
      gl.readPixels(0, 0, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, new Uint8Array(4));
    }
    phase('domain');
    stats.loadSeconds = stats.phases.ids;  // both panels shown and hoverable (the polygon follows)
    setStatus(map ? `map loaded in ${stats.loadSeconds.toFixed(2)} s` : 'no map yet: pick features or compute one');
    document.body.dataset.ready = 'true';
  } catch (e) {
    setStatus(e.message, true);
    document.body.dataset.ready = 'error';
  }
})();
