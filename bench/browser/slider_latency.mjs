// Slider-to-frame latency of the studio page, in headless Chromium with
// software rendering (SwiftShader): drags the index finger's Bend slider with
// real mouse input and measures, for each input event, the time from the
// event's timestamp to the end of the frame that shows the new pose (after
// the hand was posed by the WebAssembly model, the view rendered, and
// gl.finish() returned). Prints p50 / p95 / max. Not a test: figures for
// docs/performance.md.
//   node bench/browser/slider_latency.mjs build/release/apps/handshape/handshape [steps]
import { launchBrowser, openStudio, startStudio } from '../../tests/browser/browser.mjs';

const cli = process.argv[2];
const steps = Number(process.argv[3] || 300);
if (!cli) { console.error('usage: node slider_latency.mjs <handshape CLI> [steps]'); process.exit(2); }

const studio = await startStudio(cli);
const browser = await launchBrowser();
try {
  const page = await openStudio(browser.context, studio.url);
  const renderer = await page.evaluate(async () => {
    const s = await window.studio;
    window.latencies = [];
    let seen = null;
    s.view.onFrame(r => {
      const t = s.inputTime;
      if (t === undefined || t === seen) return;
      r.getContext().finish();
      window.latencies.push(performance.now() - t);
      seen = t;
    });
    const gl = s.view.renderer.getContext();
    const ext = gl.getExtension('WEBGL_debug_renderer_info');
    return ext ? gl.getParameter(ext.UNMASKED_RENDERER_WEBGL) : gl.getParameter(gl.RENDERER);
  });
  const box = await page.locator('#ctl-index-bend').boundingBox();
  const y = box.y + box.height / 2;
  await page.mouse.move(box.x + 2, y);
  await page.mouse.down();
  for (let i = 0; i < steps; ++i) {
    // Sweep back and forth over the slider, one pixel-ish step per input.
    const phase = (i % 100) / 100, f = Math.floor(i / 100) % 2 ? 1 - phase : phase;
    await page.mouse.move(box.x + 2 + f * (box.width - 4), y);
    await page.evaluate(() => new Promise(r => requestAnimationFrame(() => requestAnimationFrame(r))));
  }
  await page.mouse.up();
  const lat = (await page.evaluate(() => window.latencies)).sort((a, b) => a - b);
  const q = p => lat[Math.min(lat.length - 1, Math.floor(p * lat.length))];
  const version = browser.context.browser()?.version() ?? 'chromium';
  const hand = await page.evaluate(async () => {
    const v = (await window.studio).view;
    return v.skinned.right?.mesh.visible
      ? `skinned hand, ${v.skinned.right.mesh.geometry.attributes.position.count} vertices`
      : 'capsule hand';
  });
  console.log(`renderer: ${renderer}; browser ${version}; ${hand}; ${lat.length} slider inputs`);
  console.log(`slider input -> rendered frame: p50 ${q(0.5).toFixed(1)} ms, p95 ${q(0.95).toFixed(1)} ms, ` +
              `max ${lat[lat.length - 1].toFixed(1)} ms (goal p95 <= 16 ms)`);
} finally {
  await browser.close();
  await studio.stop();
}
