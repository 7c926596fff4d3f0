# vsonar on real images: the TORSO-21 (Hamburg Bit-Bots) RoboCup humanoid field
# images in ../shared/data/real/torso21-bitbots-examples (MIT; not part of this
# repository). The camera parameters are not published: this is a guess (a
# 70 degree lens 0.55 m high, pitched 35 degrees down), so ranges are only
# roughly right; ordering and image positions are what to look at.
# examples/real/run_torso21.sh DATA_DIR OUT_DIR runs it.
camera:
  camera_info:
    image_width: 800
    image_height: 600
    camera_matrix: {rows: 3, cols: 3, data: [571.4, 0, 399.5, 0, 571.4, 299.5, 0, 0, 1]}
  pose: {xyz: [0, 0, 0.55], rpy_deg: [0, 35, 0]}
colors:
  unknown_class: obstacle
  classes:
    - {name: obstacle, display_rgb: [255, 0, 255]}
    - {name: turf, display_rgb: [0, 160, 0], confidence: 0.6, shade_min: 0.4, shade_max: 2.0}
    - {name: line, display_rgb: [255, 255, 255], confidence: 0.6}
objects:
  floor_classes: [turf]
  ignore_classes: [line]
  types:
    - {name: obstacle, ok: [obstacle], best: obstacle, k: 5}
scan: {max_range_m: 5}
