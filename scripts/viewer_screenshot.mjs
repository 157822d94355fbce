// A picture of a page of `mfgp-synth view`, taken in headless Chromium (puppeteer-core, which
// `scripts/setup.sh --with-node build --with-browser` installs with Debian's chromium):
//   node scripts/viewer_screenshot.mjs PAGE.html OUT.png [FRAME] [NODE_DIR]
// Selects the first motion that has a report (its contacts mark the timeline), shows every motion
// at FRAME (default 20) of that one, framed by the "all motions" camera, at 1400 x 800 pixels. The README's picture (docs/viewer.png) is made this way from
// out/demo/viewer.html.
import { writeFileSync } from 'node:fs';
import { createRequire } from 'node:module';
import path from 'node:path';
import { pathToFileURL } from 'node:url';

const [pagePath, outPath, frameArg, nodeDirArg] = process.argv.slice(2);
if (!pagePath || !outPath) {
  console.error('usage: node scripts/viewer_screenshot.mjs PAGE.html OUT.png [FRAME] [NODE_DIR]');
  process.exit(2);
}
const nodeDir = path.resolve(nodeDirArg || 'build/node');
const puppeteer = createRequire(path.join(nodeDir, 'package.json'))('puppeteer-core');
const browser = await puppeteer.launch({
  executablePath: process.env.CHROMIUM || '/usr/bin/chromium',
  headless: true,
  args: ['--no-sandbox', '--enable-unsafe-swiftshader', '--use-angle=swiftshader'],
});
try {
  const page = await browser.newPage();
  await page.setViewport({ width: 1400, height: 800 });
  await page.goto(pathToFileURL(path.resolve(pagePath)).href);
  await page.waitForFunction('window.mfgpViewer && (window.mfgpViewer.error || window.mfgpViewer.ticks() > 2)');
  const error = await page.evaluate(() => window.mfgpViewer.error || null);
  if (error) throw new Error(error);
  await page.evaluate((f) => {
    const v = window.mfgpViewer;
    v.select(Math.max(0, v.motions.findIndex((m) => m.hasReport)));
    v.seek(f);
    v.frameAll();
  }, Number(frameArg || 20));
  writeFileSync(outPath, await page.screenshot());
  console.log(`wrote ${outPath}`);
} finally {
  await browser.close();
}
