// Typed reads of glTF accessors: accessor -> buffer view -> buffer, with the element size,
// stride, offsets and count checked against both the view and the buffer before any byte is
// read, so a file that lies about its sizes is an error and never a read out of bounds.
#include <cstring>

#include "scene_file/gltf/importer.h"

namespace neumann::gltf {

namespace {

size_t component_size(int type) {
    switch (type) {
        case TINYGLTF_COMPONENT_TYPE_BYTE:
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return 1;
        case TINYGLTF_COMPONENT_TYPE_SHORT:
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: return 2;
        case TINYGLTF_COMPONENT_TYPE_INT:
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
        case TINYGLTF_COMPONENT_TYPE_FLOAT: return 4;
        default: return 0;
    }
}

int components_of(int type) {
    switch (type) {
        case TINYGLTF_TYPE_SCALAR: return 1;
        case TINYGLTF_TYPE_VEC2: return 2;
        case TINYGLTF_TYPE_VEC3: return 3;
        case TINYGLTF_TYPE_VEC4: return 4;
        case TINYGLTF_TYPE_MAT2: return 4;
        case TINYGLTF_TYPE_MAT3: return 9;
        case TINYGLTF_TYPE_MAT4: return 16;
        default: return 0;
    }
}

const char* component_name(int type) {
    switch (type) {
        case TINYGLTF_COMPONENT_TYPE_BYTE: return "BYTE";
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return "UNSIGNED_BYTE";
        case TINYGLTF_COMPONENT_TYPE_SHORT: return "SHORT";
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: return "UNSIGNED_SHORT";
        case TINYGLTF_COMPONENT_TYPE_INT: return "INT";
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: return "UNSIGNED_INT";
        case TINYGLTF_COMPONENT_TYPE_FLOAT: return "FLOAT";
        default: return "an unknown component type";
    }
}

template <class T>
T load(const unsigned char* p) {
    T v;
    std::memcpy(&v, p, sizeof(T));
    return v;
}

}  // namespace

const unsigned char* Importer::accessor_data(int index, size_t& stride, std::initializer_list<Key> where) {
    if (index < 0 || size_t(index) >= model_.accessors.size()) {
        diag_.error(at(where), "accessor " + std::to_string(index) + " does not exist");
        return nullptr;
    }
    const tinygltf::Accessor& a = model_.accessors[size_t(index)];
    const std::string what = "accessor " + std::to_string(index);
    const size_t csize = component_size(a.componentType);
    const int comps = components_of(a.type);
    if (csize == 0 || comps == 0) {
        diag_.error(at({"accessors", index}), what + " has an unknown componentType or type");
        return nullptr;
    }
    if (a.sparse.isSparse) {
        diag_.error(at({"accessors", index, "sparse"}), what + " is sparse, which is not supported");
        return nullptr;
    }
    if (a.bufferView < 0 || size_t(a.bufferView) >= model_.bufferViews.size()) {
        diag_.error(at({"accessors", index, "bufferView"}), what + " has no buffer view (bufferView " + std::to_string(a.bufferView) + ")");
        return nullptr;
    }
    const tinygltf::BufferView& v = model_.bufferViews[size_t(a.bufferView)];
    if (v.buffer < 0 || size_t(v.buffer) >= model_.buffers.size()) {
        diag_.error(at({"bufferViews", a.bufferView, "buffer"}), "buffer view " + std::to_string(a.bufferView) + " names buffer " +
                                                                     std::to_string(v.buffer) + ", which does not exist");
        return nullptr;
    }
    const tinygltf::Buffer& b = model_.buffers[size_t(v.buffer)];
    const size_t element = csize * size_t(comps);
    stride = v.byteStride ? v.byteStride : element;
    if (stride < element || a.byteOffset % csize != 0) {
        diag_.error(at({"accessors", index}), what + ": its elements (" + std::to_string(element) + " bytes) do not fit its buffer view's "
                                              "byteStride " + std::to_string(stride) + " or are misaligned at byteOffset " +
                                              std::to_string(a.byteOffset));
        return nullptr;
    }
    // The view must lie inside the buffer and the last element end inside the view (each
    // comparison made so that no sum can overflow).
    if (v.byteOffset > b.data.size() || v.byteLength > b.data.size() - v.byteOffset) {
        diag_.error(at({"bufferViews", a.bufferView}), "buffer view " + std::to_string(a.bufferView) + " (bytes " +
                                                           std::to_string(v.byteOffset) + " + " + std::to_string(v.byteLength) +
                                                           ") reaches past the end of buffer " + std::to_string(v.buffer) + " (" +
                                                           std::to_string(b.data.size()) + " bytes)");
        return nullptr;
    }
    const bool fits = a.count == 0 || (a.byteOffset <= v.byteLength && a.count - 1 <= v.byteLength / stride &&
                                       (a.count - 1) * stride <= v.byteLength - a.byteOffset &&
                                       element <= v.byteLength - a.byteOffset - (a.count - 1) * stride);
    if (!fits) {
        diag_.error(at({"accessors", index, "count"}), what + " is out of range: " + std::to_string(a.count) + " elements of " +
                                                           std::to_string(element) + " bytes (stride " + std::to_string(stride) +
                                                           ") from byteOffset " + std::to_string(a.byteOffset) +
                                                           " do not fit buffer view " + std::to_string(a.bufferView) + " (" +
                                                           std::to_string(v.byteLength) + " bytes)");
        return nullptr;
    }
    return b.data.data() + v.byteOffset + a.byteOffset;
}

bool Importer::read_floats(int index, int components, bool allow_normalized, std::vector<float>& out,
                           std::initializer_list<Key> where, const char* what) {
    size_t stride = 0;
    const unsigned char* p = accessor_data(index, stride, where);
    if (!p) return false;
    const tinygltf::Accessor& a = model_.accessors[size_t(index)];
    const int ct = a.componentType;
    const bool normalized_int = allow_normalized && a.normalized &&
                                (ct == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE || ct == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT);
    if (components_of(a.type) != components || (ct != TINYGLTF_COMPONENT_TYPE_FLOAT && !normalized_int)) {
        diag_.error(at(where), std::string(what) + " must be a " + (components == 2 ? "VEC2" : "VEC3") + " of FLOAT" +
                                   (allow_normalized ? " (or normalized UNSIGNED_BYTE/UNSIGNED_SHORT)" : "") + "; accessor " +
                                   std::to_string(index) + " is " + std::to_string(components_of(a.type)) + " x " + component_name(ct) +
                                   (a.normalized ? " normalized" : ""));
        return false;
    }
    out.resize(a.count * size_t(components));
    for (size_t i = 0; i < a.count; ++i)
        for (int c = 0; c < components; ++c) {
            const unsigned char* q = p + i * stride;
            float f = 0;
            if (ct == TINYGLTF_COMPONENT_TYPE_FLOAT) f = load<float>(q + 4 * size_t(c));
            else if (ct == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE) f = float(q[c]) / 255.0f;
            else f = float(load<uint16_t>(q + 2 * size_t(c))) / 65535.0f;
            out[i * size_t(components) + size_t(c)] = f;
        }
    return true;
}

bool Importer::read_indices(int index, std::vector<uint32_t>& out, std::initializer_list<Key> where) {
    size_t stride = 0;
    const unsigned char* p = accessor_data(index, stride, where);
    if (!p) return false;
    const tinygltf::Accessor& a = model_.accessors[size_t(index)];
    const int ct = a.componentType;
    if (components_of(a.type) != 1 || (ct != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE && ct != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
                                       ct != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT)) {
        diag_.error(at(where), "indices must be a SCALAR of UNSIGNED_BYTE, UNSIGNED_SHORT or UNSIGNED_INT; accessor " +
                                   std::to_string(index) + " is " + std::to_string(components_of(a.type)) + " x " + component_name(ct));
        return false;
    }
    out.resize(a.count);
    for (size_t i = 0; i < a.count; ++i) {
        const unsigned char* q = p + i * stride;
        out[i] = ct == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE ? q[0]
                 : ct == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT ? load<uint16_t>(q)
                                                                : load<uint32_t>(q);
    }
    return true;
}

}  // namespace neumann::gltf
