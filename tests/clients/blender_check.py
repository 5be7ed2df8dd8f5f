# Blender (Debian 3.4) as a real client of the exported files: imports every
# GLB/glTF and BVH listed in expected.json with Blender's own importers,
# evaluates each sample time, and compares
#   - bone heads (and, for BVH, the distal bones' tails = the End Sites) with
#     the model's FK, to 0.1 mm;
#   - for glTF with a mesh, the vertices Blender's Armature modifier skins
#     with our own linear-blend skinning (matched as point sets, since the
#     importer may reorder vertices), to 0.1 mm.
# Blender converts Y-up files to its Z-up world: (x, y, z)_file -> (x, -z, y).
#
#   blender -b --factory-startup --python-exit-code 1 \
#           --python blender_check.py -- FIXTURE_DIR [--only-glb]
#
# Two Debian-specific workarounds (docs/ecosystem-notes, §6.5 and §7):
#   - io_scene_gltf2 3.4 calls numpy.bool, which numpy 1.24 removed: alias it.
#   - io_anim_bvh opens the file with mode 'rU', which Python 3.11 rejects:
#     strip the 'U' while importing.
import builtins
import json
import os
import sys

import bpy
import numpy
from mathutils import Vector

if "bool" not in vars(numpy):
    numpy.bool = numpy.bool_

TOLERANCE_M = 1e-4  # 0.1 mm
args = sys.argv[sys.argv.index("--") + 1:]
fixture_dir = args[0]
expected = json.load(open(os.path.join(fixture_dir, "expected.json")))


def to_blender(p, scale):
    # file axes (x, y, z) -> Blender (x, -z, y); `scale` converts file units to metres
    return Vector((p[0] * scale, -p[2] * scale, p[1] * scale))


def armature():
    arms = [o for o in bpy.data.objects if o.type == "ARMATURE"]
    return arms[0] if len(arms) == 1 else None


def import_file(path, kind):
    bpy.ops.wm.read_factory_settings(use_empty=True)
    bpy.context.scene.render.fps = 24
    if kind == "gltf":
        bpy.ops.import_scene.gltf(filepath=path)
    else:
        real_open = builtins.open
        builtins.open = lambda f, mode="r", *a, **k: real_open(f, mode.replace("U", ""), *a, **k)
        try:
            bpy.ops.import_anim.bvh(filepath=path, rotate_mode="NATIVE", axis_forward="-Z",
                                    axis_up="Y", global_scale=0.01)  # cm -> m
        finally:
            builtins.open = real_open


def nearest_distances(points, targets):
    # Largest distance from a target to its nearest point (sets of a few
    # hundred points: brute force is fine).
    a = numpy.array(points)
    worst = 0.0
    for t in targets:
        d = numpy.min(numpy.linalg.norm(a - numpy.array(t), axis=1))
        worst = max(worst, float(d))
    return worst


failures = 0
only_glb = "--only-glb" in args
for e in expected["files"]:
    name = e["file"]
    if only_glb and not (name.endswith(".glb") or e["kind"] == "bvh"):
        continue
    path = os.path.join(fixture_dir, name)
    import_file(path, e["kind"])
    problems = []
    arm = armature()
    scene = bpy.context.scene
    if arm is None and "vertices" not in e and e["kind"] == "gltf":
        # A glTF without a skin has no joints: Blender imports its nodes as
        # empties. Compare their world positions instead.
        worst = 0.0
        for k, t in enumerate(e["times"]):
            frame = t * 24.0
            scene.frame_set(int(round(frame)), subframe=frame - round(frame))
            for group in (e["bones"], e["tips"]):
                for node_name, positions in group.items():
                    o = bpy.data.objects.get(node_name)
                    if o is None:
                        problems.append(f"no object {node_name}")
                        continue
                    worst = max(worst, (o.matrix_world.translation - to_blender(positions[k], 1.0)).length)
        if worst > TOLERANCE_M:
            problems.append(f"nodes off by {worst * 1e3:.4f} mm")
        print(f"{name}: Blender {bpy.app.version_string}, {len(bpy.data.objects)} empties, "
              f"{len(e['times'])} time(s), worst node {worst * 1e3:.2e} mm  "
              + ("FAIL: " + "; ".join(problems) if problems else "ok"))
        failures += 1 if problems else 0
        continue
    if arm is None:
        print(f"{name}: FAIL: expected one armature")
        failures += 1
        continue
    scale = 1.0 if e["kind"] == "gltf" else 0.01  # BVH: centimetres in the file
    if len(arm.data.bones) != 17:  # the 16 bodies and the forearm
        problems.append(f"{len(arm.data.bones)} bones")
    mesh = next((o for o in bpy.data.objects if o.type == "MESH"), None)
    if "vertices" in e and mesh is None:
        problems.append("no mesh")
    actions = [(a.name, len(a.fcurves), tuple(a.frame_range)) for a in bpy.data.actions]
    worst_bone = worst_vertex = 0.0
    first_frame = 0 if e["kind"] == "gltf" else 1  # Blender's BVH import starts at frame 1
    for k, t in enumerate(e["times"]):
        frame = first_frame + t * 24.0
        whole = round(frame)
        scene.frame_set(int(whole), subframe=frame - whole)
        for bone_name, positions in e["bones"].items():
            pb = arm.pose.bones.get(bone_name)
            if pb is None:
                problems.append(f"no bone {bone_name}")
                continue
            head = arm.matrix_world @ pb.head
            worst_bone = max(worst_bone, (head - to_blender(positions[k], scale)).length)
        if e["kind"] == "bvh":
            for digit in ("thumb", "index", "middle", "ring", "pinky"):
                tail = arm.matrix_world @ arm.pose.bones[digit + "_distal"].tail
                tip = to_blender(e["tips"][digit + "_tip"][k], scale)
                worst_bone = max(worst_bone, (tail - tip).length)
        if mesh is not None and "vertices" in e:
            depsgraph = bpy.context.evaluated_depsgraph_get()
            evaluated = mesh.evaluated_get(depsgraph)
            points = [tuple(evaluated.matrix_world @ v.co) for v in evaluated.data.vertices]
            targets = [tuple(to_blender(p, scale)) for p in e["vertices"][k]]
            worst_vertex = max(worst_vertex, nearest_distances(points, targets))
    if worst_bone > TOLERANCE_M:
        problems.append(f"bones off by {worst_bone * 1e3:.4f} mm")
    if worst_vertex > TOLERANCE_M:
        problems.append(f"skinned vertices off by {worst_vertex * 1e3:.4f} mm")
    status = "FAIL: " + "; ".join(problems) if problems else "ok"
    print(f"{name}: Blender {bpy.app.version_string}, {len(arm.data.bones)} bones, actions {actions}, "
          f"{len(e['times'])} time(s), worst bone {worst_bone * 1e3:.2e} mm"
          + (f", worst vertex {worst_vertex * 1e3:.2e} mm" if mesh is not None and "vertices" in e else "")
          + f"  {status}")
    if problems:
        failures += 1

print(f"blender_check: {failures} file(s) failed")
sys.exit(1 if failures else 0)
