#include "scene/gltf_accessors.h"

#include <tiny_gltf.h>

#include <cmath>
#include <cstring>

namespace tessera::scene::gltf {
namespace {

Status bad(const std::string& what) { return {ErrorCode::bad_format, what}; }

std::string accessor_name(int index, const std::string& what) {
    return "accessor " + std::to_string(index) + " (" + what + ")";
}

const char* type_name(int type) {
    switch (type) {
        case TINYGLTF_TYPE_SCALAR:
            return "SCALAR";
        case TINYGLTF_TYPE_VEC2:
            return "VEC2";
        case TINYGLTF_TYPE_VEC3:
            return "VEC3";
        case TINYGLTF_TYPE_VEC4:
            return "VEC4";
        case TINYGLTF_TYPE_MAT2:
            return "MAT2";
        case TINYGLTF_TYPE_MAT3:
            return "MAT3";
        case TINYGLTF_TYPE_MAT4:
            return "MAT4";
        default:
            return "an unknown type";
    }
}

std::string component_type_name(int component_type) {
    switch (component_type) {
        case TINYGLTF_COMPONENT_TYPE_BYTE:
            return "BYTE";
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
            return "UNSIGNED_BYTE";
        case TINYGLTF_COMPONENT_TYPE_SHORT:
            return "SHORT";
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
            return "UNSIGNED_SHORT";
        case TINYGLTF_COMPONENT_TYPE_INT:
            return "INT";
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
            return "UNSIGNED_INT";
        case TINYGLTF_COMPONENT_TYPE_FLOAT:
            return "FLOAT";
        default:
            return "componentType " + std::to_string(component_type);
    }
}

size_t component_size(int component_type) {
    switch (component_type) {
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
            return 1;
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
            return 2;
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
        case TINYGLTF_COMPONENT_TYPE_FLOAT:
            return 4;
        default:
            return 0;
    }
}

// Components are copied out with memcpy: glTF requires alignment, but a malformed file must
// not be able to cause a misaligned load.
template <class T>
T load(const uint8_t* p) {
    T value;
    std::memcpy(&value, p, sizeof value);
    return value;
}

using FloatDecoder = float (*)(const uint8_t*);
using IndexDecoder = uint32_t (*)(const uint8_t*);

float decode_float(const uint8_t* p) { return load<float>(p); }
float decode_unorm8(const uint8_t* p) { return float(*p) / 255.0f; }
float decode_unorm16(const uint8_t* p) { return float(load<uint16_t>(p)) / 65535.0f; }
uint32_t decode_u8(const uint8_t* p) { return *p; }
uint32_t decode_u16(const uint8_t* p) { return load<uint16_t>(p); }
uint32_t decode_u32(const uint8_t* p) { return load<uint32_t>(p); }

IndexDecoder index_decoder(int component_type) {
    switch (component_type) {
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
            return decode_u8;
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
            return decode_u16;
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
            return decode_u32;
        default:
            return nullptr;
    }
}

// `count` elements of `element_size` bytes, `stride` bytes apart from `first`.
struct Strided {
    const uint8_t* first = nullptr;
    size_t stride = 0;
};

bool add_overflows(size_t a, size_t b, size_t& sum) { return __builtin_add_overflow(a, b, &sum); }
bool mul_overflows(size_t a, size_t b, size_t& product) {
    return __builtin_mul_overflow(a, b, &product);
}

Result<std::span<const uint8_t>> view_bytes(const tinygltf::Model& model, int view_index,
                                            const std::string& user) {
    if (view_index < 0 || size_t(view_index) >= model.bufferViews.size())
        return bad(user + " refers to bufferView " + std::to_string(view_index) +
                   ", which does not exist");
    const tinygltf::BufferView& view = model.bufferViews[size_t(view_index)];
    const std::string view_name = "bufferView " + std::to_string(view_index);
    if (view.buffer < 0 || size_t(view.buffer) >= model.buffers.size())
        return bad(view_name + " refers to buffer " + std::to_string(view.buffer) +
                   ", which does not exist");
    const std::vector<unsigned char>& data = model.buffers[size_t(view.buffer)].data;
    size_t end = 0;
    if (add_overflows(view.byteOffset, view.byteLength, end) || end > data.size())
        return bad(view_name + " (bytes " + std::to_string(view.byteOffset) + " + " +
                   std::to_string(view.byteLength) + ") reaches past the end of buffer " +
                   std::to_string(view.buffer) + " (" + std::to_string(data.size()) + " bytes)");
    return std::span<const uint8_t>(data.data() + view.byteOffset, view.byteLength);
}

// Where `count` elements of `element_size` bytes lie in bufferView `view_index`, starting
// `byte_offset` into it. Sparse arrays are tightly packed (use_view_stride = false).
Result<Strided> locate(const tinygltf::Model& model, int view_index, size_t byte_offset,
                       size_t count, size_t element_size, bool use_view_stride,
                       const std::string& user) {
    Result<std::span<const uint8_t>> bytes = view_bytes(model, view_index, user);
    if (!bytes.ok()) return bytes.status();
    const tinygltf::BufferView& view = model.bufferViews[size_t(view_index)];
    Strided out;
    out.stride = use_view_stride && view.byteStride != 0 ? view.byteStride : element_size;
    if (out.stride < element_size)
        return bad(user + ": the byteStride " + std::to_string(out.stride) + " of bufferView " +
                   std::to_string(view_index) + " is smaller than one element (" +
                   std::to_string(element_size) + " bytes)");
    if (count == 0) return out;
    size_t span = 0, end = 0;
    if (mul_overflows(count - 1, out.stride, span) || add_overflows(span, element_size, span) ||
        add_overflows(span, byte_offset, end) || end > bytes->size())
        return bad(user + " reads past the end of bufferView " + std::to_string(view_index) + " (" +
                   std::to_string(count) + " elements of " + std::to_string(element_size) +
                   " bytes, stride " + std::to_string(out.stride) + ", from byte " +
                   std::to_string(byte_offset) + " of " + std::to_string(bytes->size()) + ")");
    out.first = bytes->data() + byte_offset;
    return out;
}

// The element layout and decoder of an accessor, already checked against what its use allows.
template <class Decoder>
struct Layout {
    int components = 0;
    size_t component_size = 0;
    Decoder decode = nullptr;
    size_t element_size() const { return size_t(components) * component_size; }
};

template <class T, class Decoder>
void decode_elements(const Strided& at, size_t count, const Layout<Decoder>& layout, T* out) {
    for (size_t i = 0; i < count; ++i) {
        const uint8_t* element = at.first + i * at.stride;
        for (int c = 0; c < layout.components; ++c)
            out[i * size_t(layout.components) + size_t(c)] =
                layout.decode(element + size_t(c) * layout.component_size);
    }
}

// Sparse substitution: `sparse.count` indices into the accessor, each followed by a new value.
template <class T, class Decoder>
Status apply_sparse(const tinygltf::Model& model, const tinygltf::Accessor& a,
                    const Layout<Decoder>& layout, const std::string& user, std::vector<T>& out) {
    const auto& sparse = a.sparse;
    const std::string sparse_user = user + " sparse";
    if (sparse.count < 1 || size_t(sparse.count) > a.count)
        return bad(sparse_user + " count " + std::to_string(sparse.count) + " is not in 1.." +
                   std::to_string(a.count));
    const size_t n = size_t(sparse.count);
    const IndexDecoder decode_index = index_decoder(sparse.indices.componentType);
    if (!decode_index)
        return bad(sparse_user + " indices have " +
                   component_type_name(sparse.indices.componentType) +
                   "; expected UNSIGNED_BYTE, UNSIGNED_SHORT or UNSIGNED_INT");
    if (sparse.indices.byteOffset < 0 || sparse.values.byteOffset < 0)
        return bad(sparse_user + ": negative byteOffset");
    Result<Strided> indices =
        locate(model, sparse.indices.bufferView, size_t(sparse.indices.byteOffset), n,
               component_size(sparse.indices.componentType), false, sparse_user + " indices");
    if (!indices.ok()) return indices.status();
    Result<Strided> values =
        locate(model, sparse.values.bufferView, size_t(sparse.values.byteOffset), n,
               layout.element_size(), false, sparse_user + " values");
    if (!values.ok()) return values.status();
    for (size_t k = 0; k < n; ++k) {
        const uint32_t target = decode_index(indices->first + k * indices->stride);
        if (target >= a.count)
            return bad(sparse_user + " index " + std::to_string(target) + " is out of range (" +
                       std::to_string(a.count) + " elements)");
        const Strided one{values->first + k * values->stride, values->stride};
        decode_elements(one, 1, layout, out.data() + size_t(target) * size_t(layout.components));
    }
    return Status::success();
}

// The accessor's elements, zeros where it has no bufferView, then its sparse substitutions.
template <class T, class Decoder>
Result<std::vector<T>> read_elements(const tinygltf::Model& model, const tinygltf::Accessor& a,
                                     const Layout<Decoder>& layout, const std::string& user) {
    if (a.bufferView < 0 && a.count > kMaxZeroFilledElements)
        return bad(user + " has no bufferView and " + std::to_string(a.count) +
                   " elements; at most " + std::to_string(kMaxZeroFilledElements) +
                   " zero-filled elements are accepted");
    Strided at;
    if (a.bufferView >= 0) {
        Result<Strided> located =
            locate(model, a.bufferView, a.byteOffset, a.count, layout.element_size(), true, user);
        if (!located.ok()) return located.status();
        at = *located;
    }
    // Only now, with the count bounded by real bytes (or the cap), is the allocation safe.
    std::vector<T> out(a.count * size_t(layout.components), T(0));
    if (a.bufferView >= 0) decode_elements(at, a.count, layout, out.data());
    if (a.sparse.isSparse)
        if (Status s = apply_sparse(model, a, layout, user, out); !s.ok()) return s;
    return out;
}

Result<const tinygltf::Accessor*> find_accessor(const tinygltf::Model& model, int index,
                                                const std::string& what) {
    if (index < 0 || size_t(index) >= model.accessors.size())
        return bad(what + " refers to accessor " + std::to_string(index) +
                   ", which does not exist (the file has " +
                   std::to_string(model.accessors.size()) + ")");
    return &model.accessors[size_t(index)];
}

Result<Layout<FloatDecoder>> float_layout(const tinygltf::Accessor& a,
                                          const AttributeFormat& format, const std::string& user) {
    Layout<FloatDecoder> layout;
    const bool is_vector = a.type == TINYGLTF_TYPE_VEC2 || a.type == TINYGLTF_TYPE_VEC3 ||
                           a.type == TINYGLTF_TYPE_VEC4;
    if (!is_vector || a.type < format.min_components || a.type > format.max_components) {
        std::string allowed = "VEC" + std::to_string(format.min_components);
        if (format.max_components != format.min_components)
            allowed += " or VEC" + std::to_string(format.max_components);
        return bad(user + " has type " + type_name(a.type) + "; expected " + allowed);
    }
    layout.components = a.type;  // TINYGLTF_TYPE_VECn == n
    layout.component_size = component_size(a.componentType);
    const bool normalized_integer = format.integers_allowed && a.normalized;
    if (a.componentType == TINYGLTF_COMPONENT_TYPE_FLOAT) {
        layout.decode = decode_float;
    } else if (normalized_integer && a.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE) {
        layout.decode = decode_unorm8;
    } else if (normalized_integer && a.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT) {
        layout.decode = decode_unorm16;
    } else {
        std::string got = component_type_name(a.componentType);
        if (a.componentType != TINYGLTF_COMPONENT_TYPE_FLOAT && !a.normalized)
            got = "non-normalized " + got;
        return bad(
            user + " has " + got + " components; expected FLOAT" +
            (format.integers_allowed ? " or normalized UNSIGNED_BYTE or UNSIGNED_SHORT" : ""));
    }
    return layout;
}

}  // namespace

Result<FloatAttribute> read_float_accessor(const tinygltf::Model& model, int index,
                                           const AttributeFormat& format, const std::string& what) {
    Result<const tinygltf::Accessor*> a = find_accessor(model, index, what);
    if (!a.ok()) return a.status();
    const std::string user = accessor_name(index, what);
    Result<Layout<FloatDecoder>> layout = float_layout(**a, format, user);
    if (!layout.ok()) return layout.status();
    Result<std::vector<float>> values = read_elements<float>(model, **a, *layout, user);
    if (!values.ok()) return values.status();
    for (size_t i = 0; i < values->size(); ++i)
        if (!std::isfinite((*values)[i]))
            return bad(user + " holds " + (std::isnan((*values)[i]) ? "NaN" : "infinity") +
                       " in element " + std::to_string(i / size_t(layout->components)));
    FloatAttribute out;
    out.components = layout->components;
    out.values = std::move(*values);
    return out;
}

Result<std::vector<uint32_t>> read_index_accessor(const tinygltf::Model& model, int index,
                                                  const std::string& what) {
    Result<const tinygltf::Accessor*> a = find_accessor(model, index, what);
    if (!a.ok()) return a.status();
    const std::string user = accessor_name(index, what);
    if ((*a)->type != TINYGLTF_TYPE_SCALAR)
        return bad(user + " has type " + type_name((*a)->type) + "; indices must be SCALAR");
    Layout<IndexDecoder> layout;
    layout.components = 1;
    layout.component_size = component_size((*a)->componentType);
    layout.decode = index_decoder((*a)->componentType);
    if (!layout.decode)
        return bad(user + " has " + component_type_name((*a)->componentType) +
                   " components; indices must be UNSIGNED_BYTE, UNSIGNED_SHORT or UNSIGNED_INT");
    return read_elements<uint32_t>(model, **a, layout, user);
}

Result<std::span<const uint8_t>> buffer_view_bytes(const tinygltf::Model& model, int view,
                                                   const std::string& what) {
    return view_bytes(model, view, what);
}

}  // namespace tessera::scene::gltf
