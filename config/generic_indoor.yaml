# vsonar preset: a small indoor robot on a known floor of several colours
# (e.g. grey tiles with a beige rug), with tape lines that it may drive over.
# Anything that is not floor or tape is an obstacle.
#
# Train the floor from a region known to be free, e.g. the bottom of the image:
#   vsonar train --config config/generic_indoor.yaml --image frame.png \
#       --floor-region 0,400,640,400,640,480,0,480 --floor-class floor_grey -o floor.tm

camera:
  # A 640x480 webcam with a 60 degree horizontal field of view; replace with
  # the path of your camera's ROS camera_info YAML (relative to this file).
  camera_info:
    image_width: 640
    image_height: 480
    camera_matrix: {rows: 3, cols: 3, data: [554.3, 0, 319.5, 0, 554.3, 239.5, 0, 0, 1]}
    distortion_model: plumb_bob
    distortion_coefficients: {rows: 1, cols: 5, data: [0, 0, 0, 0, 0]}
  pose:
    xyz: [0.10, 0.0, 0.30]    # a camera 30 cm above the floor, 10 cm ahead of the axle
    rpy_deg: [0, 25, 0]

colors:
  unknown_class: obstacle
  training:
    decay_rate: 0.5
    min_evidence: 1.0
  classes:
    - {name: obstacle,    display_rgb: [255, 0, 255]}
    - {name: floor_grey,  display_rgb: [96, 96, 96],   confidence: 0.6}
    - {name: floor_beige, display_rgb: [200, 180, 140], confidence: 0.6}
    - {name: tape,        display_rgb: [255, 255, 0],   confidence: 0.7}

scan:
  angle_increment_deg: 5
  min_range_m: 0.0
  max_range_m: 4.0

model:
  too_old_s: 4.0              # forget what was not seen again for 4 s
  # ... except within 0.4 m of the body's centre (the view begins 0.37 m ahead
  # of it: what is nearer the camera never sees again): forgotten once odometry
  # has moved it 0.5 m since it was seen (docs/algorithm.md §6).
  keep_near_m: 0.4
  keep_near_moved_m: 0.5
  max_gap_m: 0.3              # connect neighbouring points closer than this

behavior:
  max_avoid_dist_m: 1.2
  stop_avoid_dist_m: 0.3
  max_speed_mps: 0.3
  body_length_m: 0.35
  body_width_m: 0.3
  corridor_stop_m: 0.2        # the camera's blind zone ahead of the body (0.19 m)
  avoid_types: [obstacle]

objects:
  floor_classes: [floor_grey, floor_beige]
  ignore_classes: [tape]
  types:
    - {name: obstacle, ok: [obstacle], best: obstacle, k: 5, display_rgb: [255, 0, 255]}
