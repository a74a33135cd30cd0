// Measures how many updates per second the viewer shows while a slider is
// dragged (not a test: the number goes in docs/viewer.md). Starts `shaderjit
// serve` at the given size, selects the floor in headless Chromium, grabs
// `amplitude` (waits for the reader), then drags it back and forth with
// real mouse events for a few seconds and counts the frames the page drew.
//
//   SHADERJIT_TOOL=build/tools/shaderjit/shaderjit \
//   NODE_PATH=build/unittests/Viewer/npm/node_modules \
//   node unittests/Viewer/drag-rate.js [--width 1920 --height 1080]
//        [--seconds 5] [--param amplitude] [--viewport 1600x1000]
//        [--screenshot docs/viewer.png]
'use strict';

const { startServer } = require('./lib.js');
const { launch, selectObject, waitForReader } = require('./browser.js');

function option(name, fallback) {
  const k = process.argv.indexOf('--' + name);
  return k >= 0 ? process.argv[k + 1] : fallback;
}

function median(v) {
  const s = [...v].sort((a, b) => a - b);
  return s.length ? s[s.length >> 1] : NaN;
}

(async () => {
  const width = Number(option('width', 1920)), height = Number(option('height', 1080));
  const seconds = Number(option('seconds', 5));
  const param = option('param', 'amplitude');
  const shot = option('screenshot', null);
  const server = await startServer(['--width', String(width), '--height', String(height)]);
  const [vw, vh] = option('viewport', '1600x1000').split('x').map(Number);
  const browser = await launch({ width: vw, height: vh });
  const { page } = browser;
  try {
    await page.goto(server.url + '/');
    await page.evaluate(() => window.viewer.ready);
    await selectObject(page, 'floor');

    const slider = page.locator(`input[type=range][data-param=${param}]`);
    await slider.scrollIntoViewIfNeeded();
    const box = await slider.boundingBox();
    const y = box.y + box.height / 2;
    const mid = box.x + box.width * 0.5, amp = box.width * 0.3;
    // Grab: the specialization compiles (the unspecialized shader serves
    // meanwhile); wait until the reader shades.
    await page.mouse.move(mid, y);
    await page.mouse.down();
    await page.mouse.move(mid + 2, y);
    await waitForReader(page, [param]);

    const before = await page.evaluate(() => window.viewer.history.length);
    const t0 = Date.now();
    let moves = 0;
    while (Date.now() - t0 < seconds * 1000) {
      // Back and forth across 60% of the slider every 2 seconds.
      const t = (Date.now() - t0) / 1000;
      await page.mouse.move(mid + amp * Math.sin(t * Math.PI), y);
      moves++;
    }
    const elapsed = (Date.now() - t0) / 1000;
    const frames = (await page.evaluate((n) => window.viewer.history.slice(n), before));
    await page.mouse.up();
    await page.evaluate(() => window.viewer.idle());
    const h = await page.evaluate(() => window.viewer.header);
    const m = (k) => median(frames.map((f) => f[k])).toFixed(1);
    const deltas = frames.filter((f) => f.format === 'rgb8-delta').length;
    console.log(`${width}x${height}, dragging ${param} of the floor (${h.pixels} pixels, ` +
                `${h.bytesPerPixel} cache bytes/pixel):`);
    console.log(`  ${frames.length} updates in ${elapsed.toFixed(2)} s = ` +
                `${(frames.length / elapsed).toFixed(1)} updates/s (${moves} mouse moves)`);
    console.log(`  median per update: reader ${m('shadeMs')} ms, Session::setValue ${m('sessionMs')} ms, ` +
                `server ${m('serverMs')} ms, request to ArrayBuffer ${m('fetchMs')} ms, ` +
                `drawing ${m('drawMs')} ms, ${(median(frames.map((f) => f.bytes)) / 1e6).toFixed(2)} MB`);
    console.log(`  ${deltas} of ${frames.length} frames were deltas (median ` +
                `${(100 * median(frames.map((f) => f.changed / f.count))).toFixed(0)}% of the pixels changed); ` +
                `all from the reader: ${frames.every((f) => f.specialized)}`);
    if (shot) {
      await page.screenshot({ path: shot });
      console.log('  wrote ' + shot);
    }
  } finally {
    await browser.close();
    await server.stop();
  }
})().catch((e) => {
  console.error(e);
  process.exit(1);
});
