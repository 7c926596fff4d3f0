# A room for config/generic_indoor.yaml: grey tiles with a beige rug and yellow
# tape lines on the floor (both floor colours are floor; tape is ignored),
# walls, boxes, a thin pole, a table on legs and a walking obstacle. The camera
# is 640x480, so this world renders ~12x more pixels per frame than the arena.
#
#   vsonar sim --config config/generic_indoor.yaml --world config/worlds/living_room.yaml -o out/room
base: none
start: {x: -1.6, y: -0.8, yaw_deg: 20}
floor: {rgb: [128, 128, 128], class: floor_grey}
floor_extent: [[-2.5, -2.0], [2.5, -2.0], [2.5, 2.0], [-2.5, 2.0]]
lamp: {x: 0, y: 0, falloff: 0.02}
regions:
  - {polygon: [[-0.8, -0.6], [0.9, -0.6], [0.9, 0.7], [-0.8, 0.7]],
     rgb: [200, 180, 140], class: floor_beige}
  - {polygon: [[-2.3, 1.2], [1.8, 1.2], [1.8, 1.25], [-2.3, 1.25]],
     rgb: [235, 210, 40], class: tape, type: tape}
boxes:                              # the walls (blue-grey: a neutral one would shade to the
                                    # floor tiles grey and vanish), then furniture
  - {centre: [0, 2.05], size: [5.0, 0.1, 0.6], rgb: [70, 110, 165], class: obstacle, type: obstacle}
  - {centre: [0, -2.05], size: [5.0, 0.1, 0.6], rgb: [70, 110, 165], class: obstacle, type: obstacle}
  - {centre: [2.55, 0], size: [0.1, 4.2, 0.6], rgb: [70, 110, 165], class: obstacle, type: obstacle}
  - {centre: [-2.55, 0], size: [0.1, 4.2, 0.6], rgb: [70, 110, 165], class: obstacle, type: obstacle}
  - {centre: [1.7, -1.3], size: [0.6, 0.4, 0.45], yaw_deg: 15, rgb: [120, 60, 40], class: obstacle, type: obstacle}
  - {centre: [-1.5, 1.4], size: [0.5, 0.5, 0.4], rgb: [70, 90, 150], class: obstacle, type: obstacle}
cylinders:
  - {centre: [0.2, -1.2], radius: 0.015, height: 1.0, rgb: [40, 40, 40], class: obstacle, type: obstacle}
  - {centre: [-0.2, 1.6], radius: 0.15, height: 0.5, rgb: [60, 120, 60], class: obstacle, type: obstacle}
tables:
  - {centre: [1.4, 0.9], size: [0.8, 0.6], height: 0.6, leg_radius: 0.02,
     rgb: [150, 110, 70], class: obstacle, type: obstacle}
movers:
  - {size: [0.4, 0.3, 0.35], waypoints: [[-1.8, 0.3], [-0.2, -1.5]], speed_mps: 0.12,
     rgb: [160, 40, 40], class: obstacle, type: obstacle}
