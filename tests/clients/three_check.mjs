// three.js (npm three, in Node, no browser) as an independent glTF reader:
// for every glTF file in expected.json it loads the file with GLTFLoader,
// plays the animation (if any) to each sample time with AnimationMixer, and
// compares
//   - the world position of every bone (and fingertip node) with the model's
//     FK, to 0.1 mm;
//   - every vertex skinned by three.js (SkinnedMesh.applyBoneTransform, its
//     CPU path of the GPU skinning shader) with our own linear-blend skinning
//     of the same mesh, to 0.1 mm.
//   node three_check.mjs FIXTURE_DIR
import fs from 'node:fs';
import path from 'node:path';
import * as THREE from 'three';
import { GLTFLoader } from 'three/addons/loaders/GLTFLoader.js';

// GLTFLoader fetches a .gltf's data-URI buffer with FileLoader, which reports
// progress with the DOM's ProgressEvent; Node 20 has fetch but not that class.
globalThis.ProgressEvent ??= class ProgressEvent extends Event {
  constructor(type, init = {}) { super(type); Object.assign(this, init); }
};

const kToleranceM = 1e-4;  // 0.1 mm, the real clients' bound (docs/file_formats.md, "glTF")
const dir = process.argv[2];
const expected = JSON.parse(fs.readFileSync(path.join(dir, 'expected.json'), 'utf8'));
const threeVersion = JSON.parse(
  fs.readFileSync(new URL('../../node_modules/three/package.json', import.meta.url), 'utf8')).version;

function load(file) {
  const b = fs.readFileSync(path.join(dir, file));
  const data = file.endsWith('.glb') ? b.buffer.slice(b.byteOffset, b.byteOffset + b.byteLength)
                                     : b.toString('utf8');
  return new Promise((resolve, reject) => new GLTFLoader().parse(data, '', resolve, reject));
}

const distance = (v, a) => Math.hypot(v.x - a[0], v.y - a[1], v.z - a[2]);
let failures = 0;
for (const e of expected.files.filter((f) => f.kind === 'gltf')) {
  const gltf = await load(e.file);
  let skinned = null;
  gltf.scene.traverse((o) => { if (o.isSkinnedMesh) skinned = o; });
  const nodes = {};
  gltf.scene.traverse((o) => { nodes[o.name] = o; });
  const problems = [];
  if (e.vertices && !skinned) problems.push('no SkinnedMesh');
  // The 16 bodies and the forearm.
  if (skinned && skinned.skeleton.bones.length !== 17)
    problems.push(`${skinned.skeleton.bones.length} bones, expected 17`);
  let mixer = null, clip = null;
  if (e.animated) {
    if (gltf.animations.length !== 1) problems.push(`${gltf.animations.length} animations`);
    clip = gltf.animations[0];
    // 17 rotations (the bodies and the forearm), and the forearm's
    // translation when the sequence has a root trajectory.
    const tracks = e.tracks ?? 17;
    if (clip.tracks.length !== tracks) problems.push(`${clip.tracks.length} tracks, expected ${tracks}`);
    mixer = new THREE.AnimationMixer(gltf.scene);
    const action = mixer.clipAction(clip);
    action.setLoop(THREE.LoopOnce);
    action.clampWhenFinished = true;  // else t = duration wraps to the first key
    action.play();
  }
  let worstBone = 0, worstVertex = 0;
  for (let k = 0; k < e.times.length; ++k) {
    if (mixer) mixer.setTime(e.times[k]);
    gltf.scene.updateMatrixWorld(true);
    for (const group of [e.bones, e.tips]) {
      for (const [name, positions] of Object.entries(group)) {
        const node = nodes[name];
        if (!node) { problems.push(`no node ${name}`); continue; }
        const p = new THREE.Vector3().setFromMatrixPosition(node.matrixWorld);
        worstBone = Math.max(worstBone, distance(p, positions[k]));
      }
    }
    if (skinned && e.vertices) {
      const pos = skinned.geometry.attributes.position;
      if (pos.count !== e.vertices[k].length) problems.push(`${pos.count} vertices`);
      for (let i = 0; i < pos.count; ++i) {
        const v = new THREE.Vector3().fromBufferAttribute(pos, i);
        skinned.applyBoneTransform(i, v);
        v.applyMatrix4(skinned.matrixWorld);
        worstVertex = Math.max(worstVertex, distance(v, e.vertices[k][i]));
      }
    }
  }
  if (worstBone > kToleranceM) problems.push(`bone positions off by ${(worstBone * 1e3).toFixed(4)} mm`);
  if (worstVertex > kToleranceM) problems.push(`skinned vertices off by ${(worstVertex * 1e3).toFixed(4)} mm`);
  console.log(`${e.file}: three ${threeVersion}, ${e.times.length} time(s)` +
              (clip ? `, clip "${clip.name}" ${clip.duration.toFixed(3)} s` : '') +
              `, worst bone ${(worstBone * 1e3).toExponential(2)} mm` +
              (e.vertices ? `, worst vertex ${(worstVertex * 1e3).toExponential(2)} mm` : '') +
              (problems.length ? `  FAIL: ${problems.join('; ')}` : '  ok'));
  if (problems.length) failures++;
}
process.exit(failures ? 1 : 0);
