#!/usr/bin/env bash
# make_osgb_tileset.sh SRC_TILESET DST_TILESET [--levels K]
#
# Turns a ContextCapture OBJ tile set (SRC/metadata.xml, SRC/Data/Tile_*/Tile_*.obj with
# its .mtl and texture) into an OSGB tile set built the way ContextCapture builds one,
# every .osgb written by OpenSceneGraph's own osgconv (never by hand):
#   DST/Data/Tile_X/Tile_X.osgb           root: a Group of two PagedLODs, one per half of
#                                         the tile's faces (the coarsest geometry inline)
#   DST/Data/Tile_X/Tile_X_L<n>_<h>.osgb  level n of half h, n = 16 .. 15+K: a PagedLOD
#                                         whose child 0 is this level's geometry and whose
#                                         FileName 1 is level n+1; level 15+K (the finest)
#                                         is the half's OBJ as it is, a leaf.
# Level n's geometry is the half simplified by osgconv --simplify 0.5^(15+K-n); the
# root's by 0.5^K. Textures are embedded (-O WriteImageHint=IncludeFile: the JPEG file's
# bytes inside the .osgb, as ContextCapture delivers them). metadata.xml is copied.
# Exit 2 when osgconv is missing (scripts/setup installs the openscenegraph package).
set -euo pipefail

usage() {
  echo "usage: make_osgb_tileset.sh SRC_TILESET DST_TILESET [--levels K]" >&2
  exit 1
}
[ $# -ge 2 ] || usage
src=$(cd "$1" && pwd)
dst=$2
levels=2
shift 2
while [ $# -gt 0 ]; do
  case $1 in
    --levels) [ $# -ge 2 ] || usage; levels=$2; shift 2 ;;
    *) usage ;;
  esac
done
[[ $levels =~ ^[1-9][0-9]*$ ]] || { echo "make_osgb_tileset: --levels must be >= 1" >&2; exit 1; }
command -v osgconv >/dev/null || {
  echo "make_osgb_tileset: osgconv not found (scripts/setup installs openscenegraph)" >&2
  exit 2
}
[ -f "$src/metadata.xml" ] || { echo "make_osgb_tileset: no $src/metadata.xml" >&2; exit 1; }

# osgconv's OBJ reader turns y-up models z-up unless told not to; ContextCapture's OBJ and
# OSGB tiles are both z-up. The plugin options go in one -O (a second -O replaces the
# first). Its messages (and "Data written to ...") are not wanted.
export OSG_NOTIFY_LEVEL=${OSG_NOTIFY_LEVEL:-FATAL}
conv() {
  osgconv -O "noRotation WriteImageHint=IncludeFile" "$@" >"$work/osgconv.log" 2>&1 ||
    { cat "$work/osgconv.log" >&2; echo "make_osgb_tileset: osgconv $* failed" >&2; return 1; }
}

first=16
finest=$((first + levels - 1))
mkdir -p "$dst/Data"
dst=$(cd "$dst" && pwd)
cp "$src/metadata.xml" "$dst/"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

# A PagedLOD as ContextCapture writes it, in OSG's ascii format: child 0 (this level's
# geometry) inline, loaded by osgconv from COARSE through a ProxyNode (its optimizer puts
# the loaded geometry in the ProxyNode's place), FileName 1 the finer file.
# OSG's ascii reader wants "#Ascii " (with the space), a generator name and version, and
# a UniqueID on every object.
id=0
plod() {  # plod COARSE FINER CENTER RADIUS
  id=$((id + 2))
  cat <<EOF
osg::PagedLOD {
  UniqueID $id
  CenterMode USER_DEFINED_CENTER
  UserCenter $3 $4
  RangeMode PIXEL_SIZE_ON_SCREEN
  RangeList 2 {
    0 400
    400 1e+30
  }
  DatabasePath FALSE
  RangeDataList 2 {
    ""
    "$2"
  }
  PriorityList 2 {
    0 1
    0 1
  }
  Children 1 {
    osg::ProxyNode {
      UniqueID $((id + 1))
      FileNames 1 {
        "$1"
      }
    }
  }
}
EOF
}
header() { printf '#Ascii Scene \n#Version 161\n#Generator make_osgb_tileset.sh 1\n\n'; }

for tile_dir in "$src"/Data/Tile_*/; do
  name=$(basename "$tile_dir")
  obj=$tile_dir/$name.obj
  [ -f "$obj" ] || continue
  out=$dst/Data/$name
  mkdir -p "$out"
  t=$work/$name
  mkdir -p "$t"
  # The .mtl and textures beside the halves, so that osgconv finds them from $t (and
  # IncludeFile can embed the texture file it names).
  find "$tile_dir" -maxdepth 1 -type f ! -name '*.obj' -exec cp {} "$t/" \;
  # Two halves: every line but the faces, and the first or second half of the faces.
  faces=$(grep -c '^f ' "$obj" || true)
  for h in 0 1; do
    awk -v h=$h -v n="$faces" '/^f /{k++; if ((k <= n / 2) == (h == 0)) print; next} {print}' \
      "$obj" >"$t/half$h.obj"
  done
  # A sphere around every vertex of the tile: the PagedLODs' centre and radius.
  read -r cx cy cz radius < <(awk '/^v /{for(i=2;i<=4;i++){if(!s||$i<lo[i])lo[i]=$i;if(!s||$i>hi[i])hi[i]=$i}s=1}
    END{r=0;for(i=2;i<=4;i++){c[i]=(lo[i]+hi[i])/2;r+=(hi[i]-lo[i])^2}
        printf "%.6f %.6f %.6f %.6f\n",c[2],c[3],c[4],sqrt(r)/2*1.01+0.01}' "$obj")
  center="$cx $cy $cz"
  (
    cd "$t"
    for h in 0 1; do
      conv "half$h.obj" "$out/${name}_L${finest}_$h.osgb"
      for ((n = finest - 1; n >= first - 1; n--)); do
        ratio=$(awk -v e=$((finest - n)) 'BEGIN{printf "%.6f", 0.5^e}')
        conv --simplify "$ratio" "half$h.obj" "coarse${n}_$h.osgb"
        [ $n -ge $first ] || continue
        { header; plod "coarse${n}_$h.osgb" "${name}_L$((n + 1))_$h.osgb" "$center" "$radius"; } \
          >"level${n}_$h.osgt"
        conv "level${n}_$h.osgt" "$out/${name}_L${n}_$h.osgb"
      done
    done
    {
      header
      echo "osg::Group {"
      echo "  UniqueID 1"
      echo "  Children 2 {"
      for h in 0 1; do
        plod "coarse$((first - 1))_$h.osgb" "${name}_L${first}_$h.osgb" "$center" "$radius"
      done
      echo "  }"
      echo "}"
    } >root.osgt
    conv root.osgt "$out/$name.osgb"
  )
done
