// Measures how many updates per second the viewer shows while a slider is
// dragged (not a test: the number goes in docs/viewer.md). Starts `shaderjit
// serve` at the given size, selects the floor in headless Chromium, grabs
// `amplitude` (waits for the reader), then drags it back and forth with
// real mouse events for a few seconds and counts the frames the page drew.
//
//   SHADERJIT_TOOL=build/tools/shaderjit/shaderjit \
//   NODE_PATH=build/unittests/Viewer/npm/node_modules \
//   node unittests/Viewer/drag-rate.js [--width 1920 --height 1080]
//        [--seconds 5] [--param amplitude] [--screenshot docs/viewer.png]
'use strict';

const { startServer } = require('./lib.js');
const { launch, selectObject, waitForReader } = require('./browser.js');

function option(name, fallback) {
  const k = process.argv.indexOf('--' + name);
  return k >= 0 ? process.argv[k + 1] : fallback;
}

(async () => {
  const width = Number(option('width', 1920)), height = Number(option('height', 1080));
  const seconds = Number(option('seconds', 5));
  const param = option('param', 'amplitude');
  const shot = option('screenshot', null);
  const server = await startServer(['--width', String(width), '--height', String(height)]);
  const browser = await launch({ width: 1600, height: 1000 });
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

    const start = await page.evaluate(() => ({ frames: window.viewer.frames }));
    const samples = [];
    const onFrame = () => page.evaluate(() => {
      const h = window.viewer.header;
      const t = window.viewer.timing;
      return { serverMs: h.serverMs, shadeMs: h.shadeMs, specialized: h.specialized,
               fetchMs: t.fetchMs, drawMs: t.drawMs };
    });
    const t0 = Date.now();
    let moves = 0;
    while (Date.now() - t0 < seconds * 1000) {
      const t = (Date.now() - t0) / 1000;
      await page.mouse.move(mid + amp * Math.sin(t * 2 * Math.PI / 2), y);
      moves++;
      if (moves % 25 === 0)
        samples.push(await onFrame());
    }
    const elapsed = (Date.now() - t0) / 1000;
    await page.mouse.up();
    await page.evaluate(() => window.viewer.idle());
    const end = await page.evaluate(() => ({ frames: window.viewer.frames,
                                             trip: document.getElementById('st-trip').textContent }));
    const frames = end.frames - start.frames;
    const avg = (k) => samples.reduce((a, s) => a + s[k], 0) / Math.max(1, samples.length);
    const h = await page.evaluate(() => window.viewer.header);
    console.log(`${width}x${height}, dragging ${param} of the floor (${h.pixels} pixels, ` +
                `${h.bytesPerPixel} cache bytes/pixel):`);
    console.log(`  ${frames} updates in ${elapsed.toFixed(2)} s = ` +
                `${(frames / elapsed).toFixed(1)} updates/s (${moves} mouse moves)`);
    console.log(`  reader ${avg('shadeMs').toFixed(1)} ms, server ${avg('serverMs').toFixed(1)} ms ` +
                `per update (mean of ${samples.length} samples); last round trip ${end.trip}`);
    console.log(`  page: fetch ${avg('fetchMs').toFixed(1)} ms (request to ArrayBuffer), ` +
                `putImageData and stats ${avg('drawMs').toFixed(1)} ms`);
    console.log(`  all sampled frames from the reader: ${samples.every((s) => s.specialized)}`);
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
