objects:
  - {type: rectangle, origin: [0, 0, 0], u: [1, 0, 0], v: [0, 1, 0]}
trajectory:
  pose: {position: [0, 0, 1]}
