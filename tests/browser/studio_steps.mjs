// How many control changes a transcriber needs in the studio to reach a
// handshape (docs/studio.md, "Fewer steps"): from the starting hand (open B),
// and from the library entry the page names as nearest, for every library
// handshape and for 20 handshapes that are not in the library (HamNoSys forms
// no library entry has, built by `handshape from-notation`).
//
// A step is one thing a transcriber does: set one control (a slider or a
// number field), press a one-click preset (presets.js), press "Spread all",
// or pick a library entry. The count is the fewest steps, found exactly: the
// digits are independent once "Spread all" is decided (pressed 0, 1 or 2
// times), a digit's best is its preset or none followed by setting what
// still differs, and two presets on one digit never beat one (the second
// sets every control the first did).
//
//   node tests/browser/studio_steps.mjs CLI                  print the table
//   node tests/browser/studio_steps.mjs CLI --update FILE    rewrite it in FILE
//   node tests/browser/studio_steps.mjs CLI --check FILE     exit 1 if FILE's differs
import { execFileSync } from 'node:child_process';
import fs from 'node:fs';

import {
  FAN, FINGER_PRESET_CONTROLS, SAME_DEG, START_SHAPE, THUMB_PRESET_CONTROLS, presetsFrom,
} from '../../apps/studio-web/presets.js';
import { startStudio } from './browser.mjs';

// Forms HamNoSys writes (docs/notation.md, "What HamNoSys allows here") that
// no library entry is written as; each a valid hand from `from-notation`.
// Chosen to span the base forms, thumb modifiers and finger shapes.
export const NON_LIBRARY_FORMS = [
  'hamfist hamthumbopenmod',
  'hamflathand hamfingerhookmod',
  'hamflathand hamthumboutmod hamfingerbendmod',
  'hamflathand hamthumbopenmod',
  'hamflathand hamdoublehooked',
  'hamfinger2 hamthumbopenmod hamfingerbendmod',
  'hamfinger23 hamthumboutmod hamfingerhookmod',
  'hamfinger2 hamthumbopenmod',
  'hamfinger2 hamdoublehooked',
  'hamfinger23 hamfingerbendmod',
  'hamfinger23 hamthumbopenmod',
  'hamfinger23 hamdoublehooked',
  'hamfinger23spread hamdoublebent',
  'hamfinger23spread hamthumbopenmod',
  'hamfinger2345 hamfingerhookmod',
  'hamfinger2345 hamthumbopenmod hamfingerbendmod',
  'hamfinger2345 hamdoublehooked',
  'hamfinger2345 hamthumboutmod hamdoublehooked',
  'hamfinger23spread hamthumbopenmod hamfingerhookmod',
  'hamfinger23spread hamdoublehooked',
];

// A control "reached" within this (degrees): exactly (the sliders' step) and
// near enough for a transcription, where a joint class does not change
// (docs/handshapes.md: the classes are tens of degrees wide).
const TOLERANCES = [SAME_DEG, 5];

const DIGITS = ['thumb', 'index', 'middle', 'ring', 'pinky'];
const FINGERS = DIGITS.slice(1);
const keysOf = d => (d === 'thumb' ? THUMB_PRESET_CONTROLS : ['spread', ...FINGER_PRESET_CONTROLS]);
function valueOf(h, d, k) {
  const v = h[d]?.[k];
  if (typeof v !== 'number') throw new Error(`a handshape without ${d}.${k}: ${JSON.stringify(h)}`);
  return v;
}

// Steps to take digit d from `from` to `to`: set what differs, or a preset
// first and then what still differs.
function digitSteps(d, from, to, presets, tol) {
  const differing = src => keysOf(d).filter(k => Math.abs(src(k) - valueOf(to, d, k)) >= tol).length;
  let best = differing(k => valueOf(from, d, k));
  for (const values of Object.values(d === 'thumb' ? presets.thumb : presets.finger))
    best = Math.min(best, 1 + differing(k => (k in values ? values[k] : valueOf(from, d, k))));
  return best;
}

// "Spread all" fans the fingers (FAN) unless they are fanned, then sets every
// spread to 0: pressed 0, 1 or 2 times.
function spreadAllOptions(from) {
  const fanned = FINGERS.every(f => valueOf(from, f, 'spread') === FAN[f]);
  const withSpreads = s => {
    const h = structuredClone(from);
    for (const f of FINGERS) (h[f] ??= {}).spread = s[f];
    return h;
  };
  const zero = Object.fromEntries(FINGERS.map(f => [f, 0]));
  return [[0, from], [1, withSpreads(fanned ? zero : FAN)], [2, withSpreads(fanned ? FAN : zero)]];
}

export function steps(from, to, presets, tol) {
  let best = Infinity;
  for (const [presses, h] of spreadAllOptions(from))
    best = Math.min(best, presses + DIGITS.reduce((n, d) => n + digitSteps(d, h, to, presets, tol), 0));
  return best;
}

// Without presets or Spread all: one step per control that differs.
export function plainSteps(from, to, tol) {
  return DIGITS.reduce((n, d) => n + keysOf(d).filter(k => Math.abs(valueOf(from, d, k) - valueOf(to, d, k)) >= tol).length, 0);
}

// The studio closes a keep-alive connection after 2 s idle (docs/studio.md,
// "Limits"); on a loaded machine Node's fetch can reuse a pooled connection
// just as the server closes it ("other side closed"). These requests only
// compute (no write), so such a request is sent once more on a new
// connection; any other failure is an error.
async function post(url, body, retried = false) {
  let r;
  try {
    r = await fetch(url, { method: 'POST', headers: { 'content-type': 'application/json' }, body: JSON.stringify(body) });
  } catch (e) {
    if (!retried && e.cause && e.cause.code === 'UND_ERR_SOCKET') return post(url, body, true);
    throw e;
  }
  if (!r.ok) throw new Error(`${url}: ${r.status} ${await r.text()}`);
  return r.json();
}

async function measure(cli) {
  const studio = await startStudio(cli);
  try {
    const { entries } = await (await fetch(`${studio.url}api/library`)).json();
    const presets = presetsFrom(entries);
    const byId = new Map(entries.map(e => [e.id, e]));
    const start = byId.get(START_SHAPE).handshape;
    const rows = [];
    const nameOf = e => (e.name || e.id);
    const row = async (label, target, exclude) => {
      // The entry the page names first under "Nearest library handshape"
      // (POST /api/pose), not the target itself.
      const near = (await post(`${studio.url}api/pose`, target)).nearest_library.find(n => n.id !== exclude);
      const nearest = byId.get(near.id).handshape;
      rows.push({
        label, nearest: `${nameOf(near)} (${near.distance_mm.toFixed(1)} mm)`,
        plain: plainSteps(start, target, SAME_DEG),
        fromStart: TOLERANCES.map(t => steps(start, target, presets, t)),
        fromNearest: TOLERANCES.map(t => 1 + steps(nearest, target, presets, t)),
      });
    };
    for (const e of entries) await row(nameOf(e), e.handshape, e.id);
    // The forms are not the library's: none is how a library entry is written.
    const written = new Set(JSON.parse(execFileSync(cli, ['notate', '--all', '--compact'], { encoding: 'utf8' }))
      .map(n => n.hamnosys.symbols.join(' ')));
    for (const form of NON_LIBRARY_FORMS) {
      if (written.has(form)) throw new Error(`'${form}' is a library entry's notation`);
      const h = JSON.parse(execFileSync(cli, ['from-notation', form], { encoding: 'utf8', stdio: ['ignore', 'pipe', 'ignore'] }));
      await row(`\`${form}\``, h, null);
    }
    return rows;
  } finally {
    await studio.stop();
    fs.rmSync(studio.dir, { recursive: true, force: true });
  }
}

const median = xs => { const s = xs.slice().sort((a, b) => a - b); return s[Math.floor((s.length - 1) / 2)]; };

function markdown(rows, libraryCount) {
  const lines = [];
  const summary = (name, rs) => {
    const col = f => rs.map(f);
    lines.push(`| ${name} (${rs.length}) | ${median(col(r => r.plain))} | ${median(col(r => r.fromStart[0]))} | ` +
      `${median(col(r => r.fromStart[1]))} | ${median(col(r => r.fromNearest[0]))} | ${median(col(r => r.fromNearest[1]))} | ` +
      `${Math.max(...col(r => r.fromStart[0]))} |`);
  };
  lines.push('| handshapes | median, controls only | median from open B | within 5° | median from the nearest entry | within 5° | most from open B |');
  lines.push('|---|---|---|---|---|---|---|');
  summary('library', rows.slice(0, libraryCount));
  summary('not in the library', rows.slice(libraryCount));
  lines.push('');
  lines.push('| handshape | nearest other library entry | controls only | from open B | within 5° | from the nearest | within 5° |');
  lines.push('|---|---|---|---|---|---|---|');
  for (const r of rows)
    lines.push(`| ${r.label} | ${r.nearest} | ${r.plain} | ${r.fromStart[0]} | ${r.fromStart[1]} | ${r.fromNearest[0]} | ${r.fromNearest[1]} |`);
  return lines.join('\n');
}

const BEGIN = '<!-- studio_steps: begin (node tests/browser/studio_steps.mjs CLI --update docs/studio.md) -->';
const END = '<!-- studio_steps: end -->';

if (import.meta.url === `file://${process.argv[1]}`) {
  const [cli, mode, file] = process.argv.slice(2);
  if (!cli) { console.error('usage: node studio_steps.mjs CLI [--update FILE | --check FILE]'); process.exit(2); }
  const rows = await measure(cli);
  const libraryCount = rows.length - NON_LIBRARY_FORMS.length;
  const table = markdown(rows, libraryCount);
  if (!mode) { console.log(table); process.exit(0); }
  const text = fs.readFileSync(file, 'utf8');
  const a = text.indexOf(BEGIN), b = text.indexOf(END);
  if (a < 0 || b < a) { console.error(`${file}: no ${BEGIN} ... ${END} block`); process.exit(1); }
  const updated = text.slice(0, a + BEGIN.length) + '\n' + table + '\n' + text.slice(b);
  if (mode === '--check') {
    if (updated !== text) { console.error(`${file}: the step counts are out of date; run with --update`); process.exit(1); }
    console.log(`${file}: step counts current (${rows.length} handshapes)`);
  } else if (mode === '--update') {
    const tmp = `${file}.tmp`;
    fs.writeFileSync(tmp, updated);
    fs.renameSync(tmp, file);  // atomic: the file is old or new, never half-written
    console.log(`updated ${file}`);
  } else { console.error(`unknown option ${mode}`); process.exit(2); }
}
