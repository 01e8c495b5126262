// rigcook's landmark editor: the mesh with its landmarks (and another
// character beside it with its own), the landmark to place next highlighted;
// click to place, drag to move, Delete to remove, rename, draw cut loops
// (shown as shortest surface paths), undo, save and preview. Served by
// `rigcook landmarks edit` under a per-session token path; every request goes
// to ./api/ relative to the page.
import * as THREE from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';
import { GLTFLoader } from 'three/addons/loaders/GLTFLoader.js';

const statusBox = document.getElementById('status');
function say(text, error = false) {
  statusBox.textContent = text;
  statusBox.className = error ? 'error' : '';
}

async function fetchJson(path, body) {
  const response = await fetch('./api/' + path, body === undefined ? {} : {
    method: 'POST', headers: { 'content-type': 'application/json' }, body: JSON.stringify(body) });
  const json = await response.json().catch(() => ({ ok: false, error: response.statusText }));
  if (!response.ok && json.ok === undefined) json.ok = false;
  return json;
}

async function fetchSurface(path, vertexCount, triangleCount) {
  const response = await fetch('./api/' + path);
  if (!response.ok) throw new Error(path + ': ' + response.statusText);
  const bytes = await response.arrayBuffer();
  if (bytes.byteLength !== vertexCount * 12 + triangleCount * 12) throw new Error(path + ': unexpected size');
  return { positions: new Float32Array(bytes, 0, vertexCount * 3),
           indices: new Uint32Array(bytes, vertexCount * 12, triangleCount * 3) };
}

// Shortest paths along the mesh's edges (Dijkstra with a binary heap).
class SurfaceGraph {
  constructor(positions, indices) {
    const n = positions.length / 3;
    const lists = Array.from({ length: n }, () => new Map());
    const length = (a, b) => Math.hypot(positions[3 * a] - positions[3 * b], positions[3 * a + 1] - positions[3 * b + 1],
                                        positions[3 * a + 2] - positions[3 * b + 2]);
    for (let t = 0; t < indices.length; t += 3) {
      for (let k = 0; k < 3; ++k) {
        const a = indices[t + k], b = indices[t + (k + 1) % 3];
        if (!lists[a].has(b)) { const d = length(a, b); lists[a].set(b, d); lists[b].set(a, d); }
      }
    }
    this.positions = positions;
    this.neighbours = lists.map((m) => Array.from(m.entries()));
  }
  nearestVertex(p) {
    let best = 0, bestDistance = Infinity;
    const q = this.positions;
    for (let v = 0; v < q.length / 3; ++v) {
      const d = (q[3 * v] - p.x) ** 2 + (q[3 * v + 1] - p.y) ** 2 + (q[3 * v + 2] - p.z) ** 2;
      if (d < bestDistance) { bestDistance = d; best = v; }
    }
    return best;
  }
  path(from, to) {
    const n = this.neighbours.length;
    const distance = new Float64Array(n).fill(Infinity);
    const previous = new Int32Array(n).fill(-1);
    const heap = [[0, from]];
    distance[from] = 0;
    const push = (item) => {
      heap.push(item);
      for (let i = heap.length - 1; i > 0;) {
        const parent = (i - 1) >> 1;
        if (heap[parent][0] <= heap[i][0]) break;
        [heap[parent], heap[i]] = [heap[i], heap[parent]];
        i = parent;
      }
    };
    const pop = () => {
      const top = heap[0], last = heap.pop();
      if (heap.length > 0) {
        heap[0] = last;
        for (let i = 0; ;) {
          const l = 2 * i + 1, r = l + 1;
          let m = i;
          if (l < heap.length && heap[l][0] < heap[m][0]) m = l;
          if (r < heap.length && heap[r][0] < heap[m][0]) m = r;
          if (m === i) break;
          [heap[m], heap[i]] = [heap[i], heap[m]];
          i = m;
        }
      }
      return top;
    };
    while (heap.length > 0) {
      const [d, v] = pop();
      if (d > distance[v]) continue;
      if (v === to) break;
      for (const [w, length] of this.neighbours[v]) {
        if (d + length < distance[w]) { distance[w] = d + length; previous[w] = v; push([d + length, w]); }
      }
    }
    const path = [];
    for (let v = to; v >= 0; v = previous[v]) { path.push(v); if (v === from) break; }
    return path.reverse();
  }
}

// One canvas showing one character.
class Viewer {
  constructor(canvas, surface, frame, height) {
    this.canvas = canvas;
    this.height = height;
    this.frame = frame;
    this.renderer = new THREE.WebGLRenderer({ canvas, antialias: true, preserveDrawingBuffer: true });
    this.renderer.setPixelRatio(1);
    this.scene = new THREE.Scene();
    this.scene.background = new THREE.Color(0xf8f8f6);
    this.scene.add(new THREE.HemisphereLight(0xffffff, 0x667788, 2.2));
    const light = new THREE.DirectionalLight(0xffffff, 1.5);
    light.position.set(1, 2, 3);
    this.scene.add(light);
    const geometry = new THREE.BufferGeometry();
    geometry.setAttribute('position', new THREE.BufferAttribute(surface.positions, 3));
    geometry.setIndex(new THREE.BufferAttribute(surface.indices, 1));
    geometry.computeVertexNormals();
    geometry.computeBoundingBox();
    this.mesh = new THREE.Mesh(geometry, new THREE.MeshStandardMaterial({ color: 0xc8b49c, roughness: 0.8, side: THREE.DoubleSide }));
    this.scene.add(this.mesh);
    this.centre = geometry.boundingBox.getCenter(new THREE.Vector3());
    this.camera = new THREE.PerspectiveCamera(35, 1, height * 0.01, height * 100);
    this.controls = new OrbitControls(this.camera, canvas);
    this.controls.target.copy(this.centre);
    this.markers = new THREE.Group();
    this.paths = new THREE.Group();
    this.scene.add(this.markers, this.paths);
    this.graph = new SurfaceGraph(surface.positions, surface.indices);
    this.raycaster = new THREE.Raycaster();
    this.setView('front');
  }
  // The camera on a sphere around the body: yaw about its up axis from the
  // front, pitch towards its top (degrees).
  setView(name) {
    const presets = { front: [0, 0], back: [180, 0], left: [90, 0], right: [-90, 0], top: [0, 89] };
    [this.yaw, this.pitch] = presets[name];
    this.place();
  }
  turn(degrees) { this.yaw = (this.yaw + degrees) % 360; this.place(); }
  tilt(degrees) { this.pitch = Math.max(-89, Math.min(89, this.pitch + degrees)); this.place(); }
  place() {
    const f = this.frame;
    const yaw = THREE.MathUtils.degToRad(this.yaw), pitch = THREE.MathUtils.degToRad(this.pitch);
    const around = f.forward.clone().multiplyScalar(Math.cos(yaw)).addScaledVector(f.left, Math.sin(yaw));
    const along = around.multiplyScalar(Math.cos(pitch)).addScaledVector(f.up, Math.sin(pitch)).normalize();
    this.camera.up.copy(f.up);
    this.camera.position.copy(this.centre).addScaledVector(along, this.height * 2.4);
    this.controls.target.copy(this.centre);
    this.camera.lookAt(this.centre);
    this.controls.update();
    this.camera.updateMatrixWorld();
  }
  resize() {
    const width = this.canvas.clientWidth, height = this.canvas.clientHeight;
    if (this.canvas.width !== width || this.canvas.height !== height) {
      this.renderer.setSize(width, height, false);
      this.camera.aspect = width / Math.max(1, height);
      this.camera.updateProjectionMatrix();
    }
  }
  render() { this.resize(); this.renderer.render(this.scene, this.camera); }
  // The mesh point under client coordinates (x, y), or null.
  pick(x, y) {
    this.resize();
    this.camera.updateMatrixWorld();
    const rect = this.canvas.getBoundingClientRect();
    const ndc = new THREE.Vector2(((x - rect.left) / rect.width) * 2 - 1, -((y - rect.top) / rect.height) * 2 + 1);
    this.raycaster.setFromCamera(ndc, this.camera);
    const hit = this.raycaster.intersectObject(this.mesh, false)[0];
    return hit ? hit.point.clone() : null;
  }
  // Client coordinates of a point, and whether it is the surface seen there.
  project(point) {
    this.resize();
    this.camera.updateMatrixWorld();
    const { x, y, inView } = this.screen(point);
    // Shown when in view, not under another element, and the surface seen there.
    const inside = inView && document.elementFromPoint(x, y) === this.canvas;
    const seen = inside ? this.pick(x, y) : null;
    return { x, y, visible: !!seen && seen.distanceTo(point) < 0.006 * this.height };
  }
  // Where a point is drawn (page pixels), and whether it is within the view.
  screen(point) {
    const rect = this.canvas.getBoundingClientRect();
    const p = point.clone().project(this.camera);
    const x = rect.left + (p.x + 1) / 2 * rect.width, y = rect.top + (1 - p.y) / 2 * rect.height;
    return { x, y, inView: Math.abs(p.x) < 1 && Math.abs(p.y) < 1 && p.z < 1 };
  }
  // The drawn radius of a marker at that point, in pixels.
  markerPixels(point) {
    const distance = this.camera.position.distanceTo(point);
    const perPixel = 2 * distance * Math.tan(THREE.MathUtils.degToRad(this.camera.fov / 2)) / this.canvas.clientHeight;
    return 0.007 * this.height / perPixel;
  }
  showLandmarks(landmarks, highlight, selected) {
    this.markers.clear();
    // Every marker shares one of two spheres and one of three materials.
    if (!this.markerLook) {
      const radius = 0.007 * this.height;
      this.markerLook = {
        plain: new THREE.SphereGeometry(radius, 12, 8), large: new THREE.SphereGeometry(1.6 * radius, 12, 8),
        placed: new THREE.MeshBasicMaterial({ color: 0xd03030 }), next: new THREE.MeshBasicMaterial({ color: 0xf0b400 }),
        selected: new THREE.MeshBasicMaterial({ color: 0x1f6fd6 }),
      };
    }
    const look = this.markerLook;
    for (const [name, position] of landmarks) {
      const material = name === selected ? look.selected : name === highlight ? look.next : look.placed;
      const marker = new THREE.Mesh(name === highlight || name === selected ? look.large : look.plain, material);
      marker.position.copy(position);
      marker.userData.name = name;
      this.markers.add(marker);
    }
  }
  showLoops(landmarks, loops) {
    for (const line of this.paths.children) line.geometry.dispose();
    this.paths.clear();
    this.lineMaterial = this.lineMaterial || new THREE.LineBasicMaterial({ color: 0x2060c0 });
    const lift = 0.002 * this.height;
    const normals = this.mesh.geometry.attributes.normal;
    const positions = this.graph.positions;
    for (const loop of loops) {
      const points = [];
      const named = loop.filter((name) => landmarks.has(name));
      for (let i = 0; i < named.length; ++i) {
        const a = this.graph.nearestVertex(landmarks.get(named[i]));
        const b = this.graph.nearestVertex(landmarks.get(named[(i + 1) % named.length]));
        for (const v of this.graph.path(a, b)) {
          points.push(new THREE.Vector3(positions[3 * v] + lift * normals.getX(v), positions[3 * v + 1] + lift * normals.getY(v),
                                        positions[3 * v + 2] + lift * normals.getZ(v)));
        }
      }
      if (points.length > 1) {
        this.paths.add(new THREE.Line(new THREE.BufferGeometry().setFromPoints(points), this.lineMaterial));
      }
    }
  }
}

// --------------------------------------------------------------------------

const state = await fetchJson('state');
if (!state.mesh) { say(state.error || 'cannot load the editor state', true); throw new Error('no state'); }
const vector = (a) => new THREE.Vector3(a[0], a[1], a[2]);
const frame = { up: vector(state.frame.up), forward: vector(state.frame.forward), left: vector(state.frame.left) };
document.getElementById('title').textContent = state.mesh.path;
const main = new Viewer(document.getElementById('main'), await fetchSurface('mesh.bin', state.mesh.vertex_count, state.mesh.triangle_count),
                        frame, state.mesh.height);
let other = null;
if (state.other) {
  const otherFrame = { up: vector(state.other.frame.up), forward: vector(state.other.frame.forward), left: vector(state.other.frame.left) };
  other = new Viewer(document.getElementById('other'), await fetchSurface('other.bin', state.other.vertex_count, state.other.triangle_count),
                     otherFrame, state.other.height);
  document.getElementById('other-label').textContent = state.other.path;
} else {
  document.getElementById('other-view').style.display = 'none';
  document.getElementById('views').classList.add('single');
}
document.getElementById('main-label').textContent = state.mesh.path;
const otherLandmarks = new Map((state.other ? state.other.landmarks : []).map((l) => [l.name, vector(l.position)]));
// The other character's loops never change: traced once.
if (other) other.showLoops(otherLandmarks, state.other.cuts || []);

// The edited state, and its history for undo.
let landmarks = new Map(state.landmarks.map((l) => [l.name, vector(l.position)]));
let loops = state.cuts.map((loop) => loop.slice());
let names = state.names.slice();
for (const name of landmarks.keys()) if (!names.includes(name)) names.push(name);
let selected = null;
let drawing = null;  // the loop being drawn
const history = [];
const snapshot = () => JSON.stringify({ landmarks: [...landmarks].map(([n, p]) => [n, p.toArray()]), loops, names, selected });
function remember() { history.push(snapshot()); if (history.length > 200) history.shift(); }
function undo() {
  const last = history.pop();
  if (!last) { say('nothing to undo'); return; }
  const s = JSON.parse(last);
  landmarks = new Map(s.landmarks.map(([n, p]) => [n, vector(p)]));
  loops = s.loops;
  names = s.names;
  selected = s.selected;
  refresh();
  say('undone');
}
const nextName = () => names.find((name) => !landmarks.has(name)) || null;

function refresh() {
  redraw();
  const next = nextName();
  main.showLandmarks(landmarks, next, selected);
  main.showLoops(landmarks, drawing ? [...loops, drawing] : loops);
  if (other) {
    other.showLandmarks(otherLandmarks, selected || next, null);
  }
  const list = document.getElementById('names');
  list.replaceChildren();
  for (const name of names) {
    const item = document.createElement('li');
    item.textContent = name;
    item.dataset.name = name;
    const tag = document.createElement('span');
    tag.textContent = landmarks.has(name) ? '' : (name === next ? 'next' : 'to place');
    item.appendChild(tag);
    item.className = (landmarks.has(name) ? '' : 'missing') + (name === next ? ' next' : '') + (name === selected ? ' selected' : '');
    item.onclick = () => { if (landmarks.has(name)) { selected = name; refresh(); } };
    list.appendChild(item);
  }
  document.getElementById('count').textContent = `(${landmarks.size} of ${names.length} placed)`;
  const rename = document.getElementById('rename');
  rename.disabled = !selected;
  rename.value = selected || '';
  const loopBox = document.getElementById('loops');
  loopBox.replaceChildren();
  loops.forEach((loop, index) => {
    const row = document.createElement('div');
    row.textContent = loop.join(' > ');
    const remove = document.createElement('button');
    remove.textContent = 'x';
    remove.title = 'Remove this loop';
    remove.onclick = () => { remember(); loops.splice(index, 1); refresh(); };
    row.appendChild(remove);
    loopBox.appendChild(row);
  });
  if (drawing) loopBox.append(`drawing: ${drawing.join(' > ')}`);
  document.getElementById('close-loop').disabled = !drawing || drawing.length < 3;
  document.getElementById('loop').classList.toggle('active', !!drawing);
}

// The landmark whose marker is under (x, y) (within its drawn radius and a
// pixel) and not hidden behind the body, nearest first.
function landmarkAt(x, y) {
  let best = null, bestDistance = Infinity;
  for (const [name, position] of landmarks) {
    const p = main.screen(position);
    const d = Math.hypot(p.x - x, p.y - y);
    // The surface is ray-tested only for markers near enough.
    if (d >= bestDistance || d > main.markerPixels(position) + 1 || !main.project(position).visible) continue;
    bestDistance = d;
    best = name;
  }
  return best;
}

const canvas = document.getElementById('main');
let press = null;  // {x, y, dragging: name or null}
canvas.addEventListener('pointerdown', (event) => {
  if (event.button !== 0) return;
  const name = landmarkAt(event.clientX, event.clientY);
  press = { x: event.clientX, y: event.clientY, dragging: null, moved: false };
  if (name && drawing) {
    if (drawing[drawing.length - 1] !== name) drawing.push(name);
    press = null;
    refresh();
    return;
  }
  if (name) {
    selected = name;
    remember();
    press.dragging = name;
    main.controls.enabled = false;
    canvas.setPointerCapture(event.pointerId);
    refresh();
  }
});
canvas.addEventListener('pointermove', (event) => {
  if (!press) return;
  if (Math.hypot(event.clientX - press.x, event.clientY - press.y) > 3) press.moved = true;
  if (press.dragging) {
    const hit = main.pick(event.clientX, event.clientY);
    if (hit) { landmarks.set(press.dragging, hit); main.showLandmarks(landmarks, nextName(), selected); redraw(); }
  }
});
canvas.addEventListener('pointerup', (event) => {
  if (!press) return;
  const was = press;
  press = null;
  main.controls.enabled = true;
  if (was.dragging) {
    if (!was.moved) history.pop();  // a click on a marker only selects it
    const hit = was.moved ? main.pick(event.clientX, event.clientY) : null;
    if (hit) landmarks.set(was.dragging, hit);  // where the pointer was let go
    refresh();
    if (was.moved) say(`moved ${was.dragging}`);
    return;
  }
  if (was.moved) return;  // the view was turned
  const hit = main.pick(event.clientX, event.clientY);
  const next = nextName();
  if (!hit) return;
  if (!next) { say('every landmark is placed: drag one to move it, or delete it to place it again'); return; }
  remember();
  landmarks.set(next, hit);
  selected = null;
  refresh();
  say(`placed ${next}`);
});

function deleteSelected() {
  if (!selected) { say('select a landmark to delete'); return; }
  remember();
  landmarks.delete(selected);
  say(`deleted ${selected}: click to place it again`);
  selected = null;
  refresh();
}
window.addEventListener('keydown', (event) => {
  if (event.target instanceof HTMLInputElement) return;
  if (event.key === 'Delete' || event.key === 'Backspace') deleteSelected();
  if ((event.ctrlKey || event.metaKey) && event.key === 'z') undo();
  if (event.key === 'Enter' && drawing && drawing.length >= 3) closeLoop();
  if (event.key === 'Escape') { drawing = null; selected = null; refresh(); }
});
document.getElementById('rename').addEventListener('keydown', (event) => {
  if (event.key !== 'Enter' || !selected) return;
  const to = event.target.value.trim();
  if (!to || to === selected) return;
  if (landmarks.has(to) || names.includes(to)) { say(`a landmark named ${to} exists already`, true); return; }
  remember();
  landmarks = new Map([...landmarks].map(([n, p]) => [n === selected ? to : n, p]));
  names = names.map((n) => (n === selected ? to : n));
  loops = loops.map((loop) => loop.map((n) => (n === selected ? to : n)));
  say(`renamed ${selected} to ${to}`);
  selected = to;
  refresh();
});
function closeLoop() {
  remember();
  loops.push(drawing);
  drawing = null;
  refresh();
  say('loop added');
}
for (const view of ['front', 'back', 'left', 'right', 'top']) {
  document.getElementById('view-' + view).onclick = () => { main.setView(view); if (other) other.setView(view); };
}
for (const [id, action] of [['turn-left', (v) => v.turn(45)], ['turn-right', (v) => v.turn(-45)],
                            ['tilt-up', (v) => v.tilt(30)], ['tilt-down', (v) => v.tilt(-30)]]) {
  document.getElementById(id).onclick = () => { action(main); if (other) action(other); };
}
document.getElementById('undo').onclick = undo;
document.getElementById('delete').onclick = deleteSelected;
document.getElementById('clear').onclick = () => { remember(); landmarks.clear(); selected = null; refresh(); say('cleared'); };
document.getElementById('loop').onclick = () => { drawing = drawing ? null : []; refresh(); say(drawing ? 'click landmarks in order' : ''); };
document.getElementById('close-loop').onclick = closeLoop;

const body = () => ({ landmarks: [...landmarks].map(([name, p]) => ({ name, position: p.toArray() })), cuts: loops });
document.getElementById('save').onclick = async () => {
  say('saving...');
  const result = await fetchJson('save', body());
  if (result.ok) say(`saved ${result.path}`); else say(result.error, true);
  window.rigcookEditor.saves += result.ok ? 1 : 0;
};

// Preview: the clone with these landmarks, its first clip playing.
const previewCanvas = document.getElementById('preview-box');
let preview = null;
document.getElementById('preview').disabled = !state.preview;
document.getElementById('preview').title = state.preview ? 'Clone with these landmarks and play the result' : state.preview_unavailable;
document.getElementById('preview').onclick = async () => {
  say('cloning...');
  const result = await fetchJson('preview', body());
  if (!result.ok) { say(result.error, true); return; }
  const gltf = await new GLTFLoader().loadAsync(result.url);
  document.getElementById('preview-view').style.display = 'block';
  document.getElementById('views').style.gridTemplateColumns = other ? '2fr 1fr 1fr' : '2fr 1fr';
  if (!preview) {
    const renderer = new THREE.WebGLRenderer({ canvas: previewCanvas, antialias: true, preserveDrawingBuffer: true });
    const camera = new THREE.PerspectiveCamera(35, 1, 0.01, 1000);
    preview = { renderer, camera, scene: null, mixer: null, clock: new THREE.Clock() };
  }
  const scene = new THREE.Scene();
  scene.background = new THREE.Color(0xffffff);
  const sun = new THREE.DirectionalLight(0xffffff, 1.5);
  sun.position.copy(frame.forward).add(frame.up);
  scene.add(new THREE.HemisphereLight(0xffffff, 0x667788, 2.5), sun, gltf.scene);
  // glTF's default material is fully metallic, black without an environment.
  gltf.scene.traverse((object) => { if (object.isMesh && object.material) object.material.metalness = 0; });
  const box = new THREE.Box3().setFromObject(gltf.scene);
  const centre = box.getCenter(new THREE.Vector3()), size = box.getSize(new THREE.Vector3()).length();
  preview.camera.up.copy(frame.up);
  preview.camera.position.copy(centre).addScaledVector(frame.forward, size * 1.6);
  preview.camera.lookAt(centre);
  preview.scene = scene;
  preview.mixer = new THREE.AnimationMixer(gltf.scene);
  if (gltf.animations.length > 0) preview.mixer.clipAction(gltf.animations[0]).play();
  say(`preview: ${gltf.animations.length} clips${gltf.animations.length ? ', playing ' + gltf.animations[0].name : ''}`);
  window.rigcookEditor.previews += 1;
  redraw();
};

// Drawn on demand (a software renderer keeps up only so): after a change,
// a view change or a resize; continuously only while a preview plays.
let drawQueued = false;
function redraw() {
  if (drawQueued) return;
  drawQueued = true;
  requestAnimationFrame(frameLoop);
}
function frameLoop() {
  drawQueued = false;
  main.render();
  if (other) other.render();
  if (preview && preview.scene) {
    const width = previewCanvas.clientWidth, height = previewCanvas.clientHeight;
    preview.renderer.setSize(width, height, false);
    preview.camera.aspect = width / Math.max(1, height);
    preview.camera.updateProjectionMatrix();
    preview.mixer.update(preview.clock.getDelta());
    preview.renderer.render(preview.scene, preview.camera);
    redraw();
  }
}
main.controls.addEventListener('change', redraw);
if (other) other.controls.addEventListener('change', redraw);
window.addEventListener('resize', redraw);
document.addEventListener('pointerup', redraw);
document.addEventListener('click', redraw);
document.addEventListener('keyup', redraw);

// Read-only hooks for tests and scripts: where a point shows on screen, and
// the edited state. Every change goes through the controls above.
window.rigcookEditor = {
  height: state.mesh.height,
  saves: 0,
  previews: 0,
  project: (p) => main.project(vector(p)),
  pick: (x, y) => { const hit = main.pick(x, y); return hit ? hit.toArray() : null; },
  state: () => ({ landmarks: [...landmarks].map(([name, p]) => ({ name, position: p.toArray() })), cuts: loops,
                  next: nextName(), selected }),
  ready: true,
};
refresh();
redraw();
say(state.source_note || `${landmarks.size} landmarks`);
