// evoloco viewer page (docs/viewer.md). One script for both modes:
//   replay: the frames are in the page's config; play, pause, scrub, any speed;
//   live:   frames arrive over the page's own server's WebSocket (/ws), newest only.
// The page reports what it loaded on <body>: data-mode, data-links (links drawn),
// data-frames (frames loaded or received), data-first-time, data-last-time (s, robot clock),
// data-cells (archive cells drawn), data-ready (1 after the first drawing), data-error.
// The page never sends anything: the viewer is read-only.

const body = document.body;
const $ = (id) => document.getElementById(id);

function fail(message) {
  body.dataset.error = message;
  $('hud-error').textContent = message;
  console.error(message);
}

// three.js is inlined as text (pinned by viewer/web/package-lock.json) and imported from a
// blob: URL, so the page works from a file with no server and fetches nothing.
let THREE;
try {
  const source = $('three-js').textContent;
  THREE = await import(URL.createObjectURL(new Blob([source], { type: 'text/javascript' })));
} catch (e) {
  fail('three.js did not load: ' + e);
  throw e;
}
const config = JSON.parse($('viewer-config').textContent);
body.dataset.mode = config.mode;
$('hud-title').textContent = config.title || 'evoloco viewer';
document.title = config.title || document.title;

// ---- scene (world frame: z up, as in the messages) ----
THREE.Object3D.DEFAULT_UP.set(0, 0, 1);
const scene = new THREE.Scene();
scene.background = new THREE.Color(0x1d2127);
const camera = new THREE.PerspectiveCamera(45, 1, 0.02, 200);
let renderer;
try {
  renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
} catch (e) {
  fail('WebGL is not available: ' + e.message);
  throw e;
}
renderer.setPixelRatio(window.devicePixelRatio || 1);
$('view').appendChild(renderer.domElement);

scene.add(new THREE.HemisphereLight(0xdde6f0, 0x30302a, 1.6));
const sun = new THREE.DirectionalLight(0xffffff, 1.6);
sun.position.set(3, -4, 6);
scene.add(sun);
const ground = new THREE.Mesh(new THREE.PlaneGeometry(60, 60),
  new THREE.MeshStandardMaterial({ color: 0x2a3038, roughness: 1 }));
ground.position.z = -0.002;
scene.add(ground);
const grid = new THREE.GridHelper(40, 80, 0x8896a6, 0x4d5866);  // 0.5 m squares
grid.rotation.x = Math.PI / 2;  // the helper lies in x-z: turn it into the x-y ground
scene.add(grid);
scene.add(new THREE.AxesHelper(0.3));

// ---- the robot from its URDF (robot_json in C++) ----
const mat = {
  collision: new THREE.MeshStandardMaterial({ color: 0xb8c4d0, roughness: 0.6, metalness: 0.1 }),
  visual: new THREE.MeshStandardMaterial({ color: 0xc8d0d8, roughness: 0.6 }),
  kinematic: new THREE.MeshStandardMaterial({ color: 0x8c99a6, roughness: 0.5 }),
  foot: new THREE.MeshStandardMaterial({ color: 0x30363d, roughness: 0.8 }),
};

function geometryMesh(g, isFoot) {
  let geometry;
  let material = isFoot ? mat.foot : mat[g.source] || mat.collision;
  if (g.rgba) {
    material = new THREE.MeshStandardMaterial({
      color: new THREE.Color(g.rgba[0], g.rgba[1], g.rgba[2]),
      opacity: g.rgba[3], transparent: g.rgba[3] < 1, roughness: 0.6,
    });
  }
  const mesh = new THREE.Mesh();
  switch (g.type) {
    case 'box': geometry = new THREE.BoxGeometry(g.size[0], g.size[1], g.size[2]); break;
    case 'sphere': geometry = new THREE.SphereGeometry(g.radius, 20, 14); break;
    case 'cylinder':  // URDF cylinders run along z, three.js's along y
      geometry = new THREE.CylinderGeometry(g.radius, g.radius, g.length, 20).rotateX(Math.PI / 2);
      break;
    case 'mesh':  // no mesh loader: its scale box stands in
      geometry = new THREE.BoxGeometry(0.05 * g.scale[0], 0.05 * g.scale[1], 0.05 * g.scale[2]);
      material = new THREE.MeshBasicMaterial({ color: 0xaaaaaa, wireframe: true });
      break;
    case 'bone': {  // a rod from the link origin to a child joint
      const to = new THREE.Vector3().fromArray(g.to);
      const length = to.length();
      if (length < 1e-6) {
        geometry = new THREE.SphereGeometry(g.radius, 12, 8);
      } else {
        geometry = new THREE.CylinderGeometry(g.radius, g.radius * 0.8, length, 14);
        geometry.translate(0, length / 2, 0);
        mesh.quaternion.setFromUnitVectors(new THREE.Vector3(0, 1, 0), to.clone().normalize());
      }
      mesh.geometry = geometry;
      mesh.material = material;
      return mesh;
    }
    default: return null;
  }
  mesh.geometry = geometry;
  mesh.material = material;
  mesh.position.fromArray(g.xyz);
  mesh.quaternion.set(g.quat[1], g.quat[2], g.quat[3], g.quat[0]);
  return mesh;
}

function buildRobot(robot) {
  const links = new Map();
  const feet = new Set(robot.feet);
  for (const link of robot.links) {
    const group = new THREE.Group();
    group.name = link.name;
    for (const g of link.geometry) {
      const mesh = geometryMesh(g, feet.has(link.name));
      if (mesh) group.add(mesh);
    }
    links.set(link.name, group);
  }
  const joints = [];
  for (const j of robot.joints) {
    const parent = links.get(j.parent), child = links.get(j.child);
    if (!parent || !child) continue;
    const origin = new THREE.Group();
    origin.position.fromArray(j.xyz);
    origin.quaternion.set(j.quat[1], j.quat[2], j.quat[3], j.quat[0]);
    const motion = new THREE.Group();
    origin.add(motion);
    motion.add(child);
    parent.add(origin);
    joints.push({ motion, type: j.type, index: j.index,
                  axis: new THREE.Vector3().fromArray(j.axis).normalize() });
  }
  // The floating base: the trunk, posed by the state's base pose.
  const base = new THREE.Group();
  const trunk = links.get(robot.trunk);
  if (trunk) base.add(trunk);
  let drawn = 0;
  base.traverse((o) => { if (links.get(o.name) === o && o.children.some((c) => c.isMesh)) drawn++; });
  return { base, joints, drawn, feet: robot.feet.map((n) => links.get(n)) };
}

const robot = buildRobot(config.robot);
scene.add(robot.base);
body.dataset.links = String(robot.drawn);
const numFeet = config.robot.feet.length;

function poseRobot(f) {
  robot.base.position.fromArray(f.base.p);
  robot.base.quaternion.set(f.base.q[1], f.base.q[2], f.base.q[3], f.base.q[0]).normalize();
  for (const j of robot.joints) {
    if (j.index < 0 || j.index >= f.j.length) continue;
    const q = f.j[j.index];
    if (j.type === 'revolute' || j.type === 'continuous') {
      j.motion.quaternion.setFromAxisAngle(j.axis, q);
    } else if (j.type === 'prismatic') {
      j.motion.position.copy(j.axis).multiplyScalar(q);
    }
  }
  robot.base.updateMatrixWorld(true);
}

// ---- the SRBD reference as a ghost, footholds, swing targets, forces, paths ----
const tb = config.robot.trunk_box;
const ghost = new THREE.Group();
ghost.add(new THREE.Mesh(new THREE.BoxGeometry(tb[0], tb[1], tb[2]),
  new THREE.MeshStandardMaterial({ color: 0x4fd1ff, transparent: true, opacity: 0.22, depthWrite: false })));
ghost.add(new THREE.LineSegments(new THREE.EdgesGeometry(new THREE.BoxGeometry(tb[0], tb[1], tb[2])),
  new THREE.LineBasicMaterial({ color: 0x4fd1ff, transparent: true, opacity: 0.7 })));
ghost.visible = false;
scene.add(ghost);

const footholdMat = new THREE.MeshBasicMaterial({ color: 0xffd166, transparent: true, opacity: 0.85, side: THREE.DoubleSide });
const landingMat = new THREE.MeshBasicMaterial({ color: 0xffd166, transparent: true, opacity: 0.55, side: THREE.DoubleSide });
const swingMat = new THREE.MeshBasicMaterial({ color: 0xef476f, wireframe: true });
const markers = [];
for (let k = 0; k < numFeet; ++k) {
  const foothold = new THREE.Mesh(new THREE.CircleGeometry(0.045, 24), footholdMat);
  const landing = new THREE.Mesh(new THREE.RingGeometry(0.035, 0.05, 24), landingMat);
  const swing = new THREE.Mesh(new THREE.SphereGeometry(0.03, 10, 8), swingMat);
  const force = new THREE.ArrowHelper(new THREE.Vector3(0, 0, 1), new THREE.Vector3(), 0.1, 0x06d6a0, 0.06, 0.035);
  const refForce = new THREE.ArrowHelper(new THREE.Vector3(0, 0, 1), new THREE.Vector3(), 0.1, 0x4fd1ff, 0.05, 0.025);
  for (const o of [foothold, landing, swing, force, refForce]) { o.visible = false; scene.add(o); }
  markers.push({ foothold, landing, swing, force, refForce });
}
const kForceScale = 0.0015;  // m per N: the robot's weight (300 N) is a 0.45 m arrow

function makePath(color, capacity) {
  const positions = new Float32Array(capacity * 3);
  const geometry = new THREE.BufferGeometry();
  geometry.setAttribute('position', new THREE.BufferAttribute(positions, 3));
  geometry.setDrawRange(0, 0);
  const line = new THREE.Line(geometry, new THREE.LineBasicMaterial({ color }));
  line.frustumCulled = false;
  scene.add(line);
  return { line, positions, capacity, count: 0 };
}
function pathSet(path, points) {  // replay: the whole run, drawn up to the current frame
  const n = Math.min(points.length, path.capacity);
  for (let i = 0; i < n; ++i) path.positions.set([points[i][0], points[i][1], 0.005], 3 * i);
  path.count = n;
  path.line.geometry.attributes.position.needsUpdate = true;
}
function pathAppend(path, p) {  // live: the newest points, the oldest forgotten when full
  if (path.count === path.capacity) {
    path.positions.copyWithin(0, 3);
    path.count--;
  }
  path.positions.set([p[0], p[1], 0.005], 3 * path.count);
  path.count++;
  path.line.geometry.attributes.position.needsUpdate = true;
  path.line.geometry.setDrawRange(0, path.count);
}
const robotPath = makePath(0xff9f1c, 20000);
const refPath = makePath(0x4fd1ff, 20000);

const tmp = new THREE.Vector3();
function showForce(arrow, origin, force) {
  const n = Math.hypot(force[0], force[1], force[2]);
  if (!(n > 1)) { arrow.visible = false; return; }
  arrow.position.fromArray(origin);
  arrow.setDirection(tmp.set(force[0] / n, force[1] / n, force[2] / n));
  arrow.setLength(Math.max(n * kForceScale, 0.08), 0.06, 0.035);
  arrow.visible = true;
}

function drawMarkers(f) {
  for (let k = 0; k < numFeet; ++k) {
    const m = markers[k];
    const footLink = robot.feet[k];
    const footPos = footLink ? footLink.getWorldPosition(new THREE.Vector3()).toArray() : null;
    if (footPos && f.force && f.force[k]) showForce(m.force, footPos, f.force[k]); else m.force.visible = false;
    const ref = f.ref;
    if (ref && ref.feet && ref.feet[k]) {
      const p = ref.feet[k];
      const stance = ref.stance[k];
      m.foothold.visible = stance;
      if (stance) m.foothold.position.set(p[0], p[1], 0.003);
      m.swing.visible = !stance;
      if (!stance) m.swing.position.fromArray(p);
      const land = f.landing && f.landing[k];
      m.landing.visible = !stance && !!land;
      if (land) m.landing.position.set(land[0], land[1], 0.004);
      if (stance && ref.force && ref.force[k]) showForce(m.refForce, p, ref.force[k]); else m.refForce.visible = false;
    } else {
      m.foothold.visible = m.swing.visible = m.landing.visible = m.refForce.visible = false;
    }
  }
  if (f.ref) {
    ghost.visible = true;
    ghost.position.fromArray(f.ref.p);
    ghost.quaternion.set(f.ref.q[1], f.ref.q[2], f.ref.q[3], f.ref.q[0]).normalize();
  } else {
    ghost.visible = false;
  }
}

// ---- heads-up display ----
const robotFlags = [[1, 'watchdog'], [2, 'fallen'], [4, 'command rejected'], [8, 'paused'],
                    [16, 'torque clamped'], [32, 'pushed']];
function drawHud(f, extra) {
  $('hud-time').textContent = f.t.toFixed(3) + ' s';
  const s = f.status;
  $('hud-mode').textContent = s ? s.mode_name : '(no controller status)';
  $('hud-cell').textContent = s && s.cell >= 0 ? String(s.cell) : '-';
  const faults = s && s.fault_names && s.fault_names.length ? s.fault_names.join(', ') : 'none';
  $('hud-faults').textContent = faults;
  $('hud-faults').className = faults === 'none' ? '' : 'bad';
  $('hud-fault-text').textContent = s && s.fault_text ? s.fault_text : '';
  const flags = robotFlags.filter(([bit]) => f.flags & bit).map(([, name]) => name);
  $('hud-flags').textContent = flags.length ? 'robot: ' + flags.join(', ') : '';
  $('hud-stats').textContent = extra || '';
  archive.active = s ? s.cell : -1;
}

// ---- the archive map: final SRBD positions of the cells, coloured by fitness ----
const archive = { data: null, active: -1, drawnActive: null, points: [] };
const canvas = $('archive');
const ctx = canvas.getContext('2d');
function viridis(t) {
  const stops = [[68, 1, 84], [59, 82, 139], [33, 145, 140], [94, 201, 98], [253, 231, 37]];
  const x = Math.min(Math.max(t, 0), 1) * (stops.length - 1);
  const i = Math.min(Math.floor(x), stops.length - 2), u = x - i;
  const c = stops[i].map((v, k) => Math.round(v + (stops[i + 1][k] - v) * u));
  return `rgb(${c[0]},${c[1]},${c[2]})`;
}
function drawArchive() {
  const dpr = window.devicePixelRatio || 1;
  const W = 300, H = 300;
  if (canvas.width !== W * dpr) { canvas.width = W * dpr; canvas.height = H * dpr; }
  ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
  ctx.clearRect(0, 0, W, H);
  const a = archive.data;
  archive.points = [];
  archive.drawnActive = archive.active;
  if (!a || !a.cells.length) {
    $('archive-info').textContent = 'no archive';
    body.dataset.cells = '0';
    ctx.fillStyle = '#8fa1b3';
    ctx.fillText('no archive (--archive FILE or EVOLOCO_ARCHIVE)', 20, H / 2);
    return;
  }
  let r = 0.5, fmin = Infinity, fmax = -Infinity;
  for (const c of a.cells) {
    r = Math.max(r, Math.abs(c.x), Math.abs(c.y));
    fmin = Math.min(fmin, c.fitness);
    fmax = Math.max(fmax, c.fitness);
  }
  r *= 1.1;
  const sx = (x) => W / 2 + (x / r) * (W / 2 - 12), sy = (y) => H / 2 - (y / r) * (H / 2 - 12);
  ctx.strokeStyle = '#3a434d';
  ctx.beginPath(); ctx.moveTo(sx(-r), sy(0)); ctx.lineTo(sx(r), sy(0));
  ctx.moveTo(sx(0), sy(-r)); ctx.lineTo(sx(0), sy(r)); ctx.stroke();
  ctx.fillStyle = '#8fa1b3';
  ctx.fillText(`x (m) ±${r.toFixed(1)}`, W - 78, H / 2 - 4);
  for (const c of a.cells) {
    const p = { x: sx(c.x), y: sy(c.y), cell: c };
    archive.points.push(p);
    ctx.fillStyle = viridis(fmax > fmin ? (c.fitness - fmin) / (fmax - fmin) : 1);
    ctx.beginPath(); ctx.arc(p.x, p.y, 3.5, 0, 2 * Math.PI); ctx.fill();
    if (c.i === archive.active) {
      ctx.strokeStyle = '#ffffff'; ctx.lineWidth = 2;
      ctx.beginPath(); ctx.arc(p.x, p.y, 7, 0, 2 * Math.PI); ctx.stroke(); ctx.lineWidth = 1;
    }
  }
  $('archive-info').textContent =
    `${a.gait}, ${a.filled}/${a.num_cells} cells, fitness ${fmin.toFixed(2)}..${fmax.toFixed(2)}`;
  body.dataset.cells = String(a.cells.length);
}
canvas.addEventListener('mousemove', (e) => {
  const rect = canvas.getBoundingClientRect();
  const x = e.clientX - rect.left, y = e.clientY - rect.top;
  let best = null, bestD = 64;  // within 8 px
  for (const p of archive.points) {
    const d = (p.x - x) ** 2 + (p.y - y) ** 2;
    if (d < bestD) { best = p; bestD = d; }
  }
  const tip = $('tip');
  if (!best) { tip.style.display = 'none'; return; }
  const c = best.cell;
  tip.textContent = `cell ${c.i}: heading ${c.heading_deg.toFixed(1)}°, distance ` +
                    `${c.distance.toFixed(2)} m, fitness ${c.fitness.toFixed(3)}`;
  tip.style.display = 'block';
  tip.style.left = Math.max(0, best.x - 120) + 'px';
  tip.style.top = (best.y + 14) + 'px';
  body.dataset.hoverCell = String(c.i);
});
canvas.addEventListener('mouseleave', () => { $('tip').style.display = 'none'; });

// ---- orbit camera that follows the robot ----
const orbit = { azimuth: -2.2, elevation: 0.38, distance: 2.1, target: new THREE.Vector3(0, 0, 0.4), dragging: null };
// Drawing on demand: a frame is requested when something changed (or while a replay plays),
// so an idle page costs nothing.
let dirty = true;
let frameRequested = false;
let onFrame = null;  // the mode's per-frame step; returns true to be called again next frame
function requestRender() {
  if (frameRequested) return;
  frameRequested = true;
  requestAnimationFrame((now) => {
    frameRequested = false;
    const again = onFrame ? onFrame(now) : false;
    render();
    if (again) requestRender();
  });
}
function markDirty() {
  dirty = true;
  requestRender();
}
function placeCamera() {
  const o = orbit, ce = Math.cos(o.elevation);
  camera.position.set(o.target.x + o.distance * ce * Math.cos(o.azimuth),
                      o.target.y + o.distance * ce * Math.sin(o.azimuth),
                      o.target.z + o.distance * Math.sin(o.elevation));
  camera.lookAt(o.target);
}
renderer.domElement.addEventListener('pointerdown', (e) => {
  orbit.dragging = { x: e.clientX, y: e.clientY };
  renderer.domElement.setPointerCapture(e.pointerId);
});
renderer.domElement.addEventListener('pointermove', (e) => {
  if (!orbit.dragging) return;
  orbit.azimuth -= (e.clientX - orbit.dragging.x) * 0.008;
  orbit.elevation = Math.min(1.5, Math.max(-0.1, orbit.elevation + (e.clientY - orbit.dragging.y) * 0.008));
  orbit.dragging = { x: e.clientX, y: e.clientY };
  markDirty();
});
renderer.domElement.addEventListener('pointerup', () => { orbit.dragging = null; });
renderer.domElement.addEventListener('wheel', (e) => {
  orbit.distance = Math.min(50, Math.max(0.4, orbit.distance * Math.exp(e.deltaY * 0.001)));
  markDirty();
  e.preventDefault();
}, { passive: false });
function follow(p) {
  if ($('follow').checked) orbit.target.set(p[0], p[1], Math.max(0.2, p[2] * 0.8));
}

function resize() {
  const w = window.innerWidth, h = window.innerHeight;
  renderer.setSize(w, h);
  camera.aspect = w / Math.max(h, 1);
  camera.updateProjectionMatrix();
  markDirty();
}
window.addEventListener('resize', resize);
resize();

function showFrame(f, extra) {
  poseRobot(f);
  drawMarkers(f);
  drawHud(f, extra);
  follow(f.base.p);
  markDirty();
}

function render() {
  if (archive.drawnActive !== archive.active) drawArchive();
  if (dirty) {
    placeCamera();
    renderer.render(scene, camera);
    dirty = false;
    if (body.dataset.ready !== '1') body.dataset.ready = '1';
  }
}

// ---- replay ----
function startReplay(frames) {
  // Carry the status forward (the log tool writes it only when it changes), and find where
  // each swinging foot lands next (the replay knows the future).
  let status = null;
  for (const f of frames) { if (f.status) status = f.status; else f.status = status; }
  for (let k = 0; k < numFeet; ++k) {
    let next = null;
    for (let i = frames.length - 1; i >= 0; --i) {
      const f = frames[i], ref = f.ref;
      if (!f.landing) f.landing = new Array(numFeet).fill(null);
      if (!ref || !ref.stance) continue;
      if (ref.stance[k]) next = ref.feet[k]; else f.landing[k] = next;
    }
  }
  pathSet(robotPath, frames.map((f) => f.base.p));
  pathSet(refPath, frames.map((f) => (f.ref ? f.ref.p : f.base.p)));
  const times = frames.map((f) => f.t);
  const t0 = times[0], t1 = times[times.length - 1];
  body.dataset.frames = String(frames.length);
  body.dataset.firstTime = String(t0);
  body.dataset.lastTime = String(t1);

  const timeline = $('timeline'), play = $('play'), scrub = $('scrub'), speed = $('speed'), clock = $('clock');
  timeline.hidden = false;
  scrub.max = String(frames.length - 1);
  const state = { t: t0, playing: false, index: -1, last: performance.now() };
  const indexAt = (t) => {  // the last frame at or before t
    let lo = 0, hi = times.length - 1;
    while (lo < hi) { const mid = (lo + hi + 1) >> 1; if (times[mid] <= t) lo = mid; else hi = mid - 1; }
    return lo;
  };
  const setPlaying = (on) => {
    if (on && state.t >= t1) state.t = t0;  // play again from the start
    state.playing = on;
    state.last = performance.now();
    if (on) requestRender();
    play.textContent = on ? 'pause' : 'play';
    body.dataset.playing = on ? '1' : '0';
  };
  const speedValue = () => { const v = Number(speed.value); return v > 0 ? v : 1; };
  const show = (i) => {
    if (i === state.index) return;
    state.index = i;
    const f = frames[i];
    robotPath.line.geometry.setDrawRange(0, i + 1);
    refPath.line.geometry.setDrawRange(0, i + 1);
    showFrame(f, `frame ${i + 1} / ${frames.length} (${config.rate_hz} per s of log), ${config.source}`);
    scrub.value = String(i);
    clock.textContent = `${(f.t - t0).toFixed(2)} / ${(t1 - t0).toFixed(2)} s`;
    body.dataset.index = String(i);
  };
  play.addEventListener('click', () => setPlaying(!state.playing));
  scrub.addEventListener('input', () => { const i = Number(scrub.value); state.t = times[i]; show(i); });
  window.addEventListener('keydown', (e) => {
    if (e.target === speed) return;
    if (e.key === ' ') { setPlaying(!state.playing); e.preventDefault(); }
    if (e.key === 'ArrowRight' || e.key === 'ArrowLeft') {
      const i = Math.min(frames.length - 1, Math.max(0, state.index + (e.key === 'ArrowRight' ? 1 : -1)));
      state.t = times[i]; show(i);
    }
    if (e.key === '+') speed.value = String(speedValue() * 2);
    if (e.key === '-') speed.value = String(speedValue() / 2);
  });
  show(0);
  const params = new URLSearchParams(location.search);
  if (params.has('t')) { state.t = t0 + Number(params.get('t')); show(indexAt(state.t)); }
  if (params.has('speed')) speed.value = params.get('speed');
  setPlaying(params.get('play') === '1');
  onFrame = (now) => {
    if (!state.playing) return false;
    const dt = Math.max(0, Math.min(0.25, (now - state.last) / 1000));
    state.last = now;
    state.t += dt * speedValue();
    if (state.t >= t1) { state.t = t1; setPlaying(false); }
    show(indexAt(state.t));
    return state.playing;
  };
  requestRender();
}

// ---- live ----
function startLive() {
  let received = 0;
  let latest = null;
  const connect = () => {
    const ws = new WebSocket(`ws://${location.host}/ws`);
    ws.onmessage = (e) => {
      const m = JSON.parse(e.data);
      if (m.type === 'hello') {
        archive.data = m.config.archive;
        archive.drawnActive = null;
        requestRender();
      } else if (m.type === 'archive') {
        archive.data = m.archive;
        archive.drawnActive = null;
        requestRender();
      } else if (m.type === 'frame') {
        const f = m.frame, s = m.stats;
        if (received === 0) body.dataset.firstTime = String(f.t);
        received++;
        body.dataset.frames = String(received);
        body.dataset.lastTime = String(f.t);
        body.dataset.busStates = String(s.states);
        body.dataset.busDropped = String(s.dropped);
        pathAppend(robotPath, f.base.p);
        if (f.ref) pathAppend(refPath, f.ref.p);
        latest = { f, extra: `live: ${received} frames shown; the viewer got ${s.states} states, ` +
                             `dropped ${s.dropped} between frames, ${s.lost} lost on the bus` };
        requestRender();
      }
    };
    ws.onopen = () => { body.dataset.connected = '1'; $('hud-error').textContent = ''; };
    ws.onclose = () => {
      body.dataset.connected = '0';
      $('hud-error').textContent = 'not connected to evoloco-viewer; retrying';
      setTimeout(connect, 1000);
    };
  };
  connect();
  // Draw at display rate: only the newest frame that arrived since the last drawing.
  onFrame = () => {
    if (latest) { showFrame(latest.f, latest.extra); latest = null; }
    return false;
  };
  requestRender();
}

archive.data = config.archive || null;
drawArchive();
if (config.mode === 'replay') {
  if (!config.frames || !config.frames.length) fail('the replay has no frames');
  else startReplay(config.frames);
} else {
  startLive();
}
