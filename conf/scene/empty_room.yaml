# An empty room for quick learning checks and debugging: no furniture, walls only.
name: empty_room
size: [5.0, 5.0]
wall_height: 2.5
wall_thickness: 0.1
