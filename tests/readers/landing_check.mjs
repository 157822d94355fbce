// Independent check of mfgp's landing figures (analysis/landing.h) with three.js's BVHLoader.
//
//   node landing_check.mjs THREE_DIR FILE.bvh REPORT.json [--trace]
//
// REPORT.json is `mfgp-synth convert --report` (a captured clip) or `mfgp-synth generate --report` (a
// generated motion); its "landing" block holds the figures and the contact flags they were measured
// at ("down": per leg one character per frame). From the BVH alone,
// played by an AnimationMixer, it takes the world positions of the joints lfoot and rfoot (the
// ankles) and, at the report's contact flags, recomputes: the median horizontal speed of the lower
// ankle over the frames where it is within 5 cm of the lowest ankle height, the mean ankle speed
// over the last 3 frames before each contact onset, the approach heights 1..10 frames before, and
// each leg's fraction of frames down. Exits 1 when one differs from the report by more than 1e-3
// (relative, or 1e-4 m or m/s absolute). --trace prints the lower ankle per frame instead.
import { readFileSync } from 'node:fs';
import path from 'node:path';

import { loadBvh, playFrames } from './three_bvh.mjs';

const [threeDir, bvhPath, reportPath, flag] = process.argv.slice(2);
if (!threeDir || !bvhPath || !reportPath) {
  console.error('usage: node landing_check.mjs THREE_DIR FILE.bvh REPORT.json [--trace]');
  process.exit(2);
}
const bvh = await loadBvh(threeDir, bvhPath);
const report = JSON.parse(readFileSync(reportPath, 'utf8'));
const figures = report.landing ?? report.plausibility?.landing;
const flags = figures?.down;
if (!figures || !flags) {
  console.error(`FAIL: ${reportPath} has no landing figures or contact flags`);
  process.exit(1);
}

const { THREE, bones, frames, dt } = bvh;
const ankles = ['lfoot', 'rfoot'].map((n) => bones.find((b) => b.name === n));
if (ankles.some((a) => !a)) {
  console.error('FAIL: the BVH has no lfoot or rfoot joint');
  process.exit(1);
}
const pos = [[], []];  // per leg, per frame: [x, y, z]
const p = new THREE.Vector3();
playFrames(bvh, frames, () => {
  ankles.forEach((a, leg) => {
    a.getWorldPosition(p);
    pos[leg].push([p.x, p.y, p.z]);
  });
});
const k = Math.max(1, Math.round(1 / 30 / dt));
const speed = (t, leg) => {
  const a = Math.max(0, Math.min(t, frames - 1 - k)), b = Math.min(frames - 1, a + k);
  const [pa, pb] = [pos[leg][a], pos[leg][b]];
  return Math.hypot(pb[0] - pa[0], pb[2] - pa[2]) / ((b - a) * dt);
};
const height = (t, leg) => pos[leg][t][1];
let lowest = Infinity;
for (let t = 0; t < frames; ++t) lowest = Math.min(lowest, height(t, 0), height(t, 1));
const low = [];
for (let t = 0; t < frames; ++t) {
  const leg = height(t, 0) <= height(t, 1) ? 0 : 1;
  if (height(t, leg) - lowest < 0.05) low.push(speed(t, leg));
  if (flag === '--trace') {
    console.log(`${t} leg ${leg} height ${(height(t, leg) - lowest).toFixed(3)} speed ${speed(t, leg).toFixed(2)} ` +
                `down ${flags[0][t]}${flags[1][t]}`);
  }
}
const sorted = [...low].sort((a, b) => a - b);
const median = sorted[Math.min(sorted.length - 1, Math.floor(0.5 * sorted.length))];
const A = Math.max(1, Math.round(1 / 3 / dt)), last = Math.max(1, Math.round(0.1 / dt));
const approach = [], h = Array(A).fill(0);
const down = [0, 0];
for (let leg = 0; leg < 2; ++leg) {
  for (let t = 0; t < frames; ++t) down[leg] += flags[leg][t] === '1' ? 1 / frames : 0;
  for (let t = Math.max(A, last); t < frames; ++t) {
    if (flags[leg][t] !== '1' || flags[leg][t - 1] === '1') continue;
    let sum = 0;
    for (let tau = 1; tau <= last; ++tau) sum += speed(t - tau, leg);
    approach.push(sum / last);
    for (let tau = 1; tau <= A; ++tau) h[tau - 1] += height(t - tau, leg) - lowest;
  }
}
const mean = approach.reduce((a, b) => a + b, 0) / approach.length;
const checks = [
  ['low_ankle_speed_m_per_s', median, figures.low_ankle_speed_m_per_s],
  ['low_frames', low.length, figures.low_frames],
  ['onsets', approach.length, figures.onsets],
  ['approach_speed_m_per_s', mean, figures.approach_speed_m_per_s],
  ['down_fraction left', down[0], figures.down_fraction[0]],
  ['down_fraction right', down[1], figures.down_fraction[1]],
  ...h.map((v, i) => [`approach_height_m[${i}]`, v / approach.length, figures.approach_height_m[i]]),
];
const failures = [];
for (const [name, ours, theirs] of checks) {
  const ok = Math.abs(ours - theirs) <= Math.max(1e-4, 1e-3 * Math.abs(theirs));
  if (!ok) failures.push(`${name}: three.js ${ours}, mfgp ${theirs}`);
}
console.log(`${path.basename(bvhPath)}: ${frames} frames, ${approach.length} onsets, low-ankle speed ` +
            `${median.toFixed(4)} m/s (mfgp ${Number(figures.low_ankle_speed_m_per_s).toFixed(4)}), approach ` +
            `${mean.toFixed(4)} m/s (mfgp ${Number(figures.approach_speed_m_per_s).toFixed(4)})`);
for (const f of failures) console.error(`FAIL: ${f}`);
process.exit(failures.length ? 1 : 0);
