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
    head = ("| frame | classify cold | classify hot | plain per-pixel cold | read cold (floor) "
            "| memcpy cold | classify ÷ read, cold | plain ÷ classify, cold |")
    lines += [head, "|---|---:|---:|---:|---:|---:|---:|---:|"]
    for s in sizes:
        g = lambda case, temp="cold": m.get(f"{case}/{temp}/{s}")
        lines.append(
            f"| {s.replace('x', '×')} | {fmt(g('classify'))} | {fmt(g('classify', 'hot'))} | "
            f"{fmt(g('classify_plain'))} | {fmt(g('read'))} | {fmt(g('memcpy'))} | "
            f"{ratio(g('classify'), g('read'))} | {ratio(g('classify_plain'), g('classify'))} |")
    return "\n".join(lines) + "\n"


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
