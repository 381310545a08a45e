#!/usr/bin/env python3
"""Writes cornell-box.gltf: scenes/cornell-box.json as glTF 2.0 (one buffer as a data: URI).

The walls, blocks and light are one mesh with a primitive per material; the camera is a node
rotated half a turn about y (glTF cameras look down -z). Diffuse materials are KHR_materials_specular
with specularFactor 0 (neumann's Lambert), the light emits (17, 12, 4) as emissiveFactor times
KHR_materials_emissive_strength. Run it again after changing the geometry: python3 make_cornell_box.py
"""
import base64, json, struct

quads = {  # material -> quads, vertices in the JSON file's order (counter-clockwise seen from the front)
    "white": [
        [[552.8, 0, 0], [0, 0, 0], [0, 0, 559.2], [549.6, 0, 559.2]],
        [[556, 548.8, 0], [556, 548.8, 559.2], [0, 548.8, 559.2], [0, 548.8, 0]],
        [[549.6, 0, 559.2], [0, 0, 559.2], [0, 548.8, 559.2], [556, 548.8, 559.2]],
        [[130, 165, 65], [82, 165, 225], [240, 165, 272], [290, 165, 114]],
        [[290, 0, 114], [290, 165, 114], [240, 165, 272], [240, 0, 272]],
        [[130, 0, 65], [130, 165, 65], [290, 165, 114], [290, 0, 114]],
        [[82, 0, 225], [82, 165, 225], [130, 165, 65], [130, 0, 65]],
        [[240, 0, 272], [240, 165, 272], [82, 165, 225], [82, 0, 225]],
        [[423, 330, 247], [265, 330, 296], [314, 330, 456], [472, 330, 406]],
        [[423, 0, 247], [423, 330, 247], [472, 330, 406], [472, 0, 406]],
        [[472, 0, 406], [472, 330, 406], [314, 330, 456], [314, 0, 456]],
        [[314, 0, 456], [314, 330, 456], [265, 330, 296], [265, 0, 296]],
        [[265, 0, 296], [265, 330, 296], [423, 330, 247], [423, 0, 247]],
    ],
    "green": [[[0, 0, 559.2], [0, 0, 0], [0, 548.8, 0], [0, 548.8, 559.2]]],
    "red": [[[552.8, 0, 0], [549.6, 0, 559.2], [556, 548.8, 559.2], [556, 548.8, 0]]],
    "light": [[[343, 548.7, 227], [343, 548.7, 332], [213, 548.7, 332], [213, 548.7, 227]]],
}
colors = {"white": [0.73, 0.73, 0.73], "red": [0.63, 0.065, 0.05], "green": [0.14, 0.45, 0.091], "light": [0.78, 0.78, 0.78]}

blob = bytearray()
views, accessors, primitives, materials = [], [], [], []
for mi, (name, qs) in enumerate(quads.items()):
    pos = [c for q in qs for v in q for c in v]
    idx = [i for k in range(len(qs)) for i in (4 * k, 4 * k + 1, 4 * k + 2, 4 * k, 4 * k + 2, 4 * k + 3)]
    for data, fmt, target in ((pos, "f", 34962), (idx, "H", 34963)):
        while len(blob) % 4: blob.append(0)
        views.append({"buffer": 0, "byteOffset": len(blob), "byteLength": len(data) * struct.calcsize(fmt), "target": target})
        blob += struct.pack("<%d%s" % (len(data), fmt), *data)
    xs, ys, zs = pos[0::3], pos[1::3], pos[2::3]
    accessors.append({"bufferView": len(views) - 2, "componentType": 5126, "count": len(pos) // 3, "type": "VEC3",
                      "min": [min(xs), min(ys), min(zs)], "max": [max(xs), max(ys), max(zs)]})
    accessors.append({"bufferView": len(views) - 1, "componentType": 5123, "count": len(idx), "type": "SCALAR"})
    primitives.append({"attributes": {"POSITION": len(accessors) - 2}, "indices": len(accessors) - 1, "material": mi})
    m = {"name": name, "pbrMetallicRoughness": {"baseColorFactor": colors[name] + [1], "metallicFactor": 0, "roughnessFactor": 1},
         "extensions": {"KHR_materials_specular": {"specularFactor": 0}}}
    if name == "light":
        m["emissiveFactor"] = [1, 12 / 17, 4 / 17]
        m["extensions"]["KHR_materials_emissive_strength"] = {"emissiveStrength": 17}
    materials.append(m)

gltf = {
    "asset": {"version": "2.0", "generator": "neumann tests/data/gltf/make_cornell_box.py"},
    "extensionsUsed": ["KHR_materials_specular", "KHR_materials_emissive_strength"],
    "scene": 0,
    "scenes": [{"nodes": [0, 1]}],
    "nodes": [{"name": "box", "mesh": 0},
              {"name": "camera", "camera": 0, "translation": [278, 273, -800], "rotation": [0, 1, 0, 0]}],
    "cameras": [{"type": "perspective", "perspective": {"yfov": 0.6859143960, "aspectRatio": 1, "znear": 1}}],
    "meshes": [{"name": "cornell-box", "primitives": primitives}],
    "materials": materials,
    "accessors": accessors,
    "bufferViews": views,
    "buffers": [{"byteLength": len(blob), "uri": "data:application/octet-stream;base64," + base64.b64encode(bytes(blob)).decode()}],
}
with open("cornell-box.gltf", "w") as f:
    json.dump(gltf, f, indent=1)
    f.write("\n")
