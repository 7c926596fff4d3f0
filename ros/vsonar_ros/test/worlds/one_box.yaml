# The rostests' world: a 60 m x 60 m carpet (its edge, an unknown obstacle, is
# beyond the preset's 20 m range), the robot at its centre facing +x, one box
# ahead-left.
# Straight ahead the floor is free (+inf), behind the robot unseen (NaN).
base: none
start: {x: 0, y: 0, yaw_deg: 0}
floor_extent: [[-30, -30], [30, -30], [30, 30], [-30, 30]]
boxes:
  - {centre: [0.9, 0.3], size: [0.2, 0.2, 0.2], rgb: [150, 140, 130], class: unknown,
     type: unknown_obstacle}
