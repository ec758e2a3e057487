# The paper's static test (Sec. IV-A): two textured partitions forming a
# convex 90 degree corner 3 m ahead, each 45 degrees off the optical axis; a
# bright halogen lamp just out of frame lights the left one, the right one is
# in shadow, lit only by the room (~500:1). The lamp is on all the time here;
# for the off/on/off test give the camera a schedule for lamp "halogen", e.g.
# [[10, 20]] (on at 10 s, off at 20 s).
name: corner_lamp
frame_rate_hz: 25
lightmap_texel_m: 0.03

materials:
  # The partitions' faced board has a satin sheen (the realistic preset's gloss).
  partition: {albedo: 0.5, contrast: 0.6, scale_m: 0.08, specular: 0.04, shininess: 10}
  room: {albedo: 0.4, contrast: 0.3, realistic_contrast: 0.03, scale_m: 0.4}  # painted walls

objects:
  - {type: rectangle, name: left_partition, texture: partition,
     origin: [4.06, 1.06, 0.0], u: [-1.06, -1.06, 0.0], v: [0.0, 0.0, 1.8]}
  - {type: rectangle, name: right_partition, texture: partition,
     origin: [3.0, 0.0, 0.0], u: [1.06, -1.06, 0.0], v: [0.0, 0.0, 1.8]}
  - {type: box, name: room, texture: room, inside: true,
     center: [3.0, 0.0, 1.5], size: [12.0, 10.0, 3.0]}

lights:
  - {type: ambient, name: room_lights, illuminance_lux: 60}
  - {type: lamp, name: halogen, position: [2.2, 1.3, 1.4], intensity_cd: 100000,
     direction: [1.33, -0.77, -0.5], cone_deg: 35, falloff_deg: 15,
     flicker_hz: 100, flicker_depth: 0.1}  # incandescent on 50 Hz mains

trajectory:
  pose: {position: [0.0, 0.0, 1.0], yaw_deg: 0}
