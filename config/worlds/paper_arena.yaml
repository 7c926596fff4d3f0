# The paper's arena (Figure 7): a 4.2 m x 2.7 m green carpet, white walls, the
# white centre stripe, the cyan and yellow goals, a red and a blue robot, the
# ball, and random obstacles placed from the run's seed. `vsonar sim` without
# --world builds exactly this world (--obstacles and --moving-robots set the
# clutter there). Coordinates: metres, the arena's centre at (0, 0), x along it.
base: paper_arena
start: {x: 0, y: 0, yaw_deg: 0}
clutter:
  obstacles: 8          # boxes and cylinders of unknown colours
  moving_robots: 0      # robots walking to and fro on free lines
