#!/usr/bin/env python3
"""Writes the shipped vehicle-run scene files scenes/<name>.yaml.

The scene files are the data the simulator reads (edit them directly if you
like); this script only saves typing walls with openings and rows of boxes.
corner_lamp.yaml is written by hand. Run from the package root:
    tools/make_scenes.py
The six runs follow the paper's Table II distances: 13.1, 4.2, 16.9, 24.2,
53.4 and 38.4 m.
"""

import math
import os

HERE = os.path.dirname(os.path.abspath(__file__))
SCENES = os.path.join(HERE, "..", "scenes")


def v3(p):
    return "[%s]" % ", ".join("%g" % round(x, 4) for x in p)


class Scene:
    def __init__(self, name, comment):
        self.name = name
        self.comment = comment
        self.materials = {}
        self.objects = []
        self.lights = []
        self.trajectory = None
        self.extra = {}

    def material(self, name, albedo, contrast, scale_m, realistic_contrast=None, specular=None,
                 shininess=None):
        # realistic_contrast: what the surface really has (painted walls, roofs:
        # weakly textured), used by the realistic camera preset; contrast is
        # the ideal preset's (every surface richly textured). specular and
        # shininess: a glossy finish (the realistic preset's gloss).
        self.materials[name] = (albedo, contrast, scale_m, realistic_contrast, specular, shininess)

    def rect(self, name, origin, u, v, texture, **kw):
        fields = ["type: rectangle", "name: %s" % name, "texture: %s" % texture,
                  "origin: %s" % v3(origin), "u: %s" % v3(u), "v: %s" % v3(v)]
        fields += ["%s: %s" % (k, val) for k, val in kw.items()]
        self.objects.append("{%s}" % ", ".join(fields))

    def box(self, name, lo, hi, texture, **kw):
        center = [(a + b) / 2.0 for a, b in zip(lo, hi)]
        size = [b - a for a, b in zip(lo, hi)]
        if lo[2] <= 0.0 and "omit" not in kw and "inside" not in kw:
            kw["omit"] = "[-z]"  # standing on the ground: the bottom is never seen
        fields = ["type: box", "name: %s" % name, "texture: %s" % texture,
                  "center: %s" % v3(center), "size: %s" % v3(size)]
        fields += ["%s: %s" % (k, val) for k, val in kw.items()]
        self.objects.append("{%s}" % ", ".join(fields))

    def wall_x(self, name, x, y0, y1, height, texture, openings=(), thickness=0.2):
        """A wall across x = const from y0 to y1, with openings (ya, yb, top)."""
        pieces = []
        edges = sorted(openings)
        y = y0
        for ya, yb, top in edges:
            if ya > y:
                pieces.append(((y, ya), (0.0, height)))
            if top < height:
                pieces.append(((ya, yb), (top, height)))
            y = yb
        if y < y1:
            pieces.append(((y, y1), (0.0, height)))
        for i, ((ya, yb), (za, zb)) in enumerate(pieces):
            self.box("%s_%d" % (name, i), (x - thickness / 2, ya, za), (x + thickness / 2, yb, zb),
                     texture)

    def wall_y(self, name, y, x0, x1, height, texture, openings=(), thickness=0.2):
        """A wall across y = const from x0 to x1, with openings (xa, xb, top)."""
        pieces = []
        x = x0
        for xa, xb, top in sorted(openings):
            if xa > x:
                pieces.append(((x, xa), (0.0, height)))
            if top < height:
                pieces.append(((xa, xb), (top, height)))
            x = xb
        if x < x1:
            pieces.append(((x, x1), (0.0, height)))
        for i, ((xa, xb), (za, zb)) in enumerate(pieces):
            self.box("%s_%d" % (name, i), (xa, y - thickness / 2, za), (xb, y + thickness / 2, zb),
                     texture)

    def building(self, name, lo, hi, texture, doors_x0=(), doors_x1=(), doors_y0=(), doors_y1=(),
                 roof_texture=None, thickness=0.2):
        """A hollow building: four walls with door openings and a roof slab."""
        (x0, y0, _), (x1, y1, h) = lo, hi
        self.wall_x(name + "_wall_x0", x0, y0, y1, h, texture, doors_x0, thickness)
        self.wall_x(name + "_wall_x1", x1, y0, y1, h, texture, doors_x1, thickness)
        self.wall_y(name + "_wall_y0", y0, x0 + thickness / 2, x1 - thickness / 2, h, texture,
                    doors_y0, thickness)
        self.wall_y(name + "_wall_y1", y1, x0 + thickness / 2, x1 - thickness / 2, h, texture,
                    doors_y1, thickness)
        self.box(name + "_roof", (x0 - 0.1, y0 - 0.1, h), (x1 + 0.1, y1 + 0.1, h + 0.25),
                 roof_texture or texture)

    def sun_and_sky(self, azimuth, elevation, sun_lux=80000, sky_lux=15000, zenith=3000,
                    horizon=6500):
        self.lights.append("{type: sun, name: sun, azimuth_deg: %g, elevation_deg: %g, "
                           "illuminance_lux: %g}" % (azimuth, elevation, sun_lux))
        self.lights.append("{type: sky, name: sky, illuminance_lux: %g, zenith_cd_m2: %g, "
                           "horizon_cd_m2: %g}" % (sky_lux, zenith, horizon))

    def ambient(self, name, lux, lo=None, hi=None, bounce=False):
        # bounce=True: a stand-in for indirect light, dropped when the renderer
        # computes the bounce (the realistic camera preset).
        region = ", region: {min: %s, max: %s}" % (v3(lo), v3(hi)) if lo is not None else ""
        flag = ", bounce: true" if bounce else ""
        self.lights.append("{type: ambient, name: %s, illuminance_lux: %g%s%s}" %
                           (name, lux, flag, region))

    def lamp(self, name, position, intensity, direction=None, cone=None, falloff=None,
             range_m=None, flicker=None):
        fields = ["type: lamp", "name: %s" % name, "position: %s" % v3(position),
                  "intensity_cd: %g" % intensity]
        if direction is not None:
            fields.append("direction: %s" % v3(direction))
        if cone is not None:
            fields.append("cone_deg: %g" % cone)
        if falloff is not None:
            fields.append("falloff_deg: %g" % falloff)
        if range_m is not None:
            fields.append("range_m: %g" % range_m)
        if flicker is not None:
            # (flicker_hz, flicker_depth): mains flicker (the realistic preset's).
            fields.append("flicker_hz: %g, flicker_depth: %g" % flicker)
        self.lights.append("{%s}" % ", ".join(fields))

    def drive(self, waypoints, speed=1.5, hold=2.0):
        lines = ["  speed_mps: %g" % speed, "  start_hold_s: %g" % hold, "  waypoints:"]
        for w in waypoints:
            p = w[0]
            extra = ""
            if len(w) > 1:
                extra = ", yaw_deg: %g" % w[1]
            if len(w) > 2:
                extra += ", pitch_deg: %g" % w[2]
            lines.append("    - {position: %s%s}" % (v3(p), extra))
        self.trajectory = "\n".join(lines)

    def write(self):
        out = ["# %s (generated by tools/make_scenes.py; see doc/simulator.md)" % self.name]
        out += ["# " + line for line in self.comment.strip().splitlines()]
        out.append("name: %s" % self.name)
        out.append("frame_rate_hz: 25")
        for k, val in self.extra.items():
            out.append("%s: %s" % (k, val))
        out.append("")
        out.append("materials:")
        for name, (a, c, s, rc, ks, m) in self.materials.items():
            weak = "" if rc is None else ", realistic_contrast: %g" % rc
            gloss = "" if ks is None else ", specular: %g, shininess: %g" % (ks, m)
            out.append("  %s: {albedo: %g, contrast: %g%s, scale_m: %g%s}" %
                       (name, a, c, weak, s, gloss))
        out.append("")
        out.append("objects:")
        out += ["  - " + o for o in self.objects]
        out.append("")
        out.append("lights:")
        out += ["  - " + light for light in self.lights]
        out.append("")
        out.append("trajectory:")
        out.append(self.trajectory)
        path = os.path.join(SCENES, self.name + ".yaml")
        with open(path, "w") as f:
            f.write("\n".join(out) + "\n")
        print("wrote %s (%d objects)" % (path, len(self.objects)))


def outdoor_materials(s):
    # Weakly textured in reality (realistic preset): worn asphalt seen from a
    # few metres (its aggregate is finer than a pixel), painted or rendered
    # walls, roofs (sky-facing sheeting or felt).
    s.material("asphalt", 0.18, 0.5, 0.12, realistic_contrast=0.1)
    s.material("concrete", 0.45, 0.35, 0.25)
    s.material("painted", 0.45, 0.35, 0.25, realistic_contrast=0.03)
    s.material("brick", 0.3, 0.5, 0.15)
    s.material("metal", 0.35, 0.4, 0.3)
    # Painted steel (trailers, containers, kiosks, machines) and vehicles'
    # clear-coated paint: the Lambertian part as "metal", a specular lobe of a
    # dielectric's normal-incidence Fresnel reflectance (n = 1.5: 0.04) with
    # a broad (30) or a clear coat's narrower (100) Blinn-Phong exponent.
    s.material("painted_metal", 0.35, 0.4, 0.3, specular=0.04, shininess=30)
    s.material("vehicle_paint", 0.35, 0.4, 0.3, specular=0.04, shininess=100)
    s.material("crate", 0.45, 0.6, 0.08)
    s.material("dark", 0.12, 0.6, 0.1)
    s.material("roof", 0.3, 0.2, 0.5, realistic_contrast=0.03)


def shed_drive():
    s = Scene("shed_drive", """
Run 1 of Table II (13.1 m): from a sunlit yard into a dark industrial shed
with obstacles; the door in the far wall is open onto the sunlit yard beyond,
so the view holds a dark interior and a bright doorway at once (paper Fig. 7).""")
    outdoor_materials(s)
    s.extra["lightmap_texel_m"] = 0.08
    s.rect("ground", (-12, -20, 0), (60, 0, 0), (0, 40, 0), "asphalt")
    # Shed: x 6..18, y -5..5, 4.5 m high; wide entrance in the near wall,
    # an open door in the far wall.
    s.building("shed", (6, -5, 0), (18, 5, 4.5), "metal",
               doors_x0=[(-2.0, 2.0, 3.8)], doors_x1=[(-0.7, 0.7, 2.3)], roof_texture="roof")
    # Obstacles inside.
    s.box("crate_a", (8.5, 1.0, 0), (9.5, 2.0, 1.0), "crate")
    s.box("crate_b", (10.4, -2.4, 0), (11.6, -1.4, 1.3), "crate")
    s.box("barrel_row", (12.5, 0.6, 0), (13.1, 2.4, 0.9), "dark")
    s.box("pallets", (14.2, -1.6, 0), (15.4, -0.4, 0.8), "crate")
    s.box("shelving", (8.0, 4.0, 0), (16.0, 4.8, 2.6), "metal", omit="[-z]")
    s.box("workbench", (15.5, 2.0, 0), (17.5, 3.0, 0.9), "dark")
    # Yard: a trailer and stacked containers; a facade beyond the far door.
    s.box("trailer", (0.0, 4.0, 0), (5.0, 6.5, 2.4), "painted_metal")
    s.box("containers", (-4.0, -9.0, 0), (4.0, -6.5, 2.6), "brick")
    s.box("facade", (28.0, -15.0, 0), (32.0, 15.0, 9.0), "brick")
    s.box("yard_crates", (22.0, 1.5, 0), (23.2, 2.7, 1.2), "crate")
    s.sun_and_sky(azimuth=155, elevation=42)
    s.ambient("shed_bounce", 4, (6, -5, 0), (18, 5, 4.5), bounce=True)
    # A window of bright sky in the right wall (an emitter).
    s.rect("window", (9.0, 4.88, 2.6), (4.0, 0, 0), (0, 0, 0.9), "concrete",
           emission_cd_m2=6000)
    s.drive([((-4.0, 0.0, 1.2), 0), ((9.1, 0.0, 1.2), 0)], speed=1.5)
    s.write()


def shadow_obstacle():
    s = Scene("shadow_obstacle", """
Run 2 of Table II (4.2 m): driving towards an obstacle in the shadowed
foreground (under a carport with side walls) with a sunlit building facade
behind it. Auto exposure exposes the facade and misses the obstacle.""")
    outdoor_materials(s)
    s.extra["lightmap_texel_m"] = 0.08
    s.rect("ground", (-10, -25, 0), (60, 0, 0), (0, 50, 0), "asphalt")
    # Carport over the foreground: roof slab on two side walls.
    s.box("carport_roof", (2.0, -4.0, 3.2), (12.0, 4.0, 3.45), "roof")
    s.box("carport_wall_left", (2.0, 3.8, 0), (12.0, 4.0, 3.2), "painted")
    s.box("carport_wall_right", (2.0, -4.0, 0), (12.0, -3.8, 3.2), "painted")
    s.box("obstacle", (9.0, -0.7, 0), (9.8, 0.9, 1.1), "crate")
    s.box("bin", (10.5, 1.8, 0), (11.3, 2.6, 1.2), "dark")
    # Sunlit facade behind the carport.
    s.box("facade", (24.0, -20.0, 0), (30.0, 20.0, 12.0), "brick")
    s.box("kiosk", (17.0, -6.0, 0), (19.0, -3.0, 2.5), "painted_metal")
    s.sun_and_sky(azimuth=165, elevation=40)
    s.drive([((0.0, 0.0, 1.2), 0), ((4.2, 0.0, 1.2), 0)], speed=1.0)
    s.write()


def loading_dock():
    s = Scene("loading_dock", """
Run 3 of Table II (16.9 m): driving along a sunlit warehouse wall with deep,
dark loading bays holding stacked goods; the camera looks ahead and to the
left, into the bays.""")
    outdoor_materials(s)
    s.extra["lightmap_texel_m"] = 0.08
    s.rect("ground", (-10, -20, 0), (50, 0, 0), (0, 35, 0), "asphalt")
    # Warehouse front at y = 4 facing -y, with three bays 4 m deep.
    s.wall_y("front", 4.0, -4.0, 26.0, 6.0, "concrete",
             openings=[(2.0, 5.5, 4.2), (8.0, 11.5, 4.2), (14.0, 17.5, 4.2)], thickness=0.3)
    s.box("warehouse", (-4.0, 8.2, 0), (26.0, 14.0, 6.0), "painted")
    s.box("dock_roof", (-4.0, 4.0, 6.0), (26.0, 8.2, 6.3), "roof")
    for i, x in enumerate((2.0, 8.0, 14.0)):
        s.wall_x("bay%d_side_a" % i, x - 0.1, 4.15, 8.2, 6.0, "concrete")
        s.wall_x("bay%d_side_b" % i, x + 3.6, 4.15, 8.2, 6.0, "concrete")
        s.box("bay%d_goods_a" % i, (x + 0.3, 6.0, 0), (x + 1.5, 7.8, 1.6), "crate")
        s.box("bay%d_goods_b" % i, (x + 2.0, 5.0, 0), (x + 3.2, 6.2, 1.0), "crate")
    s.box("bay_ceiling_fill", (-4.0, 4.15, 4.2), (26.0, 8.2, 6.0), "concrete", omit="[+z]")
    s.box("forklift", (6.2, 1.5, 0), (7.6, 2.6, 2.0), "dark")
    s.box("pallet_stack", (19.0, 1.8, 0), (20.2, 3.0, 1.4), "crate")
    s.sun_and_sky(azimuth=-70, elevation=45)
    s.ambient("bay_bounce", 6, (-4, 4.15, 0), (26, 8.2, 4.2), bounce=True)
    s.drive([((-1.0, -2.0, 1.2), 30), ((15.9, -2.0, 1.2), 30)], speed=1.5)
    s.write()


def indoor_outdoor_indoor():
    s = Scene("indoor_outdoor_indoor", """
Run 4 of Table II (24.2 m): from inside a lamp-lit workshop out through its
door into a sunlit courtyard and in through the door of a dark store room.""")
    outdoor_materials(s)
    s.extra["lightmap_texel_m"] = 0.08
    s.rect("ground", (-15, -20, 0), (55, 0, 0), (0, 40, 0), "asphalt")
    s.building("workshop", (-7, -5, 0), (4, 5, 4.0), "brick", doors_x1=[(-1.5, 1.5, 3.0)],
               roof_texture="roof")
    s.box("bench", (-5.0, 2.5, 0), (-2.0, 3.5, 0.9), "dark")
    s.box("machine", (-1.5, -3.5, 0), (0.3, -2.0, 1.6), "painted_metal")
    s.box("tool_cabinet", (1.0, 3.2, 0), (2.2, 4.8, 1.9), "crate")
    # A fluorescent fitting on a magnetic ballast: 100 Hz (50 Hz mains), 35 %.
    s.lamp("ceiling_lamp", (-2.0, 0.0, 3.7), 3000, flicker=(100, 0.35))
    s.ambient("workshop_bounce", 10, (-7, -5, 0), (4, 5, 4), bounce=True)
    # Courtyard obstacles.
    s.box("planter", (8.0, 1.5, 0), (9.5, 3.0, 0.8), "concrete")
    s.box("van", (10.0, -4.5, 0), (14.5, -2.5, 2.2), "vehicle_paint")
    s.box("wall_court_left", (4.0, 8.0, 0), (16.0, 8.3, 3.0), "brick")
    s.box("wall_court_right", (4.0, -8.3, 0), (16.0, -8.0, 3.0), "brick")
    s.building("store", (16, -6, 0), (28, 6, 5.0), "painted", doors_x0=[(-1.6, 1.6, 3.2)],
               roof_texture="roof")
    s.box("shelf_a", (19.0, 2.5, 0), (24.0, 3.3, 2.2), "crate")
    s.box("shelf_b", (19.0, -3.3, 0), (24.0, -2.5, 2.2), "crate")
    s.box("drums", (22.5, -0.8, 0), (23.3, 0.8, 0.9), "dark")
    s.ambient("store_bounce", 3, (16, -6, 0), (28, 6, 5), bounce=True)
    s.sun_and_sky(azimuth=120, elevation=50)
    s.drive([((-4.0, 0.0, 1.2), 0), ((20.2, 0.0, 1.2), 0)], speed=1.5)
    s.write()


def industrial_street():
    s = Scene("industrial_street", """
Run 5 of Table II (53.4 m): a long drive down an industrial street lined with
buildings of different heights that cast shadows across it, past parked
trucks and containers, through a dark covered passage, then a left turn.""")
    outdoor_materials(s)
    s.extra["lightmap_texel_m"] = 0.12
    s.rect("ground", (-10, -25, 0), (70, 0, 0), (0, 65, 0), "asphalt", texel_m=0.03)
    # Left side (y > 0) and right side (y < 0) buildings.
    s.box("left_a", (-5.0, 6.0, 0), (8.0, 14.0, 10.0), "brick")
    s.box("left_b", (9.0, 6.0, 0), (17.0, 12.0, 5.0), "painted")
    s.box("right_a", (-5.0, -14.0, 0), (12.0, -6.0, 7.0), "painted")
    s.box("right_b", (13.0, -12.0, 0), (26.0, -6.0, 12.0), "brick")
    # Covered passage through a building across the street, x 19..25.
    s.box("passage_roof", (19.0, -6.0, 4.0), (25.0, 6.0, 9.0), "brick")
    s.box("passage_wall_left", (19.0, 4.5, 0), (25.0, 6.0, 4.0), "brick")
    s.box("passage_wall_right", (19.0, -6.0, 0), (25.0, -4.5, 4.0), "brick")
    # A cheap LED fitting (IEEE 1789's LED lamps span a few % to 100 %): 50 %.
    s.lamp("passage_lamp", (22.0, 0.0, 3.8), 600, flicker=(100, 0.5))
    s.ambient("passage_bounce", 8, (19, -4.5, 0), (25, 4.5, 4), bounce=True)
    # Parked vehicles and containers.
    s.box("truck", (2.0, -4.8, 0), (9.0, -2.4, 3.0), "vehicle_paint")
    s.box("container", (10.0, 2.6, 0), (16.0, 5.0, 2.6), "painted_metal")
    s.box("skip_bin", (27.0, -4.0, 0), (29.0, -2.5, 1.3), "dark")
    # After the turn: a yard towards +y.
    s.box("street_end", (40.0, -14.0, 0), (46.0, 5.0, 9.0), "painted")
    s.box("yard_left", (22.0, 8.0, 0), (27.0, 30.0, 6.0), "concrete")
    s.box("yard_right", (34.0, 6.0, 0), (42.0, 32.0, 8.0), "brick")
    s.box("yard_end", (24.0, 36.0, 0), (42.0, 40.0, 10.0), "brick")
    s.box("pallets", (27.5, 14.0, 0), (28.7, 15.2, 1.0), "crate")
    s.box("forklift", (31.5, 20.0, 0), (33.0, 21.3, 2.0), "dark")
    s.sun_and_sky(azimuth=110, elevation=35)
    # 27 m straight, a 3 m radius left turn (as a chord), then up the yard: 53.4 m.
    rest = 53.4 - 27.0 - math.hypot(3.0, 3.0)
    s.drive([((0.0, 0.0, 1.2), 0), ((27.0, 0.0, 1.2), 0), ((30.0, 3.0, 1.2), 90),
             ((30.0, 3.0 + rest, 1.2), 90)], speed=2.0)
    s.write()


def underpass():
    s = Scene("underpass", """
Run 6 of Table II (38.4 m): from a sunlit car park into a long, lamp-lit
underpass beneath a building and out into the sun again, past parked cars
and barriers.""")
    outdoor_materials(s)
    s.extra["lightmap_texel_m"] = 0.1
    s.rect("ground", (-10, -20, 0), (60, 0, 0), (0, 40, 0), "asphalt", texel_m=0.03)
    for i, x in enumerate((2.0, 5.0, 8.0)):
        s.box("car_left_%d" % i, (x, 3.0, 0), (x + 2.0, 7.5, 1.5), "vehicle_paint")
    s.box("car_right", (6.0, -7.0, 0), (8.0, -2.8, 1.5), "vehicle_paint")
    s.box("barrier", (11.0, -3.5, 0), (11.3, -1.2, 1.0), "crate")
    # Underpass x 14..27 under a building (y -12..12), road opening y -3.5..3.5, 3.6 m high.
    s.box("overpass_building", (14.0, -12.0, 3.6), (27.0, 12.0, 14.0), "painted")
    s.box("tunnel_wall_left", (14.0, 3.5, 0), (27.0, 12.0, 3.6), "painted")
    s.box("tunnel_wall_right", (14.0, -12.0, 0), (27.0, -3.5, 3.6), "painted")
    # Fluorescent fittings on magnetic ballasts: 100 Hz (50 Hz mains), 35 %.
    for i, x in enumerate((16.0, 20.5, 25.0)):
        s.lamp("tunnel_lamp_%d" % i, (x, 0.0, 3.5), 400, range_m=12, flicker=(100, 0.35))
    s.ambient("tunnel_bounce", 5, (14, -3.5, 0), (27, 3.5, 3.6), bounce=True)
    s.box("pillar", (20.0, -3.4, 0), (20.6, -2.8, 3.6), "concrete")
    s.box("crates_inside", (23.0, 2.2, 0), (24.2, 3.4, 1.2), "crate")
    s.box("bollards", (30.0, -2.0, 0), (30.4, -1.6, 1.0), "dark")
    s.box("bollards_b", (30.0, 1.6, 0), (30.4, 2.0, 1.0), "dark")
    s.box("far_building", (44.0, -15.0, 0), (48.0, 15.0, 8.0), "brick")
    s.box("van", (33.0, 2.5, 0), (38.0, 4.5, 2.2), "vehicle_paint")
    s.sun_and_sky(azimuth=200, elevation=50)
    s.drive([((-2.0, 0.0, 1.2), 0), ((36.4, 0.0, 1.2), 0)], speed=2.0)
    s.write()


if __name__ == "__main__":
    shed_drive()
    shadow_obstacle()
    loading_dock()
    indoor_outdoor_indoor()
    industrial_street()
    underpass()
