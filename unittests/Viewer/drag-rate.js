// Measures how many updates per second the viewer shows while a slider is
// dragged (not a test: the numbers go in docs/viewer.md). Starts `shaderjit
// serve` at the given size, selects the floor in headless Chromium, grabs
// the slider of --param (waits for the reader), then drags it back and
// forth with real mouse events for a few seconds and counts the frames the
// page drew; --link emulates a slower link (Mbit/s, latency ms).
//
//   SHADERJIT_TOOL=build/tools/shaderjit/shaderjit \
//   NODE_PATH=build/unittests/Viewer/npm/node_modules \
//   node unittests/Viewer/drag-rate.js [--width 1920 --height 1080]
//        [--seconds 5] [--param amplitude] [--previews on|off]
//        [--link 100,20] [--in-flight 1] [--viewport 1600x1000]
//        [--screenshot docs/viewer.webp]
//
// --in-flight 2 lets two preview updates overlap (the page's
// viewer.maxInFlight): what a transport that pushes frames would gain.
'use strict';

const { startServer } = require('./lib.js');
const { launch, selectObject, throttle, setPreviews, dragSlider, describeDrag } =
  require('./browser.js');

function option(name, fallback) {
  const k = process.argv.indexOf('--' + name);
  return k >= 0 ? process.argv[k + 1] : fallback;
}

/// Writes a screenshot of the page; a .webp one is encoded by Chromium
/// (quality 0.5), a tenth of the PNG's size.
async function screenshot(page, file) {
  if (!file.endsWith('.webp'))
    return page.screenshot({ path: file });
  const png = (await page.screenshot()).toString('base64');
  const url = await page.evaluate(async (data) => {
    const img = new Image();
    img.src = 'data:image/png;base64,' + data;
    await img.decode();
    const c = document.createElement('canvas');
    c.width = img.width;
    c.height = img.height;
    c.getContext('2d').drawImage(img, 0, 0);
    return c.toDataURL('image/webp', 0.5);
  }, png);
  require('node:fs').writeFileSync(file, Buffer.from(url.split(',')[1], 'base64'));
}

(async () => {
  const width = Number(option('width', 1920)), height = Number(option('height', 1080));
  const seconds = Number(option('seconds', 5));
  const param = option('param', 'amplitude');
  const previews = option('previews', 'on') === 'on';
  const link = option('link', null);
  const shot = option('screenshot', null);
  const server = await startServer(['--width', String(width), '--height', String(height)]);
  const [vw, vh] = option('viewport', '1600x1000').split('x').map(Number);
  const browser = await launch({ width: vw, height: vh });
  const { page } = browser;
  try {
    await page.goto(server.url + '/');
    await page.evaluate(() => window.viewer.ready);
    await selectObject(page, 'floor');
    await setPreviews(page, previews);
    await page.evaluate((n) => { window.viewer.maxInFlight = n; }, Number(option('in-flight', 1)));
    if (link) {
      const [mbits, latencyMs] = link.split(',').map(Number);
      await throttle(page, { mbits, latencyMs });
    }
    const drag = await dragSlider(page, param, { seconds });
    const h = await page.evaluate(() => window.viewer.header);
    console.log(`${width}x${height}, dragging ${param} of the floor (${h.pixels} pixels, ` +
                `${h.bytesPerPixel} cache bytes/pixel), previews ${previews ? 'on' : 'off'}, ` +
                (link ? `a ${link.replace(',', ' Mbit/s, ')} ms link` : 'loopback') + ':');
    console.log('  ' + describeDrag(drag));
    if (shot) {
      await screenshot(page, shot);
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
