// Under load: four sessions at once, each dragging a different object's
// slider through the API (as fast as the answers come) for a while with
// exact frames, then as long with previews (the exact pixels asked for at
// every fifth update, as a page does when a drag pauses), while a fuzzer
// sends random and truncated requests to the JSON routes. Every exact
// frame, placed as the page places it, must equal `shaderjit render`'s
// pixels for its values; no client request may fail; every fuzzed one must
// get a 2xx or 4xx answer with a JSON error for the 4xx; the server must
// stay up, and its resident memory is reported (and bounded).
// SHADERJIT_LOAD_SECONDS: each phase's length (default 10; docs/viewer.md
// reports 60); SHADERJIT_LOAD_SIZE: the image size (default 480x270).
'use strict';

const test = require('node:test');
const assert = require('node:assert/strict');
const fs = require('node:fs');
const { startServer, post, frameModule, renderPng, countMismatches } = require('./lib.js');

const SECONDS = Number(process.env.SHADERJIT_LOAD_SECONDS || 10);
const [WIDTH, HEIGHT] = (process.env.SHADERJIT_LOAD_SIZE || '480x270').split('x').map(Number);
const DRAGS = [['floor', 'kd'], ['big_sphere', 'specular'], ['small_sphere', 'red'], ['box', 'ks']];
const VALUES = 6;  // distinct values per slider, each rendered once

let server, frame;

test.before(async () => {
  frame = await frameModule();
  server = await startServer(['--width', String(WIDTH), '--height', String(HEIGHT),
                              '--max-sessions', String(DRAGS.length + 1)]);
});

test.after(async () => {
  if (server)
    await server.stop();
});

function memory(pid) {
  const s = fs.readFileSync(`/proc/${pid}/status`, 'utf8');
  const kB = (k) => Number(new RegExp(`^${k}:\\s+(\\d+) kB`, 'm').exec(s)[1]);
  return { rss: kB('VmRSS') * 1024, peak: kB('VmHWM') * 1024 };
}

/// A client: its session, the whole image as it holds it (RGBA), the
/// object's pixel indices, and the seq of the last exact frame.
async function client(object, param) {
  const st = (await post(server, '/api/session', {})).json;
  const sel = await post(server, '/api/select', { session: st.session, object });
  assert.equal(sel.status, 200, String(sel.buf));
  const o = sel.json.objects[sel.json.selected];
  const p = o.params.find((x) => x.name === param);
  const whole = frame.parseFrame((await post(server, '/api/frame', { session: st.session })).buf);
  const ids = frame.parseFrame((await post(server, '/api/ids', { session: st.session })).buf);
  const index = [];
  ids.pixels.forEach((id, k) => { if (id === sel.json.selected + 1) index.push(k); });
  const values = Array.from({ length: VALUES }, (_, k) => p.min + (p.max - p.min) * (k + 0.5) / VALUES);
  return { session: st.session, object, param, values, image: Uint8Array.from(whole.pixels),
           index: Uint32Array.from(index), have: 0, exact: 0, previews: 0, requests: 0 };
}

/// Drags one client's slider until Deadline; checks every exact frame.
async function drag(c, deadline, previews, expected, failures) {
  for (let k = 0; Date.now() < deadline; k++) {
    // Back and forth through the values.
    const i = k % (2 * VALUES - 2), v = c.values[i < VALUES ? i : 2 * VALUES - 2 - i];
    const pause = previews && k % 5 === 4;
    const body = { session: c.session, have: c.have || undefined };
    if (k === 0)
      body.params = [c.param];
    if (!pause)
      body.values = { [c.param]: v };
    if (previews && !pause)
      Object.assign(body, { preview: true, quality: 30 + (k * 7) % 61, scale: 1 + (k % 2) });
    const r = await post(server, '/api/update', body);
    c.requests++;
    if (r.status !== 200) {
      failures.push(`${c.object}: ${r.status} ${String(r.buf).slice(0, 200)}`);
      continue;
    }
    const f = frame.parseFrame(r.buf);
    const h = f.header;
    if (h.format === 'jpeg') {
      assert.ok(previews && f.pixels[0] === 0xFF && f.pixels[1] === 0xD8, 'not a JPEG');
      c.previews++;
      continue;
    }
    if (h.format !== 'rgb8-object' && h.format !== 'rgb8-delta')
      continue;  // nothing changed since the last exact frame
    assert.ok(h.format === 'rgb8-object' || h.base === c.have, 'a delta on a frame not held');
    frame.placeObjectPixels(c.image, c.index, h, f.pixels);
    c.have = h.seq;
    c.exact++;
    const key = `${c.object}.${c.param}=${h.values[c.paramIndex]}`;
    const bad = countMismatches(c.image, expected.get(key));
    assert.equal(bad, 0, `${key}: ${bad} pixels differ from shaderjit render`);
  }
}

test('four sessions dragging at once, a fuzzer beside them', async (t) => {
  const clients = [];
  for (const [object, param] of DRAGS)
    clients.push(await client(object, param));
  const state = (await post(server, '/api/state', { session: clients[0].session })).json;
  const expected = new Map();
  for (const c of clients) {
    const o = state.objects.find((x) => x.name === c.object);
    c.paramIndex = o.params.findIndex((x) => x.name === c.param);
    for (const v of c.values) {
      const png = await renderPng(['--width', String(WIDTH), '--height', String(HEIGHT),
                                   '--set', `${c.object}.${c.param}=${v}`]);
      expected.set(`${c.object}.${c.param}=${v}`, png.data);
    }
  }
  const fuzzSession = (await post(server, '/api/session', {})).json.session;
  const fuzzed = { requests: 0, statuses: new Map() };
  let peak = memory(server.proc.pid).rss;
  const sampler = setInterval(() => { peak = Math.max(peak, memory(server.proc.pid).rss); }, 200);
  const failures = [];
  try {
    for (const previews of [false, true]) {
      const t0 = Date.now(), deadline = t0 + SECONDS * 1000;
      const before = clients.map((c) => c.requests);
      await Promise.all([...clients.map((c) => drag(c, deadline, previews, expected, failures)),
                         fuzz(fuzzSession, deadline, fuzzed)]);
      const line = `previews ${previews ? 'on' : 'off'}, ${SECONDS} s: ` + clients.map((c, k) =>
        `${c.object}.${c.param} ${((c.requests - before[k]) / SECONDS).toFixed(1)} updates/s`).join(', ');
      t.diagnostic(line);
      console.log(line);
    }
  } finally {
    clearInterval(sampler);
  }
  const mem = memory(server.proc.pid);
  const summary = `${clients.map((c) => `${c.object}: ${c.exact} exact frames checked, ` +
                                        `${c.previews} previews`).join('; ')}; ` +
                  `fuzzer: ${fuzzed.requests} requests, answers ${JSON.stringify([...fuzzed.statuses])}; ` +
                  `server resident memory: peak ${(Math.max(peak, mem.peak) / 2 ** 20).toFixed(0)} MiB ` +
                  `(VmHWM), ${(mem.rss / 2 ** 20).toFixed(0)} MiB at the end`;
  t.diagnostic(summary);
  console.log(summary);
  assert.deepEqual(failures, []);
  assert.ok(clients.every((c) => c.exact > 0));
  assert.ok(clients.every((c) => c.previews > 0));
  assert.ok(server.alive(), 'the server exited:\n' + server.output());
  assert.ok(mem.peak < 4 * 2 ** 30, 'the server used over 4 GiB');
  for (const code of fuzzed.statuses.keys())
    assert.ok((code >= 200 && code < 300) || (code >= 400 && code < 500), 'fuzzed: ' + code);
  const r = await post(server, '/api/state', { session: clients[0].session });
  assert.equal(r.status, 200);
});

/// Random and truncated requests to the JSON routes, on the fuzzer's own
/// session (a valid body must not make sessions, which would evict the
/// clients'): valid bodies with fields replaced by odd values, cut short,
/// or random bytes.
async function fuzz(session, deadline, out) {
  let seed = 12345;
  const rand = (n) => {
    seed = (seed * 1103515245 + 12345) & 0x7fffffff;
    return seed % n;
  };
  const odd = [null, true, false, -1, 0, 1, 2, 3, 1.5, 1e999, -1e308, 4097, 2 ** 53, '', 'x',
               'x'.repeat(5000), [], [1, 2], {}, { a: 1 }, 'shipped:phong', 'file:../x.c'];
  const routes = {
    '/api/update': { session, params: ['kd'], values: { kd: 0.5 }, reshade: true, have: 3,
                     preview: true, quality: 50, scale: 2 },
    '/api/select': { session, object: 'floor', x: 5, y: 5 },
    '/api/reset': { session, have: 1 },
    '/api/state': { session },
    '/api/frame': { session },
    '/api/ids': { session },
    '/api/resize': { session, width: 64, height: 48 },
    '/api/shader': { session, object: 0, shader: 'shipped:texture' },
    '/api/session': { width: 64, height: 48 },
  };
  const names = Object.keys(routes);
  while (Date.now() < deadline) {
    const route = names[rand(names.length)];
    const body = { ...routes[route] };
    for (const k of Object.keys(body))
      if (rand(3) === 0)
        body[k] = odd[rand(odd.length)];
    let text = JSON.stringify(body);
    const how = rand(3);
    if (how === 0 || route === '/api/session')
      text = text.slice(0, rand(text.length));  // a proper prefix: never valid
    else if (how === 1)
      text = Array.from({ length: rand(200) }, () => String.fromCharCode(rand(256))).join('');
    const r = await post(server, route, text, { raw: true })
      .catch((e) => ({ status: 'failed: ' + e.message }));
    out.requests++;
    out.statuses.set(r.status, (out.statuses.get(r.status) || 0) + 1);
    if (typeof r.status === 'number' && r.status >= 400 && r.status < 500)
      assert.ok(r.json && typeof r.json.error === 'string', `${route} ${text.slice(0, 80)}: no JSON error`);
  }
}
