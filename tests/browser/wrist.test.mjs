// Browser tests of the studio's wrist and forearm (docs/studio.md, "Wrist and
// forearm"), in headless Chromium:
//   node --test wrist.test.mjs   (HANDSHAPE_CLI names the built binary)
// What a transcriber does: bend the wrist with the keyboard and see the
// forearm move, undo it, type a value beyond the wrist's range and see it
// clamped, turn the hand with the direction pickers, start from H, save a
// sign with its orientation and open it again, and play J in the Spell box.
import assert from 'node:assert/strict';
import { describe, test } from 'node:test';

import { openStudio } from './browser.mjs';
import { differingFraction, shot, studioAndBrowser } from './page_helpers.mjs';

const CLI = process.env.HANDSHAPE_CLI;
if (!CLI) throw new Error('set HANDSHAPE_CLI to the built handshape binary');

// Tolerances. A picture "changes" when more than CHANGED of the canvas's
// pixels differ and is "the same" below SAME (the studio tests' figures:
// anti-aliasing alone never reaches SAME). Placements agree to PLACE_EPS
// (mm and quaternion components; the page's matrices are float32).
const CHANGED = 0.005, SAME = 0.0005, PLACE_EPS = 1e-4;

const num = (page, key) => page.inputValue(`#num-wrist-${key}`).then(Number);
async function typeWrist(page, key, value) {
  await page.fill(`#num-wrist-${key}`, String(value));
  await page.press(`#num-wrist-${key}`, 'Enter');
}
// The studio's orientation (9 numbers) and what the view draws: the hand
// root's quaternion and position, the forearm's matrix (column-major).
const state = page => page.evaluate(() => window.studio.then(s => ({
  orientation: s.orientation.slice(),
  root: [...s.view.hand.quaternion.toArray(), ...s.view.hand.position.toArray()],
  forearm: s.view.forearm.matrix.elements.slice(),
})));
const close = (a, b, eps = PLACE_EPS) => a.length === b.length && a.every((v, i) => Math.abs(v - b[i]) <= eps);
// Whether the hand's root is the model's signer_from_palm for the studio's
// orientation, seen from the citation form (view.js, buildHandRoot).
async function rootIsTheModels(page) {
  const [q, expected] = await page.evaluate(() => window.studio.then(s => {
    const Q = s.view.hand.quaternion.constructor;
    const c = s.model.orient([0, 1, 0, 0, 0, 1, 0, 0, 0], false).signerFromPalm;
    const o = s.model.orient(s.orientation, s.left).signerFromPalm;
    return [s.view.hand.quaternion.toArray(), new Q(c[1], c[2], c[3], c[0]).invert().multiply(new Q(o[1], o[2], o[3], o[0])).toArray()];
  }));
  const sign = Math.sign(q.reduce((a, v, i) => a + v * expected[i], 0)) || 1;
  return close(q.map(v => v * sign), expected);
}

describe('the studio\'s wrist and forearm', () => {
  const env = studioAndBrowser(CLI);

  test('the group: pickers and three sliders, explained, the forearm drawn where the model puts it', async () => {
    const page = await openStudio(env.browser.context, env.studio.url);
    const group = page.locator('#wrist-controls');
    assert.match(await group.locator('legend').textContent(), /Wrist & forearm/);
    assert.equal(await group.locator('input[type=range]').count(), 3);
    assert.equal(await group.locator('select').count(), 2);
    // The signer's words, with the model's names beside them.
    for (const [label, model] of [['Bend wrist', 'Flexion'], ['Tilt sideways', 'Deviation'], ['Turn forearm', 'Pronation']])
      assert.match(await group.locator(`label:has-text("${label}") .model-name`).textContent(), new RegExp(model));
    // Each is described by an explanation of a sentence or more, shown on focus.
    for (const id of ['ctl-wrist-flexion', 'ctl-wrist-deviation', 'ctl-wrist-forearm_rotation', 'ori-fingers', 'ori-palm']) {
      const exp = await page.getAttribute(`#${id}`, 'aria-describedby');
      await page.focus(`#${id}`);
      assert.ok(await page.locator(`#${exp}`).isVisible(), `${id} explained on focus`);
      assert.ok((await page.textContent(`#${exp}`)).length > 40, `${id}: a sentence or more`);
    }
    assert.match(await page.textContent('#exp-wrist-forearm_rotation'), /palm down \(pronation\)/);
    // The sliders span the model's wrist ranges (JointLimits).
    const limits = await page.evaluate(() => window.studio.then(s => s.model.info.wrist));
    assert.deepEqual(limits.map(w => w.name), ['flexion', 'deviation', 'forearm_rotation']);
    for (const w of limits) {
      assert.equal(Number(await page.getAttribute(`#ctl-wrist-${w.name}`, 'min')), w.min);
      assert.equal(Number(await page.getAttribute(`#ctl-wrist-${w.name}`, 'max')), w.max);
    }
    // The page starts in the citation form, and the forearm is drawn, along
    // the palm frame's −z behind the wrist.
    assert.equal(await page.inputValue('#ori-fingers'), 'up');
    assert.equal(await page.inputValue('#ori-palm'), 'forward');
    const forearm = await page.evaluate(() => window.studio.then(s => {
      s.view.scene.updateMatrixWorld(true);
      const mesh = s.view.forearm.children[0];
      mesh.geometry.computeBoundingBox();
      const b = mesh.geometry.boundingBox;
      return { visible: mesh.visible, minZ: b.min.z, maxZ: b.max.z };
    }));
    assert.equal(forearm.visible, true);
    assert.ok(forearm.minZ < -150 && forearm.maxZ <= 10 + 1e-3, `forearm from z ${forearm.minZ} to ${forearm.maxZ} mm`);
    assert.deepEqual(page.errors, []);
    await page.close();
  });

  test('the keyboard bends the wrist and the picture changes; undo brings it back; beyond the range it is clamped', async () => {
    const page = await openStudio(env.browser.context, env.studio.url);
    const plain = await shot(page);
    const start = await state(page);
    // Keyboard: focus Bend wrist and press End (its maximum, 80°), then a step back.
    await page.focus('#ctl-wrist-flexion');
    await page.keyboard.press('End');
    assert.equal(await num(page, 'flexion'), 80);
    await page.keyboard.press('ArrowLeft');
    assert.equal(await num(page, 'flexion'), 79.5, 'arrow keys step the slider');
    const bent = await shot(page);
    const changed = await differingFraction(page, plain, bent);
    assert.ok(changed > CHANGED, `only ${(changed * 100).toFixed(2)}% of the view changed`);
    // The forearm is where the model puts it (hs_orient, the CLI's code).
    const now = await state(page);
    const expected = await page.evaluate(() => window.studio.then(s => {
      const p = s.model.orient(s.orientation, s.left).forearm;
      const m = new s.view.forearm.matrix.constructor().compose(
        new s.view.hand.position.constructor(...p.position),
        new s.view.hand.quaternion.constructor(p.quaternion[1], p.quaternion[2], p.quaternion[3], p.quaternion[0]),
        new s.view.hand.position.constructor(1, 1, 1));
      return m.elements.slice();
    }));
    assert.ok(close(now.forearm, expected), 'the forearm drawn as the model places it');
    assert.ok(!close(now.forearm, start.forearm), 'the forearm moved');
    // Ctrl+Z with the slider still focused undoes, one key press at a time
    // (as the digits' sliders do).
    await page.keyboard.press('Control+z');
    assert.equal(await num(page, 'flexion'), 80);
    await page.keyboard.press('Control+z');
    assert.equal(await num(page, 'flexion'), 0);
    assert.ok(await differingFraction(page, plain, await shot(page)) < SAME, 'undo restores the picture');
    await page.click('#redo');
    assert.equal(await num(page, 'flexion'), 80);
    // Every wrist control, typed beyond its range: clamped, outlined and named.
    await typeWrist(page, 'flexion', 120);
    await typeWrist(page, 'deviation', -45);
    await typeWrist(page, 'forearm_rotation', 100);
    const clamps = await page.textContent('#clamps');
    assert.match(clamps, /wrist bend wrist \(flexion\) 120° → 80°/);
    assert.match(clamps, /wrist tilt sideways \(deviation\) -45° → -30°/);
    assert.match(clamps, /wrist turn forearm \(forearm rotation\) 100° → 80°/);
    assert.equal(await page.locator('#wrist-controls .control.clamped').count(), 3);
    // The clamped wrist draws as its limit does.
    const clampedShot = await shot(page);
    for (const [k, v] of [['flexion', 80], ['deviation', -30], ['forearm_rotation', 80]]) await typeWrist(page, k, v);
    assert.equal(await page.locator('#wrist-controls .control.clamped').count(), 0);
    assert.match(await page.textContent('#clamps'), /Every control within its range/);
    assert.ok(await differingFraction(page, clampedShot, await shot(page)) < SAME, 'clamped = at the limit');
    // Turning the forearm changes the picture too.
    const turned = await shot(page);
    await typeWrist(page, 'forearm_rotation', -80);
    assert.ok(await differingFraction(page, turned, await shot(page)) > CHANGED, 'the forearm turns');
    assert.deepEqual(page.errors, []);
    await page.close();
  });

  test('the pickers turn the hand; a parallel pick turns the other direction with it; the keyboard picks too', async () => {
    const page = await openStudio(env.browser.context, env.studio.url);
    const plain = await shot(page);
    const start = await state(page);
    await page.selectOption('#ori-fingers', 'left');
    assert.match(await page.textContent('#status'), /Fingers point to your left/);
    const left = await state(page);
    assert.deepEqual(left.orientation.slice(0, 6), [1, 0, 0, 0, 0, 1]);
    assert.ok(!close(left.root, start.root), 'the hand root turned');
    assert.ok(await differingFraction(page, plain, await shot(page)) > CHANGED, 'the hand turned on screen');
    assert.ok(await rootIsTheModels(page), 'the root is the model\'s orientation');
    // The palm cannot face where the fingers point: picking it turns the
    // fingers with the hand (a quarter turn about up: left → back).
    await page.selectOption('#ori-palm', 'left');
    assert.deepEqual((await state(page)).orientation.slice(0, 6), [0, 0, -1, 1, 0, 0]);
    assert.equal(await page.inputValue('#ori-fingers'), 'back');
    // Keyboard: the fingers' picker takes arrow keys (one undo step each).
    await page.focus('#ori-fingers');
    await page.keyboard.press('Home');
    assert.equal(await page.inputValue('#ori-fingers'), 'up');
    assert.deepEqual((await state(page)).orientation.slice(0, 3), [0, 1, 0]);
    await page.keyboard.press('Control+z');
    assert.equal(await page.inputValue('#ori-fingers'), 'back');
    await page.click('#undo');
    await page.click('#undo');
    assert.deepEqual((await state(page)).orientation, start.orientation);
    assert.ok(await differingFraction(page, plain, await shot(page)) < SAME, 'undo restores the picture');
    // One click back to the citation form.
    await page.selectOption('#ori-palm', 'back');
    await page.click('#wrist-citation');
    assert.deepEqual((await state(page)).orientation, [0, 1, 0, 0, 0, 1, 0, 0, 0]);
    assert.deepEqual(page.errors, []);
    await page.close();
  });

  test('library H opens with its orientation, mirrored for the left hand; a saved orientation reopens', async () => {
    let page = await openStudio(env.browser.context, env.studio.url);
    const entries = await page.evaluate(async () => (await (await fetch('/api/library')).json()).entries);
    const h = entries.find(e => e.id === 'h');
    assert.ok(h && h.handshape.orientation, 'the library has H with an orientation');
    await page.fill('#library-search', 'h');
    await page.click('[data-library="h"]');
    assert.equal(await page.inputValue('#ori-fingers'), h.handshape.orientation.fingers);
    assert.equal(await page.inputValue('#ori-palm'), h.handshape.orientation.palm);
    const handshape = () => page.evaluate(() => window.studio.then(s => s.handshape()));
    assert.deepEqual((await handshape()).orientation, h.handshape.orientation);
    // P and Q too (fingers down-forward and down: named diagonals show as
    // "other"), their blocks kept exactly.
    for (const id of ['p', 'q']) {
      const e = entries.find(x => x.id === id);
      assert.ok(e && e.handshape.orientation, `the library has ${id} with an orientation`);
      await page.fill('#library-search', id);
      await page.click(`[data-library="${id}"]`);
      assert.deepEqual((await handshape()).orientation, e.handshape.orientation, id);
      const fingers = e.handshape.orientation.fingers;
      assert.equal(await page.inputValue('#ori-fingers'), ['up', 'down', 'forward', 'back', 'left', 'right'].includes(fingers) ? fingers : 'other');
    }
    await page.fill('#library-search', 'h');
    await page.click('[data-library="h"]');
    // The left hand: the mirror image (X → −X), as the CLI's --hand.
    await page.check('input[name=hand][value=left]');
    await page.click('[data-library="h"]');
    const mirrored = { left: 'right', right: 'left' };
    assert.equal(await page.inputValue('#ori-fingers'), mirrored[h.handshape.orientation.fingers] ?? h.handshape.orientation.fingers);
    await page.check('input[name=hand][value=right]');
    assert.equal(await page.inputValue('#ori-fingers'), h.handshape.orientation.fingers, 'switching hands mirrors it back');

    // Save H with the wrist bent and the forearm turned; reload; open it.
    await typeWrist(page, 'flexion', 20);
    await typeWrist(page, 'forearm_rotation', -35);
    await page.fill('#gloss', 'WRIST-TEST');
    await page.click('#save');
    await page.waitForFunction(() => document.getElementById('status').textContent.startsWith('Saved WRIST-TEST'));
    const id = (await page.textContent('#editing')).match(/#(\d+)/)[1];
    const stored = await page.evaluate(async id => (await (await fetch(`/api/signs/${id}`)).json()).dominant, id);
    assert.deepEqual(stored.orientation, { ...h.handshape.orientation, wrist_flexion: 20, wrist_deviation: 0, forearm_rotation: -35 });
    await page.reload();
    page = await openStudio(env.browser.context, env.studio.url);
    assert.equal(await page.inputValue('#ori-fingers'), 'up', 'a reload starts in the citation form');
    await page.fill('#sign-search', 'WRIST-TEST');
    await page.locator(`#sign-results li[data-sign="${id}"]`).getByRole('button', { name: 'Open' }).click();
    await page.waitForFunction(() => document.getElementById('status').textContent === 'Opened WRIST-TEST');
    assert.equal(await page.inputValue('#ori-fingers'), h.handshape.orientation.fingers);
    assert.equal(await page.inputValue('#ori-palm'), h.handshape.orientation.palm);
    assert.equal(await num(page, 'flexion'), 20);
    assert.equal(await num(page, 'forearm_rotation'), -35);
    assert.equal(await page.evaluate(() => window.studio.then(s => s.unsaved())), false, 'nothing lost on opening');
    // (Opening frames the hand, so the placement is compared, not pixels.)
    assert.ok(await rootIsTheModels(page), 'the opened hand is drawn in its orientation');
    assert.ok(!close((await state(page)).root.slice(0, 4), [0, 0, 0, 1]), 'and that is not the citation form');
    // A sign saved without an orientation (the seeded B) opens in the
    // citation form, and saving it again writes none.
    await page.check('#include-library');
    await page.fill('#sign-search', 'b');
    await page.waitForFunction(() => document.querySelectorAll('#sign-results li[data-sign]').length > 0);
    const seededB = await page.evaluate(async () => {
      const r = await (await fetch('/api/signs?q=b&limit=200')).json();
      return r.signs.find(s => s.gloss.toLowerCase() === 'b' && s.transcriber === 'handshape library');
    });
    assert.ok(seededB, 'the seeded B');
    assert.equal(seededB.dominant.orientation, undefined);
    await page.locator(`#sign-results li[data-sign="${seededB.sign}"]`).getByRole('button', { name: 'Open' }).click();
    // (The status still says "Opened WRIST-TEST" until B is open.)
    await page.waitForFunction(gloss => document.getElementById('status').textContent === `Opened ${gloss}`,
                               seededB.gloss);
    assert.equal(await page.inputValue('#ori-fingers'), 'up');
    assert.equal(await page.inputValue('#ori-palm'), 'forward');
    assert.equal(await num(page, 'flexion'), 0);
    assert.equal((await handshape()).orientation, undefined);
    assert.deepEqual(page.errors, []);
    await page.close();
  });

  test('J in the Spell box moves the hand: the wrist travels and the forearm turns over time', async () => {
    const page = await openStudio(env.browser.context, env.studio.url);
    await page.fill('#spell-text', 'j');
    await page.fill('#spell-rate', '1');
    await page.evaluate(async () => { window.studioNow = await window.studio; });
    // Record what the view draws after every rendered frame while it plays.
    await page.evaluate(() => {
      window.samples = [];
      const s = window.studioNow;
      s.view.onFrame(() => {
        if (s.spelling && s.spelling.playing)
          window.samples.push({ frame: s.spelling.frame, root: [...s.view.hand.quaternion.toArray(), ...s.view.hand.position.toArray()] });
      });
    });
    await page.click('#spell-play');
    await page.waitForFunction(() => {
      const sp = window.studioNow.spelling;
      return sp && !sp.playing && sp.frame === sp.frames.length - 1;
    }, null, { timeout: 20000 });
    const sp = await page.evaluate(() => {
      const s = window.studioNow.spelling;
      return { frames: s.frames.length, orientations: s.orientations.length, positions: s.positions.slice(),
               o: s.orientations.slice() };
    });
    assert.equal(sp.orientations, sp.frames, 'an orientation per frame');
    assert.equal(sp.positions.length, sp.frames, 'a position per frame');
    // The wrist travels (docs/animation.md, "J and Z": the hand moves down)
    // and the forearm supinates.
    const travel = Math.max(...sp.positions.map(p => Math.hypot(p[0] - sp.positions[0][0], p[1] - sp.positions[0][1], p[2] - sp.positions[0][2])));
    assert.ok(travel > 20, `the wrist travels ${travel.toFixed(1)} mm`);
    const rotation = sp.o.map(o => o[8]);
    assert.ok(Math.min(...rotation) < -45, `the forearm turns to ${Math.min(...rotation)}°`);
    // The page drew it moving: the root changed between the samples taken
    // while it played.
    const samples = await page.evaluate(() => window.samples);
    const distinct = new Set(samples.map(s => s.root.map(v => v.toFixed(3)).join())).size;
    assert.ok(distinct >= 3, `${distinct} distinct placements in ${samples.length} samples of ${sp.frames} frames`);
    // And the picture: the first frame against the last.
    await page.locator('#spell-scrub').fill('0');
    const first = await shot(page);
    await page.locator('#spell-scrub').fill(String(sp.frames - 1));
    const last = await shot(page);
    assert.ok(await differingFraction(page, first, last) > CHANGED, 'J moves the hand on screen');
    // Edit this frame takes the frame's orientation into the editor; the
    // editor's hand is back at the origin.
    await page.click('#spell-edit');
    const st = await state(page);
    assert.ok(close(st.orientation, sp.o[sp.frames - 1], 1e-9), 'the frame\'s orientation in the editor');
    assert.ok(close(st.root.slice(4), [0, 0, 0]), 'the editor\'s wrist at the origin');
    await page.click('#undo');
    assert.deepEqual((await state(page)).orientation, [0, 1, 0, 0, 0, 1, 0, 0, 0]);
    assert.deepEqual(page.errors, []);
    await page.close();
  });
});
