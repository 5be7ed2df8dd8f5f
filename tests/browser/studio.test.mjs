// Browser tests of the transcription studio, in headless Chromium:
//   node --test studio.test.mjs   (HANDSHAPE_CLI names the built binary)
// Each flow is what a transcriber does: load the page, move a slider and see
// the hand change, start from a library handshape, save a sign, reload and
// find it, restore an older revision, restart the studio and find it again.
import assert from 'node:assert/strict';
import { describe, test } from 'node:test';

import { openStudio, startStudio } from './browser.mjs';
import { controlValue, differingFraction, shot, studioAndBrowser, typeControl } from './page_helpers.mjs';

const CLI = process.env.HANDSHAPE_CLI;
if (!CLI) throw new Error('set HANDSHAPE_CLI to the built handshape binary');

// The skinned hand on screen follows the model: for each fingertip landmark
// of the current pose (the WebAssembly model), the distance to the nearest
// vertex of the skinned mesh as three.js skins it (applyBoneTransform), mm.
// A wrong bone order, axis or unit map puts tips centimetres off the surface.
async function tipToSkinDistances(page) {
  return page.evaluate(async () => {
    const s = await window.studio;
    const view = s.view;
    const skinned = view.skinned[view.left ? 'left' : 'right'];
    if (!skinned || !skinned.mesh.visible) return null;
    const mesh = skinned.mesh;
    // The bones' world matrices as the next frame will draw them (the bones
    // hang under the scene, not under the mesh).
    view.scene.updateMatrixWorld(true);
    mesh.skeleton.update();
    const pos = mesh.geometry.attributes.position;
    const V = mesh.position.constructor;
    const verts = [];
    for (let i = 0; i < pos.count; ++i)
      verts.push(mesh.applyBoneTransform(i, new V().fromBufferAttribute(pos, i)));
    const lm = s.model.pose(s.values, s.left).landmarks;
    return [4, 8, 12, 16, 20].map(t => {
      const tip = new V(lm[3 * t], lm[3 * t + 1], lm[3 * t + 2]);
      return Math.min(...verts.map(v => v.distanceTo(tip)));
    });
  });
}

// ASL "M": thumb under the index, middle and ring fingers, which drape over
// it; pinky closed. A starting point typed as a transcriber would.
const M_SHAPE = {
  'thumb.spread': 70, 'thumb.bend': 115, 'thumb.mcp': 25, 'thumb.ip': 15,
  'index.bend': 95, 'index.hook': 40, 'middle.bend': 95, 'middle.hook': 40,
  'ring.bend': 95, 'ring.hook': 40, 'pinky.bend': 150, 'pinky.hook': 100,
};

describe('handshape studio in the browser', () => {
  const env = studioAndBrowser(CLI);

  test('loads the page with the model, the 16 controls and a rendered hand', async () => {
    const page = await openStudio(env.browser.context, env.studio.url);
    // The 16 controls of the digits, and the wrist's 3 (wrist.test.mjs).
    assert.equal(await page.locator('#controls fieldset:not(.wrist) input[type=range]').count(), 16);
    assert.equal(await page.locator('#wrist-controls input[type=range]').count(), 3);
    // The model's names stay on the page (docs/model.md), beside the signer's words.
    for (const label of ['Spread', 'Bend', 'Hook', 'MCP', 'IP'])
      assert.ok(await page.locator(`#controls label .model-name:text-is("${label}")`).count() > 0, label);
    // The page starts on open B, a valid flat hand: the neutral controls put
    // the thumb inside the index metacarpal, and the feedback would open on
    // "Colliding".
    assert.equal(await controlValue(page, 'thumb.spread'), 23.9, 'open B thumb spread');
    assert.equal(await controlValue(page, 'pinky.spread'), -10, 'open B pinky spread');
    // (The feedback comes 120 ms after the last change, and the neutral hand's
    // may show first.)
    await page.waitForFunction(() => /No fingers collide/.test(document.getElementById('collisions').textContent),
                               null, { timeout: 10000 });
    const frames = await page.evaluate(async () => (await window.studio).view.frames);
    assert.ok(frames >= 1);
    // The skinned hand (GLB from /api/hand.glb), not the capsule stand-in.
    const tips = await tipToSkinDistances(page);
    assert.ok(tips, 'the skinned hand is shown');
    for (const d of tips) assert.ok(d < 6, `fingertip ${d.toFixed(1)} mm from the skin`);
    assert.deepEqual(page.errors, []);
    await page.close();
  });

  test('each control explains itself on focus and hover; Bend shows its 90° phase mark', async () => {
    const page = await openStudio(env.browser.context, env.studio.url);
    await page.mouse.move(700, 5);  // over nothing that explains
    const explain = page.locator('#exp-index-bend');
    assert.equal(await explain.isVisible(), false, 'hidden until asked for');
    // Tab reaches the slider; its focus shows the explanation it is described by.
    await page.focus('#num-thumb-ip');
    for (let i = 0; i < 3; ++i) await page.keyboard.press('Tab');  // the index finger's 3 presets
    await page.keyboard.press('Tab');  // the index Sideways (spread) slider
    assert.equal(await page.evaluate(() => document.activeElement.id), 'ctl-index-spread');
    assert.ok(await page.locator('#exp-index-spread').isVisible(), 'shown on keyboard focus');
    assert.match(await page.textContent('#exp-index-spread'), /\+ toward the little finger/);
    await page.focus('#ctl-index-bend');
    assert.equal(await page.getAttribute('#ctl-index-bend', 'aria-describedby'), 'exp-index-bend');
    assert.ok(await explain.isVisible());
    assert.equal(await page.locator('#exp-index-spread').isVisible(), false, 'one explanation at a time');
    // Every control is described by an explanation of its own.
    const described = await page.$$eval('#controls input[type=range]', rs => rs.map(r => {
      const d = document.getElementById(r.getAttribute('aria-describedby'));
      return d ? d.textContent.length : 0;
    }));
    assert.equal(described.length, 16 + 3, 'the 16 controls and the wrist\'s 3');
    // ... with a picture of what the control does.
    assert.equal(await page.locator('#controls .explain svg.picture').count(), 16 + 3);
    for (const n of described) assert.ok(n > 20, 'an explanation of a sentence or more');
    // Hover shows it too.
    await page.locator('#ctl-ring-hook').blur();
    await page.hover('.control[data-control="ring.hook"] label');
    assert.ok(await page.locator('#exp-ring-hook').isVisible(), 'shown on hover');
    // Bend's two phases: a mark where the slider's thumb sits at 90°.
    for (const finger of ['index', 'middle', 'ring', 'pinky']) {
      const mark = page.locator(`.control[data-control="${finger}.bend"] .phase-mark`);
      assert.ok(await mark.isVisible(), `${finger} bend has its 90° mark`);
      assert.match(await mark.textContent(), /90°/);
    }
    await page.mouse.move(700, 5);
    await typeControl(page, 'index.bend', 90);
    const thumbX = await page.$eval('#ctl-index-bend', r => {
      // Chromium's range thumb is 16 px wide: at value v its centre is 8 px +
      // (width − 16) × fraction from the left.
      const b = r.getBoundingClientRect();
      return b.left + 8 + (b.width - 16) * (Number(r.value) - Number(r.min)) / (Number(r.max) - Number(r.min));
    });
    const markBox = await page.locator('.control[data-control="index.bend"] .phase-mark').boundingBox();
    assert.ok(Math.abs(markBox.x + markBox.width / 2 - thumbX) < 3, `mark at ${markBox.x}, 90° at ${thumbX}`);
    assert.equal(await page.$eval('#ctl-index-bend', r => [...r.list.options].map(o => o.value).join()), '0,90');
    assert.deepEqual(page.errors, []);
    await page.close();
  });

  test('one-step presets: a finger closed, curved or straight; the thumb across, beside or out', async () => {
    const page = await openStudio(env.browser.context, env.studio.url);
    // Each preset is the library's own: a finger as the index of A (closed),
    // C (curved) and B (straight); the thumb as in B (across) and 5 (out).
    const entries = await page.evaluate(async () => (await (await fetch('/api/library')).json()).entries);
    const lib = id => entries.find(e => e.id === id).handshape;
    const tenth = v => Math.round(v * 10) / 10;
    const spread = await controlValue(page, 'index.spread');
    const middle = await controlValue(page, 'middle.bend');
    await page.click('[data-preset="index.closed"]');
    assert.equal(await controlValue(page, 'index.bend'), tenth(lib('a').index.bend));
    assert.equal(await controlValue(page, 'index.hook'), tenth(lib('a').index.hook));
    assert.ok(lib('a').index.bend >= 90 && lib('a').index.hook >= 90, 'closed is closed');
    assert.equal(await controlValue(page, 'index.spread'), spread, 'Sideways stays');
    assert.equal(await controlValue(page, 'middle.bend'), middle, 'other fingers stay');
    await page.click('[data-preset="index.curved"]');
    assert.deepEqual([await controlValue(page, 'index.bend'), await controlValue(page, 'index.hook')],
                     [tenth(lib('c').index.bend), tenth(lib('c').index.hook)]);
    await page.click('[data-preset="thumb.out"]');
    assert.equal(await controlValue(page, 'thumb.spread'), tenth(lib('5').thumb.spread));
    assert.equal(await controlValue(page, 'thumb.bend'), tenth(lib('5').thumb.bend));
    await page.click('[data-preset="thumb.across"]');
    assert.equal(await controlValue(page, 'thumb.bend'), tenth(lib('b').thumb.bend));
    assert.ok(lib('b').thumb.bend > 90, 'across is in front of the palm');
    // Each is one undo step.
    await page.click('#undo');
    assert.equal(await controlValue(page, 'thumb.spread'), tenth(lib('5').thumb.spread));
    await page.click('#undo');
    await page.click('#undo');
    assert.equal(await controlValue(page, 'index.bend'), tenth(lib('a').index.bend));
    await page.click('[data-preset="index.straight"]');
    assert.deepEqual([await controlValue(page, 'index.bend'), await controlValue(page, 'index.hook')], [0, 0]);
    assert.match(await page.getAttribute('[data-preset="thumb.beside"]', 'title'), /as in open B/);
    assert.deepEqual(page.errors, []);
    await page.close();
  });

  test('the library picker: signer names grouped, T first, 16 in view, nothing sideways', async () => {
    const page = await openStudio(env.browser.context, env.studio.url);
    const entries = await page.evaluate(async () => (await (await fetch('/api/library')).json()).entries);
    const list = page.locator('#library-list');
    const names = await list.locator('button .name').allTextContents();
    const ids = await list.locator('button').evaluateAll(bs => bs.map(b => b.dataset.library));
    // The library's groups in order, letters, then numbers, then the other
    // shapes, their names as words.
    const groupOf = new Map(entries.map(e => [e.id, e.group]));
    const kind = id => ({ alphabet: 0, numbers: 1 }[groupOf.get(id)] ?? 2);
    for (let i = 1; i < ids.length; ++i) assert.ok(kind(ids[i - 1]) <= kind(ids[i]), `${names[i - 1]} before ${names[i]}`);
    assert.ok(names.filter((n, i) => kind(ids[i]) === 1).every(n => /^\d+$/.test(n)), 'numbers are numbers');
    assert.equal(names[0], 'A');
    assert.deepEqual(names.filter(n => n.includes('_')), [], 'no ids with underscores as names');
    if (entries.some(e => e.id === 'open_b')) {
      assert.ok(names.includes('open B'));
      assert.deepEqual(await list.locator('li.group').allTextContents(), ['Letters', 'Numbers', 'Other handshapes']);
    }
    // No horizontal scrollbar, no button beyond the list's right edge.
    const overflow = await list.evaluate(l => {
      const r = l.getBoundingClientRect();
      return { sideways: l.scrollWidth - l.clientWidth,
               beyond: [...l.querySelectorAll('button')].filter(b => b.getBoundingClientRect().right > r.right + 0.5).length };
    });
    assert.deepEqual(overflow, { sideways: 0, beyond: 0 });
    // At 1400x900 at least 16 entries are in view without scrolling.
    const inView = await list.evaluate(l => {
      const r = l.getBoundingClientRect();
      return [...l.querySelectorAll('button')].filter(b => {
        const x = b.getBoundingClientRect();
        return x.top >= r.top - 0.5 && x.bottom <= r.bottom + 0.5 && x.bottom <= window.innerHeight;
      }).length;
    });
    assert.ok(inView >= Math.min(16, entries.length + 1), `${inView} entries in view`);
    // The inventories' names on hover: B is ASL-LEX's closed_b and SLPAA's B1.
    if (entries.some(e => e.id === 'b'))
      assert.match(await page.getAttribute('[data-library="b"]', 'title'), /ASL-LEX closed_b · SLPAA B1/);
    // ... and Import, Export and Save are in view too, without scrolling.
    for (const sel of ['label.file', '#exchange-panel a', '#save'])
      assert.ok((await page.locator(sel).first().boundingBox()).y + 20 <= 900, `${sel} above the fold`);
    // "T" lists T first and leaves out entries that only mention a t.
    await page.fill('#library-search', 'T');
    const found = await list.locator('button').evaluateAll(bs => bs.map(b => b.dataset.library));
    if (entries.some(e => e.id === 't')) assert.equal(found[0], 't');
    assert.ok(found.length < 6, `"T" lists ${found.join(' ')}`);
    assert.equal(await list.locator('li.group').count(), 0, 'a search is one ranked list');
    // The ids are still searchable, exact first, and the signer's words too.
    if (entries.some(e => e.id === 'spread_open_e')) {
      await page.fill('#library-search', 'spread_open_e');
      assert.equal(await list.locator('button').first().getAttribute('data-library'), 'spread_open_e');
      await page.fill('#library-search', 'open');
      const open = await list.locator('button').evaluateAll(bs => bs.map(b => b.dataset.library));
      assert.ok(open.includes('open_b') && open.includes('spread_open_e'), open.join(' '));
      assert.ok(open.indexOf('open_b') < open.indexOf('spread_open_e'), 'a prefix before a later word');
    }
    assert.deepEqual(page.errors, []);
    await page.close();
  });

  test('moving a slider changes the hand; undo brings the same picture back', async () => {
    const page = await openStudio(env.browser.context, env.studio.url);
    const before = await shot(page);
    // Keyboard: focus the index finger's Bend slider and press End (its maximum).
    await page.focus('#ctl-index-bend');
    await page.keyboard.press('End');
    assert.equal(await controlValue(page, 'index.bend'), 210);
    const bent = await shot(page);
    const changed = await differingFraction(page, before, bent);
    assert.ok(changed > 0.005, `only ${(changed * 100).toFixed(2)}% of the view changed`);
    await page.keyboard.press('ArrowLeft');
    assert.equal(await controlValue(page, 'index.bend'), 209.5, 'arrow keys step the slider');
    await page.click('#undo');
    await page.click('#undo');
    assert.equal(await controlValue(page, 'index.bend'), 0);
    const back = await shot(page);
    assert.ok(await differingFraction(page, before, back) < 0.0005, 'undo restores the picture');
    await page.click('#redo');
    assert.equal(await controlValue(page, 'index.bend'), 210);
    // Typing a value out of range: the model clamps it and says so.
    await typeControl(page, 'thumb.ip', 200);
    await page.waitForFunction(() => document.getElementById('clamps').textContent.includes('thumb.ip'));
    assert.match(await page.textContent('#clamps'), /thumb\.ip 200° → 80°/);
    assert.deepEqual(page.errors, []);
    await page.close();
  });

  test('Ctrl+Z on a focused slider undoes at once; New sign closes the open sign', async () => {
    const page = await openStudio(env.browser.context, env.studio.url);
    await page.focus('#ctl-middle-bend');
    await page.keyboard.press('End');
    assert.equal(await controlValue(page, 'middle.bend'), 210);
    await page.keyboard.press('Control+z');  // the slider still has the focus
    assert.equal(await controlValue(page, 'middle.bend'), 0);
    await page.fill('#gloss', 'FIRST-SIGN');
    await page.click('#save');
    await page.waitForFunction(() => document.getElementById('status').textContent.startsWith('Saved FIRST-SIGN'));
    const first = (await page.textContent('#editing')).match(/#(\d+)/)[1];
    // Without New sign, Enter here would make SECOND-SIGN a revision of it.
    await page.click('#new-sign');
    assert.equal(await page.inputValue('#gloss'), '');
    assert.equal(await page.textContent('#editing'), 'A new sign');
    await page.fill('#gloss', 'SECOND-SIGN');
    await page.press('#gloss', 'Enter');
    await page.waitForFunction(() => document.getElementById('status').textContent.startsWith('Saved SECOND-SIGN'));
    assert.match(await page.textContent('#status'), /revision 1$/);
    const second = (await page.textContent('#editing')).match(/#(\d+)/)[1];
    assert.notEqual(second, first);
    assert.deepEqual(page.errors, []);
    await page.close();
  });

  test('leaving with unsaved changes asks first; with none it does not', async () => {
    const page = await openStudio(env.browser.context, env.studio.url);
    const unsaved = () => page.evaluate(async () => (await window.studio).unsaved());
    assert.equal(await unsaved(), false, 'the starting hand is nothing to lose');
    const question = new Promise(resolve => page.on('dialog', d => { resolve(d.type()); d.accept(); }));
    await typeControl(page, 'ring.bend', 45);
    assert.equal(await unsaved(), true);
    await page.close({ runBeforeUnload: true });
    assert.equal(await question, 'beforeunload');
  });

  test('the left hand is the mirror image, and camera presets move the view', async () => {
    const page = await openStudio(env.browser.context, env.studio.url);
    const right = await shot(page);
    await page.check('input[name=hand][value=left]');
    const left = await shot(page);
    assert.ok(await differingFraction(page, right, left) > 0.005);
    // The left skinned hand follows the mirrored pose, in a fist too.
    await page.click('button[data-library="a"]');
    const tips = await tipToSkinDistances(page);
    assert.ok(tips, 'the left skinned hand is shown');
    for (const d of tips) assert.ok(d < 6, `left fingertip ${d.toFixed(1)} mm from the skin`);
    await page.click('[data-view=side]');
    const side = await shot(page);
    assert.ok(await differingFraction(page, left, side) > 0.005);
    await page.close();
  });

  test('a picked handshape is framed: a fist fills the view as a flat hand does', async () => {
    const page = await openStudio(env.browser.context, env.studio.url);
    // The hand's share of the canvas: pixels that are not the background.
    const coverage = () => page.evaluate(async () => {
      await new Promise(r => requestAnimationFrame(() => requestAnimationFrame(r)));
      const c = document.querySelector('#canvas-holder canvas');
      const g = new OffscreenCanvas(c.width, c.height).getContext('2d');
      g.drawImage(c, 0, 0);
      const d = g.getImageData(0, 0, c.width, c.height).data;
      // The backdrop is a vertical gradient: compare each pixel with its
      // row's first, which the framed hand never reaches.
      let hand = 0, ys = 0;
      for (let i = 0; i < d.length; i += 4) {
        const row = Math.floor(i / 4 / c.width), b = 4 * row * c.width;
        if (Math.abs(d[i] - d[b]) + Math.abs(d[i + 1] - d[b + 1]) + Math.abs(d[i + 2] - d[b + 2]) > 30) { ++hand; ys += row; }
      }
      return { fraction: hand / (d.length / 4), centreY: ys / hand / c.height };
    });
    await page.fill('#library-search', 's');
    await page.click('[data-library="s"]');
    const fist = await coverage();
    await page.fill('#library-search', 'b');
    await page.click('[data-library="b"]');
    const flat = await coverage();
    // Without framing the fist sits low in the picture (its centre at about
    // 0.7 of the height); framed, it is near the middle and not small.
    assert.ok(fist.fraction > 0.55 * flat.fraction, `fist ${fist.fraction}, flat ${flat.fraction}`);
    assert.ok(Math.abs(fist.centreY - 0.5) < 0.12, `the fist's centre at ${fist.centreY} of the height`);
    // Moving a slider does not move the camera.
    const target = () => page.evaluate(() => window.studio.then(s => s.view.controls.target.toArray()));
    const before = await target();
    await typeControl(page, 'index.bend', 60);
    assert.deepEqual(await target(), before);
    assert.deepEqual(page.errors, []);
    await page.close();
  });

  test("the hand has the native renders' look: their backdrop, skin and nails, shown from the back", async () => {
    const page = await openStudio(env.browser.context, env.studio.url);
    await page.fill('#library-search', '5');
    await page.click('[data-library="5"]');
    const look = await page.evaluate(async () => (await window.studio).model.look);
    // The backdrop: the look's gradient, top row to bottom row.
    const corners = await page.evaluate(async () => {
      await new Promise(r => requestAnimationFrame(() => requestAnimationFrame(r)));
      const c = document.querySelector('#canvas-holder canvas');
      const g = new OffscreenCanvas(c.width, c.height).getContext('2d');
      g.drawImage(c, 0, 0);
      return [Array.from(g.getImageData(0, 0, 1, 1).data), Array.from(g.getImageData(0, c.height - 1, 1, 1).data)];
    });
    const near = (px, srgb) => px.slice(0, 3).every((v, i) => Math.abs(v - 255 * srgb[i]) <= 4);
    assert.ok(near(corners[0], look.background_top_srgb), `top ${corners[0]}`);
    assert.ok(near(corners[1], look.background_bottom_srgb), `bottom ${corners[1]}`);
    // The skinned hand carries the file's nail colours (COLOR_0).
    const nailVertices = await page.evaluate(async () => {
      const v = (await window.studio).view;
      const m = v.skinned.right.mesh;
      if (!m.material.vertexColors || !m.geometry.attributes.color) return 0;
      const c = m.geometry.attributes.color, skin = c.getX(0);
      let n = 0;
      for (let i = 0; i < c.count; ++i) if (Math.abs(c.getX(i) - skin) > 0.05 && c.getZ(i) > c.getZ(0) + 0.05) ++n;
      return n;
    });
    assert.ok(nailVertices > 100, `${nailVertices} nail-coloured vertices`);
    // The nails show from the back of the hand (My view), hardly from the
    // palm (Viewer's view): the picture with the nails painted over in skin
    // differs from the real one behind the hand, and much less in front.
    const paintNails = skinOnly => page.evaluate(async skinOnly => {
      const v = (await window.studio).view;
      const c = v.skinned.right.mesh.geometry.attributes.color;
      v.savedColors ??= c.array.slice();
      for (let i = 0; i < c.count; ++i)
        c.setXYZ(i, ...(skinOnly ? [v.savedColors[0], v.savedColors[1], v.savedColors[2]]
                                  : [v.savedColors[3 * i], v.savedColors[3 * i + 1], v.savedColors[3 * i + 2]]));
      c.needsUpdate = true;
      v.requestRender();
    }, skinOnly);
    const nailShare = async view => {
      await page.click(`[data-view=${view}]`);
      await paintNails(false);
      const withNails = await shot(page);
      await paintNails(true);
      const without = await shot(page);
      await paintNails(false);
      return differingFraction(page, withNails, without);
    };
    const back = await nailShare('own'), front = await nailShare('viewer');
    console.log(`nails: ${back} of the picture from the back, ${front} from the front`);
    assert.ok(back > 0.002, `nails cover ${back} of the picture from the back`);
    assert.ok(front < back / 3, `from the front ${front}, from the back ${back}`);
    assert.deepEqual(page.errors, []);
    await page.close();
  });

  test("My view sees the hand from behind as the signer does; the viewer's view from in front, mirrored", async () => {
    const page = await openStudio(env.browser.context, env.studio.url);
    await page.fill('#library-search', '5');
    await page.click('[data-library="5"]');
    // Where the thumb tip and the little fingertip fall on the screen, and
    // whether the camera is behind the palm (on the back's side).
    const seen = view => page.evaluate(async view => {
      const s = await window.studio;
      document.querySelector(`[data-view=${view}]`).click();
      const cam = s.view.camera;
      cam.updateMatrixWorld();
      const lm = s.model.pose(s.values, s.left).landmarks;
      const V = cam.position.constructor;
      const x = i => new V(lm[3 * i], lm[3 * i + 1], lm[3 * i + 2]).project(cam).x;
      return { thumbX: x(4), pinkyX: x(20), behindPalm: cam.position.x < 0 };
    }, view);
    for (const hand of ['right', 'left']) {
      await page.check(`input[name=hand][value=${hand}]`);
      const own = await seen('own'), viewer = await seen('viewer');
      assert.ok(own.behindPalm && !viewer.behindPalm, hand);
      // A right hand's thumb is on the viewer's right and on the signer's
      // own left (toward the body); a left hand's the other way round.
      const right = hand === 'right';
      assert.equal(viewer.thumbX > viewer.pinkyX, right, `${hand} hand, viewer's view`);
      assert.equal(own.thumbX < own.pinkyX, right, `${hand} hand, my view`);
    }
    assert.deepEqual(page.errors, []);
    await page.close();
  });

  test('picking a library handshape sets every control', async () => {
    const page = await openStudio(env.browser.context, env.studio.url);
    const start = await shot(page);
    await typeControl(page, 'middle.hook', 90);
    await page.click('#spread-all');
    assert.equal(await controlValue(page, 'pinky.spread'), 25);
    // Reset returns to the starting hand, open B.
    await page.click('#reset');
    assert.equal(await controlValue(page, 'middle.hook'), 0);
    assert.equal(await controlValue(page, 'pinky.spread'), -10);
    assert.ok(await differingFraction(page, start, await shot(page)) < 0.0005);
    await page.fill('#library-search', 'neut');
    await page.click('[data-library=neutral]');
    assert.equal(await controlValue(page, 'thumb.spread'), 10);
    assert.equal(await controlValue(page, 'pinky.spread'), 0);
    // Every library entry the build has is in the picker; picking one sets
    // the controls to its handshape.
    const entries = await page.evaluate(async () => (await (await fetch('/api/library')).json()).entries);
    await page.fill('#library-search', '');
    assert.equal(await page.locator('#library-list button').count(), entries.length + 1);
    if (entries.length) {
      const e = entries[entries.length - 1];
      await page.click(`[data-library="${e.id}"]`);
      for (const [digit, fields] of Object.entries(e.handshape))
        if (typeof fields === 'object' && digit !== 'orientation')
          for (const [k, v] of Object.entries(fields))
            assert.equal(await controlValue(page, `${digit}.${k}`), Math.round(v * 10) / 10, `${e.id} ${digit}.${k}`);
    }
    await page.close();
  });

  test('compare: a library entry or a revision drawn over the hand, what differs listed and taken in one click', async () => {
    const page = await openStudio(env.browser.context, env.studio.url);
    const plain = await shot(page);
    const entries = await page.evaluate(async () => (await (await fetch('/api/library')).json()).entries);
    const a = entries.find(e => (e.name || e.id).toLowerCase() === 'a');
    assert.ok(a, 'the library has A');
    const valuesOf = h => page.evaluate(h => window.studio.then(s => s.valuesOf(h)), h);
    const names = await page.evaluate(() => window.studio.then(s => s.controls.map(c => c.name)));
    const differing = (x, y) => names.filter((n, i) => Math.abs(x[i] - y[i]) >= 0.5);
    const current = () => page.evaluate(() => window.studio.then(s => s.values.slice()));
    const listed = () => page.$$eval('#compare-list li[data-compare]', lis => lis.map(l => l.dataset.compare));
    const ghost = () => page.evaluate(() => window.studio.then(s => s.view.ghostVisible()));
    const aValues = await valuesOf(a.handshape);

    // Open B against A: A is drawn over the hand, and exactly the controls
    // that differ are listed.
    assert.equal(await ghost(), false);
    await page.selectOption('#compare-with', a.id);
    assert.equal(await ghost(), true);
    assert.ok(await differingFraction(page, plain, await shot(page)) > 0.01, 'the compared hand shows');
    const expected = differing(await current(), aValues);
    assert.ok(expected.length >= 8, `open B and A differ in ${expected}`);
    assert.deepEqual(await listed(), expected);

    // One click takes a value over (and is undone like any edit).
    await page.locator('#compare-list li[data-compare="index.bend"]').getByRole('button', { name: 'Take' }).click();
    assert.equal(await controlValue(page, 'index.bend'), Math.round(aValues[names.indexOf('index.bend')] * 10) / 10);
    assert.deepEqual(await listed(), expected.filter(n => n !== 'index.bend'));
    await page.click('#undo');
    assert.equal(await controlValue(page, 'index.bend'), 0);
    assert.deepEqual(await listed(), expected);
    await page.click('#compare-take-all');
    assert.deepEqual(await listed(), []);
    assert.match(await page.textContent('#compare-summary'), /Every control is as in A/);
    assert.deepEqual(differing(await current(), aValues), []);

    // Stop: the compared hand is gone and the picture is the hand alone.
    await page.click('#undo');
    await page.click('#compare-stop');
    assert.equal(await ghost(), false);
    assert.ok(await differingFraction(page, plain, await shot(page)) < 0.0005);

    // A saved revision: save A as a sign, change the pinky, compare with r1.
    await page.selectOption('#compare-with', a.id);
    await page.click('#compare-take-all');
    await page.click('#compare-stop');
    await page.fill('#gloss', 'COMPARE-TEST');
    await page.click('#save');
    await page.waitForFunction(() => document.getElementById('status').textContent.startsWith('Saved'));
    await typeControl(page, 'pinky.bend', 0);
    await page.locator('#history li[data-revision="1"]').getByRole('button', { name: 'Compare' }).click();
    assert.equal(await ghost(), true);
    assert.deepEqual(await listed(), ['pinky.bend']);
    assert.match(await page.textContent('#compare-list'), /Pinky Fold.*0° here.*in r1/);
    assert.deepEqual(page.errors, []);
    await page.close();
  });

  test('spell: a word played on the hand, scrubbed, its letter marked, a frame taken into the editor', async () => {
    const page = await openStudio(env.browser.context, env.studio.url);
    const entries = await page.evaluate(async () => (await (await fetch('/api/library')).json()).entries);
    const lib = id => entries.find(e => e.id === id).handshape;
    const before = await page.evaluate(() => window.studio.then(s => s.values.slice()));
    const spelling = () => page.evaluate(() => window.studio.then(s => s.spelling &&
      { frame: s.spelling.frame, frames: s.spelling.frames.length, fps: s.spelling.fps, playing: s.spelling.playing,
        letters: s.spelling.letters, letter: s.spelling.letter }));

    // A character the library cannot spell is named, and nothing plays.
    await page.fill('#spell-text', 'a#');
    await page.click('#spell-play');
    await page.waitForFunction(() => document.getElementById('status').textContent.startsWith('Cannot spell'));
    assert.match(await page.textContent('#status'), /'#' at position 2/);
    assert.equal(await spelling(), null);

    // "lab" at 4 letters/s plays to its end and stops there (no loop).
    await page.fill('#spell-text', 'lab');
    const plain = await shot(page);
    await page.click('#spell-play');
    // (waitForFunction needs a plain value, not the window.studio promise)
    await page.evaluate(async () => { window.studioNow = await window.studio; });
    await page.waitForFunction(() => {
      const sp = window.studioNow.spelling;
      return sp && !sp.playing && sp.frame === sp.frames.length - 1;
    }, null, { timeout: 20000 });
    const s = await spelling();
    assert.equal(s.fps, 60);
    assert.deepEqual(s.letters.map(l => l.character), ['l', 'a', 'b']);
    assert.ok(s.frames > 0.6 * 60, `${s.frames} frames for three letters at 4/s`);
    assert.equal(await page.textContent('#spell-letters span.now'), 'b');
    assert.equal(await page.textContent('#spell-play'), 'Play');
    // The last frame shows B, not the editor's open B: the picture changed,
    // the editor's controls did not.
    assert.ok(await differingFraction(page, plain, await shot(page)) > 0.005);
    assert.deepEqual(await page.evaluate(() => window.studio.then(s => s.values.slice())), before);

    // Scrub to the middle of A's hold: A is marked, and Edit this frame puts
    // A's hand in the editor (one undo step).
    const a = s.letters[1];
    const mid = Math.round(((a.hold_start + a.hold_end) / 2) * s.fps);
    await page.locator('#spell-scrub').fill(String(mid));
    assert.equal((await spelling()).frame, mid);
    assert.equal(await page.textContent('#spell-letters span.now'), 'a');
    await page.click('#spell-edit');
    for (const [digit, fields] of Object.entries(lib('a')))
      if (typeof fields === 'object' && digit !== 'orientation')
        for (const [k, v] of Object.entries(fields))
          assert.ok(Math.abs(await controlValue(page, `${digit}.${k}`) - v) <= 0.1, `${digit}.${k}`);
    await page.click('#undo');
    assert.deepEqual(await page.evaluate(() => window.studio.then(s => s.values.slice())), before);

    // Loop keeps playing past the end; Pause stops it.
    await page.check('#spell-loop');
    await page.click('#spell-play');
    await page.waitForTimeout(Math.ceil((s.frames / s.fps) * 1000) + 500);
    assert.equal((await spelling()).playing, true);
    await page.click('#spell-play');
    assert.equal((await spelling()).playing, false);
    // The only error is the browser's note of the refused "a#" (400).
    assert.deepEqual(page.errors.filter(e => !/status of 400/.test(e)), []);
    assert.equal(page.errors.length, 1);
    await page.close();
  });

  test('save a sign, reload, find it, restore an older revision, restart and find it', async () => {
    let page = await openStudio(env.browser.context, env.studio.url);
    for (const [name, value] of Object.entries(M_SHAPE)) await typeControl(page, name, value);
    await page.fill('#gloss', 'M-TEST');
    await page.fill('#notes', 'fingerspelled M');
    await page.fill('#transcriber', 'browser test');
    await page.click('#save');
    await page.waitForFunction(() => document.getElementById('status').textContent.startsWith('Saved'));
    assert.match(await page.textContent('#status'), /Saved M-TEST, revision 1/);
    const signId = (await page.textContent('#editing')).match(/#(\d+)/)[1];

    // Reload: the page starts on open B; find the sign by gloss and open it.
    await page.reload();
    page = await openStudio(env.browser.context, env.studio.url);
    assert.equal(await controlValue(page, 'index.bend'), 0);
    await page.fill('#sign-search', 'm-te');
    await page.locator('#sign-results li', { hasText: 'M-TEST' }).getByRole('button', { name: 'Open' }).click();
    await page.waitForFunction(() => document.getElementById('status').textContent === 'Opened M-TEST');
    for (const [name, value] of Object.entries(M_SHAPE)) assert.equal(await controlValue(page, name), value, name);
    assert.equal(await page.inputValue('#notes'), 'fingerspelled M');

    // A second revision with the pinky open, then restore the first.
    await typeControl(page, 'pinky.bend', 0);
    await typeControl(page, 'pinky.hook', 0);
    await page.click('#save');
    await page.waitForFunction(() => document.getElementById('status').textContent.includes('revision 2'));
    await page.locator('#history li[data-revision="1"]').getByRole('button', { name: 'Restore' }).click();
    await page.waitForFunction(() => document.getElementById('status').textContent.startsWith('Restored revision 1'));
    assert.equal(await controlValue(page, 'pinky.bend'), 150);
    assert.match(await page.textContent('#history li[data-revision="3"]'), /restores r1/);
    assert.equal(await page.locator('#history li').count(), 3);

    // Find it by its handshape too: the nearest sign is itself, 0 mm away.
    // (The list still holds the gloss search's results until these arrive.)
    await page.click('#find-by-shape');
    await page.waitForFunction(() => / mm/.test(document.querySelector('#sign-results li[data-sign]')?.textContent ?? ''));
    assert.match(await page.textContent('#sign-results li:first-child'), /M-TEST.*0\.0 mm/);
    // Only the user's signs: the seeded library entries are left out, however
    // near (the library's M is), until asked for, and then marked.
    assert.equal(await page.locator('#sign-results li[data-seed]').count(), 0);
    // (the user's: FIRST-SIGN and SECOND-SIGN of an earlier test, and M-TEST)
    const own = await page.locator('#sign-results li[data-sign]').count();
    assert.ok(own >= 1 && own < 10, `${own} signs of the user`);
    await page.check('#include-library');
    await page.waitForFunction(() => document.querySelectorAll('#sign-results li[data-seed]').length > 0);
    assert.equal(await page.locator('#sign-results li[data-sign]').count(), 10);
    assert.match(await page.textContent('#sign-results li[data-seed]'), /library/);
    assert.match(await page.textContent('#sign-results li:first-child'), /M-TEST/);
    await page.uncheck('#include-library');
    await page.waitForFunction(n => document.querySelectorAll('#sign-results li[data-sign]').length === n, own);
    assert.deepEqual(page.errors, []);
    await page.close();

    // Export the lexicon as CSV and import it back through the page: every
    // sign (the seeded library ones and M-TEST with its three revisions) is
    // already there, so nothing is imported and the duplicates are listed.
    page = await openStudio(env.browser.context, env.studio.url);
    const count = async () => page.evaluate(async () => (await (await fetch('/api/health')).json()).signs);
    const before = await count();
    const revisions = await page.evaluate(async () =>
      (await (await fetch('/api/export?format=json')).json()).signs.reduce((n, s) => n + s.revisions.length, 0));
    const csv = await page.evaluate(async () => (await fetch('/api/export?format=csv')).text());
    assert.match(csv, /^sign,revision,created_at/);
    await page.setInputFiles('#import-file', { name: 'lexicon.csv', mimeType: 'text/csv', buffer: Buffer.from(csv) });
    await page.waitForFunction(() => document.getElementById('import-report').textContent.includes('already in the lexicon'));
    assert.match(await page.textContent('#import-report'), new RegExp(`${before} of the file's signs are already in the lexicon`));
    assert.match(await page.textContent('#import-report'), /gloss 'M-TEST'/);
    assert.equal((await page.textContent('#import-report')).split("gloss 'M-TEST'").length - 1, 1);
    assert.equal(await count(), before);
    assert.ok(revisions > before);
    await page.setInputFiles('#import-file', { name: 'bad.csv', mimeType: 'text/csv',
                                               buffer: Buffer.from('sign,revision,glos\n') });
    await page.waitForFunction(() => document.getElementById('import-report').textContent.includes("unknown column 'glos'"));
    const report = await page.textContent('#import-report');
    assert.match(await page.textContent('#import-report .warn'), /^nothing was imported: 4 problems$/);
    assert.equal(report.split("unknown column 'glos'").length - 1, 1, `the problem said once: ${report}`);
    await page.close();

    // Restart the studio on the same lexicon file: the sign is still there.
    await env.studio.stop();
    env.studio = await startStudio(CLI, { db: env.studio.db, dir: env.studio.dir });
    page = await openStudio(env.browser.context, env.studio.url);
    await page.fill('#sign-search', 'M-TEST');
    await page.waitForFunction(() => document.querySelectorAll('#sign-results li[data-sign]').length === 1);
    await page.locator(`#sign-results li[data-sign="${signId}"]`).getByRole('button', { name: 'Open' }).click();
    await page.waitForFunction(() => document.getElementById('status').textContent === 'Opened M-TEST');
    assert.equal(await controlValue(page, 'pinky.bend'), 150);
    assert.match(await page.textContent('#editing'), /revision 3/);
    await page.close();
  });
});
