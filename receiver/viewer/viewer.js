// Mimic's browser viewer. Loads the head (head.glb: the rest mesh with the
// 52 ARKit shapes as morph targets, from `mimic-blendshapes --gltf`),
// watches a Janus streaming mountpoint (janus.js), and sets the morph
// weights and head pose from each data-channel message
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
let latest = null, shown = null;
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
const canvas = document.getElementById('face');
const gl = canvas.getContext('webgl2', { antialias: false, alpha: false, stencil: false });
const headBytes = fetch('head.glb').then((r) => {
  if (!r.ok) throw new Error(`head.glb: HTTP ${r.status}`);
  return r.arrayBuffer();
});
watch(janusUrl, mountpoint, { onMessage: onFrame, mark, onError: fail });
stats.state = 'signalling';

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
let face = null;  // the mesh with morph targets, once compiled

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
let timer = null, lastDraw = -Infinity;
function schedule() {
  if (timer !== null || !face) return;
  timer = setTimeout(draw, Math.max(0, lastDraw + 1000 / 30 - performance.now()));
}
function draw() {
  timer = null;
  if (!latest || latest === shown) return;
  const n = Math.min(latest.w.length, face.morphTargetInfluences.length);
  for (let k = 0; k < n; k++) face.morphTargetInfluences[k] = latest.w[k];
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
  const gltf = await new GLTFLoader().parseAsync(await headBytes, '');
  mark('head');
  gltf.scene.traverse((o) => {
    if (o.isMesh && o.morphTargetInfluences) face = o;
  });
  if (!face) throw new Error('head.glb has no morph targets');
  const mesh = face;
  face = null;
  // Lambert shading: software WebGL (no GPU) draws it several times faster
  // than the physically based default.
  mesh.material = new THREE.MeshLambertMaterial({ vertexColors: true });
  head.add(gltf.scene);
  // Compiled and uploaded (the 52 morph targets) before the first frame
  // arrives, off the main thread where the browser can.
  await renderer.compileAsync(scene, camera);
  mark('compiled');
  renderer.render(scene, camera);  // the neutral face, until the stream
  finish();
  mark('neutral_drawn');
  face = mesh;
  if (latest) schedule();
} catch (e) {
  fail(e);
}
