#!/usr/bin/env python3
"""Picks window spots on the Sceaux Castle facade (building "sceaux-facade" of
tests/data/sceaux_placements.geojson) and prints them as GeoJSON features, one per line.

    semanticmesh convert ../shared/data/sceaux/scene_mesh.ply /tmp/sceaux.obj
    tests/data/pick_sceaux_windows.py /tmp/sceaux.obj

On a 0.1-unit grid of (x, z) over the facade (which faces +y): the front surface there
(faces facing +y within 0.25 of the frontmost within 0.3 of the spot) is fitted by a
least-squares plane y = a + b x + c z; the spot is a candidate when every face under the
0.44 x 0.56 rectangle (the window plus a margin) near that plane is within 30 degrees of
its normal (the fusion refuses rims over faces turned more than 35). Candidates are taken
flattest first (RMS off the plane), keeping 0.1 between windows. Window 0.36 x 0.48, the
library window scaled by 0.3 x 0.34; normal = the plane's, up = +z made orthogonal.
Plain Python (no numpy): the mesh has 14,709 faces.
"""
import json
import math
import sys
from collections import defaultdict

W, H = 0.36, 0.48
CELL = 0.1


def sub(a, b):
    return (a[0] - b[0], a[1] - b[1], a[2] - b[2])


def cross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def norm(a):
    return math.sqrt(a[0] ** 2 + a[1] ** 2 + a[2] ** 2)


def solve3(a, b):
    m = [row[:] + [b[i]] for i, row in enumerate(a)]
    for i in range(3):
        p = max(range(i, 3), key=lambda r: abs(m[r][i]))
        m[i], m[p] = m[p], m[i]
        if abs(m[i][i]) < 1e-12:
            return None
        for r in range(3):
            if r != i:
                k = m[r][i] / m[i][i]
                for c in range(i, 4):
                    m[r][c] -= k * m[i][c]
    return [m[i][3] / m[i][i] for i in range(3)]


def main(obj):
    vertices, faces = [], []
    for line in open(obj):
        if line.startswith("v "):
            vertices.append(tuple(map(float, line.split()[1:4])))
        elif line.startswith("f "):
            faces.append(tuple(int(t.split("/")[0]) - 1 for t in line.split()[1:4]))
    normal, centre = [], []
    for f in faces:
        a, b, c = (vertices[i] for i in f)
        n = cross(sub(b, a), sub(c, a))
        length = norm(n) or 1
        normal.append((n[0] / length, n[1] / length, n[2] / length))
        centre.append(tuple((a[k] + b[k] + c[k]) / 3 for k in range(3)))
    grid = defaultdict(list)
    for i, c in enumerate(centre):
        grid[(math.floor(c[0] / CELL), math.floor(c[2] / CELL))].append(i)

    def faces_near(x, z, hx, hz):
        out = []
        for i in range(math.floor((x - hx) / CELL), math.floor((x + hx) / CELL) + 1):
            for j in range(math.floor((z - hz) / CELL), math.floor((z + hz) / CELL) + 1):
                out += [f for f in grid.get((i, j), [])
                        if abs(centre[f][0] - x) <= hx and abs(centre[f][2] - z) <= hz]
        return out

    candidates = []
    for x in (round(-4.2 + 0.1 * i, 2) for i in range(83)):
        for z in (round(-3.0 + 0.1 * j, 2) for j in range(49)):
            near = [f for f in faces_near(x, z, 0.3, 0.3) if normal[f][1] > 0.5]
            if len(near) < 10:
                continue
            front_y = max(centre[f][1] for f in near)
            front = [f for f in near if centre[f][1] > front_y - 0.25]
            s = [[0.0] * 3 for _ in range(3)]
            r = [0.0] * 3
            for f in front:
                c = centre[f]
                row = (1, c[0], c[2])
                for i in range(3):
                    r[i] += row[i] * c[1]
                    for j in range(3):
                        s[i][j] += row[i] * row[j]
            plane = solve3(s, r)
            if not plane:
                continue
            a, b, c = plane
            n = (-b, 1, -c)
            n = tuple(v / norm(n) for v in n)
            off = lambda f: centre[f][1] - (a + b * centre[f][0] + c * centre[f][2])
            under = [f for f in faces_near(x, z, 0.22 / max(n[1], 0.5), 0.28) if abs(off(f)) < 0.15]
            if len(under) < 8:
                continue
            if not all(sum(normal[f][k] * n[k] for k in range(3)) > math.cos(math.radians(30))
                       for f in under):
                continue
            rms = math.sqrt(sum(off(f) ** 2 for f in front) / len(front))
            candidates.append((rms, x, a + b * x + c * z, z, n))
    chosen = []
    for rms, x, y, z, n in sorted(candidates):
        if all(abs(x - o[1]) >= W + 0.1 or abs(z - o[3]) >= H + 0.1 for o in chosen):
            chosen.append((rms, x, y, z, n))
    chosen.sort(key=lambda o: (-o[3], o[1]))
    print(f"{len(candidates)} candidates, {len(chosen)} chosen", file=sys.stderr)
    for k, (rms, x, y, z, n) in enumerate(chosen):
        d = n[2]
        up = (-d * n[0], -d * n[1], 1 - d * n[2])
        up = tuple(v / norm(up) for v in up)
        feature = {"type": "Feature",
                   "geometry": {"type": "Point", "coordinates": [x, round(y, 4), z]},
                   "properties": {"id": "sceaux-f%02d" % (k + 1), "building": "sceaux-facade",
                                  "component": "window", "normal": [round(v, 4) for v in n],
                                  "up": [round(v, 4) for v in up], "width": W, "height": H,
                                  "expect": "fuse"}}
        print(json.dumps(feature, separators=(",", ":")) + ",")


if __name__ == "__main__":
    main(sys.argv[1])
