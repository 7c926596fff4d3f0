#!/usr/bin/env python3
"""Scores `vsonar detect` on the MSL (Falcons) robot-camera frames against their
YOLO boxes (../shared/data/real/msl-robocup: `class cx cy w h`, normalised).

The boxes say where robots, people and goal posts stand, not where the floor is,
so this scores what they can tell, in image pixels (the camera is a guess, so
metres would be too):
  - a scan line *crosses* a box when its image (the ground along its bearing,
    projected by the config's camera) meets the box's bottom edge, the object's
    foot on the carpet;
  - on such a line the first detection is *at* the box when it lies within
    TOL px of that edge (TOL = max(8, a quarter of the box's height)); *behind*
    another box when it is nearer the robot and on another box (within TOL of
    it: the nearer thing hides this one's foot, as it should); *before* it when
    it is nearer and on no box (carpet or a line taken for an obstacle, or
    something the boxes do not label); *late* otherwise (beyond it, or none:
    missed);
  - a box is found when the first detection is at it on at least one line,
    *hidden* when on every line it crosses a nearer box comes first.
Detections on lines that cross no box (the field's edge, people and boards
beyond it) are not scored: read the overlays.

  score_msl.py CONFIG.yaml DETECT_DIR LABEL_DIR   (DETECT_DIR: NAME.json per frame)
"""
import json
import math
import os
import re
import sys

# obj.names: 0 ball, 1 obstacle (robot), 2 human, 3 parking, 4 goal post: all stand on the carpet.
CLASSES = {0, 1, 2, 3, 4}


def load_config(path):
    """(fx, fy, cx, cy, height, pitch) of the config's equidistant camera, and
    the names of its types that do not occlude (a small YAML subset: the keys
    this example's config writes, flow style)."""
    text = open(path).read()

    def numbers_after(key):
        i = text.index(key)
        j = text.index("[", i)
        k = text.index("]", j)
        return [float(x) for x in text[j + 1:k].split(",")]

    k = numbers_after("camera_matrix")
    xyz = numbers_after("xyz")
    rpy = numbers_after("rpy_deg")
    if "equidistant" not in text or any(abs(x) > 0 for x in numbers_after("distortion_coefficients")):
        sys.exit("score_msl.py: the config's camera must be equidistant with zero coefficients")
    if abs(rpy[0]) > 0 or abs(rpy[2]) > 0 or abs(xyz[0]) > 0 or abs(xyz[1]) > 0:
        sys.exit("score_msl.py: the camera must sit above the robot's origin, pitched only")
    see_through = set(re.findall(r"name: *([\w-]+)[^}]*occludes: *false", text))
    return (k[0], k[4], k[2], k[5], xyz[2], math.radians(rpy[1])), see_through


def project(cam, x, y):
    """Ground point (x, y, 0) in the robot's frame -> pixel (u, v)."""
    fx, fy, cx, cy, h, pitch = cam
    dx, dy, dz = x, y, -h
    # Body frame pitched down by `pitch` (x forward, y left, z up), then optical
    # (z forward, x right, y down).
    xb = dx * math.cos(pitch) - dz * math.sin(pitch)
    zb = dx * math.sin(pitch) + dz * math.cos(pitch)
    xo, yo, zo = -dy, -zb, xb
    rho = math.hypot(xo, yo)
    theta = math.atan2(rho, zo)
    if rho == 0:
        return cx, cy
    return cx + fx * theta * xo / rho, cy + fy * theta * yo / rho


def crossing(cam, ray, v_bottom):
    """The u where the ray's image, from the near end of its view, meets row v_bottom, or None."""
    a = ray["angle_rad"]
    r0 = max(ray["visible_start_m"], 0.05)
    r1 = 30.0
    p0 = project(cam, r0 * math.cos(a), r0 * math.sin(a))
    p1 = project(cam, r1 * math.cos(a), r1 * math.sin(a))
    # v falls (up the image) as the range grows: bisect on the range.
    if not (p0[1] >= v_bottom >= p1[1]):
        return None
    for _ in range(50):
        rm = 0.5 * (r0 + r1)
        pm = project(cam, rm * math.cos(a), rm * math.sin(a))
        if pm[1] > v_bottom:
            r0 = rm
        else:
            r1 = rm
    return project(cam, r0 * math.cos(a), r0 * math.sin(a))[0]


def first_detection(ray, see_through):
    """(u, v) of the nearest detection on the ray of a type that occludes, or None."""
    best = None
    for name, d in ray.get("objects", {}).items():
        if name in see_through or d["range_m"] == "inf":
            continue
        r = -1.0 if d["range_m"] == "-inf" else d["range_m"]
        if best is None or r < best[0]:
            best = (r, d["u"], d["v"])
    return None if best is None else (best[1], best[2])


def main():
    if len(sys.argv) != 4:
        sys.exit(__doc__)
    cam, see_through = load_config(sys.argv[1])
    det_dir, label_dir = sys.argv[2], sys.argv[3]
    totals = dict(boxes=0, crossed=0, hidden=0, found=0, rays=0, at=0, behind=0, before=0, late=0)
    print(f"{'frame':42s} {'boxes':>5s} {'crossed':>7s} {'hidden':>6s} {'found':>5s}  lines at / behind / before / late")
    for name in sorted(os.listdir(det_dir)):
        if not name.endswith(".json"):
            continue
        stem = name[:-5]
        det = json.load(open(os.path.join(det_dir, name)))
        w, h = det["width"], det["height"]
        boxes = []
        label_path = os.path.join(label_dir, stem + ".txt")
        if not os.path.isfile(label_path):
            sys.exit(f"score_msl.py: {label_path}: no YOLO boxes for {name}")
        for line in open(label_path):
            f = line.split()
            if len(f) == 5 and int(f[0]) in CLASSES:
                c, bx, by, bw, bh = int(f[0]), *map(float, f[1:])
                boxes.append(((bx - bw / 2) * w, (bx + bw / 2) * w, (by + bh / 2) * h, bh * h))

        def on_a_box(u, v, tol):
            return any(x0 - tol <= u <= x1 + tol and vb - bh - tol <= v <= vb + tol
                       for x0, x1, vb, bh in boxes)

        # The projection here must be the pipeline's: every detection's ground
        # point lands on its own pixel, or the config is not the one detect ran.
        for ray in det["rays"]:
            for d in ray.get("objects", {}).values():
                if isinstance(d["range_m"], str):
                    continue
                u, v = project(cam, d["x_m"], d["y_m"])
                if abs(u - d["u"]) > 1.5 or abs(v - d["v"]) > 1.5:
                    sys.exit(f"score_msl.py: {name}: a detection at pixel ({d['u']}, {d['v']}) "
                             f"projects to ({u:.1f}, {v:.1f}): is {sys.argv[1]} the config detect ran?")
        row = dict(boxes=len(boxes), crossed=0, hidden=0, found=0, rays=0, at=0, behind=0, before=0, late=0)
        for x0, x1, vb, bh in boxes:
            tol = max(8.0, 0.25 * bh)
            hits = []
            for ray in det["rays"]:
                u = crossing(cam, ray, vb)
                if u is None or not (x0 <= u <= x1):
                    continue
                d = first_detection(ray, see_through)
                if d is not None and abs(d[1] - vb) <= tol:
                    hits.append("at")
                elif d is not None and d[1] > vb + tol:
                    hits.append("behind" if on_a_box(d[0], d[1], tol) else "before")
                else:
                    hits.append("late")
            if not hits:
                continue
            row["crossed"] += 1
            row["hidden"] += all(x == "behind" for x in hits)
            row["found"] += "at" in hits
            row["rays"] += len(hits)
            for k in ("at", "behind", "before", "late"):
                row[k] += hits.count(k)
        for k in totals:
            totals[k] += row[k]
        print(f"{stem:42s} {row['boxes']:5d} {row['crossed']:7d} {row['hidden']:6d} {row['found']:5d}  "
              f"{row['at']} / {row['behind']} / {row['before']} / {row['late']}")
    t = totals
    print(f"{'all':42s} {t['boxes']:5d} {t['crossed']:7d} {t['hidden']:6d} {t['found']:5d}  "
          f"{t['at']} / {t['behind']} / {t['before']} / {t['late']}")
    if t["crossed"]:
        seen = t["crossed"] - t["hidden"]
        print(f"boxes found: {t['found']} of the {seen} crossed by a scan line and not hidden "
              f"({100.0 * t['found'] / max(seen, 1):.1f} %); of the {t['rays']} lines that cross a "
              f"box, the first detection is at it on {t['at']}, on a nearer box on {t['behind']}, "
              f"before it on no box on {t['before']}, beyond it or none on {t['late']}")



if __name__ == "__main__":
    main()
