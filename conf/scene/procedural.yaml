# Procedural homes for training (abn_torchrl/scene/procedural.py): this file stands for a pool of
# pool_size homes drawn from seed, so every worker trains on the same homes. Each has 0-2
# partitions with a door, storage and beds against walls, a table with chairs, free-standing items,
# and one connected free floor. Ranges are [low, high]; units are metres.
generator: procedural
name: procedural
seed: 0
pool_size: 32
size_x: [5.0, 9.0]
size_y: [5.0, 8.0]
partitions: [0, 2]           # interior walls, each with one door
door_width: [0.9, 1.4]
furniture: [6, 12]           # items besides the table group
table_chairs: [0, 4]         # chairs around the one table (0: no table)
wall_height: 2.5
wall_thickness: 0.1
free_clearance: 0.4          # the floor where the robot fits with the planning margin stays one region
