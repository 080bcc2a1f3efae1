# Unseen home (no training config uses it): a kitchen-diner with counters along the north wall,
# a free-standing island, a dining table with chairs, and a reading corner.
# Units: metres and degrees; see living_room.yaml for the conventions.
name: kitchen_diner
size: [6.5, 7.0]
wall_height: 2.5
wall_thickness: 0.1
furniture:
  # kitchen (north): counters, a tall cabinet and an island
  - {kind: cabinet, position: [1.5, 6.7], yaw_deg: 180, size: [2.6, 0.6, 0.9]}
  - {kind: cabinet, position: [4.0, 6.7], yaw_deg: 180, size: [1.6, 0.6, 0.9]}
  - {kind: wardrobe, position: [6.18, 6.3], yaw_deg: 90, size: [1.0, 0.6, 2.1]}
  - {kind: cabinet, position: [2.6, 5.0], yaw_deg: 0, size: [1.8, 0.8, 0.9]}
  # dining (middle)
  - {kind: table, position: [3.6, 2.9], yaw_deg: 0, size: [1.4, 0.9, 0.75]}
  - {kind: chair, position: [3.2, 2.15], yaw_deg: 0, size: [0.45, 0.45, 0.9]}
  - {kind: chair, position: [4.0, 2.15], yaw_deg: 0, size: [0.45, 0.45, 0.9]}
  - {kind: chair, position: [3.6, 3.65], yaw_deg: 180, size: [0.45, 0.45, 0.9]}
  - {kind: chair, position: [4.6, 2.9], yaw_deg: 90, size: [0.45, 0.45, 0.9]}
  # reading corner (south-west) and odds
  - {kind: armchair, position: [0.65, 0.65], yaw_deg: -45, size: [0.9, 0.85, 0.85]}
  - {kind: lamp, position: [0.35, 1.6], yaw_deg: 0, size: [0.4, 0.4, 1.6]}
  - {kind: shelf, position: [0.22, 3.4], yaw_deg: -90, size: [1.2, 0.4, 1.9]}
  - {kind: plant, position: [6.1, 0.4], yaw_deg: 0, size: [0.55, 0.55, 1.2]}
  - {kind: cabinet, position: [6.25, 2.8], yaw_deg: 90, size: [1.2, 0.45, 0.8]}
