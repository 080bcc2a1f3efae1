# A living room: sofa facing a TV, coffee and side tables, armchair, shelf, cabinet, lamp, plants.
# Units: metres and degrees. The room spans [0, size_x] x [0, size_y]; outer walls are implicit.
# Furniture size is the bounding box (length along the item's x, depth along its y, height);
# yaw_deg turns the item counter-clockwise; an item's front faces its local +y.
name: living_room
size: [7.0, 6.0]
wall_height: 2.5
wall_thickness: 0.1
furniture:
  - {kind: sofa, position: [3.5, 0.55], yaw_deg: 0, size: [2.2, 0.9, 0.85]}
  - {kind: coffee_table, position: [3.5, 1.85], yaw_deg: 0, size: [1.1, 0.6, 0.42]}
  - {kind: table, position: [1.85, 0.45], yaw_deg: 0, size: [0.5, 0.5, 0.55]}
  - {kind: tv_stand, position: [3.5, 5.72], yaw_deg: 180, size: [1.6, 0.45, 1.15]}
  - {kind: armchair, position: [0.7, 2.6], yaw_deg: -90, size: [0.9, 0.85, 0.85]}
  - {kind: shelf, position: [6.75, 3.2], yaw_deg: 90, size: [1.2, 0.4, 1.9]}
  - {kind: cabinet, position: [0.35, 4.8], yaw_deg: -90, size: [1.0, 0.5, 0.9]}
  - {kind: lamp, position: [0.4, 0.4], yaw_deg: 0, size: [0.4, 0.4, 1.6]}
  - {kind: plant, position: [6.5, 0.5], yaw_deg: 0, size: [0.55, 0.55, 1.1]}
  - {kind: plant, position: [6.5, 5.5], yaw_deg: 0, size: [0.45, 0.45, 0.9]}
  - {kind: chair, position: [5.3, 4.6], yaw_deg: 200, size: [0.45, 0.45, 0.9]}
