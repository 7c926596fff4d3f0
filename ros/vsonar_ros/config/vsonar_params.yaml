# vsonar_node's ROS parameters: an example to copy (vsonar.launch loads it).
# The vision and behaviour settings come from the YAML the CLI reads (~config,
# docs/config.md); any of its keys can be overridden here under its section.

base_frame: base_footprint    # the robot frame: scan, markers and tf lookups
odom_frame: odom              # odometry from tf (odom <- base_footprint); "" = standing still
tf_timeout_s: 0.1             # how long an image waits for its transforms
publish_cmd_vel: false        # the paper's wander behaviour on cmd_vel (vsonar.launch sim:=true sets it)
cmd_vel_timeout_s: 0.5        # no usable image for this long: one zero cmd_vel
max_frame_gap_s: 0.5          # a longer gap between images warns of dropped frames
warn_period_s: 5.0            # each kind of warning at most once per period (with a count)
type_scans: [ball]            # also publish scan/ball: a LaserScan of that type alone

# Overrides of the config (the same as `vsonar ... --set model.too_old_s=4`):
model:
  too_old_s: 4.0
# behavior:
#   max_speed_mps: 0.15
# colors:
#   table: /absolute/path/to/field.tm   # relative paths resolve against the node's working directory
