// What the MediaPipe checks share (check_mediapipe.mjs, spell_round_trip.mjs):
// a page that runs MediaPipe Hands (npm @mediapipe/hands, offline), a server
// for it on loopback, and headless Chromium (Debian's) with every request
// that is not to 127.0.0.1 aborted and background networking off.
import fs from 'node:fs';
import http from 'node:http';
import os from 'node:os';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

const here = path.dirname(fileURLToPath(import.meta.url));
const kMediaPipe = path.join(here, '..', '..', 'node_modules', '@mediapipe', 'hands');

/// The version of @mediapipe/hands the checks run, for their reports.
export function mediaPipeVersion() {
  return JSON.parse(fs.readFileSync(path.join(kMediaPipe, 'package.json'), 'utf8')).version;
}

/// The checks' command line: `--name value` pairs over `defaults` (--size is
/// a number), with --cli and --out required (Chromium: Debian's).
export function parseCheckArgs(argv, defaults) {
  const a = { size: 512, chromium: '/usr/bin/chromium', report: '', ...defaults };
  for (let i = 2; i < argv.length; i += 2) {
    const k = argv[i].replace(/^--/, ''), v = argv[i + 1];
    if (v === undefined) throw new Error(`missing value for ${argv[i]}`);
    a[k] = k === 'size' ? Number(v) : v;
  }
  for (const k of ['cli', 'out'])
    if (!a[k]) throw new Error(`--${k} is required`);
  return a;
}

// The page's common part: setup() starts MediaPipe Hands on one hand,
// sendAndWait(image) gives its results for an image, blank() an empty frame.
// Sending the empty frame makes MediaPipe lose any hand it tracks, so it runs
// its palm detector on the next image (hands.reset() would do the same but
// rebuilds the whole graph, ~20 s per image on SwiftShader).
const kHandsScript = `
let hands, pending = null;
async function setup() {
  hands = new Hands({ locateFile: (f) => '/mp/' + f });
  hands.setOptions({ maxNumHands: 1, modelComplexity: 1, minDetectionConfidence: 0.5,
                     minTrackingConfidence: 0.5, selfieMode: false });
  hands.onResults((r) => { if (pending) { pending(r); pending = null; } });
  await hands.initialize();
}
let empty = null;
function blank() {
  if (!empty) {
    empty = document.createElement('canvas');
    empty.width = empty.height = 256;
    const g = empty.getContext('2d');
    g.fillStyle = '#d8dce2';
    g.fillRect(0, 0, 256, 256);
  }
  return empty;
}
async function sendAndWait(image) {
  const done = new Promise((resolve) => { pending = resolve; });
  await hands.send({ image });
  return done;
}
`;

/// The page: hands.js, the common part, then `script` (the caller's detect()
/// and whatever else it calls from Node).
export function mediaPipePage(title, script) {
  return `<!doctype html><meta charset="utf-8"><title>${title}</title>
<script src="/mp/hands.js"></script>
<script>${kHandsScript}${script}</script>`;
}

const kTypes = { '.js': 'text/javascript', '.wasm': 'application/wasm', '.png': 'image/png',
                 '.data': 'application/octet-stream', '.tflite': 'application/octet-stream',
                 '.binarypb': 'application/octet-stream', '.html': 'text/html' };

/// Serves `page` at /, MediaPipe's files at /mp/, and any other path the
/// caller's fileFor(path) maps to a file (null: 404), on 127.0.0.1 at a free
/// port. Resolves to the listening server.
export function serveMediaPipe(page, fileFor) {
  const server = http.createServer((req, res) => {
    const url = decodeURIComponent(new URL(req.url, 'http://127.0.0.1').pathname);
    if (url === '/' || url === '/index.html') {
      res.writeHead(200, { 'content-type': 'text/html' });
      res.end(page);
      return;
    }
    const file = url.startsWith('/mp/') ? path.join(kMediaPipe, path.basename(url)) : fileFor(url);
    if (!file || !fs.existsSync(file)) {
      res.writeHead(404);
      res.end();
      return;
    }
    res.writeHead(200, { 'content-type': kTypes[path.extname(file)] ?? 'application/octet-stream' });
    fs.createReadStream(file).pipe(res);
  });
  return new Promise((resolve) => server.listen(0, '127.0.0.1', () => resolve(server)));
}

/// Headless Chromium on a fresh profile (SwiftShader WebGL), its page at the
/// server's root with MediaPipe set up. Returns { context, page, version,
/// profile }; close the context and remove the profile when done.
export async function openMediaPipePage(chromiumPath, server) {
  const { chromium } = await import('playwright-core');
  const profile = fs.mkdtempSync(path.join(os.tmpdir(), 'handshape-chromium-'));
  const context = await chromium.launchPersistentContext(profile, {
    executablePath: chromiumPath,
    headless: true,
    args: ['--no-sandbox', '--disable-quic', '--no-first-run', '--disable-background-networking',
           '--disable-component-update', '--disable-sync', '--use-angle=swiftshader',
           '--enable-unsafe-swiftshader', '--ignore-gpu-blocklist'],
  });
  const version = `Chromium ${context.browser()?.version() ?? ''}`.trim();
  const page = context.pages()[0] ?? (await context.newPage());
  await page.route('**/*', (route) => {
    const u = new URL(route.request().url());
    return u.hostname === '127.0.0.1' ? route.continue() : route.abort();
  });
  page.on('pageerror', (e) => console.error('page error:', e.message));
  await page.goto(`http://127.0.0.1:${server.address().port}/`);
  await page.evaluate(() => setup());
  return { context, page, version, profile };
}
