#!/usr/bin/env python3
"""Writes the seed corpora of the fuzz targets into fuzz/corpus/<target>/.

Every seed is small and valid (or nearly so, where a near miss reaches a checked path), made
here byte by byte so that it needs nothing but Python; the JPEG seeds need ImageMagick's
`convert` and are skipped without it. Run it from anywhere: python3 fuzz/make_seeds.py
"""
import base64
import json
import os
import random
import shutil
import struct
import subprocess
import tempfile
import zlib

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "corpus")


def put(target, name, data):
    d = os.path.join(ROOT, target)
    os.makedirs(d, exist_ok=True)
    if isinstance(data, str):
        data = data.encode()
    with open(os.path.join(d, name), "wb") as f:
        f.write(data)


# ----------------------------------------------------------------------------------------------
# PNG and JPEG


def png(w, h, pixel, color_type=6, bit_depth=8, interlace=0):
    channels = {0: 1, 2: 3, 4: 2, 6: 4}[color_type]
    def rows(xs, ys):
        return b"".join(b"\0" + bytes(pixel(x, y)[c] for x in xs for c in range(channels))
                        for y in ys)

    if interlace:  # Adam7: seven sub-images, each row with its filter byte
        passes = [(0, 0, 8, 8), (4, 0, 8, 8), (0, 4, 4, 8), (2, 0, 4, 4), (0, 2, 2, 4),
                  (1, 0, 2, 2), (0, 1, 1, 2)]
        raw = b""
        for x0, y0, dx, dy in passes:
            xs, ys = range(x0, w, dx), range(y0, h, dy)
            if len(xs) and len(ys):
                raw += rows(xs, ys)
    else:
        raw = rows(range(w), range(h))

    def chunk(kind, body):
        return struct.pack(">I", len(body)) + kind + body + struct.pack(">I", zlib.crc32(kind + body))

    ihdr = struct.pack(">IIBBBBB", w, h, bit_depth, color_type, 0, 0, interlace)
    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", ihdr) + chunk(b"IDAT", zlib.compress(raw)) +
            chunk(b"IEND", b""))


def gradient(x, y):
    return (x * 40 % 256, y * 40 % 256, 200, 255)


def jpegs():
    """JPEG seeds through ImageMagick, or none."""
    if not shutil.which("convert"):
        return {}
    out = {}
    with tempfile.TemporaryDirectory() as tmp:
        for name, args in {
            "baseline_8x8.jpg": ["-size", "8x8", "gradient:red-blue", "-quality", "80"],
            "progressive_9x5.jpg": ["-size", "9x5", "gradient:", "-interlace", "JPEG"],
            "gray_4x4.jpg": ["-size", "4x4", "xc:gray50", "-colorspace", "Gray"],
            "subsampled_16x3.jpg": ["-size", "16x3", "plasma:", "-sampling-factor", "4:2:0"],
        }.items():
            path = os.path.join(tmp, name)
            if subprocess.run(["convert", *args, "-strip", path]).returncode == 0:
                with open(path, "rb") as f:
                    out[name] = f.read()
    return out


def image_seeds():
    put("fuzz_image", "rgba_4x4.png", png(4, 4, gradient))
    put("fuzz_image", "rgb_3x5.png", png(3, 5, gradient, color_type=2))
    put("fuzz_image", "gray_7x1.png", png(7, 1, gradient, color_type=0))
    put("fuzz_image", "gray_alpha_2x2.png", png(2, 2, gradient, color_type=4))
    put("fuzz_image", "interlaced_9x9.png", png(9, 9, gradient, interlace=1))
    put("fuzz_image", "odd_mips_5x3.png", png(5, 3, gradient))
    for name, data in jpegs().items():
        put("fuzz_image", name, data)


# ----------------------------------------------------------------------------------------------
# glTF and GLB


def f32(*values):
    return struct.pack("<%df" % len(values), *values)


def u16(*values):
    return struct.pack("<%dH" % len(values), *values)


def u32(*values):
    return struct.pack("<%dI" % len(values), *values)


def pad4(b, fill=b"\0"):
    return b + fill * (-len(b) % 4)


def data_uri(b, mime="application/octet-stream"):
    return "data:%s;base64,%s" % (mime, base64.b64encode(b).decode())


def glb(doc, bin_chunk):
    j = pad4(json.dumps(doc, separators=(",", ":")).encode(), b" ")
    body = struct.pack("<II", len(j), 0x4E4F534A) + j
    if bin_chunk is not None:
        b = pad4(bin_chunk)
        body += struct.pack("<II", len(b), 0x004E4942) + b
    return struct.pack("<III", 0x46546C67, 2, 12 + len(body)) + body


def triangle_doc(buffer_uri, extra_accessors=(), with_indices=True, mode=4):
    """One triangle: positions at byte 0 (36 bytes), u16 indices at byte 36 (6 bytes)."""
    prim = {"attributes": {"POSITION": 0}, "mode": mode}
    if with_indices:
        prim["indices"] = 1
    doc = {
        "asset": {"version": "2.0"},
        "scene": 0,
        "scenes": [{"nodes": [0]}],
        "nodes": [{"mesh": 0}],
        "meshes": [{"primitives": [prim]}],
        "buffers": [{"byteLength": 42}],
        "bufferViews": [
            {"buffer": 0, "byteOffset": 0, "byteLength": 36, "target": 34962},
            {"buffer": 0, "byteOffset": 36, "byteLength": 6, "target": 34963},
        ],
        "accessors": [
            {"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3",
             "min": [0, 0, 0], "max": [1, 1, 0]},
            {"bufferView": 1, "componentType": 5123, "count": 3, "type": "SCALAR"},
        ],
    }
    if buffer_uri is not None:
        doc["buffers"][0]["uri"] = buffer_uri
    doc["accessors"] += list(extra_accessors)
    return doc


TRIANGLE_BIN = f32(0, 0, 0, 1, 0, 0, 0, 1, 0) + u16(0, 1, 2)


def textured_quad_bin():
    b = f32(-1, -1, 0, 1, -1, 0, 1, 1, 0, -1, 1, 0)        # 0: positions, 48
    b += f32(0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1)           # 48: normals, 48
    b += f32(0, 1, 1, 1, 1, 0, 0, 0)                       # 96: uvs, 32
    b += struct.pack("<16B", 255, 0, 0, 255, 0, 255, 0, 255, 0, 0, 255, 255, 255, 255, 255, 255)
    b += u32(0, 1, 2, 0, 2, 3)                             # 144: u32 indices, 24
    return b                                               # 168 bytes


def textured_quad_doc(bin_uri, image):
    return {
        "asset": {"version": "2.0"},
        "scenes": [{"nodes": [0]}],
        "nodes": [{"children": [1], "translation": [0, 0, -3], "rotation": [0, 0, 0, 1],
                   "scale": [1, 1, 1]},
                  {"mesh": 0, "matrix": [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1]},
                  {"camera": 0, "translation": [0, 0, 2]}],
        "cameras": [{"type": "perspective",
                     "perspective": {"yfov": 0.8, "znear": 0.1, "zfar": 100, "aspectRatio": 1.5}}],
        "meshes": [{"primitives": [{
            "attributes": {"POSITION": 0, "NORMAL": 1, "TEXCOORD_0": 2, "COLOR_0": 3},
            "indices": 4, "material": 0}]}],
        "materials": [{"pbrMetallicRoughness": {"baseColorFactor": [1, 0.8, 0.6, 1],
                                                "baseColorTexture": {"index": 0}},
                       "doubleSided": True}],
        "textures": [{"source": 0, "sampler": 0}],
        "samplers": [{"wrapS": 33071, "wrapT": 33648, "magFilter": 9729, "minFilter": 9987}],
        "images": [image],
        "buffers": [{"byteLength": 168, **({"uri": bin_uri} if bin_uri else {})}],
        "bufferViews": [
            {"buffer": 0, "byteOffset": 0, "byteLength": 48},
            {"buffer": 0, "byteOffset": 48, "byteLength": 48},
            {"buffer": 0, "byteOffset": 96, "byteLength": 32},
            {"buffer": 0, "byteOffset": 128, "byteLength": 16},
            {"buffer": 0, "byteOffset": 144, "byteLength": 24},
        ],
        "accessors": [
            {"bufferView": 0, "componentType": 5126, "count": 4, "type": "VEC3",
             "min": [-1, -1, 0], "max": [1, 1, 0]},
            {"bufferView": 1, "componentType": 5126, "count": 4, "type": "VEC3"},
            {"bufferView": 2, "componentType": 5126, "count": 4, "type": "VEC2"},
            {"bufferView": 3, "componentType": 5121, "normalized": True, "count": 4, "type": "VEC4"},
            {"bufferView": 4, "componentType": 5125, "count": 6, "type": "SCALAR"},
        ],
    }


def gltf_seeds():
    dump = lambda d: json.dumps(d, indent=1)
    put("fuzz_gltf", "triangle_data_uri.gltf", dump(triangle_doc(data_uri(TRIANGLE_BIN))))
    doc = triangle_doc("buf.bin")
    doc["buffers"][0]["byteLength"] = 44  # fuzz_gltf's buf.bin: the triangle and one pad index
    put("fuzz_gltf", "triangle_external_bin.gltf", dump(doc))
    put("fuzz_gltf", "triangle.glb", glb(triangle_doc(None), TRIANGLE_BIN))
    put("fuzz_gltf", "strip_no_indices.glb", glb(triangle_doc(None, with_indices=False, mode=5),
                                                 TRIANGLE_BIN))
    put("fuzz_gltf", "fan.gltf", dump(triangle_doc(data_uri(TRIANGLE_BIN), mode=6)))
    tex = png(4, 4, gradient)
    put("fuzz_gltf", "textured_quad.gltf",
        dump(textured_quad_doc(data_uri(textured_quad_bin()),
                               {"uri": data_uri(tex, "image/png"), "name": "grad"})))
    put("fuzz_gltf", "textured_quad_external_png.gltf",
        dump(textured_quad_doc(data_uri(textured_quad_bin()), {"uri": "tex.png"})))
    # The image in a bufferView of the BIN chunk, after the geometry.
    doc = textured_quad_doc(None, {"bufferView": 5, "mimeType": "image/png"})
    bin_chunk = textured_quad_bin() + pad4(tex)
    doc["buffers"][0]["byteLength"] = len(bin_chunk)
    doc["bufferViews"].append({"buffer": 0, "byteOffset": 168, "byteLength": len(tex)})
    put("fuzz_gltf", "textured_quad_image_in_bin.glb", glb(doc, bin_chunk))
    # Sparse accessor: vertex 1 moved by a sparse substitution.
    doc = triangle_doc(None)
    sparse_bin = TRIANGLE_BIN + b"\0\0" + u16(1) + b"\0\0" + f32(2, 0, 0)
    doc["buffers"][0]["byteLength"] = len(sparse_bin)
    doc["bufferViews"] += [{"buffer": 0, "byteOffset": 44, "byteLength": 2},
                           {"buffer": 0, "byteOffset": 48, "byteLength": 12}]
    doc["accessors"][0]["sparse"] = {"count": 1, "indices": {"bufferView": 2, "componentType": 5123},
                                     "values": {"bufferView": 3}}
    put("fuzz_gltf", "sparse.glb", glb(doc, sparse_bin))
    # Interleaved positions with a byteStride, u8 indices.
    inter = f32(0, 0, 0, 9, 1, 0, 0, 9, 0, 1, 0, 9) + bytes([0, 1, 2, 0])
    doc = triangle_doc(None)
    doc["buffers"][0]["byteLength"] = len(inter)
    doc["bufferViews"] = [{"buffer": 0, "byteOffset": 0, "byteLength": 48, "byteStride": 16},
                          {"buffer": 0, "byteOffset": 48, "byteLength": 3}]
    doc["accessors"][1]["componentType"] = 5121
    put("fuzz_gltf", "strided_u8_indices.glb", glb(doc, inter))
    # A node hierarchy with two instances of one mesh and an unused mesh.
    doc = triangle_doc(data_uri(TRIANGLE_BIN))
    doc["nodes"] = [{"children": [1, 2]}, {"mesh": 0, "scale": [2, 2, 2]},
                    {"mesh": 0, "translation": [3, 0, 0]}]
    doc["meshes"].append({"primitives": [{"attributes": {"POSITION": 0}, "mode": 1}]})
    put("fuzz_gltf", "hierarchy.gltf", dump(doc))
    # Contract v2's alpha modes and KHR_texture_transform: the quad cut out (MASK) with its
    # texture transformed, and again blended (BLEND) in front of it.
    doc = textured_quad_doc(data_uri(textured_quad_bin()),
                            {"uri": data_uri(tex, "image/png"), "name": "grad"})
    doc["extensionsUsed"] = ["KHR_texture_transform"]
    doc["materials"][0]["alphaMode"] = "MASK"
    doc["materials"][0]["alphaCutoff"] = 0.3
    doc["materials"][0]["pbrMetallicRoughness"]["baseColorTexture"]["extensions"] = {
        "KHR_texture_transform": {"offset": [0.25, -0.5], "rotation": 0.7, "scale": [2, 0.5]}}
    doc["materials"].append({"alphaMode": "BLEND",
                             "pbrMetallicRoughness": {"baseColorFactor": [0.2, 0.4, 1, 0.5]}})
    doc["meshes"][0]["primitives"].append(dict(doc["meshes"][0]["primitives"][0], material=1))
    put("fuzz_gltf", "alpha_modes_texture_transform.gltf", dump(doc))


# ----------------------------------------------------------------------------------------------
# OBJ and MTL (fuzz_obj splits its input at "\n#MTL\n": OBJ before, m.mtl after)

CUBE_OBJ = """# a cube with uvs and normals
mtllib m.mtl
v -1 -1 -1
v 1 -1 -1
v 1 1 -1
v -1 1 -1
v -1 -1 1
v 1 -1 1
v 1 1 1
v -1 1 1
vt 0 0
vt 1 0
vt 1 1
vt 0 1
vn 0 0 1
vn 0 0 -1
usemtl red
f 5/1/1 6/2/1 7/3/1 8/4/1
f 1/1/2 4/4/2 3/3/2 2/2/2
usemtl textured
f 1/1 2/2 6/3 5/4
f 4 8 7 3
usemtl unknown
f -8 -7 -3
"""

CUBE_MTL = """newmtl red
Kd 1 0 0
newmtl textured
map_Kd tex.png
newmtl blue
Kd 0 0 1
"""


def obj_seeds():
    put("fuzz_obj", "cube_with_mtl.obj", CUBE_OBJ + "\n#MTL\n" + CUBE_MTL)
    put("fuzz_obj", "cube_missing_mtl.obj", CUBE_OBJ)
    put("fuzz_obj", "triangle.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")
    put("fuzz_obj", "no_final_newline.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3")
    put("fuzz_obj", "polygon_relative.obj",
        "o poly\ng g1\ns 1\nv 0 0 0\nv 1 0 0\nv 1.5 1 0\nv 0.5 2 0\nv -0.5 1 0\n"
        "vn 0 0 1\nf -5//1 -4//1 -3//1 -2//1 -1//1\nl 1 2\np 3\n")
    put("fuzz_obj", "crlf_backslash_texture.obj",
        "mtllib m.mtl\r\nv 0 0 0\r\nv 1 0 0\r\nv 0 1 0\r\nvt 0 0\r\nvt 1 0\r\nvt 0 1\r\n"
        "usemtl t\r\nf 1/1 2/2 3/3\r\n\n#MTL\nnewmtl t\r\nKd 0.5 0.5 0.5\r\nmap_Kd .\\tex.png\r\n")
    put("fuzz_obj", "numbers.obj",
        "v 1e3 -2.5E-2 +3\nv .5 -.5 0\nv 0x10 1 0\nvt 0.5\nf 1/1 2/1 3/1\n")


# ----------------------------------------------------------------------------------------------
# Pipeline: any bytes decode to a case (fuzz_pipeline.cpp says how); a few random ones of the
# sizes that matter.


def pipeline_seeds():
    rng = random.Random(6)
    for n in (16, 64, 200, 600, 1500):
        put("fuzz_pipeline", "random_%d" % n, bytes(rng.randrange(256) for _ in range(n)))
    put("fuzz_pipeline", "zeros_64", bytes(64))
    put("fuzz_pipeline", "ones_256", b"\xff" * 256)


# ----------------------------------------------------------------------------------------------
# Deflate: four header bytes (row length - 1, little-endian; two cuts out of 255), then data:
# rows as the PNG writer filters them, runs, repeats far apart, noise.


def deflate_seeds():
    rng = random.Random(7)

    def header(line, cut1, cut2):
        return bytes([(line - 1) & 255, (line - 1) >> 8, cut1, cut2])

    rows = bytearray()
    for y in range(12):
        rows.append(1 + y % 2)
        for x in range(40):
            pixel = bytes(rng.randrange(4) for _ in range(4)) if rng.random() < 0.5 else rows[-4:]
            rows += pixel if len(pixel) == 4 else bytes(4)
    put("fuzz_deflate", "png_rows_161", header(161, 85, 170) + bytes(rows))
    put("fuzz_deflate", "zeros_3000", header(7681, 100, 200) + bytes(3000))
    block = bytes(rng.randrange(256) for _ in range(300))
    put("fuzz_deflate", "repeats_far", header(301, 128, 255) + block + bytes(500) + block * 3)
    put("fuzz_deflate", "noise_700", header(13, 0, 128) + bytes(rng.randrange(256) for _ in range(700)))
    put("fuzz_deflate", "tiny", header(1, 255, 0) + b"ab")


if __name__ == "__main__":
    deflate_seeds()
    image_seeds()
    gltf_seeds()
    obj_seeds()
    pipeline_seeds()
    total = sum(os.path.getsize(os.path.join(d, f)) for d, _, fs in os.walk(ROOT) for f in fs)
    print("seeds in %s: %d bytes" % (ROOT, total))
