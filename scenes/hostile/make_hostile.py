#!/usr/bin/python3
"""Writes the hostile scenes of docs/robustness.md (scenes/hostile/*.json).

Run from anywhere: `scenes/hostile/make_hostile.py`. Each scene starts with a
one-line comment saying what it stresses; the numbers (angles, distances,
radiances) are computed here so that the closed forms in
tests/integrators/hostile_test.cpp can be stated with the same values.
"""
import json
import math
import os

HERE = os.path.dirname(os.path.abspath(__file__))


def ortho_down(cx, cz, height, res, y=3.0):
    return {"type": "orthographic", "position": [cx, y, cz], "look_at": [cx, 0.0, cz], "up": [0, 0, -1],
            "height": height, "resolution": [res, res]}


def floor(x0, x1, z0, z1, material, y=0.0):
    # edge_u x edge_v points along +y.
    return {"type": "quad", "corner": [x0, y, z0], "edge_u": [0.0, 0.0, z1 - z0], "edge_v": [x1 - x0, 0.0, 0.0],
            "material": material}


LAMBERT = {"type": "lambert", "albedo": 0.7}
PHONG30 = {"type": "phong", "diffuse": 0.2, "specular": 0.6, "exponent": 30, "variant": "normalized"}
PHONG_1E5 = {"type": "phong", "diffuse": 0.2, "specular": 0.6, "exponent": 100000, "variant": "normalized"}
BLINN_1E5 = {"type": "blinn_phong", "diffuse": 0.2, "specular": 0.6, "exponent": 100000, "variant": "normalized"}


def grazing_quad(g):
    # A vertical 0.2 x 0.2 quad 2 m away at azimuth 20 degrees, its centre
    # 89.99 degrees from the normal, facing the origin (edge_u x edge_v).
    a = math.radians(20)
    c = [2 * math.sin(g) * math.cos(a), 2 * math.cos(g), 2 * math.sin(g) * math.sin(a)]
    eu = [-0.2 * math.sin(a), 0.0, 0.2 * math.cos(a)]
    ev = [0.0, 0.2, 0.0]
    corner = [c[i] - 0.5 * eu[i] - 0.5 * ev[i] for i in range(3)]
    return {"type": "quad", "corner": corner, "edge_u": eu, "edge_v": ev, "radiance": 50.0}


def write(name, comment, scene):
    path = os.path.join(HERE, name + ".json")
    with open(path, "w") as f:
        f.write("// Hostile scene (docs/robustness.md): " + comment + "\n")
        f.write(json.dumps(scene, indent=1))
        f.write("\n")


def main():
    # Sphere lights of radius 1e-6 (point-light limit) over Lambert | Phong.
    write("tiny_sphere_light", "a sphere light of radius 1e-6 (intensity 2) over a Lambert (x < 0) and a Phong "
          "(x > 0) floor: the point-light closed form, exact for Lambert.", {
              "camera": ortho_down(0, 0, 2.0, 8),
              "materials": {"lambert": LAMBERT, "phong": PHONG30},
              "shapes": [floor(-1, 0, -1, 1, "lambert"), floor(0, 1, -1, 1, "phong")],
              "lights": [{"type": "sphere", "center": [0.3, 1.5, 0.2], "radius": 1e-6, "intensity": 2}]})

    # Sphere lights a million metres away.
    d = 1e6
    big = [d * math.sin(math.radians(30)), d * math.cos(math.radians(30)), 0.0]
    small = [0.0, d * math.cos(math.radians(50)), d * math.sin(math.radians(50))]
    write("far_sphere_lights", "two sphere lights 1e6 m away: radius 1e3 (sin s = 1e-3, 30 degrees) and radius 1 "
          "(intensity 1e12, 50 degrees) over a Lambert floor: the sphere-light closed form.", {
              "camera": ortho_down(0, 0, 2.0, 8),
              "materials": {"lambert": LAMBERT},
              "shapes": [floor(-1, 1, -1, 1, "lambert")],
              "lights": [{"type": "sphere", "center": big, "radius": 1000.0, "radiance": 1.0 / (math.pi * 1e-6)},
                         {"type": "sphere", "center": small, "radius": 1.0, "intensity": 1e12}]})

    # Lights touching and cutting the receiver.
    write("sphere_touching_floor", "a sphere light (radius 0.5) resting on a Lambert floor, touching it at the "
          "origin: Snyder's horizon-clipped sphere irradiance.", {
              "camera": ortho_down(0, 0, 3.0, 16),
              "materials": {"lambert": LAMBERT},
              "shapes": [floor(-2, 2, -2, 2, "lambert")],
              "lights": [{"type": "sphere", "center": [0.0, 0.5, 0.0], "radius": 0.5, "radiance": 1.0}]})
    write("sphere_cutting_floor", "a sphere light (radius 0.5, centre 0.2 above the floor) cutting through a "
          "Lambert floor: 0 inside the circle of intersection, Snyder's straddling form just outside it.", {
              "camera": ortho_down(0, 0, 3.0, 16),
              "materials": {"lambert": LAMBERT},
              "shapes": [floor(-2, 2, -2, 2, "lambert")],
              "lights": [{"type": "sphere", "center": [0.0, 0.2, 0.0], "radius": 0.5, "radiance": 1.0}]})
    write("quad_touching_floor", "a quad light whose lower edge lies on a Lambert floor (z = -0.5), leaning "
          "back: receivers 1e-4 from the edge see it over almost half their hemisphere (Lambert's formula).", {
              "camera": ortho_down(0, 0, 3.0, 16),
              "materials": {"lambert": LAMBERT},
              "shapes": [floor(-2, 2, -2, 2, "lambert")],
              "lights": [{"type": "quad", "corner": [-0.5, 0.0, -0.5], "edge_u": [1.0, 0.0, 0.0],
                          "edge_v": [0.0, 0.8, -0.3], "radiance": 2.0}]})
    write("quad_cutting_floor", "a quad light cutting the floor plane along z = -0.5 (a third of it below): it "
          "straddles the horizon of every receiver; Lambert's formula after clipping.", {
              "camera": ortho_down(0, 0, 3.0, 16),
              "materials": {"lambert": LAMBERT},
              "shapes": [floor(-2, 2, -2, 2, "lambert")],
              "lights": [{"type": "quad", "corner": [-0.5, -0.3, -0.6], "edge_u": [1.0, 0.0, 0.0],
                          "edge_v": [0.0, 0.9, 0.3], "radiance": 2.0}]})

    # The camera inside a sphere light.
    write("camera_inside_sphere_light", "a perspective camera inside a sphere light (radius 1) above a floor "
          "that cuts the sphere, and a quad light outside: the sphere emits outwards only and hides the rest, "
          "so every pixel is exactly 0.", {
              "camera": {"position": [0.0, 0.8, 0.0], "look_at": [0.3, 0.0, -0.2], "fov_y": 100, "resolution": [16, 16]},
              "materials": {"lambert": LAMBERT},
              "shapes": [floor(-4, 4, -4, 4, "lambert")],
              "lights": [{"type": "sphere", "center": [0.0, 0.6, 0.0], "radius": 1.0, "radiance": 3.0},
                         {"type": "quad", "corner": [1.5, 2.0, -0.5], "edge_u": [1.0, 0.0, 0.0],
                          "edge_v": [0.0, 0.0, 1.0], "radiance": 5.0}]})

    # Exponents of 1e5.
    write("phong_1e5_point", "a point light over Phong (x < 0) and Blinn-Phong (x > 0) floors of exponent 1e5: "
          "the point-light closed form, exact.", {
              "camera": ortho_down(0, 0, 2.0, 16),
              "materials": {"phong": PHONG_1E5, "blinn": BLINN_1E5},
              "shapes": [floor(-1, 0, -1, 1, "phong"), floor(0, 1, -1, 1, "blinn")],
              "lights": [{"type": "point", "position": [0.2, 1.5, 0.1], "intensity": 2.0}]})
    write("phong_1e5_area", "Phong (x < 0) and Blinn-Phong (x > 0) floors of exponent 1e5 under a 4 x 4 quad light "
          "that covers the whole lobe: diffuse by Lambert's formula plus specular = L times the lobe's albedo.", {
              "camera": ortho_down(0, 0, 2.0, 8, y=0.6),
              "materials": {"phong": PHONG_1E5, "blinn": BLINN_1E5},
              "shapes": [floor(-2, 0, -2, 2, "phong"), floor(0, 2, -2, 2, "blinn")],
              "lights": [{"type": "quad", "corner": [-2.0, 1.0, -2.0], "edge_u": [4.0, 0.0, 0.0],
                          "edge_v": [0.0, 0.0, 4.0], "radiance": 1.0}]})

    # Grazing angles: light and view 89.99 degrees from the normal.
    g = math.radians(89.99)
    view = [math.sin(g) * math.cos(math.radians(170)), math.cos(g), math.sin(g) * math.sin(math.radians(170))]
    write("grazing_89_99", "a directional light 89.99 degrees from the normal (irradiance 1000 at normal "
          "incidence) and a 0.2 x 0.2 quad light standing on the horizon 2 m away (centre 89.99 degrees from the normal), seen at 89.99 degrees, over "
          "Lambert (x < 0) and Phong 30 (x > 0) floors.", {
              "camera": {"type": "orthographic", "position": [3 * view[0], 3 * view[1], 3 * view[2]],
                         "look_at": [0.0, 0.0, 0.0], "up": [0, 1, 0], "height": 1e-4, "resolution": [8, 8]},
              "materials": {"lambert": LAMBERT, "phong": PHONG30},
              "shapes": [floor(-1000, 0, -1000, 1000, "lambert"), floor(0, 1000, -1000, 1000, "phong")],
              "lights": [{"type": "directional", "direction": [-math.sin(g), -math.cos(g), 0.0],
                          "irradiance": 1000.0},
                         grazing_quad(g)]})

    # Degenerate and sliver triangles, as geometry and as an emitter.
    write("degenerate_triangles", "an OBJ floor and an OBJ mesh light each mixing good triangles with zero-area "
          "faces (repeated and collinear vertices) and needles of aspect ratio 1e-7: Lambert's formula for the "
          "light's good square.", {
              "camera": ortho_down(0, 0, 2.0, 16),
              "materials": {"lambert": LAMBERT},
              "shapes": [{"type": "mesh", "file": "meshes/degenerate_floor.obj", "material": "lambert"}],
              "lights": [{"type": "mesh", "file": "meshes/degenerate_light.obj", "radiance": 2.0}]})

    # Zero, flipped and bent normals.
    write("obj_normals", "OBJ floors under a point light: one with a `vn 0 0 0` (x < -0.5, z < 0), one whose "
          "normals point against the winding (|x| < 0.5, z < 0), and shading normals leaning 60 degrees (x > 0.5, "
          "z < 0) and 120 degrees (below the geometric horizon, z > 0) from the geometric one.", {
              "camera": ortho_down(0, 0, 3.2, 16),
              "materials": {"lambert": LAMBERT},
              "shapes": [{"type": "mesh", "file": "meshes/zero_normals.obj", "material": "lambert"},
                         {"type": "mesh", "file": "meshes/flipped_normals.obj", "material": "lambert"},
                         {"type": "mesh", "file": "meshes/bent_normals.obj", "material": "lambert"}],
              "lights": [{"type": "point", "position": [0.3, 1.2, 0.4], "intensity": 3.0}]})

    # Far from the origin: the same scene at the origin and translated by 1e5.
    for name, off in (("at_origin", 0.0), ("far_from_origin", 1e5)):
        o = [off, off, off]

        def t(p):
            return [p[0] + o[0], p[1] + o[1], p[2] + o[2]]

        write(name, ("the reference for far_from_origin: " if off == 0 else "") +
              "a 40 m floor, a 0.25 m high occluder, a quad and a sphere light and a perspective camera" +
              (", all translated by (1e5, 1e5, 1e5): must match at_origin (no self-shadowing, no light leaking)."
               if off else "."), {
                  "camera": {"position": t([0.0, 2.5, 2.5]), "look_at": t([0.0, 0.0, 0.0]), "fov_y": 50,
                             "resolution": [16, 16]},
                  "materials": {"lambert": LAMBERT, "phong": PHONG30},
                  "shapes": [{"type": "quad", "corner": t([-20.0, 0.0, -20.0]), "edge_u": [0.0, 0.0, 40.0],
                              "edge_v": [40.0, 0.0, 0.0], "material": "lambert"},
                             {"type": "quad", "corner": t([-1.2, 0.25, -0.6]), "edge_u": [0.0, 0.0, 1.0],
                              "edge_v": [1.0, 0.0, 0.0], "material": "phong"},
                             {"type": "sphere", "center": t([0.6, 0.3, 0.4]), "radius": 0.3, "material": "phong"}],
                  "lights": [{"type": "quad", "corner": t([-1.0, 1.5, -0.5]), "edge_u": [0.8, 0.0, 0.0],
                              "edge_v": [0.0, 0.0, 0.6], "radiance": 4.0},
                             {"type": "sphere", "center": t([1.2, 1.0, -0.8]), "radius": 0.15, "radiance": 20.0},
                             {"type": "point", "position": t([-0.2, 1.2, 0.9]), "intensity": 1.5}]})


if __name__ == "__main__":
    main()
