#!/usr/bin/env node
// Checks a CityJSON file against the official CityJSON 2.0.2 JSON schemas (all seven,
// CC0) with ajv 8 and ajv-formats, which scripts/setup installs into tools/
// (SEMANTICMESH_TOOLS names another folder holding their node_modules). The schemas are
// read from SEMANTICMESH_CITYJSON_SCHEMAS, by default ../shared/cityjson-2.0.2 beside the
// repository.
//
//   node scripts/validate_cityjson.mjs FILE.city.json
//
// Prints each schema error (its JSON path and message) on stdout and a one-line summary
// on stderr. Exit status: 0 valid, 1 not valid, 2 the file, the schemas or ajv could not
// be loaded, 3 the schemas are not there (a test then skips: they are not in a clone).
import { readFile, readdir } from 'node:fs/promises';
import { existsSync } from 'node:fs';
import { createRequire } from 'node:module';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

const here = path.dirname(fileURLToPath(import.meta.url));
const toolsDir = process.env.SEMANTICMESH_TOOLS || path.join(here, '..', 'tools');
const schemaDir = process.env.SEMANTICMESH_CITYJSON_SCHEMAS ||
                  path.join(here, '..', '..', 'shared', 'cityjson-2.0.2');

if (process.argv.length !== 3) {
  console.error('usage: node scripts/validate_cityjson.mjs FILE.city.json');
  process.exit(2);
}
const file = process.argv[2];
if (!existsSync(path.join(schemaDir, 'cityjson.schema.json'))) {
  console.error(`validate_cityjson: no CityJSON 2.0.2 schemas in ${schemaDir}`);
  process.exit(3);
}

let Ajv, addFormats;
try {
  const require = createRequire(path.join(toolsDir, 'package.json'));
  Ajv = require('ajv');
  addFormats = require('ajv-formats');
} catch (e) {
  console.error(`validate_cityjson: ajv is not installed in ${toolsDir}: run scripts/setup ` +
                `(${e.code || e.message})`);
  process.exit(2);
}

let validate;
try {
  const ajv = new Ajv({ allErrors: true, strict: false });
  addFormats(ajv);
  for (const name of (await readdir(schemaDir)).filter((n) => n.endsWith('.schema.json')).sort())
    ajv.addSchema(JSON.parse(await readFile(path.join(schemaDir, name), 'utf8')));
  validate = ajv.getSchema('https://www.cityjson.org/schemas/2.0.2/cityjson.schema.json');
  if (!validate) throw new Error('cityjson.schema.json has another $id');
} catch (e) {
  console.error(`validate_cityjson: the schemas in ${schemaDir} do not load: ${e.message}`);
  process.exit(2);
}

let doc;
try {
  doc = JSON.parse(await readFile(file, 'utf8'));
} catch (e) {
  console.error(`validate_cityjson: cannot read ${file} as JSON: ${e.message}`);
  process.exit(2);
}
if (validate(doc)) {
  console.error(`validate_cityjson: ${file}: valid CityJSON 2.0.2`);
  process.exit(0);
}
for (const e of validate.errors) console.log(`${e.instancePath || '/'}: ${e.message}`);
console.error(`validate_cityjson: ${file}: ${validate.errors.length} schema error(s)`);
process.exit(1);
