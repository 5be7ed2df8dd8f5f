// What the studio's browser tests read and do on the page, shared by
// studio.test.mjs, wrist.test.mjs and notation.test.mjs.
import { after, before } from 'node:test';

import { launchBrowser, startStudio } from './browser.mjs';

/// A studio (`cli` on a fresh lexicon) and a browser for the tests of the
/// enclosing describe(): started before its first test, stopped after its
/// last. The returned object's `studio` and `browser` are set by then; a test
/// may replace `studio` (a restart), and the new one is the one stopped.
export function studioAndBrowser(cli) {
  const env = { studio: null, browser: null };
  before(async () => {
    env.studio = await startStudio(cli);
    env.browser = await launchBrowser();
  });
  after(async () => {
    await env.browser?.close();
    await env.studio?.stop();
  });
  return env;
}

/// The share of pixels that differ (by more than 24 in the sum of R, G, B)
/// between two PNG screenshots of the same size, decoded in the page (no
/// image library needed in Node); 1 when the sizes differ.
export async function differingFraction(page, a, b) {
  return page.evaluate(async ([a64, b64]) => {
    const decode = async s => {
      const bytes = Uint8Array.from(atob(s), c => c.charCodeAt(0));
      const bmp = await createImageBitmap(new Blob([bytes], { type: 'image/png' }));
      const c = new OffscreenCanvas(bmp.width, bmp.height);
      const g = c.getContext('2d');
      g.drawImage(bmp, 0, 0);
      return g.getImageData(0, 0, bmp.width, bmp.height).data;
    };
    const [x, y] = await Promise.all([decode(a64), decode(b64)]);
    if (x.length !== y.length) return 1;
    let diff = 0;
    for (let i = 0; i < x.length; i += 4)
      if (Math.abs(x[i] - y[i]) + Math.abs(x[i + 1] - y[i + 1]) + Math.abs(x[i + 2] - y[i + 2]) > 24) ++diff;
    return diff / (x.length / 4);
  }, [a.toString('base64'), b.toString('base64')]);
}

/// Waits for the frame after the last change, then takes the 3D view's
/// pixels: the WebGL canvas itself (its drawing buffer is kept), not the
/// screen, so the panels over the view (camera, Compare) are not in it.
export async function shot(page) {
  const url = await page.evaluate(async () => {
    await new Promise(r => requestAnimationFrame(() => requestAnimationFrame(r)));
    return document.querySelector('#canvas-holder canvas').toDataURL('image/png');
  });
  return Buffer.from(url.slice(url.indexOf(',') + 1), 'base64');
}

/// A control's value as its number field shows it ("index.bend").
export async function controlValue(page, name) {
  const [d, k] = name.split('.');
  return Number(await page.inputValue(`#num-${d}-${k}`));
}

/// Types a control's value into its number field and presses Enter, as a
/// transcriber does.
export async function typeControl(page, name, value) {
  const [d, k] = name.split('.');
  await page.fill(`#num-${d}-${k}`, String(value));
  await page.press(`#num-${d}-${k}`, 'Enter');
}
