#!/usr/bin/python3
"""Writes the heldout8 in-hand object set: eight Wavefront OBJ meshes (+ MTL files with Kd
colours) and the mop-object-set document heldout8.json, all next to this script.

The set is held out: it was made after every parameter of mop's active recognition had been
chosen, to test that recognition carries over to objects nobody tuned on.

The generic geometry helpers (Surface, revolve, prism, box, tube, disc), the checks
(check_object) and the writers (write_object, write_atomic) are those of the mesh8 set; they are
loaded from ../mesh-objects/make_meshes.py (without running it and without writing a bytecode
cache there).  Coordinates are millimetres (the set document scales them by 0.001), in the model
frame of docs/formats.md: z up, resting on z = 0, origin at the centre of the resting face.

Deterministic: the same numpy gives byte-identical files.  Usage: /usr/bin/python3 make_meshes.py
"""

import importlib.util
import math
import os
import sys

import numpy as np

OUT_DIR = os.path.dirname(os.path.abspath(__file__))
SET_NAME = "heldout8"


def _load_base():
    """The mesh8 generator as a module (its main() only runs as a script)."""
    path = os.path.join(OUT_DIR, "..", "mesh-objects", "make_meshes.py")
    spec = importlib.util.spec_from_file_location("mesh8_make_meshes", os.path.normpath(path))
    module = importlib.util.module_from_spec(spec)
    dont_write = sys.dont_write_bytecode
    sys.dont_write_bytecode = True  # leave ../mesh-objects untouched (no __pycache__)
    try:
        spec.loader.exec_module(module)
    finally:
        sys.dont_write_bytecode = dont_write
    return module


base = _load_base()
Surface, revolve, prism, box, tube, disc = (base.Surface, base.revolve, base.prism, base.box,
                                            base.tube, base.disc)
const, catmull_rom, rot_x, rot_y, rot_z = (base.const, base.catmull_rom, base.rot_x, base.rot_y,
                                           base.rot_z)
write_atomic = base.write_atomic


# ---------------------------------------------------------------------------------------------
# Materials (diffuse colour, specular, shininess).  Pairs of objects share their main colours.
# ---------------------------------------------------------------------------------------------

MATERIALS = {
    # red + cream: mushroom, spool
    "cap_red": ((0.80, 0.10, 0.14), 0.35, 45),
    "cream": ((0.94, 0.88, 0.72), 0.10, 15),
    # brass + dark wood: bell, barrel
    "brass": ((0.80, 0.62, 0.24), 0.60, 90),
    "dark_wood": ((0.34, 0.21, 0.12), 0.10, 15),
    "iron": ((0.16, 0.16, 0.18), 0.40, 50),
    # yellow + orange: duck, party hat
    "yellow": ((0.98, 0.82, 0.12), 0.30, 40),
    "orange": ((0.97, 0.44, 0.05), 0.30, 40),
    "eye_black": ((0.04, 0.04, 0.05), 0.50, 60),
    # teal + white: goblet, bracket
    "teal": ((0.05, 0.52, 0.55), 0.45, 70),
    "white": ((0.94, 0.94, 0.92), 0.25, 35),
}


# ---------------------------------------------------------------------------------------------
# Small helpers on top of the mesh8 ones
# ---------------------------------------------------------------------------------------------

def scale(surf, s):
    """Axis-aligned scaling (positions times s, normals through the inverse transpose)."""
    s = np.asarray(s, dtype=float)
    assert np.all(s > 0), "positive scale factors only"
    surf.pos = [p * s for p in surf.pos]
    surf.nrm = [(n / s) / np.linalg.norm(n / s) for n in surf.nrm]
    return surf


def rot_to(direction):
    """Rotation that turns +z into `direction` (Rodrigues)."""
    d = np.asarray(direction, dtype=float)
    d = d / np.linalg.norm(d)
    z = np.array([0.0, 0.0, 1.0])
    v = np.cross(z, d)
    c = float(z @ d)
    if np.linalg.norm(v) < 1e-12:
        return np.eye(3) if c > 0 else rot_x(180)
    K = np.array([[0, -v[2], v[1]], [v[2], 0, -v[0]], [-v[1], v[0], 0]])
    return np.eye(3) + K + K @ K * (1.0 / (1.0 + c))


def sphere(name, radius, material, segments=24, rings=12):
    profile = [(radius * math.sin(math.pi * i / rings), -radius * math.cos(math.pi * i / rings))
               for i in range(rings + 1)]
    profile[0], profile[-1] = (0.0, -radius), (0.0, radius)
    return revolve(name, profile, segments, const(material))


def recolour(surf, predicate, material):
    """Gives every triangle whose first vertex normal satisfies `predicate` the material."""
    surf.mats = [material if predicate(surf.nrm[t[0]]) else m for t, m in zip(surf.tris, surf.mats)]
    return surf


def profile_point(profile, z_target):
    """(r, z, outward normal (nr, nz)) on a revolve profile where it first crosses z_target
    going up, for placing spots on a surface of revolution."""
    for (r0, z0), (r1, z1) in zip(profile, profile[1:]):
        if (z0 - z_target) * (z1 - z_target) <= 0 and z1 != z0:
            s = (z_target - z0) / (z1 - z0)
            d = np.array([r1 - r0, z1 - z0])
            n = np.array([d[1], -d[0]]) / np.linalg.norm(d)
            return r0 + s * (r1 - r0), z_target, n
    raise ValueError(f"profile does not reach z = {z_target}")


def settle(parts, centre_xy=None):
    """Moves the object so its lowest point is at z = 0 (and, if given, centre_xy to x = y = 0)."""
    lo = min(float(np.array(s.pos)[:, 2].min()) for s in parts)
    cx, cy = (0.0, 0.0) if centre_xy is None else centre_xy
    for s in parts:
        s.pos = [p - np.array([cx, cy, lo]) for p in s.pos]
    return parts


# ---------------------------------------------------------------------------------------------
# The objects (millimetres)
# ---------------------------------------------------------------------------------------------

def mushroom():
    stem = [(0, 0)] + catmull_rom([(11, 0), (10.2, 6), (9.2, 14), (8.6, 24), (8.4, 32)], 2)
    gills = [(18, 34.2), (26, 37.2), (31.5, 40)]
    cap = catmull_rom([(33.5, 42.5), (33.2, 47), (30.5, 53), (25, 58.5), (17, 62.5), (8, 64.6),
                       (0, 65.2)], 2)
    profile = stem + gills + cap
    profile[-1] = (0.0, profile[-1][1])

    def mat(k, a, rm, zm):
        return "cap_red" if zm > 41.0 else "cream"

    parts = [revolve("body", profile, 48, mat)]
    # cream spots on the +y half of the cap only (towards the eye at theta = 0)
    spots = [(35, 49, 5.0), (70, 56, 5.5), (115, 52, 5.0), (150, 47.5, 4.5), (95, 62, 4.5),
             (55, 46, 4.0), (130, 60, 4.0)]
    for i, (deg, z, rad) in enumerate(spots):
        r, z, (nr, nz) = profile_point(cap, z)
        a = math.radians(deg)
        p = (r * math.cos(a), r * math.sin(a), z)
        n = (nr * math.cos(a), nr * math.sin(a), nz)
        parts.append(disc(f"spot{i}", rad, 1.2, 0.9, "cream", segments=20).transform(rot_to(n), p))
    return parts


def spool():
    # closed (r, z) loop, counter-clockwise: the reel has a hole along its axis
    thread = catmull_rom([(18, 9), (18.8, 12), (19.3, 20), (19.5, 35), (19.3, 50), (18.8, 58),
                          (18, 61)], 2)
    profile = [(5, 0), (25, 0), (25, 7), (23.5, 9)] + thread + [(23.5, 61), (25, 63), (25, 70),
                                                             (5, 70)]

    def mat(k, a, rm, zm):
        return "cap_red" if 9.01 < zm < 60.99 and rm > 10 else "cream"

    reel = revolve("reel", profile, 48, mat, closed=True)
    # the loose end of the thread hangs over the lower flange on the -x side (wrist side)
    tail = tube("tail", catmull_rom([(-19.3, 0, 33), (-20.6, 0, 25), (-22.6, 0, 17),
                                     (-24.8, 0, 11), (-26.6, 0, 7), (-27.0, 0, 2.5)], 2),
                1.5, 10, "cap_red")
    return [reel, tail]


def bell():
    # open profile from the apex of the cavity: cavity ceiling and inner wall down to the rim,
    # rim, outer wall up to the crown
    inner = [(0, 50)] + catmull_rom([(10, 49.2), (17, 45.5), (20.5, 36), (23, 24), (27, 12),
                                     (31.5, 3), (32.5, 0)], 2)
    outer = catmull_rom([(35.5, 0), (35, 3.5), (31, 10), (27, 20), (25.2, 32), (24.5, 44),
                         (22, 52), (15, 57.5), (6, 59.5), (0, 60)], 2)
    profile = inner + outer
    profile[-1] = (0.0, profile[-1][1])
    body = revolve("body", profile, 48, const("brass"))
    handle = revolve("handle", [(0, 56)] + catmull_rom(
        [(5.5, 56), (5.5, 62), (4.2, 66), (6.5, 71), (8.5, 77), (7.5, 82), (4, 85), (0, 86)], 2),
        24, const("dark_wood"))
    rod = tube("rod", [(0, 0, 51), (0, 0, 30), (0, 0, 14)], 1.6, 10, "iron")
    clapper = sphere("clapper", 6.5, "iron").transform(None, (0, 0, 11))
    return [body, handle, rod, clapper]


def barrel():
    H, r0, bulge = 72.0, 24.0, 5.0
    hoops = [(7.0, 13.0), (59.0, 65.0)]

    def r_base(z):
        return r0 + bulge * math.sin(math.pi * z / H)

    zs = sorted(set([0.0, H] + [float(z) for z in np.arange(4.0, H, 4.0)] +
                    [z for hoop in hoops for z in hoop]))
    profile = [(0.0, 0.0)]
    for z in zs:
        in_hoop = [lo < z < hi for lo, hi in hoops]
        at_lo = [z == lo for lo, hi in hoops]
        at_hi = [z == hi for lo, hi in hoops]
        if any(at_lo):
            profile += [(r_base(z), z), (r_base(z) + 0.9, z)]
        elif any(at_hi):
            profile += [(r_base(z) + 0.9, z), (r_base(z), z)]
        else:
            profile.append((r_base(z) + (0.9 if any(in_hoop) else 0.0), z))
    profile += [(r0 - 2.0, H), (r0 - 2.0, H - 1.5), (0.0, H - 1.5)]  # chime and sunken lid

    def mat(k, a, rm, zm):
        return "brass" if any(lo - 1e-6 <= zm <= hi + 1e-6 for lo, hi in hoops) else "dark_wood"

    body = revolve("body", profile, 48, mat)
    # a brass tap on the -x side (wrist side)
    spout = tube("tap", [(-25, 0, 20), (-31, 0, 20), (-37, 0, 20)], 3.2, 14, "brass")
    nozzle = tube("nozzle", [(-35, 0, 20.5), (-35, 0, 16), (-35, 0, 12.5)], 2.2, 12, "brass")
    key = box("key", (-36.8, -1.4, 22.5), (-33.2, 1.4, 29), "brass")
    return [body, spout, nozzle, key]


def duck():
    # body: a surface of revolution along x (chest at -x, tail at +x), flattened vertically
    ctrl = [(10, 1), (17, 4), (22, 10), (24.5, 20), (25, 30), (24, 42), (21, 54), (16, 64),
            (9, 73), (3, 79)]
    profile = [(0, 0)] + catmull_rom(ctrl, 2) + [(0, 80)]
    body = revolve("body", profile, 36, const("yellow"))
    body.transform(rot_y(90), (-30, 0, 0))  # profile axis -> +x, widest section at x = 0
    scale(body, (1.0, 1.0, 0.78)).transform(None, (0, 0, 0.78 * 25.0))  # belly near z = 0
    head_c, head_r = np.array([-24.0, 0.0, 50.0]), 14.0
    neck = tube("neck", catmull_rom([(-17, 0, 18), (-21, 0, 32), (-23.5, 0, 45)], 2),
                [9.5, 9.0, 8.6, 8.3, 8.0], 16, "yellow")
    head = sphere("head", head_r, "yellow", 28, 14).transform(None, head_c)
    beak = tube("beak", [(0, 0, 0), (-6, 0, 0), (-12, 0, 0), (-17, 0, 0)], [6.5, 5.3, 3.6, 1.4],
                16, "orange")
    scale(beak, (1.0, 1.0, 0.55)).transform(None, head_c + (-10.5, 0, -2.5))  # towards -x
    tail = tube("tail", catmull_rom([(28, 0, 18), (38, 0, 23), (46, 0, 31)], 2),
                [8.0, 7.0, 5.5, 3.5, 1.5], 14, "yellow")
    parts = [body, neck, head, beak, tail]
    for side in (1, -1):
        d = np.array([-0.55, 0.72 * side, 0.42])
        d /= np.linalg.norm(d)
        parts.append(disc(f"eye{side:+d}", 2.6, 0.8, 0.6, "eye_black", 16)
                     .transform(rot_to(d), head_c + head_r * d))
    return settle(parts)


def party_hat():
    R, brim, apex = 30.0, 2.5, 88.0

    def r_at(z):
        return R * (apex - z) / (apex - brim)

    profile = [(0, 0), (R, 0), (R, brim)] + [(r_at(z), z) for z in (14, 24, 40, 56, 72)] + \
        [(0, apex)]
    stripe = (14.0, 24.0)

    def mat(k, a, rm, zm):
        return "orange" if stripe[0] < zm < stripe[1] else "yellow"

    cone = revolve("cone", profile, 48, mat)
    pompom = sphere("pompom", 8.5, "orange", 20, 10).transform(None, (0, 0, apex - 1.0))
    return [cone, pompom]


def goblet():
    foot_stem = [(0, 0), (28, 0), (28, 2.2)] + catmull_rom([(24, 3.4), (14, 5.5), (7, 8),
                                                             (4.2, 12)], 2) + \
        [(4.0, 24), (4.2, 36)] + catmull_rom([(4.2, 36), (6.5, 40), (4.8, 44), (7, 48)], 2)[1:]
    bowl_out = catmull_rom([(14, 51.5), (21, 57), (25.5, 65), (27.3, 76), (27.6, 92)], 2)
    rim = [(26.0, 93.0)]
    bowl_in = catmull_rom([(25.6, 91.5), (25.3, 77), (23.3, 66), (18.5, 59), (10, 55.2)], 2)
    profile = foot_stem + bowl_out + rim + bowl_in + [(0, 54.5)]

    def mat(k, a, rm, zm):
        return "teal" if zm > 49.5 else "white"

    return [revolve("goblet", profile, 48, mat, crease_deg=40)]


def bracket():
    # an L-shaped block: long foot along x, upright leg at +x; white, with its +y face teal
    outline = [(-40, 0), (40, 0), (40, 70), (22, 70), (22, 18), (-40, 18)]
    block = prism("block", outline, -25.0, 25.0, const("white"), const("white"), centre=(31, 9))
    block.transform(rot_x(90))  # outline (x, y) -> (x, z); extrusion along -y
    return [recolour(block, lambda n: n[1] > 0.99, "teal")]


OBJECTS = [
    ("mushroom", mushroom, "toadstool: cream stem and gills, red cap with cream spots on its +y half "
                           "only; pairs with spool by colour"),
    ("spool", spool, "cotton reel: cream flanges, red thread, the loose end hanging down the -x side"),
    ("bell", bell, "hand bell: brass body, dark wooden handle on top, iron clapper seen from below"),
    ("barrel", barrel, "small dark wooden barrel with two brass hoops and a brass tap towards -x"),
    ("duck", duck, "yellow toy duck with an orange beak towards -x and black eyes"),
    ("party_hat", party_hat, "yellow party hat (cone) with an orange band and an orange pom-pom"),
    ("goblet", goblet, "goblet: teal bowl (open, inside seen from above) on a white stem and foot"),
    ("bracket", bracket, "white L-shaped block (foot along x, upright leg at +x); only its +y face is teal"),
]


def main():
    base.OUT_DIR = OUT_DIR  # base.write_object writes there and reads base.MATERIALS
    base.MATERIALS = MATERIALS
    summary = []
    objects_json = []
    for name, build, desc in OBJECTS:
        surfaces = build()
        vol, ntri, size = base.check_object(name, surfaces)
        unknown = set(m for s in surfaces for m in s.mats) - set(MATERIALS)
        if unknown:
            raise SystemExit(f"{name}: unknown materials {sorted(unknown)}")
        mats = base.write_object(name, surfaces)
        obj_path = os.path.join(OUT_DIR, name + ".obj")
        with open(obj_path, encoding="utf-8") as f:  # name this set in the header comment
            text = f.read().split("\n", 1)[1]
        write_atomic(obj_path, f"# {name}: generated by make_meshes.py (mop example {SET_NAME}); "
                               f"units: mm, z up\n" + text)
        summary.append(f"{name:10s} {ntri:5d} triangles  {size[0]:5.1f} x {size[1]:5.1f} x "
                       f"{size[2]:5.1f} mm  volume {vol / 1000:6.1f} cm^3  "
                       f"materials: {', '.join(mats)}")
        objects_json.append({"name": name, "category": name, "description": desc,
                             "parts": [{"name": name, "mesh": {"file": name + ".obj", "scale": 0.001}}]})
    base.write_set(SET_NAME,
                   "held-out set: eight hand-sized objects from OBJ meshes "
                   "(examples/mesh-objects-heldout/make_meshes.py), made after mop's active "
                   "recognition had been tuned and not used to tune it, in four colour pairs - "
                   "mushroom/spool, bell/barrel, duck/party_hat, goblet/bracket - whose identity "
                   "shows only from some viewpoints",
                   objects_json, summary)


if __name__ == "__main__":
    main()
