// The studio's WebAssembly model against the native CLI: for random poses
// (inside and beyond the control ranges, both hands), every landmark and body
// transform must agree to 1e-9 mm (quaternions to 1e-12, up to sign), and the
// clamps must be the same; with an orientation (random directions, the wrist
// inside and beyond its limits) the hand's rotation in the signer's space,
// the forearm's placement and the clamped wrist must agree too (hs_orient
// against `handshape pose`'s "orientation"). The notation panel's hs_notate
// must give what `handshape notate` gives: every symbol, feature and value
// the same, every measured number within 1e-9. Run by CTest:
//   node wasm_matches_native.mjs <handshape CLI> <dir with handshape_model.js>
import { execFileSync, spawnSync } from 'node:child_process';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { createRequire } from 'node:module';
import { pathToFileURL } from 'node:url';

const [cli, wasmDir] = process.argv.slice(2);
if (!cli || !wasmDir) {
  console.error('usage: node wasm_matches_native.mjs <handshape CLI> <wasm dir>');
  process.exit(2);
}
// Emscripten 3.1.6's ES module output reaches for CommonJS's require and
// __dirname when it runs in Node; give it both.
globalThis.require = createRequire(import.meta.url);
globalThis.__dirname = path.resolve(wasmDir);
const { default: createHandshapeModel } = await import(
  pathToFileURL(path.join(wasmDir, 'handshape_model.js')).href);
// Node's fetch cannot read file: URLs, so hand the module its bytes.
const M = await createHandshapeModel({
  wasmBinary: fs.readFileSync(path.join(wasmDir, 'handshape_model.wasm')),
});

const model = JSON.parse(M.UTF8ToString(M._hs_model_json()));
const controls = model.controls;  // [{name, min, max, neutral}] in Control order
const bodyCount = M._hs_body_count();
const landmarkCount = M._hs_landmark_count();
const inBuf = M._malloc(8 * 16), bodyBuf = M._malloc(8 * 7 * bodyCount);
const lmBuf = M._malloc(8 * 3 * landmarkCount), clampBuf = M._malloc(8 * 3 * 16);
const orientBuf = M._malloc(8 * 9), placeBuf = M._malloc(8 * 20), wristClampBuf = M._malloc(8 * 9);

function wasmOrient(orientation, left) {
  M.HEAPF64.set(orientation, orientBuf / 8);
  const n = M._hs_orient(orientBuf, left ? 1 : 0, placeBuf, wristClampBuf);
  const h = M.HEAPF64;
  return { n, placement: Array.from(h.subarray(placeBuf / 8, placeBuf / 8 + 20)) };
}

function wasmPose(values, left) {
  M.HEAPF64.set(values, inBuf / 8);
  const n = M._hs_pose(inBuf, left ? 1 : 0, bodyBuf, lmBuf, clampBuf);
  const h = M.HEAPF64;  // re-read: memory may have grown
  return {
    bodies: Array.from(h.subarray(bodyBuf / 8, bodyBuf / 8 + 7 * bodyCount)),
    landmarks: Array.from(h.subarray(lmBuf / 8, lmBuf / 8 + 3 * landmarkCount)),
    clamps: Array.from(h.subarray(clampBuf / 8, clampBuf / 8 + 3 * n)),
  };
}

// The notation JSON of the wasm and the CLI: strings, booleans and structure
// equal, numbers within kNotationTolerance (the same doubles, up to the last
// bits of the kinematics above). Returns the first difference, or null.
const kNotationTolerance = 1e-9;
function notationDifference(a, b, where = '') {
  if (typeof a === 'number' && typeof b === 'number')
    return Math.abs(a - b) <= kNotationTolerance ? null : `${where}: ${a} vs ${b}`;
  if (Array.isArray(a) !== Array.isArray(b) || typeof a !== typeof b)
    return `${where}: ${JSON.stringify(a)} vs ${JSON.stringify(b)}`;
  if (a === null || typeof a !== 'object') return a === b ? null : `${where}: ${JSON.stringify(a)} vs ${JSON.stringify(b)}`;
  const keys = new Set([...Object.keys(a), ...Object.keys(b)]);
  for (const k of keys) {
    const d = notationDifference(a[k], b[k], `${where}.${k}`);
    if (d) return d;
  }
  return null;
}
function wasmNotate(values) {
  M.HEAPF64.set(values, inBuf / 8);
  return JSON.parse(M.UTF8ToString(M._hs_notate(inBuf)));
}

// Seeded generator (mulberry32) so a failure can be replayed.
let seed = 20261213;
function random() {
  seed = (seed + 0x6D2B79F5) | 0;
  let t = Math.imul(seed ^ (seed >>> 15), 1 | seed);
  t = (t + Math.imul(t ^ (t >>> 7), 61 | t)) ^ t;
  return ((t ^ (t >>> 14)) >>> 0) / 4294967296;
}

const tmp = fs.mkdtempSync(path.join(os.tmpdir(), 'handshape-wasm-'));
const poses = 40;
let worst = 0, worstQ = 0, failures = 0, wristClamped = 0;
const bases = new Set();  // the base forms the poses reached (a check that cannot pass vacuously)
// Quaternions agree up to sign.
function quaternionDifference(a, b) {
  const s = Math.sign(a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3]) || 1;
  return Math.max(...a.map((v, k) => Math.abs(v - s * b[k])));
}
const unit = () => {
  for (;;) {
    const v = [random() * 2 - 1, random() * 2 - 1, random() * 2 - 1];
    const n = Math.hypot(...v);
    if (n > 0.2) return v.map(x => x / n);
  }
};

for (let p = 0; p < poses; ++p) {
  // 10% beyond each end of the range, so clamping is exercised too.
  const values = controls.map(c => {
    const span = c.max - c.min;
    return c.min - 0.1 * span + random() * 1.2 * span;
  });
  const left = p % 2 === 1;
  const shape = { format: 'handshape/1', hand: left ? 'left' : 'right' };
  controls.forEach((c, i) => {
    const [digit, field] = c.name.split('.');
    (shape[digit] ??= {})[field] = values[i];
  });
  // An orientation on every other pair of poses: random directions at least
  // 40° from parallel, the wrist up to 30° beyond its limits.
  let orientation = null;
  if (p % 4 >= 2) {
    let fingers, palm;
    do { fingers = unit(); palm = unit(); }
    while (Math.abs(fingers[0] * palm[0] + fingers[1] * palm[1] + fingers[2] * palm[2]) > Math.cos(40 * Math.PI / 180));
    const wrist = [-100 + random() * 210, -60 + random() * 110, -110 + random() * 220];
    orientation = [...fingers, ...palm, ...wrist];
    shape.orientation = { fingers, palm, wrist_flexion: wrist[0], wrist_deviation: wrist[1], forearm_rotation: wrist[2] };
  }
  const file = path.join(tmp, `pose${p}.json`);
  fs.writeFileSync(file, JSON.stringify(shape));
  const run = spawnSync(cli, ['pose', '--compact', file], { encoding: 'utf8' });
  const native = JSON.parse(run.stdout);
  const o = native.orientation;
  const wo = wasmOrient(orientation || [0, 1, 0, 0, 0, 1, 0, 0, 0], left);
  const nativeWristClamped = /the wrist was clamped/.test(run.stderr);
  if (nativeWristClamped !== (wo.n > 0)) {
    console.error(`pose ${p}: wrist clamp differs: native ${nativeWristClamped}, wasm ${wo.n} clamped values`);
    ++failures;
  }
  if (wo.n > 0) ++wristClamped;
  worstQ = Math.max(worstQ, quaternionDifference(o.signer_from_palm_wxyz, wo.placement.slice(0, 4)),
                    quaternionDifference(o.forearm.quaternion_wxyz, wo.placement.slice(7, 11)));
  for (let k = 0; k < 3; ++k) {
    worst = Math.max(worst, Math.abs(o.forearm.position[k] - wo.placement[4 + k]),
                     Math.abs(o.fingers[k] - wo.placement[14 + k]), Math.abs(o.palm[k] - wo.placement[17 + k]));
    const used = [o.wrist.flexion, o.wrist.deviation, o.wrist.forearm_rotation];
    worst = Math.max(worst, Math.abs(used[k] - wo.placement[11 + k]));
  }
  const w = wasmPose(values, left);
  for (let l = 0; l < landmarkCount; ++l)
    for (let k = 0; k < 3; ++k)
      worst = Math.max(worst, Math.abs(native.landmarks[l][k] - w.landmarks[3 * l + k]));
  native.bodies.forEach((b, i) => {
    for (let k = 0; k < 3; ++k) worst = Math.max(worst, Math.abs(b.position[k] - w.bodies[7 * i + k]));
    const q = b.quaternion_wxyz, s = Math.sign(q[0] * w.bodies[7 * i + 3] + q[1] * w.bodies[7 * i + 4] +
                                               q[2] * w.bodies[7 * i + 5] + q[3] * w.bodies[7 * i + 6]) || 1;
    for (let k = 0; k < 4; ++k) worstQ = Math.max(worstQ, Math.abs(q[k] - s * w.bodies[7 * i + 3 + k]));
  });
  const nativeNotation = JSON.parse(execFileSync(cli, ['notate', '--compact', file], { stdio: ['ignore', 'pipe', 'ignore'] }));
  const notationDiff = notationDifference(nativeNotation, wasmNotate(values));
  if (notationDiff) {
    console.error(`pose ${p}: notation differs at ${notationDiff}`);
    ++failures;
  }
  bases.add(nativeNotation.hamnosys.base);
  const nativeClamps = native.clamped.map(c => c.control).join(',');
  const wasmClamps = [];
  for (let k = 0; k < w.clamps.length; k += 3) wasmClamps.push(controls[w.clamps[k]].name);
  if (nativeClamps !== wasmClamps.join(',')) {
    console.error(`pose ${p}: clamps differ: native [${nativeClamps}] wasm [${wasmClamps}]`);
    ++failures;
  }
}
fs.rmSync(tmp, { recursive: true, force: true });
// The page draws its capsules with the collision capsules' radii from the
// model (partRadii): the palm none, a finger's proximal phalanx half its PIP
// width (docs/handshapes.md), every other body a positive radius.
const radii = model.capsule_radii;
if (!Array.isArray(radii) || radii.length !== bodyCount || radii[0] !== null ||
    radii.slice(1).some(r => !(r > 0)) ||
    Math.abs(radii[4] - model.fingers.index.width_pip / 2) > 1e-12) {
  console.error(`capsule_radii: ${JSON.stringify(radii)}`);
  ++failures;
}
// The orientation's JSON round trip and mirror (the page saves and opens
// orientations through them): H's block reads as fingers left, palm back.
const text = M._malloc(256);
M.stringToUTF8('{"fingers": "left", "palm": "back", "wrist_flexion": 12.5}', text, 256);
const parsed = M._hs_orientation_from_json(text, orientBuf);
const read = Array.from(M.HEAPF64.subarray(orientBuf / 8, orientBuf / 8 + 9));
if (parsed !== 0 || read.join(',') !== '1,0,0,0,0,-1,12.5,0,0') {
  console.error(`hs_orientation_from_json: ${parsed} [${read}]`);
  ++failures;
}
const written = JSON.parse(M.UTF8ToString(M._hs_orientation_to_json(orientBuf)));
if (written.fingers !== 'left' || written.palm !== 'back' || written.wrist_flexion !== 12.5) {
  console.error(`hs_orientation_to_json: ${JSON.stringify(written)}`);
  ++failures;
}
M._hs_mirror_orientation(orientBuf, orientBuf);
if (M.HEAPF64[orientBuf / 8] !== -1) { console.error('hs_mirror_orientation kept the fingers left'); ++failures; }
M.stringToUTF8('{"fingers": "sideways"}', text, 256);
if (M._hs_orientation_from_json(text, orientBuf) !== -1 || !/sideways/.test(M.UTF8ToString(M._hs_last_error()))) {
  console.error(`an unknown direction was not refused: ${M.UTF8ToString(M._hs_last_error())}`);
  ++failures;
}
if (wristClamped === 0) { console.error('no pose clamped the wrist: the clamp check did not run'); ++failures; }
// Random poses are mostly fists and odd shapes; the notation must also agree
// on the canonical flat hand (all controls 0).
{
  const zero = new Array(controls.length).fill(0);
  const file = path.join(os.tmpdir(), `handshape-wasm-flat-${process.pid}.json`);
  fs.writeFileSync(file, JSON.stringify({ format: 'handshape/1' }));
  const native = JSON.parse(execFileSync(cli, ['notate', '--compact', file], { stdio: ['ignore', 'pipe', 'ignore'] }));
  fs.rmSync(file, { force: true });
  const d = notationDifference(native, wasmNotate(zero));
  if (d || native.hamnosys.base !== 'hamflathand') {
    console.error(`flat hand: notation differs at ${d} (native base ${native.hamnosys.base})`);
    ++failures;
  }
  bases.add(native.hamnosys.base);
}
console.log(`notation: ${poses + 1} hands agree, base forms ${[...bases].join(' ')}`);
console.log(`${poses} poses (${poses / 2} oriented, ${wristClamped} with the wrist clamped): largest position ` +
            `difference ${worst.toExponential(2)} mm, largest quaternion difference ${worstQ.toExponential(2)}`);
if (worst > 1e-9) { console.error('positions differ by more than 1e-9 mm'); ++failures; }
if (worstQ > 1e-12) { console.error('quaternions differ by more than 1e-12'); ++failures; }
console.log(failures ? `0 passed, 1 failed` : `1 passed, 0 failed`);
process.exit(failures ? 1 : 0);
