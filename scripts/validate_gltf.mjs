#!/usr/bin/env node
// Checks a .glb / .gltf with the Khronos glTF-Validator, the reference for what glTF 2.0
// allows. The validator is an npm package that scripts/setup installs into tools/ (not
// committed); SEMANTICMESH_TOOLS names another folder holding its node_modules.
//
//   node scripts/validate_gltf.mjs FILE.glb
//
// Prints the validator's JSON report on stdout and a one-line summary on stderr. Exit
// status: 0 no errors (warnings and infos allowed), 1 errors, 2 the file or the
// validator could not be loaded.
import { readFile } from 'node:fs/promises';
import { createRequire } from 'node:module';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

const here = path.dirname(fileURLToPath(import.meta.url));
const toolsDir = process.env.SEMANTICMESH_TOOLS || path.join(here, '..', 'tools');

if (process.argv.length !== 3) {
  console.error('usage: node scripts/validate_gltf.mjs FILE.glb');
  process.exit(2);
}
const file = process.argv[2];

let validator;
try {
  // Resolved from tools/ (its node_modules), wherever this script is run from.
  validator = createRequire(path.join(toolsDir, 'package.json'))('gltf-validator');
} catch (e) {
  console.error(`validate_gltf: the glTF validator is not installed in ${toolsDir}: ` +
                `run scripts/setup (${e.code || e.message})`);
  process.exit(2);
}

let data;
try {
  data = await readFile(file);
} catch (e) {
  console.error(`validate_gltf: cannot read ${file}: ${e.message}`);
  process.exit(2);
}

const report = await validator.validateBytes(new Uint8Array(data), {
  uri: path.basename(file),
  maxIssues: 0,  // all of them
  writeTimestamp: false,  // the same file gives the same report
  // A .gltf's buffers and images beside it; a GLB holds everything itself.
  externalResourceFunction: (uri) =>
      readFile(path.resolve(path.dirname(file), decodeURIComponent(uri)))
          .then((bytes) => new Uint8Array(bytes)),
});

const issues = report.issues;
console.log(JSON.stringify(report, null, 2));
console.error(`${file}: ${issues.numErrors} errors, ${issues.numWarnings} warnings, ` +
              `${issues.numInfos} infos, ${issues.numHints} hints`);
process.exit(issues.numErrors === 0 ? 0 : 1);
