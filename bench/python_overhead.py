#!/usr/bin/env python3
"""What the Python binding adds per frame (issue 16: target <= 2 us at 176x144).

    PYTHONPATH=build/python /usr/bin/python3 bench/python_overhead.py [--frames N] [--rounds R]

Each round times Pipeline.process from Python on N frames and the same frame
through the C++ pipeline N times in the same process (no Python between), side
by side; the table gives the medians over the rounds and their difference,
the binding's cost: argument checks, the view on the array, the detections
copied out. Both frames are read in place (an RGB one is turned into YUV pixel
by pixel by the core as the pipeline reads it, PixelFormat::kRgb).
"""
import argparse
import os
import statistics
import time

import numpy as np

import vsonar

HERE = os.path.dirname(os.path.abspath(__file__))
DATA = os.path.join(HERE, "..", "examples", "data")


def yuyv_of(rgb):
    r, g, b = (rgb[..., i].astype(np.int64) for i in range(3))
    y = np.clip((19595 * r + 38470 * g + 7471 * b + 32768) >> 16, 0, 255)
    u = np.clip(((-11058 * r - 21710 * g + 32768 * b + 32768) >> 16) + 128, 0, 255)
    v = np.clip(((32768 * r - 27439 * g - 5329 * b + 32768) >> 16) + 128, 0, 255)
    out = np.empty(rgb.shape[:2] + (2,), np.uint8)
    out[:, :, 0] = y
    out[:, 0::2, 1] = (u[:, 0::2] + u[:, 1::2] + 1) // 2
    out[:, 1::2, 1] = (v[:, 0::2] + v[:, 1::2] + 1) // 2
    return out


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--frames", type=int, default=20000)
    p.add_argument("--rounds", type=int, default=7)
    args = p.parse_args()
    config = vsonar.load_config()
    image = vsonar.read_image(os.path.join(DATA, "field_train.png"))
    labels = vsonar.read_image(os.path.join(DATA, "field_train_labels.png"))
    pipeline = vsonar.Pipeline(config, vsonar.train(config, [image], [labels]))
    test = vsonar.read_image(os.path.join(DATA, "field_test.png"))
    frames = {"YUYV": yuyv_of(test), "RGB": test}
    rows = []
    for name, frame in frames.items():
        py_us, cpp_us = [], []
        for _ in range(args.rounds):
            process = pipeline.process
            t0 = time.perf_counter()
            for _ in range(args.frames):
                process(frame)
            py_us.append(1e6 * (time.perf_counter() - t0) / args.frames)
            cpp_us.append(1e6 * pipeline._native_seconds_per_frame(frame, args.frames))
        py, cpp = statistics.median(py_us), statistics.median(cpp_us)
        rows.append((name, py, cpp, py - cpp))
    print(f"176x144, {args.frames} frames x {args.rounds} rounds, medians (us per frame)")
    print("| frame | Pipeline.process from Python | the C++ pipeline | the binding adds |")
    print("|---|---:|---:|---:|")
    for name, py, cpp, extra in rows:
        print(f"| {name} | {py:.2f} | {cpp:.2f} | {extra:.2f} |")


if __name__ == "__main__":
    main()
