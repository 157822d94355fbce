// The page of `mfgp-synth view` in a real browser (headless Chromium, driven by puppeteer-core):
//
//   node viewer_check.mjs NODE_DIR CHROMIUM PAGE.html SHOT.png FK0.csv FK1.csv
//
// Checks, each printed with what it measured:
//   1. the page loads from file:// with the network switched off and asks for nothing else;
//   2. no console errors and no uncaught exceptions;
//   3. the frame counter advances while playing; space pauses and plays; the arrow keys step a frame;
//   4. motions 0 and 1: every joint's world position read from the page (window.mfgpViewer) at
//      3 frames equals mfgp's forward kinematics (FK0/FK1.csv: frame, bone, start xyz, end xyz;
//      a joint at its bone's start, an End Site at its bone's end) within 1e-4 m;
//   5. a screenshot (SHOT.png) is taken; the pixels that change when the skeletons are hidden lie
//      inside the projected boxes of the motions, and every motion's box holds some of them;
//   6. the side panel shows the figures of the report of every motion that has one.
// Exits 1 on the first failed check.
import { readFileSync, writeFileSync } from 'node:fs';
import { createRequire } from 'node:module';
import path from 'node:path';
import { pathToFileURL } from 'node:url';

const [nodeDir, chromium, pagePath, shotPath, ...fkPaths] = process.argv.slice(2);
if (!nodeDir || !chromium || !pagePath || !shotPath || fkPaths.length !== 2) {
  console.error('usage: node viewer_check.mjs NODE_DIR CHROMIUM PAGE.html SHOT.png FK0.csv FK1.csv');
  process.exit(2);
}
const require = createRequire(path.join(path.resolve(nodeDir), 'package.json'));
const puppeteer = require('puppeteer-core');
const started = Date.now();
const tolerance = 1e-4;
const failures = [];
const check = (ok, what) => {
  console.log(`${ok ? 'ok  ' : 'FAIL'} ${what}`);
  if (!ok) failures.push(what);
};
const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

function readFk(file) {
  const fk = new Map();  // frame -> Map(bone -> {start, end})
  for (const line of readFileSync(file, 'utf8').trim().split('\n').slice(1)) {
    const c = line.split(',');
    const f = Number(c[0]);
    const v = c.slice(2).map(Number);
    if (!fk.has(f)) fk.set(f, new Map());
    fk.get(f).set(c[1], { start: v.slice(0, 3), end: v.slice(3, 6) });
  }
  return fk;
}

const browser = await puppeteer.launch({
  executablePath: chromium,
  headless: true,
  // --no-sandbox: CI runs as root. SwiftShader: WebGL without a GPU.
  args: ['--no-sandbox', '--enable-unsafe-swiftshader', '--use-angle=swiftshader', '--window-size=1280,800',
         '--disable-background-networking', '--no-first-run'],
});
let exitCode = 0;
try {
  const page = await browser.newPage();
  await page.setViewport({ width: 1280, height: 800 });
  const consoleErrors = [];
  page.on('console', (m) => { if (m.type() === 'error') consoleErrors.push(m.text()); });
  page.on('pageerror', (e) => consoleErrors.push(`uncaught: ${e.message}`));
  // 1. No network: the browser is offline, and every request but the page itself is refused and counted.
  await page.setOfflineMode(true);
  await page.setRequestInterception(true);
  const pageUrl = pathToFileURL(path.resolve(pagePath)).href;
  const otherRequests = [];
  page.on('request', (r) => {
    // The page itself, and the screenshots this script decodes inside it (data: URLs, no network).
    if (r.url() === pageUrl || r.url().startsWith('data:')) return r.continue();
    otherRequests.push(r.url());
    return r.abort();
  });
  await page.goto(pageUrl, { waitUntil: 'load' });
  await page.waitForFunction('window.mfgpViewer && (window.mfgpViewer.error || window.mfgpViewer.ticks() > 5)',
                             { timeout: 20000 });
  const startError = await page.evaluate(() => window.mfgpViewer.error || null);
  check(!startError, `viewer started${startError ? ': ' + startError : ''}`);
  if (startError) throw new Error(startError);
  const motions = await page.evaluate(() => window.mfgpViewer.motions);
  console.log(`     ${motions.length} motions: ${motions.map((m) => `${m.label} (${m.frames} frames, ${(1 / m.frameTime).toFixed(1)} Hz)`).join(', ')}`);

  // 3. Playback and keyboard.
  // From frame 0, so that 0.8 s of playing cannot wrap the loop (the first motion has 75 frames).
  const f0 = await page.evaluate(() => { window.mfgpViewer.seek(0); window.mfgpViewer.play(); return window.mfgpViewer.frame(); });
  await sleep(800);
  const f1 = await page.evaluate(() => window.mfgpViewer.frame());
  check(await page.evaluate(() => window.mfgpViewer.playing()) && f1 > f0,
        `frame counter advances while playing: ${f0} -> ${f1} in 0.8 s`);
  const [shown, counter] = await page.evaluate(() => [window.mfgpViewer.frame(), document.getElementById('mfgp-frame').textContent]);
  check(counter.includes(`frame ${shown + 1} / ${motions[0].frames}`), `frame counter reads "${counter}" at frame ${shown}`);
  await page.keyboard.press('Space');
  const paused = !(await page.evaluate(() => window.mfgpViewer.playing()));
  const fp = await page.evaluate(() => window.mfgpViewer.frame());
  await sleep(300);
  const fp2 = await page.evaluate(() => window.mfgpViewer.frame());
  check(paused && fp === fp2, `space pauses (frame stays ${fp} -> ${fp2})`);
  await page.keyboard.press('ArrowRight');
  await page.keyboard.press('ArrowRight');
  const fr = await page.evaluate(() => window.mfgpViewer.frame());
  await page.keyboard.press('ArrowLeft');
  const fl = await page.evaluate(() => window.mfgpViewer.frame());
  check(fr === Math.min(fp + 2, motions[0].frames - 1) && fl === fr - 1,
        `arrow keys step: ${fp} -> right, right ${fr} -> left ${fl}`);
  await page.keyboard.press('Space');
  check(await page.evaluate(() => window.mfgpViewer.playing()), 'space plays again');
  await page.evaluate(() => window.mfgpViewer.pause());

  // 4. Joint positions against mfgp's forward kinematics.
  for (let i = 0; i < 2; ++i) {
    const fk = readFk(fkPaths[i]);
    const frames = motions[i].frames;
    check(fk.size === frames, `motion ${i} (${motions[i].label}): ${frames} frames in the page, ${fk.size} in ${path.basename(fkPaths[i])}`);
    let worst = 0, where = '', compared = 0;
    for (const f of [0, Math.floor(frames / 2), frames - 1]) {
      const p = await page.evaluate((m, k) => window.mfgpViewer.jointPositions(m, k), i, f);
      const bones = fk.get(f);
      const names = Object.keys(p.joints);
      if (names.length !== bones.size) failures.push(`motion ${i}: ${names.length} joints, ${bones.size} bones`);
      const compare = (got, want, what) => {
        const d = Math.hypot(got[0] - want[0], got[1] - want[1], got[2] - want[2]);
        ++compared;
        if (d > worst) { worst = d; where = `${what}, frame ${f}`; }
      };
      for (const n of names) {
        if (!bones.has(n)) { failures.push(`motion ${i}: joint ${n} is not an mfgp bone`); continue; }
        compare(p.joints[n], bones.get(n).start, n);
      }
      for (const [n, v] of Object.entries(p.endSites)) compare(v, bones.get(n).end, `end site of ${n}`);
    }
    check(compared > 0 && worst <= tolerance,
          `motion ${i} (${motions[i].label}): ${compared} joint positions at 3 frames, max error ${worst.toExponential(2)} m (${where}) <= ${tolerance} m`);
  }

  // 5. The screenshot and where its skeleton pixels are.
  await page.evaluate(() => { window.mfgpViewer.seek(0); window.mfgpViewer.frameAll(); window.mfgpViewer.show({ labels: false }); });
  const withSkeletons = await page.screenshot({ encoding: 'base64' });
  writeFileSync(shotPath, Buffer.from(withSkeletons, 'base64'));
  await page.evaluate(() => window.mfgpViewer.show({ skeletons: false, labels: false }));
  const without = await page.screenshot({ encoding: 'base64' });
  const boxes = await page.evaluate((n) => Array.from({ length: n }, (_, i) => window.mfgpViewer.screenBox(i)), motions.length);
  await page.evaluate(() => window.mfgpViewer.show());
  const counts = await page.evaluate(async (a, b, boxList) => {
    const pixels = async (b64) => {
      const img = new Image();
      img.src = 'data:image/png;base64,' + b64;
      await img.decode();
      const c = document.createElement('canvas');
      c.width = img.width; c.height = img.height;
      const g = c.getContext('2d');
      g.drawImage(img, 0, 0);
      return g.getImageData(0, 0, c.width, c.height);
    };
    const A = await pixels(a), B = await pixels(b);
    const margin = 12;  // pixels: the bones' drawn radius and the joints' spheres
    const inside = boxList.map(() => 0);
    let changed = 0, outside = 0;
    for (let y = 0; y < A.height; ++y) {
      for (let x = 0; x < A.width; ++x) {
        const k = 4 * (y * A.width + x);
        const d = Math.abs(A.data[k] - B.data[k]) + Math.abs(A.data[k + 1] - B.data[k + 1]) + Math.abs(A.data[k + 2] - B.data[k + 2]);
        if (d < 24) continue;
        ++changed;
        let hit = false;
        boxList.forEach((r, i) => {
          if (x >= r[0] - margin && x <= r[2] + margin && y >= r[1] - margin && y <= r[3] + margin) { ++inside[i]; hit = true; }
        });
        if (!hit) ++outside;
      }
    }
    return { changed, outside, inside, width: A.width, height: A.height };
  }, withSkeletons, without, boxes);
  writeFileSync(shotPath.replace(/\.png$/, '.boxes.json'), JSON.stringify({ boxes, counts }, null, 1));
  const minInside = Math.min(...counts.inside);
  check(counts.changed > 2000 && counts.outside <= 0.02 * counts.changed && minInside >= 300,
        `screenshot ${counts.width}x${counts.height}: ${counts.changed} skeleton pixels, ${counts.outside} outside the ` +
        `motions' boxes (<= 2%), fewest in one box ${minInside} (>= 300)`);

  // 6. Report figures beside the motions.
  const panel = await page.$eval('#mfgp-side', (e) => e.innerText);
  const reported = await page.evaluate(() => JSON.parse(document.getElementById('mfgp-data').textContent).motions
    .map((m) => (m.report ? m.report.checks.skate.mean_m_per_s.toFixed(3) : null)));
  for (const [i, skate] of reported.entries()) {
    if (skate !== null) check(panel.includes(`${skate} m/s`), `motion ${i}: its report's skate ${skate} m/s is shown`);
  }
  const markers = await page.evaluate(() => JSON.parse(document.getElementById('mfgp-data').textContent).motions
    .map((m) => (m.report ? m.report.checks.skate.contact_at.length : 0)));
  check(markers.some((n) => n > 0), `contact frames to mark on the timeline: ${markers.join(', ')}`);

  check(otherRequests.length === 0, `requests other than the page: ${otherRequests.length}${otherRequests.length ? ' (' + otherRequests.slice(0, 3).map((u) => u.slice(0, 80)).join(', ') + ')' : ''}`);
  check(consoleErrors.length === 0, `console errors: ${consoleErrors.length}${consoleErrors.length ? ' (' + consoleErrors.slice(0, 3).join(' | ') + ')' : ''}`);
} catch (e) {
  console.error(`FAIL: ${e.message}`);
  exitCode = 1;
} finally {
  await browser.close();
}
const seconds = (Date.now() - started) / 1000;
check(seconds < 60, `browser checks took ${seconds.toFixed(1)} s (< 60 s)`);
process.exit(exitCode || (failures.length ? 1 : 0));
