# Builds a marchlab scene in Blender 3.4 and renders it with Cycles on the CPU.
#
#   blender -b --factory-startup -P build_scene.py -- scene.json image.exr THREADS
#
# scene.json is what reference/blender/scene_export.h writes: the scene resolved to meshes
# (parameters and tessellation stated there), leaves' world matrices, CSG trees and materials,
# all in marchlab's right-handed y-up world. Blender's world is z-up, so every position and
# direction goes through to_blender() below: (x, y, z) -> (x, -z, y), a rotation by +90 degrees
# about x (right-handed, determinant 1: no mirror).
#
# Output: one multilayer float32 EXR with the Combined, Depth (Z), Normal and IndexOB passes.
# Shading is an emission whose colour is the scene's own model evaluated in shader nodes from
# Cycles' shading normal and view direction (no light objects, no bounces): so the colour is
# noise-free at one sample and carries Cycles' geometry, not its light transport.
# Errors go to stderr as one line starting "marchlab-blender:" with exit status 2.

import math
import sys

import bpy
from mathutils import Matrix, Vector

# marchlab world (y up) -> Blender world (z up).
TO_BLENDER = Matrix(((1, 0, 0, 0), (0, 0, -1, 0), (0, 1, 0, 0), (0, 0, 0, 1)))


def fail(message):
    sys.stderr.write("marchlab-blender: " + message + "\n")
    sys.stderr.flush()
    sys.exit(2)


def to_blender(v):
    return (TO_BLENDER.to_3x3() @ Vector(v)).to_tuple()


# ----------------------------------------------------------------------------------------
# Meshes, in the leaf's local frame (marchlab axes: cylinders along y).


def uv_sphere(r, segments, rings):
    # Vertices on the sphere: `rings` bands of latitude, `segments` of longitude; quads between
    # bands and triangle fans at the poles. scene_export.h states the deviation bound.
    verts = [(0.0, r, 0.0)]
    for i in range(1, rings):
        theta = math.pi * i / rings
        y, s = r * math.cos(theta), r * math.sin(theta)
        for j in range(segments):
            phi = 2.0 * math.pi * j / segments
            verts.append((s * math.cos(phi), y, -s * math.sin(phi)))
    verts.append((0.0, -r, 0.0))
    south = len(verts) - 1

    def ring(i, j):
        return 1 + (i - 1) * segments + j % segments

    faces = [(0, ring(1, j), ring(1, j + 1)) for j in range(segments)]
    for i in range(1, rings - 1):
        for j in range(segments):
            faces.append((ring(i, j), ring(i + 1, j), ring(i + 1, j + 1), ring(i, j + 1)))
    faces += [(ring(rings - 1, j + 1), ring(rings - 1, j), south) for j in range(segments)]
    return verts, faces, [True] * len(faces)


def cylinder(r, y0, y1, segments, bands):
    # An inscribed prism with `segments` sides (smooth-shaded), cut into `bands` along its
    # length, and two flat caps with their own vertices so that the side's normals are not
    # averaged with theirs.
    n = segments
    angles = [2 * math.pi * j / n for j in range(n)]
    ring = [(r * math.cos(a), -r * math.sin(a)) for a in angles]
    verts = [(x, y0 + (y1 - y0) * k / bands, z) for k in range(bands + 1) for x, z in ring]
    faces = [(k * n + j, k * n + (j + 1) % n, (k + 1) * n + (j + 1) % n, (k + 1) * n + j)
             for k in range(bands) for j in range(n)]
    smooth = [True] * len(faces)
    caps = len(verts)
    verts += [(x, y0, z) for x, z in ring] + [(x, y1, z) for x, z in ring]
    faces.append(tuple(caps + j for j in reversed(range(n))))  # bottom, facing -y
    faces.append(tuple(caps + n + j for j in range(n)))  # top, facing +y
    return verts, faces, smooth + [False, False]


def polyhedron(spec):
    faces = [tuple(f) for f in spec["faces"]]
    return [tuple(v) for v in spec["vertices"]], faces, [False] * len(faces)


def leaf_mesh(leaf):
    m = leaf["mesh"]
    kind = m["type"]
    if kind == "sphere":
        return uv_sphere(m["radius"], m["segments"], m["rings"])
    if kind == "cylinder":
        return cylinder(m["radius"], m["y0"], m["y1"], m["segments"], m["bands"])
    if kind == "polyhedron":
        return polyhedron(m)
    fail(leaf["path"] + ": unknown mesh type " + kind)


# ----------------------------------------------------------------------------------------
# Materials: the scene's shading model as shader nodes feeding an emission.


class Nodes:
    def __init__(self, material):
        material.use_nodes = True
        self.tree = material.node_tree
        self.tree.nodes.clear()

    def node(self, kind, **inputs):
        n = self.tree.nodes.new(kind)
        for key, value in inputs.items():
            if key in ("operation", "data_type", "blend_type"):
                setattr(n, key, value)
            else:
                self.set(n.inputs[int(key[1:])], value)
        return n

    def set(self, socket, value):
        if isinstance(value, bpy.types.NodeSocket):
            self.tree.links.new(value, socket)
        else:
            socket.default_value = value

    def vmath(self, op, a, b=None, scale=None):
        n = self.node("ShaderNodeVectorMath", operation=op)
        self.set(n.inputs[0], a)
        if b is not None:
            self.set(n.inputs[1], b)
        if scale is not None:
            self.set(n.inputs[3], scale)
        return n.outputs[1] if op == "DOT_PRODUCT" else n.outputs[0]

    def math(self, op, a, b=None):
        n = self.node("ShaderNodeMath", operation=op)
        self.set(n.inputs[0], a)
        if b is not None:
            self.set(n.inputs[1], b)
        return n.outputs[0]

    def emit(self, colour):
        e = self.tree.nodes.new("ShaderNodeEmission")
        self.set(e.inputs["Color"], colour)
        e.inputs["Strength"].default_value = 1.0
        out = self.tree.nodes.new("ShaderNodeOutputMaterial")
        out.target = "CYCLES"
        self.tree.links.new(e.outputs[0], out.inputs["Surface"])


def to_marchlab(nodes, v):
    # Blender (x, y, z) -> marchlab (x, z, -y).
    sep = nodes.node("ShaderNodeSeparateXYZ")
    nodes.set(sep.inputs[0], v)
    comb = nodes.node("ShaderNodeCombineXYZ")
    nodes.set(comb.inputs[0], sep.outputs[0])
    nodes.set(comb.inputs[1], sep.outputs[2])
    nodes.set(comb.inputs[2], nodes.math("MULTIPLY", sep.outputs[1], -1.0))
    return comb.outputs[0]


def phong(nodes, spec, lights):
    # reference/common/view.cpp's model: Ka la ambient + sum over lights of le (Ks max(R.E, 0)^s
    # + Kd N.L), lights on the far side of the surface from the eye skipped, clamped to [0, 1].
    geo = nodes.node("ShaderNodeNewGeometry")
    n, eye = geo.outputs["Normal"], geo.outputs["Incoming"]
    side = nodes.math("SIGN", nodes.vmath("DOT_PRODUCT", n, eye))
    ns = nodes.vmath("SCALE", n, scale=side)  # the normal on the eye's side
    colour = nodes.vmath("ADD", tuple(spec["ambient"]), (0.0, 0.0, 0.0))
    for light in lights:
        l = to_blender(light["direction"])
        cos_nl = nodes.vmath("DOT_PRODUCT", ns, l)
        lit = nodes.math("GREATER_THAN", cos_nl, 0.0)
        twice = nodes.math("MULTIPLY", cos_nl, 2.0)
        r = nodes.vmath("SUBTRACT", nodes.vmath("SCALE", ns, scale=twice), l)  # reflected light
        r_e = nodes.math("MAXIMUM", nodes.vmath("DOT_PRODUCT", r, eye), 0.0)
        spec_term = nodes.math("POWER", r_e, spec["shininess"])
        ks = nodes.vmath("SCALE", tuple(spec["ks"]), scale=spec_term)
        kd = nodes.vmath("SCALE", tuple(spec["kd"]), scale=nodes.math("MAXIMUM", cos_nl, 0.0))
        term = nodes.vmath("MULTIPLY", nodes.vmath("ADD", ks, kd), tuple(light["radiance"]))
        colour = nodes.vmath("ADD", colour, nodes.vmath("SCALE", term, scale=lit))
    return nodes.vmath("MINIMUM", nodes.vmath("MAXIMUM", colour, (0.0, 0.0, 0.0)), (1.0, 1.0, 1.0))


def make_material(index, spec, lights):
    mat = bpy.data.materials.new("marchlab_material_%d" % index)
    nodes = Nodes(mat)
    kind = spec["type"]
    if kind == "flat":
        nodes.emit(tuple(spec["color"]) + (1.0,))
    elif kind == "normals":
        geo = nodes.node("ShaderNodeNewGeometry")
        n = to_marchlab(nodes, geo.outputs["Normal"])
        nodes.emit(nodes.vmath("ADD", nodes.vmath("SCALE", n, scale=0.5), (0.5, 0.5, 0.5)))
    elif kind == "phong":
        nodes.emit(phong(nodes, spec, lights))
    else:
        fail("material %d: unknown type %s" % (index, kind))
    return mat


def make_world(background):
    world = bpy.data.worlds.new("marchlab_world")
    bpy.context.scene.world = world
    world.use_nodes = True
    tree = world.node_tree
    tree.nodes.clear()
    bg = tree.nodes.new("ShaderNodeBackground")
    bg.inputs["Strength"].default_value = 1.0
    out = tree.nodes.new("ShaderNodeOutputWorld")
    tree.links.new(bg.outputs[0], out.inputs["Surface"])
    if background["type"] == "constant":
        bg.inputs["Color"].default_value = tuple(background["color"]) + (1.0,)
        return
    # lerp(horizon, zenith, (dir.y + 1) / 2); marchlab's y is Blender's z. The world's
    # Generated coordinate is the unit ray direction.
    coord = tree.nodes.new("ShaderNodeTexCoord")
    sep = tree.nodes.new("ShaderNodeSeparateXYZ")
    tree.links.new(coord.outputs["Generated"], sep.inputs[0])
    f = tree.nodes.new("ShaderNodeMapRange")
    f.inputs["From Min"].default_value = -1.0
    f.inputs["From Max"].default_value = 1.0
    f.clamp = False
    tree.links.new(sep.outputs[2], f.inputs["Value"])
    mix = tree.nodes.new("ShaderNodeMixRGB")
    mix.blend_type = "MIX"
    tree.links.new(f.outputs[0], mix.inputs["Fac"])
    mix.inputs["Color1"].default_value = tuple(background["horizon"]) + (1.0,)
    mix.inputs["Color2"].default_value = tuple(background["zenith"]) + (1.0,)
    tree.links.new(mix.outputs[0], bg.inputs["Color"])


# ----------------------------------------------------------------------------------------
# Objects and CSG.


def leaf_object(leaf, materials):
    verts, faces, smooth = leaf_mesh(leaf)
    mesh = bpy.data.meshes.new(leaf["path"])
    mesh.from_pydata(verts, [], faces)
    mesh.polygons.foreach_set("use_smooth", smooth)
    mesh.materials.append(materials[leaf["material"]])
    mesh.validate()
    split_creases(mesh)
    obj = bpy.data.objects.new(leaf["path"], mesh)
    bpy.context.scene.collection.objects.link(obj)
    m = leaf["matrix"]  # row-major 4x4, local -> marchlab world
    obj.matrix_world = TO_BLENDER @ Matrix([m[0:4], m[4:8], m[8:12], m[12:16]])
    return obj


OPERATIONS = {"union": "UNION", "intersection": "INTERSECT", "difference": "DIFFERENCE"}


def split_creases(mesh):
    # Smooth shading interpolates vertex normals; where a Boolean joins two surfaces at a crease
    # that would blend their normals across it. Auto smooth splits the normals at edges sharper
    # than 30 degrees (a UV sphere's neighbouring faces differ by about 1.4).
    mesh.use_auto_smooth = True
    mesh.auto_smooth_angle = math.radians(30.0)


def apply_modifiers(obj):
    # Replaces obj's mesh with its evaluated mesh (modifiers applied), then drops the modifiers.
    depsgraph = bpy.context.evaluated_depsgraph_get()
    mesh = bpy.data.meshes.new_from_object(obj.evaluated_get(depsgraph))
    split_creases(mesh)
    obj.modifiers.clear()
    obj.data = mesh


def build(node, materials):
    if "mesh" in node:
        return leaf_object(node, materials)
    objects = [build(c, materials) for c in node["children"]]
    base = objects[0]
    for other in objects[1:]:
        mod = base.modifiers.new("csg", "BOOLEAN")
        mod.operation = OPERATIONS[node["op"]]
        mod.solver = "EXACT"
        mod.material_mode = "TRANSFER"
        mod.object = other
        other.hide_render = True
    if len(objects) > 1:
        apply_modifiers(base)
        for other in objects[1:]:
            bpy.data.objects.remove(other, do_unlink=True)
        if len(base.data.polygons) == 0:
            sys.stderr.write("marchlab-blender: note: %s is empty after its Boolean\n"
                             % node["path"])
    return base


def make_camera(cam, image, far):
    data = bpy.data.cameras.new("marchlab_camera")
    data.sensor_fit = "VERTICAL"
    data.sensor_height = 24.0
    data.lens = 0.5 * data.sensor_height / math.tan(0.5 * math.radians(cam["vfov_deg"]))
    data.clip_start = 1e-5
    data.clip_end = 4.0 * far
    obj = bpy.data.objects.new("marchlab_camera", data)
    bpy.context.scene.collection.objects.link(obj)
    u, v, w, o = cam["u"], cam["v"], cam["w"], cam["origin"]
    # Blender's camera looks down its local -z with local +y up: the columns are u, v, w.
    frame = Matrix(((u[0], v[0], w[0], o[0]), (u[1], v[1], w[1], o[1]), (u[2], v[2], w[2], o[2]),
                    (0, 0, 0, 1)))
    obj.matrix_world = TO_BLENDER @ frame
    bpy.context.scene.camera = obj


def configure(scene, image, threads):
    r = scene.render
    r.engine = "CYCLES"
    r.resolution_x, r.resolution_y, r.resolution_percentage = image["width"], image["height"], 100
    r.pixel_aspect_x = r.pixel_aspect_y = 1.0
    r.film_transparent = False
    r.use_persistent_data = False
    if threads > 0:
        r.threads_mode, r.threads = "FIXED", threads
    c = scene.cycles
    c.device = "CPU"
    c.samples = image["spp"]
    c.use_adaptive_sampling = False
    c.use_denoising = False
    c.max_bounces = 0
    c.seed = image["seed"]
    # One sample per pixel: the pixel centre, as near as Cycles allows: a Gaussian filter
    # 0.01 px wide (its narrowest) samples within 0.005 px of it, most far closer (against a
    # box filter of that width, 40x less depth error on grazing planes, measured); more
    # samples: uniform over the pixel (a box filter 1 px wide).
    c.pixel_filter_type = "GAUSSIAN" if image["spp"] == 1 else "BOX"
    c.filter_width = 0.01 if image["spp"] == 1 else 1.0
    vs = scene.view_settings
    vs.view_transform, vs.look, vs.exposure, vs.gamma = "Standard", "None", 0.0, 1.0
    layer = scene.view_layers[0]
    layer.use_pass_combined = True
    layer.use_pass_z = True
    layer.use_pass_normal = True
    layer.use_pass_object_index = True
    f = r.image_settings
    f.file_format = "OPEN_EXR_MULTILAYER"
    f.color_depth = "32"
    f.exr_codec = "ZIP"


def main():
    argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
    if len(argv) != 3:
        fail("usage: blender -b --factory-startup -P build_scene.py -- scene.json image.exr "
             "THREADS")
    import json

    try:
        with open(argv[0]) as f:
            desc = json.load(f)
    except (OSError, ValueError) as e:
        fail("%s: %s" % (argv[0], e))
    if desc.get("format") != "marchlab-blender-scene" or desc.get("version") != 1:
        fail(argv[0] + ": not a marchlab-blender-scene version 1 file")

    for obj in list(bpy.data.objects):
        bpy.data.objects.remove(obj, do_unlink=True)
    scene = bpy.context.scene
    configure(scene, desc["image"], int(argv[2]))
    make_world(desc["background"])
    make_camera(desc["camera"], desc["image"], desc["far"])
    # Materials no leaf can use (clouds, refused by the exporter at their leaves) are null.
    materials = [make_material(i, m, desc["lights"]) if m else None
                 for i, m in enumerate(desc["materials"])]
    for i, surface in enumerate(desc["surfaces"]):
        obj = build(surface, materials)
        obj.pass_index = i + 1  # IndexOB: 0 is the background
        obj.visible_shadow = False
        obj.cycles.shadow_terminator_geometry_offset = 0.0
    scene.render.filepath = argv[1]
    bpy.ops.render.render(write_still=True)


try:
    main()
except SystemExit:
    raise
except Exception as e:  # a Blender API failure: one line, not a traceback
    fail("%s: %s" % (type(e).__name__, e))
