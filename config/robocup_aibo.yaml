# vsonar preset: the paper's setting (Lenser & Veloso), a Sony AIBO ERS-210 on a
# RoboCup legged-league field: green carpet, white walls and stripes, an orange
# ball, cyan and yellow goals, red and blue robots. Everything else is unknown.
#
# Train a table for your field and lighting, then point colors.table at it:
#   vsonar train --config config/robocup_aibo.yaml --image IMG --labels MASK -o field.tm
#   vsonar classify --config config/robocup_aibo.yaml --set colors.table=field.tm --image IMG -o seg.png

camera:
  # The AIBO ERS-210 camera: 176x144, about 55 degrees horizontally. A path to a
  # ROS camera_info YAML file works here too (relative to this file).
  camera_info:
    image_width: 176
    image_height: 144
    camera_matrix: {rows: 3, cols: 3, data: [169.05, 0, 87.5, 0, 169.05, 71.5, 0, 0, 1]}
    distortion_model: none
    distortion_coefficients: {rows: 1, cols: 0, data: []}
  pose:
    xyz: [0.05, 0.0, 0.20]    # the AIBO's head camera, metres in base_footprint
    rpy_deg: [0, 20, 0]       # pitched 20 degrees down

colors:
  # table: field.tm           # a trained .tm, relative to this file's folder
  unknown_class: unknown
  training:
    decay_rate: 0.5           # the paper's geometric decay per Manhattan step
    min_evidence: 1.0         # boxes with less total weight stay unknown
  # display_rgb: the colour of the class in label masks and segmented images.
  classes:
    - {name: unknown,     display_rgb: [128, 128, 128]}
    # A table trained on frames of one light only: add shade_min: 0.4 (and
    # shade_max: 1.25) to floor_green so that its shadows stay floor (docs/
    # algorithm.md §2). Trained on many lights, as the shipped table, it needs
    # none: the shades then let the floor claim the dark inside of the goals.
    - {name: floor_green, display_rgb: [0, 160, 0],     confidence: 0.6}
    - {name: white,       display_rgb: [255, 255, 255], confidence: 0.6}
    - {name: orange,      display_rgb: [255, 128, 0],   confidence: 0.6}
    - {name: cyan,        display_rgb: [0, 200, 255],   confidence: 0.6}
    - {name: yellow,      display_rgb: [255, 230, 0],   confidence: 0.6}
    - {name: red,         display_rgb: [220, 0, 0],     confidence: 0.6}
    - {name: blue,        display_rgb: [0, 0, 220],     confidence: 0.6}

scan:
  angle_increment_deg: 5      # the paper's spacing
  min_range_m: 0.0
  # To the horizon, nearly: at 0.2 m a pixel row covers ~0.5 m of floor at 3 m
  # and ~10 m at 20 m, so far walls are still found (recall of walls 25% at
  # 3 m, 70% at 20 m on hard scenes) for ~10 more pixels per scan line.
  max_range_m: 20.0
  # Sensor noise splits runs under k (hard scenes: recall 60% -> 67% with it):
  # each scan pixel is classified from its mean with its neighbours across the
  # scan line (left and right of a steep line, above and below a flat one), so
  # boundaries that cross the line stay in place.
  smooth_px: 1

# The paper's object types (section II "Object detection"): the first set of
# runs made only of `ok` classes with at least k more pixels of `best` than of
# all the others. A white set (white, and unknown pixels while white still
# leads by k: shaded and beige walls lie between the two) is a wall when it
# rises in the image as upright things do (as if flat, it covers at least
# 50 mm and a quarter of its range of floor: a wall of 4 cm or more seen from
# 0.2 m), no more than half of the pixels right after it (as many as it has,
# at most 3) are carpet (beyond a line or a mat lies floor) and, walked
# across the scan line over white, it covers at least 10 cm of floor (a line
# seen end-on is long along the ray but only 2.5-5 cm across); otherwise a
# stripe, which does not
# hide what lies behind it. An unknown set of 1-2 pixels
# beside white is a blurred line edge; one that covers under 4 cm of floor as
# if flat is speckle or a line's mixed pixels (an upright thing 1.5 cm tall at
# 0.5 m covers 4 cm; tape less than 4 cm wide along the ray is lost with it).
# Robots, the ball and goals bridge noise of up to 2 pixels inside them; an
# unknown obstacle bridges up to 4 pixels of the other objects' colours (a box
# between the table's classes), never carpet (the floor between two things)
# nor white (a line between its mixed edges). An unknown obstacle followed
# within 20 pixels and 0.1 m of floor by a robot's uniform becomes that robot.
model:
  too_old_s: 4.0              # forget what was not seen again for 4 s
  # ... except within 0.3 m of the body's centre (the camera sees the floor from
  # 0.26 m: what is nearer it never sees again): forgotten once odometry has
  # moved it 0.5 m since it was seen (drift grows with motion, not time; §6).
  keep_near_m: 0.3
  keep_near_moved_m: 0.5
  max_gap_m: 0.3              # connect neighbouring points closer than this

# The paper's wander (section IV). Stripes and the ball are walked over / through.
behavior:
  max_avoid_dist_m: 1.0
  stop_avoid_dist_m: 0.25
  max_speed_mps: 0.2
  body_length_m: 0.2   # the ERS-7's body, its origin at the centre
  body_width_m: 0.15
  # The camera sees the floor from 0.26 m ahead of the body's centre (pitch 20,
  # vertical half-FOV 23 degrees, 0.2 m up): 0.16 m ahead of its nose is blind.
  corridor_stop_m: 0.16
  avoid_types: [wall, unknown_obstacle, red_robot, blue_robot, cyan_goal, yellow_goal]

objects:
  floor_classes: [floor_green]
  # Ground the robot stands on: a mat read as unknown or white at the near edge
  # of the view, ended by floor, is not an obstacle (docs/algorithm.md §5).
  near_ground_classes: [unknown, white]
  # ... also when it begins after up to 20 cm of floor: a mat about to be stepped on.
  near_ground_gap_m: 0.2
  # ... in a sequence, only while the robot stands on such ground: averaged over
  # its last 0.1 m of travel (turning towards a low box does not make it ground).
  near_ground_memory_m: 0.1
  # ... and the colours of unknown ground it stands on are floor in the rest of
  # the frame: a rug that runs up to a wall, a box standing on the rug (§5).
  near_ground_learn: [unknown]
  # Obstacles of the floor's colour but darker: a floor set under 0.6x the
  # floor before it that rises (a shadow is flat) is an unknown obstacle (§5).
  darker_type: unknown_obstacle
  types:
    - {name: wall, ok: [white, unknown], best: white, k: 3, min_width_m: 0.05, min_width_rel: 0.25,
       max_floor_after: 0.5, floor_after_px: 3, min_across_m: 0.1, display_rgb: [255, 255, 255]}
    - {name: stripe, ok: [white], best: white, k: 5, unless: wall, occludes: false,
       display_rgb: [180, 180, 255]}
    - {name: unknown_obstacle, ok: [unknown], best: unknown, k: 5, min_width_m: 0.04,
       bridge_px: 4, bridge_over: [orange, cyan, yellow, red, blue], edge_of: [white], edge_px: 2,
       peek_types: [red_robot, blue_robot], peek_px: 20, peek_m: 0.1, display_rgb: [255, 0, 255]}
    - {name: red_robot, ok: [red], best: red, k: 5, bridge_px: 2, display_rgb: [220, 0, 0]}
    - {name: blue_robot, ok: [blue], best: blue, k: 5, bridge_px: 2, display_rgb: [0, 0, 220]}
    - {name: ball, ok: [orange], best: orange, k: 5, bridge_px: 2, display_rgb: [255, 128, 0]}
    - {name: cyan_goal, ok: [cyan], best: cyan, k: 5, bridge_px: 2, display_rgb: [0, 200, 255]}
    - {name: yellow_goal, ok: [yellow], best: yellow, k: 5, bridge_px: 2, display_rgb: [255, 230, 0]}
