// What the three.js checks share (bvh_check.mjs, landing_check.mjs): three.js and its BVHLoader
// from THREE_DIR (npm three), a BVH parsed by it, and its clip played frame by frame with an
// AnimationMixer (LoopOnce and clampWhenFinished, so the last frame does not wrap to time 0).
import { readFileSync } from 'node:fs';
import { pathToFileURL } from 'node:url';
import path from 'node:path';

// { THREE, result: BVHLoader's { skeleton, clip }, bones, times, frames, dt } for FILE.bvh.
export async function loadBvh(threeDir, bvhPath) {
  const THREE = await import(pathToFileURL(path.join(threeDir, 'build/three.module.js')).href);
  const { BVHLoader } = await import(
    pathToFileURL(path.join(threeDir, 'examples/jsm/loaders/BVHLoader.js')).href);
  const result = new BVHLoader().parse(readFileSync(bvhPath, 'utf8'));
  const bones = result.skeleton.bones;
  const times = result.clip.tracks[0].times;
  const dt = times.length > 1 ? times[1] - times[0] : 1 / 30;
  return { THREE, result, bones, times, frames: times.length, dt };
}

// Poses the skeleton at each of the first `frames` frames in turn (world matrices updated) and
// calls visit(f) there.
export function playFrames(bvh, frames, visit) {
  const { THREE, result, bones, times } = bvh;
  const mixer = new THREE.AnimationMixer(bones[0]);
  const action = mixer.clipAction(result.clip);
  action.setLoop(THREE.LoopOnce, 1);
  action.clampWhenFinished = true;
  action.play();
  for (let f = 0; f < frames; ++f) {
    mixer.setTime(times[f]);
    bones[0].updateMatrixWorld(true);
    if (visit(f) === false) break;
  }
}
