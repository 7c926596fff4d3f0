#!/usr/bin/env python3
"""Turns Google Benchmark JSON (build/bench/results.json) into the markdown
tables of docs/benchmarks.md.

  python3 bench/make_table.py build/bench/results.json            # print the tables
  python3 bench/make_table.py build/bench/results.json --update docs/benchmarks.md

Benchmark names read <case>/<cold|hot>/<W>x<H>; medians of the repetitions are
used (or the single run when there were no repetitions). Ratios are computed
only between cases of the same run.
"""
import json
import re
import sys
from collections import defaultdict

BEGIN, END = "<!-- bench:begin -->", "<!-- bench:end -->"


def to_us(entry):
    scale = {"ns": 1e-3, "us": 1.0, "ms": 1e3, "s": 1e6}[entry.get("time_unit", "ns")]
    return entry["real_time"] * scale


def counter(doc, key):
    """name -> the value of a user counter (e.g. "bytes"), from any run of it."""
    out = {}
    for b in doc["benchmarks"]:
        if key in b and b.get("aggregate_name", "median") == "median":
            out[b.get("run_name", b["name"])] = b[key]
    return out


def kb(n):
    return "–" if n is None else f"{n / 1000:,.1f} KB" if n < 100_000 else f"{n / 1000:,.0f} KB"


def medians(doc):
    """name -> median real time in microseconds."""
    out, runs = {}, defaultdict(list)
    for b in doc["benchmarks"]:
        name = b.get("run_name", b["name"])
        if b.get("run_type") == "aggregate":
            if b.get("aggregate_name") == "median":
                out[name] = to_us(b)
        else:
            runs[name].append(to_us(b))
    for name, times in runs.items():
        if name not in out:
            times.sort()
            out[name] = times[len(times) // 2]
    return out


def fmt(us):
    if us is None:
        return "–"
    if us >= 1000:
        return f"{us:,.0f}"
    if us >= 10:
        return f"{us:.1f}"
    return f"{us:.2f}"


def ratio(a, b):
    return "–" if a is None or b is None or b == 0 else f"{a / b:.1f}×"


def tables(doc):
    m = medians(doc)
    sizes = sorted({re.sub(r"^.*/", "", n) for n in m if re.match(r"^\w+/(cold|hot)/\d+x\d+$", n)},
                   key=lambda s: int(s.split("x")[0]) * int(s.split("x")[1]))
    ctx = doc.get("context", {})
    lines = [f"Run on {ctx.get('num_cpus', '?')} CPUs at {ctx.get('mhz_per_cpu', '?')} MHz, "
             f"{ctx.get('date', '')}; medians of the repetitions, µs per frame (YUYV).", ""]
    if "train/10x640x480" in m:
        lines += ["| training | ms |", "|---|---:|",
                  f"| 10 labelled 640×480 images, 8 classes (examples + spread + decide) | "
                  f"{m['train/10x640x480'] / 1000:.1f} |", ""]
    lines += ["### Colour table: full-frame classification against the memory floor", ""]
    head = ("| frame | classify cold | classify hot | plain per-pixel cold | read cold (floor) "
            "| memcpy cold | classify ÷ read, cold | plain ÷ classify, cold |")
    lines += [head, "|---|---:|---:|---:|---:|---:|---:|---:|"]
    for s in sizes:
        g = lambda case, temp="cold": m.get(f"{case}/{temp}/{s}")
        if g("classify") is None:
            continue
        lines.append(
            f"| {s.replace('x', '×')} | {fmt(g('classify'))} | {fmt(g('classify', 'hot'))} | "
            f"{fmt(g('classify_plain'))} | {fmt(g('read'))} | {fmt(g('memcpy'))} | "
            f"{ratio(g('classify'), g('read'))} | {ratio(g('classify_plain'), g('classify'))} |")
    lines += pipeline_tables(m, sizes)
    lines += model_tables(m, counter(doc, "bytes"))
    lines += sim_tables(m, counter(doc, "x_real_time"))
    return "\n".join(lines) + "\n"


def sim_tables(m, rates):
    """The simulator's closed loop against real time (issues 5 and 12)."""
    if "sim_second/176x144" not in m:
        return []
    x = rates.get("sim_second/176x144")
    xp = rates.get("sim_second_plain/176x144")
    out = ["", "### Simulator: one simulated second of the closed loop at 176×144", "",
           "| paper arena, 8 obstacles, 25 frames + 31 motion steps | ms per simulated second | × real time | one frame's render, µs |",
           "|---|---:|---:|---:|"]
    for name, case, rate, render in [
            ("hard renderer (3 lights + sun, shadows, automatic camera, changing light)",
             "sim_second/176x144", x, "sim_render/176x144"),
            ("plain renderer (issue 5)", "sim_second_plain/176x144", xp, "sim_render_plain/176x144")]:
        if case in m:
            out.append(f"| {name} | {m[case] / 1000:.1f} | {rate:.1f}× | {fmt(m.get(render))} |"
                       if rate else f"| {name} | – | – | – |")
    effects = [("no shadows", "sim_render_no_shadows"), ("no anti-aliasing", "sim_render_no_antialias"),
               ("no blur", "sim_render_no_blur"), ("no floor texture", "sim_render_no_texture"),
               ("linear (no gamma)", "sim_render_linear")]
    base = m.get("sim_render/176x144")
    if base and any(f"{c}/176x144" in m for _, c in effects):
        out += ["", "| one frame's render, 176×144 | µs | ÷ hard |", "|---|---:|---:|",
                f"| hard (every effect) | {fmt(base)} | 1.00 |"]
        for name, c in effects:
            v = m.get(f"{c}/176x144")
            if v:
                out.append(f"| {name} | {fmt(v)} | {v / base:.2f} |")
        p = m.get("sim_render_plain/176x144")
        if p:
            out.append(f"| plain (every effect off) | {fmt(p)} | {p / base:.2f} |")
    if "sim_floor_lighting/arena" in m:
        out += ["", f"The floor's light map of the arena (3 lights and the sun through windows, soft "
                f"shadows of every object): {m['sim_floor_lighting/arena'] / 1000:.0f} ms, once per run."]
    out.append("")
    verdict = "–" if not x else "met" if x >= 20 else f"**missed** (by {20 / x:.2f}×)"
    out.append(f"- simulation ÷ real time, headless, hard renderer: {x:.1f}× (target ≥ 20×) — {verdict}" if x
               else "- simulation ÷ real time: not measured")
    return out


def model_tables(m, nbytes):
    """The radial model beside occupancy grids of the same rays (issue 4)."""
    if "model_vision/72x8" not in m:
        return []
    out = ["", "### Radial model against an occupancy grid (µs per update)", "",
           "| | model vision | model motion | model total | grid 10 m, 8 layers: trace + shift "
           "| grid ÷ model | grid 10 m, 1 layer: trace + shift |",
           "|---|---:|---:|---:|---:|---:|---:|"]
    for a in ("72", "360"):
        v, mo = m.get(f"model_vision/{a}x8"), m.get(f"model_motion/{a}x8")
        g8 = (m.get(f"grid_raytrace/{a}x8/r5") or 0) + (m.get("grid_shift/8/r5") or 0)
        g1 = (m.get(f"grid_raytrace/{a}x1/r5") or 0) + (m.get("grid_shift/1/r5") or 0)
        total = (v or 0) + (mo or 0)
        out.append(f"| {a} slices × 8 types | {fmt(v)} | {fmt(mo)} | {fmt(total)} | {fmt(g8)} | "
                   f"{ratio(g8, total)} | {fmt(g1)} |")
    # Growth with the covered radius: the model at 72 slices (the camera's rays),
    # the model at the grid's resolution (2πr / 5 cm slices), the 8-layer grid.
    out += ["", "### How both grow with the covered radius r (8 types)", "",
            "| r | model 72 slices: µs, memory | model at 5 cm (2πr/5 cm slices): slices, µs, memory "
            "| grid 5 cm, 8 layers (72 rays): µs, memory | grid ÷ model-at-5 cm memory |",
            "|---|---|---|---|---:|"]
    equal = {}
    for n in m:
        mt = re.match(r"^model_vision/(\d+)x8/r(\d+)$", n)
        if mt:
            equal[mt.group(2)] = mt.group(1)
    m72 = (m.get("model_vision/72x8") or 0) + (m.get("model_motion/72x8") or 0)
    for r, label in (("2", "2.5 m"), ("5", "5 m"), ("10", "10 m")):
        a = equal.get(r)
        me = None if a is None else (m.get(f"model_vision/{a}x8/r{r}") or 0) + (m.get(f"model_motion/{a}x8/r{r}") or 0)
        mb = None if a is None else nbytes.get(f"model_vision/{a}x8/r{r}")
        g = (m.get(f"grid_raytrace/72x8/r{r}") or 0) + (m.get(f"grid_shift/8/r{r}") or 0)
        gb = nbytes.get(f"grid_raytrace/72x8/r{r}")
        out.append(f"| {label} | {fmt(m72)}, {kb(nbytes.get('model_vision/72x8'))} | {a or '–'}, {fmt(me)}, {kb(mb)} "
                   f"| {fmt(g)}, {kb(gb)} | {ratio(gb, mb)} |")
    g8 = (m.get("grid_raytrace/72x8/r5") or 0) + (m.get("grid_shift/8/r5") or 0)
    mb, gb = nbytes.get("model_vision/72x8"), nbytes.get("grid_raytrace/72x8/r5")
    out += ["", "Targets (72 slices × 8 types against the 10 m × 10 m, 8-layer grid):", ""]
    for label, value, goal in (("grid ÷ model time, vision + motion", g8 / m72 if m72 else None, 5),
                               ("grid ÷ model memory", gb / mb if mb and gb else None, 20)):
        verdict = "–" if value is None else "met" if value >= goal else f"**missed** (by {goal / value:.2f}×)"
        out.append(f"- {label}: {value:.1f}× (target ≥ {goal}×) — {verdict}" if value else f"- {label}: not measured")
    return out


def pipeline_tables(m, sizes):
    """The vision pipeline beside its baselines (issue 3), and its targets."""
    if not any(n.startswith("pipeline/") for n in m):
        return []
    out = ["", "### Vision pipeline against full-frame classification, OpenCV and memcpy", "",
           "| frame | step | pipeline cold | pipeline hot | fixed pose cold | no prefetch cold "
           "| geometry only | full_classify_scan cold | opencv_baseline cold | memcpy cold "
           "| opencv ÷ pipeline | memcpy ÷ pipeline |",
           "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|"]
    for s in sizes:
        for step in ("5deg", "1deg"):
            p = lambda case, temp="cold": m.get(f"{case}/{temp}/{s}/{step}")
            base = lambda case: m.get(f"{case}/cold/{s}")
            if p("pipeline") is None:
                continue
            out.append(
                f"| {s.replace('x', '×')} | {step[:-3]}° | {fmt(p('pipeline'))} | "
                f"{fmt(p('pipeline', 'hot'))} | {fmt(p('pipeline_fixed_pose'))} | "
                f"{fmt(p('pipeline_noprefetch'))} | {fmt(p('scan_geometry', 'hot'))} | "
                f"{fmt(p('full_classify_scan'))} | {fmt(base('opencv_baseline'))} | "
                f"{fmt(base('memcpy'))} | {ratio(base('opencv_baseline'), p('pipeline'))} | "
                f"{ratio(base('memcpy'), p('pipeline'))} |")
    out += ["", "Targets (single thread, cold medians, 5° steps, pose changing every frame):", ""]

    def target(label, value, goal, above=True):
        if value is None:
            return f"- {label}: not measured"
        ok = value >= goal if above else value <= goal
        verdict = "met" if ok else f"**missed** (by {goal / value:.2f}×)" if above else "**missed**"
        return f"- {label}: {value:.1f}× (target {'≥' if above else '≤'} {goal}×) — {verdict}"

    def r(a, b):
        return None if a is None or b is None else a / b

    out.append(target("OpenCV way ÷ pipeline at 176×144",
                      r(m.get("opencv_baseline/cold/176x144"), m.get("pipeline/cold/176x144/5deg")), 10))
    out.append(target("OpenCV way ÷ pipeline at 1920×1080",
                      r(m.get("opencv_baseline/cold/1920x1080"), m.get("pipeline/cold/1920x1080/5deg")), 40))
    for s in ("1280x720", "1920x1080"):
        out.append(target(f"memcpy ÷ pipeline at {s.replace('x', '×')} (faster than a copy: > 1)",
                          r(m.get(f"memcpy/cold/{s}"), m.get(f"pipeline/cold/{s}/5deg")), 1.0))
    return out


def main(argv):
    if len(argv) < 2:
        print(__doc__, file=sys.stderr)
        return 2
    with open(argv[1]) as f:
        doc = json.load(f)
    text = tables(doc)
    if len(argv) == 4 and argv[2] == "--update":
        with open(argv[3]) as f:
            page = f.read()
        if BEGIN not in page or END not in page:
            print(f"{argv[3]}: no {BEGIN} ... {END} markers", file=sys.stderr)
            return 1
        head, rest = page.split(BEGIN, 1)
        _, tail = rest.split(END, 1)
        with open(argv[3], "w") as f:
            f.write(head + BEGIN + "\n" + text + END + tail)
        print(f"updated {argv[3]}")
    else:
        sys.stdout.write(text)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
