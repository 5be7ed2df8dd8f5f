// The studio's notation panel in headless Chromium (docs/studio.md,
// "Notation"): it shows the notation of the hand on screen, computed in the
// page by the WebAssembly notate(), and it is what `handshape notate` gives
// for that hand; moving a control changes it.
//   node --test notation.test.mjs   (HANDSHAPE_CLI names the built binary)
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import fs from 'node:fs';
import path from 'node:path';
import { describe, test } from 'node:test';

import { openStudio, startStudio } from './browser.mjs';
import { studioAndBrowser, typeControl } from './page_helpers.mjs';

const CLI = process.env.HANDSHAPE_CLI;
if (!CLI) throw new Error('set HANDSHAPE_CLI to the built handshape binary');

// What the panel shows, once it shows the notation of the current values.
async function panel(page) {
  await page.waitForFunction(() => document.getElementById('notation-panel').dataset.sigml,
                             null, { timeout: 15000 });
  return page.evaluate(async () => {
    const s = await window.studio;
    const p = document.getElementById('notation-panel');
    return {
      sigml: p.dataset.sigml, hamnosys: p.dataset.hamnosys, font: p.dataset.font,
      names: document.getElementById('notation-names').textContent,
      features: document.getElementById('notation-features').textContent,
      handshape: s.handshape(),
    };
  });
}

// `handshape notate` of the hand the page has.
function cliNotate(dir, handshape) {
  const file = path.join(dir, 'hand.json');
  fs.writeFileSync(file, JSON.stringify(handshape));
  return JSON.parse(execFileSync(CLI, ['notate', '--compact', file]));
}

const DEBIAN_FONT = '/usr/share/texlive/texmf-dist/fonts/truetype/public/hamnosys/HamNoSysUnicode.ttf';
// A HamNoSysUnicode.ttf to serve with --hamnosys-font (e.g. extracted from
// texlive-fonts-extra); without one the glyph test has nothing to show.
const FONT = process.env.HANDSHAPE_HAMNOSYS_FONT || (fs.existsSync(DEBIAN_FONT) ? DEBIAN_FONT : '');

describe('the notation panel', () => {
  const env = studioAndBrowser(CLI);

  test('shows the CLI notation of the hand on screen and follows a moved control', async () => {
    const page = await openStudio(env.browser.context, env.studio.url);
    const first = await panel(page);
    const native = cliNotate(env.studio.dir, first.handshape);
    assert.equal(first.sigml, native.hamnosys.symbols.join(' '));
    assert.equal(first.names, first.sigml);
    assert.equal(first.hamnosys, native.hamnosys.unicode);
    assert.match(first.features, new RegExp(`selected ${native.phonology.asl_lex.selected_fingers},`));
    // Fold the middle, ring and pinky fingers: the open hand becomes an
    // index-only form, and the panel follows without a reload.
    for (const f of ['middle', 'ring', 'pinky']) {
      await typeControl(page, `${f}.bend`, 90);
      await typeControl(page, `${f}.hook`, 100);
    }
    await page.waitForFunction(s => document.getElementById('notation-panel').dataset.sigml !== s,
                               first.sigml, { timeout: 10000 });
    const moved = await panel(page);
    assert.notEqual(moved.sigml, first.sigml);
    const nativeMoved = cliNotate(env.studio.dir, moved.handshape);
    assert.equal(moved.sigml, nativeMoved.hamnosys.symbols.join(' '));
    assert.equal(moved.hamnosys, nativeMoved.hamnosys.unicode);
    assert.equal(nativeMoved.phonology.asl_lex.selected_fingers, 'i');
    // The glyphs need the HamNoSys font; without it the names stand alone.
    if (!fs.existsSync(DEBIAN_FONT)) {
      assert.equal(moved.font, 'names');
      assert.equal(await page.locator('#notation-glyphs').isHidden(), true);
    }
    assert.deepEqual(page.errors, []);
    await page.close();
  });

  test('writes the HamNoSys glyphs in the served font', { skip: !FONT && 'no HamNoSysUnicode.ttf (set HANDSHAPE_HAMNOSYS_FONT)' }, async () => {
    const fontStudio = await startStudio(CLI, { args: ['--hamnosys-font', FONT] });
    try {
      const page = await openStudio(env.browser.context, fontStudio.url);
      await page.waitForFunction(() => document.getElementById('notation-panel').dataset.font === 'ready',
                                 null, { timeout: 15000 });
      const shown = await page.evaluate(async () => {
        const el = document.getElementById('notation-glyphs');
        return { hidden: el.hidden, text: el.textContent,
                 loaded: document.fonts.check('28px HamNoSysUnicode', el.textContent) };
      });
      const p = await panel(page);
      assert.equal(shown.hidden, false);
      assert.equal(shown.text, p.hamnosys);
      assert.ok(shown.loaded, 'the font is loaded for the glyphs');
      assert.deepEqual(page.errors, []);
      await page.close();
    } finally {
      await fontStudio.stop();
    }
  });
});
