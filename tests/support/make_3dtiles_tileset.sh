#!/usr/bin/env bash
# The 3D Tiles fixtures of test_io (tests/io/test_tiles3d.cpp), written by third-party
# tools so the reader is tested on files others wrote, never on hand-made binaries:
#
#   make_3dtiles_tileset.sh CONTEXTCAPTURE_DIR OUT_DIR TILES3D_FIXTURE TOOLS_BIN
#
# CONTEXTCAPTURE_DIR: an OBJ tile set (metadata.xml + Data/Tile_*/Tile_*.obj), e.g. from
# `semanticmesh synth`. TILES3D_FIXTURE: the tiles3d_fixture program (re-expresses it in
# one ENU frame, glTF axes: OUT_DIR/enu/). TOOLS_BIN: tools/node_modules/.bin (scripts/setup).
# Writes one tile set per variant, OUT_DIR/<variant>/tileset.json with a content per tile:
#   plain      gltfpack -noq                       (float positions and texcoords)
#   meshopt    gltfpack -noq -cc                   (EXT_meshopt_compression, float values)
#   exponential gltfpack -cc -vpf -vtf -vp 16      (meshopt's EXPONENTIAL filter: floats
#                                                   with 16-bit mantissas)
#   quantized  gltfpack -cc                        (meshopt + KHR_mesh_quantization: 14-bit
#                                                   positions, 12-bit texcoords)
#   draco      gltf-pipeline -d on plain           (KHR_draco_mesh_compression, 24-bit
#                                                   positions, 16-bit texcoords)
#   b3dm       3d-tiles-tools glbToB3dm on plain   (1.0 content); its tileset.json written
#              by 3d-tiles-tools createTilesetJson --cartographicPositionDegrees as well
#              (tileset_tool.json)
#   lod        the first tile under a coarse parent (gltfpack -noq -si 0.25): tileset.json
#              REPLACE, tileset_add.json ADD
# The root transform of every tileset.json is the ENU -> ECEF frame of enu/enu.json.
set -euo pipefail
[ $# -eq 4 ] || { echo "usage: $0 CONTEXTCAPTURE_DIR OUT_DIR TILES3D_FIXTURE TOOLS_BIN" >&2; exit 2; }
src=$1 out=$2 fixture=$3 bin=$4
for t in gltfpack gltf-pipeline 3d-tiles-tools; do
  [ -x "$bin/$t" ] || { echo "$0: $bin/$t missing: run scripts/setup" >&2; exit 1; }
done
mkdir -p "$out"
"$fixture" "$src" "$out/enu"

variants=(plain meshopt exponential quantized draco b3dm lod)
for v in "${variants[@]}"; do mkdir -p "$out/$v"; done
# A tool's output only when it fails (LOG: a file of its own per job).
quiet() { "$@" >"$LOG" 2>&1 || { cat "$LOG" >&2; return 1; }; }
convert_tile() {
  local obj=$1 name
  name=$(basename "$obj" .obj)
  LOG="$out/$name.log"
  quiet "$bin/gltfpack" -i "$obj" -o "$out/plain/$name.glb" -noq
  quiet "$bin/gltfpack" -i "$obj" -o "$out/meshopt/$name.glb" -noq -cc
  quiet "$bin/gltfpack" -i "$obj" -o "$out/exponential/$name.glb" -cc -vpf -vtf -vp 16
  quiet "$bin/gltfpack" -i "$obj" -o "$out/quantized/$name.glb" -cc
  quiet "$bin/gltf-pipeline" -i "$out/plain/$name.glb" -o "$out/draco/$name.glb" -d \
    --draco.quantizePositionBits 24 --draco.quantizeTexcoordBits 16
  quiet "$bin/3d-tiles-tools" glbToB3dm -f -i "$out/plain/$name.glb" -o "$out/b3dm/$name.b3dm"
  rm -f "$LOG"
}
# The tiles at once: the tools are mostly Node.js start-up, so this halves the time.
pids=()
names=()
for obj in "$out"/enu/*.obj; do
  names+=("$(basename "$obj" .obj)")
  convert_tile "$obj" &
  pids+=($!)
done
for p in "${pids[@]}"; do wait "$p"; done
LOG="$out/tool.log"
# Before our own tileset.json is there, or the tool would take it for content.
lonlat=$(node -p "require('$out/enu/enu.json').longitude_latitude_height.join(' ')")
# shellcheck disable=SC2086  # three numbers, one word each
quiet "$bin/3d-tiles-tools" createTilesetJson -f -i "$out/b3dm" -o "$out/b3dm/tileset_tool.json" \
  --cartographicPositionDegrees $lonlat
first=${names[0]}
quiet "$bin/gltfpack" -i "$out/enu/$first.obj" -o "$out/lod/coarse.glb" -noq -si 0.25
cp "$out/plain/$first.glb" "$out/lod/fine.glb"

# The tileset.json files: a root without content over one tile per content.
node - "$out" <<'JS'
const fs = require("fs");
const out = process.argv[2];
const enu = JSON.parse(fs.readFileSync(`${out}/enu/enu.json`, "utf8"));
const union = (boxes) => {
  const lo = [Infinity, Infinity, Infinity], hi = [-Infinity, -Infinity, -Infinity];
  for (const b of boxes)
    for (let k = 0; k < 3; ++k) {
      lo[k] = Math.min(lo[k], b[k] - b[3 + 4 * k]);
      hi[k] = Math.max(hi[k], b[k] + b[3 + 4 * k]);
    }
  const box = new Array(12).fill(0);
  for (let k = 0; k < 3; ++k) {
    box[k] = (lo[k] + hi[k]) / 2;
    box[3 + 4 * k] = (hi[k] - lo[k]) / 2;
  }
  return box;
};
const write = (file, version, root) =>
  fs.writeFileSync(file, JSON.stringify({asset: {version}, geometricError: 100, root}, null, 1));
const tiles = enu.tiles;
for (const [variant, ext] of [["plain", "glb"], ["meshopt", "glb"], ["exponential", "glb"],
                              ["quantized", "glb"], ["draco", "glb"], ["b3dm", "b3dm"]]) {
  // b3dm is 1.0 content: its tileset says 1.0 and uses `content.uri`; the others 1.1.
  write(`${out}/${variant}/tileset.json`, ext === "b3dm" ? "1.0" : "1.1", {
    transform: enu.transform, boundingVolume: {box: union(tiles.map((t) => t.box))},
    geometricError: 50, refine: "REPLACE",
    children: tiles.map((t) => ({boundingVolume: {box: t.box}, geometricError: 0,
                                 content: {uri: `${t.name}.${ext}`}}))});
}
const box = tiles[0].box;
for (const [file, refine] of [["tileset.json", "REPLACE"], ["tileset_add.json", "ADD"]]) {
  write(`${out}/lod/${file}`, "1.1", {
    transform: enu.transform, boundingVolume: {box}, geometricError: 8, refine,
    content: {uri: "coarse.glb"},
    children: [{boundingVolume: {box}, geometricError: 0, content: {uri: "fine.glb"}}]});
}
JS
rm -f "$out/tool.log"
