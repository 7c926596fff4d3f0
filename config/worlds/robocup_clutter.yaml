# The paper's arena with the harder things visual sonar meets: thin poles, a
# strip of dark tape on the carpet (flat: the robot could walk over it, but its
# colour is not the floor's, so vision sees an obstacle there), a table whose
# top the robot walks under but whose legs it must not touch, and two robots
# walking to and fro. For config/robocup_aibo.yaml (the default config of sim).
#
#   vsonar sim --world config/worlds/robocup_clutter.yaml --seconds 120 -o out/clutter
base: paper_arena
start: {x: -1.4, y: 0, yaw_deg: 0}
clutter:
  obstacles: 4
  moving_robots: 0
  robots_and_ball: false
cylinders:                          # thin poles, 2.4 cm across
  - {centre: [0.6, 0.55], radius: 0.012, height: 0.5, rgb: [60, 60, 66]}
  - {centre: [1.5, -0.9], radius: 0.012, height: 0.5, rgb: [60, 60, 66]}
regions:                            # dark tape, 5 cm wide
  - {polygon: [[-0.5, -1.1], [-0.45, -1.1], [-0.45, -0.3], [-0.5, -0.3]],
     rgb: [40, 40, 44], class: unknown, type: tape}
tables:                             # top at 0.32 m: higher than the AIBO (0.25 m)
  - {centre: [1.2, 0.6], size: [0.5, 0.4], height: 0.32, leg_radius: 0.012,
     rgb: [150, 120, 100]}
movers:
  - {waypoints: [[-1.2, 0.9], [1.3, 0.9]], speed_mps: 0.1,
     rgb: [200, 30, 40], class: red, type: red_robot}
  - {waypoints: [[0.3, -1.0], [0.3, 0.2]], speed_mps: 0.08,
     rgb: [40, 60, 180], class: blue, type: blue_robot}
