// The built-in page of tauguard_viz: a client of the same Foxglove WebSocket protocol
// (foxglove.websocket.v1) as Foxglove itself. It subscribes to the derived JSON channels:
// /scene (foxglove.SceneUpdate: collision volumes, contact-point pairs coloured by activation)
// and /tauguard/status (joint positions, distances, activations, r_sec, torques, latency,
// alarms); the robot is the URDF (/robot.urdf) loaded with urdf-loader and posed from the
// status's joint positions. window.tauguardViz exposes counters for the page's test.
import * as THREE from 'three';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';
import URDFLoader from 'urdf-loader';
import uPlot from 'uplot';

const state = {
  connected: false, robotLoaded: false, scenes: 0, statuses: 0, pairLines: 0, maxPairLines: 0,
  pairHistory: [], plotPoints: 0, volumes: 0, errors: [], scenesReceived: 0, statusesReceived: 0, frames: 0,
};
window.tauguardViz = state;
window.addEventListener('error', (e) => state.errors.push(String(e.message)));

// ---- 3D view (z up, as the robot's world frame) ----
const view = document.getElementById('view');
let dirty = true;
const renderer = new THREE.WebGLRenderer({ antialias: true });
renderer.setPixelRatio(window.devicePixelRatio);
view.appendChild(renderer.domElement);
const scene3 = new THREE.Scene();
scene3.background = new THREE.Color(0x1d2024);
const camera = new THREE.PerspectiveCamera(45, 1, 0.01, 50);
camera.up.set(0, 0, 1);
camera.position.set(1.9, -1.3, 1.4);
const controls = new OrbitControls(camera, renderer.domElement);
controls.target.set(0.3, 0, 0.9);
controls.update();
scene3.add(new THREE.HemisphereLight(0xffffff, 0x444444, 2.0));
const sun = new THREE.DirectionalLight(0xffffff, 1.5);
sun.position.set(2, -2, 4);
scene3.add(sun);
const grid = new THREE.GridHelper(4, 20, 0x555555, 0x333333);
grid.rotation.x = Math.PI / 2;
scene3.add(grid);

function resize() {
  dirty = true;
  const w = view.clientWidth, h = view.clientHeight;
  renderer.setSize(w, h);
  camera.aspect = w / Math.max(1, h);
  camera.updateProjectionMatrix();
}
window.addEventListener('resize', resize);
resize();

// The robot: the URDF's kinematic tree (urdf-loader), drawn as its links' frames joined by
// bones; the collision volumes (below) are its body.
let robot = null;
const skeleton = new THREE.Group();
scene3.add(skeleton);
const boneMaterial = new THREE.LineBasicMaterial({ color: 0xffa040 });
const jointMaterial = new THREE.MeshStandardMaterial({ color: 0xffa040 });
const loader = new URDFLoader();
loader.parseVisual = false;
loader.parseCollision = false;
fetch('/robot.urdf').then((r) => r.text()).then((text) => {
  robot = loader.parse(text);
  scene3.add(robot);
  document.getElementById('robot-name').textContent = robot.robotName ?? '';
  state.robotLoaded = true;
  state.robotJoints = Object.keys(robot.joints).length;
}).catch((e) => state.errors.push(`urdf: ${e}`));

const bones = new THREE.LineSegments(new THREE.BufferGeometry(), boneMaterial);
skeleton.add(bones);
const jointDots = new THREE.InstancedMesh(new THREE.SphereGeometry(0.012, 8, 6), jointMaterial, 128);
jointDots.count = 0;
skeleton.add(jointDots);
function drawSkeleton() {
  if (!robot) return;
  robot.updateMatrixWorld(true);
  const points = [];
  for (const joint of Object.values(robot.joints)) {
    const parent = joint.parent, child = joint.children.find((c) => c.isURDFLink);
    if (!parent || !child) continue;
    const a = new THREE.Vector3().setFromMatrixPosition(parent.matrixWorld);
    const b = new THREE.Vector3().setFromMatrixPosition(child.matrixWorld);
    points.push(a, b);
    if (jointDots.count < 128) {
      tmp.position.copy(b); tmp.scale.setScalar(1); tmp.updateMatrix();
      jointDots.setMatrixAt(jointDots.count++, tmp.matrix);
    }
  }
  jointDots.instanceMatrix.needsUpdate = true;
  bones.geometry.setFromPoints(points);
  jointDots.count = Math.min(jointDots.count, 128);
}

// ---- SceneUpdate (Foxglove schema) into three.js ----
// An entity whose primitives keep their kinds and counts (the volumes, every update) is updated
// in place: poses and sizes only. Materials are shared per colour.
const entities = new Map();  // id -> { group, signature, objects }
const materials = new Map();
function materialOf(c) {
  const key = `${c.r},${c.g},${c.b},${c.a}`;
  let m = materials.get(key);
  if (!m) {
    m = new THREE.MeshStandardMaterial({ color: new THREE.Color(c.r, c.g, c.b),
      transparent: c.a < 1, opacity: c.a, depthWrite: c.a >= 1, side: THREE.DoubleSide });
    materials.set(key, m);
  }
  return m;
}
function place(obj, pose) {
  obj.position.set(pose.position.x, pose.position.y, pose.position.z);
  obj.quaternion.set(pose.orientation.x, pose.orientation.y, pose.orientation.z, pose.orientation.w);
}
const unitSphere = new THREE.SphereGeometry(0.5, 16, 12);
const unitBox = new THREE.BoxGeometry(1, 1, 1);
const unitCylinder = new THREE.CylinderGeometry(0.5, 0.5, 1, 16).rotateX(Math.PI / 2);  // along z
const pointMaterial = new THREE.MeshBasicMaterial({ vertexColors: false, color: 0xffffff });
const lineMaterial = new THREE.LineBasicMaterial({ vertexColors: true });
const signature = (e) => [e.spheres.length, e.cubes.length, e.cylinders.length,
  e.triangles.map((t) => t.points.length).join('/'), e.lines.length].join(':');

function buildEntity(e) {
  const group = new THREE.Group();
  const objects = { spheres: [], cubes: [], cylinders: [], triangles: [], lines: [] };
  for (const s of e.spheres) objects.spheres.push(group.add(new THREE.Mesh(unitSphere, materialOf(s.color))).children.at(-1));
  for (const s of e.cubes) objects.cubes.push(group.add(new THREE.Mesh(unitBox, materialOf(s.color))).children.at(-1));
  for (const s of e.cylinders) objects.cylinders.push(group.add(new THREE.Mesh(unitCylinder, materialOf(s.color))).children.at(-1));
  for (const t of e.triangles) {
    const geo = new THREE.BufferGeometry();
    geo.setAttribute('position', new THREE.Float32BufferAttribute(new Float32Array(t.points.length * 3), 3));
    objects.triangles.push(group.add(new THREE.Mesh(geo, materialOf(t.color))).children.at(-1));
  }
  for (const l of e.lines) {
    const obj = new THREE.LineSegments(new THREE.BufferGeometry(), lineMaterial);
    const ends = new THREE.InstancedMesh(unitSphere, pointMaterial, 256);
    obj.add(ends);
    objects.lines.push(group.add(obj).children.at(-1));
  }
  return { group, signature: signature(e), objects };
}

const tmp = new THREE.Object3D();
function updateEntity(ent, e) {
  const o = ent.objects;
  e.spheres.forEach((s, i) => { place(o.spheres[i], s.pose); o.spheres[i].scale.set(s.size.x, s.size.y, s.size.z); });
  e.cubes.forEach((s, i) => { place(o.cubes[i], s.pose); o.cubes[i].scale.set(s.size.x, s.size.y, s.size.z); });
  e.cylinders.forEach((s, i) => { place(o.cylinders[i], s.pose); o.cylinders[i].scale.set(s.size.x, s.size.y, s.size.z); });
  e.triangles.forEach((t, i) => {
    const m = o.triangles[i];
    place(m, t.pose);
    const a = m.geometry.getAttribute('position');
    t.points.forEach((p, k) => a.setXYZ(k, p.x, p.y, p.z));
    a.needsUpdate = true;
    m.geometry.computeVertexNormals();
    m.geometry.computeBoundingSphere();
  });
  e.lines.forEach((l, i) => {
    const obj = o.lines[i];
    place(obj, l.pose);
    const pos = new Float32Array(l.points.length * 3), col = new Float32Array(l.points.length * 3);
    const ends = obj.children[0];
    l.points.forEach((p, k) => {
      pos.set([p.x, p.y, p.z], 3 * k);
      const c = l.colors[k] ?? l.color;
      col.set([c.r, c.g, c.b], 3 * k);
      if (k < ends.count) {
        tmp.position.set(p.x, p.y, p.z); tmp.scale.setScalar(0.012); tmp.updateMatrix();
        ends.setMatrixAt(k, tmp.matrix);
        ends.setColorAt(k, new THREE.Color(c.r, c.g, c.b));
      }
    });
    // The end points of each pair, as small spheres (thin lines are hard to see).
    for (let k = l.points.length; k < ends.count; ++k) {
      tmp.scale.setScalar(0); tmp.updateMatrix(); ends.setMatrixAt(k, tmp.matrix);
    }
    ends.instanceMatrix.needsUpdate = true;
    if (ends.instanceColor) ends.instanceColor.needsUpdate = true;
    obj.geometry.setAttribute('position', new THREE.BufferAttribute(pos, 3));
    obj.geometry.setAttribute('color', new THREE.BufferAttribute(col, 3));
    obj.geometry.computeBoundingSphere();
  });
}

function applySceneUpdate(u) {
  for (const d of u.deletions)
    for (const [id, ent] of entities)
      if (d.type === 1 || id === d.id) { scene3.remove(ent.group); entities.delete(id); }
  for (const e of u.entities) {
    let ent = entities.get(e.id);
    if (!ent || ent.signature !== signature(e)) {
      if (ent) scene3.remove(ent.group);
      ent = buildEntity(e);
      entities.set(e.id, ent);
      scene3.add(ent.group);
    }
    updateEntity(ent, e);
    if (e.id === 'pairs') {
      state.pairLines = e.lines.reduce((n, l) => n + l.points.length / 2, 0);
      state.maxPairLines = Math.max(state.maxPairLines, state.pairLines);
      state.pairHistory.push(state.pairLines);
    }
    if (e.id === 'volumes') state.volumes = e.spheres.length + e.cubes.length + e.cylinders.length + e.triangles.length;
  }
  ++state.scenes;
  dirty = true;
}

// ---- plots (uPlot) ----
const kWindow = 600;  // points kept per plot
function makePlot(id, title, series) {
  const el = document.getElementById(id);
  const data = [[], ...series.map(() => [])];
  const plot = new uPlot({
    title, width: 440, height: 150,
    scales: { x: { time: false } },
    series: [{ label: 't [s]' }, ...series.map((s, i) => ({ label: s, stroke: `hsl(${(i * 67) % 360} 70% 45%)`, width: 1 }))],
    legend: { show: series.length <= 4 },
  }, data, el);
  return { plot, data, push(t, values) {
    data[0].push(t);
    values.forEach((v, i) => data[i + 1].push(v));
    if (data[0].length > kWindow) data.forEach((a) => a.shift());
    this.stale = true;
    ++state.plotPoints;
  }, redraw() {
    if (!this.stale) return;
    this.stale = false;
    plot.setData(data);
  } };
}
const plots = {
  distance: makePlot('plot-distance', 'smallest pair distance [m]', ['d_min']),
  activation: makePlot('plot-activation', 'activation and r_sec', ['max a_i', 'r_sec']),
  torque: null,
  latency: null,
};

// ---- alarms ----
function showAlarms(a) {
  const rows = [
    [`safe torque (bridge): ${a.safe_torque ? 'ON' : 'no'}`, a.safe_torque],
    [`law faults: ${a.law_faults}`, a.law_faults !== 0],
    [`samples from other sessions (intruders): ${a.intruder_samples}`, a.intruder_samples > 0],
    [`invalid samples dropped: ${a.invalid_samples}`, a.invalid_samples > 0],
    [`silent processes: ${a.silent.length ? a.silent.join(', ') : 'none'}`, a.silent.length > 0],
    [`streams without their writer: ${a.without_writer.length ? a.without_writer.join(', ') : 'none'}`, a.without_writer.length > 0],
  ];
  if (a.mismatch) rows.push([a.mismatch, true]);
  document.getElementById('alarms').innerHTML = rows
    .map(([text, on]) => `<div class="${on ? 'on' : ''}">${text.replace(/</g, '&lt;')}</div>`).join('');
}

function applyStatus(s, newest) {
  ++state.statuses;
  if (newest && robot && s.q) {
    s.joints.forEach((name, i) => robot.joints[name] && robot.setJointValue(name, s.q[i]));
    jointDots.count = 0;
    drawSkeleton();
    dirty = true;
  }
  const t = s.t;
  if (s.min_distance !== null) plots.distance.push(t, [s.min_distance]);
  plots.activation.push(t, [s.activations.length ? Math.max(...s.activations) : 0, s.r_sec]);
  if (s.tau.length) {
    plots.torque ??= makePlot('plot-torque', 'joint torques [Nm]', s.joints);
    plots.torque.push(t, s.tau);
  }
  const lat = Object.entries(s.latency_us).flatMap(([p, st]) => Object.entries(st).map(([k, v]) => [`${p}/${k}`, v]));
  if (lat.length) {
    plots.latency ??= makePlot('plot-latency', 'latency p99 [us] per process/stage', lat.map(([k]) => k));
    const byName = Object.fromEntries(lat);
    plots.latency.push(t, plots.latency.plot.series.slice(1).map((se) => byName[se.label] ?? null));
  }
  if (newest) showAlarms(s.alarms);
}

// ---- the Foxglove WebSocket protocol (foxglove.websocket.v1), client side ----
function connect() {
  const ws = new WebSocket(`ws://${location.host}/`, ['foxglove.websocket.v1']);
  ws.binaryType = 'arraybuffer';
  const subs = new Map();  // subscription id -> handler
  const conn = document.getElementById('connection');
  ws.onopen = () => { state.connected = true; conn.textContent = 'connected'; conn.className = 'ok'; };
  ws.onclose = () => {
    state.connected = false; conn.textContent = 'disconnected, retrying'; conn.className = 'bad';
    setTimeout(connect, 1000);
  };
  ws.onmessage = (ev) => {
    if (typeof ev.data === 'string') {
      const m = JSON.parse(ev.data);
      if (m.op === 'advertise') {
        const want = {
          '/scene': (u) => { pendingScene = u; ++state.scenesReceived; },
          '/tauguard/status': (st) => { pendingStatuses.push(st); ++state.statusesReceived; },
        };
        const subscriptions = [];
        for (const c of m.channels) {
          if (!want[c.topic]) continue;
          const id = subs.size;
          subs.set(id, want[c.topic]);
          subscriptions.push({ id, channelId: c.id });
        }
        ws.send(JSON.stringify({ op: 'subscribe', subscriptions }));
      } else if (m.op === 'status') {
        state.errors.push(`server: ${m.message}`);
      }
      return;
    }
    const view = new DataView(ev.data);
    if (view.getUint8(0) !== 1) return;  // Message Data
    const handler = subs.get(view.getUint32(1, true));
    if (!handler) return;
    const json = new TextDecoder().decode(new Uint8Array(ev.data, 13));
    try { handler(JSON.parse(json)); } catch (e) { state.errors.push(String(e)); }
  };
}
connect();

// The page's work is bounded whatever the stream's rate: messages are only kept (the newest
// scene, the statuses for the plots); 10 times a second the newest scene and status are
// applied and the plots redrawn; the view is rendered on animation frames when it changed.
let pendingScene = null;
let pendingStatuses = [];
controls.addEventListener('change', () => { dirty = true; });
function applyPending() {
  try {
    if (pendingScene) { applySceneUpdate(pendingScene); pendingScene = null; }
    if (pendingStatuses.length) {
      const batch = pendingStatuses;
      pendingStatuses = [];
      batch.forEach((st, i) => applyStatus(st, i === batch.length - 1));
      for (const pl of Object.values(plots)) if (pl) pl.redraw();
    }
  } catch (e) {
    state.errors.push(String(e));
  }
}
setInterval(applyPending, 100);
function animate() {
  requestAnimationFrame(animate);
  if (!dirty) return;
  dirty = false;
  renderer.render(scene3, camera);
  ++state.frames;
}
requestAnimationFrame(animate);
