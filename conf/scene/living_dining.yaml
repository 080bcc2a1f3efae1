# A living room with a dining area behind a partition wall with a wide opening.
# Units: metres and degrees; see living_room.yaml for the conventions.
name: living_dining
size: [8.0, 7.0]
wall_height: 2.5
wall_thickness: 0.1
walls:
  # partition between living (west) and dining (east) areas; the opening is 2.4 m to 4.2 m along it
  - {start: [4.5, 0.0], end: [4.5, 7.0], thickness: 0.1, doors: [[2.4, 4.2]]}
furniture:
  # living area
  - {kind: sofa, position: [2.2, 0.55], yaw_deg: 0, size: [2.0, 0.9, 0.85]}
  - {kind: coffee_table, position: [2.2, 1.85], yaw_deg: 0, size: [1.0, 0.55, 0.42]}
  - {kind: tv_stand, position: [2.2, 6.72], yaw_deg: 180, size: [1.5, 0.45, 1.15]}
  - {kind: armchair, position: [0.6, 3.3], yaw_deg: -90, size: [0.85, 0.8, 0.85]}
  - {kind: lamp, position: [0.35, 0.4], yaw_deg: 0, size: [0.4, 0.4, 1.6]}
  - {kind: plant, position: [4.05, 6.55], yaw_deg: 0, size: [0.5, 0.5, 1.0]}
  - {kind: shelf, position: [0.25, 5.4], yaw_deg: -90, size: [1.0, 0.4, 1.9]}
  # dining area
  - {kind: table, position: [6.25, 3.5], yaw_deg: 0, size: [1.6, 0.9, 0.75]}
  - {kind: chair, position: [5.85, 2.75], yaw_deg: 0, size: [0.45, 0.45, 0.9]}
  - {kind: chair, position: [6.65, 2.75], yaw_deg: 0, size: [0.45, 0.45, 0.9]}
  - {kind: chair, position: [5.85, 4.25], yaw_deg: 180, size: [0.45, 0.45, 0.9]}
  - {kind: chair, position: [6.65, 4.25], yaw_deg: 180, size: [0.45, 0.45, 0.9]}
  - {kind: cabinet, position: [7.7, 1.0], yaw_deg: 90, size: [1.2, 0.5, 0.9]}
  - {kind: plant, position: [7.55, 6.55], yaw_deg: 0, size: [0.55, 0.55, 1.2]}
  - {kind: shelf, position: [6.2, 6.78], yaw_deg: 180, size: [1.4, 0.4, 1.9]}
  - {kind: lamp, position: [4.95, 0.4], yaw_deg: 0, size: [0.4, 0.4, 1.6]}
