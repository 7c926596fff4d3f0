#!/usr/bin/env python3
"""The accuracy tables of docs/benchmarks.md from the eval.json files bench/accuracy.sh writes.

    python3 bench/make_accuracy_table.py out/accuracy
"""
import json
import os
import sys

KINDS = ["wall", "obstacle", "robot", "ball", "tape"]


def load(path):
    with open(path) as f:
        return json.load(f)


def pct(x):
    return f"{100 * x:.1f}%"


def kind_cell(e, kind):
    c = e["objects_by_kind"].get(kind)
    if not c:
        return "–"
    return f"{pct(c['found'] / c['objects'])} ({c['found']}/{c['objects']})"


def main(out):
    print("| camera | max range | scenes | rays | objects | recall | " + " | ".join(KINDS) +
          " | false obstacle rays | lines as obstacles | range error median / p95 (px) | median / p95 (rel) |")
    print("|---|---|---:|---:|---:|---:|" + "---:|" * len(KINDS) + "---:|---:|---|---|")
    for size in ["176x144", "640x480"]:
        for name, rng in [("eval.json", "20 m (preset)"), ("eval_3m.json", "3 m")]:
            p = os.path.join(out, size, name)
            if not os.path.exists(p):
                continue
            e = load(p)
            print(f"| {size} | {rng} | {e['scenes']} | {e['rays_in_view']} | {e['objects']} | "
                  f"**{pct(e['recall'])}** | " + " | ".join(kind_cell(e, k) for k in KINDS) +
                  f" | **{pct(e['false_obstacle_rate'])}** ({e['false_obstacle_rays']}) | "
                  f"{e['lines_as_obstacles']} | {e['range_error_median_px']:.2f} / "
                  f"{e['range_error_p95_px']:.2f} | {pct(e['range_error_median_rel'])} / "
                  f"{pct(e['range_error_p95_rel'])} |")
    base_path = os.path.join(out, "176x144", "eval.json")
    if not os.path.exists(base_path):
        return
    base = load(base_path)
    print()
    print("| 176×144, the same scenes without | recall | Δ | false obstacle rays | Δ | "
          "lines as obstacles | objects |")
    print("|---|---:|---:|---:|---:|---:|---:|")
    print(f"| (nothing: every effect on) | {pct(base['recall'])} | | "
          f"{pct(base['false_obstacle_rate'])} | | {base['lines_as_obstacles']} | {base['objects']} |")
    effects = ["shadows", "lights", "sun", "brightness", "colour", "texture", "mats", "lines", "tape",
               "hard-colours", "auto-camera", "antialias", "blur", "noise", "all"]
    for effect in effects:
        p = os.path.join(out, "176x144", f"eval_without_{effect}.json")
        if not os.path.exists(p):
            continue
        e = load(p)
        dr = 100 * (e["recall"] - base["recall"])
        df = 100 * (e["false_obstacle_rate"] - base["false_obstacle_rate"])
        print(f"| {effect} | {pct(e['recall'])} | {dr:+.1f} | {pct(e['false_obstacle_rate'])} | "
              f"{df:+.1f} | {e['lines_as_obstacles']} | {e['objects']} |")
    print()
    print("| 176×144, colour table trained on | floor shades | recall | false obstacle rays | "
          "lines as obstacles |")
    print("|---|---|---:|---:|---:|")
    for n in ["10", "1"]:
        for suffix, shades in [("_noshades", "none (preset)"), ("", "0.4–1.25×")]:
            p = os.path.join(out, "176x144", f"eval_{n}frames{suffix}.json")
            if not os.path.exists(p):
                continue
            e = load(p)
            print(f"| {n} frame{'s' if n != '1' else ''} | {shades} | {pct(e['recall'])} | "
                  f"{pct(e['false_obstacle_rate'])} | {e['lines_as_obstacles']} |")
    print()
    print("Confusion at 176×144, 20 m (true kind → reported type: count):")
    print()
    for kind, row in base["confusion"].items():
        cells = ", ".join(f"{t} {n}" for t, n in sorted(row.items(), key=lambda x: -x[1]))
        print(f"- {kind}: {cells}")
    print()
    print("Worst scenes at 176×144: " + ", ".join(
        f"{w['name']} ({w['misses']} missed, {w['false_obstacle_rays']} false)"
        for w in base["worst_scenes"][:8]))


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "out/accuracy")
