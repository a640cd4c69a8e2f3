// Mimic's browser viewer. Loads the head (head.glb: the rest mesh with the
// 52 ARKit shapes as morph targets, from `mimic-blendshapes --gltf`),
// watches a Janus streaming mountpoint (janus.js), and blends the shapes
// and sets the head pose from each data-channel message
// (receiver/output/viewer_feed_sink.h has the message).
//
// The first face frame waits for the slowest of three things, so they run
// side by side from the first line: the Janus handshake, loading three.js
// and the head, and creating the WebGL context (which starts the GPU
// process, SwiftShader without a GPU).
//
// Query: ?janus=URL (default http://<this host>:8088/janus) &mount=ID (17).
// window.mimicViewer holds the page's counters for tests and the bench:
// frames_received, first_seq, last_seq, first_frame_ms (navigation start
// to the first frame drawn from the stream, the picture finished), rendered,
// state, and marks: the milliseconds from navigation start to each step.
import { watch } from './janus.js';

const query = new URLSearchParams(location.search);
const janusUrl = query.get('janus') || `http://${location.hostname}:8088/janus`;
const mountpoint = Number(query.get('mount') || 17);

const stats = (window.mimicViewer = {
  state: 'loading', frames_received: 0, first_seq: null, last_seq: null,
  first_frame_ms: null, rendered: 0, error: null, marks: {},
});
function mark(name) {  // the first time of each step
  if (name in stats.marks) return;
  stats.marks[name] = Math.round(performance.now());
  performance.mark(name);
}
mark('script');
const statusLine = document.getElementById('status');
function fail(e) {
  if (stats.state === 'error') return;
  stats.state = 'error';
  stats.error = String(e && e.message ? e.message : e);
  statusLine.textContent = 'error: ' + stats.error;
}

// --- The stream, from the start ---
// Declared before the handshake starts: messages can come while three.js
// is still loading.
let latest = null, shown = null;
let face = null;  // { mesh, morph }, once compiled
let timer = null, lastDraw = -Infinity;
function onFrame(text) {
  let f;
  try { f = JSON.parse(text); } catch (e) { return; }  // not ours: ignore
  if (!Array.isArray(f.w) || typeof f.seq !== 'number') return;
  mark('first_message');
  stats.frames_received++;
  if (stats.first_seq === null) stats.first_seq = f.seq;
  stats.last_seq = f.seq;
  latest = f;
  schedule();
}
watch(janusUrl, mountpoint, { onMessage: onFrame, mark, onError: fail });
stats.state = 'signalling';
const headBytes = fetch('head.glb').then((r) => {  // preloaded by index.html
  if (!r.ok) throw new Error(`head.glb: HTTP ${r.status}`);
  return r.arrayBuffer();
});
const canvas = document.getElementById('face');
const gl = canvas.getContext('webgl2', { antialias: false, alpha: false, stencil: false });

// The long steps (parsing the head, compiling, the first picture) yield to
// the handshake's short ones, which each free a network round trip.
function background(step) {
  if (globalThis.scheduler && scheduler.postTask) return scheduler.postTask(step, { priority: 'background' });
  return new Promise((resolve) => setTimeout(resolve)).then(step);
}

// --- The face ---
const [THREE, { GLTFLoader }] = await Promise.all([
  import('three'), import('three/addons/loaders/GLTFLoader.js')]);
mark('three');
const renderer = new THREE.WebGLRenderer({ canvas, context: gl });
renderer.setPixelRatio(1);
const scene = new THREE.Scene();
scene.background = new THREE.Color(0x20242a);
const camera = new THREE.PerspectiveCamera(30, 1, 0.01, 10);
camera.position.set(0, -0.03, 0.62);
camera.lookAt(0, -0.03, 0);
scene.add(new THREE.HemisphereLight(0xffffff, 0x444444, 1.6));
const key = new THREE.DirectionalLight(0xffffff, 1.8);
key.position.set(0.3, 0.5, 1);
scene.add(key);
const head = new THREE.Group();  // pose applies here
scene.add(head);

// The face's shapes are blended here, not in three.js's morph shader: each
// moves a few hundred of the head's vertices, so a frame is some 40 000
// multiply-adds in JavaScript and one 125 kB upload, where the shader
// would run 52 texture reads for every vertex and upload 52 targets as a
// texture on the first picture — both slow in software WebGL (SwiftShader
// runs every vertex on the CPU, in the same two cores as everything else).
class SparseMorph {
  constructor(geometry) {
    const targets = geometry.morphAttributes.position || [];
    const position = geometry.attributes.position;
    this.position = position;
    this.base = Float32Array.from(position.array);
    this.targets = targets.map((t) => {
      const d = t.array, moved = [];
      for (let v = 0; v < t.count; v++) {
        if (d[3 * v] || d[3 * v + 1] || d[3 * v + 2]) moved.push(v);
      }
      const index = Uint32Array.from(moved), delta = new Float32Array(3 * moved.length);
      moved.forEach((v, j) => delta.set(d.subarray(3 * v, 3 * v + 3), 3 * j));
      return { index, delta };
    });
    geometry.morphAttributes = {};
    position.setUsage(THREE.DynamicDrawUsage);
  }
  get count() { return this.targets.length; }
  apply(weights) {  // weights[k] for target k (the ARKit order of the feed)
    const p = this.position.array;
    p.set(this.base);
    const n = Math.min(weights.length, this.targets.length);
    for (let k = 0; k < n; k++) {
      const w = weights[k];
      if (!w) continue;
      const { index, delta } = this.targets[k];
      for (let j = 0; j < index.length; j++) {
        const o = 3 * index[j];
        p[o] += w * delta[3 * j];
        p[o + 1] += w * delta[3 * j + 1];
        p[o + 2] += w * delta[3 * j + 2];
      }
    }
    this.position.needsUpdate = true;
  }
}

function resize() {
  const w = canvas.clientWidth, h = canvas.clientHeight;
  renderer.setSize(w, h, false);
  camera.aspect = w / h;
  camera.updateProjectionMatrix();
}
window.addEventListener('resize', () => { resize(); if (face) renderer.render(scene, camera); });
resize();

// Drawing follows the stream: one picture per new frame, at most 30 a
// second, none while nothing changes (software WebGL spends the CPU the
// handshake and other pages need).
function schedule() {
  if (timer !== null || !face) return;
  timer = setTimeout(draw, Math.max(0, lastDraw + 1000 / 30 - performance.now()));
}
function draw() {
  timer = null;
  if (!latest || latest === shown) return;
  face.morph.apply(latest.w);
  if (Array.isArray(latest.pose) && latest.pose.length === 6) {
    const [tx, ty, , roll, yaw, pitch] = latest.pose;
    // Mimic's head frame is glTF's: yaw turns +z toward +x (the subject's
    // left), pitch tips the chin down, roll is clockwise as the camera saw it.
    head.rotation.set(pitch, yaw, -roll, 'YXZ');
    head.position.set(0.3 * tx, -0.2 * ty, 0);
  }
  shown = latest;
  renderer.render(scene, camera);
  lastDraw = performance.now();
  if (stats.first_frame_ms === null) {
    finish();  // the number counts the finished picture, not the queued one
    stats.first_frame_ms = performance.now();
    mark('first_frame');
    stats.state = 'playing';
  }
  stats.rendered++;
  statusLine.textContent = `frames ${stats.frames_received}`;
}
function finish() {  // waits for the GPU (process) to finish drawing
  gl.readPixels(0, 0, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, new Uint8Array(4));
}

try {
  const bytes = await headBytes;
  const gltf = await background(() => new GLTFLoader().parseAsync(bytes, ''));
  mark('head');
  let mesh = null;
  gltf.scene.traverse((o) => {
    if (o.isMesh && o.geometry.morphAttributes.position) mesh = o;
  });
  if (!mesh) throw new Error('head.glb has no morph targets');
  const morph = new SparseMorph(mesh.geometry);
  mesh.morphTargetInfluences = undefined;
  mesh.frustumCulled = false;  // the open jaw leaves the rest bounds
  // Lambert shading: software WebGL (no GPU) draws it several times faster
  // than the physically based default.
  mesh.material = new THREE.MeshLambertMaterial({ vertexColors: true });
  head.add(gltf.scene);
  await background(() => renderer.compileAsync(scene, camera));
  mark('compiled');
  if (!latest) {
    // The neutral face until the stream: also uploads the mesh and
    // builds the pipeline while the handshake still runs.
    await background(() => renderer.render(scene, camera));
    mark('neutral_drawn');
  }
  face = { mesh, morph };
  if (latest) schedule();
} catch (e) {
  fail(e);
}
