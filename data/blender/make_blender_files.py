"""Writes the Blender exports of data/blender/ with Blender itself (bpy 4.2
from PyPI: pip install bpy==4.2.0, Python 3.11), as a user would make them:
Blender's glTF exporter at its defaults but for what each file says.

    python make_blender_files.py [OUT_DIR]

- default_cube.glb: Blender's startup scene (a cube, a light, a camera)
  exported with the exporter's defaults, which leave the light and the camera
  out: a file with neither, as most exports are.
- glass_monkey.glb: a smooth-shaded Suzanne of glass (Principled
  BSDF: transmission 1, roughness 0, IOR 1.45) over a grey plane, with its sun
  and camera exported (KHR_lights_punctual in Blender's standard units). No
  KHR_materials_volume: Blender writes one only for a thickness, so the glass
  is a thin sheet, as glTF says (and frustra warns).
- painted_plane.gltf (+ .bin, .png): a plane with an image texture on its base
  colour and an emission of strength 2 (KHR_materials_emissive_strength),
  exported as separate files.
"""
import math
import os
import sys

import bpy


def reset():
    bpy.ops.wm.read_factory_settings(use_empty=True)


def export(path, **options):
    bpy.ops.export_scene.gltf(filepath=path, **options)


def principled(name):
    mat = bpy.data.materials.new(name)
    mat.use_nodes = True
    return mat, mat.node_tree.nodes["Principled BSDF"]


def default_cube(out):
    bpy.ops.wm.read_factory_settings(use_empty=False)
    export(os.path.join(out, "default_cube.glb"), export_format="GLB")


def glass_monkey(out):
    reset()
    bpy.ops.mesh.primitive_monkey_add(location=(0, 0, 1))
    monkey = bpy.context.active_object
    bpy.ops.object.shade_smooth()
    glass, bsdf = principled("glass")
    bsdf.inputs["Transmission Weight"].default_value = 1.0
    bsdf.inputs["Roughness"].default_value = 0.0
    bsdf.inputs["IOR"].default_value = 1.45
    monkey.data.materials.append(glass)
    bpy.ops.mesh.primitive_plane_add(size=8)
    grey, bsdf = principled("floor")
    bsdf.inputs["Base Color"].default_value = (0.6, 0.6, 0.6, 1)
    bpy.context.active_object.data.materials.append(grey)
    sun = bpy.data.objects.new("sun", bpy.data.lights.new("sun", "SUN"))
    sun.data.energy = 3.0
    sun.rotation_euler = (math.radians(30), 0, math.radians(20))
    bpy.context.scene.collection.objects.link(sun)
    camera = bpy.data.objects.new("camera", bpy.data.cameras.new("camera"))
    camera.location = (0, -6, 3)
    camera.rotation_euler = (math.radians(70), 0, 0)
    bpy.context.scene.collection.objects.link(camera)
    bpy.context.scene.camera = camera
    export(os.path.join(out, "glass_monkey.glb"), export_format="GLB", export_apply=True, export_lights=True,
           export_cameras=True)


def painted_plane(out):
    reset()
    bpy.ops.mesh.primitive_plane_add(size=2)
    plane = bpy.context.active_object
    image = bpy.data.images.new("painted", 16, 16)
    pixels = []
    for j in range(16):
        for i in range(16):
            on = (i // 4 + j // 4) % 2
            pixels += [0.9, 0.2, 0.1, 1.0] if on else [0.1, 0.3, 0.9, 1.0]
    image.pixels = pixels
    image.filepath_raw = os.path.join(out, "painted_plane.png")
    image.file_format = "PNG"
    image.save()
    mat, bsdf = principled("painted")
    texture = mat.node_tree.nodes.new("ShaderNodeTexImage")
    texture.image = image
    mat.node_tree.links.new(texture.outputs["Color"], bsdf.inputs["Base Color"])
    bsdf.inputs["Emission Color"].default_value = (1.0, 0.8, 0.2, 1)
    bsdf.inputs["Emission Strength"].default_value = 2.0
    plane.data.materials.append(mat)
    export(os.path.join(out, "painted_plane.gltf"), export_format="GLTF_SEPARATE")


def main():
    out = os.path.abspath(sys.argv[1] if len(sys.argv) > 1 else os.path.dirname(os.path.abspath(__file__)))
    os.makedirs(out, exist_ok=True)
    default_cube(out)
    glass_monkey(out)
    painted_plane(out)


if __name__ == "__main__":
    main()
    # bpy 4.2 from PyPI can crash in its own teardown at interpreter exit,
    # after the files are written: leave without it.
    sys.stdout.flush()
    os._exit(0)
