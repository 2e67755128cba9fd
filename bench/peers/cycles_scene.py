"""Builds a radiant JSON scene in Blender's Cycles and renders it at a list of
sample counts, each to a linear float EXR. Runs inside Blender:

    blender -b --factory-startup -P bench/peers/cycles_scene.py -- \\
        --scene SCENE.json --out-dir DIR [--spp 1,2,4] [--resolution W H] \\
        [--seed N] [--threads N] [--pattern pmj|sobol] [--repeat R] [--serve]

For every spp of the list (repeated R times, each a fresh render of the
same scene, same seed) it writes DIR/cycles_<spp>spp_<rep>.exr. Around each
render it prints `PEER_CYCLES_BEGIN spp=<spp> rep=<r> file=<path>` and
`PEER_CYCLES_END spp=<spp> rep=<r> wall=<s>`; bench/peers/peer_cycles.py reads
Cycles' "Render time (without synchronization)" in between (run Blender
with --debug-cycles). `wall` is the Python-side time of
bpy.ops.render.render, which includes the scene sync (BVH build, image
load, light distribution). With --serve it builds the scene once, prints
PEER_CYCLES_READY and then renders one request per stdin line, "SPP REP",
until "quit": the driver interleaves these with radiant's renders.

The correspondence with radiant, item by item (docs/performance.md, "Blender's
Cycles", has the table and the measurements that check it):

- Axes: radiant is y-up, Blender z-up. A radiant point (x, y, z) becomes the
  Blender point (z, x, y), a proper rotation (a cyclic permutation). It is
  chosen so that Blender's equirectangular world mapping equals radiant's
  lat-long mapping with no extra rotation: radiant's image centre (+z) is
  Blender's +x, which is Blender's centre column too, and radiant's +x
  (u = 0.25) is Blender's +y (u = 0.25); the top row is up in both.
- Camera: position, look_at and up give the frame (right = forward x up);
  sensor_fit VERTICAL, angle_y = fov_y. Square pixels, clip start 1e-4.
- Lambert -> Diffuse BSDF, roughness 0 (f = albedo / pi), both sides.
  Other materials are rejected.
- quad shape -> a one-face mesh, flat. sphere -> a point-cloud point of that
  radius (Geometry Nodes "Mesh to Points"), which Cycles intersects as a
  true sphere with the exact normal, like radiant.
- quad light (a rectangle) -> an area light (RECTANGLE, size |edge_u| x
  |edge_v|, spread 180 deg), facing edge_u x edge_v, one-sided like radiant's.
  Power P [W] = radiance L [W/(m^2 sr)] * area [m^2] * 4 (Blender 3.4;
  measured, see peer_cycles.py). MIS on, cast shadows on.
- environment light -> the World: Environment Texture (equirectangular,
  Closest interpolation = radiant's per-texel constant, colour space Linear)
  into Background with strength `scale`; or a constant Background colour
  for `radiance`. World MIS on, importance map at the image's own size. No
  environment: a black world, which Cycles leaves out of light sampling.
- Integrator: max/diffuse/glossy/transmission/volume/transparent bounces 0,
  caustics off, clamping 0 (off), light threshold 0, no adaptive sampling,
  no denoising, seed fixed, direct light sampling "Multiple Importance",
  box pixel filter 1 px wide, CPU, all threads (or --threads), film not
  transparent, view transform Standard, look None, exposure 0, gamma 1,
  EXR float 32, RGB, no compositing or sequencer.
"""
import math
import os
import sys
import time

import bpy

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))  # bench/: common.py
from common import load_scene  # noqa: E402


# ---------------------------------------------------------------- arguments
def parse_args(argv):
    args = {"spp": [16], "resolution": None, "seed": 0, "threads": 0,
            "pattern": "pmj", "repeat": 1, "scene": None, "out_dir": None,
            "serve": False}
    i = 0
    while i < len(argv):
        a = argv[i]
        if a == "--scene":
            args["scene"] = argv[i + 1]; i += 2
        elif a == "--out-dir":
            args["out_dir"] = argv[i + 1]; i += 2
        elif a == "--spp":
            args["spp"] = [int(x) for x in argv[i + 1].split(",")]; i += 2
        elif a == "--resolution":
            args["resolution"] = (int(argv[i + 1]), int(argv[i + 2])); i += 3
        elif a == "--seed":
            args["seed"] = int(argv[i + 1]); i += 2
        elif a == "--threads":
            args["threads"] = int(argv[i + 1]); i += 2
        elif a == "--pattern":
            args["pattern"] = argv[i + 1]; i += 2
        elif a == "--repeat":
            args["repeat"] = int(argv[i + 1]); i += 2
        elif a == "--serve":
            args["serve"] = True; i += 1
        else:
            sys.exit(f"cycles_scene.py: unknown argument {a!r}")
    if not args["scene"] or not args["out_dir"]:
        sys.exit("cycles_scene.py: --scene and --out-dir are required")
    return args


# --------------------------------------------------------------- geometry
def to_blender(v):
    """radiant (x, y, z), y up  ->  Blender (z, x, y), z up."""
    return (float(v[2]), float(v[0]), float(v[1]))


def sub(a, b): return tuple(x - y for x, y in zip(a, b))
def add(a, b): return tuple(x + y for x, y in zip(a, b))
def scale(a, s): return tuple(x * s for x in a)
def dot(a, b): return sum(x * y for x, y in zip(a, b))
def cross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])
def norm(a): return math.sqrt(dot(a, a))
def normalize(a): return scale(a, 1.0 / norm(a))


def rgb(value):
    if isinstance(value, (int, float)):
        return (float(value),) * 3
    return tuple(float(x) for x in value)


def frame_matrix(x_axis, y_axis, z_axis, origin):
    """4x4 matrix whose columns are the given axes and origin."""
    from mathutils import Matrix
    return Matrix(((x_axis[0], y_axis[0], z_axis[0], origin[0]),
                   (x_axis[1], y_axis[1], z_axis[1], origin[1]),
                   (x_axis[2], y_axis[2], z_axis[2], origin[2]),
                   (0.0, 0.0, 0.0, 1.0)))


# ---------------------------------------------------------------- builders
def clear_scene():
    for coll in (bpy.data.objects, bpy.data.meshes, bpy.data.lights,
                 bpy.data.cameras, bpy.data.materials, bpy.data.worlds):
        for block in list(coll):
            coll.remove(block)


def make_material(name, desc):
    kind = desc.get("type", "lambert")
    if kind != "lambert":
        sys.exit(f"cycles_scene.py: material {name!r}: type {kind!r} has no exact "
                 "Cycles counterpart here (only lambert)")
    mat = bpy.data.materials.new(name)
    mat.use_nodes = True
    nodes = mat.node_tree.nodes
    nodes.clear()
    out = nodes.new("ShaderNodeOutputMaterial")
    bsdf = nodes.new("ShaderNodeBsdfDiffuse")
    bsdf.inputs["Color"].default_value = rgb(desc.get("albedo", 0.8)) + (1.0,)
    bsdf.inputs["Roughness"].default_value = 0.0
    mat.node_tree.links.new(bsdf.outputs["BSDF"], out.inputs["Surface"])
    return mat


def link_object(name, data):
    obj = bpy.data.objects.new(name, data)
    bpy.context.scene.collection.objects.link(obj)
    obj.cycles.shadow_terminator_offset = 0.0
    obj.cycles.shadow_terminator_geometry_offset = 0.0
    return obj


def make_quad(i, shape, mat):
    c = to_blender(shape["corner"])
    eu, ev = to_blender(shape["edge_u"]), to_blender(shape["edge_v"])
    verts = [c, add(c, eu), add(add(c, eu), ev), add(c, ev)]
    mesh = bpy.data.meshes.new(f"quad{i}")
    mesh.from_pydata(verts, [], [(0, 1, 2, 3)])
    mesh.update()
    mesh.materials.append(mat)
    link_object(f"quad{i}", mesh)


_sphere_group = None


def sphere_node_group():
    """Geometry Nodes: each vertex of the input mesh -> a point (true sphere)
    of the radius stored in the mesh's float attribute `radius`."""
    global _sphere_group
    if _sphere_group is not None:
        return _sphere_group
    ng = bpy.data.node_groups.new("radiant_sphere", "GeometryNodeTree")
    ng.inputs.new("NodeSocketGeometry", "Geometry")
    ng.inputs.new("NodeSocketFloat", "Radius")
    ng.inputs.new("NodeSocketMaterial", "Material")
    ng.outputs.new("NodeSocketGeometry", "Geometry")
    gin = ng.nodes.new("NodeGroupInput")
    gout = ng.nodes.new("NodeGroupOutput")
    to_points = ng.nodes.new("GeometryNodeMeshToPoints")
    to_points.mode = "VERTICES"
    set_mat = ng.nodes.new("GeometryNodeSetMaterial")
    ng.links.new(gin.outputs["Geometry"], to_points.inputs["Mesh"])
    ng.links.new(gin.outputs["Radius"], to_points.inputs["Radius"])
    ng.links.new(to_points.outputs["Points"], set_mat.inputs["Geometry"])
    ng.links.new(gin.outputs["Material"], set_mat.inputs["Material"])
    ng.links.new(set_mat.outputs["Geometry"], gout.inputs["Geometry"])
    _sphere_group = ng
    return ng


def make_sphere(i, shape, mat):
    if "tessellation" in shape:
        sys.exit(f"cycles_scene.py: shapes[{i}]: tessellated spheres are not mapped")
    mesh = bpy.data.meshes.new(f"sphere{i}")
    mesh.from_pydata([to_blender(shape.get("center", [0, 0, 0]))], [], [])
    mesh.update()
    mesh.materials.append(mat)
    obj = link_object(f"sphere{i}", mesh)
    mod = obj.modifiers.new("points", "NODES")
    mod.node_group = sphere_node_group()
    ids = {s.name: s.identifier for s in mod.node_group.inputs}
    mod[ids["Radius"]] = float(shape.get("radius", 1.0))
    mod[ids["Material"]] = mat


def make_quad_light(i, light):
    c = to_blender(light["corner"])
    eu, ev = to_blender(light["edge_u"]), to_blender(light["edge_v"])
    if abs(dot(eu, ev)) > 1e-6 * norm(eu) * norm(ev):
        sys.exit(f"cycles_scene.py: lights[{i}]: only rectangular quad lights map to "
                 "a Cycles area light")
    radiance = rgb(light.get("radiance", 1.0))
    area = norm(eu) * norm(ev)
    # Blender 3.4: an area light of power P has radiance P / (4 area); the
    # colour carries the RGB ratio, energy the largest channel.
    peak = max(radiance)
    data = bpy.data.lights.new(f"quadlight{i}", "AREA")
    data.shape = "RECTANGLE"
    data.size, data.size_y = norm(eu), norm(ev)
    data.spread = math.pi
    data.energy = peak * area * 4.0
    data.color = tuple(x / peak for x in radiance) if peak > 0 else (0.0, 0.0, 0.0)
    data.use_shadow = True
    data.cycles.cast_shadow = True
    data.cycles.use_multiple_importance_sampling = True
    data.cycles.max_bounces = 1024
    obj = link_object(f"quadlight{i}", data)
    # local x = edge_u, local -z = the emitting normal edge_u x edge_v.
    x_axis = normalize(eu)
    z_axis = scale(normalize(cross(eu, ev)), -1.0)
    y_axis = cross(z_axis, x_axis)
    obj.matrix_world = frame_matrix(x_axis, y_axis, z_axis, add(c, scale(add(eu, ev), 0.5)))


def make_world(env, scene_dir):
    world = bpy.data.worlds.new("world")
    bpy.context.scene.world = world
    world.use_nodes = True
    nodes = world.node_tree.nodes
    nodes.clear()
    out = nodes.new("ShaderNodeOutputWorld")
    bg = nodes.new("ShaderNodeBackground")
    world.node_tree.links.new(bg.outputs["Background"], out.inputs["Surface"])
    if env is None:
        bg.inputs["Color"].default_value = (0.0, 0.0, 0.0, 1.0)
        bg.inputs["Strength"].default_value = 0.0
        world.cycles.sampling_method = "NONE"
        return
    world.cycles.sampling_method = "MANUAL"
    if "file" in env:
        image = bpy.data.images.load(os.path.join(scene_dir, env["file"]))
        image.colorspace_settings.name = "Linear"
        tex = nodes.new("ShaderNodeTexEnvironment")
        tex.image = image
        tex.interpolation = "Closest"
        tex.projection = "EQUIRECTANGULAR"
        world.node_tree.links.new(tex.outputs["Color"], bg.inputs["Color"])
        bg.inputs["Strength"].default_value = float(env.get("scale", 1.0))
        world.cycles.sample_map_resolution = int(image.size[0])
    else:
        bg.inputs["Color"].default_value = rgb(env.get("radiance", 1.0)) + (1.0,)
        bg.inputs["Strength"].default_value = 1.0
        world.cycles.sample_map_resolution = 64


def make_camera(cam, resolution):
    kind = cam.get("type", "perspective")
    if kind != "perspective":
        sys.exit("cycles_scene.py: only the perspective camera is mapped")
    pos = to_blender(cam.get("position", [0, 0, 1]))
    look = to_blender(cam.get("look_at", [0, 0, 0]))
    up = to_blender(cam.get("up", [0, 1, 0]))
    forward = normalize(sub(look, pos))
    right = normalize(cross(forward, up))
    true_up = cross(right, forward)
    data = bpy.data.cameras.new("camera")
    data.type = "PERSP"
    data.sensor_fit = "VERTICAL"
    data.angle_y = math.radians(float(cam.get("fov_y", 40.0)))
    data.clip_start = 1e-4
    data.clip_end = 1e6
    data.shift_x = data.shift_y = 0.0
    obj = link_object("camera", data)
    obj.matrix_world = frame_matrix(right, true_up, scale(forward, -1.0), pos)
    bpy.context.scene.camera = obj
    scene = bpy.context.scene
    res = resolution or cam.get("resolution", [512, 512])
    scene.render.resolution_x, scene.render.resolution_y = int(res[0]), int(res[1])
    scene.render.resolution_percentage = 100
    scene.render.pixel_aspect_x = scene.render.pixel_aspect_y = 1.0


def build(desc, scene_dir, resolution):
    clear_scene()
    materials = {name: make_material(name, m) for name, m in desc.get("materials", {}).items()}
    for i, shape in enumerate(desc.get("shapes", [])):
        mat = materials[shape["material"]]
        if shape["type"] == "quad":
            make_quad(i, shape, mat)
        elif shape["type"] == "sphere":
            make_sphere(i, shape, mat)
        else:
            sys.exit(f"cycles_scene.py: shapes[{i}]: type {shape['type']!r} is not mapped")
    env = None
    for i, light in enumerate(desc.get("lights", [])):
        if light["type"] == "quad":
            make_quad_light(i, light)
        elif light["type"] == "environment":
            if env is not None:
                sys.exit("cycles_scene.py: one environment at most")
            env = light
        else:
            sys.exit(f"cycles_scene.py: lights[{i}]: type {light['type']!r} is not mapped")
    make_world(env, scene_dir)
    make_camera(desc["camera"], resolution)


def configure(args):
    scene = bpy.context.scene
    scene.render.engine = "CYCLES"
    c = scene.cycles
    c.device = "CPU"
    c.feature_set = "SUPPORTED"
    c.use_adaptive_sampling = False
    c.use_denoising = False
    c.sampling_pattern = {"pmj": "PROGRESSIVE_MULTI_JITTER", "sobol": "SOBOL"}[args["pattern"]]
    c.seed = args["seed"]
    c.use_animated_seed = False
    c.sample_offset = 0
    c.light_sampling_threshold = 0.0
    c.direct_light_sampling_type = "MULTIPLE_IMPORTANCE_SAMPLING"
    c.max_bounces = 0
    c.diffuse_bounces = c.glossy_bounces = 0
    c.transmission_bounces = c.volume_bounces = c.transparent_max_bounces = 0
    c.min_light_bounces = c.min_transparent_bounces = 0
    c.caustics_reflective = c.caustics_refractive = False
    c.sample_clamp_direct = c.sample_clamp_indirect = 0.0
    c.pixel_filter_type = "BOX"
    c.filter_width = 1.0
    c.use_auto_tile = True
    scene.render.use_persistent_data = False
    scene.render.film_transparent = False
    scene.render.use_compositing = False
    scene.render.use_sequencer = False
    scene.render.use_motion_blur = False
    scene.render.threads_mode = "FIXED" if args["threads"] > 0 else "AUTO"
    if args["threads"] > 0:
        scene.render.threads = args["threads"]
    scene.view_settings.view_transform = "Standard"
    scene.view_settings.look = "None"
    scene.view_settings.exposure = 0.0
    scene.view_settings.gamma = 1.0
    scene.render.image_settings.file_format = "OPEN_EXR"
    scene.render.image_settings.color_mode = "RGB"
    scene.render.image_settings.color_depth = "32"
    scene.render.image_settings.exr_codec = "ZIP"
    scene.render.use_file_extension = False
    layer = scene.view_layers[0]
    layer.use_pass_combined = True
    layer.use_pass_z = False


def main():
    argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
    args = parse_args(argv)
    desc = load_scene(args["scene"])
    build(desc, os.path.dirname(os.path.abspath(args["scene"])), args["resolution"])
    configure(args)
    os.makedirs(args["out_dir"], exist_ok=True)
    if args["serve"]:
        # One request per stdin line, "SPP REP"; "quit" or EOF ends.
        print("PEER_CYCLES_READY", flush=True)
        for line in sys.stdin:
            words = line.split()
            if not words or words[0] == "quit":
                break
            render_one(args["out_dir"], int(words[0]), int(words[1]))
        return
    for rep in range(args["repeat"]):
        for spp in args["spp"]:
            render_one(args["out_dir"], spp, rep)


def render_one(out_dir, spp, rep):
    scene = bpy.context.scene
    path = os.path.join(out_dir, f"cycles_{spp}spp_{rep}.exr")
    scene.cycles.samples = spp
    scene.render.filepath = path
    print(f"PEER_CYCLES_BEGIN spp={spp} rep={rep} file={path}", flush=True)
    t0 = time.perf_counter()
    bpy.ops.render.render(write_still=True)
    wall = time.perf_counter() - t0
    print(f"PEER_CYCLES_END spp={spp} rep={rep} wall={wall:.6f}", flush=True)


main()
