// Khronos glTF-Validator (npm gltf-validator) over every .glb/.gltf given on
// the command line (or in the folders given): each must have 0 errors and 0
// warnings. Infos and hints are printed, not failed on. Exit 1 otherwise.
//   node validate_gltf.mjs FILE_OR_DIR...
import fs from 'node:fs';
import path from 'node:path';
import validator from 'gltf-validator';

function gltfFiles(args) {
  const out = [];
  for (const a of args) {
    if (fs.statSync(a).isDirectory()) {
      for (const f of fs.readdirSync(a).sort())
        if (/\.(glb|gltf)$/.test(f)) out.push(path.join(a, f));
    } else {
      out.push(a);
    }
  }
  return out;
}

const files = gltfFiles(process.argv.slice(2));
if (files.length === 0) {
  console.error('validate_gltf: no .glb or .gltf files given');
  process.exit(1);
}
let failed = 0;
for (const file of files) {
  const report = await validator.validateBytes(new Uint8Array(fs.readFileSync(file)), {
    uri: path.basename(file),
    maxIssues: 0,
    writeTimestamp: false,
    externalResourceFunction: (uri) =>
      fs.promises.readFile(path.resolve(path.dirname(file), decodeURIComponent(uri)))
        .then((b) => new Uint8Array(b)),
  });
  const i = report.issues;
  const info = report.info || {};
  console.log(`${path.basename(file)}: errors=${i.numErrors} warnings=${i.numWarnings} ` +
              `infos=${i.numInfos} hints=${i.numHints} animations=${info.animationCount} ` +
              `maxInfluences=${info.maxInfluences} vertices=${info.totalVertexCount}`);
  for (const m of i.messages) console.log(`  ${m.severity === 0 ? 'ERROR' : m.severity === 1 ? 'WARNING' : 'info'} ${m.code} ${m.pointer ?? ''} ${m.message}`);
  if (i.numErrors > 0 || i.numWarnings > 0) failed++;
}
console.log(`validate_gltf: ${files.length - failed}/${files.length} files with 0 errors and 0 warnings`);
process.exit(failed ? 1 : 0);
