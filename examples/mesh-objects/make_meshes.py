#!/usr/bin/python3
"""Writes the mesh8 in-hand object set: eight Wavefront OBJ meshes (+ MTL files with Kd
colours) and the mop-object-set document mesh8.json, all next to this script.

The objects are built from a few closed primitives (surfaces of revolution, extrusions, swept
tubes, boxes); every primitive is checked to be a closed, consistently oriented surface with
outward normals before anything is written.  Coordinates are written in millimetres (the set
document scales them by 0.001), in the model frame of docs/formats.md: z up, resting on z = 0,
origin at the centre of the resting face.

Deterministic: the same numpy gives byte-identical files.  Usage: /usr/bin/python3 make_meshes.py
"""

import json
import math
import os
import sys

import numpy as np

OUT_DIR = os.path.dirname(os.path.abspath(__file__))
SET_NAME = "mesh8"
MAX_TRIANGLES = 5000
SIZE_RANGE_MM = (60.0, 120.0)  # largest bounding-box edge, iCub hand


# ---------------------------------------------------------------------------------------------
# Materials (diffuse colour, specular, shininess).  Pairs of objects share their main colours.
# ---------------------------------------------------------------------------------------------

MATERIALS = {
    # pink + brown: donut, teapot
    "dough": ((0.76, 0.52, 0.28), 0.05, 10),
    "icing": ((0.94, 0.46, 0.64), 0.25, 40),
    "glaze_pink": ((0.92, 0.47, 0.63), 0.45, 70),
    "glaze_brown": ((0.50, 0.30, 0.15), 0.45, 70),
    # white + red: rocket, capsule
    "white": ((0.92, 0.92, 0.90), 0.30, 40),
    "red": ((0.84, 0.11, 0.09), 0.30, 40),
    "blue": ((0.12, 0.28, 0.82), 0.30, 40),
    # yellow-green: pear, star
    "pear_skin": ((0.74, 0.78, 0.24), 0.15, 25),
    "stem": ((0.38, 0.24, 0.10), 0.05, 10),
    "leaf": ((0.16, 0.48, 0.14), 0.20, 30),
    # ivory + black: die and its twin
    "ivory": ((0.93, 0.90, 0.80), 0.20, 30),
    "black": ((0.06, 0.06, 0.07), 0.30, 40),
    "orange": ((0.96, 0.45, 0.06), 0.30, 40),
}


# ---------------------------------------------------------------------------------------------
# Geometry: a Surface is one closed shell (positions, per-vertex normals, triangles, a material
# name per triangle).
# ---------------------------------------------------------------------------------------------

class Surface:
    def __init__(self, name):
        self.name = name
        self.pos = []
        self.nrm = []
        self.tris = []
        self.mats = []

    def vertex(self, p, n):
        n = np.asarray(n, dtype=float)
        n = n / np.linalg.norm(n)
        self.pos.append(np.asarray(p, dtype=float))
        self.nrm.append(n)
        return len(self.pos) - 1

    def tri(self, a, b, c, mat):
        pa, pb, pc = self.pos[a], self.pos[b], self.pos[c]
        if np.linalg.norm(np.cross(pb - pa, pc - pa)) < 1e-9:
            return  # degenerate (at a pole of a revolve)
        self.tris.append((a, b, c))
        self.mats.append(mat)

    def transform(self, R=None, t=(0.0, 0.0, 0.0)):
        R = np.eye(3) if R is None else np.asarray(R, dtype=float)
        assert np.linalg.det(R) > 0.999, "rigid rotations only"
        t = np.asarray(t, dtype=float)
        self.pos = [R @ p + t for p in self.pos]
        self.nrm = [R @ n for n in self.nrm]
        return self


def rot_x(deg):
    c, s = math.cos(math.radians(deg)), math.sin(math.radians(deg))
    return np.array([[1, 0, 0], [0, c, -s], [0, s, c]])


def rot_y(deg):
    c, s = math.cos(math.radians(deg)), math.sin(math.radians(deg))
    return np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])


def rot_z(deg):
    c, s = math.cos(math.radians(deg)), math.sin(math.radians(deg))
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])


def catmull_rom(points, samples_per_span=4):
    """Smooth polyline through the control points (uniform Catmull-Rom, ends clamped)."""
    P = np.asarray(points, dtype=float)
    out = [P[0]]
    for i in range(len(P) - 1):
        p0 = P[max(i - 1, 0)]
        p1, p2 = P[i], P[i + 1]
        p3 = P[min(i + 2, len(P) - 1)]
        for k in range(1, samples_per_span + 1):
            s = k / samples_per_span
            q = 0.5 * ((2 * p1) + (-p0 + p2) * s + (2 * p0 - 5 * p1 + 4 * p2 - p3) * s * s +
                       (-p0 + 3 * p1 - 3 * p2 + p3) * s ** 3)
            out.append(q)
    return [tuple(q) for q in out]


def revolve(name, profile, segments, material, crease_deg=35.0, closed=False):
    """Surface of revolution about z.  `profile` is [(r, z), ...]; an open profile starts and
    ends on the axis (r = 0), walked so that the material lies on its right (bottom centre ->
    outside up -> top centre); a closed profile is a loop walked counter-clockwise in the (r, z)
    plane.  `material(k, angle_rad, r, z)` names the material of the faces of profile segment k
    at an angle (r, z: the segment's midpoint)."""
    P = [(float(r), float(z)) for r, z in profile]
    m = len(P)
    nseg = m if closed else m - 1
    seg_n = []
    for k in range(nseg):
        (r0, z0), (r1, z1) = P[k], P[(k + 1) % m]
        d = np.array([r1 - r0, z1 - z0])
        length = np.linalg.norm(d)
        assert length > 0, f"{name}: repeated profile point {k}"
        seg_n.append(np.array([d[1], -d[0]]) / length)  # outward: tangent turned clockwise
    cos_crease = math.cos(math.radians(crease_deg))

    def end_normal(k, at_start):
        """Normal of segment k at its start or end point (smoothed unless a crease)."""
        own = seg_n[k]
        j = k - 1 if at_start else k + 1
        idx = k if at_start else (k + 1) % m
        if not closed and P[idx][0] == 0.0:  # on the axis: the normal is the axis
            return np.array([0.0, 1.0 if own[1] > 0 else -1.0])
        if closed:
            j %= nseg
        elif j < 0 or j >= nseg:
            return own
        other = seg_n[j]
        if float(own @ other) < cos_crease:
            return own
        n = own + other
        return n / np.linalg.norm(n)

    angles = [2 * math.pi * j / segments for j in range(segments)]
    surf = Surface(name)
    for k in range(nseg):
        ends = []
        for at_start, idx in ((True, k), (False, (k + 1) % m)):
            r, z = P[idx]
            n2 = end_normal(k, at_start)
            ring = []
            for a in angles:
                c, s = math.cos(a), math.sin(a)
                ring.append(surf.vertex((r * c, r * s, z), (n2[0] * c, n2[0] * s, n2[1])))
            ends.append(ring)
        s_ring, e_ring = ends
        rm = 0.5 * (P[k][0] + P[(k + 1) % m][0])
        zm = 0.5 * (P[k][1] + P[(k + 1) % m][1])
        for j in range(segments):
            j1 = (j + 1) % segments
            mat = material(k, 2 * math.pi * (j + 0.5) / segments, rm, zm)
            # (start_j, start_j1, end_j1) and (start_j, end_j1, end_j): normal = e_angle x e_profile
            surf.tri(s_ring[j], s_ring[j1], e_ring[j1], mat)
            surf.tri(s_ring[j], e_ring[j1], e_ring[j], mat)
    return surf


def const(mat):
    return lambda *args: mat


def prism(name, outline, z0, z1, side_material, cap_material, centre=None):
    """Straight prism over a counter-clockwise outline [(x, y), ...] from z0 to z1; caps are
    fans from `centre` (default the vertex mean; the outline must be star-shaped from it).
    `side_material(k)` for the side over edge k, `cap_material(k)` for the cap triangles over
    edge k."""
    O = [np.array(p, dtype=float) for p in outline]
    m = len(O)
    area = 0.5 * sum(O[k][0] * O[(k + 1) % m][1] - O[(k + 1) % m][0] * O[k][1] for k in range(m))
    assert area > 0, f"{name}: outline must be counter-clockwise"
    c = np.mean(O, axis=0) if centre is None else np.asarray(centre, dtype=float)
    surf = Surface(name)
    for k in range(m):
        a, b = O[k], O[(k + 1) % m]
        e = b - a
        n = (e[1], -e[0], 0.0)
        v = [surf.vertex((a[0], a[1], z0), n), surf.vertex((b[0], b[1], z0), n),
             surf.vertex((b[0], b[1], z1), n), surf.vertex((a[0], a[1], z1), n)]
        mat = side_material(k)
        surf.tri(v[0], v[1], v[2], mat)
        surf.tri(v[0], v[2], v[3], mat)
    top_c = surf.vertex((c[0], c[1], z1), (0, 0, 1))
    bot_c = surf.vertex((c[0], c[1], z0), (0, 0, -1))
    top = [surf.vertex((p[0], p[1], z1), (0, 0, 1)) for p in O]
    bot = [surf.vertex((p[0], p[1], z0), (0, 0, -1)) for p in O]
    for k in range(m):
        k1 = (k + 1) % m
        surf.tri(top_c, top[k], top[k1], cap_material(k))
        surf.tri(bot_c, bot[k1], bot[k], cap_material(k))
    return surf


def box(name, lo, hi, material):
    """Axis-aligned box, flat-shaded."""
    lo, hi = np.asarray(lo, float), np.asarray(hi, float)
    surf = Surface(name)
    for axis in range(3):
        for sign in (-1, 1):
            n = np.zeros(3)
            n[axis] = sign
            u, w = (axis + 1) % 3, (axis + 2) % 3  # (u, w, n) right-handed
            corners = []
            for cu, cw in ((0, 0), (1, 0), (1, 1), (0, 1)):
                p = np.empty(3)
                p[axis] = hi[axis] if sign > 0 else lo[axis]
                p[u] = hi[u] if cu else lo[u]
                p[w] = hi[w] if cw else lo[w]
                corners.append(surf.vertex(p, n))
            if sign < 0:
                corners.reverse()
            surf.tri(corners[0], corners[1], corners[2], material)
            surf.tri(corners[0], corners[2], corners[3], material)
    return surf


def tube(name, path, radii, segments, material):
    """Circle of radius radii[i] swept along a polyline (parallel-transported frame), capped."""
    P = [np.asarray(p, dtype=float) for p in path]
    n = len(P)
    R = list(radii) if hasattr(radii, "__len__") else [float(radii)] * n
    T = []
    for i in range(n):
        d = P[min(i + 1, n - 1)] - P[max(i - 1, 0)]
        T.append(d / np.linalg.norm(d))
    helper = np.array([0.0, 0.0, 1.0]) if abs(T[0][2]) < 0.9 else np.array([1.0, 0.0, 0.0])
    u = np.cross(helper, T[0])
    u /= np.linalg.norm(u)
    frames = []
    for i in range(n):
        if i > 0:  # parallel transport: remove the component along the new tangent
            u = u - (u @ T[i]) * T[i]
            u /= np.linalg.norm(u)
        frames.append((u, np.cross(T[i], u)))  # (u, v, t) right-handed
    surf = Surface(name)
    rings = []
    for i in range(n):
        u, v = frames[i]
        ds = np.linalg.norm(P[min(i + 1, n - 1)] - P[max(i - 1, 0)])
        slope = (R[min(i + 1, n - 1)] - R[max(i - 1, 0)]) / ds
        ring = []
        for j in range(segments):
            b = 2 * math.pi * j / segments
            radial = math.cos(b) * u + math.sin(b) * v
            ring.append(surf.vertex(P[i] + R[i] * radial, radial - slope * T[i]))
        rings.append(ring)
    for i in range(n - 1):
        for j in range(segments):
            j1 = (j + 1) % segments
            surf.tri(rings[i][j], rings[i][j1], rings[i + 1][j1], material)
            surf.tri(rings[i][j], rings[i + 1][j1], rings[i + 1][j], material)
    for i, sign in ((0, -1.0), (n - 1, 1.0)):
        u, v = frames[i]
        cn = sign * T[i]
        centre = surf.vertex(P[i], cn)
        cap = []
        for j in range(segments):
            b = 2 * math.pi * j / segments
            cap.append(surf.vertex(P[i] + R[i] * (math.cos(b) * u + math.sin(b) * v), cn))
        for j in range(segments):
            j1 = (j + 1) % segments
            if sign < 0:
                surf.tri(centre, cap[j1], cap[j], material)
            else:
                surf.tri(centre, cap[j], cap[j1], material)
    return surf


def disc(name, radius, below, above, material, segments=24):
    """Flat cylinder on the plane z = 0 (from -below to +above), axis z: spots and marks."""
    return revolve(name, [(0, -below), (radius, -below), (radius, above), (0, above)], segments,
                   const(material))


# ---------------------------------------------------------------------------------------------
# Checks: closed, consistently oriented, outward (positive volume), normals agree with winding.
# ---------------------------------------------------------------------------------------------

def check_surface(surf, obj_name):
    pos = np.array(surf.pos)
    key = [tuple(np.round(p, 5) + 0.0) for p in pos]
    ids = {}
    weld = [ids.setdefault(k, len(ids)) for k in key]
    directed = {}
    for a, b, c in surf.tris:
        for e in ((weld[a], weld[b]), (weld[b], weld[c]), (weld[c], weld[a])):
            directed[e] = directed.get(e, 0) + 1
    where = f"{obj_name}/{surf.name}"
    bad = [e for e, cnt in directed.items() if cnt != 1 or directed.get((e[1], e[0]), 0) != 1]
    if bad:
        raise SystemExit(f"{where}: not a closed, consistently oriented surface "
                         f"({len(bad)} bad edges, e.g. {bad[0]})")
    vol = 0.0
    for a, b, c in surf.tris:
        pa, pb, pc = pos[a], pos[b], pos[c]
        vol += np.dot(pa, np.cross(pb, pc)) / 6.0
        fn = np.cross(pb - pa, pc - pa)
        fn /= np.linalg.norm(fn)
        for v in (a, b, c):
            if float(fn @ surf.nrm[v]) <= 0.0:
                raise SystemExit(f"{where}: vertex normal disagrees with the face winding")
    if vol <= 0:
        raise SystemExit(f"{where}: inside out (signed volume {vol:.1f} mm^3)")
    return vol


# ---------------------------------------------------------------------------------------------
# Writers
# ---------------------------------------------------------------------------------------------

def fmt(x, digits):
    s = f"{x:.{digits}f}"
    return "0" if float(s) == 0.0 else s.rstrip("0").rstrip(".")


def write_atomic(path, text):
    tmp = path + ".tmp"
    with open(tmp, "w", encoding="utf-8", newline="\n") as f:
        f.write(text)
    os.replace(tmp, path)


def write_object(name, surfaces):
    """One OBJ + MTL per object; one OBJ group per material (assimp makes each a mesh).
    Positions and normals are written once each (deduplicated after rounding)."""
    v_lines, vn_lines = [], []
    v_index, vn_index = {}, {}

    def index(table, lines, prefix, values, digits):
        key = " ".join(fmt(c, digits) for c in values)
        if key not in table:
            table[key] = len(table) + 1
            lines.append(f"{prefix} {key}")
        return table[key]

    groups = {}  # material -> faces [(v, vn) x 3], in first-seen order
    for s in surfaces:
        vi = [index(v_index, v_lines, "v", p, 3) for p in s.pos]
        ni = [index(vn_index, vn_lines, "vn", n, 4) for n in s.nrm]
        for tri, mat in zip(s.tris, s.mats):
            groups.setdefault(mat, []).append([(vi[k], ni[k]) for k in tri])
    lines = [f"# {name}: generated by make_meshes.py (mop example mesh8); units: mm, z up",
             f"mtllib {name}.mtl"] + v_lines + vn_lines
    for mat, faces in groups.items():
        lines.append(f"o {mat}")
        lines.append(f"usemtl {mat}")
        lines.extend("f " + " ".join(f"{v}//{n}" for v, n in face) for face in faces)
    write_atomic(os.path.join(OUT_DIR, name + ".obj"), "\n".join(lines) + "\n")
    mtl = [f"# materials of {name}.obj"]
    for mat in groups:
        (r, g, b), spec, shin = MATERIALS[mat]
        mtl += ["", f"newmtl {mat}", "Ka 0 0 0", f"Kd {r:.3f} {g:.3f} {b:.3f}",
                f"Ks {spec:.3f} {spec:.3f} {spec:.3f}", f"Ns {shin:.1f}", "d 1", "illum 2"]
    write_atomic(os.path.join(OUT_DIR, name + ".mtl"), "\n".join(mtl) + "\n")
    return list(groups)


# ---------------------------------------------------------------------------------------------
# The objects (millimetres)
# ---------------------------------------------------------------------------------------------

def donut():
    R, r = 32.0, 13.0
    n = 32
    profile = [(R + r * math.cos(2 * math.pi * i / n - math.pi / 2),
                r + r * math.sin(2 * math.pi * i / n - math.pi / 2)) for i in range(n)]

    def icing(k, a, rm, zm):  # icing on top, with a wavy drip edge around the ring
        edge = r + r * (0.25 + 0.20 * math.sin(5 * a + 0.4) + 0.10 * math.sin(13 * a + 1.3))
        return "icing" if zm > edge else "dough"

    return [revolve("torus", profile, 48, icing, closed=True)]


def teapot():
    body = [(0, 0)] + catmull_rom([(21, 0), (24, 1.2), (26, 4), (30.5, 11), (32.5, 19), (32.5, 27),
                        (30, 35), (25.5, 41.5), (20, 46), (18, 47.5)], 3)
    lid = catmull_rom([(18, 47.5), (15.5, 50.5), (11, 53.3), (6, 54.8), (4, 56), (5.5, 58.5),
                       (6.2, 61), (4.8, 63.2), (2.4, 64.2), (0, 64.5)], 2)
    profile = body + lid[1:]

    def mat(k, a, rm, zm):
        return "glaze_brown" if zm > 47.5 else "glaze_pink"

    spout_path = catmull_rom([(-22, 0, 13), (-33, 0, 19), (-42, 0, 30), (-47, 0, 40),
                              (-51, 0, 46)], 3)
    spout_r = np.linspace(8.5, 3.6, len(spout_path))
    handle_path = catmull_rom([(24, 0, 41), (36, 0, 43), (45, 0, 36), (47, 0, 26), (43, 0, 16),
                               (29, 0, 9)], 3)
    return [revolve("body", profile, 40, mat),
            tube("spout", spout_path, spout_r, 16, "glaze_pink"),
            tube("handle", handle_path, 4.0, 12, "glaze_brown")]


def rocket():
    body_r, body_h, nose_h = 13.0, 66.0, 34.0
    profile = [(0, 0), (body_r, 0)]
    profile += [(body_r, z) for z in np.linspace(11, body_h, 6)]
    for i in range(1, 13):
        s = i / 12
        profile.append((body_r * max(math.cos(s * math.pi / 2), 0.0) ** 0.75, body_h + nose_h * s))
    profile[-1] = (0.0, body_h + nose_h)

    def mat(k, a, rm, zm):
        return "red" if zm > body_h else "white"

    parts = [revolve("body", profile, 40, mat)]
    fin_outline = [(9, 0), (30, 0), (30, 8), (9, 32)]
    for i, ang in enumerate((45, 135, 225, 315)):
        colour = "blue" if ang == 225 else "red"  # one fin differs: seen from the -x side only
        fin = prism(f"fin{i}", fin_outline, -1.2, 1.2, const(colour), const(colour))
        fin.transform(rot_x(90)).transform(rot_z(ang))
        parts.append(fin)
    return parts


def capsule():
    radius, half = 17.0, 30.0
    profile = []
    for i in range(9):  # bottom hemisphere
        t = -math.pi / 2 + (math.pi / 2) * i / 8
        profile.append((radius * math.cos(t), -half + radius * math.sin(t)))
    profile[0] = (0.0, -half - radius)
    for z in (-24, -14, -4, 6, 16):  # stripe between z = -24 and -14
        profile.append((radius, z))
    for i in range(9):  # top hemisphere
        t = (math.pi / 2) * i / 8
        profile.append((radius * math.cos(t), half + radius * math.sin(t)))
    profile[-1] = (0.0, half + radius)

    def mat(k, a, rm, zm):
        return "red" if -24 < zm < -14 and rm > radius - 1e-6 else "white"

    s = revolve("shell", profile, 40, mat)
    # lying along x, resting on z = 0; the stripe is on the -x half
    return [s.transform(rot_y(90), (0, 0, radius))]


def pear():
    ctrl = [(0, 0), (9, 0), (17, 1.3), (23.5, 4.8), (28, 10.5), (30, 18), (29.5, 26), (26.5, 34),
            (22, 41.5), (17.5, 49), (14.8, 57), (13.6, 65), (12.3, 72), (9.8, 78), (6, 82.3),
            (2.5, 84.3), (0, 84.8)]
    profile = [ctrl[0]] + catmull_rom(ctrl[1:], 2)
    profile = [(max(r, 0.0), z) for r, z in profile]
    profile[-1] = (0.0, profile[-1][1])
    body = revolve("body", profile, 40, const("pear_skin"))
    stem = tube("stem", catmull_rom([(0, 0, 81), (0.5, 0, 88), (2.2, 0, 95), (5.5, 0, 100)], 2),
                np.linspace(2.4, 1.6, 7), 10, "stem")
    L, W = 30.0, 6.5  # leaf: length, half width
    lower = [(L * i / 12, -W * math.sin(math.pi * i / 12) ** 0.9) for i in range(13)]
    upper = [(L * i / 12, W * math.sin(math.pi * i / 12) ** 0.9) for i in range(11, 0, -1)]
    outline = lower + upper
    leaf = prism("leaf", outline, -0.6, 0.6, const("leaf"), const("leaf"), centre=(L / 2, 0))
    # points along +y (towards the eye at theta = 0), tilted 25 degrees up, base at the stem
    leaf.transform(rot_y(-25)).transform(rot_z(90), (1.0, 0.5, 90.0))
    return [body, stem, leaf]


def star():
    R_out, R_in, h = 44.0, 19.0, 22.0
    tips = [18 + 72 * k for k in range(5)]
    green_tip = 234  # points to -x/-y (wrist and palm side in the hand): seen from some views only
    outline, side_mat = [], []
    for t in tips:
        tip = np.array([R_out * math.cos(math.radians(t)), R_out * math.sin(math.radians(t))])
        before = np.array([R_in * math.cos(math.radians(t - 36)), R_in * math.sin(math.radians(t - 36))])
        after = np.array([R_in * math.cos(math.radians(t + 36)), R_in * math.sin(math.radians(t + 36))])
        if t == green_tip:
            a = before + 0.5 * (tip - before)
            b = after + 0.5 * (tip - after)
            pts, mats = [before, a, tip, b], ["pear_skin", "leaf", "leaf", "pear_skin"]
        else:
            pts, mats = [before, tip], ["pear_skin", "pear_skin"]
        outline += [tuple(p) for p in pts]
        side_mat += mats
    surf = prism("prism", outline, 0.0, h, lambda k: side_mat[k], const("pear_skin"), centre=(0, 0))
    # on both caps, replace the two fan triangles at the green tip by (a, tip, b) + (centre, a, b)
    return [recolour_star_tip(surf, outline, side_mat, h)]


def recolour_star_tip(surf, outline, side_mat, h):
    """Rebuilds the caps of the star prism so the green tip (outline edges coloured 'leaf')
    is a separate triangle on the top and bottom faces."""
    m = len(outline)
    k0 = side_mat.index("leaf")  # edges k0 (a -> tip) and k0 + 1 (tip -> b)
    a, tip, b = outline[k0], outline[k0 + 1], outline[(k0 + 2) % m]
    keep_tris, keep_mats = [], []
    for (i, j, k), mat in zip(surf.tris, surf.mats):
        zs = {surf.pos[i][2], surf.pos[j][2], surf.pos[k][2]}
        is_cap = len(zs) == 1
        xy = {tuple(np.round(surf.pos[v][:2], 6)) for v in (i, j, k)}
        touches_tip = tuple(np.round(tip, 6)) in xy
        if is_cap and touches_tip:
            continue  # drop the two fan triangles at the tip on each cap
        keep_tris.append((i, j, k))
        keep_mats.append(mat)
    surf.tris, surf.mats = keep_tris, keep_mats
    for z, n in ((h, 1.0), (0.0, -1.0)):
        c = surf.vertex((0, 0, z), (0, 0, n))
        va = surf.vertex((a[0], a[1], z), (0, 0, n))
        vt = surf.vertex((tip[0], tip[1], z), (0, 0, n))
        vb = surf.vertex((b[0], b[1], z), (0, 0, n))
        if n > 0:
            surf.tri(c, va, vb, "pear_skin")
            surf.tri(va, vt, vb, "leaf")
        else:
            surf.tri(c, vb, va, "pear_skin")
            surf.tri(va, vb, vt, "leaf")
    return surf


def die(marked):
    s = 64.0
    h = s / 2
    parts = [box("cube", (-h, -h, 0), (h, h, s), "ivory")]
    off = 16.0
    spots = []
    # +z face: three spots on a diagonal; +y face: two spots on the other diagonal
    for d in (-1, 0, 1):
        spots.append((np.eye(3), (d * off, d * off, s)))
    for d in (-1, 1):
        spots.append((rot_x(-90), (d * off, h, s / 2 - d * off)))
    for i, (R, t) in enumerate(spots):
        parts.append(disc(f"spot{i}", 6.0, 0.5, 0.8, "black").transform(R, t))
    if marked:  # the twin: an orange dot on the -x face only (seen from the wrist side)
        parts.append(disc("mark", 7.0, 0.5, 0.8, "orange").transform(rot_y(-90), (-h, 0, s / 2)))
    return parts


OBJECTS = [
    ("donut", donut, "torus of brown dough with pink icing on top (wavy edge); pairs with teapot by colour"),
    ("teapot", teapot, "pink glazed teapot with brown lid, knob and handle, spout towards -x"),
    ("rocket", rocket, "white toy rocket with red nose cone and fins; the fin towards -x/-y is blue"),
    ("capsule", capsule, "white capsule lying along x with one red stripe on its -x half"),
    ("pear", pear, "yellow-green pear with a brown stem and a green leaf pointing towards +y"),
    ("star", star, "yellow-green star prism lying flat; the tip towards -x/-y is green"),
    ("die", lambda: die(False), "ivory cube with black spots on +z (three) and +y (two) only"),
    ("die_marked", lambda: die(True), "twin of 'die' with an orange dot on its -x face"),
]


def check_object(name, surfaces):
    """Checks every part and the whole object (triangle budget, size range, resting plane);
    returns (volume in mm^3, triangles, bounding-box size)."""
    vol = sum(check_surface(s, name) for s in surfaces)
    ntri = sum(len(s.tris) for s in surfaces)
    pts = np.vstack([np.array(s.pos) for s in surfaces])
    lo, hi = pts.min(axis=0), pts.max(axis=0)
    size = hi - lo
    if ntri > MAX_TRIANGLES:
        raise SystemExit(f"{name}: {ntri} triangles (at most {MAX_TRIANGLES})")
    if not SIZE_RANGE_MM[0] <= size.max() <= SIZE_RANGE_MM[1]:
        raise SystemExit(f"{name}: largest bounding-box edge {size.max():.1f} mm")
    if abs(lo[2]) > 1e-6:
        raise SystemExit(f"{name}: does not rest on z = 0 (min z {lo[2]:.3f} mm)")
    return vol, ntri, size


def main():
    summary = []
    objects_json = []
    for name, build, desc in OBJECTS:
        surfaces = build()
        _, ntri, size = check_object(name, surfaces)
        mats = write_object(name, surfaces)
        summary.append(f"{name:11s} {ntri:5d} triangles  {size[0]:5.1f} x {size[1]:5.1f} x "
                       f"{size[2]:5.1f} mm  parts: {', '.join(mats)}")
        objects_json.append({"name": name, "category": name, "description": desc,
                             "parts": [{"name": name, "mesh": {"file": name + ".obj", "scale": 0.001}}]})
    write_set(SET_NAME,
              "eight hand-sized objects from OBJ meshes (examples/mesh-objects/make_meshes.py) "
              "in four colour pairs - donut/teapot, rocket/capsule, pear/star, die/die_marked - "
              "whose identity shows only from some viewpoints",
              objects_json, summary)


def write_set(set_name, description, objects_json, summary):
    """Writes OUT_DIR/<set_name>.json (a mop-object-set) and prints the objects' summary."""
    doc = {"format": "mop-object-set", "version": 1, "name": set_name,
           "description": description, "objects": objects_json}
    write_atomic(os.path.join(OUT_DIR, set_name + ".json"), json.dumps(doc, indent=2) + "\n")
    print("\n".join(summary))
    print(f"wrote {len(objects_json)} OBJ/MTL pairs and {set_name}.json to {OUT_DIR}", file=sys.stderr)


if __name__ == "__main__":
    main()
