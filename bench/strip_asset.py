#!/usr/bin/env python3
"""Copies a glTF asset with its textures stripped, for a test suite that must
stay small: every "...Texture" reference dropped (factors stay), and images,
textures and samplers with them.

    strip_asset.py IN.gltf|IN.glb OUT.gltf [--smooth-glass]

Buffers stay where they are: OUT refers to them by path relative to itself (a
.glb's binary chunk is written beside OUT as OUT.bin). Assets keep glass's
roughness in the metallicRoughnessTexture with its factor at 1; stripped, the
glass would be rough, so --smooth-glass sets transmissive materials'
roughness to 0. Lights, a camera and a floor are not added: frustra-render
adds what a file lacks (README, "Bringing your own glTF").
"""
import argparse
import json
import os
import struct
import sys


def fail(msg):
    sys.exit(f"strip_asset: {msg}")


def read_asset(path):
    """The JSON and, for a .glb, its binary chunk."""
    with open(path, "rb") as f:
        data = f.read()
    if data[:4] != b"glTF":
        return json.loads(data), None
    _, _, length = struct.unpack_from("<III", data, 0)
    offset, doc, binary = 12, None, None
    while offset < length:
        chunk_length, chunk_type = struct.unpack_from("<II", data, offset)
        body = data[offset + 8: offset + 8 + chunk_length]
        if chunk_type == 0x4E4F534A:
            doc = json.loads(body)
        elif chunk_type == 0x004E4942:
            binary = body
        offset += 8 + chunk_length
    if doc is None:
        fail(f"{path}: no JSON chunk")
    return doc, binary


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("input")
    ap.add_argument("output")
    ap.add_argument("--smooth-glass", action="store_true",
                    help="transmissive materials get roughness 0 (assets keep glass's roughness in the texture "
                         "stripped, its factor left at 1)")
    args = ap.parse_args()

    doc, binary = read_asset(args.input)
    in_dir = os.path.dirname(os.path.abspath(args.input))
    out_dir = os.path.dirname(os.path.abspath(args.output))
    for i, buf in enumerate(doc.get("buffers", [])):
        if "uri" in buf and not buf["uri"].startswith("data:"):
            buf["uri"] = os.path.relpath(os.path.join(in_dir, buf["uri"]), out_dir)
        elif "uri" not in buf:
            if binary is None:
                fail(f"buffers[{i}] has no uri and the file no binary chunk")
            bin_path = os.path.splitext(args.output)[0] + ".bin"
            with open(bin_path, "wb") as f:
                f.write(binary)
            buf["uri"] = os.path.basename(bin_path)
    for key in ("images", "textures", "samplers"):
        doc.pop(key, None)

    def strip(obj):  # every "...Texture" reference, wherever an extension put it
        if isinstance(obj, dict):
            for k in [k for k in obj if k.endswith("Texture")]:
                del obj[k]
            for v in obj.values():
                strip(v)
    for m in doc.get("materials", []):
        strip(m)
        if args.smooth_glass and "KHR_materials_transmission" in m.get("extensions", {}):
            m.setdefault("pbrMetallicRoughness", {})["roughnessFactor"] = 0.0
    for key in ("extensionsUsed", "extensionsRequired"):
        kept = [e for e in doc.get(key, []) if e != "KHR_texture_transform"]
        if kept:
            doc[key] = kept
        else:
            doc.pop(key, None)

    with open(args.output, "w") as f:
        json.dump(doc, f)


if __name__ == "__main__":
    main()
