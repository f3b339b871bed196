#!/usr/bin/env python3
"""Draws gripsim's built-in shapes into models/objects/<name>.txt (contour files, docs/design.md
§Contract).

The outlines are drawn for gripsim and only resemble the objects of the thesis (chapter 5
and appendix A). Every file is checked after writing (counter-clockwise, simple, no
repeated vertices, longest side 40-200 mm) and the script fails loudly otherwise.

    python3 tools/make_shapes.py              # regenerate models/objects/*.txt
    python3 tools/make_shapes.py --plot F.png # also draw them all (needs matplotlib)

Standard library only, so it runs with any Python 3.
"""

import argparse
import math
import os
import sys

STEP_MM = 1.5  # sampling of curved parts
MAX_VERTICES = 400
MIN_SIZE_MM, MAX_SIZE_MM = 40.0, 200.0


# ---------------------------------------------------------------------------------------
# Drawing helpers. Points are (x, y) tuples in mm.


def arc(cx, cy, r, a0, a1, step=STEP_MM, include_end=False):
    """Circular arc from angle a0 to a1 (radians, a1 > a0 is counter-clockwise)."""
    n = max(2, int(math.ceil(abs(a1 - a0) * r / step)))
    last = n + 1 if include_end else n
    return [(cx + r * math.cos(a0 + (a1 - a0) * i / n),
             cy + r * math.sin(a0 + (a1 - a0) * i / n)) for i in range(last)]


def ellipse_arc(cx, cy, a, b, t0, t1, step=STEP_MM, include_end=False):
    """Elliptic arc with semi-axes a (x) and b (y), parameter t from t0 to t1."""
    n = max(2, int(math.ceil(abs(t1 - t0) * max(a, b) / step)))
    last = n + 1 if include_end else n
    return [(cx + a * math.cos(t0 + (t1 - t0) * i / n),
             cy + b * math.sin(t0 + (t1 - t0) * i / n)) for i in range(last)]


def fillet(poly, radius):
    """Rounds every corner of a closed polygon with an arc of `radius` mm (a number or a
    per-vertex list; 0 keeps the corner sharp). Works for convex and concave corners."""
    n = len(poly)
    radii = radius if isinstance(radius, (list, tuple)) else [radius] * n
    out = []
    for i in range(n):
        p0, p1, p2 = poly[i - 1], poly[i], poly[(i + 1) % n]
        r = radii[i]
        if r <= 0:
            out.append(p1)
            continue
        ux, uy = _unit(p1[0] - p0[0], p1[1] - p0[1])
        vx, vy = _unit(p2[0] - p1[0], p2[1] - p1[1])
        turn = math.atan2(ux * vy - uy * vx, ux * vx + uy * vy)  # > 0: left (convex)
        t = r * math.tan(abs(turn) / 2)
        ax, ay = p1[0] - ux * t, p1[1] - uy * t
        side = 1 if turn > 0 else -1
        cx, cy = ax - side * uy * r, ay + side * ux * r
        a0 = math.atan2(ay - cy, ax - cx)
        out.extend(arc(cx, cy, r, a0, a0 + turn, include_end=True))
    return out


def catmull_rom(ctrl, corners=(), step=STEP_MM):
    """Closed centripetal Catmull-Rom curve through the control points, resampled about
    every `step` mm. Indices in `corners` stay sharp: the curve is split there."""
    n = len(ctrl)
    corners = sorted(set(c % n for c in corners))
    if not corners:
        # A closed curve: each span uses its neighbours on both sides.
        spans = [(ctrl[i - 1], ctrl[i], ctrl[(i + 1) % n], ctrl[(i + 2) % n]) for i in range(n)]
        return _sample_spans(spans, step)
    out = []
    for k, c in enumerate(corners):
        end = corners[(k + 1) % len(corners)]
        length = (end - c) % n or n
        chain = [ctrl[(c + j) % n] for j in range(length + 1)]
        # Mirror the end points so the chain's ends are not bent by the far side of a corner.
        first = (2 * chain[0][0] - chain[1][0], 2 * chain[0][1] - chain[1][1])
        last = (2 * chain[-1][0] - chain[-2][0], 2 * chain[-1][1] - chain[-2][1])
        ext = [first] + chain + [last]
        spans = [tuple(ext[i:i + 4]) for i in range(len(ext) - 3)]
        out.extend(_sample_spans(spans, step))
    return out


def _sample_spans(spans, step):
    pts = []
    for p0, p1, p2, p3 in spans:
        # Centripetal parametrisation (alpha 1/2) avoids cusps and loops within a span.
        t0 = 0.0
        t1 = t0 + math.dist(p0, p1) ** 0.5
        t2 = t1 + math.dist(p1, p2) ** 0.5
        t3 = t2 + math.dist(p2, p3) ** 0.5
        fine = [_cr_point(p0, p1, p2, p3, t0, t1, t2, t3, t1 + (t2 - t1) * j / 16)
                for j in range(17)]
        length = sum(math.dist(a, b) for a, b in zip(fine, fine[1:]))
        m = max(1, int(math.ceil(length / step)))
        for j in range(m):
            t = t1 + (t2 - t1) * j / m
            pts.append(_cr_point(p0, p1, p2, p3, t0, t1, t2, t3, t))
    return pts


def _cr_point(p0, p1, p2, p3, t0, t1, t2, t3, t):
    def lerp(a, b, ta, tb):
        if tb - ta < 1e-12:
            return a
        wa, wb = (tb - t) / (tb - ta), (t - ta) / (tb - ta)
        return (wa * a[0] + wb * b[0], wa * a[1] + wb * b[1])
    a1, a2, a3 = lerp(p0, p1, t0, t1), lerp(p1, p2, t1, t2), lerp(p2, p3, t2, t3)
    b1, b2 = lerp(a1, a2, t0, t2), lerp(a2, a3, t1, t3)
    return lerp(b1, b2, t1, t2)


def _unit(x, y):
    n = math.hypot(x, y)
    return x / n, y / n


def regular_polygon(n, circumradius, phase=0.0):
    return [(circumradius * math.cos(phase + 2 * math.pi * i / n),
             circumradius * math.sin(phase + 2 * math.pi * i / n)) for i in range(n)]


def mirror_x_axis(upper):
    """Closes a half outline drawn above the x axis (from +x to -x) with its mirror image."""
    lower = [(x, -y) for x, y in reversed(upper) if abs(y) > 1e-9]
    return upper + lower


# ---------------------------------------------------------------------------------------
# Shapes. Each returns (description, points); points are counter-clockwise and get centred
# on their area centroid later.


def disk():
    return "disk, radius 40 mm", arc(0, 0, 40, 0, 2 * math.pi, step=1.6)


def square():
    return "square, side 80 mm", [(-40, -40), (40, -40), (40, 40), (-40, 40)]


def triangle():
    return "equilateral triangle, side 100 mm", regular_polygon(3, 100 / math.sqrt(3), math.pi / 2)


def brick():
    return "brick, 120 x 60 mm rectangle", [(-60, -30), (60, -30), (60, 30), (-60, 30)]


def lshape():
    pts = [(0, 0), (100, 0), (100, 40), (40, 40), (40, 100), (0, 100)]
    return "L shape, 100 x 100 mm outer, arms 40 mm wide", pts


def nut():
    # Hexagon 80 mm across flats with the small corner rounding of a real nut.
    hexagon = regular_polygon(6, 80 / math.sqrt(3))
    return "hexagonal nut seen from above, 80 mm across flats (outer outline, no hole)", \
        fillet(hexagon, 3.0)


def star():
    # Five-pointed star, tips up; tips rounded more than the inner corners.
    outer, inner = 75.0, 75.0 * 0.42
    pts = []
    for i in range(10):
        r = outer if i % 2 == 0 else inner
        a = math.pi / 2 + i * math.pi / 5
        pts.append((r * math.cos(a), r * math.sin(a)))
    return "five-pointed star with rounded tips", fillet(pts, [5.0 if i % 2 == 0 else 2.0
                                                               for i in range(10)])


def bridge():
    # Long parallel top and bottom edges (two-finger grips), an elliptic arch cut out of the
    # bottom between two feet.
    w, h, arch_w, arch_h = 160.0, 60.0, 76.0, 34.0
    pts = [(-w / 2, 0), (-arch_w / 2, 0)]
    # Arch from the left foot over the top and down to the right foot: clockwise along the
    # ellipse, which is counter-clockwise around the solid.
    pts += ellipse_arc(0, 0, arch_w / 2, arch_h, math.pi, 0, include_end=True)[1:]
    pts += [(w / 2, 0), (w / 2, h), (-w / 2, h)]
    return "bridge: long parallel top and bottom edges, an arch cut out of the bottom", pts


def shazia():
    # After the Ponce-Faverjon test polygon: irregular, with four concave notches.
    pts = [(-50, -50), (-5, -50), (5, -34), (15, -50), (50, -44),
           (62, -10), (40, -4), (42, 12), (62, 16),
           (45, 50), (15, 48), (4, 27), (-8, 52),
           (-46, 45), (-40, 16), (-62, 6), (-63, -25)]
    return "Shazia: irregular polygon with several concave notches (after Ponce-Faverjon)", pts


def duck():
    # A duck seen from the side, facing right: body, tail up at the back, head, beak.
    ctrl = [(-40, -44), (0, -48), (35, -41), (54, -24), (56, -6), (44, 6),   # belly, chest
            (44, 18), (62, 17), (82, 23), (66, 30), (52, 35),                # throat, beak
            (45, 50), (30, 56), (15, 49), (11, 34), (6, 20),                 # head, neck
            (-20, 14), (-45, 17), (-66, 33), (-68, 14), (-63, -14), (-55, -34)]  # back, tail
    return "duck seen from the side: body, raised tail, head and beak", \
        catmull_rom(ctrl, corners=[8, 18])


def ghost():
    # Cartoon ghost: round head, slightly flared sides, wavy bottom of four lobes.
    r, top_y, bottom_y, half_w = 45.0, 20.0, -55.0, 48.0
    pts = arc(0, top_y, r, 0, math.pi)                     # head, right to left
    pts += [(-r - 1, top_y - 30), (-half_w, bottom_y)]     # left side
    lobes = 4
    n = 120
    for i in range(n):                                     # bottom, left to right
        x = -half_w + 2 * half_w * i / n
        phase = math.pi * lobes * i / n
        pts.append((x, bottom_y - 11 * abs(math.sin(phase))))
    pts += [(half_w, bottom_y), (r + 1, top_y - 30)]       # right side
    return "cartoon ghost: round head and a wavy bottom", pts


def rabbit():
    # A sitting rabbit seen from the side, facing right, with two long ears.
    ctrl = [(-45, -60), (0, -63), (34, -62), (44, -58), (42, -51), (28, -47),  # base, paw
            (24, -30), (29, -8), (38, 8), (50, 20), (53, 28), (46, 38),       # chest, nose
            (36, 44), (40, 64), (38, 88), (32, 100), (27, 88), (26, 66),      # front ear
            (24, 49), (17, 48), (10, 64), (2, 84), (-6, 95), (-7, 83),       # back ear
            (0, 63), (6, 44), (-3, 33), (-22, 22), (-44, 4),                  # back
            (-56, -22), (-64, -36), (-60, -52)]                               # rump, tail
    return "sitting rabbit seen from the side, with two long ears", catmull_rom(ctrl, step=1.8)


def spoon():
    # Oval bowl and a straight handle, 150 mm long; the handle stays wider than 15 mm.
    upper = [(72, 0), (69, 11), (58, 19), (43, 21.5), (28, 18), (18, 11), (8, 8.3),
             (-20, 9), (-50, 10.5), (-66, 11), (-74, 8), (-78, 0)]
    ctrl = mirror_x_axis(upper)
    return "spoon: oval bowl and a flat handle, 150 mm long", catmull_rom(ctrl)


def calliper():
    # Vernier calliper: beam, fixed jaws at the left, the slider with its jaws and thumb
    # screw; the jaws are open 10 mm.
    pts = [(-88, -40), (-80, -36), (-80, 0), (-70, 0), (-70, -36), (-62, -40),  # lower jaws
           (-55, -6), (-25, -6), (-25, 0), (95, 0), (95, 16), (-25, 16),        # slider, beam
           (-25, 24), (-38, 24), (-38, 29), (-46, 29), (-46, 24), (-64, 24),    # thumb screw
           (-67, 36), (-70, 36), (-70, 16), (-80, 16), (-80, 36), (-83, 36),    # upper jaws
           (-86, 16), (-95, 16), (-95, -4)]
    return "vernier calliper with its jaws, open 10 mm", pts


SHAPES = {
    "duck": duck, "bridge": bridge, "ghost": ghost, "rabbit": rabbit, "spoon": spoon,
    "star": star, "nut": nut, "calliper": calliper, "shazia": shazia,
    "disk": disk, "square": square, "triangle": triangle, "brick": brick, "lshape": lshape,
}


# ---------------------------------------------------------------------------------------
# Checks on the written files.


class ShapeError(Exception):
    pass


def signed_area_and_centroid(pts):
    a = cx = cy = 0.0
    for (x0, y0), (x1, y1) in zip(pts, pts[1:] + pts[:1]):
        c = x0 * y1 - x1 * y0
        a += c
        cx += (x0 + x1) * c
        cy += (y0 + y1) * c
    a /= 2
    if abs(a) < 1e-12:
        return 0.0, (0.0, 0.0)
    return a, (cx / (6 * a), cy / (6 * a))


def _segments_cross(p, q, r, s):
    """True if closed segments pq and rs touch or cross."""
    def orient(a, b, c):
        v = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])
        return 0 if abs(v) < 1e-12 else (1 if v > 0 else -1)

    def on_segment(a, b, c):
        return (min(a[0], b[0]) - 1e-12 <= c[0] <= max(a[0], b[0]) + 1e-12 and
                min(a[1], b[1]) - 1e-12 <= c[1] <= max(a[1], b[1]) + 1e-12)
    o1, o2, o3, o4 = orient(p, q, r), orient(p, q, s), orient(r, s, p), orient(r, s, q)
    if o1 != o2 and o3 != o4:
        return True
    return ((o1 == 0 and on_segment(p, q, r)) or (o2 == 0 and on_segment(p, q, s)) or
            (o3 == 0 and on_segment(r, s, p)) or (o4 == 0 and on_segment(r, s, q)))


def check(name, pts):
    n = len(pts)
    if n < 3 or n > MAX_VERTICES:
        raise ShapeError(f"{name}: {n} vertices, want 3..{MAX_VERTICES}")
    for i in range(n):
        if math.dist(pts[i], pts[(i + 1) % n]) < 1e-3 / 2:
            raise ShapeError(f"{name}: vertices {i} and {(i + 1) % n} coincide")
    area, _ = signed_area_and_centroid(pts)
    if area <= 0:
        raise ShapeError(f"{name}: signed area {area:.1f} mm^2, not counter-clockwise")
    # Non-adjacent edges must not touch (bounding boxes first, to keep it quick).
    edges = [(pts[i], pts[(i + 1) % n]) for i in range(n)]
    boxes = [(min(a[0], b[0]), max(a[0], b[0]), min(a[1], b[1]), max(a[1], b[1]))
             for a, b in edges]
    for i in range(n):
        for j in range(i + 2, n):
            if i == 0 and j == n - 1:
                continue
            bi, bj = boxes[i], boxes[j]
            if bi[1] < bj[0] or bj[1] < bi[0] or bi[3] < bj[2] or bj[3] < bi[2]:
                continue
            if _segments_cross(*edges[i], *edges[j]):
                raise ShapeError(f"{name}: edges {i} and {j} intersect")
    xs, ys = [p[0] for p in pts], [p[1] for p in pts]
    size = max(max(xs) - min(xs), max(ys) - min(ys))
    if not MIN_SIZE_MM <= size <= MAX_SIZE_MM:
        raise ShapeError(f"{name}: longest side {size:.1f} mm, want {MIN_SIZE_MM:.0f}-"
                         f"{MAX_SIZE_MM:.0f} mm")
    return area, (max(xs) - min(xs), max(ys) - min(ys))


def check_spoon_handle(pts):
    """A finger must fit on the handle: at least 15 mm wide between the end and the bowl."""
    for x in [-70 + 2 * i for i in range(40) if -70 + 2 * i <= 5]:
        ys = _crossings_at_x(pts, x)
        if len(ys) == 2 and ys[1] - ys[0] < 15.0:
            raise ShapeError(f"spoon: handle {ys[1] - ys[0]:.1f} mm wide at x = {x} mm")


def _crossings_at_x(pts, x):
    ys = []
    for (x0, y0), (x1, y1) in zip(pts, pts[1:] + pts[:1]):
        if (x0 - x) * (x1 - x) < 0:
            ys.append(y0 + (y1 - y0) * (x - x0) / (x1 - x0))
    return sorted(ys)


def read_contour(path):
    comments, pts = [], []
    with open(path) as f:
        for line in f:
            line = line.strip()
            if line.startswith("#"):
                comments.append(line)
            elif line:
                x, y = line.split()
                pts.append((float(x), float(y)))
    return comments, pts


# ---------------------------------------------------------------------------------------


def write_shape(out_dir, name, description, pts):
    area, (cx, cy) = signed_area_and_centroid(pts)
    if area < 0:
        pts = pts[::-1]
    pts = [(x - cx, y - cy) for x, y in pts]
    # Drop vertices that would repeat their predecessor once rounded.
    rounded = []
    for x, y in pts:
        p = (round(x, 3) + 0.0, round(y, 3) + 0.0)
        if not rounded or p != rounded[-1]:
            rounded.append(p)
    if len(rounded) > 1 and rounded[0] == rounded[-1]:
        rounded.pop()
    xs, ys = [p[0] for p in rounded], [p[1] for p in rounded]
    w, h = max(xs) - min(xs), max(ys) - min(ys)
    path = os.path.join(out_dir, name + ".txt")
    with open(path, "w") as f:
        f.write(f"# {description}\n")
        f.write(f"# {w:.0f} x {h:.0f} mm, {len(rounded)} vertices, counter-clockwise, centred "
                f"on the area centroid.\n")
        f.write("# Drawn for gripsim by tools/make_shapes.py; edit the script, not this file.\n")
        for x, y in rounded:
            f.write(f"{x:.3f} {y:.3f}\n")
    return path


def plot(shapes, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    cols = 5
    rows = (len(shapes) + cols - 1) // cols
    fig, axes = plt.subplots(rows, cols, figsize=(4 * cols, 4 * rows))
    for ax in axes.flat:
        ax.set_axis_off()
    for ax, (name, pts) in zip(axes.flat, shapes):
        xs, ys = [p[0] for p in pts] + [pts[0][0]], [p[1] for p in pts] + [pts[0][1]]
        ax.set_axis_on()
        ax.fill(xs, ys, color="#cfd8e8")
        ax.plot(xs, ys, "-", color="#203050", lw=0.8)
        ax.plot(xs[:-1], ys[:-1], ".", color="#c03020", ms=1.5)
        mx, my = (min(xs) + max(xs)) / 2, (min(ys) + max(ys)) / 2
        ax.set_xlim(mx - 105, mx + 105)  # one scale for all, so sizes compare
        ax.set_ylim(my - 105, my + 105)
        ax.set_aspect("equal")
        ax.grid(True, lw=0.3)
        ax.set_title(f"{name} ({len(pts)} vertices)")
    fig.tight_layout()
    fig.savefig(path, dpi=80)


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default=os.path.join(here, "..", "models", "objects"),
                    help="output directory (default models/objects)")
    ap.add_argument("--plot", metavar="PNG", help="also draw all shapes into this PNG")
    args = ap.parse_args()
    os.makedirs(args.out, exist_ok=True)
    written = []
    try:
        for name, make in SHAPES.items():
            description, pts = make()
            path = write_shape(args.out, name, description, pts)
            comments, back = read_contour(path)  # check what was written, as gripsim reads it
            area, (w, h) = check(name, back)
            if name == "spoon":
                check_spoon_handle(back)
            written.append((name, back))
            print(f"{name:9s} {w:6.1f} x {h:5.1f} mm  area {area:8.0f} mm^2  "
                  f"{len(back):3d} vertices  {comments[0][2:]}")
    except ShapeError as e:
        sys.exit(f"make_shapes: error: {e}")
    if args.plot:
        plot(written, args.plot)
        print(f"plotted to {args.plot}")


if __name__ == "__main__":
    main()
