// Independent check of mfgp's BVH export with three.js's BVHLoader (npm three@0.187.0).
//
//   node bvh_check.mjs THREE_DIR FILE.bvh FK.csv [tolerance_m]
//
// Parses FILE.bvh with BVHLoader, plays its clip with an AnimationMixer (LoopOnce and
// clampWhenFinished, so the last frame does not wrap to time 0), and compares the world position
// of every joint at every frame with mfgp's forward kinematics in FK.csv (columns frame, bone,
// start xyz, end xyz, metres): a joint sits at its bone's start; an End Site at its leaf bone's
// end. Prints the counts and the largest error; exits 1 when a count differs or an error exceeds
// the tolerance (default 1e-4 m).
import { readFileSync } from 'node:fs';
import path from 'node:path';

import { loadBvh, playFrames } from './three_bvh.mjs';

const [threeDir, bvhPath, fkPath, tolArg] = process.argv.slice(2);
if (!threeDir || !bvhPath || !fkPath) {
  console.error('usage: node bvh_check.mjs THREE_DIR FILE.bvh FK.csv [tolerance_m]');
  process.exit(2);
}
const tolerance = tolArg ? Number(tolArg) : 1e-4;
const bvh = await loadBvh(threeDir, bvhPath);
const { THREE, bones, frames } = bvh;
const joints = bones.filter((b) => b.name !== 'ENDSITE');
const endSites = bones.filter((b) => b.name === 'ENDSITE');

// Our forward kinematics: per frame, per bone start and end.
const fk = new Map();  // bone -> array over frames of {start, end}
let fkFrames = 0;
const lines = readFileSync(fkPath, 'utf8').trim().split('\n');
for (const line of lines.slice(1)) {
  const c = line.split(',');
  const frame = Number(c[0]);
  const name = c[1];
  const v = c.slice(2).map(Number);
  if (!fk.has(name)) fk.set(name, []);
  fk.get(name)[frame] = { start: v.slice(0, 3), end: v.slice(3, 6) };
  fkFrames = Math.max(fkFrames, frame + 1);
}

const failures = [];
if (frames !== fkFrames) failures.push(`frames: BVH ${frames}, mfgp ${fkFrames}`);
if (joints.length !== fk.size) failures.push(`joints: BVH ${joints.length}, mfgp bones ${fk.size}`);
for (const j of joints) if (!fk.has(j.name)) failures.push(`joint ${j.name} is not an mfgp bone`);

let worst = 0;
let worstAt = '';
let compared = 0;
const p = new THREE.Vector3();
playFrames(bvh, failures.length === 0 ? Math.min(frames, fkFrames) : 0, (f) => {
  const check = (name, expected, what) => {
    const d = Math.hypot(p.x - expected[0], p.y - expected[1], p.z - expected[2]);
    ++compared;
    if (d > worst) { worst = d; worstAt = `${what} ${name} frame ${f}`; }
  };
  for (const j of joints) {
    j.getWorldPosition(p);
    check(j.name, fk.get(j.name)[f].start, 'joint');
  }
  for (const e of endSites) {
    e.getWorldPosition(p);
    check(e.parent.name, fk.get(e.parent.name)[f].end, 'end site of');
  }
});
console.log(`${path.basename(bvhPath)}: ${joints.length} joints + ${endSites.length} end sites, ` +
            `${frames} frames, ${compared} positions compared, max error ${worst.toExponential(3)} m` +
            (worstAt ? ` (${worstAt})` : ''));
if (worst > tolerance) failures.push(`max error ${worst} m > ${tolerance} m at ${worstAt}`);
for (const f of failures) console.error(`FAIL: ${f}`);
process.exit(failures.length ? 1 : 0);
