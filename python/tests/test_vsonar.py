"""The Python module against the command line it mirrors (issue 16, item 1).

Run by `make test` (ctest: python_tests) with PYTHONPATH at build/python,
VSONAR_CLI the command and VSONAR_SOURCE_DIR the source tree.
"""
import json
import math
import os
import subprocess
import sys

import numpy as np
import pytest

import vsonar

SOURCE = os.environ.get("VSONAR_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))
CLI = os.environ.get("VSONAR_CLI", os.path.join(SOURCE, "build", "bin", "vsonar"))
DATA = os.path.join(SOURCE, "examples", "data")


def cli(*args, cwd=None):
    r = subprocess.run([CLI, *args], capture_output=True, text=True, cwd=cwd)
    assert r.returncode == 0, r.stderr
    return r


def yuyv_of(rgb):
    """RGB (H, W, 3) to packed YUYV (H, W, 2) as vsonar's rgbToYuv422 does it:
    BT.601 full range in 16-bit fixed point, each pair's chroma averaged."""
    r, g, b = (rgb[..., i].astype(np.int64) for i in range(3))
    y = (19595 * r + 38470 * g + 7471 * b + 32768) >> 16
    u = ((-11058 * r - 21710 * g + 32768 * b + 32768) >> 16) + 128
    v = ((32768 * r - 27439 * g - 5329 * b + 32768) >> 16) + 128
    y, u, v = (np.clip(c, 0, 255) for c in (y, u, v))
    u2 = (u[:, 0::2] + u[:, 1::2] + 1) // 2
    v2 = (v[:, 0::2] + v[:, 1::2] + 1) // 2
    out = np.empty(rgb.shape[:2] + (2,), np.uint8)
    out[:, :, 0] = y
    out[:, 0::2, 1] = u2
    out[:, 1::2, 1] = v2
    return out


@pytest.fixture(scope="module")
def trained(tmp_path_factory):
    """The example table trained by the command, and the config naming it."""
    d = tmp_path_factory.mktemp("trained")
    table = str(d / "field.tm")
    cli("train", "--image", f"{DATA}/field_train.png", "--labels",
        f"{DATA}/field_train_labels.png", "-o", table)
    return table, vsonar.load_config(set=[f"colors.table={table}"])


def test_config_is_the_preset_with_overrides():
    c = vsonar.load_config()
    assert c.path == vsonar.PRESET and c.path.endswith("robocup_aibo.yaml")
    assert (c.width, c.height) == (176, 144)
    assert "floor_green" in c.classes and "wall" in c.types
    assert set(c.avoid_types) <= set(c.types)
    wide = vsonar.load_config(set=["camera.camera_info.image_width=352",
                                   "camera.camera_info.image_height=288"])
    assert wide.width == 352
    assert "max_range_m: 7" in vsonar.load_config(set=["scan.max_range_m=7"]).yaml


def test_errors_are_exceptions_with_the_commands_messages(tmp_path):
    with pytest.raises(ValueError, match=r"scan\.max_range_m: expected a number, got 'abc'"):
        vsonar.load_config(set=["scan.max_range_m=abc"])
    with pytest.raises(vsonar.Error, match="no/such.yaml"):
        vsonar.load_config(str(tmp_path / "no/such.yaml"))
    assert issubclass(vsonar.Error, RuntimeError)
    with pytest.raises(vsonar.Error, match="colors.table"):
        vsonar.ColorTable.of_config(vsonar.load_config())  # the preset names no table
    with pytest.raises(vsonar.Error, match="bad.tm: not a CMVision .tm table"):
        bad = tmp_path / "bad.tm"
        bad.write_bytes(b"not a table")
        vsonar.ColorTable.read(str(bad))


def test_train_gives_the_table_vsonar_train_gives(tmp_path, trained):
    table, config = trained
    image = vsonar.read_image(f"{DATA}/field_train.png")
    labels = vsonar.read_image(f"{DATA}/field_train_labels.png")
    assert image.shape == (144, 176, 3) and image.dtype == np.uint8
    ours = vsonar.train(config, [image], [labels])
    ours.write(str(tmp_path / "py.tm"))
    assert (tmp_path / "py.tm").read_bytes() == open(table, "rb").read()
    # Class ids work as masks too (255: no example): the same table.
    ids = ours.classify(image)
    assert ids.shape == (144, 176) and ids.max() < len(config.classes)
    masked = np.where((labels == 0).all(axis=2), 255, ids).astype(np.uint8)
    assert vsonar.train(config, [image], [masked]).classify(image).shape == ids.shape


def test_train_from_regions_per_image(trained):
    _, config = trained
    image = vsonar.read_image(f"{DATA}/field_train.png")
    floor = config.classes.index("floor_green")
    # The bottom strip is carpet in the example scene: floor from a region only.
    strip = [(0, 120), (175, 120), (175, 143), (0, 143)]
    table = vsonar.train(config, [image], regions=[(0, "floor_green", strip)])
    ids = table.classify(image)
    assert (ids[125:, :] == floor).mean() > 0.95
    with pytest.raises(vsonar.Error, match="covers no pixel of image 0"):
        vsonar.train(config, [image], regions=[(0, "floor_green", [(500, 500), (600, 500), (600, 600)])])
    with pytest.raises(vsonar.Error, match="class 'lava' is not defined"):
        vsonar.train(config, [image], regions=[(None, "lava", strip)])
    with pytest.raises(vsonar.Error, match="2 label masks for 1 images"):
        vsonar.train(config, [image], [image, image])


def test_process_gives_what_vsonar_detect_gives(tmp_path, trained):
    table, config = trained
    out = tmp_path / "d.json"
    cli("detect", "--set", f"colors.table={table}", "--image", f"{DATA}/field_test.png",
        "--json", str(out))
    want = json.loads(out.read_text())
    pipeline = vsonar.Pipeline(config, vsonar.ColorTable.of_config(config))
    d = pipeline.process(vsonar.read_image(f"{DATA}/field_test.png"))
    assert d.to_dict() == want
    # The arrays say the same as the dict, ray by ray.
    assert d.ranges.shape == (len(d), len(config.types)) and d.types == config.types
    by_angle = {round(r["angle_rad"], 6): r for r in want["rays"]}
    assert int(d.in_view.sum()) == len(want["rays"]) > 5
    for k in np.flatnonzero(d.in_view):
        ray = by_angle[round(float(d.angles[k]), 6)]
        assert d.visible_end[k] == pytest.approx(ray["visible_end_m"], abs=1e-4)
        for t, name in enumerate(d.types):
            if name in ray["objects"]:
                o = ray["objects"][name]
                assert (d.u[k, t], d.v[k, t]) == (o["u"], o["v"])
                assert d.x[k, t] == pytest.approx(o["x_m"], abs=1e-4)
                if o["range_m"] == "-inf":
                    assert d.ranges[k, t] == -math.inf
                else:
                    assert d.ranges[k, t] == pytest.approx(o["range_m"], abs=1e-4)
            else:
                assert math.isnan(d.ranges[k, t])
    assert np.isnan(d.visible_start[~d.in_view]).all()


def test_yuyv_is_read_in_place_with_padded_rows(trained):
    _, config = trained
    pipeline = vsonar.Pipeline(config, vsonar.ColorTable.of_config(config))
    rgb = vsonar.read_image(f"{DATA}/field_test.png")
    yuyv = yuyv_of(rgb)
    flat = pipeline.process(yuyv.reshape(144, 352))
    packed = pipeline.process(yuyv)
    # Rows padded to 400 bytes: a view into a larger buffer, not a copy.
    buffer = np.zeros((144, 400), np.uint8)
    buffer[:, :352] = yuyv.reshape(144, 352)
    padded = pipeline.process(buffer[:, :352])
    for d in (flat, padded):
        np.testing.assert_array_equal(d.ranges, packed.ranges)
    # YUYV's shared chroma moves a few pixels' classes at most: the same objects.
    from_rgb = pipeline.process(rgb)
    found = ~np.isnan(from_rgb.ranges)
    assert (found == ~np.isnan(packed.ranges)).mean() > 0.95
    # UYVY: the same bytes reordered.
    uyvy = yuyv[:, :, ::-1].copy()
    uyvy = uyvy.reshape(144, 176, 2)
    np.testing.assert_array_equal(pipeline.process(uyvy, format="uyvy").ranges, packed.ranges)


def test_bad_frames_and_poses_raise(trained):
    _, config = trained
    pipeline = vsonar.Pipeline(config, vsonar.ColorTable.of_config(config))
    rgb = vsonar.read_image(f"{DATA}/field_test.png")
    with pytest.raises(vsonar.Error, match="is 10x10 but the camera_info is for 176x144"):
        pipeline.process(np.zeros((10, 10, 3), np.uint8))
    with pytest.raises(vsonar.Error, match="uint8"):
        pipeline.process(rgb.astype(np.float32))
    with pytest.raises(vsonar.Error, match="packed"):
        pipeline.process(np.zeros((144, 352, 3), np.uint8)[:, ::2])
    with pytest.raises(vsonar.Error, match="shape"):
        pipeline.process(np.zeros((144, 176, 4), np.uint8))
    with pytest.raises(vsonar.Error, match="pose"):
        pipeline.process(rgb, pose=np.eye(3))
    with pytest.raises(vsonar.Error, match="at or below the floor"):
        pipeline.process(rgb, pose={"xyz": [0, 0, -0.1], "rpy": [0, 0.35, 0]})
    # The configured pose three ways: the same detections.
    pose = {"xyz": [0.05, 0, 0.2], "rpy": [0, math.radians(20), 0]}
    a = pipeline.process(rgb).ranges
    b = pipeline.process(rgb, pose=pose).ranges
    c = pipeline.process(rgb, pose=(pose["xyz"], pose["rpy"])).ranges
    np.testing.assert_array_equal(a, b)
    np.testing.assert_array_equal(a, c)


def test_array_likes_are_kept_alive_and_checked(trained):
    """Review finding: a frame that is not an ndarray is converted once and kept
    alive while the pipeline reads it (a list, a tuple of images); odd-width
    4:2:2 and non-rigid poses are refused; regions for images not given too."""
    _, config = trained
    table = vsonar.ColorTable.of_config(config)
    rgb = vsonar.read_image(f"{DATA}/field_test.png")
    want = vsonar.Pipeline(config, table).process(rgb).ranges
    sonar = vsonar.Sonar(config, table)
    as_list = np.asarray(rgb).tolist()  # plain Python ints: converted to int64, refused
    with pytest.raises(vsonar.Error, match="uint8"):
        sonar.add_frame(0.0, as_list)

    class ArrayLike:  # what PIL images and h5py datasets look like to numpy
        def __array__(self, dtype=None):
            return rgb.copy()
    assert sonar.add_frame(0.04, ArrayLike())
    np.testing.assert_array_equal(sonar.detections.ranges, want)
    ids = table.classify(ArrayLike())
    assert ids.shape == (144, 176)
    image = vsonar.read_image(f"{DATA}/field_train.png")
    labels = vsonar.read_image(f"{DATA}/field_train_labels.png")
    t1 = vsonar.train(config, (ArrayLike(),), (labels,))  # tuples, array-likes
    assert t1.classify(rgb).shape == (144, 176)
    with pytest.raises(vsonar.Error, match="even width"):
        table.classify(np.zeros((64, 63, 2), np.uint8))
    with pytest.raises(vsonar.Error, match="rigid"):
        vsonar.Pipeline(config, table).process(rgb, pose=np.diag([2.0, 2.0, 2.0, 1.0]))
    with pytest.raises(vsonar.Error, match="image 3 of 1 images"):
        vsonar.train(config, [image], regions=[(3, "floor_green", [(0, 0), (9, 0), (9, 9)])])
    with pytest.raises(vsonar.Error, match="uint8"):
        vsonar.train(config, [image], [labels.astype(np.float32)])


def test_record_words_warnings_as_vsonar_run(trained):
    """The warnings of a frame (the odometry before it, the frame) in run's words,
    and only that frame's."""
    _, config = trained
    sonar = vsonar.Sonar(config, vsonar.ColorTable.of_config(config))
    rgb = vsonar.read_image(f"{DATA}/field_test.png")
    sonar.add_odometry(0.0, 0.0, 0.0, 0.0, id=2)
    sonar.add_frame(0.0, rgb)
    assert sonar.record(0, "f0")["frame"] == 0 and "warnings" not in sonar.record(0, "f0")
    sonar.add_odometry(0.04, 5.0, 0.0, 0.0, id=3)  # a jump: the model is cleared
    sonar.add_frame(0.04, rgb)
    r = sonar.record(1, "f1")
    assert r["t"] == 0.04
    assert len(r["warnings"]) == 1 and r["warnings"][0].startswith("odometry.csv:3: t = 0.040000: ")
    assert len(sonar.warnings()) == 1
    sonar.add_frame(0.08, rgb)
    assert sonar.warnings() == [] and "warnings" not in sonar.record(2, "f2")


def test_threads_share_a_sonar(trained):
    """Odometry from one thread, frames from another: they take turns, and the
    loop ends where a single thread's would."""
    import threading
    _, config = trained
    table = vsonar.ColorTable.of_config(config)
    rgb = vsonar.read_image(f"{DATA}/field_test.png")
    frames = [(k / 25.0) for k in range(40)]
    one = vsonar.Sonar(config, table)
    for t in frames:
        one.add_odometry(t, 0.01 * t, 0.0, 0.0)
        one.add_frame(t, rgb)
    two = vsonar.Sonar(config, table)
    done = threading.Event()

    def reader_loop():
        while not done.is_set():
            two.scan(), two.command(), two.model_points()
    reader = threading.Thread(target=reader_loop)
    reader.start()
    for t in frames:
        two.add_odometry(t, 0.01 * t, 0.0, 0.0)
        two.add_frame(t, rgb)
    done.set()
    reader.join()
    np.testing.assert_array_equal(one.scan(), two.scan())


def test_sonar_replays_the_simulators_loop(tmp_path):
    """The one sonar loop: a recording of the simulator fed to vsonar.Sonar as
    vsonar run feeds it gives the loop's own answers, line for line."""
    sim = tmp_path / "sim"
    cli("sim", "--seconds", "3", "--seed", "4", "--video", "0", "--record", "-o", str(sim))
    rec = sim / "record"
    config = vsonar.load_config(str(rec / "config.yaml"))
    sonar = vsonar.Sonar(config, vsonar.ColorTable.of_config(config))
    poses = [json.loads(l) for l in (rec / "poses.jsonl").read_text().splitlines()]
    odometry = [tuple(map(float, l.split(","))) for l in
                (rec / "odometry.csv").read_text().splitlines()[1:]]
    want = [json.loads(l) for l in (rec / "sonar.jsonl").read_text().splitlines()]
    assert len(want) == len(poses) == 76
    frames = sorted(os.listdir(rec / "frames"))
    next_odometry = 0
    turned = 0
    for i, (name, pose) in enumerate(zip(frames, poses)):
        t = i / 25.0
        assert pose["t"] == t
        while next_odometry < len(odometry) and not odometry[next_odometry][0] > t:
            sonar.add_odometry(*odometry[next_odometry])
            next_odometry += 1
        frame = np.fromfile(rec / "frames" / name, np.uint8).reshape(144, 176, 2)
        assert sonar.add_frame(t, frame, pose=pose)
        got = sonar.record(frame=i, name=name)
        assert got == want[i], f"frame {i}"
        scan = sonar.scan()
        assert scan.shape == (72,)
        assert [None if math.isnan(r) else ("inf" if r == math.inf else round(r, 4))
                for r in scan] == want[i]["scan"]["ranges"]
        turned += abs(sonar.command()["turn_rad_s"]) > 0.1
    points = sonar.model_points()
    assert len(points["x_m"]) > 10
    assert set(points) == {"angle_rad", "type", "x_m", "y_m", "last_seen_s", "moved_m"}
    assert (points["moved_m"] >= 0.0).all() and (points["moved_m"] <= 0.5).all()
    assert (points["last_seen_s"] <= 3.0).all() and points["type"].max() < len(config.types)
    assert sonar.warnings() == []
    assert sonar.last_frame_had_vision and sonar.time == pytest.approx(3.0)


def test_the_example_script_reproduces_vsonar_detect(tmp_path, trained):
    table, _ = trained
    out = tmp_path / "d.json"
    cli("detect", "--set", f"colors.table={table}", "--image", f"{DATA}/field_test.png",
        "--json", str(out))
    script = os.path.join(SOURCE, "examples", "python", "detect.py")
    # As written in its docstring: the table trained in Python, then the test frame.
    r = subprocess.run([sys.executable, script], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert json.loads(r.stdout) == json.loads(out.read_text())
    # ... or a table from a file, on an image given.
    r = subprocess.run([sys.executable, script, "--table", table, f"{DATA}/field_test.png"],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert json.loads(r.stdout) == json.loads(out.read_text())
