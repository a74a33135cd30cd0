// HTTP-level tests of `shaderjit serve`: what it serves, what it refuses,
// and that it stays up. Every request goes to 127.0.0.1; the count of
// requests and their time are bounded.
'use strict';

const test = require('node:test');
const assert = require('node:assert/strict');
const fs = require('node:fs');
const path = require('node:path');
const { startServer, post, frameModule, rawRequest, get, tempDir } = require('./lib.js');

const SOURCE_DIR = process.env.SHADERJIT_SOURCE_DIR;

/// A scene folder with shaders to open, one that does not compile, and
/// symlinks that point out of the folder.
function makeSceneFolder() {
  const dir = tempDir('sj-viewer-scene-');
  const outside = tempDir('sj-viewer-outside-');
  fs.writeFileSync(path.join(outside, 'secret.c'), '// TOPSECRET-CONTENT\n');
  fs.copyFileSync(path.join(SOURCE_DIR, 'shaders/phong.c'), path.join(dir, 'good.c'));
  fs.writeFileSync(path.join(dir, 'broken.c'),
                   'void broken(Vec *rgb, int i, int j) {\n  return 1 +;\n}\n');
  fs.symlinkSync(path.join(outside, 'secret.c'), path.join(dir, 'escape.c'));
  fs.symlinkSync(path.join(dir, 'good.c'), path.join(dir, 'alias.c'));
  fs.mkdirSync(path.join(dir, 'sub'));
  fs.copyFileSync(path.join(SOURCE_DIR, 'shaders/phong.c'), path.join(dir, 'sub', 'inner.c'));
  fs.writeFileSync(path.join(dir, 'scene.json'), JSON.stringify({
    camera: { eye: [0, 3.3, 6], look_at: [0, 0.6, 0], width: 96, height: 72 },
    objects: [
      { name: 'floor', shape: 'plane', shader: 'texture', transform: { scale: 60 },
        shade_transform: { scale: 0.25 } },
      { name: 'ball', shape: 'sphere', shader: 'good.c',
        transform: { translate: [0, 1, 0] }, params: { red: 0.9 } },
    ],
  }));
  return { dir, outside };
}

let server, folder, session, parseFrame;

test.before(async () => {
  ({ parseFrame } = await frameModule());
  folder = makeSceneFolder();
  server = await startServer([path.join(folder.dir, 'scene.json'), '--max-sessions', '3']);
  const r = await post(server, '/api/session', {});
  assert.equal(r.status, 200);
  session = r.json.session;
});

test.after(async () => {
  if (server)
    await server.stop();
  for (const d of [folder?.dir, folder?.outside])
    if (d)
      fs.rmSync(d, { recursive: true, force: true });
});

/// Asserts the server still answers a page and a new session.
async function assertAlive() {
  assert.ok(server.alive(), 'the server exited:\n' + server.output());
  const page = await get(server.port, '/');
  assert.equal(page.status, 200);
  const r = await post(server, '/api/state', { session });
  assert.ok(r.status === 200 || r.status === 404, 'state: ' + r.status);
}

test('serves the embedded page and nothing else', async () => {
  for (const [target, type] of [['/', 'text/html'], ['/index.html', 'text/html'],
                                ['/app.js', 'text/javascript'], ['/frame.mjs', 'text/javascript'],
                                ['/style.css', 'text/css']]) {
    const r = await get(server.port, target);
    assert.equal(r.status, 200, target);
    assert.match(r.head, new RegExp('Content-Type: ' + type), target);
  }
  const traversal = [
    '/../../../../etc/passwd', '/%2e%2e/%2e%2e/%2e%2e/etc/passwd',
    '/..%2f..%2f..%2fetc%2fpasswd', '/%2E%2E%2F%2E%2E%2Fetc%2Fpasswd',
    '/index.html/../../../etc/passwd', '/..\\..\\etc\\passwd', '//etc/passwd',
    '/etc/passwd', '/web/index.html', '/tools/shaderjit/web/app.js',
    '/Serve.cpp', '/CMakeLists.txt', '/.git/config', '/%00', '/index.html%00.js',
    '/scene.json', '/good.c', '/api/session', '/api/../index.html',
  ];
  for (const target of traversal) {
    const r = await get(server.port, target);
    assert.ok(r.status === 404 || r.status === 400, `${target}: ${r.status}`);
    assert.doesNotMatch(r.body, /root:|\[core\]|#pragma/, target);
    if (r.status === 404)
      assert.ok(JSON.parse(r.body).error, target);
  }
  // An absolute-form request target and a Host that is not the loopback.
  let r = await rawRequest(server.port, `GET http://127.0.0.1:${server.port}/../etc/passwd HTTP/1.1\r\n` +
                                        `Host: 127.0.0.1\r\nConnection: close\r\n\r\n`);
  assert.ok(r.status >= 400 && r.status < 500, 'absolute form: ' + r.status);
  r = await rawRequest(server.port, 'GET / HTTP/1.1\r\nHost: attacker.example:80\r\nConnection: close\r\n\r\n');
  assert.equal(r.status, 421);
  await assertAlive();
});

test('confines shader files to the scene folder', async () => {
  const state = (await post(server, '/api/state', { session })).json;
  const ids = state.shaders.map((s) => s.id);
  assert.ok(ids.includes('shipped:phong') && ids.includes('file:good.c') &&
            ids.includes('file:broken.c') && ids.includes('file:alias.c'), ids.join());
  assert.ok(!ids.includes('file:escape.c'), 'a symlink out of the folder is listed');
  assert.ok(!ids.some((id) => id.includes('inner') || id.includes('scene.json')), ids.join());

  const open = (shader, object = 1) => post(server, '/api/shader', { session, object, shader });
  const refused = {
    'file:../good.c': 400, 'file:..': 400, 'file:/etc/passwd': 400,
    'file:%2e%2e/etc/passwd': 400, 'file:sub/inner.c': 400, 'file:./good.c': 400,
    'file:..%2fgood.c': 400, 'file:escape.c': 403, 'file:missing.c': 404,
    'file:scene.json': 400, 'file:.hidden.c': 400, 'file:good.c\u0000.txt': 400,
    'shipped:../phong': 404, 'shipped:nope': 404, '/etc/passwd': 400,
    [`file:${folder.outside}/secret.c`]: 400,
  };
  for (const [shader, code] of Object.entries(refused)) {
    const r = await open(shader);
    assert.equal(r.status, code, `${shader}: ${r.status} ${r.buf}`);
    assert.ok(r.json.error, shader);
    assert.doesNotMatch(JSON.stringify(r.json), /TOPSECRET/, shader);
  }

  let r = await open('file:broken.c');
  assert.equal(r.status, 422);
  assert.ok(r.json.diagnostics.some((l) => /^broken\.c:2:\d+: error: /.test(l)),
            JSON.stringify(r.json));
  r = await open('file:alias.c');
  assert.equal(r.status, 200, String(r.buf));
  assert.equal(r.json.objects[1].shader, 'alias.c');
  r = await open('shipped:texture');
  assert.equal(r.status, 200);
  assert.equal(r.json.objects[1].function, 'SolidTexture');
  r = await open('file:good.c');
  assert.equal(r.status, 200);
  assert.equal(r.json.objects[1].shader, 'good.c');
  await assertAlive();
});

test('answers malformed and oversized requests with 4xx and JSON', async () => {
  const cases = [
    ['/api/update', '{', 400], ['/api/update', '[]', 400], ['/api/update', 'null', 400],
    ['/api/update', '"x"', 400], ['/api/update', '', 400],
    ['/api/update', '['.repeat(20000) + ']'.repeat(20000), 400],
    ['/api/update', '{"a":' + '{"a":'.repeat(100) + '1' + '}'.repeat(101), 400],
    ['/api/update', '{}', 400], ['/api/update', '{"session": 7}', 400],
    ['/api/update', JSON.stringify({ session: 'x'.repeat(1000) }), 400],
    ['/api/update', JSON.stringify({ session: 'nope' }), 404],
    ['/api/session', JSON.stringify({ width: 100000, height: 2 }), 400],
    ['/api/session', JSON.stringify({ width: 4096, height: 4096 }), 400],
    ['/api/session', JSON.stringify({ width: 0.5, height: 2 }), 400],
    ['/api/session', JSON.stringify({ width: 'big', height: 2 }), 400],
    ['/api/resize', JSON.stringify({ session, width: -1, height: 2 }), 400],
    ['/api/nothing', '{}', 404],
  ];
  for (const [route, body, code] of cases) {
    const r = await post(server, route, body, { raw: true });
    assert.equal(r.status, code, `${route} ${body.slice(0, 40)}: ${r.status} ${r.buf.subarray(0, 200)}`);
    assert.ok(r.json && typeof r.json.error === 'string', `${route} ${body.slice(0, 40)}: JSON error`);
  }
  // Bodies over the limit, declared or sent.
  let r = await post(server, '/api/update', JSON.stringify({ session, pad: 'x'.repeat(200 * 1024) }),
                     { raw: true });
  assert.equal(r.status, 413);
  assert.ok(r.json.error);
  r = await rawRequest(server.port, `POST /api/update HTTP/1.1\r\nHost: 127.0.0.1\r\n` +
                                    `Content-Type: application/json\r\nContent-Length: 999999999\r\n` +
                                    `Connection: close\r\n\r\n{}`);
  assert.equal(r.status, 413);
  // Not JSON: refused before the body is read.
  r = await post(server, '/api/update', '{}', { raw: true, headers: { 'Content-Type': 'text/plain' } });
  assert.equal(r.status, 415);
  // Request lines that are not HTTP.
  for (const text of ['GARBAGE\r\n\r\n', 'GET\r\n\r\n', '\r\n\r\n',
                      'GET / HTTP/1.1\r\nHost: 127.0.0.1\r\nX: ' + 'y'.repeat(20000) + '\r\n\r\n',
                      'GET /' + 'a'.repeat(20000) + ' HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n']) {
    const g = await rawRequest(server.port, text).catch(() => ({ status: 0 }));
    assert.ok(g.status === 0 || (g.status >= 400 && g.status < 500), `${text.slice(0, 20)}: ${g.status}`);
  }
  await assertAlive();
});

test('refuses unknown objects and parameters', async () => {
  const fresh = (await post(server, '/api/session', {})).json.session;
  let r = await post(server, '/api/update', { session: fresh, values: { red: 0.5 } });
  assert.equal(r.status, 409, 'update before any selection');
  r = await post(server, '/api/reset', { session: fresh });
  assert.equal(r.status, 409, 'reset before any selection');
  for (const [body, code] of [[{ object: 'nope' }, 404], [{ object: 99 }, 404], [{ object: -1 }, 400],
                              [{ object: 1.5 }, 400], [{ object: null }, 400], [{ x: 9999, y: 1 }, 400],
                              [{ x: 'a', y: 1 }, 400], [{}, 400]]) {
    r = await post(server, '/api/select', { session, ...body });
    assert.equal(r.status, code, JSON.stringify(body) + ': ' + r.buf);
    assert.ok(r.json.error);
  }
  r = await post(server, '/api/select', { session, object: 'ball' });
  assert.equal(r.status, 200);
  assert.equal(r.json.selected, 1);
  for (const [body, code] of [[{ values: { nope: 1 } }, 404], [{ params: ['nope'] }, 404],
                              [{ params: [] }, 400], [{ params: 'red' }, 400], [{ params: [1] }, 400],
                              [{ values: { red: 'x' } }, 400], [{ values: { red: null } }, 400],
                              [{ values: [1, 2] }, 400], [{ reshade: 'yes' }, 400]]) {
    r = await post(server, '/api/update', { session, ...body });
    assert.equal(r.status, code, JSON.stringify(body) + ': ' + r.buf);
    assert.ok(r.json.error, JSON.stringify(body));
  }
  // Not finite: JSON has no infinity, but 1e999 overflows to one.
  r = await post(server, '/api/update', `{"session": "${session}", "values": {"red": 1e999}}`,
                 { raw: true });
  assert.equal(r.status, 400, String(r.buf));
  r = await post(server, '/api/shader', { session, object: 7, shader: 'shipped:phong' });
  assert.equal(r.status, 404);
  // A good update still works, and frames have the documented layout.
  r = await post(server, '/api/update', { session, params: ['red'], values: { red: 0.25 } });
  assert.equal(r.status, 200);
  const f = parseFrame(r.buf);
  assert.equal(f.header.format, 'rgb8-object');
  assert.equal(f.pixels.length, f.header.count * 3);
  assert.ok(f.header.count > 0 && f.header.count <= f.header.w * f.header.h);
  assert.equal(f.header.values[0], 0.25);
  await assertAlive();
});

test('previews: JPEGs that leave the exact frame alone, and their bad input', async () => {
  const r0 = await post(server, '/api/select', { session, object: 'floor' });
  assert.equal(r0.status, 200);
  const update = async (body) => {
    const r = await post(server, '/api/update', { session, ...body });
    assert.equal(r.status, 200, JSON.stringify(body) + ': ' + r.buf);
    return parseFrame(r.buf);
  };
  const exact = await update({ params: ['kd'], values: { kd: 0.3 } });
  assert.equal(exact.header.format, 'rgb8-object');
  assert.equal(exact.header.preview, false);
  for (const [quality, scale] of [[30, 1], [90, 2]]) {
    const p = await update({ values: { kd: 0.4 + quality / 1000 }, preview: true, quality, scale,
                             have: exact.header.seq });
    const h = p.header;
    assert.equal(h.format, 'jpeg');
    assert.equal(h.preview, true);
    assert.equal(h.quality, quality);
    assert.equal(h.scale, scale);
    assert.deepEqual([p.pixels[0], p.pixels[1]], [0xFF, 0xD8]);
    assert.ok(h.w > 0 && h.h > 0 && h.count > 0 && h.seq === undefined, JSON.stringify(h));
  }
  // No values after previews: the exact pixels, a delta on the last exact
  // frame (the previews did not replace it).
  const after = await update({ have: exact.header.seq });
  assert.match(after.header.format, /^rgb8-(object|delta)$/);
  if (after.header.format === 'rgb8-delta')
    assert.equal(after.header.base, exact.header.seq);
  assert.equal(after.header.values[6], 0.49);
  // Then nothing more to send.
  const idle = await update({ have: after.header.seq });
  assert.equal(idle.header.count, 0);
  assert.equal(idle.header.w, 0);

  for (const body of [{ preview: 'yes' }, { preview: 1 }, { preview: null },
                      { preview: true, quality: 29 }, { preview: true, quality: 91 },
                      { preview: true, quality: 50.5 }, { preview: true, quality: '50' },
                      { preview: true, scale: 0 }, { preview: true, scale: 3 },
                      { preview: true, scale: 1.5 }, { preview: true, scale: [2] }]) {
    const r = await post(server, '/api/update', { session, values: { kd: 0.5 }, ...body });
    assert.equal(r.status, 400, JSON.stringify(body) + ': ' + r.buf);
    assert.match(r.json.error, /preview|quality|scale/, JSON.stringify(body));
  }
  const st = (await post(server, '/api/state', { session })).json;
  assert.deepEqual(st.previewQuality, [30, 90]);
  assert.equal(st.previewMaxScale, 2);
  await assertAlive();
});

test('frames name the kernel that shaded them', async () => {
  assert.equal((await post(server, '/api/select', { session, object: 'ball' })).status, 200);
  const update = async (body) => {
    const r = await post(server, '/api/update', { session, ...body });
    assert.equal(r.status, 200, r.buf);
    return parseFrame(r.buf).header;
  };
  // Until the compile is done, the unspecialized shader; then the loader.
  let h = await update({ params: ['red'], values: { red: 0.3 } });
  for (let k = 0; h.source === 'original' && k < 200; ++k) {
    await new Promise((done) => setTimeout(done, 50));
    h = await update({ values: { red: 0.3 + k / 1000 } });
  }
  assert.equal(h.source, 'loader', JSON.stringify(h));
  assert.equal(h.specialized, true);
  // The reader and the original take turns, then the faster shades.
  const seen = [];
  for (let k = 0; k < 6; ++k)
    seen.push((await update({ values: { red: 0.5 + k / 100 } })).source);
  assert.deepEqual(seen.slice(0, 4), ['reader', 'measuring', 'measuring', 'reader']);
  assert.ok(['reader', 'original-faster'].includes(seen[4]), seen.join());
  assert.equal(seen[5], seen[4]);
  h = await update({ values: { red: 0.7 } });
  assert.ok(h.readerMs > 0 && h.measuredOriginalMs > 0, JSON.stringify(h));
  assert.equal(h.source, h.measuredOriginalMs < h.readerMs ? 'original-faster' : 'reader');
});

test('the page picks the preview look by its cost', async () => {
  const { PreviewQuality } = await frameModule();
  const q = new PreviewQuality([30, 90], 2);
  assert.deepEqual(q.level, { scale: 1, quality: 90 });
  // Expensive: the transfer alone takes the period. Down to the floor.
  for (let k = 0; k < 10; k++)
    q.record({ fetchMs: 80, encodeMs: 5, transferMs: 50, drawMs: 10 });
  assert.deepEqual(q.level, { scale: 2, quality: 50 });
  // Cheap: back up to the top, a step at a time, once the costs of the
  // steps tried while it was expensive are forgotten.
  let k = 0;
  for (; k < 100 && !(q.level.quality === 90 && q.level.scale === 1); k++)
    q.record({ fetchMs: 15, encodeMs: 1, transferMs: 1, drawMs: 2 });
  assert.deepEqual(q.level, { scale: 1, quality: 90 });
  assert.ok(k >= q.ladder.length - 1 && k <= q.forgetAfter + q.ladder.length, String(k));
  // A step that cost too much is not tried again at once.
  const r = new PreviewQuality([30, 90], 2);
  r.record({ fetchMs: 60, encodeMs: 10, transferMs: 5, drawMs: 20 }); // 35 ms > 25: down
  const low = r.level;
  r.record({ fetchMs: 40, encodeMs: 2, transferMs: 1, drawMs: 2 });   // 5 ms: up?
  assert.notDeepEqual(r.level, { scale: 1, quality: 90 });
  assert.ok(r.ladder.indexOf(r.level) >= r.ladder.indexOf(low));
  // Without half resolution (a server that has none), full resolution only.
  assert.ok(new PreviewQuality([30, 90], 1).ladder.every((l) => l.scale === 1));
});

/// A scene folder of textured objects: the textured scene's images, a grey
/// PGM, an image that does not decode, and the same escapes as for shaders;
/// the globe's albedo is bound from a subfolder, which the page cannot name
/// itself.
function makeTexturedFolder() {
  const dir = tempDir('sj-viewer-textured-');
  const outside = tempDir('sj-viewer-outside-');
  const assets = path.join(SOURCE_DIR, 'scenes/textured');
  for (const f of ['floor_albedo.png', 'floor_roughness.png', 'globe_albedo.png'])
    fs.copyFileSync(path.join(assets, f), path.join(dir, f));
  fs.mkdirSync(path.join(dir, 'maps'));
  fs.copyFileSync(path.join(assets, 'globe_albedo.png'), path.join(dir, 'maps', 'globe_albedo.png'));
  fs.copyFileSync(path.join(assets, 'globe_roughness.png'), path.join(dir, 'maps', 'globe_roughness.png'));
  const grey = Buffer.alloc(16 * 16);
  for (let k = 0; k < grey.length; k++)
    grey[k] = (k * 37) & 255;
  fs.writeFileSync(path.join(dir, 'grey.pgm'), Buffer.concat([Buffer.from('P5\n16 16\n255\n'), grey]));
  fs.writeFileSync(path.join(dir, 'broken.png'), 'not a PNG, TOPSECRET-CONTENT');
  fs.writeFileSync(path.join(dir, 'notes.txt'), 'not an image');
  fs.writeFileSync(path.join(dir, '.hidden.png'), 'hidden');
  fs.copyFileSync(path.join(assets, 'floor_albedo.png'), path.join(outside, 'secret.png'));
  fs.symlinkSync(path.join(outside, 'secret.png'), path.join(dir, 'escape.png'));
  fs.symlinkSync(path.join(dir, 'grey.pgm'), path.join(dir, 'alias.pgm'));
  fs.writeFileSync(path.join(dir, 'scene.json'), JSON.stringify({
    camera: { eye: [0, 2.6, 6.2], look_at: [0, 0.8, 0], width: 96, height: 72 },
    objects: [
      { name: 'floor', shape: 'plane', shader: 'textured', transform: { scale: 8 },
        params: { albedo: 'floor_albedo.png', roughness: 'floor_roughness.png', scale: 4 } },
      { name: 'globe', shape: 'sphere', shader: 'textured',
        transform: { scale: 1.1, translate: [-0.9, 1.1, 0] },
        params: { albedo: 'maps/globe_albedo.png' } },
    ],
  }));
  return { dir, outside };
}

test('Texture parameters take the folder\'s images by name', async () => {
  const tex = makeTexturedFolder();
  try {
    const srv = await startServer([path.join(tex.dir, 'scene.json')]);
    try {
      let r = await post(srv, '/api/session', {});
      assert.equal(r.status, 200);
      const s = r.json.session;
      // The folder's images (under the shaders' path rules), then the
      // scene's own from elsewhere.
      assert.deepEqual(r.json.images, ['alias.pgm', 'broken.png', 'floor_albedo.png',
                                       'floor_roughness.png', 'globe_albedo.png', 'grey.pgm',
                                       'maps/globe_albedo.png']);
      const [floor, globe] = r.json.objects;
      const names = floor.params.map((p) => p.name);
      const A = names.indexOf('albedo'), R = names.indexOf('roughness'), K = names.indexOf('kd');
      assert.deepEqual(floor.params[A], { name: 'albedo', type: 'texture', default: '', hasRange: false });
      assert.equal(floor.params[K].type, 'double');
      // A scene's binding shows as the value, by name, never as a handle.
      assert.equal(floor.values[A], 'floor_albedo.png');
      assert.equal(floor.values[R], 'floor_roughness.png');
      assert.equal(floor.initial[A], 'floor_albedo.png');
      assert.equal(globe.values[A], 'maps/globe_albedo.png');
      assert.equal(globe.values[R], '');
      assert.ok(!JSON.stringify(r.json).includes(tex.dir), 'the state names a path');

      assert.equal((await post(srv, '/api/select', { session: s, object: 'floor' })).status, 200);
      const update = async (body) => {
        const u = await post(srv, '/api/update', { session: s, ...body });
        assert.equal(u.status, 200, JSON.stringify(body) + ': ' + u.buf);
        return parseFrame(u.buf);
      };
      const first = await update({ reshade: true });
      assert.equal(first.header.values[A], 'floor_albedo.png');
      // Choosing an image binds it and reshades; specializing on the
      // Texture works like any parameter: the loader, then the reader.
      let f = await update({ params: ['albedo'], values: { albedo: 'grey.pgm' } });
      assert.equal(f.header.values[A], 'grey.pgm');
      assert.notDeepEqual(f.pixels, first.pixels, 'the grey image changed nothing');
      const grey = f.pixels;
      for (let k = 0; f.header.source !== 'loader' && k < 400; ++k) {
        await new Promise((done) => setTimeout(done, 50));
        f = await update({ values: { albedo: 'grey.pgm' } });
      }
      assert.equal(f.header.source, 'loader', JSON.stringify(f.header));
      assert.deepEqual(f.header.frameParams, ['albedo']);
      f = await update({ values: { albedo: 'globe_albedo.png' } });
      assert.equal(f.header.source, 'reader');
      assert.equal(f.header.values[A], 'globe_albedo.png');
      // The same image, the same pixels, whichever kernel shades them.
      f = await update({ values: { albedo: 'grey.pgm' } });
      assert.deepEqual(f.pixels, grey);
      f = await update({ values: { albedo: 'alias.pgm' } });
      assert.deepEqual(f.pixels, grey);
      assert.equal(f.header.values[A], 'grey.pgm', 'a symlink within the folder is the file it names');
      f = await update({ values: { albedo: 'floor_albedo.png' } });
      assert.deepEqual(f.pixels, first.pixels);
      // The scene's own image from the subfolder, and no image.
      f = await update({ values: { albedo: 'maps/globe_albedo.png' } });
      assert.equal(f.header.values[A], 'maps/globe_albedo.png');
      f = await update({ values: { albedo: '' } });
      assert.equal(f.header.values[A], '');
      f = await update({ values: { albedo: null, roughness: 'grey.pgm' } });
      assert.equal(f.header.values[A], '');
      assert.equal(f.header.values[R], 'grey.pgm');

      // Refused: numbers, names that leave the folder or are not images,
      // images that are not there or do not decode; each a JSON error that
      // names no path, and the values stay as they were.
      const refused = [
        [{ albedo: 3 }, 400], [{ albedo: 0 }, 400], [{ albedo: true }, 400], [{ albedo: ['grey.pgm'] }, 400],
        [{ albedo: '../grey.pgm' }, 400], [{ albedo: 'maps/globe_roughness.png' }, 400],
        [{ albedo: '/etc/passwd' }, 400], [{ albedo: 'notes.txt' }, 400], [{ albedo: '.hidden.png' }, 400],
        [{ albedo: 'scene.json' }, 400], [{ albedo: `${tex.outside}/secret.png` }, 400],
        [{ albedo: 'escape.png' }, 403], [{ albedo: 'missing.png' }, 404], [{ albedo: 'broken.png' }, 422],
        [{ kd: 'grey.pgm' }, 400], [{ nope: 'grey.pgm' }, 404],
      ];
      for (const [values, code] of refused) {
        const u = await post(srv, '/api/update', { session: s, values });
        assert.equal(u.status, code, JSON.stringify(values) + ': ' + u.buf);
        assert.equal(typeof u.json.error, 'string', JSON.stringify(values));
        assert.doesNotMatch(u.buf.toString(), /TOPSECRET/, JSON.stringify(values));
        assert.ok(!u.buf.toString().includes(tex.dir), 'names the folder: ' + u.buf);
      }
      r = await post(srv, '/api/update', { session: s, values: { albedo: 'broken.png' } });
      assert.match(r.json.error, /cannot read image 'broken\.png'/);
      let st = (await post(srv, '/api/state', { session: s })).json;
      assert.equal(st.objects[0].values[A], '');
      assert.equal(st.objects[0].values[R], 'grey.pgm');

      // A new resolution keeps the images; reset restores the scene's.
      f = await update({ values: { albedo: 'globe_albedo.png' } });
      st = (await post(srv, '/api/resize', { session: s, width: 64, height: 48 })).json;
      assert.equal(st.objects[0].values[A], 'globe_albedo.png');
      assert.deepEqual(st.params, ['albedo']);
      r = await post(srv, '/api/reset', { session: s });
      assert.equal(r.status, 200);
      assert.equal(parseFrame(r.buf).header.values[A], 'floor_albedo.png');
      assert.equal(parseFrame(r.buf).header.values[R], 'floor_roughness.png');
      // Another shader on the floor starts with no image.
      st = (await post(srv, '/api/shader', { session: s, object: 0, shader: 'shipped:textured' })).json;
      assert.equal(st.objects[0].values[A], '');
      assert.ok(srv.alive(), srv.output());
    } finally {
      await srv.stop();
    }
    // With --shaders elsewhere, the scene's images beside it are "./NAME",
    // apart from the other folder's image of the same name.
    const other = tempDir('sj-viewer-other-');
    fs.copyFileSync(path.join(tex.dir, 'grey.pgm'), path.join(other, 'floor_albedo.png.pgm'));
    fs.copyFileSync(path.join(tex.dir, 'globe_albedo.png'), path.join(other, 'floor_albedo.png'));
    const srv2 = await startServer([path.join(tex.dir, 'scene.json'), '--shaders', other]);
    try {
      let r = await post(srv2, '/api/session', {});
      assert.equal(r.status, 200);
      const s = r.json.session;
      assert.deepEqual(r.json.images, ['floor_albedo.png', 'floor_albedo.png.pgm', './floor_albedo.png',
                                       './floor_roughness.png', 'maps/globe_albedo.png']);
      const floor = r.json.objects[0];
      const A = floor.params.findIndex((p) => p.name === 'albedo');
      assert.equal(floor.values[A], './floor_albedo.png');
      assert.equal((await post(srv2, '/api/select', { session: s, object: 'floor' })).status, 200);
      for (const name of ['floor_albedo.png', './floor_albedo.png', 'floor_albedo.png.pgm']) {
        r = await post(srv2, '/api/update', { session: s, values: { albedo: name } });
        assert.equal(r.status, 200, name + ': ' + r.buf);
        assert.equal(parseFrame(r.buf).header.values[A], name);
      }
      r = await post(srv2, '/api/update', { session: s, values: { albedo: './grey.pgm' } });
      assert.equal(r.status, 400, 'a path the scene did not bind: ' + r.buf);
    } finally {
      await srv2.stop();
      fs.rmSync(other, { recursive: true, force: true });
    }
  } finally {
    fs.rmSync(tex.dir, { recursive: true, force: true });
    fs.rmSync(tex.outside, { recursive: true, force: true });
  }
});

test('serves concurrent clients without crashing or deadlocking', async () => {
  const t0 = Date.now();
  // More sessions than the cap (3): the oldest are evicted, their requests
  // answered 404, and nothing breaks.
  const sessions = [];
  for (let k = 0; k < 5; k++) {
    const r = await post(server, '/api/session', { width: 64, height: 48 });
    assert.equal(r.status, 200);
    sessions.push(r.json.session);
  }
  const live = sessions.slice(-3);
  await Promise.all(live.map((s) => post(server, '/api/select', { session: s, object: 'floor' })));
  const statuses = new Map();
  const requests = [];
  for (let round = 0; round < 12; round++)
    for (const s of sessions) {
      const values = { amplitude: (round * 3) % 40 };
      requests.push(post(server, '/api/update', { session: s, params: ['amplitude'], values }));
      requests.push(post(server, '/api/update', { session: s, values: { ks: round / 12 } }));
      if (round % 4 === 0) {
        requests.push(post(server, '/api/frame', { session: s }));
        requests.push(post(server, '/api/state', { session: s }));
        requests.push(get(server.port, '/app.js'));
      }
    }
  requests.push(post(server, '/api/resize', { session: live[0], width: 80, height: 60 }));
  requests.push(post(server, '/api/reset', { session: live[1] }));
  const results = await Promise.all(requests.map((p) => p.catch((e) => ({ status: 'error: ' + e.message }))));
  for (const r of results)
    statuses.set(r.status, (statuses.get(r.status) || 0) + 1);
  for (const code of statuses.keys())
    assert.ok([200, 404].includes(code), 'unexpected answers: ' + JSON.stringify([...statuses]));
  assert.ok((statuses.get(200) || 0) > 0);
  // The live sessions answered every request.
  for (const s of live) {
    const r = await post(server, '/api/update', { session: s, values: { amplitude: 7 } });
    assert.equal(r.status, 200);
    assert.equal(parseFrame(r.buf).header.values[10], 7);
  }
  assert.ok(Date.now() - t0 < 120000, 'the concurrent round took too long');
  await assertAlive();
});
