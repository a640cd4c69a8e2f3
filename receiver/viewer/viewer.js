// Mimic's browser viewer. Loads the head (head.glb: the rest mesh with the
// 52 ARKit shapes as morph targets, from `mimic-blendshapes --gltf`),
// watches a Janus streaming mountpoint over the Janus HTTP API, and sets
// the morph weights and head pose from each data-channel message
// (receiver/output/viewer_feed_sink.h has the message).
//
// Query: ?janus=URL (default http://<this host>:8088/janus) &mount=ID (17).
// window.mimicViewer holds the page's counters for tests and the bench:
// frames_received, first_seq, last_seq, first_frame_ms (navigation start
// to the first frame drawn from the stream), state.
import * as THREE from 'three';
import { GLTFLoader } from 'three/addons/loaders/GLTFLoader.js';

const query = new URLSearchParams(location.search);
const janusUrl = query.get('janus') || `http://${location.hostname}:8088/janus`;
const mountpoint = Number(query.get('mount') || 17);

const stats = (window.mimicViewer = {
  state: 'loading', frames_received: 0, first_seq: null, last_seq: null,
  first_frame_ms: null, rendered: 0, error: null,
});
const statusLine = document.getElementById('status');
function fail(e) {
  stats.state = 'error';
  stats.error = String(e && e.message ? e.message : e);
  statusLine.textContent = 'error: ' + stats.error;
}

// --- The face ---
const canvas = document.getElementById('face');
const renderer = new THREE.WebGLRenderer({ canvas, antialias: false });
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
let face = null;  // the mesh with morph targets

function resize() {
  const w = canvas.clientWidth, h = canvas.clientHeight;
  renderer.setSize(w, h, false);
  camera.aspect = w / h;
  camera.updateProjectionMatrix();
}
window.addEventListener('resize', resize);
resize();

new GLTFLoader().load('head.glb', (gltf) => {
  gltf.scene.traverse((o) => {
    if (o.isMesh && o.morphTargetInfluences) face = o;
  });
  if (!face) return fail('head.glb has no morph targets');
  // Lambert shading: software WebGL (no GPU) draws it several times
  // faster than the physically based default.
  face.material = new THREE.MeshLambertMaterial({ vertexColors: true });
  head.add(gltf.scene);
  connect().catch(fail);
}, undefined, fail);

// --- The stream ---
let latest = null, shown = null;
function onFrame(text) {
  let f;
  try { f = JSON.parse(text); } catch (e) { return; }  // not ours: ignore
  if (!Array.isArray(f.w) || typeof f.seq !== 'number') return;
  stats.frames_received++;
  if (stats.first_seq === null) stats.first_seq = f.seq;
  stats.last_seq = f.seq;
  latest = f;
}

function draw() {
  if (face && latest && latest !== shown) {
    const n = Math.min(latest.w.length, face.morphTargetInfluences.length);
    for (let k = 0; k < n; k++) face.morphTargetInfluences[k] = latest.w[k];
    if (Array.isArray(latest.pose) && latest.pose.length === 6) {
      const [tx, ty, , roll, yaw, pitch] = latest.pose;
      // Mimic's head frame is glTF's: yaw turns +z toward +x (the
      // subject's left), pitch tips the chin down, roll is clockwise as
      // the camera saw it.
      head.rotation.set(pitch, yaw, -roll, 'YXZ');
      head.position.set(0.3 * tx, -0.2 * ty, 0);
    }
    shown = latest;
    if (stats.first_frame_ms === null) stats.first_frame_ms = performance.now();
    stats.rendered++;
    statusLine.textContent = `frames ${stats.frames_received}`;
  }
  renderer.render(scene, camera);
}
// A timer rather than requestAnimationFrame: headless Chromium without a
// GPU runs animation frames only when something asks for a picture.
setInterval(draw, 1000 / 30);

// --- Janus HTTP API: session, streaming handle, watch, answer ---
let transactions = 0;
async function api(path, body) {
  const r = await fetch(janusUrl + path, {
    method: 'POST',
    body: JSON.stringify({ ...body, transaction: `t${++transactions}` }),
  });
  const reply = await r.json();
  if (reply.janus === 'error') throw new Error(`janus: ${reply.error.reason}`);
  return reply;
}

async function connect() {
  stats.state = 'signalling';
  const session = (await api('', { janus: 'create' })).data.id;
  const handle = (await api(`/${session}`, { janus: 'attach', plugin: 'janus.plugin.streaming' })).data.id;
  const at = `/${session}/${handle}`;
  setInterval(() => api(`/${session}`, { janus: 'keepalive' }).catch(() => {}), 25000);
  const pc = new RTCPeerConnection({ iceServers: [] });
  const listen = (channel) => {
    channel.onopen = () => { stats.state = 'open'; };
    // Janus 1.1 relays the datagrams as binary messages.
    channel.binaryType = 'arraybuffer';
    channel.onmessage = (m) => onFrame(typeof m.data === 'string' ? m.data : new TextDecoder().decode(m.data));
  };
  pc.ondatachannel = (e) => listen(e.channel);
  pc.onconnectionstatechange = () => { stats.pc = pc.connectionState; };
  // Janus relays on the association the browser opens; a channel of our
  // own makes the browser open it (Janus's own client library does the same).
  listen(pc.createDataChannel('mimic-viewer'));
  pc.onicecandidate = (e) => {
    const candidate = e.candidate
      ? { candidate: e.candidate.candidate, sdpMid: e.candidate.sdpMid, sdpMLineIndex: e.candidate.sdpMLineIndex }
      : { completed: true };
    api(at, { janus: 'trickle', candidate }).catch(fail);
  };
  async function onEvent(ev) {
    const result = ev.plugindata && ev.plugindata.data;
    if (result && result.error) throw new Error(`streaming: ${result.error}`);
    if (ev.jsep && ev.jsep.type === 'offer') {
      await pc.setRemoteDescription(ev.jsep);
      const answer = await pc.createAnswer();
      await pc.setLocalDescription(answer);
      await api(at, { janus: 'message', body: { request: 'start' }, jsep: { type: answer.type, sdp: answer.sdp } });
      stats.state = 'connecting';
    }
  }
  (async () => {  // the long poll for events
    for (;;) {
      const r = await fetch(`${janusUrl}/${session}?maxev=5&rid=${Date.now()}`);
      const evs = await r.json();
      for (const ev of Array.isArray(evs) ? evs : [evs]) await onEvent(ev);
    }
  })().catch(fail);
  await api(at, { janus: 'message', body: { request: 'watch', id: mountpoint } });
}
