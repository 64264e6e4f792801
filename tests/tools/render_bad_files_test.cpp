// tessera-render on malformed scene files, as a user runs it: each broken file gives exit
// status 1, exactly one line on stderr that names the file and the problem, nothing on stdout,
// and no output image (an existing one is left as it was). Files that are merely extreme (a
// face of a million vertices, a 10 MB line, no final newline) render. The files are made here,
// byte by byte; the suite also runs these under ASan and UBSan.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include "cli_support.h"
#include "scene/gltf_writer.h"

namespace {

namespace fs = std::filesystem;
using namespace tessera::scene::gltf_test;

struct RenderRun {
    int status;
    std::string out, err;
};

std::string read_file_text(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), {}};
}

std::vector<std::string> non_empty_lines(const std::string& text) {
    std::vector<std::string> lines;
    size_t start = 0;
    while (start < text.size()) {
        size_t end = text.find('\n', start);
        if (end == std::string::npos) end = text.size();
        const std::string line = text.substr(start, end - start);
        if (line.find_first_not_of(" \t\r") != std::string::npos) lines.push_back(line);
        start = end + 1;
    }
    return lines;
}

RenderRun render(const fs::path& scene, const fs::path& png, const std::string& extra = "") {
    const fs::path err = fs::path(png).replace_extension(".stderr");
    const cli_test::CommandResult r = cli_test::run_command(
        std::string(TESSERA_RENDER_PATH) + " '" + scene.string() + "' --size 40x30 --threads 2 " +
        "--shadow-map 0 --out '" + png.string() + "' " + extra + " 2>'" + err.string() + "'");
    return {r.status, r.output, read_file_text(err)};
}

// A file the command must refuse. Every other run finds an older image at the output path,
// which must survive byte for byte; the others must not create one.
void expect_refused(const fs::path& scene, const std::string& phrase, bool existing_output) {
    SCOPED_TRACE(scene.filename().string());
    const fs::path png = fs::path(scene).replace_extension(".png.out");
    const std::string sentinel = "an older image that must be left alone";
    fs::remove(png);
    if (existing_output) write_text(png, sentinel);
    const RenderRun r = render(scene, png);
    EXPECT_EQ(r.status, 1) << r.err;
    EXPECT_EQ(r.out, "");
    const std::vector<std::string> lines = non_empty_lines(r.err);
    ASSERT_EQ(lines.size(), 1u) << r.err;
    EXPECT_EQ(lines[0].rfind("tessera-render: ", 0), 0u) << lines[0];
    EXPECT_NE(lines[0].find(scene.filename().string()), std::string::npos) << lines[0];
    EXPECT_NE(lines[0].find(phrase), std::string::npos)
        << "wanted '" << phrase << "' in " << lines[0];
    EXPECT_LT(lines[0].size(), 1000u) << "a message line of " << lines[0].size() << " bytes";
    if (existing_output) {
        EXPECT_EQ(read_file_text(png), sentinel);
    } else {
        EXPECT_FALSE(fs::exists(png));
    }
}

struct BadFile {
    std::string name;
    std::string phrase;  // what the message must say about the problem
};

void expect_all_refused(const fs::path& dir, const std::vector<BadFile>& files) {
    bool existing = false;
    for (const BadFile& f : files) {
        expect_refused(dir / f.name, f.phrase, existing);
        existing = !existing;
    }
}

// A file the command must render: exit 0, the image written, and the geometry in it.
void expect_renders(const fs::path& scene) {
    SCOPED_TRACE(scene.filename().string());
    const fs::path png = fs::path(scene).replace_extension(".png");
    fs::remove(png);
    const RenderRun r = render(scene, png, "--background 0,0,0 --shading unlit");
    ASSERT_EQ(r.status, 0) << r.err;
    const tessera::ColorImage image = cli_test::load_png(png);
    ASSERT_EQ(image.width(), 40);
    ASSERT_EQ(image.height(), 30);
    int lit = 0;
    for (const tessera::Rgba8& p : image.pixels()) lit += p.r > 0 || p.g > 0 || p.b > 0;
    EXPECT_GT(lit, 0) << "nothing drawn";
}

// ---- glTF -------------------------------------------------------------------------------

// One triangle: POSITION (3 x VEC3 float, 36 bytes), then u16 indices (6 bytes, padded to 8).
std::vector<uint8_t> triangle_bin(float x1 = 1.0f) {
    Bin bin;
    bin.floats({0, 0, 0, x1, 0, 0, 0, 1, 0});
    bin.u16s({0, 1, 2});
    bin.align4();
    return bin.bytes;
}

// @BUFFER@ is the buffer's "uri" member (with its comma) or nothing for a GLB's BIN chunk.
const char* kTriangleJson = R"({"asset": {"version": "2.0"},
  "buffers": [{@BUFFER@"byteLength": 44}],
  "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 36@STRIDE@},
                  {"buffer": 0, "byteOffset": 36, "byteLength": 6}],
  "accessors": [
    {"bufferView": 0, "componentType": 5126, "count": @COUNT@, "type": "VEC3"},
    {"bufferView": 1, "componentType": 5123, "count": 3, "type": "SCALAR"}],
  "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1@MATERIAL@}]}],
  "nodes": [@NODES@],
  "scenes": [{"nodes": [0]}]@EXTRA@})";

struct Triangle {
    std::string buffer = R"("uri": "triangle.bin", )";
    std::string stride, count = "3", material, nodes = R"({"mesh": 0})", extra;

    std::string json() const {
        std::string j = substitute(kTriangleJson, "BUFFER", buffer);
        j = substitute(j, "STRIDE", stride);
        j = substitute(j, "COUNT", count);
        j = substitute(j, "MATERIAL", material);
        j = substitute(j, "NODES", nodes);
        return substitute(j, "EXTRA", extra);
    }
};

// A textured variant: the triangle with a material whose base colour image is `image_uri`.
Triangle textured(const std::string& image_uri) {
    Triangle t;
    t.material = R"(, "material": 0)";
    t.extra = R"(, "materials": [{"pbrMetallicRoughness": {"baseColorTexture": {"index": 0}}}],
  "textures": [{"source": 0}], "images": [{"uri": ")" +
              image_uri + R"("}])";
    return t;
}

std::vector<uint8_t> bytes_of(const std::string& s) { return {s.begin(), s.end()}; }

// `text` with its first `from` replaced by `to` (which must be there).
std::string replaced(std::string text, const std::string& from, const std::string& to) {
    const size_t at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    if (at != std::string::npos) text.replace(at, from.size(), to);
    return text;
}

std::vector<uint8_t> glb_of(const Triangle& t) { return make_glb(t.json(), triangle_bin()); }

TEST(RenderBadFiles, TheValidTriangleRenders) {
    const fs::path dir = scratch_dir();
    write_bytes(dir / "triangle.bin", triangle_bin());
    write_text(dir / "triangle.gltf", Triangle{}.json());
    expect_renders(dir / "triangle.gltf");
    Triangle embedded;
    embedded.buffer.clear();
    write_bytes(dir / "triangle.glb", glb_of(embedded));
    expect_renders(dir / "triangle.glb");
}

// Node scales of 1e30 and 1e-30 draw the triangle; one of 3e38 puts the automatic camera beyond
// float, which the message says (it used to blame the up direction and name no file).
TEST(RenderBadFiles, ExtremeNodeScales) {
    const fs::path dir = scratch_dir();
    write_bytes(dir / "triangle.bin", triangle_bin());
    for (const char* scale : {"1e30", "1e-30"}) {
        Triangle t;
        t.nodes =
            std::string(R"({"mesh": 0, "scale": [)") + scale + ", " + scale + ", " + scale + "]}";
        const fs::path scene = dir / (std::string("scaled_") + scale + ".gltf");
        write_text(scene, t.json());
        expect_renders(scene);
    }
    Triangle huge;
    huge.nodes = R"({"mesh": 0, "scale": [3e38, 3e38, 3e38]})";
    write_text(dir / "scaled_3e38.gltf", huge.json());
    expect_all_refused(dir, {{"scaled_3e38.gltf", "too large to frame"}});
}

// An eye so far away that the scene is thinner than float's spacing there: the clip planes are
// rounded apart, and the picture is what exists there (the triangle is far below a pixel).
TEST(RenderBadFiles, FarEyeRendersWhatItSees) {
    const fs::path dir = scratch_dir();
    write_bytes(dir / "triangle.bin", triangle_bin());
    write_text(dir / "triangle.gltf", Triangle{}.json());
    const fs::path png = dir / "far_eye.png";
    const RenderRun r = render(dir / "triangle.gltf", png, "--eye 1e20,0,0 --background 0,0,0");
    ASSERT_EQ(r.status, 0) << r.err;
    const tessera::ColorImage image = cli_test::load_png(png);
    for (const tessera::Rgba8& p : image.pixels()) ASSERT_TRUE(p.r == 0 && p.g == 0 && p.b == 0);
}

TEST(RenderBadFiles, TruncatedGlb) {
    const fs::path dir = scratch_dir();
    Triangle t;
    t.buffer.clear();
    const std::vector<uint8_t> glb = glb_of(t);
    const size_t json_length = glb[12] | size_t(glb[13]) << 8;
    const size_t bin_header = 20 + json_length;
    struct Cut {
        const char* name;
        size_t keep;
        // What the message says when the header's total length is patched to the cut size
        // (a file cut and "repaired"), so that the chunk checks are reached.
        const char* patched_phrase;
    };
    const Cut cuts[] = {
        {"cut_in_header", 7, nullptr},
        {"cut_after_header", 12, "JSON chunk"},
        {"cut_in_json_chunk_header", 16, "JSON chunk"},
        {"cut_in_json", 20 + json_length / 2, "JSON chunk"},
        {"cut_after_json", bin_header, "BIN chunk"},
        {"cut_in_bin_chunk_header", bin_header + 5, "BIN chunk"},
        {"cut_in_bin", bin_header + 8 + 20, "BIN chunk"},
        {"cut_one_byte_short", glb.size() - 1, "BIN chunk"},
    };
    std::vector<BadFile> files;
    for (const Cut& c : cuts) {
        std::vector<uint8_t> cut(glb.begin(), glb.begin() + long(c.keep));
        write_bytes(dir / (std::string(c.name) + ".glb"), cut);
        files.push_back({std::string(c.name) + ".glb", "truncated"});
        if (!c.patched_phrase) continue;
        for (int i = 0; i < 4; ++i) cut[8 + size_t(i)] = uint8_t(c.keep >> (8 * i));
        write_bytes(dir / (std::string(c.name) + "_patched.glb"), cut);
        files.push_back({std::string(c.name) + "_patched.glb", c.patched_phrase});
    }
    expect_all_refused(dir, files);
}

TEST(RenderBadFiles, BadJsonAndAccessors) {
    const fs::path dir = scratch_dir();
    write_bytes(dir / "triangle.bin", triangle_bin());
    std::vector<BadFile> files;
    const auto add = [&](const std::string& name, const std::string& json,
                         const std::string& phrase) {
        write_text(dir / name, json);
        files.push_back({name, phrase});
    };
    const auto with = [](auto change) {
        Triangle t;
        change(t);
        return t.json();
    };
    add("count_is_a_string.gltf", with([](Triangle& t) { t.count = "\"3\""; }), "a string");
    add("accessors_is_a_number.gltf",
        replaced(Triangle{}.json(), "\"accessors\": [", "\"accessors\": 5, \"x\": ["), "an array");
    add("root_is_an_array.gltf", "[" + Triangle{}.json() + "]", "not an object");
    add("index_out_of_range.gltf",
        with([](Triangle& t) { t.buffer = R"("uri": "bad_index.bin", )"; }), "index 7");
    Bin bad_index;
    bad_index.floats({0, 0, 0, 1, 0, 0, 0, 1, 0});
    bad_index.u16s({0, 1, 7});
    bad_index.align4();
    write_bytes(dir / "bad_index.bin", bad_index.bytes);
    add("accessor_past_view.gltf", with([](Triangle& t) { t.count = "4"; }), "past the end");
    add("view_past_buffer.gltf",
        replaced(Triangle{}.json(), "\"byteLength\": 36", "\"byteLength\": 48"), "past the end");
    add("stride_zero.gltf", with([](Triangle& t) { t.stride = R"(, "byteStride": 0)"; }),
        "byteStride");
    add("stride_two.gltf", with([](Triangle& t) { t.stride = R"(, "byteStride": 2)"; }),
        "byteStride");
    add("stride_huge.gltf", with([](Triangle& t) { t.stride = R"(, "byteStride": 2147483644)"; }),
        "byteStride");
    add("count_2_to_the_32_minus_1.gltf", with([](Triangle& t) { t.count = "4294967295"; }),
        "count");
    add("count_2_to_the_31_minus_1.gltf", with([](Triangle& t) { t.count = "2147483647"; }),
        "past the end");
    add("count_negative.gltf", with([](Triangle& t) { t.count = "-1"; }), "count");
    add("missing_bin.gltf", with([](Triangle& t) { t.buffer = R"("uri": "nowhere.bin", )"; }),
        "nowhere.bin");
    add("self_cycle.gltf", with([](Triangle& t) { t.nodes = R"({"mesh": 0, "children": [0]})"; }),
        "cycle");
    add("two_node_cycle.gltf",
        with([](Triangle& t) { t.nodes = R"({"mesh": 0}, {"children": [2]}, {"children": [1]})"; }),
        "cycle");
    add("deep_nesting.gltf", with([](Triangle& t) {
            t.extra = ", \"extras\": " + std::string(100000, '[') + std::string(100000, ']');
        }),
        "nest");
    add("deep_nesting_unclosed.gltf", std::string(100000, '['), "nest");
    add("json_syntax.gltf", Triangle{}.json().substr(0, 100), "JSON");
    const std::string json = Triangle{}.json();
    std::string le, be;
    for (char c : json) {
        le += std::string{c, '\0'};
        be += std::string{'\0', c};
    }
    add("utf16le_bom.gltf", "\xFF\xFE" + le, "UTF-16");
    add("utf16be_bom.gltf", "\xFE\xFF" + be, "UTF-16");
    add("utf16le_no_bom.gltf", le, "UTF-16");
    add("utf16be_no_bom.gltf", be, "UTF-16");
    expect_all_refused(dir, files);
}

TEST(RenderBadFiles, NonFiniteAccessorValues) {
    // POSITION holding NaN or infinity is refused with the accessor and element named (the
    // pipeline would drop the triangle, but a file that holds one is corrupt, not extreme).
    const fs::path dir = scratch_dir();
    std::vector<BadFile> files;
    for (const auto& [name, value] :
         {std::pair{"nan", std::numeric_limits<float>::quiet_NaN()},
          std::pair{"inf", std::numeric_limits<float>::infinity()},
          std::pair{"minus_inf", -std::numeric_limits<float>::infinity()}}) {
        const std::string bin = std::string(name) + ".bin";
        write_bytes(dir / bin, triangle_bin(value));
        Triangle t;
        t.buffer = "\"uri\": \"" + bin + "\", ";
        write_text(dir / (std::string(name) + ".gltf"), t.json());
        files.push_back({std::string(name) + ".gltf", std::isnan(value) ? "NaN" : "infinity"});
    }
    expect_all_refused(dir, files);
}

// A PNG signature and IHDR claiming w x h, then no image data.
std::vector<uint8_t> png_header(uint32_t w, uint32_t h) {
    std::vector<uint8_t> png = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n',
                                0,    0,   0,   13,  'I',  'H',  'D',  'R'};
    for (uint32_t v : {w, h})
        for (int i = 3; i >= 0; --i) png.push_back(uint8_t(v >> (8 * i)));
    png.insert(png.end(), {8, 6, 0, 0, 0, 0, 0, 0, 0});  // RGBA8, then a (wrong) CRC
    return png;
}

// A JPEG start and a baseline frame header claiming w x h, 3 components, then nothing.
std::vector<uint8_t> jpeg_header(uint16_t w, uint16_t h) {
    std::vector<uint8_t> jpeg = {
        0xFF,       0xD8, 0xFF, 0xC0, 0, 17, 8, uint8_t(h >> 8), uint8_t(h), uint8_t(w >> 8),
        uint8_t(w), 3};
    for (uint8_t id = 1; id <= 3; ++id) jpeg.insert(jpeg.end(), {id, 0x11, 0});
    return jpeg;
}

TEST(RenderBadFiles, BadAndOversizedTextures) {
    const fs::path dir = scratch_dir();
    write_bytes(dir / "triangle.bin", triangle_bin());
    const std::vector<uint8_t> png = test_png(4, 4);
    const std::vector<uint8_t> huge_jpeg = jpeg_header(60000, 60000);
    struct Texture {
        const char* file;
        std::vector<uint8_t> bytes;
        const char* phrase;
    };
    const Texture textures[] = {
        {"garbage.png", bytes_of("this is not an image at all"), "not a PNG or JPEG"},
        {"truncated.png", std::vector<uint8_t>(png.begin(), png.begin() + long(png.size() / 2)),
         "truncated.png"},
        {"huge.png", png_header(100000, 100000), "100000x100000"},
        {"wide.png", png_header(1u << 31, 1), "invalid image width"},  // over PNG's 2^31 - 1
        {"garbage.jpg", {0xFF, 0xD8, 0xFF, 0x01, 0x02, 0x03, 0x04, 0x05, 0x06}, "garbage.jpg"},
        {"truncated.jpg", jpeg_header(8, 8), "truncated.jpg"},
        // libjpeg takes a size only from a whole header (up to the first scan), and this one
        // ends after the frame header; ImageIo.HugeJpegHeaderIsRefusedBeforeDecoding has the
        // size refused from a whole one.
        {"huge.jpg", huge_jpeg, "Premature end of JPEG file"},
        {"empty.png", {}, "empty"},
    };
    std::vector<BadFile> files;
    for (const Texture& t : textures) {
        write_bytes(dir / t.file, t.bytes);
        const std::string scene = std::string("with_") + t.file + ".gltf";
        write_text(dir / scene, textured(t.file).json());
        files.push_back({scene, t.phrase});
    }
    // The same bad images embedded in a GLB's BIN chunk.
    for (const Texture& t : {textures[0], textures[2]}) {
        std::vector<uint8_t> bin = triangle_bin();
        const size_t offset = bin.size();
        bin.insert(bin.end(), t.bytes.begin(), t.bytes.end());
        Triangle tri = textured("");
        tri.buffer.clear();
        tri.extra =
            replaced(tri.extra, R"("uri": "")", R"("bufferView": 2, "mimeType": "image/png")");
        std::string json = tri.json();
        json =
            replaced(json, "\"byteLength\": 44", "\"byteLength\": " + std::to_string(bin.size()));
        json = replaced(
            json, "\"byteLength\": 6}",
            "\"byteLength\": 6}, {\"buffer\": 0, \"byteOffset\": " + std::to_string(offset) +
                ", \"byteLength\": " + std::to_string(t.bytes.size()) + "}");
        const std::string scene = std::string("embedded_") + t.file + ".glb";
        write_bytes(dir / scene, make_glb(json, bin));
        files.push_back({scene, t.phrase});
    }
    expect_all_refused(dir, files);

    // The good PNG renders, so the failures above are the images' own.
    write_bytes(dir / "good.png", png);
    write_text(dir / "with_good.gltf", textured("good.png").json());
    expect_renders(dir / "with_good.gltf");
}

TEST(RenderBadFiles, LongLinesInGltf) {
    // A 10 MB string in the JSON is legal and renders.
    const fs::path dir = scratch_dir();
    write_bytes(dir / "triangle.bin", triangle_bin());
    Triangle t;
    t.extra = ", \"extras\": {\"note\": \"" + std::string(10 << 20, 'x') + "\"}";
    write_text(dir / "long_string.gltf", t.json());
    expect_renders(dir / "long_string.gltf");
}

TEST(RenderBadFiles, OutsidePathsNeedTheFlag) {
    const fs::path dir = scratch_dir();
    fs::create_directories(dir / "scene");
    write_bytes(dir / "outside.bin", triangle_bin());
    Triangle t;
    t.buffer = R"("uri": "../outside.bin", )";
    write_text(dir / "scene" / "up.gltf", t.json());
    expect_refused(dir / "scene" / "up.gltf", "'../outside.bin' is refused", true);
    expect_refused(dir / "scene" / "up.gltf", "--allow-outside-paths", false);

    const fs::path png = dir / "scene" / "up.png";
    const RenderRun r = render(dir / "scene" / "up.gltf", png, "--allow-outside-paths");
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_EQ(cli_test::load_png(png).width(), 40);

    const cli_test::CommandResult help =
        cli_test::run_command(std::string(TESSERA_RENDER_PATH) + " --help");
    EXPECT_EQ(help.status, 0);
    EXPECT_NE(help.output.find("--allow-outside-paths"), std::string::npos);
    const cli_test::CommandResult with_value =
        cli_test::run_command(std::string(TESSERA_RENDER_PATH) + " --allow-outside-paths=yes 2>&1");
    EXPECT_EQ(with_value.status, 2) << with_value.output;
    EXPECT_NE(with_value.output.find("takes no value"), std::string::npos) << with_value.output;
}

// ---- OBJ --------------------------------------------------------------------------------

const std::string kTri = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";

TEST(RenderBadFiles, BadObjFiles) {
    const fs::path dir = scratch_dir();
    std::vector<BadFile> files;
    const auto add = [&](const std::string& name, const std::string& text,
                         const std::string& phrase) {
        write_text(dir / name, text);
        files.push_back({name, phrase});
    };
    add("index_zero.obj", kTri + "f 0 1 2\n", "'0'");
    add("index_too_large.obj", kTri + "f 1 2 4\n", "index 4");
    add("negative_past_start.obj", kTri + "f -1 -2 -4\n", "-4");
    add("negative_before_any_vertex.obj", "f -1 -2 -3\n" + kTri, "-1");
    add("non_numeric_index.obj", kTri + "f 1 two 3\n", "'two'");
    add("index_beyond_int.obj", kTri + "f 1 2 99999999999\n", "out of range");
    add("one_vertex_face.obj", kTri + "f 1\n", "at least 3");
    add("two_vertex_face.obj", kTri + "f 1 2 3\nf 1 2\n", "at least 3");
    add("empty_face.obj", kTri + "f \n", "at least 3");
    add("nan_vertex.obj", "v nan 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", "'nan'");
    add("inf_vertex.obj", "v 0 0 0\nv 1 inf 0\nv 0 1 0\nf 1 2 3\n", "'inf'");
    const std::string text = kTri + "f 1 2 3\n";
    std::string le, be;
    for (char c : text) {
        le += std::string{c, '\0'};
        be += std::string{'\0', c};
    }
    add("utf16le_bom.obj", "\xFF\xFE" + le, "UTF-16");
    add("utf16be_bom.obj", "\xFE\xFF" + be, "UTF-16");
    add("utf16le_no_bom.obj", le, "UTF-16");
    add("utf16be_no_bom.obj", be, "UTF-16");
    add("binary.obj", std::string("v 0 0 0\n\0\x01\x02\xff", 12), "NUL");

    write_text(dir / "garbage.png", "not an image");
    write_text(dir / "bad_texture.mtl", "newmtl A\nmap_Kd garbage.png\n");
    add("bad_texture.obj", "mtllib bad_texture.mtl\n" + kTri + "vt 0 0\nusemtl A\nf 1/1 2/1 3/1\n",
        "garbage.png");
    write_bytes(dir / "huge.png", png_header(100000, 100000));
    write_text(dir / "huge_texture.mtl", "newmtl A\nmap_Kd huge.png\n");
    add("huge_texture.obj", "mtllib huge_texture.mtl\n" + kTri + "usemtl A\nf 1 2 3\n",
        "100000x100000");
    write_text(dir / "missing_texture.mtl", "newmtl A\nmap_Kd nowhere.png\n");
    add("missing_texture.obj", "mtllib missing_texture.mtl\n" + kTri + "usemtl A\nf 1 2 3\n",
        "nowhere.png");
    expect_all_refused(dir, files);
}

TEST(RenderBadFiles, LongBadObjLines) {
    // 10 MB tokens that are not numbers: the message quotes a short excerpt of each.
    const fs::path dir = scratch_dir();
    write_text(dir / "long_bad_number.obj",
               kTri + "v 1 2 " + std::string(10 << 20, 'x') + "\nf 1 2 3\n");
    write_text(dir / "long_bad_index.obj", kTri + "f 1 2 " + std::string(10 << 20, 'x') + "\n");
    expect_all_refused(dir, {{"long_bad_number.obj", "is not a number"},
                             {"long_bad_index.obj", "not a valid index"}});
}

TEST(RenderBadFiles, ExtremeButValidObjFilesRender) {
    const fs::path dir = scratch_dir();
    write_text(dir / "no_final_newline.obj", kTri + "f 1 2 3");
    expect_renders(dir / "no_final_newline.obj");
    write_text(dir / "crlf_no_final_newline.obj", "v 0 0 0\r\nv 1 0 0\r\nv 0 1 0\r\nf 1 2 3");
    expect_renders(dir / "crlf_no_final_newline.obj");
    write_text(dir / "utf8_bom.obj", "\xEF\xBB\xBF" + kTri + "f 1 2 3\n");
    expect_renders(dir / "utf8_bom.obj");
    write_text(dir / "long_comment.obj",
               "# " + std::string(10 << 20, 'c') + "\n" + kTri + "f 1 2 3\n");
    expect_renders(dir / "long_comment.obj");
}

TEST(RenderBadFiles, AFaceOfAMillionVerticesRenders) {
    // Fanned: the triangle, then 999997 degenerate ones (1, 3, 3). Most of the time goes into
    // the renderer's per-triangle vertex copies, not the loader.
    const fs::path dir = scratch_dir();
    std::string big = kTri + "f 1 2";
    big.reserve(big.size() + 2 * 1000000);
    for (int i = 2; i < 1000000; ++i) big += " 3";
    big += "\n";
    write_text(dir / "million_vertex_face.obj", big);
    expect_renders(dir / "million_vertex_face.obj");
}

}  // namespace
