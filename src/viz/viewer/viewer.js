// The motion viewer of `mfgp-synth view` (docs/viewer.md): several BVH motions side by side in one
// three.js scene, at their own frame rates, with playback controls, a timeline marked with the
// foot contacts of a generation report, and a small API (window.mfgpViewer) for tests and scripts.
//
// The build bundles this file with three.js and its BVHLoader and OrbitControls (npm
// three@0.187.0) into one script (esbuild, src/viz/CMakeLists.txt); src/viz/viewer_page.cc writes
// it into the page together with the motions, as JSON in <script id="mfgp-data">:
//   {title, motions: [{label, source, bvh, report|null}]}
// Positions are in the BVH's units (metres for mfgp's BVH); Y is up.
import * as THREE from 'three';
import { BVHLoader } from 'three/examples/jsm/loaders/BVHLoader.js';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';

const COLOURS = [0x1f77b4, 0xd62728, 0x2ca02c, 0x9467bd, 0xff7f0e, 0x17becf, 0x8c564b, 0xe377c2, 0x7f7f7f, 0xbcbd22];
const LANE_SPACING = 2.0;  // metres between the start positions of neighbouring motions
const BACKGROUND = 0xf4f4f0;

const CSS = `
html, body { margin: 0; height: 100%; overflow: hidden; font: 13px/1.35 system-ui, sans-serif; color: #222; }
#mfgp-view { position: absolute; left: 0; top: 0; right: 330px; bottom: 86px; }
#mfgp-view canvas { display: block; width: 100%; height: 100%; }
#mfgp-side { position: absolute; top: 0; right: 0; width: 330px; bottom: 86px; overflow-y: auto;
  background: #fff; border-left: 1px solid #ccc; box-sizing: border-box; padding: 8px 10px; }
#mfgp-side h1 { font-size: 15px; margin: 0 0 6px; }
.mfgp-motion { border-left: 6px solid; padding: 3px 6px; margin: 6px 0; cursor: pointer; }
.mfgp-motion.selected { background: #eef3ff; }
.mfgp-motion table { border-collapse: collapse; font-size: 12px; }
.mfgp-motion td { padding: 0 6px 0 0; vertical-align: top; }
.mfgp-motion td:first-child { white-space: nowrap; color: #555; }
.mfgp-motion td:last-child { overflow-wrap: anywhere; }
#mfgp-bar { position: absolute; left: 0; right: 0; bottom: 0; height: 86px; background: #fafafa;
  border-top: 1px solid #ccc; box-sizing: border-box; padding: 6px 10px; }
#mfgp-bar .row { display: flex; align-items: center; gap: 10px; }
#mfgp-slider { flex: 1; }
#mfgp-timeline { display: block; width: 100%; height: 18px; margin-top: 4px; }
#mfgp-frame { font-variant-numeric: tabular-nums; min-width: 380px; }
.mfgp-label { position: absolute; transform: translate(-50%, -100%); pointer-events: none; white-space: nowrap;
  font-size: 12px; padding: 1px 4px; border-radius: 3px; color: #fff; }
#mfgp-error { position: absolute; left: 20px; top: 20px; right: 350px; background: #fee; border: 1px solid #c00;
  padding: 10px; white-space: pre-wrap; display: none; }
`;

function element(tag, attributes = {}, parent = null) {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(attributes)) {
    if (k === 'text') e.textContent = v;
    else e.setAttribute(k, v);
  }
  if (parent) parent.appendChild(e);
  return e;
}

function hex(colour) { return '#' + colour.toString(16).padStart(6, '0'); }
function fixed(v, digits) { return typeof v === 'number' && Number.isFinite(v) ? v.toFixed(digits) : '–'; }

// BVHLoader reports malformed input with console.error and carries on; turn that into an exception.
function parseBvh(text, source) {
  const original = console.error;
  const messages = [];
  console.error = (...args) => messages.push(args.join(' '));
  let result;
  try {
    result = new BVHLoader().parse(text);
  } finally {
    console.error = original;
  }
  if (messages.length) throw new Error(`${source}: ${messages[0]}`);
  return result;
}

// One motion: its bones (from BVHLoader), its keyframes, and meshes for the bones and joints.
class Motion {
  constructor(spec, index, scene) {
    this.label = spec.label;
    this.source = spec.source;
    this.report = spec.report || null;
    this.colour = COLOURS[index % COLOURS.length];
    const { skeleton, clip } = parseBvh(spec.bvh, spec.source);
    this.bones = skeleton.bones;
    this.root = this.bones[0];
    this.clip = clip;
    this.times = clip.tracks[0].times;
    this.frames = this.times.length;
    this.frameTime = spec.frame_time;  // the BVH's Frame Time (the clip's key times are float32)
    this.duration = this.frames * this.frameTime;
    // The lane: the motion's own (BVH) coordinates live in `inner`, which is shifted so that the
    // first root position is at the origin and the lowest point on the floor, then turned about
    // the vertical so that the motion travels towards +z, then placed at x = lane offset. Every
    // motion thus starts on one line and walks the same way, side by side. The API reports
    // positions in `inner`'s (the BVH's) coordinates.
    this.inner = new THREE.Group();
    this.turn = new THREE.Group();
    this.lane = new THREE.Group();
    this.inner.add(this.root);
    this.turn.add(this.inner);
    this.lane.add(this.turn);
    scene.add(this.lane);
    // Poses come straight from the clip's keyframes (one per BVH frame), not through an
    // AnimationMixer: no interpolation between frames, and no state left by earlier playback.
    const byName = new Map(this.bones.map((b) => [b.name, b]));
    this.tracks = clip.tracks.map((t) => {
      const dot = t.name.lastIndexOf('.');
      return { bone: byName.get(t.name.slice(0, dot)), property: t.name.slice(dot + 1), values: t.values };
    });
    this.pose(0);
    const start = this.root.position.clone();
    this.lowest = this.lowestPoint();
    // Direction of travel in the BVH (horizontal, unit): first to last root position; +z when it
    // hardly moves.
    this.pose(this.frames - 1);
    const travel = this.root.position.clone().sub(start).setY(0);
    if (travel.length() < 0.2) travel.set(0, 0, 1);
    travel.normalize();
    this.pose(0);
    this.inner.position.set(-start.x, -this.lowest, -start.z);
    this.turn.rotation.y = Math.atan2(-travel.x, travel.z);  // R_y maps travel to +z
    this.lane.position.set(index * LANE_SPACING, 0, 0);
    this.travel = new THREE.Vector3(0, 0, 1);  // in the scene, after the turn
    this.lane.updateMatrixWorld(true);

    const material = new THREE.MeshLambertMaterial({ color: this.colour });
    const jointMaterial = new THREE.MeshLambertMaterial({ color: 0x333333 });
    this.links = [];  // [parent bone, child bone, mesh]
    const cylinder = new THREE.CylinderGeometry(0.018, 0.018, 1, 8);
    cylinder.translate(0, 0.5, 0);
    const sphere = new THREE.SphereGeometry(0.026, 10, 8);
    this.meshes = new THREE.Group();
    for (const b of this.bones) {
      if (b.parent && b.parent.isBone) {
        const m = new THREE.Mesh(cylinder, material);
        this.links.push([b.parent, b, m]);
        this.meshes.add(m);
      }
      const j = new THREE.Mesh(sphere, jointMaterial);
      j.userData.bone = b;
      this.meshes.add(j);
    }
    scene.add(this.meshes);
    this.frame = 0;
  }

  // Poses the bones at frame f (an integer in [0, frames)).
  pose(f) {
    for (const t of this.tracks) {
      if (t.property === 'position') t.bone.position.fromArray(t.values, 3 * f);
      else if (t.property === 'quaternion') t.bone.quaternion.fromArray(t.values, 4 * f);
    }
    this.lane.updateMatrixWorld(true);
  }

  lowestPoint() {
    let low = Infinity;
    const p = new THREE.Vector3();
    for (let f = 0; f < this.frames; f += Math.max(1, Math.floor(this.frames / 60))) {
      this.pose(f);
      for (const b of this.bones) low = Math.min(low, this.local(b, p).y);
    }
    this.pose(0);
    return low;
  }

  // A bone's position in the motion's own (BVH) coordinates.
  local(bone, out) {
    bone.getWorldPosition(out);
    return this.inner.worldToLocal(out);
  }

  show(f) {
    this.frame = f;
    this.pose(f);
    const a = new THREE.Vector3(), b = new THREE.Vector3(), up = new THREE.Vector3(0, 1, 0);
    for (const [parent, child, mesh] of this.links) {
      parent.getWorldPosition(a);
      child.getWorldPosition(b);
      const d = b.clone().sub(a);
      const length = d.length();
      mesh.position.copy(a);
      mesh.scale.set(1, Math.max(length, 1e-6), 1);
      if (length > 1e-9) mesh.quaternion.setFromUnitVectors(up, d.divideScalar(length));
    }
    for (const m of this.meshes.children) if (m.userData.bone) m.userData.bone.getWorldPosition(m.position);
  }

  rootWorld(out) { return this.root.getWorldPosition(out); }
  headWorld(out) {
    let top = null;
    const p = new THREE.Vector3();
    for (const b of this.bones) {
      b.getWorldPosition(p);
      if (!top || p.y > top.y) top = p.clone();
    }
    return out.copy(top);
  }

  // Frame shown at global time t (seconds), looping or holding the last frame.
  frameAt(t, loop) {
    let f = Math.floor(t / this.frameTime + 1e-9);
    if (loop) f %= this.frames;
    return Math.min(Math.max(f, 0), this.frames - 1);
  }
}

// A ground grid of 1 m squares, `size` metres across, darker every 5 m. Built of 1 m segments
// rather than long lines: a line that passes behind the camera is dropped whole by some WebGL
// rasterisers (SwiftShader, the headless browser's), which left an empty floor.
function groundGrid(size) {
  const half = Math.floor(size / 2);
  const positions = [], colours = [];
  const light = new THREE.Color(0xbdbdb8), dark = new THREE.Color(0x8c8c88);
  for (let i = -half; i <= half; ++i) {
    const c = i % 5 === 0 ? dark : light;
    for (let j = -half; j < half; ++j) {
      positions.push(i, 0, j, i, 0, j + 1, j, 0, i, j + 1, 0, i);
      for (let k = 0; k < 4; ++k) colours.push(c.r, c.g, c.b);
    }
  }
  const geometry = new THREE.BufferGeometry();
  geometry.setAttribute('position', new THREE.Float32BufferAttribute(positions, 3));
  geometry.setAttribute('color', new THREE.Float32BufferAttribute(colours, 3));
  return new THREE.LineSegments(geometry, new THREE.LineBasicMaterial({ vertexColors: true }));
}

// The contact frames to mark: the learned contacts of newer reports (what the root and the foot
// lock pin), else the lowest-point contacts.
function contactSkate(report) {
  if (!report) return null;
  const p = report.plausibility;
  if (p && p.learned_contact_skate) return p.learned_contact_skate;
  return report.checks && report.checks.skate;
}

function reportRows(report) {
  if (!report) return [];
  const c = report.checks || {};
  const s = c.skate || {};
  return [
    ['cycle frequency', fixed(c.frequency_hz, 2) + ' Hz'],
    ['lowest-point skate mean', fixed(s.mean_m_per_s, 3) + ' m/s'],
    ['lowest-point skate median', fixed(s.median_m_per_s, 3) + ' m/s'],
    ['lowest-point contact frames', String(s.contact_frames ?? '–')],
    ['dtheta first → last', fixed(report.dtheta_first, 3) + ' → ' + fixed(report.dtheta_last, 3)],
    ['speed', fixed(c.speed_m_per_s, 2) + ' m/s'],
    ...plausibilityRows(report.plausibility, (report.references || [])[0]),
  ];
}

// The plausibility block of newer reports: the skate at the contacts learned from the training
// clips (what the root and the foot lock pin), the skate of every foot point within 5 cm of the
// floor (it also counts a foot that swings low), with the model's root, the foot clearance, and
// how the feet land (analysis/landing.h) beside the real clips of the nearest gait (`ref`).
function plausibilityRows(p, ref) {
  if (!p) return [];
  const rows = [];
  if (p.skate_at_learned_contacts_m_per_s !== undefined) {
    rows.push(['skate at the learned contacts', fixed(p.skate_at_learned_contacts_m_per_s, 3) + ' m/s']);
    rows.push(['… with the model root', fixed(p.skate_at_learned_contacts_model_root_m_per_s, 3) + ' m/s']);
  }
  rows.push(['skate, every foot point low', fixed(p.skate_every_foot_m_per_s, 3) + ' m/s']);
  if (Array.isArray(p.clearance_m)) rows.push(['foot clearance L / R', p.clearance_m.map((c) => fixed(c, 3)).join(' / ') + ' m']);
  const real = (figure, digits, unit) => (ref && ref.landing ? ` (real ${fixed(figure(ref), digits)}${unit})` : '');
  if (p.landing) {
    rows.push(['low ankle speed', fixed(p.landing.low_ankle_speed_m_per_s, 3) + ' m/s' +
               real((r) => r.landing.low_ankle_speed_m_per_s, 3, '')]);
    rows.push(['approach, last 3 frames', fixed(p.landing.approach_speed_m_per_s, 2) + ' m/s' +
               real((r) => r.landing.approach_speed_m_per_s, 2, '')]);
    rows.push(['stride length', fixed(p.stride_length_m, 2) + ' m' +
               (ref && Array.isArray(ref.stride_length_m) ? ` (real ${ref.stride_length_m.map((v) => fixed(v, 2)).join('–')})` : '')]);
  }
  const hull = p.hull_distance || {};
  const far = Object.entries(hull).filter(([, d]) => d > 1e-9);
  if (far.length) rows.push(['distance to the learned hull', far.map(([k, d]) => `${k} ${fixed(d, 3)}`).join(', ')]);
  if (p.foot_lock_changes) {
    rows.push(['foot lock, largest hip / knee change', `${fixed(p.foot_lock_changes.max_hip_change_deg, 1)}° / ${fixed(p.foot_lock_changes.max_knee_change_deg, 1)}°`]);
  }
  return rows;
}

function start() {
  const style = element('style', { text: CSS }, document.head);
  void style;
  const data = JSON.parse(document.getElementById('mfgp-data').textContent);
  const view = element('div', { id: 'mfgp-view' }, document.body);
  const side = element('div', { id: 'mfgp-side' }, document.body);
  const bar = element('div', { id: 'mfgp-bar' }, document.body);
  const errorBox = element('div', { id: 'mfgp-error' }, document.body);
  element('h1', { text: data.title }, side);

  const renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
  renderer.setPixelRatio(window.devicePixelRatio || 1);
  view.appendChild(renderer.domElement);
  const scene = new THREE.Scene();
  scene.background = new THREE.Color(BACKGROUND);
  scene.add(new THREE.HemisphereLight(0xffffff, 0x888877, 2.2));
  const sun = new THREE.DirectionalLight(0xffffff, 1.2);
  sun.position.set(3, 6, 4);
  scene.add(sun);
  const grid = groundGrid(80);
  scene.add(grid);

  const motions = data.motions.map((m, i) => new Motion(m, i, scene));
  grid.position.x = Math.round((motions.length - 1) * LANE_SPACING / 2);
  const camera = new THREE.PerspectiveCamera(40, 1, 0.05, 500);
  const controls = new OrbitControls(camera, renderer.domElement);
  controls.enableDamping = false;

  // Controls.
  const row = element('div', { class: 'row' }, bar);
  const play = element('button', { id: 'mfgp-play', text: 'Pause' }, row);
  const slider = element('input', { id: 'mfgp-slider', type: 'range', min: '0', max: '0', step: '1', value: '0' }, row);
  const frameText = element('span', { id: 'mfgp-frame' }, row);
  const row2 = element('div', { class: 'row' }, bar);
  element('label', { text: 'speed' }, row2);
  const speed = element('select', { id: 'mfgp-speed' }, row2);
  for (const s of ['0.1', '0.25', '0.5', '1', '2']) element('option', { value: s, text: s + '×' }, speed);
  speed.value = '1';
  const loopLabel = element('label', {}, row2);
  const loop = element('input', { id: 'mfgp-loop', type: 'checkbox' }, loopLabel);
  loop.checked = true;
  loopLabel.append(' loop');
  const followLabel = element('label', {}, row2);
  const follow = element('input', { id: 'mfgp-follow', type: 'checkbox' }, followLabel);
  follow.checked = true;
  followLabel.append(' camera follows the selected motion');
  const closeUp = element('button', { id: 'mfgp-closeup', text: 'close-up' }, row2);
  const overview = element('button', { id: 'mfgp-overview', text: 'all motions' }, row2);
  element('span', { text: 'space: play/pause · ← →: step a frame · drag: orbit · wheel: zoom' }, row2);
  const timeline = element('canvas', { id: 'mfgp-timeline' }, bar);

  const labels = motions.map((m) => {
    const l = element('div', { class: 'mfgp-label', text: m.label }, view);
    l.style.background = hex(m.colour);
    return l;
  });
  const cards = motions.map((m, i) => {
    const card = element('div', { class: 'mfgp-motion' }, side);
    card.style.borderColor = hex(m.colour);
    element('b', { text: m.label }, card);
    const t = element('table', {}, card);
    const rows = [['source', m.source], ['frames', `${m.frames} at ${fixed(1 / m.frameTime, 1)} Hz (${fixed(m.duration, 2)} s)`],
                  ...reportRows(m.report)];
    for (const [k, v] of rows) {
      const tr = element('tr', {}, t);
      element('td', { text: k }, tr);
      element('td', { text: v }, tr);
    }
    card.addEventListener('click', () => select(i));
    return card;
  });

  let selected = 0;
  let playing = true;
  let time = 0;  // seconds of playback
  let last = performance.now();
  const longest = Math.max(...motions.map((m) => m.duration));

  function resize() {
    const w = view.clientWidth, h = view.clientHeight;
    renderer.setSize(w, h, false);
    camera.aspect = w / Math.max(h, 1);
    camera.updateProjectionMatrix();
    drawTimeline();
  }

  function drawTimeline() {
    const m = motions[selected];
    const w = timeline.clientWidth, h = timeline.clientHeight;
    timeline.width = w;
    timeline.height = h;
    const g = timeline.getContext('2d');
    g.fillStyle = '#e8e8e8';
    g.fillRect(0, 0, w, h);
    const x = (f) => (f + 0.5) / m.frames * w;
    const skate = contactSkate(m.report);
    if (skate && Array.isArray(skate.contact_at)) {
      // Contact frames, coloured by skate speed: green 0, amber 0.5 m/s, red 1 m/s and more.
      const width = Math.max(1, w / m.frames);
      skate.contact_at.forEach((f, k) => {
        const v = Math.min(1, (skate.speeds_m_per_s[k] || 0) / 1.0);
        g.fillStyle = `rgb(${Math.round(255 * Math.min(1, 2 * v))},${Math.round(200 * Math.min(1, 2 - 2 * v))},40)`;
        g.fillRect(x(f) - width / 2, 2, width, h - 4);
      });
    }
    g.fillStyle = '#000';
    g.fillRect(x(m.frame) - 1, 0, 2, h);
  }

  // Looks at the motions as they are now. All of them: from ahead and to the side, above, so that
  // the lanes spread across the picture. The selected one (close-up): from its side, perpendicular
  // to its direction of travel, a little ahead and above.
  function frameCamera(all) {
    const box = new THREE.Box3();
    const p = new THREE.Vector3();
    for (const m of all ? motions : [motions[selected]]) {
      for (const b of m.bones) box.expandByPoint(b.getWorldPosition(p));
    }
    const centre = box.getCenter(new THREE.Vector3());
    const size = box.getSize(new THREE.Vector3()).length();
    const direction = all ? new THREE.Vector3(0.45, 0.5, 1) : new THREE.Vector3(1, 0.3, 0.45);
    direction.normalize();
    controls.target.copy(centre);
    camera.position.copy(centre).add(direction.multiplyScalar(Math.max(size, 1.2) * (all ? 1.15 : 1.7)));
    controls.update();
  }

  function select(i) {
    selected = i;
    cards.forEach((c, k) => c.classList.toggle('selected', k === i));
    slider.max = String(motions[i].frames - 1);
    update();
  }

  function setPlaying(p) {
    playing = p;
    play.textContent = p ? 'Pause' : 'Play';
    last = performance.now();
  }

  const followed = new THREE.Vector3();
  function update() {
    const l = loop.checked;
    const before = motions[selected].rootWorld(new THREE.Vector3());
    for (const m of motions) m.show(m.frameAt(time, l));
    const m = motions[selected];
    if (follow.checked) {
      m.rootWorld(followed);
      const d = followed.clone().sub(before);
      d.y = 0;
      camera.position.add(d);
      controls.target.add(d);
    }
    slider.value = String(m.frame);
    let skateNow = '';
    const skate = contactSkate(m.report);
    if (skate && Array.isArray(skate.contact_at)) {
      // The fastest of the feet down at this frame (with learned contacts both legs can be).
      let v = -1;
      skate.contact_at.forEach((f, k) => { if (f === m.frame) v = Math.max(v, skate.speeds_m_per_s[k]); });
      skateNow = v >= 0 ? ` · foot down, skate ${v.toFixed(2)} m/s` : ' · no contact';
    }
    frameText.textContent = `${m.label}: frame ${m.frame + 1} / ${m.frames} · ${(m.frame * m.frameTime).toFixed(2)} s${skateNow}`;
    drawTimeline();
  }

  function render() {
    controls.update();
    renderer.render(scene, camera);
    const p = new THREE.Vector3();
    const w = view.clientWidth, h = view.clientHeight;
    motions.forEach((m, i) => {
      m.headWorld(p);
      p.y += 0.12;
      p.project(camera);
      const visible = p.z < 1 && Math.abs(p.x) < 1.2 && Math.abs(p.y) < 1.2;
      labels[i].style.display = visible ? 'block' : 'none';
      labels[i].style.left = `${(p.x + 1) / 2 * w}px`;
      labels[i].style.top = `${(1 - p.y) / 2 * h}px`;
    });
  }

  let ticks = 0;
  function tick(now) {
    if (playing) {
      time += (now - last) / 1000 * Number(speed.value);
      if (!loop.checked && time >= longest) {
        time = longest;
        setPlaying(false);
      } else if (loop.checked && time >= 1e6) {
        time = 0;
      }
      update();
    }
    last = now;
    render();
    ++ticks;
    requestAnimationFrame(tick);
  }

  // Sets the time so that the selected motion shows frame f.
  function seek(f) {
    const m = motions[selected];
    f = Math.min(Math.max(Math.round(f), 0), m.frames - 1);
    time = f * m.frameTime + 1e-6;
    update();
  }

  play.addEventListener('click', () => setPlaying(!playing));
  slider.addEventListener('input', () => { setPlaying(false); seek(Number(slider.value)); });
  closeUp.addEventListener('click', () => frameCamera(false));
  overview.addEventListener('click', () => frameCamera(true));
  loop.addEventListener('change', update);
  window.addEventListener('resize', resize);
  window.addEventListener('keydown', (e) => {
    if (e.target && e.target.tagName === 'SELECT') return;
    if (e.code === 'Space') {
      setPlaying(!playing);
      e.preventDefault();
    } else if (e.code === 'ArrowRight' || e.code === 'ArrowLeft') {
      setPlaying(false);
      seek(motions[selected].frame + (e.code === 'ArrowRight' ? 1 : -1));
      e.preventDefault();
    }
  });

  select(0);
  resize();
  frameCamera(true);
  requestAnimationFrame(tick);

  // The API (tests, scripts, the browser console). Frames count from 0.
  const p = new THREE.Vector3();
  window.mfgpViewer = {
    version: 1,
    motions: motions.map((m) => ({ label: m.label, source: m.source, frames: m.frames, frameTime: m.frameTime,
                                   hasReport: !!m.report })),
    selected: () => selected,
    select: (i) => select(i),
    frame: () => motions[selected].frame,
    frames: () => motions.map((m) => m.frame),
    playing: () => playing,
    ticks: () => ticks,
    play: () => setPlaying(true),
    pause: () => setPlaying(false),
    seek: (f) => { setPlaying(false); seek(f); render(); },
    // World positions of every joint of motion i at frame f, in the BVH's own coordinates:
    // {joints: {name: [x, y, z]}, endSites: {parent joint name: [x, y, z]}}. Leaves the shown
    // frame as it was.
    jointPositions: (i, f) => {
      const m = motions[i];
      const out = { joints: {}, endSites: {} };
      m.pose(f);
      for (const b of m.bones) {
        const v = m.local(b, p);
        if (b.name === 'ENDSITE') out.endSites[b.parent.name] = [v.x, v.y, v.z];
        else out.joints[b.name] = [v.x, v.y, v.z];
      }
      m.show(m.frame);
      return out;
    },
    // Screen rectangle (CSS pixels of the page) of motion i as drawn now: [x0, y0, x1, y1].
    screenBox: (i) => {
      const r = renderer.domElement.getBoundingClientRect();
      const box = [Infinity, Infinity, -Infinity, -Infinity];
      for (const b of motions[i].bones) {
        b.getWorldPosition(p).project(camera);
        const x = r.left + (p.x + 1) / 2 * r.width, y = r.top + (1 - p.y) / 2 * r.height;
        box[0] = Math.min(box[0], x); box[1] = Math.min(box[1], y);
        box[2] = Math.max(box[2], x); box[3] = Math.max(box[3], y);
      }
      return box;
    },
    viewRect: () => {
      const r = renderer.domElement.getBoundingClientRect();
      return [r.left, r.top, r.right, r.bottom];
    },
    // Shows or hides the skeletons, the grid and the labels (for pixel tests), and draws at once.
    show: ({ skeletons = true, grid: g = true, labels: l = true } = {}) => {
      for (const m of motions) m.meshes.visible = skeletons;
      grid.visible = g;
      for (const e of labels) e.style.visibility = l ? 'visible' : 'hidden';
      render();
    },
    frameAll: () => { frameCamera(true); render(); },
    camera: () => ({ position: camera.position.toArray(), target: controls.target.toArray() }),
    setCamera: (position, target) => {
      camera.position.fromArray(position);
      controls.target.fromArray(target);
      render();
    },
    background: BACKGROUND,
  };
}

try {
  start();
} catch (e) {
  const box = document.getElementById('mfgp-error') || element('div', { id: 'mfgp-error' }, document.body);
  box.style.display = 'block';
  box.textContent = `The viewer could not start: ${e.message}`;
  window.mfgpViewer = { error: String(e.message) };
  throw e;
}
