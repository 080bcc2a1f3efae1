# A bedroom and a study off a corridor: the corridor runs along the south wall, a door leads into
# the study, and another door from the study into the bedroom.
# Units: metres and degrees; see living_room.yaml for the conventions.
name: bedroom_corridor
size: [7.0, 7.0]
wall_height: 2.5
wall_thickness: 0.1
walls:
  # corridor wall, door 4.6 m to 5.6 m from the west end
  - {start: [0.0, 1.6], end: [7.0, 1.6], thickness: 0.1, doors: [[4.6, 5.6]]}
  # bedroom / study wall, door 3.0 m to 4.0 m north of the corridor wall
  - {start: [4.2, 1.6], end: [4.2, 7.0], thickness: 0.1, doors: [[3.0, 4.0]]}
furniture:
  # bedroom (west)
  - {kind: bed, position: [1.45, 5.95], yaw_deg: -90, size: [2.0, 1.5, 0.9]}
  - {kind: wardrobe, position: [3.55, 6.68], yaw_deg: 180, size: [1.0, 0.6, 2.0]}
  - {kind: cabinet, position: [2.55, 6.75], yaw_deg: 180, size: [0.45, 0.4, 0.55]}
  - {kind: shelf, position: [0.22, 3.3], yaw_deg: -90, size: [1.0, 0.4, 1.8]}
  - {kind: plant, position: [0.4, 2.05], yaw_deg: 0, size: [0.45, 0.45, 1.1]}
  - {kind: lamp, position: [3.85, 2.0], yaw_deg: 0, size: [0.4, 0.4, 1.5]}
  # study (east)
  - {kind: desk, position: [6.6, 4.0], yaw_deg: 90, size: [1.4, 0.7, 0.75]}
  - {kind: chair, position: [5.95, 4.0], yaw_deg: -90, size: [0.45, 0.45, 0.9]}
  - {kind: shelf, position: [5.5, 6.78], yaw_deg: 180, size: [1.4, 0.4, 1.9]}
  - {kind: cabinet, position: [6.72, 6.2], yaw_deg: 90, size: [0.9, 0.45, 0.8]}
  - {kind: plant, position: [6.6, 2.05], yaw_deg: 0, size: [0.5, 0.5, 1.0]}
  # corridor (south)
  - {kind: cabinet, position: [1.0, 0.25], yaw_deg: 0, size: [1.2, 0.4, 0.9]}
  - {kind: plant, position: [6.65, 0.35], yaw_deg: 0, size: [0.45, 0.45, 0.9]}
  - {kind: lamp, position: [3.0, 0.3], yaw_deg: 0, size: [0.35, 0.35, 1.5]}
