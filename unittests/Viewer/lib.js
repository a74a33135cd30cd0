// Helpers for the viewer tests: start `shaderjit serve` on a free port,
// talk to it (fetch, and raw sockets for request lines fetch would
// normalize), run `shaderjit render`, decode PNGs, import the page's frame
// module.
'use strict';

const { spawn, execFile } = require('node:child_process');
const fs = require('node:fs');
const net = require('node:net');
const os = require('node:os');
const path = require('node:path');
const { pathToFileURL } = require('node:url');

const TOOL = process.env.SHADERJIT_TOOL;
if (!TOOL)
  throw new Error('set SHADERJIT_TOOL to the shaderjit binary');

/// Starts `shaderjit serve --port 0 ARGS...`; resolves with {url, port,
/// proc, stop(), output()} once it prints its URL.
function startServer(args = [], { timeoutMs = 120000 } = {}) {
  return new Promise((resolve, reject) => {
    const proc = spawn(TOOL, ['serve', '--port', '0', ...args], {
      stdio: ['ignore', 'pipe', 'pipe'],
    });
    let out = '';
    const timer = setTimeout(() => {
      proc.kill('SIGKILL');
      reject(new Error('shaderjit serve did not print its URL:\n' + out));
    }, timeoutMs);
    const onData = (d) => {
      out += d;
      const m = /serving on (http:\/\/[^\s]+)/.exec(out);
      if (m && !proc.started) {
        proc.started = true;
        clearTimeout(timer);
        const url = m[1].replace(/\/$/, '');
        resolve({
          url,
          port: Number(new URL(url).port),
          proc,
          output: () => out,
          alive: () => proc.exitCode === null && proc.signalCode === null,
          stop: () => new Promise((done) => {
            if (proc.exitCode !== null || proc.signalCode !== null)
              return done();
            proc.once('exit', () => done());
            proc.kill('SIGTERM');
          }),
        });
      }
    };
    proc.stdout.on('data', onData);
    proc.stderr.on('data', onData);
    proc.on('exit', (code, sig) => {
      if (!proc.started) {
        clearTimeout(timer);
        reject(new Error(`shaderjit serve exited (${code ?? sig}):\n` + out));
      }
    });
  });
}

/// POSTs JSON; resolves with {status, json | buf}.
async function post(server, route, body, { raw = false, headers = {} } = {}) {
  const res = await fetch(server.url + route, {
    method: 'POST',
    headers: { 'Content-Type': 'application/json', ...headers },
    body: typeof body === 'string' || raw ? body : JSON.stringify(body),
  });
  const buf = Buffer.from(await res.arrayBuffer());
  const type = res.headers.get('content-type') || '';
  const out = { status: res.status, type, buf };
  if (type.startsWith('application/json'))
    out.json = JSON.parse(buf.toString('utf8'));
  return out;
}

/// The page's own frame module (parseFrame, placeObjectPixels,
/// PreviewQuality), which the tests use as the page does.
function frameModule() {
  return import(pathToFileURL(path.join(__dirname, '../../tools/shaderjit/web/frame.mjs')).href);
}

/// Sends Text verbatim on a fresh connection; resolves with the status
/// code and the body (as text) of the answer.
function rawRequest(port, text, { timeoutMs = 10000 } = {}) {
  return new Promise((resolve, reject) => {
    const sock = net.connect(port, '127.0.0.1');
    let data = Buffer.alloc(0);
    const timer = setTimeout(() => {
      sock.destroy();
      reject(new Error('no answer to ' + JSON.stringify(text.slice(0, 80))));
    }, timeoutMs);
    sock.on('connect', () => sock.write(text));
    // Done at the end of the first complete answer (the server may keep
    // the connection open), or when the server closes it.
    const complete = () => {
      const s = data.toString('latin1');
      const split = s.indexOf('\r\n\r\n');
      const m = /\r\ncontent-length: *(\d+)/i.exec(s.slice(0, split));
      return split >= 0 && m && data.length >= split + 4 + Number(m[1]);
    };
    sock.on('data', (d) => {
      data = Buffer.concat([data, d]);
      if (complete())
        sock.destroy();
    });
    sock.on('error', (e) => { clearTimeout(timer); reject(e); });
    sock.on('close', () => {
      clearTimeout(timer);
      const s = data.toString('latin1');
      const m = /^HTTP\/1\.[01] (\d{3})/.exec(s);
      const split = s.indexOf('\r\n\r\n');
      resolve({
        status: m ? Number(m[1]) : 0,
        head: split >= 0 ? s.slice(0, split) : s,
        body: split >= 0 ? s.slice(split + 4) : '',
      });
    });
  });
}

function get(port, target, extra = '') {
  return rawRequest(port, `GET ${target} HTTP/1.1\r\nHost: 127.0.0.1:${port}\r\n` +
                          `Connection: close\r\n${extra}\r\n`);
}

/// Runs `shaderjit ARGS...`; resolves with stdout, rejects with the output.
function runTool(args) {
  return new Promise((resolve, reject) => {
    execFile(TOOL, args, { maxBuffer: 1 << 24 }, (err, stdout, stderr) => {
      if (err)
        reject(new Error(`shaderjit ${args.join(' ')} failed:\n${stdout}${stderr}`));
      else
        resolve(stdout);
    });
  });
}

/// `shaderjit render` into a temporary PNG; resolves with {width, height,
/// data} (RGBA, as pngjs decodes it).
async function renderPng(args) {
  const { PNG } = require('pngjs');
  const dir = fs.mkdtempSync(path.join(os.tmpdir(), 'sj-render-'));
  const file = path.join(dir, 'x.png');
  try {
    await runTool(['render', ...args, '-o', file]);
    return PNG.sync.read(fs.readFileSync(file));
  } finally {
    fs.rmSync(dir, { recursive: true, force: true });
  }
}

/// Counts the pixels whose RGB differ between two RGBA buffers.
function countMismatches(a, b) {
  if (a.length !== b.length)
    return Infinity;
  let bad = 0;
  for (let i = 0; i < a.length; i += 4)
    if (a[i] !== b[i] || a[i + 1] !== b[i + 1] || a[i + 2] !== b[i + 2])
      bad++;
  return bad;
}

function tempDir(prefix) {
  return fs.mkdtempSync(path.join(os.tmpdir(), prefix));
}

module.exports = {
  TOOL, startServer, post, frameModule, rawRequest, get, runTool, renderPng,
  countMismatches, tempDir,
};
