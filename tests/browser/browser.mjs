// Shared helpers of the browser tests and the latency benchmark: start the
// studio binary on a fresh lexicon and a free port, and Debian's Chromium
// headless through playwright-core (no browser download).
import { spawn } from 'node:child_process';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { chromium } from 'playwright-core';

export const CHROMIUM = process.env.HANDSHAPE_CHROMIUM || '/usr/bin/chromium';

/// Starts `handshape studio` (with `args` added, e.g. ['--accounts']) and
/// resolves to {url, stop(), db, dir}.
export async function startStudio(cli, { db, dir, args = [] } = {}) {
  dir ??= fs.mkdtempSync(path.join(os.tmpdir(), 'handshape-browser-'));
  db ??= path.join(dir, 'lexicon.sqlite');
  const child = spawn(cli, ['studio', '--db', db, '--port', '0', ...args], { stdio: ['ignore', 'pipe', 'pipe'] });
  let out = '', err = '';
  child.stderr.on('data', d => { err += d; });
  const url = await new Promise((resolve, reject) => {
    const timer = setTimeout(() => reject(new Error(`studio did not start: ${out} ${err}`)), 15000);
    child.stdout.on('data', d => {
      out += d;
      const m = out.match(/open (http:\/\/\S+)/);
      if (m) { clearTimeout(timer); resolve(m[1]); }
    });
    child.on('exit', code => { clearTimeout(timer); reject(new Error(`studio exited with ${code}: ${err}`)); });
  });
  return {
    url, db, dir,
    async stop() {
      if (child.exitCode !== null) return;
      const exited = new Promise(r => child.on('exit', r));
      child.kill('SIGTERM');
      await exited;
    },
  };
}

/// Launches headless Chromium with the flags this machine needs (closed
/// network, root, software rendering) and a fresh profile.
export async function launchBrowser() {
  const profile = fs.mkdtempSync(path.join(os.tmpdir(), 'handshape-chromium-'));
  const browser = await chromium.launchPersistentContext(profile, {
    executablePath: CHROMIUM,
    headless: true,
    viewport: { width: 1400, height: 900 },
    args: ['--no-sandbox', '--disable-gpu', '--disable-background-networking',
           '--disable-component-update', '--disable-sync', '--no-first-run', '--disable-quic',
           '--use-angle=swiftshader', '--enable-unsafe-swiftshader', '--ignore-gpu-blocklist'],
  });
  return {
    context: browser,
    async close() { await browser.close(); fs.rmSync(profile, { recursive: true, force: true }); },
  };
}

/// Opens the studio page and waits until the model is loaded and the first
/// frame rendered. Collects page errors into page.errors.
export async function openStudio(context, url) {
  const page = await context.newPage();
  page.errors = [];
  page.on('pageerror', e => page.errors.push(e.message));
  page.on('console', m => { if (m.type() === 'error') page.errors.push(m.text()); });
  await page.goto(url);
  await page.waitForFunction(() => window.studio && document.getElementById('status').textContent === 'Ready',
                             null, { timeout: 30000 });
  await page.evaluate(async () => { const s = await window.studio; await new Promise(r => requestAnimationFrame(() => requestAnimationFrame(r))); return s.view.frames; });
  return page;
}
