# The Falcons' MSL robot cameras (../shared/data/real/msl-robocup, Apache-2.0; not part
# of this repository): 608x800 portrait JPEGs through a strong fisheye, no calibration
# published. The camera below is a guess, so ranges are approximate and positions in
# the image are exact (examples/real/score_msl.py scores in pixels for that reason):
# - equidistant (r = f·θ) with no further terms, f = 300 px: ±58° across the width;
#   with it the centre circle (4 m across) seen from beside it measures ~3.6 m;
# - 0.75 m high, pitched 2° down: the hall's far edge sits just under the image's
#   middle row in every frame, as it does for a nearly level camera;
# - the lens mount's black corners at the bottom are the body (scan.body_mask).
# Lines are white, as are the boards and walls around the field: the RoboCup preset's
# wall and stripe rules (docs/algorithm.md §5) tell them apart by geometry.
camera:
  camera_info:
    image_width: 608
    image_height: 800
    distortion_model: equidistant
    distortion_coefficients: {rows: 1, cols: 4, data: [0, 0, 0, 0]}
    camera_matrix: {rows: 3, cols: 3, data: [300, 0, 303.5, 0, 300, 399.5, 0, 0, 1]}
  pose: {xyz: [0, 0, 0.75], rpy_deg: [0, 2, 0]}
colors:
  unknown_class: unknown
  classes:
    - {name: unknown, display_rgb: [255, 0, 255]}
    - {name: turf, display_rgb: [0, 160, 0], confidence: 0.6, shade_min: 0.4, shade_max: 2.0}
    - {name: white, display_rgb: [255, 255, 255], confidence: 0.6}
objects:
  floor_classes: [turf]
  types:
    - {name: wall, ok: [white, unknown], best: white, k: 3, min_width_m: 0.05, min_width_rel: 0.25,
       max_floor_after: 0.5, floor_after_px: 3, min_across_m: 0.1, display_rgb: [255, 255, 255]}
    - {name: stripe, ok: [white], best: white, k: 5, unless: wall, occludes: false,
       display_rgb: [180, 180, 255]}
    - {name: obstacle, ok: [unknown], best: unknown, k: 5, min_width_m: 0.04, edge_of: [white],
       edge_px: 2, display_rgb: [255, 0, 255]}
scan:
  max_range_m: 15
  body_mask: [[0, 650], [70, 735], [160, 785], [300, 792], [440, 785], [530, 735], [608, 650],
              [608, 800], [0, 800]]
