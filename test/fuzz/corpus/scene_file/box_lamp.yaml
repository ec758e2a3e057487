materials: {brick: {albedo: 0.3, contrast: 0.5, scale_m: 0.2}}
objects:
  - {type: box, center: [0, 0, 1], size: [2, 2, 2], texture: brick, inside: true, omit: [+z]}
lights:
  - {type: lamp, position: [0, 0, 1.5], intensity_cd: 500, schedule: [[0, 1], [2, 3]]}
  - {type: sky, illuminance_lux: 1000}
trajectory:
  waypoints: [{position: [0, 0, 1]}, {position: [1, 0, 1], yaw_deg: 30}]
  speed_mps: 1.0
