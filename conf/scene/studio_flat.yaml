# Unseen home (no training config uses it): a studio flat, the living and dining space west of a
# partition with one door, a sleeping corner with a desk east of it.
# Units: metres and degrees; see living_room.yaml for the conventions.
name: studio_flat
size: [7.5, 6.0]
wall_height: 2.5
wall_thickness: 0.1
walls:
  # partition between living (west) and sleeping (east); door 3.6 m to 4.6 m north of the south wall
  - {start: [4.8, 0.0], end: [4.8, 6.0], thickness: 0.1, doors: [[3.6, 4.6]]}
furniture:
  # living and dining (west)
  - {kind: sofa, position: [2.0, 0.5], yaw_deg: 0, size: [2.0, 0.9, 0.85]}
  - {kind: coffee_table, position: [2.0, 1.75], yaw_deg: 0, size: [1.0, 0.55, 0.42]}
  - {kind: tv_stand, position: [1.2, 5.75], yaw_deg: 180, size: [1.4, 0.45, 1.1]}
  - {kind: table, position: [3.1, 4.0], yaw_deg: 90, size: [1.2, 0.8, 0.75]}
  - {kind: chair, position: [2.4, 3.7], yaw_deg: -90, size: [0.45, 0.45, 0.9]}
  - {kind: chair, position: [2.4, 4.3], yaw_deg: -90, size: [0.45, 0.45, 0.9]}
  - {kind: chair, position: [3.8, 3.7], yaw_deg: 90, size: [0.45, 0.45, 0.9]}
  - {kind: plant, position: [0.4, 3.0], yaw_deg: 0, size: [0.5, 0.5, 1.1]}
  - {kind: lamp, position: [4.4, 0.4], yaw_deg: 0, size: [0.4, 0.4, 1.6]}
  # sleeping corner and desk (east)
  - {kind: bed, position: [6.45, 1.3], yaw_deg: 90, size: [2.0, 1.4, 0.9]}
  - {kind: wardrobe, position: [5.17, 1.6], yaw_deg: -90, size: [1.0, 0.6, 2.0]}
  - {kind: desk, position: [6.4, 5.65], yaw_deg: 180, size: [1.4, 0.7, 0.75]}
  - {kind: chair, position: [6.4, 5.0], yaw_deg: 0, size: [0.45, 0.45, 0.9]}
  - {kind: shelf, position: [7.28, 3.7], yaw_deg: 90, size: [1.0, 0.4, 1.8]}
