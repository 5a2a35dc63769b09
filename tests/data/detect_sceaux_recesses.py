#!/usr/bin/env python3
"""Finds the window recesses of the Sceaux Castle facade on a depth map and prints a window
placement at each as GeoJSON features, one per line followed by a comma (buildings
"sceaux-detected" and "sceaux-refine-detected" of tests/data/sceaux_placements.geojson):

    tests/data/detect_sceaux_recesses.py ../shared/data/sceaux/scene_mesh.ply \\
        --building sceaux-detected --prefix sceaux-d --png docs/results/sceaux_recesses_coarse.png
    tests/data/detect_sceaux_recesses.py ../shared/data/sceaux/scene_mesh_refine.ply \\
        --building sceaux-refine-detected --prefix sceaux-rd \\
        --png docs/results/sceaux_recesses_refine.png

The main facade faces +y and up is -z (the sky is at low z). The criterion:

1. Depth map. Every triangle facing +y (normal y > 0) is rasterized onto a 0.01-unit grid
   of (x, z), keeping the front-most y per cell: the surface a camera far out on +y sees.
   Cells no triangle covers are holes (no data).
2. Wall. The facade is turned about 8 degrees about z from the x axis, so y is detrended
   by its slope (r = y - b x - c z, b and c the area-weighted medians of -n_x/n_y and
   -n_z/n_y over the triangles within 25 degrees of +y). The wall in front of each cell is
   the grey-level closing of r by a 0.35 x 0.35 square (the maximum over the square, then
   the minimum over the same square; holes take no part): the square laid against the
   surface from the front. It spans the dents narrower or shorter than 0.35 and keeps the
   wall, its remaining slope and its steps (pavilions, wings) as they are; the frames and
   pilasters more than 0.35 apart do not lift it. Depth = wall - r (>= 0, > 0 recessed).
3. Recess. The cells deeper than 0.02, with the holes enclosed by the surface (not touching
   the grid's border, under 0.25 square units: glass not reconstructed), 4-connected. A
   component is a window recess when its bounding rectangle is 0.12-0.60 wide and
   0.25-1.00 tall (x, z), 1-4 times as tall as wide and at least 60 % filled, and its
   median depth is 0.03-0.08 (the README's 0.03-0.06 recesses; the dents among roofs,
   chimneys and dormers are deeper); a component too large, too little filled or too wide
   for its height is retried at depth thresholds 0.03, 0.04, 0.05 (recesses joined by
   shallower cells, e.g. a French window and the deep dent below it, come apart).
   And it must be set in a wall. In the band 0-0.12 outside the rectangle enlarged by the
   margin, the cells no deeper than 0.02 whose detrended y is within 0.05 of the wall the
   recess was measured against are fitted with a least-squares plane y = a + b x + c z
   (then two rounds dropping residuals beyond 2.5 RMS); that plane must face within
   25 degrees of +y, be within 6 degrees of vertical (not a roof) and fit within an RMS of
   0.025; and each side of the band (left, right, above, below) must be at least 75 %
   surface no more than 0.03 behind the plane (on the wall, or in front of it: a wing or
   a pavilion beside the window is fine; a roof beside a dormer or a hole is not). This
   leaves out the roofs, the dormers, the terraces, the ground and the building's sides.
4. Placement. The bounding rectangle enlarged by 0.04 per side (so the rim lands on the
   wall around the recess, not in its reveals); centre = the rectangle's centre on the
   wall plane of 3.; normal = that plane's unit normal (towards +y); up = -z made
   orthogonal to the normal (up is -z on this mesh); width, height = the rectangle's extent
   along x and along z, rounded to 0.01; "recess_depth" = the recess's median depth, to
   0.001. (Not "depth": in the placement format that is the component's own depth along
   the normal, and 0.03-0.06 would scale the library window's 0.17 by 0.2-0.4, mostly
   under the 0.25 the fusion accepts.)

The recesses are found by shape and depth alone, none by whether a fusion would accept a
window there. A door's recess (the central pavilion's) looks the same and is not told
apart. --png writes the depth map (white = on the wall, black = 0.08 deep or more, holes
dark blue, the placements' rectangles red; sky at the top, +x to the right). Plain
Python 3 (struct, zlib); a few seconds on the dense mesh (174,899 faces).
"""
import argparse
import json
import math
import struct
import sys
import time
import zlib
from collections import deque

CELL = 0.01              # depth-map cell (units)
FACADE_COS = math.cos(math.radians(25))   # triangles that set the facade's slope
CLOSE_HALF = (0.17, 0.17)  # half-size (x, z) of the closing rectangle
DEPTH_MIN = 0.02         # a recess cell is deeper than this
SPLIT_STEP, SPLIT_MAX = 0.01, 0.05   # deeper thresholds tried on a component too big
HOLE_MAX_AREA = 0.25     # enclosed holes up to this area belong to a recess
WIDTH = (0.12, 0.60)
HEIGHT = (0.25, 1.00)
ASPECT = (1.0, 4.0)      # height / width
FILL_MIN = 0.60
AREA_MIN = 0.015
MEDIAN_DEPTH = (0.03, 0.08)
MARGIN = 0.04            # per side, from the recess's bounding rectangle to the rim
RING = (0.0, 0.12)       # the wall band, outside the enlarged rectangle
SIDE_MIN = 0.75          # of each side of the band: surface on the wall or in front
WALL_COS = math.cos(math.radians(25))        # the wall plane faces within this of +y
WALL_TILT_SIN = math.sin(math.radians(6))    # and is this close to vertical (not a roof)
WALL_BAND = 0.05         # the wall plane is fitted to band cells this close to the wall
WALL_RMS_MAX = 0.025
WALL_TOL = 0.03          # a band cell at most this behind the plane is wall (or in front)
ROW_GAP = 0.25           # output order: rows of windows, top first, then left to right
PNG_WIDTH = 1400
DEPTH_BLACK = 0.08


def read_ply(path):
    """Vertices and triangles of a binary little-endian PLY with float32 x, y, z vertices
    and uint8/uint32 triangle lists; exits with a message on any other layout."""
    with open(path, "rb") as f:
        data = f.read()
    end = data.find(b"end_header\n")
    if not data.startswith(b"ply\n") or end < 0:
        sys.exit(f"{path}: not a PLY file (no 'ply' magic or no end_header)")
    header = data[:end].decode("ascii", "replace").split("\n")[1:]
    offset = end + len(b"end_header\n")
    elements = []
    for line in header:
        t = line.split()
        if not t or t[0] in ("comment", "obj_info"):
            continue
        if t[0] == "format":
            if t[1:] != ["binary_little_endian", "1.0"]:
                sys.exit(f"{path}: format {' '.join(t[1:])}, expected binary_little_endian 1.0")
        elif t[0] == "element":
            elements.append((t[1], int(t[2]), []))
        elif t[0] == "property" and elements:
            alias = {"float": "float32", "uchar": "uint8", "uint": "uint32"}
            elements[-1][2].append(tuple(alias.get(v, v) for v in t[1:]))
        else:
            sys.exit(f"{path}: unexpected header line {line!r}")
    expected = [("vertex", [("float32", "x"), ("float32", "y"), ("float32", "z")]),
                ("face", [("list", "uint8", "uint32", "vertex_indices")])]
    layout = [(name, props) for name, _, props in elements]
    if len(layout) != 2 or any(
            name != e[0] or [tuple(p) for p in props] != e[1]
            for (name, props), e in zip(layout, expected)):
        sys.exit(f"{path}: header {layout}, expected 'element vertex' with float32 x, y, z "
                 "then 'element face' with 'list uint8 uint32 vertex_indices'")
    nv, nf = elements[0][1], elements[1][1]
    if len(data) < offset + 12 * nv + 13 * nf:
        sys.exit(f"{path}: truncated (expected {nv} vertices and {nf} triangles)")
    xyz = struct.unpack_from(f"<{3 * nv}f", data, offset)
    vertices = [xyz[3 * i:3 * i + 3] for i in range(nv)]
    offset += 12 * nv
    faces = []
    for k in range(nf):
        n, a, b, c = struct.unpack_from("<BIII", data, offset + 13 * k)
        if n != 3:
            sys.exit(f"{path}: face {k} has {n} corners, expected triangles only")
        if max(a, b, c) >= nv:
            sys.exit(f"{path}: face {k} refers to vertex {max(a, b, c)} of {nv}")
        faces.append((a, b, c))
    return vertices, faces


def facade_slope(vertices, faces):
    """Area-weighted medians of -n_x/n_y and -n_z/n_y over the triangles facing +y."""
    sx, sz = [], []
    for a, b, c in faces:
        A, B, C = vertices[a], vertices[b], vertices[c]
        u = (B[0] - A[0], B[1] - A[1], B[2] - A[2])
        w = (C[0] - A[0], C[1] - A[1], C[2] - A[2])
        n = (u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0])
        length = math.sqrt(n[0] ** 2 + n[1] ** 2 + n[2] ** 2)
        if length > 0 and n[1] > FACADE_COS * length:
            sx.append((-n[0] / n[1], length))
            sz.append((-n[2] / n[1], length))

    def weighted_median(pairs):
        pairs.sort()
        half, acc = sum(w for _, w in pairs) / 2, 0.0
        for v, w in pairs:
            acc += w
            if acc >= half:
                return v
        return 0.0
    return weighted_median(sx), weighted_median(sz)


class Grid:
    def __init__(self, vertices):
        # Cell edges on multiples of CELL, so rectangles come out on round coordinates.
        self.x0 = math.floor(min(v[0] for v in vertices) / CELL) * CELL
        self.z0 = math.floor(min(v[2] for v in vertices) / CELL) * CELL
        self.nx = int((max(v[0] for v in vertices) - self.x0) / CELL) + 1
        self.nz = int((max(v[2] for v in vertices) - self.z0) / CELL) + 1

    def x(self, i):
        return self.x0 + (i + 0.5) * CELL

    def z(self, j):
        return self.z0 + (j + 0.5) * CELL


def rasterize(vertices, faces, g):
    """Front-most y per (x, z) cell over the triangles facing +y; None = hole."""
    Y = [None] * (g.nx * g.nz)
    for a, b, c in faces:
        A, B, C = vertices[a], vertices[b], vertices[c]
        ux, uy, uz = B[0] - A[0], B[1] - A[1], B[2] - A[2]
        wx, wy, wz = C[0] - A[0], C[1] - A[1], C[2] - A[2]
        ny = uz * wx - ux * wz
        if ny <= 0:
            continue
        det = -ny  # ux * wz - uz * wx
        i0 = max(0, math.ceil((min(A[0], B[0], C[0]) - g.x0) / CELL - 0.5))
        i1 = min(g.nx - 1, math.floor((max(A[0], B[0], C[0]) - g.x0) / CELL - 0.5))
        j0 = max(0, math.ceil((min(A[2], B[2], C[2]) - g.z0) / CELL - 0.5))
        j1 = min(g.nz - 1, math.floor((max(A[2], B[2], C[2]) - g.z0) / CELL - 0.5))
        for j in range(j0, j1 + 1):
            pz = g.z(j) - A[2]
            row = j * g.nx
            for i in range(i0, i1 + 1):
                px = g.x(i) - A[0]
                s = (px * wz - pz * wx) / det
                t = (ux * pz - uz * px) / det
                if s < -1e-9 or t < -1e-9 or s + t > 1 + 1e-9:
                    continue
                y = A[1] + s * uy + t * wy
                k = row + i
                if Y[k] is None or y > Y[k]:
                    Y[k] = y
    return Y


def running(values, r, take_max):
    """Maximum (or minimum) of values over [i - r, i + r], by a monotonic queue."""
    n, out, q = len(values), [0.0] * len(values), deque()
    for k in range(n + r):
        if k < n:
            v = values[k]
            if take_max:
                while q and values[q[-1]] <= v:
                    q.pop()
            else:
                while q and values[q[-1]] >= v:
                    q.pop()
            q.append(k)
        i = k - r
        if i >= 0:
            while q[0] < i - r:
                q.popleft()
            out[i] = values[q[0]]
    return out


def rect_filter(values, g, rx, rz, take_max):
    rows = []
    for j in range(g.nz):
        rows.extend(running(values[j * g.nx:(j + 1) * g.nx], rx, take_max))
    out = [0.0] * len(values)
    for i in range(g.nx):
        out[i::g.nx] = running(rows[i::g.nx], rz, take_max)
    return out


def depth_map(Y, g, slope):
    """Wall (closing of the detrended front surface) minus surface, per cell; None = hole."""
    b, c = slope
    r = [-math.inf if Y[j * g.nx + i] is None else Y[j * g.nx + i] - b * g.x(i) - c * g.z(j)
         for j in range(g.nz) for i in range(g.nx)]
    rx, rz = (round(h / CELL) for h in CLOSE_HALF)
    up = rect_filter(r, g, rx, rz, True)
    up = [math.inf if v == -math.inf else v for v in up]
    wall = rect_filter(up, g, rx, rz, False)
    return [None if Y[k] is None else wall[k] - r[k] for k in range(len(Y))]


def components(cells, g):
    """4-connected components of a set of cell indices, as lists of cell indices."""
    todo = set(cells)
    out = []
    for s in sorted(todo):
        if s not in todo:
            continue
        todo.discard(s)
        stack, comp = [s], []
        while stack:
            k = stack.pop()
            comp.append(k)
            i, j = k % g.nx, k // g.nx
            for q, ok in ((k - 1, i > 0), (k + 1, i < g.nx - 1), (k - g.nx, j > 0),
                          (k + g.nx, j < g.nz - 1)):
                if ok and q in todo:
                    todo.discard(q)
                    stack.append(q)
        out.append(comp)
    return out


def enclosed_holes(D, g):
    """Cells of the holes that do not touch the grid's border and are small."""
    out = set()
    for cells in components([k for k, d in enumerate(D) if d is None], g):
        if len(cells) * CELL * CELL > HOLE_MAX_AREA:
            continue
        if any(k % g.nx in (0, g.nx - 1) or k // g.nx in (0, g.nz - 1) for k in cells):
            continue
        out.update(cells)
    return out


def fit_plane(points, slope, level):
    """Least-squares y = a + b x + c z over the points whose detrended y is within WALL_BAND
    of level (so a step to a wing or a pavilion in the band does not tilt it), then two
    rounds dropping residuals beyond 2.5 RMS; returns (a, b, c, rms, kept) or None."""
    def solve(pts):
        n = len(pts)
        if n < 10:
            return None
        mx = sum(p[0] for p in pts) / n
        mz = sum(p[1] for p in pts) / n
        my = sum(p[2] for p in pts) / n
        sxx = sum((p[0] - mx) ** 2 for p in pts)
        szz = sum((p[1] - mz) ** 2 for p in pts)
        sxz = sum((p[0] - mx) * (p[1] - mz) for p in pts)
        sxy = sum((p[0] - mx) * (p[2] - my) for p in pts)
        szy = sum((p[1] - mz) * (p[2] - my) for p in pts)
        det = sxx * szz - sxz * sxz
        if abs(det) < 1e-12:
            return None
        b = (sxy * szz - szy * sxz) / det
        c = (szy * sxx - sxy * sxz) / det
        return my - b * mx - c * mz, b, c
    pts = [p for p in points if abs(p[2] - slope[0] * p[0] - slope[1] * p[1] - level) <= WALL_BAND]
    for _ in range(3):
        plane = solve(pts)
        if plane is None:
            return None
        a, b, c = plane
        res = [p[2] - (a + b * p[0] + c * p[1]) for p in pts]
        rms = math.sqrt(sum(e * e for e in res) / len(res))
        kept = [p for p, e in zip(pts, res) if abs(e) <= 2.5 * rms + 1e-9]
        if len(kept) == len(pts):
            break
        pts = kept
    return a, b, c, rms, len(pts)


def judge(cells, Y, D, g, slope):
    """Why a component is not a window recess (None if it is), its bounding rectangle, its
    wall plane and its median depth; split = whether a deeper threshold may separate it."""
    ii = [k % g.nx for k in cells]
    jj = [k // g.nx for k in cells]
    i0, i1, j0, j1 = min(ii), max(ii), min(jj), max(jj)
    w, h = (i1 - i0 + 1) * CELL, (j1 - j0 + 1) * CELL
    area = len(cells) * CELL * CELL
    depths = sorted(D[k] for k in cells if D[k] is not None)
    median = depths[len(depths) // 2] if depths else 0.0
    rect = (g.x0 + i0 * CELL, g.x0 + (i1 + 1) * CELL, g.z0 + j0 * CELL, g.z0 + (j1 + 1) * CELL)
    if w > WIDTH[1] or h > HEIGHT[1]:
        return "size %.2f x %.2f" % (w, h), rect, None, median, True
    if area / (w * h) < FILL_MIN:
        return "fill %.2f" % (area / (w * h)), rect, None, median, True
    if not ASPECT[0] <= h / w <= ASPECT[1]:
        return "aspect %.2f" % (h / w), rect, None, median, True
    if w < WIDTH[0] or h < HEIGHT[0]:
        return "size %.2f x %.2f" % (w, h), rect, None, median, False
    if not MEDIAN_DEPTH[0] <= median <= MEDIAN_DEPTH[1]:
        return "median depth %.3f" % median, rect, None, median, False
    # The band around the rectangle enlarged by the margin: its cells by side (0 left,
    # 1 right: the full height; 2 above (-z), 3 below (+z): the width), None off the grid.
    inner = round((MARGIN + RING[0]) / CELL)
    outer = round((MARGIN + RING[1]) / CELL)
    band = []
    for j in range(j0 - outer, j1 + outer + 1):
        for i in range(i0 - outer, i1 + outer + 1):
            if i0 - inner <= i <= i1 + inner and j0 - inner <= j <= j1 + inner:
                continue
            side = 0 if i < i0 - inner else 1 if i > i1 + inner else 2 if j < j0 else 3
            band.append((side, g.x(i), g.z(j),
                         j * g.nx + i if 0 <= i < g.nx and 0 <= j < g.nz else None))
    # The wall the depth map measured the recess against: its median detrended y there.
    level = sorted(Y[k] + D[k] - slope[0] * g.x(k % g.nx) - slope[1] * g.z(k // g.nx)
                   for k in cells if D[k] is not None)
    plane = fit_plane([(x, z, Y[k]) for _, x, z, k in band
                       if k is not None and D[k] is not None and D[k] <= DEPTH_MIN], slope,
                      level[len(level) // 2])
    if plane is None:
        return "no wall plane", rect, None, median, False
    a, b, c, rms = plane[:4]
    # Each side mostly surface on the wall or in front of it (a pavilion, a wing), not
    # behind it (a roof around a dormer) nor a hole.
    sides = [[0, 0] for _ in range(4)]
    for side, x, z, k in band:
        sides[side][0] += 1
        if k is not None and Y[k] is not None and Y[k] >= a + b * x + c * z - WALL_TOL:
            sides[side][1] += 1
    worst = min(range(4), key=lambda s: sides[s][1] / sides[s][0])
    if sides[worst][1] < SIDE_MIN * sides[worst][0]:
        return "%s of it %.0f %% wall or in front" % (
            ("left", "right", "above (-z)", "below (+z)")[worst],
            100 * sides[worst][1] / sides[worst][0]), rect, plane, median, False
    if 1 / math.sqrt(1 + b * b + c * c) < WALL_COS:
        return "wall turned %.0f degrees" % math.degrees(
            math.acos(1 / math.sqrt(1 + b * b + c * c))), rect, plane, median, False
    if abs(c) / math.sqrt(1 + b * b + c * c) > WALL_TILT_SIN:
        return "wall tilted %.0f degrees" % math.degrees(
            math.asin(abs(c) / math.sqrt(1 + b * b + c * c))), rect, plane, median, False
    if rms > WALL_RMS_MAX:
        return "wall rms %.3f" % rms, rect, plane, median, False
    return None, rect, plane, median, False


def detect(Y, D, g, slope):
    """Window recesses as (rectangle, wall plane, median depth), and the rejected
    components as (rectangle, reason)."""
    holes = enclosed_holes(D, g)
    found, rejected = [], []
    todo = [(DEPTH_MIN, cells) for cells in components(
        holes.union(k for k, d in enumerate(D) if d is not None and d > DEPTH_MIN), g)]
    while todo:
        threshold, cells = todo.pop()
        if len(cells) * CELL * CELL < AREA_MIN:
            continue
        why, rect, plane, median, split = judge(cells, Y, D, g, slope)
        if why is None:
            found.append((rect, plane, median))
        elif split and threshold + SPLIT_STEP <= SPLIT_MAX + 1e-9:
            # Perhaps recesses joined by shallower cells: their parts at a deeper threshold.
            t = threshold + SPLIT_STEP
            todo += [(t, part) for part in components(
                [k for k in cells if D[k] is None or D[k] > t], g)]
        else:
            rejected.append((rect, "%s (at depth %.2f)" % (why, threshold)))
    return found, rejected


def placement(rect, plane, median, ident, building):
    x0, x1, z0, z1 = rect[0] - MARGIN, rect[1] + MARGIN, rect[2] - MARGIN, rect[3] + MARGIN
    a, b, c = plane[:3]
    x, z = (x0 + x1) / 2, (z0 + z1) / 2
    n = (-b, 1.0, -c)
    length = math.sqrt(sum(v * v for v in n))
    n = tuple(v / length for v in n)
    up = (n[2] * n[0], n[2] * n[1], -1 + n[2] * n[2])  # -z minus its part along n
    length = math.sqrt(sum(v * v for v in up))
    up = tuple(v / length for v in up)
    return {"type": "Feature",
            "geometry": {"type": "Point",
                         "coordinates": [round(x, 4), round(a + b * x + c * z, 4), round(z, 4)]},
            "properties": {"id": ident, "building": building, "component": "window",
                           "normal": [round(v, 4) for v in n], "up": [round(v, 4) for v in up],
                           "width": round(x1 - x0, 2), "height": round(z1 - z0, 2),
                           "expect": "fuse", "recess_depth": round(median, 3)}}


def write_png(path, D, g, rects, rejected=()):
    """Grey by depth, holes dark blue, rectangles red (rejected ones orange); low z at the
    top (the sky), +x to the right, about PNG_WIDTH pixels wide."""
    scale = PNG_WIDTH / g.nx
    w, h = PNG_WIDTH, round(g.nz * scale)
    lut = {}
    img = []
    for py in range(h):
        j = min(g.nz - 1, int(py / scale))
        row = bytearray()
        for px in range(w):
            d = D[j * g.nx + min(g.nx - 1, int(px / scale))]
            if d is None:
                row += b"\x10\x18\x60"
            else:
                v = max(0, min(255, int(255 - d / DEPTH_BLACK * 255)))
                row += lut.setdefault(v, bytes((v, v, v)))
        img.append(row)

    def draw(rect, colour, thick):
        px0 = round((rect[0] - g.x0) / CELL * scale)
        px1 = round((rect[1] - g.x0) / CELL * scale)
        py0 = round((rect[2] - g.z0) / CELL * scale)
        py1 = round((rect[3] - g.z0) / CELL * scale)
        for t in range(thick):
            for px in range(px0, px1 + 1):
                for py in (py0 + t, py1 - t):
                    if 0 <= px < w and 0 <= py < h:
                        img[py][3 * px:3 * px + 3] = colour
            for py in range(py0, py1 + 1):
                for px in (px0 + t, px1 - t):
                    if 0 <= px < w and 0 <= py < h:
                        img[py][3 * px:3 * px + 3] = colour
    for rect in rejected:
        draw(rect, b"\xff\xa0\x00", 1)
    for rect in rects:
        draw(rect, b"\xff\x00\x00", 2)

    def chunk(kind, body):
        return (struct.pack(">I", len(body)) + kind + body
                + struct.pack(">I", zlib.crc32(kind + body) & 0xFFFFFFFF))
    raw = b"".join(b"\x00" + bytes(r) for r in img)
    with open(path, "wb") as f:
        f.write(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 2, 0, 0, 0))
                + chunk(b"IDAT", zlib.compress(raw, 9)) + chunk(b"IEND", b""))


def main():
    ap = argparse.ArgumentParser(
        description="Prints window placements (GeoJSON features) at the window recesses of the "
        "Sceaux facade's depth map; the criterion is in this file's docstring.")
    ap.add_argument("mesh", help="the Sceaux PLY (binary_little_endian, float32 x y z, triangles)")
    ap.add_argument("--building", required=True)
    ap.add_argument("--prefix", required=True, help="id prefix; ids are PREFIX01, PREFIX02, ...")
    ap.add_argument("--png", help="write the depth map with the placements drawn")
    ap.add_argument("--show-rejected", action="store_true",
                    help="also draw the rejected components in orange and list them on stderr")
    args = ap.parse_args()
    start = time.time()
    vertices, faces = read_ply(args.mesh)
    g = Grid(vertices)
    slope = facade_slope(vertices, faces)
    Y = rasterize(vertices, faces, g)
    D = depth_map(Y, g, slope)
    found, rejected = detect(Y, D, g, slope)
    # By rows of windows (centres less than ROW_GAP apart in z), the top row (low z, the
    # upper floor) first, each left to right.
    def z_centre(f):
        return (f[0][2] + f[0][3]) / 2
    found.sort(key=z_centre)
    rows = []
    for f in found:
        if rows and z_centre(f) - z_centre(rows[-1][-1]) < ROW_GAP:
            rows[-1].append(f)
        else:
            rows.append([f])
    found = [f for row in rows for f in sorted(row, key=lambda f: f[0][0])]
    features = [placement(rect, plane, median, "%s%02d" % (args.prefix, k + 1), args.building)
                for k, (rect, plane, median) in enumerate(found)]
    for feature in features:
        print(json.dumps(feature, separators=(",", ":")) + ",")
    if args.png:
        rects = [(f["geometry"]["coordinates"][0] - f["properties"]["width"] / 2,
                  f["geometry"]["coordinates"][0] + f["properties"]["width"] / 2,
                  f["geometry"]["coordinates"][2] - f["properties"]["height"] / 2,
                  f["geometry"]["coordinates"][2] + f["properties"]["height"] / 2)
                 for f in features]
        write_png(args.png, D, g, rects, [r for r, _ in rejected] if args.show_rejected else ())
    print("%s: %d vertices, %d faces; facade slope dy/dx %.3f, dy/dz %.3f; %d x %d cells of %.2f"
          % (args.mesh, len(vertices), len(faces), slope[0], slope[1], g.nx, g.nz, CELL),
          file=sys.stderr)
    print("%d recesses (%d components rejected):" % (len(found), len(rejected)), file=sys.stderr)
    for f, (rect, plane, median) in zip(features, found):
        p = f["properties"]
        print("  %s at x %.2f z %.2f: recess %.2f x %.2f, depth %.3f -> window %.2f x %.2f"
              % (p["id"], f["geometry"]["coordinates"][0], f["geometry"]["coordinates"][2],
                 rect[1] - rect[0], rect[3] - rect[2], median, p["width"], p["height"]),
              file=sys.stderr)
    if found:
        ws = [f["properties"]["width"] for f in features]
        hs = [f["properties"]["height"] for f in features]
        ds = [f["properties"]["recess_depth"] for f in features]
        print("  windows %.2f-%.2f wide, %.2f-%.2f tall, depth %.3f-%.3f"
              % (min(ws), max(ws), min(hs), max(hs), min(ds), max(ds)), file=sys.stderr)
    if args.show_rejected:
        for rect, why in rejected:
            print("  rejected x %.2f..%.2f z %.2f..%.2f: %s" % (rect + (why,)), file=sys.stderr)
    print("%.1f s" % (time.time() - start), file=sys.stderr)


if __name__ == "__main__":
    main()
