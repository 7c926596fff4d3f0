#!/usr/bin/env python3
"""vsonar detect in Python: train the example table, then the ranges of the
objects on every ground ray of the example frame, as vsonar detect's JSON.

    PYTHONPATH=build/python python3 examples/python/detect.py        (after make build)
    python3 examples/python/detect.py                                (after make install)
    python3 examples/python/detect.py --table field.tm my_frame.png

The same JSON as

    build/bin/vsonar train --image examples/data/field_train.png \\
        --labels examples/data/field_train_labels.png -o field.tm
    build/bin/vsonar detect --set colors.table=field.tm --image examples/data/field_test.png
"""
import argparse
import json
import os
import sys

import vsonar

HERE = os.path.dirname(os.path.abspath(__file__))
DATA = os.path.join(HERE, "..", "data")


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("image", nargs="?", default=os.path.join(DATA, "field_test.png"))
    parser.add_argument("--config", help="robot config YAML (default: the RoboCup preset)")
    parser.add_argument("--set", action="append", default=[], metavar="KEY.PATH=VALUE",
                        help="override one config key, as vsonar --set")
    parser.add_argument("--table", help="colour table .tm (default: trained on the example frame)")
    args = parser.parse_args()
    try:
        config = vsonar.load_config(args.config, set=args.set)
        if args.table:
            table = vsonar.ColorTable.read(args.table)
        else:
            # Training images and masks painted in the classes' display_rgb.
            image = vsonar.read_image(os.path.join(DATA, "field_train.png"))
            labels = vsonar.read_image(os.path.join(DATA, "field_train_labels.png"))
            table = vsonar.train(config, [image], [labels])
        pipeline = vsonar.Pipeline(config, table)
        detections = pipeline.process(vsonar.read_image(args.image))
    except (vsonar.Error, ValueError) as e:
        sys.exit(f"detect.py: error: {e}")
    print(json.dumps(detections.to_dict(), indent=2))
    # The same as arrays: one row per ground ray, one column per object type.
    seen = detections.ranges[detections.in_view]
    print(f"{int(detections.in_view.sum())} rays in view, {int((seen == seen).sum())} detections",
          file=sys.stderr)


if __name__ == "__main__":
    main()
