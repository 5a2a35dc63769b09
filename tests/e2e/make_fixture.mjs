#!/usr/bin/env node
// Writes a minimal 3D Tiles 1.1 tileset for the end-to-end harness (check_tileset.mjs),
// by hand, with no dependencies: so the harness can be tested without the project's own
// writers.
//
//   node tests/e2e/make_fixture.mjs OUT_DIR
//
// OUT_DIR/tileset.json  one tile: a transform (east-north-up frame in Sceaux, 2.29 E
//                       48.778 N, 100 m above the ellipsoid -> ECEF), a box bounding volume
//                       and one content, building.glb
// OUT_DIR/building.glb  glTF 2.0 binary, one mesh primitive: a 10 m x 6 m wall (two
//                       triangles, feature 0) with a 1.2 m x 1.5 m window 5 cm in front of
//                       it (two triangles, feature 1). EXT_mesh_features gives the feature
//                       ids (_FEATURE_ID_0, FLOAT per vertex, like io/glb.hpp writes);
//                       EXT_structural_metadata a class with `semantic` (ENUM, UINT8, the
//                       CityGML names of core/semantic.hpp) and the STRING properties
//                       component_id, building_id, component, in one property table
//                       (bufferViews 8-byte aligned, string offsets UINT32).
// Positions are in glTF's y-up axes (x east, y up, z south), as 3D Tiles expects.
import fs from "node:fs";
import path from "node:path";

const out = process.argv[2];
if (!out || process.argv.length > 3 || out.startsWith("-")) {
  console.error("usage: node make_fixture.mjs OUT_DIR");
  process.exit(2);
}

// ---- the features ----------------------------------------------------------------
const semanticValues = [
  "WallSurface", "RoofSurface", "GroundSurface", "Window", "Door",
  "BuildingInstallation", "Unclassified",
];
const features = [
  { semantic: "WallSurface", component_id: "wall", building_id: "fixture_b0001", component: "" },
  { semantic: "Window", component_id: "window_0000", building_id: "fixture_b0001", component: "window" },
];

// ---- geometry: two quads, each two triangles with its own four vertices ------------
const quads = [
  { feature: 0, x: [-5, 5], y: [0, 6], z: 0 },          // wall
  { feature: 1, x: [-0.6, 0.6], y: [2, 3.5], z: 0.05 },  // window, in front (south)
];
const positions = [];
const normals = [];
const featureIds = [];
const indices = [];
for (const q of quads) {
  const base = positions.length / 3;
  for (const [x, y] of [[q.x[0], q.y[0]], [q.x[1], q.y[0]], [q.x[1], q.y[1]], [q.x[0], q.y[1]]]) {
    positions.push(x, y, q.z);
    normals.push(0, 0, 1);
    featureIds.push(q.feature);
  }
  indices.push(base, base + 1, base + 2, base, base + 2, base + 3);  // counter-clockwise seen from +z
}
const vertexCount = positions.length / 3;
const min = [0, 1, 2].map((a) => Math.min(...positions.filter((_, i) => i % 3 === a)));
const max = [0, 1, 2].map((a) => Math.max(...positions.filter((_, i) => i % 3 === a)));

// ---- binary buffer: every bufferView starts 8-byte aligned --------------------------
const chunks = [];
let byteLength = 0;
const bufferViews = [];
function addView(bytes, extra = {}) {
  const pad = (8 - (byteLength % 8)) % 8;
  if (pad) { chunks.push(Buffer.alloc(pad)); byteLength += pad; }
  bufferViews.push({ buffer: 0, byteOffset: byteLength, byteLength: bytes.length, ...extra });
  chunks.push(bytes);
  byteLength += bytes.length;
  return bufferViews.length - 1;
}
const f32 = (a) => Buffer.from(new Float32Array(a).buffer);
const u8 = (a) => Buffer.from(new Uint8Array(a).buffer);
const u16 = (a) => Buffer.from(new Uint16Array(a).buffer);
const u32 = (a) => Buffer.from(new Uint32Array(a).buffer);

const ARRAY_BUFFER = 34962;
const ELEMENT_ARRAY_BUFFER = 34963;
const bvPosition = addView(f32(positions), { target: ARRAY_BUFFER });
const bvNormal = addView(f32(normals), { target: ARRAY_BUFFER });
const bvFeature = addView(f32(featureIds), { target: ARRAY_BUFFER });
const bvIndex = addView(u16(indices), { target: ELEMENT_ARRAY_BUFFER });

// Property table columns (no target: they are not vertex data).
const tableProperties = {
  semantic: { values: addView(u8(features.map((f) => semanticValues.indexOf(f.semantic)))) },
};
for (const name of ["component_id", "building_id", "component"]) {
  const encoded = features.map((f) => Buffer.from(f[name], "utf8"));
  const offsets = [0];
  for (const e of encoded) offsets.push(offsets[offsets.length - 1] + e.length);
  tableProperties[name] = {
    values: addView(Buffer.concat(encoded)),
    stringOffsets: addView(u32(offsets)),
    stringOffsetType: "UINT32",
  };
}
const FLOAT = 5126;
const UNSIGNED_SHORT = 5123;

const gltf = {
  asset: { version: "2.0", generator: "SemanticMesh tests/e2e/make_fixture.mjs" },
  extensionsUsed: ["EXT_mesh_features", "EXT_structural_metadata"],
  scene: 0,
  scenes: [{ nodes: [0] }],
  nodes: [{ name: "fixture_b0001", mesh: 0 }],
  meshes: [{
    name: "fixture_b0001",
    primitives: [{
      attributes: { POSITION: 0, NORMAL: 1, _FEATURE_ID_0: 2 },
      indices: 3,
      material: 0,
      mode: 4,
      extensions: {
        EXT_mesh_features: {
          featureIds: [{ featureCount: features.length, attribute: 0, propertyTable: 0 }],
        },
      },
    }],
  }],
  materials: [{
    name: "plaster",
    pbrMetallicRoughness: { baseColorFactor: [0.8, 0.75, 0.65, 1], metallicFactor: 0, roughnessFactor: 1 },
    doubleSided: true,
  }],
  accessors: [
    { bufferView: bvPosition, componentType: FLOAT, count: vertexCount, type: "VEC3", min, max },
    { bufferView: bvNormal, componentType: FLOAT, count: vertexCount, type: "VEC3" },
    { bufferView: bvFeature, componentType: FLOAT, count: vertexCount, type: "SCALAR" },
    { bufferView: bvIndex, componentType: UNSIGNED_SHORT, count: indices.length, type: "SCALAR" },
  ],
  bufferViews,
  buffers: [{ byteLength }],
  extensions: {
    EXT_structural_metadata: {
      schema: {
        id: "semanticmesh_fixture",
        enums: {
          SemanticClass: {
            valueType: "UINT8",
            values: semanticValues.map((name, value) => ({ name, value })),
          },
        },
        classes: {
          building_part: {
            properties: {
              semantic: { type: "ENUM", enumType: "SemanticClass", required: true },
              component_id: { type: "STRING", required: true },
              building_id: { type: "STRING", required: true },
              component: { type: "STRING", required: true },
            },
          },
        },
      },
      propertyTables: [{ class: "building_part", count: features.length, properties: tableProperties }],
    },
  },
};

// ---- GLB container ----------------------------------------------------------------
function padTo4(buf, byte) {
  const pad = (4 - (buf.length % 4)) % 4;
  return pad ? Buffer.concat([buf, Buffer.alloc(pad, byte)]) : buf;
}
const json = padTo4(Buffer.from(JSON.stringify(gltf), "utf8"), 0x20);
const bin = padTo4(Buffer.concat(chunks), 0);
const header = Buffer.alloc(12);
header.writeUInt32LE(0x46546c67, 0);  // "glTF"
header.writeUInt32LE(2, 4);
header.writeUInt32LE(12 + 8 + json.length + 8 + bin.length, 8);
const chunkHeader = (length, type) => {
  const h = Buffer.alloc(8);
  h.writeUInt32LE(length, 0);
  h.writeUInt32LE(type, 4);
  return h;
};
const glb = Buffer.concat([
  header,
  chunkHeader(json.length, 0x4e4f534a), json,  // "JSON"
  chunkHeader(bin.length, 0x004e4942), bin,    // "BIN\0"
]);

// ---- tileset.json: ENU frame at the anchor -> ECEF (WGS84) ---------------------------
const lon = (2.29 * Math.PI) / 180;
const lat = (48.778 * Math.PI) / 180;
const height = 100;
const a = 6378137.0;
const e2 = 6.69437999014e-3;
const n = a / Math.sqrt(1 - e2 * Math.sin(lat) ** 2);
const p = [
  (n + height) * Math.cos(lat) * Math.cos(lon),
  (n + height) * Math.cos(lat) * Math.sin(lon),
  (n * (1 - e2) + height) * Math.sin(lat),
];
const east = [-Math.sin(lon), Math.cos(lon), 0];
const north = [-Math.sin(lat) * Math.cos(lon), -Math.sin(lat) * Math.sin(lon), Math.cos(lat)];
const up = [Math.cos(lat) * Math.cos(lon), Math.cos(lat) * Math.sin(lon), Math.sin(lat)];
const transform = [...east, 0, ...north, 0, ...up, 0, ...p, 1];  // column-major

// The box in the tile's z-up frame: glTF (x, y, z) is tile (x, -z, y).
const cx = (min[0] + max[0]) / 2, cy = -(min[2] + max[2]) / 2, cz = (min[1] + max[1]) / 2;
const hx = (max[0] - min[0]) / 2, hy = Math.max((max[2] - min[2]) / 2, 0.5), hz = (max[1] - min[1]) / 2;
const tileset = {
  asset: { version: "1.1", generator: "SemanticMesh tests/e2e/make_fixture.mjs" },
  geometricError: 50,
  root: {
    transform,
    boundingVolume: { box: [cx, cy, cz, hx, 0, 0, 0, hy, 0, 0, 0, hz] },
    geometricError: 0,
    refine: "REPLACE",
    content: { uri: "building.glb" },
  },
};

fs.mkdirSync(out, { recursive: true });
fs.writeFileSync(path.join(out, "building.glb"), glb);
fs.writeFileSync(path.join(out, "tileset.json"), JSON.stringify(tileset, null, 2) + "\n");
console.log(`make_fixture: wrote ${path.join(out, "tileset.json")} and building.glb (${glb.length} bytes, ` +
            `${features.length} features)`);
