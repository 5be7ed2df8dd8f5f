// The studio's screenshots in docs/studio.md ("What it looks like"), taken in
// headless Chromium at 1400x900 from the built binary, one per state a
// signer meets: the start, a control's explanation, a library search, the
// hand from the signer's own view, H held sideways with its wrist bent (the
// Wrist & forearm group in view), the live notation of a handshape, Compare,
// a spelled word paused on a letter, and a saved sign with its history. Not a test (the browser tests check
// these states); run it after changing the page:
//   node tests/browser/screenshots.mjs build/release/apps/handshape/handshape [DIR]
// DIR defaults to docs/images. JPEG at quality 80: a page is ~100 KB.
import fs from 'node:fs';
import path from 'node:path';

import { launchBrowser, openStudio, startStudio } from './browser.mjs';

const [cli, dir = 'docs/images'] = process.argv.slice(2);
if (!cli) { console.error('usage: node screenshots.mjs CLI [DIR]'); process.exit(2); }

const studio = await startStudio(cli);
const browser = await launchBrowser();
const settle = page => page.evaluate(() => new Promise(r => requestAnimationFrame(() => requestAnimationFrame(r))));
async function save(page, name) {
  await settle(page);
  const file = path.join(dir, `studio-${name}.jpg`);
  await page.screenshot({ path: `${file}.tmp`, type: 'jpeg', quality: 80 });
  fs.renameSync(`${file}.tmp`, file);  // never a half-written image in docs/
  console.log(file);
}
try {
  const page = await openStudio(browser.context, studio.url);
  await save(page, 'start');
  await page.focus('#ctl-index-bend');
  await save(page, 'explain');
  await page.fill('#library-search', 'v');
  await save(page, 'search');
  await page.click('[data-library="v"]');
  await page.click('[data-view=own]');
  await save(page, 'own-view');
  await page.click('[data-view=viewer]');
  await page.fill('#library-search', 'h');
  await page.click('[data-library="h"]');
  await page.fill('#num-wrist-flexion', '30');
  await page.press('#num-wrist-flexion', 'Enter');
  await page.locator('#wrist-controls').scrollIntoViewIfNeeded();
  await save(page, 'wrist');
  await page.fill('#library-search', 'f');
  await page.click('[data-library="f"]');
  await page.locator('#notation-panel').scrollIntoViewIfNeeded();
  await save(page, 'notation');
  await page.fill('#library-search', '');
  await page.click('#reset');
  await page.selectOption('#compare-with', 'a');
  await save(page, 'compare');
  await page.click('#compare-stop');
  await page.fill('#spell-text', 'hello');
  await page.click('#spell-play');
  await page.evaluate(async () => { window.studioNow = await window.studio; });
  await page.waitForFunction(() => window.studioNow.spelling && !window.studioNow.spelling.playing, null, { timeout: 20000 });
  const s = await page.evaluate(() => window.studioNow.spelling.letters[1]);  // E, between H and L
  const fps = await page.evaluate(() => window.studioNow.spelling.fps);
  await page.locator('#spell-scrub').fill(String(Math.round(((s.hold_start + s.hold_end) / 2) * fps)));
  await save(page, 'spell');
  await page.click('#spell-edit');
  await page.fill('#gloss', 'EXAMPLE');
  await page.fill('#notes', 'E, taken from the spelled word');
  await page.click('#save');
  await page.waitForFunction(() => document.getElementById('status').textContent.startsWith('Saved'));
  await page.fill('#num-thumb-ip', '40');  // a second revision: the thumb's tip bent further
  await page.press('#num-thumb-ip', 'Enter');
  await page.click('#save');
  await page.waitForFunction(() => document.getElementById('status').textContent.includes('revision 2'));
  await save(page, 'history');
} finally {
  await browser.close();
  await studio.stop();
  fs.rmSync(studio.dir, { recursive: true, force: true });
}
