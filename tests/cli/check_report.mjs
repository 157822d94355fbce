// Checks one `mfgp-synth generate --report` file.
//   node check_report.mjs REPORT.json FRAMES [frequency|nofrequency|contracts] [skate]
// Always: the frame count, all values finite, bone lengths constant (< 1e-9 m). Unless
// `contracts` (a model trained for a few iterations): the root height back where it started after
// whole cycles (|drift| < 0.03 m) and a positive speed. `frequency`: the cycle frequency
// measured from the output within 2% of dtheta / (2 pi model frame time). `skate`: the mean foot
// skate at the learned contacts (synth/contacts.h) at most three times that of the real training
// clips of the gait at their own contacts.
import { readFileSync } from 'node:fs';

const [file, framesArg, freq, skate] = process.argv.slice(2);
const r = JSON.parse(readFileSync(file, 'utf8'));
const c = r.checks;
const fail = [];
if (r.frames !== Number(framesArg)) fail.push(`frames ${r.frames}, expected ${framesArg}`);
if (!c.finite) fail.push('non-finite values');
if (!(c.bone_length_error_m < 1e-9)) fail.push(`bone length error ${c.bone_length_error_m} m`);
if (freq !== 'contracts') {
  if (c.root_height_drift_m === null || !(Math.abs(c.root_height_drift_m) < 0.03)) fail.push(`root height drift ${c.root_height_drift_m} m`);
  if (!(r.checks.speed_m_per_s > 0)) fail.push(`speed ${r.checks.speed_m_per_s}`);
}
if (freq === 'frequency') {
  const rel = Math.abs(c.frequency_hz - c.expected_frequency_hz) / c.expected_frequency_hz;
  if (!(rel < 0.02)) fail.push(`cycle ${c.frequency_hz} Hz, dtheta asks ${c.expected_frequency_hz} Hz`);
}
if (skate === 'skate') {
  const ref = r.references[0];
  if (!ref) fail.push('no reference clips');
  else {
    const at = r.plausibility.skate_at_learned_contacts_m_per_s, real = ref.skate_at_contacts_m_per_s;
    if (!(at <= 3 * real)) fail.push(`skate at the learned contacts ${at} m/s, real ${ref.label} at their contacts ${real} m/s`);
  }
}
const ref = r.references.map((x) => `${x.label} skate ${x.skate.mean_m_per_s.toFixed(3)} m/s`).join(', ');
console.log(`${file}: ${r.frames} frames, cycle ${c.frequency_hz?.toFixed(3)} Hz (dtheta: ${c.expected_frequency_hz?.toFixed(3)}), ` +
            `skate at the learned contacts ${r.plausibility.skate_at_learned_contacts_m_per_s?.toFixed(3)} m/s, of the lowest point ${c.skate.mean_m_per_s?.toFixed(3)} m/s; ${ref}`);
if (fail.length) {
  console.error(`FAIL ${file}: ${fail.join('; ')}`);
  process.exit(1);
}
