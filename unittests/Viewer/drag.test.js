// Drags at 1920x1080 in headless Chromium with real mouse events, over the
// loopback and over an emulated link of 100 Mbit/s with 20 ms latency (CDP
// Network.emulateNetworkConditions): the floor's kd (every pixel changes)
// and amplitude, with previews and without. After every drag the canvas
// must equal `shaderjit render`'s PNG pixel for pixel; a drag with previews
// must have used them and ended exact, one without must not have. The rates
// are reported (docs/viewer.md has the table), not asserted: they depend on
// the machine. SHADERJIT_DRAG_SECONDS sets each drag's length (default 4).
'use strict';

const test = require('node:test');
const assert = require('node:assert/strict');
const { startServer } = require('./lib.js');
const { CHROMIUM, haveChromium, launch, expectCanvasIsRender, selectObject, throttle,
        setPreviews, dragSlider, describeDrag } = require('./browser.js');

if (!haveChromium()) {
  console.log(`SKIPPED: no Chromium at ${CHROMIUM}`);
  process.exit(77);
}

const SECONDS = Number(process.env.SHADERJIT_DRAG_SECONDS || 4);
const LINK = { mbits: 100, latencyMs: 20 };

let server, browser;

test.before(async () => {
  server = await startServer(['--width', '1920', '--height', '1080']);
  browser = await launch({ width: 1600, height: 1000 });
  const { page } = browser;
  await page.goto(server.url + '/');
  await page.evaluate(() => window.viewer.ready);
  await selectObject(page, 'floor');
});

test.after(async () => {
  if (browser)
    await browser.close();
  if (server)
    await server.stop();
});

test('the floor\'s kd at 1920x1080: a preview of at most 600 kB, else exact pixels', async () => {
  const { post, frameModule } = require('./lib.js');
  const { parseFrame } = await frameModule();
  const session = await browser.page.evaluate(() => window.viewer.session);
  // The page's largest look: full resolution, the highest quality.
  const [, quality] = (await post(server, '/api/state', { session })).json.previewQuality;
  let r = await post(server, '/api/update', { session, params: ['kd'], values: { kd: 0.31 },
                                              preview: true, quality, scale: 1 });
  assert.equal(r.status, 200);
  let f = parseFrame(r.buf);
  assert.equal(f.header.format, 'jpeg');
  assert.ok(r.buf.length <= 600e3, `${r.buf.length} bytes`);
  console.log(`a preview of kd at quality ${quality}, full resolution: ${r.buf.length} bytes; `);
  r = await post(server, '/api/update', { session, values: { kd: 0.32 } });
  f = parseFrame(r.buf);
  assert.equal(f.header.format, 'rgb8-object');
  assert.equal(f.pixels.length, f.header.count * 3);
  console.log(`exact: ${r.buf.length} bytes`);
  // The page does not hold these frames: take the whole image again.
  await browser.page.reload();
  await browser.page.evaluate(() => window.viewer.ready);
  await selectObject(browser.page, 'floor');
});

const cases = [
  { param: 'kd', previews: true, link: null },
  { param: 'kd', previews: false, link: null },
  { param: 'amplitude', previews: true, link: null },
  { param: 'amplitude', previews: false, link: null },
  { param: 'kd', previews: true, link: LINK },
  { param: 'kd', previews: false, link: LINK },
];

for (const [k, c] of cases.entries()) {
  const where = c.link ? `a ${c.link.mbits} Mbit/s, ${c.link.latencyMs} ms link` : 'the loopback';
  test(`drag ${c.param} over ${where}, previews ${c.previews ? 'on' : 'off'}`, async (t) => {
    const { page } = browser;
    await setPreviews(page, c.previews);
    await throttle(page, c.link);
    const drag = await dragSlider(page, c.param, { seconds: SECONDS, phase: k });
    await throttle(page, null);
    const line = describeDrag(drag);
    t.diagnostic(line);
    console.log(`1920x1080, ${c.param}, ${where}, previews ${c.previews ? 'on' : 'off'}: ${line}`);
    assert.ok(drag.frames.length > 0, 'no updates during the drag');
    const previews = drag.frames.filter((f) => f.preview);
    if (c.previews) {
      assert.ok(previews.length > 0, 'no previews');
      assert.ok(previews.every((f) => f.format === 'jpeg' && f.bytes <= 600e3),
                'a preview over 600 kB');
    } else {
      assert.equal(previews.length, 0);
    }
    const last = await page.evaluate(() => ({
      showingPreview: window.viewer.showingPreview, format: window.viewer.header.format,
      frame: document.getElementById('st-frame').textContent,
    }));
    assert.equal(last.showingPreview, false);
    assert.match(last.frame, /^exact/);
    await expectCanvasIsRender(page);
    assert.deepEqual(browser.errors, []);
  });
}
