// The round trip of fingerspelling through MediaPipe (docs/animation.md,
// "Round trip through MediaPipe"): for each word, `handshape spell WORD`;
// each letter's pose at the middle of its hold rendered in the signer's view
// (`handshape render --sequence`); MediaPipe Hands (npm @mediapipe/hands,
// offline, headless Chromium, as tests/mediapipe/check_mediapipe.mjs) on each
// image; its world landmarks written as MediaPipe results and fitted
// (`handshape fit --hand right`, bone directions, docs/fitting.md); each
// frame's nearest handshape compared with the spelled letter.
//
//   node tests/mediapipe/spell_round_trip.mjs --cli build/release/apps/handshape/handshape \
//        --out build/release/round_trip [--words subset|all|N|w1,w2] [--report docs/animation.md]
//
// --words: `subset` (default) the first kSubsetWords of words.txt, the test's
// run; `all` the whole list; a number, the first N; or a comma list.
// --reuse 1: read MediaPipe's results of an earlier run from --out instead of
// running it again, for the words whose mid-hold poses have not changed (to
// redo the fit and the report after a change of the fitter).
//
// A letter is counted as
//   detected   MediaPipe found a hand in its image;
//   exact      the fit's nearest handshape is the letter's own library entry;
//   partner    the nearest is another entry with the same handshape (the
//              fitter ranks distinct handshapes only, docs/fitting.md,
//              "Nearest handshape": H reads as U, J as I, Z as 1, P as K ...),
//              which a static frame without orientation and movement cannot
//              tell apart; not an error of the handshape, and reported apart;
//   wrong      any other nearest (the confusion is listed), or a frame the
//              fitter could not fit.
// recovered = exact + partner, as a share of all spelled letters.
//
// The test fails (exit 1) when the recovered share of all letters falls
// below kFloorRecoveredShare, or when a letter is confused with a handshape
// not in kKnownConfusions (which may only shrink), so that a regression of
// the renders, of MediaPipe's input or of the fitter shows.
//
// Network: files are served on 127.0.0.1 only and every other request is
// aborted; Chromium runs with background networking off.

import { execFile, execFileSync } from 'node:child_process';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { promisify } from 'node:util';

import { mediaPipePage, mediaPipeVersion, openMediaPipePage, parseCheckArgs, serveMediaPipe } from './mediapipe_page.mjs';

const execFileAsync = promisify(execFile);

const here = path.dirname(fileURLToPath(import.meta.url));

// The test's run: the first words of words.txt (the pangram, 26 letters in
// 32), about two minutes on a 2-core machine (124 s, docs/animation.md).
const kSubsetWords = 8;
// Floor of the test: just under what the subset reaches (docs/animation.md,
// "Round trip through MediaPipe"), less a margin for MediaPipe's flips near
// its detection threshold.
// The subset recovers 11 of 32 (34.4%); the floor allows two fewer.
const kFloorRecoveredShare = 0.28;
// Confusions seen on the full run of 100 words (docs/animation.md; the
// subset's are among them): "spelled>read", the fitter's nearest library
// id, "-" = not detected or not fitted. A confusion not listed fails the
// test; the list may only shrink.
const kKnownConfusions = [
  '0>-', '1>folded_d', '1>k', 'a>-', 'a>o', 'a>spread_c', 'b>-', 'c>open_b', 'd>-', 'd>8',
  'd>o', 'e>-', 'e>4', 'e>b', 'e>g', 'g>o', 'g>t', 'h>-', 'h>k', 'k>folded_d', 'l>-',
  'm>-', 'm>o', 'm>open_b', 'm>r', 'n>4', 'n>o', 'o>-', 'o>bent_v', 'o>curved_h', 'o>d',
  'o>k', 'o>spread_open_e', 'p>-', 'p>n', 'q>t', 'r>-', 'r>folded_d', 's>-', 's>e',
  't>closed_x', 't>e', 'u>-', 'u>v', 'w>4', 'w>6', 'x>1', 'x>folded_d', 'x>k', 'y>-',
  'z>folded_d', 'z>k', 'z>o',
];

function parseArgs(argv) {
  return parseCheckArgs(argv, { words: 'subset', reuse: '', list: path.join(here, 'words.txt') });
}

function readWords(args) {
  const all = fs.readFileSync(args.list, 'utf8').split('\n')
    .map((l) => l.replace(/#.*/, '').trim()).filter((l) => l.length > 0);
  if (args.words === 'all') return all;
  if (args.words === 'subset') return all.slice(0, kSubsetWords);
  if (/^\d+$/.test(args.words)) return all.slice(0, Number(args.words));
  return args.words.split(',').map((w) => w.trim()).filter((w) => w);
}

// The library: each id's controls, and the classes of ids that share a
// handshape (same thumb and finger controls; orientation and movement left
// out), as the fitter's "distinct handshapes" (docs/fitting.md).
function loadLibrary(cli) {
  const list = JSON.parse(execFileSync(cli, ['list', '--json'], { encoding: 'utf8' }));
  // A handshape's controls as a string, key order normalised; a movement
  // letter (J, Z: `show` prints its sequence) by its first key's handshape.
  const keyOf = (s) => {
    const h = s.format === 'handshape-sequence/1' ? s.keys[0].handshape : s;
    return JSON.stringify(['thumb', 'index', 'middle', 'ring', 'pinky'].map((d) =>
      Object.entries(h[d] ?? {}).sort(([a], [b]) => (a < b ? -1 : 1))));
  };
  const classOf = new Map();
  const byKey = new Map();
  const idOfName = new Map();  // the fit names candidates by their "name" (U, flat B)
  for (const entry of list) {
    const s = JSON.parse(execFileSync(cli, ['show', entry.id], { encoding: 'utf8', stdio: ['ignore', 'pipe', 'ignore'] }));
    if (s.name && !idOfName.has(s.name)) idOfName.set(s.name, entry.id);
    const key = keyOf(s);
    if (!byKey.has(key)) byKey.set(key, []);
    byKey.get(key).push(entry.id);
    classOf.set(entry.id, key);
  }
  return { classOf, byKey, keyOf, idOfName, members: (id) => byKey.get(classOf.get(id)) ?? [id] };
}

// The library id a spelled character stands for (docs/animation.md: letters
// by name, digits as the numbers file declares them: 0 is O's handshape, 2
// is V's, 9 is F's): its own entry if the library has one, else the entry
// with the same handshape.
function letterId(cli, lib, ch, cache) {
  if (cache.has(ch)) return cache.get(ch);
  let id = ch;
  if (!lib.classOf.has(ch)) {
    const s = JSON.parse(execFileSync(cli, ['show', ch], { encoding: 'utf8', stdio: ['ignore', 'pipe', 'ignore'] }));
    id = lib.byKey.get(lib.keyOf(s))?.[0] ?? ch;
  }
  cache.set(ch, id);
  return id;
}

// The keys of each spelled letter, from the sequence: a held letter is two
// equal named keys ("letter:x", "number:d"); J and Z are runs of inline keys
// that carry the handshape's name (I's, 1's) and their movement's
// orientations; unnamed inline keys are the planner's waypoints.
function letterKeys(seq, word) {
  const keys = seq.keys;
  const out = [];
  let k = 0;
  const named = (key) => typeof key.handshape === 'string' ? key.handshape
    : (key.handshape.name ? `inline:${key.handshape.name}` : null);
  for (const ch of word) {
    while (k < keys.length && named(keys[k]) === null) ++k;
    if (k >= keys.length) throw new Error(`${word}: no keys left for '${ch}'`);
    const first = k, name = named(keys[k]);
    if (name.startsWith('inline:')) {
      while (k < keys.length && named(keys[k]) === name) ++k;
    } else {
      k += 2;  // a hold: two equal keys
      if (k > keys.length || named(keys[k - 1]) !== name)
        throw new Error(`${word}: '${ch}' is not held by two equal keys at ${keys[first].time} s`);
    }
    out.push({ ch, keys: keys.slice(first, k), name });
  }
  while (k < keys.length && named(keys[k]) === null) ++k;
  if (k !== keys.length) throw new Error(`${word}: keys left over after the last letter`);
  return out;
}

// The key at the middle of a letter: for a hold, the hold itself (exact and
// still between its two keys, docs/animation.md, "Timing"); for J and Z, the
// movement key nearest the middle of the movement (the spline passes through
// its keys, so that key is the sequence's pose at its time).
function midKey(letter) {
  const ks = letter.keys;
  const t0 = ks[0].time, t1 = ks[ks.length - 1].time, mid = 0.5 * (t0 + t1);
  let best = ks[0];
  for (const key of ks) if (Math.abs(key.time - mid) < Math.abs(best.time - mid)) best = key;
  return { key: best, t: ks.length === 2 && !letter.name.startsWith('inline:') ? mid : best.time };
}

const kPage = mediaPipePage('spell round trip', `
// An empty frame: MediaPipe loses any hand it tracks and runs its palm
// detector on the next image (check_mediapipe.mjs: cheaper than
// hands.reset(), which rebuilds the graph).
async function reset() { await sendAndWait(blank()); }
// The next image of the video, returned as a legacy MediaPipe Hands result
// that the fitter reads (docs/file_formats.md, "Landmarks").
async function detect(url) {
  const img = new Image();
  img.src = url;
  await img.decode();
  const r = await sendAndWait(img);
  const pts = (l) => l.map((p) => ({ x: p.x, y: p.y, z: p.z }));
  return { multiHandLandmarks: (r.multiHandLandmarks ?? []).map(pts),
           multiHandWorldLandmarks: (r.multiHandWorldLandmarks ?? []).map(pts),
           multiHandedness: (r.multiHandedness ?? []).map((h) => ({ index: h.index, score: h.score, label: h.label })) };
}
`);

// A word's images at /img/WORD/FILE.
function serve(imagesDir) {
  return serveMediaPipe(kPage, (url) => {
    const m = url.match(/^\/img\/([^/]+)\/([^/]+)$/);
    return m ? path.join(imagesDir, path.basename(m[1]), path.basename(m[2])) : null;
  });
}

function writeAtomic(file, text) {
  const tmp = `${file}.tmp`;
  fs.writeFileSync(tmp, text);
  fs.renameSync(tmp, file);
}

function formatReport(perLetter, totals, meta) {
  const lines = [];
  lines.push('| letter | spelled | detected | exact | partner (read as) | wrong (read as) | in the 3 nearest |');
  lines.push('|---|---|---|---|---|---|---|');
  const fmt = (m) => [...m.entries()].sort((a, b) => b[1] - a[1]).map(([k, n]) => `${k} ${n}`).join(', ');
  for (const [ch, r] of [...perLetter.entries()].sort()) {
    const partner = r.partner ? `${r.partner} (${fmt(r.partnerAs)})` : '0';
    const wrong = r.wrong ? `${r.wrong} (${fmt(r.wrongAs)})` : '0';
    lines.push(`| ${ch.toUpperCase()} | ${r.spelled} | ${r.detected} | ${r.exact} | ${partner} | ${wrong} | ${r.top3} |`);
  }
  lines.push('');
  const pct = (n) => `${(100 * n / totals.spelled).toFixed(1)}%`;
  lines.push(`${meta.words} words, ${totals.spelled} letters: MediaPipe detected ${totals.detected} (${pct(totals.detected)}); ` +
             `recovered ${totals.exact + totals.partner} (${pct(totals.exact + totals.partner)}): ` +
             `${totals.exact} exactly (${pct(totals.exact)}), ${totals.partner} as a same-handshape partner; ` +
             `${totals.wrong} wrong, of which ${totals.undetected} not detected and ${totals.unfitted} detected but not fitted. ` +
             `Of the detected letters, ${totals.detected ? (100 * (totals.exact + totals.partner) / totals.detected).toFixed(1) : '-'}% recovered. ` +
             `The letter (or a partner) is among the fit's 3 nearest handshapes for ${totals.top3} (${pct(totals.top3)}).`);
  lines.push('');
  lines.push(`Words from tests/mediapipe/words.txt (${meta.wordsArg}); images ${meta.size}x${meta.size}, signer's view; ` +
             `MediaPipe Hands ${meta.mediapipe} (modelComplexity 1; a word is one video, an empty frame before it) in ${meta.browser}; ` +
             `${meta.machine}; ${meta.seconds.toFixed(0)} s in all.`);
  return lines.join('\n');
}

// Spell a word and render its letters' mid-hold poses: a sequence of those
// keys one second apart, rendered at 1 fps, so frame i is letter i's key
// exactly. Asynchronous, so that the next word renders while MediaPipe reads
// this one.
async function renderWord(args, word) {
  const dir = path.join(args.out, word);
  fs.mkdirSync(dir, { recursive: true });
  const seqFile = path.join(dir, 'spelled.json');
  await execFileAsync(args.cli, ['spell', word, '-o', seqFile]);
  const seq = JSON.parse(fs.readFileSync(seqFile, 'utf8'));
  const letters = letterKeys(seq, word.toLowerCase());
  const mids = letters.map(midKey);
  const stills = { format: 'handshape-sequence/1', name: `${word} mid-holds`, hand: seq.hand,
                   interpolation: seq.interpolation,
                   keys: mids.map((m, i) => ({ time: i, handshape: m.key.handshape })) };
  const stillsFile = path.join(dir, 'mid_holds.json');
  // --reuse: MediaPipe's results of an earlier run, read again (the fit and
  // the tally are redone), when they are there for this word's mid-holds.
  if (args.reuse && fs.existsSync(path.join(dir, 'mediapipe.json')) && fs.existsSync(stillsFile) &&
      fs.readFileSync(stillsFile, 'utf8') === JSON.stringify(stills))
    return { word, dir, letters, mids, reused: true };
  writeAtomic(stillsFile, JSON.stringify(stills));
  for (const f of fs.readdirSync(dir)) if (/^frame_\d+\.png$/.test(f)) fs.rmSync(path.join(dir, f));
  await execFileAsync(args.cli, ['render', '--sequence', stillsFile, '--fps', '1', '--no-caption',
                                 '--size', String(args.size), '-o', dir]);
  const frames = fs.readdirSync(dir).filter((f) => /^frame_\d+\.png$/.test(f)).sort();
  if (frames.length < letters.length)
    throw new Error(`${word}: rendered ${frames.length} frames for ${letters.length} letters`);
  return { word, dir, letters, mids, frames: frames.slice(0, letters.length) };
}

async function main() {
  const args = parseArgs(process.argv);
  fs.mkdirSync(args.out, { recursive: true });
  const started = Date.now();
  const words = readWords(args);
  if (words.length === 0) throw new Error('no words to spell');
  const lib = loadLibrary(args.cli);
  const idCache = new Map();
  const mpVersion = mediaPipeVersion();
  const cpu = os.cpus()[0]?.model ?? 'unknown CPU';

  // Rendering runs one word ahead of MediaPipe.
  const rendered = [];
  let chain = Promise.resolve();
  for (const w of words) {
    chain = chain.then(() => renderWord(args, w));
    rendered.push(chain);
    chain = chain.catch(() => {});
  }

  const perLetter = new Map();
  const totals = { spelled: 0, detected: 0, exact: 0, partner: 0, wrong: 0, undetected: 0, unfitted: 0,
                   top3: 0 };
  const confusions = new Set();
  const wordLines = [];
  let wordsDone = 0;
  let reusedWords = 0;
  let browserVersion = '?';

  // Fit one word's detections and tally each letter's nearest handshape.
  const tally = (it) => {
    const detectedAny = it.results.some((r) => r.multiHandWorldLandmarks.length > 0);
    let fit = null;
    if (detectedAny) {
      const fitFile = path.join(it.dir, 'fit.json');
      execFileSync(args.cli, ['fit', path.join(it.dir, 'mediapipe.json'), '--hand', 'right',
                              '--compact', '-o', fitFile], { stdio: ['ignore', 'ignore', 'ignore'] });
      fit = JSON.parse(fs.readFileSync(fitFile, 'utf8'));
    }
    let read = '';
    it.letters.forEach((letter, i) => {
      const ch = letter.ch;
      const id = letterId(args.cli, lib, ch, idCache);
      if (!perLetter.has(ch))
        perLetter.set(ch, { spelled: 0, detected: 0, exact: 0, partner: 0, wrong: 0, top3: 0,
                            partnerAs: new Map(), wrongAs: new Map() });
      const row = perLetter.get(ch);
      ++row.spelled;
      ++totals.spelled;
      const detected = it.results[i].multiHandWorldLandmarks.length > 0;
      const frame = fit ? fit.frames[i] : null;
      const nearestName = frame && frame.nearest && frame.nearest.length ? frame.nearest[0].name : null;
      const nearest = nearestName === null ? null : (lib.idOfName.get(nearestName) ?? nearestName);
      const bump = (m, k) => m.set(k, (m.get(k) ?? 0) + 1);
      if (detected) {
        ++row.detected;
        ++totals.detected;
      }
      // The spelled letter's entries: its own id and those sharing its
      // handshape (a digit's entry is matched the same way).
      const own = lib.classOf.has(id) ? id : null;
      const sameShape = own ? lib.members(own) : [];
      // Among the fit's three nearest (`--nearest 3`), as itself or a partner.
      const ranked = (frame?.nearest ?? []).slice(0, 3).map((n) => lib.idOfName.get(n.name) ?? n.name);
      if (ranked.some((n) => n === own || sameShape.includes(n))) {
        ++row.top3;
        ++totals.top3;
      }
      if (nearest && nearest === own) {
        ++row.exact;
        ++totals.exact;
        read += ch.toUpperCase();
      } else if (nearest && sameShape.includes(nearest)) {
        ++row.partner;
        ++totals.partner;
        bump(row.partnerAs, nearestName);
        read += `(${nearestName})`;
      } else {
        ++row.wrong;
        ++totals.wrong;
        const as = nearestName ?? '-';
        if (!detected) ++totals.undetected;
        else if (!nearest) ++totals.unfitted;
        bump(row.wrongAs, as);
        confusions.add(`${ch}>${nearest ?? '-'}`);
        read += `[${as}]`;
      }
    });
    wordLines.push(`${it.word} -> ${read}`);
    ++wordsDone;
  };

  const writeReport = () => {
    const meta = { words: wordsDone, wordsArg: args.words, size: args.size, mediapipe: mpVersion,
                   browser: (browserVersion === '?' ? 'Chromium' : browserVersion) +
                            (reusedWords ? ` (results of ${reusedWords} words reused from an earlier run)` : ''), seconds: (Date.now() - started) / 1000,
                   machine: `${os.cpus().length} cores (${cpu.trim()}), load average ${os.loadavg()[0].toFixed(1)} at the end` };
    const report = (wordsDone < words.length ? `Partial: ${wordsDone} of ${words.length} words.\n\n` : '') +
                   formatReport(perLetter, totals, meta);
    if (args.report) {
      const doc = fs.readFileSync(args.report, 'utf8');
      const begin = '<!-- round trip begin -->', end = '<!-- round trip end -->';
      const a = doc.indexOf(begin), b = doc.indexOf(end);
      if (a < 0 || b < a) throw new Error(`${args.report} has no ${begin} ... ${end} block`);
      writeAtomic(args.report, doc.slice(0, a + begin.length) + '\n' + report + '\n' + doc.slice(b));
    }
    return report;
  };

  // MediaPipe in headless Chromium, loopback only.
  const server = await serve(args.out);
  let context = null, page = null, profile = null;
  const openPage = async () => {
    const opened = await openMediaPipePage(args.chromium, server);
    ({ context, page, profile } = opened);
    browserVersion = opened.version;
  };
  try {
    for (const pending of rendered) {
      const it = await pending;
      const mpFile = path.join(it.dir, 'mediapipe.json');
      if (it.reused) {
        it.results = JSON.parse(fs.readFileSync(mpFile, 'utf8'));
        if (it.results.length !== it.letters.length)
          throw new Error(`${mpFile}: ${it.results.length} results for ${it.letters.length} letters; run without --reuse`);
        tally(it);
        ++reusedWords;
        continue;
      }
      if (!page) await openPage();
      it.results = [];
      // A word is one video: an empty frame before its first letter (so
      // nothing is tracked from the previous word), then its letters in
      // order, MediaPipe tracking the hand from letter to letter as it would
      // in a recording.
      await page.evaluate(() => reset());
      for (const f of it.frames)
        it.results.push(await page.evaluate((u) => detect(u), `/img/${path.basename(it.dir)}/${f}`));
      writeAtomic(mpFile, JSON.stringify(it.results));
      tally(it);
      if (args.report) writeReport();
      if (process.env.HANDSHAPE_MP_VERBOSE)
        console.error(`${wordLines[wordLines.length - 1]}  (${((Date.now() - started) / 1000).toFixed(0)} s)`);
    }
  } finally {
    if (context) await context.close();
    server.close();
    if (profile) fs.rmSync(profile, { recursive: true, force: true });
  }

  console.log(wordLines.join('\n'));
  console.log('');
  console.log(writeReport());

  const failures = [];
  const share = (totals.exact + totals.partner) / totals.spelled;
  if (!(share >= kFloorRecoveredShare))
    failures.push(`recovered ${(100 * share).toFixed(1)}% < ${(100 * kFloorRecoveredShare).toFixed(1)}%`);
  const fresh = [...confusions].filter((c) => !kKnownConfusions.includes(c)).sort();
  if (fresh.length) failures.push(`confusions not in kKnownConfusions: ${fresh.join(', ')}`);
  if (failures.length) {
    console.log('\nFAILED: ' + failures.join('; '));
    process.exit(1);
  }
  console.log(`\nPASSED: recovered ${(100 * share).toFixed(1)}% >= ${(100 * kFloorRecoveredShare).toFixed(1)}%, ` +
              'no confusion outside kKnownConfusions.');
}

main().catch((e) => {
  console.error(e.stack ?? String(e));
  process.exit(1);
});
