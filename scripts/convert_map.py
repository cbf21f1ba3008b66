#!/usr/bin/env python3
"""Convert occupancy maps into gatebot worlds (worlds/converted/, see its SOURCES.md).

Needs python3 with numpy, scipy (ndimage) and Pillow; PyYAML for pyrobosim worlds.

  convert_map.py image --image PNG --res M_PER_PX --window X Y W H --out FILE.toml
  convert_map.py pyrobosim --yaml WORLD.yaml --out FILE.toml [--window X Y W H]
  convert_map.py all --maps MAPS --out worlds/converted [--gatebot target/release/gatebot]

Window coordinates are metres in the image frame: origin at the image's bottom-left corner,
x right, y up (pyrobosim: the world's own frame).

The conversion (every world the same way):
 1. Each 5 cm cell of the window is sampled at 5 x 5 points (nearest source pixel); it is
    occupied when >= 30 % of its points are occupied, so a 1-px wall never vanishes. Pixel
    classes: value < --occupied-below is occupied, > --free-above is free, anything between
    is unknown and --unknown decides (default occupied: unseen space is solid). Outside the
    image is unknown.
 2. Specks, 8-connected occupied components smaller than 4 cells (0.01 m^2) or than 2 x 2
    source pixels, are dropped.
 3. Repeated until nothing changes: every occupied cell not inside a full 3 x 3 block is
    dilated by one cell (so everything is >= 0.15 m thick), and a closing with a 7 x 7 block,
    the window border counting as wall, fills every gap of 0.30 m or less (so every gap left
    is > 0.30 m, wider than the 0.25 m robot).
 4. Free space: cells with clearance >= 0.15 m (distance to any occupied cell or border,
    less half a cell diagonal) make the robot's space; its largest 8-connected component is
    kept, and free pockets not connected to it are filled (they are sealed off, so nothing
    the robot can sense changes); then step 3 again.
 5. Target: the cell of that component with the greatest clearance in the right third of
    the window (the top third if the window is taller than wide); start: the same in the
    opposite third; both need clearance >= 0.4 m. Heading: towards the target, rounded to
    15 degrees.
 6. The occupied cells are covered by axis-aligned rectangles, each >= 3 x 3 cells (greedy:
    grow a 3 x 3 block around the first uncovered cell, bottom-left first, in the order that
    covers more new cells; then drop rectangles covered by others). Rectangles may overlap.
    Each is one counter-clockwise obstacle polygon. The window's border is the arena.
A window is rejected when obstacles cover under 5 % of it, when the robot's space is under
15 % of it, or when there is no start or target.

`all` applies the fixed window rule of each source (IMAGE_SOURCES, PYRO_SOURCES), keeps each
world that passes `gatebot worlds --check --strict`, and notes in its header how many deep
pockets face away from the target when touching rectangles are checked as one polygon (the
per-rectangle check cannot see them).
"""
import argparse
import math
import os
import subprocess
import sys

import numpy as np
from scipy import ndimage

CELL = 0.05
SUB = 5
OCC_FRACTION = 0.3
SPECK_CELLS = 4
MIN_CELLS = 3          # 0.15 m >= 0.14 m
CLOSE_CELLS = 7        # fills gaps <= 6 cells = 0.30 m
PASS_CLEARANCE = 0.15  # robot radius 0.125 + margin
END_CLEARANCE = 0.40
MIN_SPACE_FRACTION = 0.15
MIN_OCCUPIED_FRACTION = 0.05
EIGHT = np.ones((3, 3), bool)


# ---------------------------------------------------------------- sampling


def sample_grid(is_occ, x, y, w, h):
    """Occupancy of the 5 cm cells of window (x, y, w, h). is_occ(X, Y) -> bool array for
    arrays of points (metres). Row 0 is the bottom row."""
    nx, ny = int(round(w / CELL)), int(round(h / CELL))
    off = (np.arange(SUB) + 0.5) / SUB * CELL
    xs = x + (np.arange(nx)[:, None] * CELL + off[None, :]).ravel()
    ys = y + (np.arange(ny)[:, None] * CELL + off[None, :]).ravel()
    X, Y = np.meshgrid(xs, ys)
    occ = is_occ(X, Y).astype(float)
    frac = occ.reshape(ny, SUB, nx, SUB).mean(axis=(1, 3))
    return frac >= OCC_FRACTION


def gridmap_gray(path):
    """An MRPT `.gridmap.gz` (COccupancyGridMap2D, 8-bit cells) as a grayscale image, row 0 at
    the top: each cell's log-odds (int8, > 0 free, < 0 occupied, 0 unknown) plus 128."""
    import gzip
    import struct
    d = gzip.open(path).read()
    p = 1 + (d[0] & 0x7F)  # the class name
    p += 2  # version, bits per cell
    sx, sy = struct.unpack("<II", d[p:p + 8])
    p += 8 + 20  # xmin, xmax, ymin, ymax, resolution (float32)
    cells = np.frombuffer(d[p:p + sx * sy], dtype=np.int8).reshape(sy, sx)
    return np.flipud(((cells.astype(float) + 128) / 255 * 255).astype(np.uint8))


def gray_of(path):
    """A map as a grayscale array (ints 0-255, row 0 at the top): an image, an MRPT gridmap,
    or the Robotics Toolbox's floor plan (`.mat`, 1 = wall)."""
    if str(path).endswith(".gridmap.gz"):
        return gridmap_gray(path).astype(int)
    if str(path).endswith(".mat"):
        from scipy.io import loadmat
        return (255 * (1 - loadmat(path)["floorplan"])).astype(np.uint8).astype(int)
    from PIL import Image
    return np.asarray(Image.open(path).convert("L")).astype(int)


def image_classes(path, occupied_below, free_above, unknown):
    """Per-pixel occupancy (True = occupied) of a grayscale image (or an MRPT gridmap), row 0
    at the top."""
    v = gray_of(path)
    occ = v < occupied_below
    free = v > free_above
    unk = ~occ & ~free
    return occ | (unk if unknown == "occupied" else False), bool(unknown == "occupied")


def image_sampler(cls, res, outside_occupied):
    H, W = cls.shape

    def is_occ(X, Y):
        c = np.floor(X / res).astype(int)
        r = H - 1 - np.floor(Y / res).astype(int)
        inside = (c >= 0) & (c < W) & (r >= 0) & (r < H)
        out = np.full(X.shape, outside_occupied)
        out[inside] = cls[r[inside], c[inside]]
        return out
    return is_occ


# ---------------------------------------------------------------- pyrobosim


def _pose(p):
    p = p or {}
    pos = p.get("position", {})
    yaw = 0.0
    rot = p.get("rotation_eul")
    if rot:
        yaw = float(rot.get("yaw", 0.0))
        if rot.get("angle_units", "radians") == "degrees":
            yaw = math.radians(yaw)
    return float(pos.get("x", 0.0)), float(pos.get("y", 0.0)), yaw


def _box(dims):
    w, h = dims
    return [(-w / 2, -h / 2), (w / 2, -h / 2), (w / 2, h / 2), (-w / 2, h / 2)]


def _transform(pts, x, y, yaw):
    c, s = math.cos(yaw), math.sin(yaw)
    return [(x + c * px - s * py, y + s * px + c * py) for px, py in pts]


def _centroid(pts):
    a = cx = cy = 0.0
    n = len(pts)
    for k in range(n):
        x0, y0 = pts[k]
        x1, y1 = pts[(k + 1) % n]
        cr = x0 * y1 - x1 * y0
        a += cr
        cx += (x0 + x1) * cr
        cy += (y0 + y1) * cr
    return cx / (3 * a), cy / (3 * a)


def _footprint(fp):
    """A footprint as ('poly', points) or ('circle', r), before the pose."""
    t = fp["type"]
    if t == "box":
        shape = ("poly", _box(fp["dims"]))
    elif t == "polygon":
        shape = ("poly", [tuple(p[:2]) for p in fp["coords"]])
    elif t == "circle":
        shape = ("circle", float(fp["radius"]))
    elif t == "mesh":
        # only the FIRST 2015 trash can of test_world: its mesh's 2-D hull is about
        # 0.57 x 0.64 m (vertices x 0.0254, y/z swapped); a 0.30 m circle stands for it
        shape = ("circle", 0.30)
    else:
        raise ValueError(f"footprint type {t}")
    if "offset" in fp:
        ox, oy = fp["offset"][:2]
        oyaw = fp["offset"][2] if len(fp["offset"]) > 2 else 0.0
        if shape[0] == "poly":
            shape = ("poly", _transform(shape[1], ox, oy, oyaw))
        else:
            shape = ("circle", shape[1], ox, oy)
    return shape


def pyrobosim_world(path):
    """Free regions (room polygons, hallway polylines with widths) and occupied furniture
    footprints of a pyrobosim world yaml, following pyrobosim 5.0.1's geometry."""
    import yaml
    data = yaml.safe_load(open(path))
    base = os.path.dirname(path)
    cats = {}
    files = data.get("metadata", {}).get("locations", [])
    for f in [files] if isinstance(files, str) else files:
        f = f.replace("$DATA", base).replace("$PWD", base)
        cats.update(yaml.safe_load(open(f)))
    rooms = {}
    for r in data["rooms"]:
        kind, pts = _footprint(r["footprint"])[:2]
        assert kind == "poly"
        if "pose" in r:
            px, py, pyaw = _pose(r["pose"])
            pts = _transform(pts, px, py, pyaw)
            pose = (px, py)
        else:
            pose = _centroid(pts)
        rooms[r["name"]] = dict(poly=pts, centroid=_centroid(pts), pose=pose,
                                wall=float(r.get("wall_width", 0.2)))
    halls = []
    for hw in data.get("hallways", []):
        a, b = rooms[hw["room_start"]], rooms[hw["room_end"]]
        method = hw.get("conn_method", "auto")
        off = float(hw.get("offset", 0.0))
        if method in ("auto", "angle"):
            (x0, y0), (x1, y1) = a["centroid"], b["centroid"]
            theta = math.atan2(y1 - y0, x1 - x0)
            length = math.hypot(x1 - x0, y1 - y0)
            if method == "angle":
                length *= math.cos(theta - float(hw["conn_angle"]))
                theta = float(hw["conn_angle"])
            c, s = math.cos(theta), math.sin(theta)
            p0 = (x0 - off * s, y0 + off * c)
            pts = [p0, (p0[0] + length * c, p0[1] + length * s)]
        else:
            pts = [tuple(p) for p in hw["conn_points"]]
        halls.append((pts, float(hw["width"]), float(hw.get("wall_width", 0.2))))
    furniture = []
    for loc in data.get("locations", []):
        x, y, yaw = _pose(loc.get("pose"))
        rel = (loc.get("pose") or {}).get("relative_to")
        if rel:
            rx, ry = rooms[rel]["pose"]
            x, y = x + rx, y + ry
        shape = _footprint(cats[loc["category"]]["footprint"])
        if shape[0] == "poly":
            furniture.append(("poly", _transform(shape[1], x, y, yaw)))
        else:
            cx, cy = (shape[2], shape[3]) if len(shape) > 2 else (0.0, 0.0)
            (gx, gy), = _transform([(cx, cy)], x, y, yaw)
            furniture.append(("circle", shape[1], gx, gy))
    return rooms, halls, furniture


def _in_poly(X, Y, pts):
    inside = np.zeros(X.shape, bool)
    n = len(pts)
    for k in range(n):
        x0, y0 = pts[k]
        x1, y1 = pts[(k + 1) % n]
        cond = (y0 > Y) != (y1 > Y)
        with np.errstate(divide="ignore", invalid="ignore"):
            xc = x0 + (Y - y0) * (x1 - x0) / (y1 - y0)
        inside ^= cond & (X < xc)
    return inside


def _near_polyline(X, Y, pts, r):
    near = np.zeros(X.shape, bool)
    for (x0, y0), (x1, y1) in zip(pts, pts[1:]):
        dx, dy = x1 - x0, y1 - y0
        t = np.clip(((X - x0) * dx + (Y - y0) * dy) / (dx * dx + dy * dy), 0, 1)
        near |= (X - x0 - t * dx) ** 2 + (Y - y0 - t * dy) ** 2 <= r * r
    return near


def pyrobosim_sampler(rooms, halls, furniture):
    """Occupied = outside every room and hallway (walls and the building's outside are
    solid), or inside a furniture footprint."""
    def is_occ(X, Y):
        free = np.zeros(X.shape, bool)
        for r in rooms.values():
            free |= _in_poly(X, Y, r["poly"])
        for pts, width, _ in halls:
            free |= _near_polyline(X, Y, pts, width / 2)
        occ = ~free
        for f in furniture:
            if f[0] == "poly":
                occ |= _in_poly(X, Y, f[1])
            else:
                occ |= (X - f[2]) ** 2 + (Y - f[3]) ** 2 <= f[1] ** 2
        return occ
    return is_occ


def pyrobosim_bbox(rooms, halls):
    """Bounding box of rooms and hallways with their walls, snapped out to 5 cm."""
    xs, ys = [], []
    for r in rooms.values():
        for x, y in r["poly"]:
            xs += [x - r["wall"], x + r["wall"]]
            ys += [y - r["wall"], y + r["wall"]]
    for pts, width, wall in halls:
        for x, y in pts:
            xs += [x - width / 2 - wall, x + width / 2 + wall]
            ys += [y - width / 2 - wall, y + width / 2 + wall]
    x0 = math.floor(min(xs) / CELL + 1e-9) * CELL
    y0 = math.floor(min(ys) / CELL + 1e-9) * CELL
    x1 = math.ceil(max(xs) / CELL - 1e-9) * CELL
    y1 = math.ceil(max(ys) / CELL - 1e-9) * CELL
    return x0, y0, x1 - x0, y1 - y0


# ---------------------------------------------------------------- grid processing


def drop_specks(occ, res=CELL):
    """Drops occupied components smaller than 4 cells or 2 x 2 source pixels."""
    lab, n = ndimage.label(occ, structure=EIGHT)
    if n == 0:
        return occ
    least = max(SPECK_CELLS, 4 * (res / CELL) ** 2)
    sizes = ndimage.sum(occ, lab, index=np.arange(1, n + 1))
    keep = np.concatenate([[False], sizes >= least - 1e-9])
    return keep[lab]


def _closing_walled(occ, k):
    p = k
    padded = np.pad(occ, p, constant_values=True)
    se = np.ones((k, k), bool)
    closed = ndimage.binary_erosion(ndimage.binary_dilation(padded, se), se, border_value=1)
    return closed[p:-p, p:-p] | occ


def _thin(occ):
    se = np.ones((MIN_CELLS, MIN_CELLS), bool)
    opened = ndimage.binary_opening(occ, se)
    return occ & ~opened


def regularise(occ):
    for _ in range(50):
        prev = occ
        occ = occ | ndimage.binary_dilation(_thin(occ), EIGHT)
        occ = _closing_walled(occ, CLOSE_CELLS)
        if np.array_equal(occ, prev):
            return occ
    raise RuntimeError("regularise did not converge")


def clearance(occ):
    """Metres from each cell centre to the nearest occupied cell or the border, less half a
    cell diagonal."""
    padded = np.pad(~occ, 1, constant_values=False)
    d = ndimage.distance_transform_edt(padded)[1:-1, 1:-1]
    return np.where(occ, 0.0, (d - math.sqrt(0.5)) * CELL)


def robot_space(occ):
    clr = clearance(occ)
    lab, n = ndimage.label(clr >= PASS_CLEARANCE, structure=EIGHT)
    if n == 0:
        return np.zeros_like(occ), clr
    sizes = ndimage.sum(np.ones_like(lab), lab, index=np.arange(1, n + 1))
    return lab == (1 + int(np.argmax(sizes))), clr


def fill_sealed(occ, space):
    lab, n = ndimage.label(~occ, structure=EIGHT)
    keep = np.unique(lab[space])
    keep = keep[keep > 0]
    return occ | ~np.isin(lab, keep)


def cover_rectangles(occ):
    """Rectangles (i0, i1, j0, j1), half-open cell ranges, each >= MIN_CELLS a side, whose
    union is exactly occ."""
    H, W = occ.shape
    S = np.zeros((H + 1, W + 1), int)
    S[1:, 1:] = occ.astype(int).cumsum(0).cumsum(1)

    def full(i0, i1, j0, j1):
        if i0 < 0 or j0 < 0 or i1 > H or j1 > W:
            return False
        return S[i1, j1] - S[i0, j1] - S[i1, j0] + S[i0, j0] == (i1 - i0) * (j1 - j0)

    covered = np.zeros_like(occ)
    rects = []

    def grow(r, order):
        i0, i1, j0, j1 = r
        changed = True
        while changed:
            changed = False
            for d in order:
                while True:
                    if d == "r" and full(i0, i1, j1, j1 + 1):
                        j1 += 1
                    elif d == "l" and full(i0, i1, j0 - 1, j0):
                        j0 -= 1
                    elif d == "u" and full(i1, i1 + 1, j0, j1):
                        i1 += 1
                    elif d == "d" and full(i0 - 1, i0, j0, j1):
                        i0 -= 1
                    else:
                        break
                    changed = True
        return i0, i1, j0, j1

    m = MIN_CELLS
    for i in range(H):
        for j in range(W):
            if not occ[i, j] or covered[i, j]:
                continue
            seed = None
            for di in range(m):
                for dj in range(m):
                    if full(i - di, i - di + m, j - dj, j - dj + m):
                        seed = (i - di, i - di + m, j - dj, j - dj + m)
                        break
                if seed:
                    break
            if seed is None:
                raise RuntimeError(f"cell {i},{j} is in no full {m}x{m} block")
            best = None
            for order in ("rlud", "udrl"):
                r = grow(seed, order)
                new = (~covered[r[0]:r[1], r[2]:r[3]]).sum()
                area = (r[1] - r[0]) * (r[3] - r[2])
                if best is None or (new, area) > best[0]:
                    best = ((new, area), r)
            r = best[1]
            covered[r[0]:r[1], r[2]:r[3]] = True
            rects.append(r)
    count = np.zeros(occ.shape, int)
    for r in rects:
        count[r[0]:r[1], r[2]:r[3]] += 1
    kept = []
    for r in sorted(rects, key=lambda r: (r[1] - r[0]) * (r[3] - r[2])):
        if count[r[0]:r[1], r[2]:r[3]].min() > 1:
            count[r[0]:r[1], r[2]:r[3]] -= 1
        else:
            kept.append(r)
    kept.sort(key=lambda r: (r[0], r[2]))
    assert np.array_equal(count > 0, occ)
    return kept


# ---------------------------------------------------------------- world


def convert(occ, res=CELL):
    """(world dict, None) or (None, reason) for an occupancy grid of a window whose source
    has `res` m/px."""
    occ = drop_specks(occ, res)
    occ = regularise(occ)
    space, _ = robot_space(occ)
    if not space.any():
        return None, "no free space the robot fits in"
    occ = regularise(fill_sealed(occ, space))
    space, clr = robot_space(occ)
    H, W = occ.shape
    if space.sum() < MIN_SPACE_FRACTION * H * W:
        return None, f"robot's space {space.sum() / (H * W):.0%} of the window < 15%"
    if occ.sum() < MIN_OCCUPIED_FRACTION * H * W:
        return None, f"obstacles cover {occ.sum() / (H * W):.0%} of the window < 5%"
    ii, jj = np.mgrid[0:H, 0:W]
    if W >= H:
        far, near = jj >= 2 * W / 3, jj < W / 3
    else:
        far, near = ii >= 2 * H / 3, ii < H / 3
    ends = []
    for half in (far, near):
        c = np.where(space & half, clr, -1.0)
        k = int(np.argmax(c))
        if c.flat[k] < END_CLEARANCE:
            return None, f"no cell >= {END_CLEARANCE} m clear in an outer third"
        i, j = divmod(k, W)
        ends.append(((j + 0.5) * CELL, (i + 0.5) * CELL, float(c.flat[k])))
    (tx, ty, tc), (sx, sy, sc) = ends
    heading = round(math.degrees(math.atan2(ty - sy, tx - sx)) / 15) * 15
    if heading <= -180:
        heading += 360
    rects = cover_rectangles(occ)
    return dict(width=W * CELL, height=H * CELL, start=(sx, sy, heading, sc),
                target=(tx, ty, tc), rects=rects, space=space.sum() / (H * W), occ=occ), None


def outlines(occ, target):
    """The outer outline (counter-clockwise, metres) of each 4-connected occupied component,
    holes filled: the shapes the rectangles make together. For the union diagnostic. None
    for a component that rings the target (the robot is inside it, as inside the arena) or
    touches itself at a vertex."""
    lab, n = ndimage.label(occ)
    ti, tj = int(target[1] / CELL), int(target[0] / CELL)
    polys = []
    for k in range(1, n + 1):
        m = ndimage.binary_fill_holes(lab == k)
        if m[ti, tj]:
            polys.append(None)
            continue
        p = np.pad(m, 1)
        nxt = {}
        # directed unit edges with the shape on the left (counter-clockwise)
        for i, j in zip(*np.nonzero(p[1:-1, 1:-1])):
            i, j = i + 1, j + 1
            x, y = j - 1, i - 1
            if not p[i - 1, j]:
                nxt.setdefault((x, y), []).append((x + 1, y))
            if not p[i, j + 1]:
                nxt.setdefault((x + 1, y), []).append((x + 1, y + 1))
            if not p[i + 1, j]:
                nxt.setdefault((x + 1, y + 1), []).append((x, y + 1))
            if not p[i, j - 1]:
                nxt.setdefault((x, y + 1), []).append((x, y))
        if any(len(v) > 1 for v in nxt.values()):
            polys.append(None)       # pinched at a vertex: not a simple polygon
            continue
        start = min(nxt)
        pts, cur = [start], nxt[start][0]
        while cur != start:
            pts.append(cur)
            cur = nxt[cur][0]
        simple = []
        for q in range(len(pts)):
            a, b, c = pts[q - 1], pts[q], pts[(q + 1) % len(pts)]
            if (b[0] - a[0]) * (c[1] - b[1]) - (b[1] - a[1]) * (c[0] - b[0]) != 0:
                simple.append((b[0] * CELL, b[1] * CELL))
        polys.append(simple)
    return polys


def union_check(gatebot, world, name):
    """Warnings of `gatebot worlds --check` (not strict) on the world with each occupied
    component as one outline polygon: what the per-rectangle check cannot see."""
    import tempfile
    polys = outlines(world["occ"], world["target"])
    good = [q for q in polys if q and len(q) <= 1000]
    w = dict(world, rects=[])
    text = world_toml(name + "-union", w, ["union diagnostic"])
    for q in good:
        text += "\n[[obstacle]]\npoints = [" + ", ".join(
            f"[{fmt(x)}, {fmt(y)}]" for x, y in q) + "]\n"
    with tempfile.NamedTemporaryFile("w", suffix=".toml", delete=False) as f:
        f.write(text)
    pr = subprocess.run([gatebot, "worlds", "--check", f.name], capture_output=True, text=True)
    os.unlink(f.name)
    out = (pr.stdout + pr.stderr).lower()
    return dict(components=len(polys), skipped=len(polys) - len(good),
                pockets_away=out.count("pocket"), loaded=pr.returncode == 0, text=out)


def fmt(v):
    s = f"{v:.3f}".rstrip("0").rstrip(".")
    return "0" if s in ("-0", "") else s


def world_toml(name, world, header):
    lines = [f"# {h}" if h else "#" for h in header]
    lines += [
        "# Converted by scripts/convert_map.py (rules in its docstring and SOURCES.md):",
        "# 5 cm grid, specks dropped, parts thickened to >= 0.15 m, gaps <= 0.30 m closed,",
        "# occupied cells merged into axis-aligned rectangles (one obstacle each, may overlap);",
        f"# target: most clearance in the {'right' if world['width'] >= world['height'] else 'top'}"
        f" third ({world['target'][2]:.2f} m clear); start: the same in the",
        f"# opposite third ({world['start'][3]:.2f} m clear), heading to the target rounded"
        " to 15 deg.",
        f"# {len(world['rects'])} obstacles; robot's free space {world['space']:.0%} of the arena.",
    ] + [f"# {u}" for u in world.get("union", [])] + [
        "",
        f'name = "{name}"',
        f"arena = {{ width = {fmt(world['width'])}, height = {fmt(world['height'])} }}",
        f"start = {{ x = {fmt(world['start'][0])}, y = {fmt(world['start'][1])}, "
        f"heading_deg = {fmt(world['start'][2])} }}",
        f"target = {{ x = {fmt(world['target'][0])}, y = {fmt(world['target'][1])} }}",
    ]
    for i0, i1, j0, j1 in world["rects"]:
        x0, x1, y0, y1 = (fmt(v * CELL) for v in (j0, j1, i0, i1))
        lines += ["", "[[obstacle]]",
                  f"points = [[{x0}, {y0}], [{x1}, {y0}], [{x1}, {y1}], [{x0}, {y1}]]"]
    return "\n".join(lines) + "\n"


# ---------------------------------------------------------------- the suite

IMAGE_SOURCES = [
    # key, image under --maps, m/px, occupied-below, free-above, unknown, window side, pitch,
    # header lines
    dict(key="mrpt-lab", image="mrpt/usr/share/mrpt/datasets/uwb_ro-localization_demo_map.gridmap.gz", res=0.04,
         occ=128, free=240, unknown="occupied", side=7.0, pitch=7.0,
         header=["Source: MRPT datasets/uwb_ro-localization_demo_map.gridmap.gz (Debian "
                 "mrpt-common 2.5.8),",
                 "BSD-3-Clause, (c) 2005-2023 Jose-Luis Blanco-Claraco, MAPIR group, "
                 "University of Malaga.",
                 "Lab room with two round obstacles; 0.04 m/cell; log-odds + 128 as "
                 "gray."]),
    dict(key="mrpt-campus", image="mrpt/usr/share/mrpt/datasets/2006-MalagaCampus.gridmap.gz", res=0.08,
         occ=128, free=128, unknown="occupied", side=8.0, pitch=64.0,
         header=["Source: MRPT datasets/2006-MalagaCampus.gridmap.gz (Debian mrpt-common "
                 "2.5.8),",
                 "BSD-3-Clause, (c) 2005-2023 Jose-Luis Blanco-Claraco, MAPIR group, "
                 "University of Malaga.",
                 "Outdoor campus map; 0.08 m/cell; log-odds + 128 as "
                 "gray."]),
    dict(key="mrpt-basic", image="mrpt/usr/share/mrpt/datasets/graphslam-engine-demos/"
         "basic_map.png", res=0.02, occ=64, free=200, unknown="occupied", side=None,
         pitch=None,
         header=["Source: MRPT datasets/graphslam-engine-demos/basic_map.png (Debian "
                 "mrpt-common 2.5.8),",
                 "BSD-3-Clause, (c) 2005-2023 Jose-Luis Blanco-Claraco, MAPIR group, "
                 "University of Malaga.",
                 "Hand-drawn room; its scale is not given: 0.02 m/px is an ASSUMPTION (the "
                 "room fits one arena)."]),
    dict(key="rtb-house", image="rtb-data/rtbdata/data/house.mat", res=0.045, occ=128,
         free=127, unknown="free", side=8.0, pitch=9.0,
         header=["Source: rtb-data 2.0.0 (PyPI) house.mat (floorplan), MIT, (c) Peter Corke.",
                 "House floor plan; its scale is not given: 0.045 m/px is an ASSUMPTION "
                 "(doorways 19 px ~ 0.86 m)."]),
]

PYRO_SOURCES = [
    dict(key="pyrobosim-rooms", yaml="pyrobosim/pyrobosim/data/test_world.yaml"),
    dict(key="pyrobosim-roscon", yaml="pyrobosim/pyrobosim/data/roscon_2024_workshop_world.yaml"),
]
PYRO_HEADER = ["Source: pyrobosim 5.0.1 (PyPI) data/{f}, MIT, (c) Sebastian Castro.",
               "Rooms and hallways free, everything else solid, furniture footprints from "
               "its location data."]


def grid_windows(cls_known, res, side, pitch):
    """Windows (x, y, side, side) on a grid of pitch `pitch` centred on the bounding box of
    the known pixels."""
    H, W = cls_known.shape
    rows, cols = np.where(cls_known)
    bx0, bx1 = cols.min() * res, (cols.max() + 1) * res
    by0, by1 = (H - 1 - rows.max()) * res, (H - rows.min()) * res
    out = []
    nx = int((bx1 - bx0 - side) // pitch) + 1
    ny = int((by1 - by0 - side) // pitch) + 1
    ox = bx0 + ((bx1 - bx0) - (side + (nx - 1) * pitch)) / 2
    oy = by0 + ((by1 - by0) - (side + (ny - 1) * pitch)) / 2
    ox, oy = round(ox / CELL) * CELL, round(oy / CELL) * CELL
    for r in range(ny):
        for c in range(nx):
            out.append((round(ox + c * pitch, 2), round(oy + r * pitch, 2), side, side))
    return out, (bx0, by0, bx1 - bx0, by1 - by0)


def known_mask(path, src):
    v = gray_of(path)
    if src["unknown"] == "free":
        return v < src["occ"]                # binary plan: box of the drawn lines
    return (v < src["occ"]) | (v > src["free"])


def check(gatebot, path):
    p = subprocess.run([gatebot, "worlds", "--check", path, "--strict"],
                       capture_output=True, text=True)
    return p.returncode == 0, (p.stdout + p.stderr).strip().splitlines()[-1:] or [""]


def run_all(args):
    os.makedirs(args.out, exist_ok=True)
    tried = kept = 0
    for src in IMAGE_SOURCES:
        path = os.path.join(args.maps, src["image"])
        cls, outside = image_classes(path, src["occ"], src["free"], src["unknown"])
        sampler = image_sampler(cls, src["res"], outside)
        km = known_mask(path, src)
        if src["side"] is None:   # one window: the known box, snapped out to 5 cm
            _, (bx, by, bw, bh) = grid_windows(km, src["res"], 0.0, 1.0)
            x0, y0 = math.floor(bx / CELL) * CELL, math.floor(by / CELL) * CELL
            x1, y1 = math.ceil((bx + bw) / CELL) * CELL, math.ceil((by + bh) / CELL) * CELL
            wins, box = [(round(x0, 2), round(y0, 2), round(x1 - x0, 2), round(y1 - y0, 2))], None
        else:
            wins, box = grid_windows(km, src["res"], src["side"], src["pitch"])
        print(f"{src['key']}: {len(wins)} windows"
              + (f" (known box {box[2]:.1f} x {box[3]:.1f} m)" if box else ""))
        n = 0
        for win in wins:
            tried += 1
            occ = sample_grid(sampler, *win)
            world, why = convert(occ, src["res"])
            tag = f"  window {win[0]:g} {win[1]:g} {win[2]:g} {win[3]:g}:"
            if world is None:
                print(tag, "rejected:", why)
                continue
            name = src["key"] if src["side"] is None else f"{src['key']}-{n + 1}"
            header = src["header"] + [
                f"Window x={win[0]:g} y={win[1]:g} w={win[2]:g} h={win[3]:g} m (image frame: "
                f"origin bottom-left), {src['res']} m/px;",
                f"pixels < {src['occ']} occupied, > {src['free']} free, others (unknown) "
                f"{src['unknown']}."]
            ok = write_checked(args, name, world, header, tag)
            n += ok
            kept += ok
    for src in PYRO_SOURCES:
        path = os.path.join(args.maps, src["yaml"])
        rooms, halls, furn = pyrobosim_world(path)
        win = pyrobosim_bbox(rooms, halls)
        tried += 1
        occ = sample_grid(pyrobosim_sampler(rooms, halls, furn), *win)
        world, why = convert(occ)
        tag = f"{src['key']}: window {win[0]:g} {win[1]:g} {win[2]:g} {win[3]:g}:"
        if world is None:
            print(tag, "rejected:", why)
            continue
        header = [PYRO_HEADER[0].format(f=os.path.basename(path)), PYRO_HEADER[1],
                  f"Window x={win[0]:g} y={win[1]:g} w={win[2]:g} h={win[3]:g} m (world "
                  f"frame; the world's box with walls), rasterised at 0.01 m."]
        kept += write_checked(args, src["key"], world, header, tag)
    print(f"tried {tried}, kept {kept}")


def write_checked(args, name, world, header, tag):
    out = os.path.join(args.out, name + ".toml")
    diag = ""
    if args.gatebot:
        u = union_check(args.gatebot, world, name)
        if u["loaded"]:
            diag = (f"; union of {u['components']} shapes: {u['pockets_away']} deep pockets "
                    f"facing away from the target ({u['skipped']} not checked)")
            world["union"] = [
                f"Touching rectangles make {u['components']} shapes; {u['pockets_away']} pocket(s) "
                "deeper than 0.30 m open away from",
                f"the target when they are checked as single polygons ({u['skipped']} shape(s) "
                "ring the robot: not checked)."]
        else:
            diag = f"; union world did not load: {u['text'][-200:]}"
    with open(out, "w") as f:
        f.write(world_toml(name, world, header))
    if args.gatebot:
        ok, msg = check(args.gatebot, out)
        if not ok:
            os.remove(out)
            print(tag, "rejected by gatebot worlds --check --strict:", msg[0])
            return 0
    print(tag, "->", out, f"({len(world['rects'])} obstacles{diag})")
    return 1


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    sub = ap.add_subparsers(dest="cmd", required=True)
    a = sub.add_parser("image")
    a.add_argument("--image", required=True)
    a.add_argument("--res", type=float, required=True, help="metres per pixel")
    a.add_argument("--window", type=float, nargs=4, required=True, metavar=("X", "Y", "W", "H"))
    a.add_argument("--occupied-below", type=int, default=128)
    a.add_argument("--free-above", type=int, default=128)
    a.add_argument("--unknown", choices=("occupied", "free"), default="occupied")
    a.add_argument("--out", required=True)
    a.add_argument("--name")
    p = sub.add_parser("pyrobosim")
    p.add_argument("--yaml", required=True)
    p.add_argument("--window", type=float, nargs=4, metavar=("X", "Y", "W", "H"))
    p.add_argument("--out", required=True)
    p.add_argument("--name")
    b = sub.add_parser("all")
    b.add_argument("--maps", required=True,
                   help="the sources unpacked as SOURCES.md says: MAPS/mrpt/usr/..., "
                   "MAPS/pyrobosim/pyrobosim/data/..., MAPS/rtb-data/...")
    b.add_argument("--out", default="worlds/converted")
    b.add_argument("--gatebot", default="target/release/gatebot",
                   help="checks each world, deletes it if it fails ('' to skip)")
    args = ap.parse_args()
    if args.cmd == "all":
        run_all(args)
        return
    if args.cmd == "image":
        cls, outside = image_classes(args.image, args.occupied_below, args.free_above,
                                     args.unknown)
        sampler, win = image_sampler(cls, args.res, outside), args.window
        header = [f"Source: {args.image}, {args.res} m/px, window {win}, unknown "
                  f"{args.unknown}."]
    else:
        rooms, halls, furn = pyrobosim_world(args.yaml)
        win = args.window or pyrobosim_bbox(rooms, halls)
        sampler = pyrobosim_sampler(rooms, halls, furn)
        header = [f"Source: {args.yaml}, window {win}."]
    for v in win[2:]:
        if abs(v / CELL - round(v / CELL)) > 1e-6:
            sys.exit("window sides must be multiples of 0.05 m")
    world, why = convert(sample_grid(sampler, *win), getattr(args, "res", CELL))
    if world is None:
        sys.exit(f"rejected: {why}")
    name = args.name or os.path.splitext(os.path.basename(args.out))[0]
    with open(args.out, "w") as f:
        f.write(world_toml(name, world, header))
    print(args.out, len(world["rects"]), "obstacles")


if __name__ == "__main__":
    main()
