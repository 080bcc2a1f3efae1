# Unseen home (no training config uses it): a hallway along the south wall with two doors north,
# one into an office and one into a guest room, which share a wall with a third door.
# Units: metres and degrees; see living_room.yaml for the conventions.
name: hall_office
size: [8.0, 6.0]
wall_height: 2.5
wall_thickness: 0.1
walls:
  # hallway wall, doors 1.2-2.2 m and 5.6-6.6 m from the west end
  - {start: [0.0, 2.0], end: [8.0, 2.0], thickness: 0.1, doors: [[1.2, 2.2], [5.6, 6.6]]}
  # office (west) / guest room (east) wall, door 2.2-3.2 m north of the hallway wall
  - {start: [4.0, 2.0], end: [4.0, 6.0], thickness: 0.1, doors: [[2.2, 3.2]]}
furniture:
  # office (north-west)
  - {kind: desk, position: [0.5, 4.2], yaw_deg: -90, size: [1.4, 0.7, 0.75]}
  - {kind: chair, position: [1.15, 4.2], yaw_deg: 90, size: [0.45, 0.45, 0.9]}
  - {kind: shelf, position: [2.2, 5.78], yaw_deg: 180, size: [1.6, 0.4, 1.9]}
  - {kind: cabinet, position: [3.7, 2.65], yaw_deg: 90, size: [0.9, 0.45, 0.8]}
  - {kind: plant, position: [3.6, 5.6], yaw_deg: 0, size: [0.5, 0.5, 1.0]}
  # guest room (north-east)
  - {kind: bed, position: [6.9, 4.6], yaw_deg: 90, size: [2.0, 1.4, 0.9]}
  - {kind: wardrobe, position: [4.9, 5.68], yaw_deg: 180, size: [1.2, 0.6, 2.0]}
  - {kind: cabinet, position: [7.75, 2.5], yaw_deg: 90, size: [0.5, 0.4, 0.55]}
  # hallway (south)
  - {kind: cabinet, position: [3.2, 0.25], yaw_deg: 0, size: [1.4, 0.4, 0.9]}
  - {kind: plant, position: [0.4, 0.4], yaw_deg: 0, size: [0.5, 0.5, 1.0]}
  - {kind: lamp, position: [7.6, 0.4], yaw_deg: 0, size: [0.35, 0.35, 1.5]}
  - {kind: armchair, position: [5.2, 0.55], yaw_deg: 0, size: [0.85, 0.8, 0.85]}
