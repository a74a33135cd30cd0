// Launching headless Chromium for the viewer tests and scripts.
'use strict';

const fs = require('node:fs');
const { tempDir } = require('./lib.js');

const CHROMIUM = process.env.CHROMIUM || '/usr/bin/chromium';

/// The flags the machines without internet need (without the
/// background-networking ones Chromium's own connections are refused and
/// it stalls), for a throwaway profile.
const ARGS = ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic',
              '--no-first-run', '--disable-background-networking',
              '--disable-component-update', '--disable-sync'];

function haveChromium() {
  try {
    fs.accessSync(CHROMIUM, fs.constants.X_OK);
    return true;
  } catch (e) {
    return false;
  }
}

/// Launches Chromium with a fresh --user-data-dir (playwright's persistent
/// context sets it); resolves with {context, page, close()}.
async function launch({ width = 1280, height = 800 } = {}) {
  const { chromium } = require('playwright-core');
  const profile = tempDir('sj-chromium-');
  const context = await chromium.launchPersistentContext(profile, {
    executablePath: CHROMIUM,
    headless: true,
    args: ARGS,
    viewport: { width, height },
  });
  const page = context.pages()[0] || await context.newPage();
  const errors = [];
  page.on('pageerror', (e) => errors.push(e.message));
  page.on('console', (m) => {
    if (m.type() === 'error')
      errors.push(m.text());
  });
  return {
    context, page, errors,
    close: async () => {
      await context.close();
      fs.rmSync(profile, { recursive: true, force: true });
    },
  };
}

/// The canvas pixels (RGBA) as a Buffer.
async function canvasPixels(page) {
  const b64 = await page.evaluate(() => {
    const c = document.getElementById('image');
    const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
    let s = '';
    for (let i = 0; i < d.length; i += 0x8000)
      s += String.fromCharCode.apply(null, d.subarray(i, i + 0x8000));
    return btoa(s);
  });
  return Buffer.from(b64, 'base64');
}

/// Clicks the image at a pixel of the named object; resolves once the
/// selection is answered.
async function selectObject(page, name) {
  const [x, y] = await page.evaluate((n) => window.viewer.pixelOf(n), name);
  const [cx, cy] = await page.evaluate(([px, py]) => window.viewer.clientPoint(px, py), [x, y]);
  await page.mouse.click(cx, cy);
  await page.evaluate(() => window.viewer.idle());
  const selected = await page.evaluate(() => {
    const st = window.viewer.state;
    return st.selected === null ? null : st.objects[st.selected].name;
  });
  if (selected !== name)
    throw new Error(`clicked (${x}, ${y}) for ${name} but selected ${selected}`);
}

/// Waits until the last frame came from the cache reader of Params.
async function waitForReader(page, params, timeoutMs = 120000) {
  await page.waitForFunction((want) => {
    const h = window.viewer.header;
    return h && h.specialized && !h.compiling &&
           JSON.stringify(h.params) === JSON.stringify(want) &&
           JSON.stringify(h.frameParams) === JSON.stringify(want);
  }, [...params].sort(), { timeout: timeoutMs, polling: 100 });
  await page.evaluate(() => window.viewer.idle());
}

module.exports = { CHROMIUM, ARGS, haveChromium, launch, canvasPixels, selectObject, waitForReader };
