// Screenshots, animation frames and frame-time measurements of a viewer page
// in Debian's headless Chromium (for docs/viewer.md; not part of CTest).
//   node capture.mjs NODE_MODULES_PARENT PAGE.html OUT [options]
// Options: --size WxH  --t STEP  --select AGENT  --zoom FACTOR  --center X,Y  --hover X,Y
//          --frames N --from T0 --to T1   (OUT is a prefix: OUT-000.png, ...)
//          --measure SECONDS --speed STEPS_PER_S [--flush 1]   (plays, prints frame stats
//          as JSON; --flush 1 forces each frame's rasterization inside the timed part)
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { createRequire } from 'node:module';
import { pathToFileURL } from 'node:url';

const [modules, pageFile, out, ...rest] = process.argv.slice(2);
const opt = {};
for (let k = 0; k < rest.length; k += 2) opt[rest[k].replace(/^--/, '')] = rest[k + 1];
const require = createRequire(path.join(path.resolve(modules), 'package.json'));
const { chromium } = require('playwright-core');

const [width, height] = (opt.size || '1280x800').split('x').map(Number);
const profile = fs.mkdtempSync(path.join(os.tmpdir(), 'mawpf-capture-'));
const context = await chromium.launchPersistentContext(profile, {
  executablePath: '/usr/bin/chromium', headless: true, viewport: { width, height }, deviceScaleFactor: 1,
  args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
    '--disable-background-networking', '--disable-component-update', '--disable-sync'],
});
try {
  const page = context.pages()[0] || await context.newPage();
  await page.goto(pathToFileURL(path.resolve(pageFile)).href);
  await page.waitForFunction(() => window.mawpfViewer !== undefined);
  const v = (fn, arg) => page.evaluate(fn, arg);
  await v(() => window.mawpfViewer.pause());
  if (opt.zoom) await v((z) => window.mawpfViewer.zoom(z), Number(opt.zoom));
  if (opt.center) await v(([x, y]) => window.mawpfViewer.centerOn(x, y), opt.center.split(',').map(Number));
  if (opt.select) await v((i) => window.mawpfViewer.select(i), Number(opt.select));
  if (opt.measure) {
    if (opt.speed) await page.selectOption('#speed', opt.speed);
    await v((flush) => { window.mawpfViewer.seek(0); window.mawpfViewer.resetStats(flush); window.mawpfViewer.play(); },
      opt.flush === '1');
    await page.waitForTimeout(Number(opt.measure) * 1000);
    console.log(JSON.stringify(await v(() => window.mawpfViewer.frameStats())));
  } else if (opt.frames) {
    const n = Number(opt.frames), from = Number(opt.from || 0), to = Number(opt.to || 0);
    for (let k = 0; k < n; ++k) {
      await v((t) => window.mawpfViewer.seek(t), from + ((to - from) * k) / Math.max(1, n - 1));
      await page.screenshot({ path: `${out}-${String(k).padStart(3, '0')}.png` });
    }
  } else {
    if (opt.t) await v((t) => window.mawpfViewer.seek(t), Number(opt.t));
    if (opt.hover) {  // the mouse over the centre of cell X,Y (shows the tooltip)
      const c = await v(([x, y]) => window.mawpfViewer.cellCenter(x, y), opt.hover.split(',').map(Number));
      const box = await page.locator('#view').boundingBox();
      await page.mouse.move(box.x + c.x, box.y + c.y);
    }
    await page.screenshot({ path: out });
  }
} finally {
  await context.close();
  fs.rmSync(profile, { recursive: true, force: true });
}
