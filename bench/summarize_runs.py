#!/usr/bin/env python3
"""The closed-loop table of README.md / docs/benchmarks.md from `vsonar sim` summaries.

    python3 bench/summarize_runs.py out/loop/hard100/summary.json [more summary.json ...]

One column per summary: collisions, coverage, distance, speed, clearance, range error, drift.
"""
import json
import statistics
import sys


def column(path):
    runs = json.load(open(path))["runs"]
    n = len(runs)
    cov = [r["coverage"] for r in runs]
    clear = sorted(r["min_clearance_m"] for r in runs)
    med = sorted(r["range_error_median_m"] for r in runs if r["range_samples"] > 0)
    p95 = sorted(r["range_error_p95_m"] for r in runs if r["range_samples"] > 0)
    hit = [r for r in runs if r["collisions"] > 0]
    moving = sum(r["collisions_moving"] for r in runs)
    unseen = sum(r["collisions_moving_unseen"] for r in runs)
    return {
        "runs": f"{n}",
        "runs with a collision": f"**{len(hit)}**" + (
            " (seeds " + ", ".join(str(r["seed"]) for r in hit[:12]) + ("…" if len(hit) > 12 else "") + ")"
            if hit else ""),
        "collisions (with walkers; of those unseen before reach)":
            f"{sum(r['collisions'] for r in runs)} ({moving}; {unseen})",
        "time to the first collision, median": (
            f"{statistics.median(r['time_to_first_collision_s'] for r in hit):.0f} s" if hit else "–"),
        "coverage, mean (min–max)": f"{100 * statistics.mean(cov):.1f}% ({100 * min(cov):.0f}–{100 * max(cov):.0f}%)",
        "distance per run, mean": f"{statistics.mean(r['distance_m'] for r in runs):.1f} m",
        "mean speed": f"{statistics.mean(r['mean_speed_mps'] for r in runs):.3f} m/s",
        "least clearance, median of runs (least of all)":
            f"{1000 * clear[n // 2]:.0f} mm ({1000 * max(0.0, clear[0]):.1f} mm)",
        "range error median / p95 (median of runs)":
            f"{1000 * med[len(med) // 2]:.1f} mm / {1000 * p95[len(p95) // 2]:.0f} mm" if med else "–",
        "worst run's p95 range error": f"{1000 * p95[-1]:.0f} mm" if p95 else "–",
        "odometry drift after the run, mean": f"{100 * statistics.mean(r['final_odometry_error_m'] for r in runs):.1f} cm",
    }


def main(paths):
    cols = [column(p) for p in paths]
    print("| | " + " | ".join(paths) + " |")
    print("|---|" + "---:|" * len(paths))
    for key in cols[0]:
        print(f"| {key} | " + " | ".join(c[key] for c in cols) + " |")


if __name__ == "__main__":
    main(sys.argv[1:])
