// Does the rendered hand look like a hand? Renders every handshape of the
// built-in library (or of a folder of handshape files, --shapes DIR) in the
// signer's view with `handshape render`, runs MediaPipe Hands (npm
// @mediapipe/hands, offline) on each image in Debian's headless Chromium, and
// compares MediaPipe's 21 landmarks with the model's own landmarks projected
// by the same camera (docs/mediapipe-check.md).
//
//   node tests/mediapipe/check_mediapipe.mjs --cli build/release/apps/handshape/handshape \
//        --out build/release/mediapipe [--shapes DIR] [--report docs/mediapipe-check.md]
//
// Error of a landmark: image distance between MediaPipe's and the model's
// point, divided by the model's wrist-to-middle-MCP distance in the image.
// Goals (docs/mediapipe-check.md): every open handshape detected, at least 90% of all
// handshapes detected, a median error <= 0.15. The report says which goals
// are met. The test fails (exit 1) below the floors that the renders reach
// today, so that a regression shows: every open handshape detected except
// those in kKnownOpenMisses (the goal is not met for them; the list may only
// shrink), at least kFloorDetectedShare of all detected, and a median (over
// the detected handshapes) of the per-handshape median errors <=
// kFloorMedianError.
// "Open" = all four fingers extended: bend and hook <= 20 degrees.
//
// Network: files are served on 127.0.0.1 only and every other request is
// aborted; Chromium runs with background networking off.

import { execFileSync } from 'node:child_process';
import fs from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

import { mediaPipePage, mediaPipeVersion, openMediaPipePage, parseCheckArgs, serveMediaPipe } from './mediapipe_page.mjs';

const here = path.dirname(fileURLToPath(import.meta.url));

function parseArgs(argv) {
  return parseCheckArgs(argv, { shapes: '' });
}

const kFinger = ['index', 'middle', 'ring', 'pinky'];
const kGoalDetectedShare = 0.9;
const kGoalMedianError = 0.15;
// Floors: just below what the full run reaches (docs/mediapipe-check.md), so
// that a regression of the renders fails the test. MediaPipe's detections
// near its threshold flip with small changes of the image, hence the margin.
// 0.95 until the thumb's rest twist was measured (docs/model.md): since the
// thumb folds across the palm, MediaPipe misses seven more of the renders
// (S, R, 8, flat O, bent V, flat 4, curved 4: 64 of 72 detected), so the floor
// is one miss below that (docs/mediapipe-check.md, "What the misses show").
const kFloorDetectedShare = 0.875;
const kFloorMedianError = 0.10;
// Open handshapes MediaPipe misses today (docs/mediapipe-check.md): none.
// Any open miss not listed here fails the test.
const kKnownOpenMisses = [];

function isOpen(shape) {
  return kFinger.every((f) => (shape[f]?.bend ?? 0) <= 20 && (shape[f]?.hook ?? 0) <= 20);
}

// A finger's total curl, degrees: the angles between wrist→MCP, MCP→PIP,
// PIP→DIP and DIP→tip, added; the measure of docs/letters-real.md. Read from
// 3D landmarks (the model's in mm, MediaPipe's world landmarks in metres).
function curl(points, finger) {
  const base = 5 + 4 * finger;
  const chain = [points[0], points[base], points[base + 1], points[base + 2], points[base + 3]];
  const bone = (k) => chain[k + 1].map((v, i) => v - chain[k][i]);
  let total = 0;
  for (let k = 0; k < 3; ++k) {
    const a = bone(k), b = bone(k + 1);
    const dot = a.reduce((acc, v, i) => acc + v * b[i], 0);
    const c = dot / (Math.hypot(...a) * Math.hypot(...b));
    total += (Math.acos(Math.max(-1, Math.min(1, c))) * 180) / Math.PI;
  }
  return total;
}

// The four fingers' states, index to little finger: E extended (curl under
// 60°), C closed into the palm (150° and more), b between (bent or rounded).
function fingerStates(points) {
  return [0, 1, 2, 3].map((f) => {
    const c = curl(points, f);
    return c < 60 ? 'E' : c >= 150 ? 'C' : 'b';
  }).join(' ');
}

function median(v) {
  const s = [...v].sort((x, y) => x - y);
  const n = s.length;
  return n % 2 ? s[(n - 1) / 2] : 0.5 * (s[n / 2 - 1] + s[n / 2]);
}

// The page (mediapipe_page.mjs) plus detect(url) -> landmarks | null and
// overlay(). Each image must be judged on its own, as a still photograph, not
// tracked from the previous image's hand: the empty frame sent before each
// image makes MediaPipe run its palm detector on it.
const kPage = mediaPipePage('mediapipe check', `
async function detect(url) {
  const img = new Image();
  img.src = url;
  await img.decode();
  await sendAndWait(blank());
  const results = new Promise((resolve) => { pending = resolve; });
  await hands.send({ image: img });
  const r = await results;
  if (!r.multiHandLandmarks || r.multiHandLandmarks.length === 0) return null;
  const world = r.multiHandWorldLandmarks && r.multiHandWorldLandmarks[0];
  return { landmarks: r.multiHandLandmarks[0].map((p) => [p.x, p.y]),
           world: world ? world.map((p) => [p.x, p.y, p.z]) : null,
           handedness: r.multiHandedness[0].label, score: r.multiHandedness[0].score };
}
// The image with the model's landmarks (green) and MediaPipe's (red), as a
// PNG data URL, for a person to see what disagrees.
const kBones = [[0,1],[1,2],[2,3],[3,4],[0,5],[5,6],[6,7],[7,8],[5,9],[9,10],[10,11],[11,12],
                [9,13],[13,14],[14,15],[15,16],[13,17],[0,17],[17,18],[18,19],[19,20]];
async function overlay(url, model, mp) {
  const img = new Image();
  img.src = url;
  await img.decode();
  const c = document.createElement('canvas');
  c.width = img.width; c.height = img.height;
  const g = c.getContext('2d');
  g.drawImage(img, 0, 0);
  const draw = (pts, colour) => {
    g.strokeStyle = colour; g.fillStyle = colour; g.lineWidth = 2;
    for (const [a, b] of kBones) { g.beginPath(); g.moveTo(...pts[a]); g.lineTo(...pts[b]); g.stroke(); }
    for (const p of pts) { g.beginPath(); g.arc(p[0], p[1], 3, 0, 2 * Math.PI); g.fill(); }
  };
  draw(model, '#1a9e3a');
  if (mp) draw(mp.map(([x, y]) => [x * img.width, y * img.height]), '#d62828');
  return c.toDataURL('image/png');
}
`);

// The images of this run at /img/NAME.
function serve(imagesDir) {
  return serveMediaPipe(kPage, (url) => (url.startsWith('/img/') ? path.join(imagesDir, path.basename(url)) : null));
}

function formatReport(rows, summary, meta) {
  const lines = [];
  lines.push('| handshape | open | detected | MediaPipe says | median error | max error | worst landmark | fingers (model) | fingers (MediaPipe) |');
  lines.push('|---|---|---|---|---|---|---|---|---|');
  for (const r of rows) {
    const e = r.detected ? r.median.toFixed(3) : '-';
    const m = r.detected ? r.max.toFixed(3) : '-';
    const w = r.detected ? r.worst : '-';
    const h = r.detected ? `${r.handedness} (${r.score.toFixed(2)})` : '-';
    const mf = r.mpFingers ?? '-';
    lines.push(`| ${r.id} | ${r.open ? 'yes' : ''} | ${r.detected ? 'yes' : '**no**'} | ${h} | ${e} | ${m} | ${w} | ${r.modelFingers} | ${mf} |`);
  }
  lines.push('');
  lines.push(`Detected ${summary.detected} of ${summary.total} (${(100 * summary.detectedShare).toFixed(0)}%; goal >= ${100 * kGoalDetectedShare}%), ` +
             `open handshapes ${summary.openDetected} of ${summary.open} (goal: all). ` +
             `Median of the per-handshape median errors ${summary.medianOfMedians.toFixed(3)}; ` +
             `largest per-handshape median ${summary.worstMedian.toFixed(3)} (goal <= ${kGoalMedianError} each).`);
  lines.push('');
  lines.push(`Finger states (index to little finger; E extended, b bent or rounded, C closed): ` +
             `MediaPipe reads the model's state for ${summary.fingersAgree} of ${summary.fingersCompared} fingers ` +
             `of the detected handshapes.`);
  lines.push('');
  lines.push(`Images ${meta.size}x${meta.size}, signer's view; MediaPipe Hands ${meta.mediapipe} (modelComplexity 1) ` +
             `in ${meta.browser}; ${meta.seconds.toFixed(1)} s in all.`);
  return lines.join('\n');
}

async function main() {
  const args = parseArgs(process.argv);
  fs.mkdirSync(args.out, { recursive: true });
  const started = Date.now();

  // 1. Render each handshape and its projected landmarks. A handshape is a
  // library id (`handshape list --json`, its controls from `handshape show`)
  // or a file of --shapes DIR.
  const inputs = [];
  if (args.shapes) {
    for (const f of fs.readdirSync(args.shapes).filter((f) => f.endsWith('.json')).sort())
      inputs.push({ id: path.basename(f, '.json'), arg: path.join(args.shapes, f),
                    shape: JSON.parse(fs.readFileSync(path.join(args.shapes, f), 'utf8')) });
  } else {
    const list = JSON.parse(execFileSync(args.cli, ['list', '--json'], { encoding: 'utf8' }));
    for (const entry of list) {
      const shape = JSON.parse(execFileSync(args.cli, ['show', entry.id], { encoding: 'utf8' }));
      inputs.push({ id: entry.id, arg: entry.id, shape });
    }
  }
  if (inputs.length === 0) throw new Error('no handshapes to check');
  const shapes = [];
  for (const { id, arg, shape } of inputs) {
    const png = path.join(args.out, `${id}.png`), json = path.join(args.out, `${id}.json`);
    execFileSync(args.cli, ['render', arg, '-o', png, '--view', 'signer',
                            '--size', String(args.size), '--landmarks', json], { stdio: ['ignore', 'ignore', 'inherit'] });
    const model = JSON.parse(fs.readFileSync(json, 'utf8'));
    shapes.push({ id, open: isOpen(shape), model });
  }

  // 2. MediaPipe in headless Chromium, loopback only.
  const server = await serve(args.out);
  let context = null, profile = null;
  const rows = [];
  let browserVersion = '?';
  try {
    const opened = await openMediaPipePage(args.chromium, server);
    ({ context, profile } = opened);
    browserVersion = opened.version;
    const page = opened.page;
    for (const s of shapes) {
      const t0 = Date.now();
      const r = await page.evaluate((u) => detect(u), `/img/${s.id}.png`);
      if (process.env.HANDSHAPE_MP_VERBOSE) console.error(`${s.id}: ${Date.now() - t0} ms`);
      const picture = await page.evaluate(([u, m, p]) => overlay(u, m, p),
                                          [`/img/${s.id}.png`, s.model.pixels, r ? r.landmarks : null]);
      fs.writeFileSync(path.join(args.out, `${s.id}.overlay.png`),
                       Buffer.from(picture.replace(/^data:image\/png;base64,/, ''), 'base64'));
      const row = { id: s.id, open: s.open, detected: r !== null,
                    modelFingers: fingerStates(s.model.landmarks_mm) };
      if (r) {
        const W = s.model.image.width, H = s.model.image.height;
        const px = s.model.pixels;
        const scale = Math.hypot(px[9][0] - px[0][0], px[9][1] - px[0][1]);
        const errors = r.landmarks.map(([x, y], i) => Math.hypot(x * W - px[i][0], y * H - px[i][1]) / scale);
        row.median = median(errors);
        row.max = Math.max(...errors);
        row.worst = s.model.landmark_names[errors.indexOf(row.max)];
        row.handedness = r.handedness;
        row.score = r.score;
        if (r.world) row.mpFingers = fingerStates(r.world);
      }
      rows.push(row);
    }
  } finally {
    if (context) await context.close();
    server.close();
    if (profile) fs.rmSync(profile, { recursive: true, force: true });
  }

  const detected = rows.filter((r) => r.detected);
  const open = rows.filter((r) => r.open);
  const summary = {
    total: rows.length,
    detected: detected.length,
    detectedShare: detected.length / rows.length,
    open: open.length,
    openDetected: open.filter((r) => r.detected).length,
    medianOfMedians: detected.length ? median(detected.map((r) => r.median)) : NaN,
    worstMedian: detected.length ? Math.max(...detected.map((r) => r.median)) : NaN,
    fingersCompared: 0,
    fingersAgree: 0,
  };
  for (const r of detected) {
    if (!r.mpFingers) continue;
    const a = r.modelFingers.split(' '), b = r.mpFingers.split(' ');
    summary.fingersCompared += a.length;
    summary.fingersAgree += a.filter((v, i) => v === b[i]).length;
  }
  const mpVersion = mediaPipeVersion();
  const report = formatReport(rows, summary,
                              { size: args.size, mediapipe: mpVersion, browser: browserVersion,
                                seconds: (Date.now() - started) / 1000 });
  console.log(report);
  if (args.report) {
    const doc = fs.readFileSync(args.report, 'utf8');
    const begin = '<!-- report begin -->', end = '<!-- report end -->';
    const a = doc.indexOf(begin), b = doc.indexOf(end);
    if (a < 0 || b < a) throw new Error(`${args.report} has no ${begin} ... ${end} block`);
    const tmp = `${args.report}.tmp`;
    fs.writeFileSync(tmp, doc.slice(0, a + begin.length) + '\n' + report + '\n' + doc.slice(b));
    fs.renameSync(tmp, args.report);
  }

  const goals = [
    ['every open handshape detected', summary.openDetected === summary.open],
    [`at least ${100 * kGoalDetectedShare}% detected`, summary.detectedShare >= kGoalDetectedShare],
    [`median error <= ${kGoalMedianError} for every detected handshape`, summary.worstMedian <= kGoalMedianError],
  ];
  console.log('');
  for (const [what, met] of goals) console.log(`goal ${met ? 'met' : 'NOT MET'}: ${what}`);
  const failures = [];
  const openMisses = rows.filter((r) => r.open && !r.detected).map((r) => r.id);
  const newOpenMisses = openMisses.filter((id) => !kKnownOpenMisses.includes(id));
  if (newOpenMisses.length) failures.push(`open handshape(s) not detected: ${newOpenMisses.join(', ')}`);
  if (!(summary.detectedShare >= kFloorDetectedShare)) failures.push(`fewer than ${100 * kFloorDetectedShare}% detected`);
  if (!(summary.medianOfMedians <= kFloorMedianError)) failures.push(`median error ${summary.medianOfMedians.toFixed(3)} > ${kFloorMedianError}`);
  if (failures.length) {
    console.log('\nFAILED: ' + failures.join('; '));
    process.exit(1);
  }
  const known = kKnownOpenMisses.length ? ` but ${kKnownOpenMisses.join(', ')}` : '';
  console.log(`\nPASSED: above the floors (open handshapes detected${known}, ` +
              `>= ${100 * kFloorDetectedShare}% detected, ` +
              `median error <= ${kFloorMedianError}).`);
}

main().catch((e) => {
  console.error(e.stack ?? String(e));
  process.exit(1);
});
