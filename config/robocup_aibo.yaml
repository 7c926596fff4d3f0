# vsonar preset: the paper's setting (Lenser & Veloso), a Sony AIBO ERS-210 on a
# RoboCup legged-league field: green carpet, white walls and stripes, an orange
# ball, cyan and yellow goals, red and blue robots. Everything else is unknown.
#
# Train a table for your field and lighting, then point colors.table at it:
#   vsonar train --config config/robocup_aibo.yaml --image IMG --labels MASK -o field.tm
#   vsonar classify --config config/robocup_aibo.yaml --set colors.table=field.tm --image IMG -o seg.png

camera:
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
    - {name: floor_green, display_rgb: [0, 160, 0],     confidence: 0.6}
    - {name: white,       display_rgb: [255, 255, 255], confidence: 0.6}
    - {name: orange,      display_rgb: [255, 128, 0],   confidence: 0.6}
    - {name: cyan,        display_rgb: [0, 200, 255],   confidence: 0.6}
    - {name: yellow,      display_rgb: [255, 230, 0],   confidence: 0.6}
    - {name: red,         display_rgb: [220, 0, 0],     confidence: 0.6}
    - {name: blue,        display_rgb: [0, 0, 220],     confidence: 0.6}

# The paper's object types (section II "Object detection"): the first run made
# only of `ok` classes with at least k more pixels of `best` than of the others.
# The wall/stripe width test and the robot peek-ahead come with the detector.
objects:
  floor_classes: [floor_green]
  types:
    - {name: wall,             ok: [white],          best: white,   k: 5}
    - {name: stripe,           ok: [white],          best: white,   k: 5}
    - {name: unknown_obstacle, ok: [unknown],        best: unknown, k: 5}
    - {name: red_robot,        ok: [red, unknown],   best: red,     k: 5}
    - {name: blue_robot,       ok: [blue, unknown],  best: blue,    k: 5}
    - {name: ball,             ok: [orange],         best: orange,  k: 5}
    - {name: cyan_goal,        ok: [cyan],           best: cyan,    k: 5}
    - {name: yellow_goal,      ok: [yellow],         best: yellow,  k: 5}
