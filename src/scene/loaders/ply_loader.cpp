// PLY reader following Turk's PLY format description (1994): parse the header into elements and
// typed properties, bound every count by the bytes that remain, then read the body with an
// ascii or binary reader that shares one record walker.
#include "scene/loaders/ply_loader.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstring>
#include <type_traits>
#include "core/read_file.h"
#include "scene/loaders/text_scan.h"

namespace neumann {

namespace {

enum class Scalar : uint8_t { Int8, UInt8, Int16, UInt16, Int32, UInt32, Float32, Float64 };

int scalar_size(Scalar s) {
    switch (s) {
        case Scalar::Int8: case Scalar::UInt8: return 1;
        case Scalar::Int16: case Scalar::UInt16: return 2;
        case Scalar::Int32: case Scalar::UInt32: case Scalar::Float32: return 4;
        case Scalar::Float64: return 8;
    }
    return 1;
}

bool is_float(Scalar s) { return s == Scalar::Float32 || s == Scalar::Float64; }

bool parse_scalar_name(std::string_view n, Scalar& s) {
    struct Name { const char* name; Scalar s; };
    static const Name names[] = {
        {"char", Scalar::Int8},     {"int8", Scalar::Int8},     {"uchar", Scalar::UInt8},    {"uint8", Scalar::UInt8},
        {"short", Scalar::Int16},   {"int16", Scalar::Int16},   {"ushort", Scalar::UInt16},  {"uint16", Scalar::UInt16},
        {"int", Scalar::Int32},     {"int32", Scalar::Int32},   {"uint", Scalar::UInt32},    {"uint32", Scalar::UInt32},
        {"float", Scalar::Float32}, {"float32", Scalar::Float32}, {"double", Scalar::Float64}, {"float64", Scalar::Float64}};
    for (const Name& x : names)
        if (n == x.name) { s = x.s; return true; }
    return false;
}

struct Property {
    std::string name;
    Scalar type = Scalar::Float32;  // element type for lists
    bool is_list = false;
    Scalar count_type = Scalar::UInt8;
};

struct Element {
    std::string name;
    uint64_t count = 0;
    std::vector<Property> props;
    uint32_t line = 0;
};

enum class Format { Ascii, BinaryLE, BinaryBE };

// What the record walker does with each property of the vertex and face elements.
enum class Role : uint8_t { Skip, X, Y, Z, NX, NY, NZ, U, V, FaceIndices };

// Reads whitespace-separated numbers; records the line and column of the last token for messages.
class AsciiReader {
  public:
    AsciiReader(std::string_view body, uint32_t first_line) : s_(body), line_(first_line) {}

    // Returns false at end of data or on a malformed token; `what` describes the problem.
    bool read_float(Scalar t, double& out, std::string& what) {
        if (!token(what)) return false;
        if (t == Scalar::Float32) {
            float f;
            auto [e, ec] = std::from_chars(tok_.data(), tok_.data() + tok_.size(), f);
            if (ec == std::errc() && e == tok_.data() + tok_.size()) { out = f; return true; }
        } else {
            auto [e, ec] = std::from_chars(tok_.data(), tok_.data() + tok_.size(), out);
            if (ec == std::errc() && e == tok_.data() + tok_.size()) return true;
        }
        // Out-of-range floats and other odd spellings: let double decide, then flag non-finite later.
        std::string_view v = tok_;
        if (!v.empty() && v[0] == '+') v.remove_prefix(1);
        auto [e, ec] = std::from_chars(v.data(), v.data() + v.size(), out);
        if (e == v.data() + v.size() && (ec == std::errc() || ec == std::errc::result_out_of_range)) {
            if (ec == std::errc::result_out_of_range) out = HUGE_VAL;
            if (t == Scalar::Float32 && std::fabs(out) > 3.4028234663852886e38) out = HUGE_VAL;
            return true;
        }
        what = "invalid number '" + std::string(tok_) + "'";
        return false;
    }
    bool read_int(Scalar t, int64_t& out, std::string& what) {
        if (!token(what)) return false;
        if (!detail::parse_int(tok_, out)) {
            what = "invalid integer '" + std::string(tok_) + "'";
            return false;
        }
        return true;
    }
    uint32_t line() const { return tok_line_; }
    uint32_t column() const { return tok_col_; }
    size_t remaining() const { return s_.size() - pos_; }

  private:
    bool token(std::string& what) {
        while (pos_ < s_.size()) {
            const char c = s_[pos_];
            if (c == '\n') { ++line_; line_start_ = pos_ + 1; ++pos_; }
            else if (detail::is_space(c)) ++pos_;
            else break;
        }
        tok_line_ = line_;
        tok_col_ = uint32_t(pos_ - line_start_ + 1);
        if (pos_ >= s_.size()) {
            what = "unexpected end of data";
            tok_ = {};
            return false;
        }
        const size_t b = pos_;
        while (pos_ < s_.size() && !detail::is_space(s_[pos_]) && s_[pos_] != '\n') ++pos_;
        tok_ = s_.substr(b, pos_ - b);
        return true;
    }
    std::string_view s_;
    size_t pos_ = 0, line_start_ = 0;
    uint32_t line_;
    std::string_view tok_;
    uint32_t tok_line_ = 0, tok_col_ = 0;
};

template <bool BigEndian>
class BinaryReader {
  public:
    BinaryReader(std::string_view body, size_t body_offset) : s_(body), base_(body_offset) {}

    bool read_float(Scalar t, double& out, std::string& what) { return read(t, out, what); }
    bool read_int(Scalar t, int64_t& out, std::string& what) {
        double d = 0;
        if (!read(t, d, what)) return false;
        if (is_float(t)) {
            if (!(d == std::floor(d)) || std::fabs(d) > 9e15) { what = "non-integer count or index"; return false; }
        }
        out = int64_t(d);
        return true;
    }
    size_t offset() const { return base_ + start_; }  // byte offset of the last value in the file
    size_t remaining() const { return s_.size() - pos_; }

  private:
    template <class T> T load() {
        unsigned char b[sizeof(T)];
        std::memcpy(b, s_.data() + pos_, sizeof(T));
        if constexpr (BigEndian) {
            for (size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(b[i], b[sizeof(T) - 1 - i]);
        }
        T v;
        std::memcpy(&v, b, sizeof(T));
        pos_ += sizeof(T);
        return v;
    }
    bool read(Scalar t, double& out, std::string& what) {
        start_ = pos_;
        const size_t n = size_t(scalar_size(t));
        if (s_.size() - pos_ < n) { what = "unexpected end of file"; return false; }
        switch (t) {
            case Scalar::Int8: out = load<int8_t>(); break;
            case Scalar::UInt8: out = load<uint8_t>(); break;
            case Scalar::Int16: out = load<int16_t>(); break;
            case Scalar::UInt16: out = load<uint16_t>(); break;
            case Scalar::Int32: out = load<int32_t>(); break;
            case Scalar::UInt32: out = load<uint32_t>(); break;
            case Scalar::Float32: out = load<float>(); break;
            case Scalar::Float64: out = load<double>(); break;
        }
        return true;
    }
    std::string_view s_;
    size_t base_;
    size_t pos_ = 0, start_ = 0;
};

struct Body {
    const std::vector<Element>& elements;
    int vertex_element, face_element;
    std::vector<std::vector<Role>> roles;  // per element, per property
    bool want_normals, want_uvs;
};

// Location of the value just read, for messages: ascii data line:col, or the binary byte offset.
SourceLoc where_now(const FileLocator& w, const AsciiReader& r) { return w.at(r.line(), r.column()); }
template <bool B> SourceLoc where_now(const FileLocator& w, const BinaryReader<B>&) { return w.at(0); }
std::string offset_note(const AsciiReader&) { return ""; }
template <bool B> std::string offset_note(const BinaryReader<B>& r) {
    return " at byte offset " + std::to_string(r.offset());
}

template <class Reader>
bool read_body(Reader& r, const Body& body, const FileLocator& w, TriangleMesh& mesh, Diagnostics& diag) {
    std::string what;
    const uint64_t vertex_count = body.vertex_element >= 0 ? body.elements[size_t(body.vertex_element)].count : 0;
    std::vector<uint32_t> poly;
    for (size_t ei = 0; ei < body.elements.size(); ++ei) {
        const Element& el = body.elements[ei];
        const std::vector<Role>& roles = body.roles[ei];
        if (el.props.empty()) continue;
        const bool is_vertex = int(ei) == body.vertex_element;
        for (uint64_t rec = 0; rec < el.count; ++rec) {
            auto fail = [&](const std::string& msg) {
                diag.error(where_now(w, r), msg + offset_note(r) + " (" + el.name + " " + std::to_string(rec) + " of " +
                                                std::to_string(el.count) + ")");
                return false;
            };
            Vec3f p{0, 0, 0}, n{0, 0, 0};
            Vec2f uv{0, 0};
            for (size_t pi = 0; pi < el.props.size(); ++pi) {
                const Property& prop = el.props[pi];
                const Role role = roles[pi];
                if (prop.is_list) {
                    int64_t count = 0;
                    if (!r.read_int(prop.count_type, count, what)) return fail(what);
                    // A count the remaining bytes cannot hold is corrupt, not a reason to allocate.
                    const uint64_t min_bytes = std::is_same_v<Reader, AsciiReader> ? 1 : uint64_t(scalar_size(prop.type));
                    if (count < 0 || uint64_t(count) > r.remaining() / min_bytes + 1)
                        return fail("invalid list length " + std::to_string(count));
                    if (role == Role::FaceIndices) {
                        poly.clear();
                        for (int64_t k = 0; k < count; ++k) {
                            int64_t idx;
                            if (!r.read_int(prop.type, idx, what)) return fail(what);
                            if (idx < 0 || uint64_t(idx) >= vertex_count)
                                return fail("vertex index " + std::to_string(idx) + " out of range (the file has " +
                                            std::to_string(vertex_count) + " vertices)");
                            poly.push_back(uint32_t(idx));
                        }
                        if (poly.size() < 3)
                            return fail("face with " + std::to_string(poly.size()) + " vertices (a face needs at least 3)");
                        for (size_t k = 1; k + 1 < poly.size(); ++k) {
                            mesh.indices.push_back(poly[0]);
                            mesh.indices.push_back(poly[k]);
                            mesh.indices.push_back(poly[k + 1]);
                        }
                    } else {
                        for (int64_t k = 0; k < count; ++k) {
                            double d;
                            if (!r.read_float(prop.type, d, what)) return fail(what);
                        }
                    }
                    continue;
                }
                double d;
                if (is_float(prop.type)) {
                    if (!r.read_float(prop.type, d, what)) return fail(what);
                } else {
                    int64_t i;
                    if (!r.read_int(prop.type, i, what)) return fail(what);
                    d = double(i);
                }
                // A double beyond the float range (1e39) becomes infinity and is reported like NaN.
                const float f = detail::narrow_to_float(d);
                switch (role) {
                    case Role::X: p.x = f; break;
                    case Role::Y: p.y = f; break;
                    case Role::Z: p.z = f; break;
                    case Role::NX: n.x = f; break;
                    case Role::NY: n.y = f; break;
                    case Role::NZ: n.z = f; break;
                    case Role::U: uv.x = f; break;
                    case Role::V: uv.y = f; break;
                    default: break;
                }
                if ((role == Role::X || role == Role::Y || role == Role::Z) && !std::isfinite(f))
                    return fail("non-finite vertex coordinate");
                if ((role == Role::NX || role == Role::NY || role == Role::NZ) && !std::isfinite(f))
                    return fail("non-finite vertex normal");
            }
            if (is_vertex) {
                mesh.positions[rec] = p;
                if (body.want_normals) mesh.normals[rec] = n;
                if (body.want_uvs) mesh.uvs[rec] = uv;
            }
        }
    }
    return true;
}

}  // namespace

std::optional<TriangleMesh> load_ply_from_memory(std::string_view bytes, const std::string& name, Diagnostics& diag) {
    const FileLocator w{name};
    detail::LineReader lines(bytes);
    std::string_view line;
    if (!lines.next(line) || line != "ply") {
        diag.error(w.at(1, 1), "not a PLY file (the first line must be 'ply')");
        return std::nullopt;
    }
    Format format = Format::Ascii;
    bool have_format = false, have_end = false;
    std::vector<Element> elements;
    const int errors_before = diag.error_count();
    while (!have_end && lines.next(line)) {
        const uint32_t ln = lines.line_number();
        detail::Tokenizer tk(line);
        const detail::Token key = tk.next();
        if (key.empty() || key.text == "comment" || key.text == "obj_info") continue;
        if (key.text == "end_header") { have_end = true; break; }
        if (key.text == "format") {
            const detail::Token f = tk.next();
            if (f.text == "ascii") format = Format::Ascii;
            else if (f.text == "binary_little_endian") format = Format::BinaryLE;
            else if (f.text == "binary_big_endian") format = Format::BinaryBE;
            else {
                diag.error(w.at(ln, f.empty() ? key.column : f.column),
                           "unknown PLY format '" + std::string(f.text) + "' (expected ascii, binary_little_endian or binary_big_endian)");
                return std::nullopt;
            }
            have_format = true;
        } else if (key.text == "element") {
            const detail::Token n = tk.next(), c = tk.next();
            uint64_t count = 0;
            auto [e, ec] = std::from_chars(c.text.data(), c.text.data() + c.text.size(), count);
            if (n.empty() || c.empty() || ec != std::errc() || e != c.text.data() + c.text.size()) {
                diag.error(w.at(ln, c.empty() ? key.column : c.column), "expected 'element <name> <count>'");
                return std::nullopt;
            }
            elements.push_back({std::string(n.text), count, {}, ln});
        } else if (key.text == "property") {
            if (elements.empty()) {
                diag.error(w.at(ln, key.column), "'property' before any 'element'");
                return std::nullopt;
            }
            Property p;
            detail::Token t = tk.next();
            if (t.text == "list") {
                p.is_list = true;
                const detail::Token ct = tk.next();
                if (!parse_scalar_name(ct.text, p.count_type) || is_float(p.count_type)) {
                    diag.error(w.at(ln, ct.empty() ? t.column : ct.column), "invalid list count type '" + std::string(ct.text) + "'");
                    return std::nullopt;
                }
                t = tk.next();
            }
            if (!parse_scalar_name(t.text, p.type)) {
                diag.error(w.at(ln, t.empty() ? key.column : t.column), "unknown property type '" + std::string(t.text) + "'");
                return std::nullopt;
            }
            const detail::Token pn = tk.next();
            if (pn.empty()) {
                diag.error(w.at(ln, key.column), "property without a name");
                return std::nullopt;
            }
            p.name = std::string(pn.text);
            elements.back().props.push_back(std::move(p));
        } else {
            diag.error(w.at(ln, key.column), "unknown PLY header line '" + std::string(key.text) + "'");
            return std::nullopt;
        }
    }
    if (!have_end) {
        diag.error(w.at(lines.line_number()), "PLY header has no 'end_header' line");
        return std::nullopt;
    }
    if (!have_format) {
        diag.error(w.at(2), "PLY header has no 'format' line");
        return std::nullopt;
    }
    const size_t body_offset = lines.offset();
    const std::string_view body_bytes = bytes.substr(body_offset);

    // Bound every count by the data that is actually there before allocating anything.
    const uint64_t avail = body_bytes.size();
    for (const Element& el : elements) {
        if (el.props.empty()) continue;
        uint64_t min_record = 0;
        for (const Property& p : el.props)
            min_record += uint64_t(scalar_size(p.is_list ? p.count_type : p.type));
        if (format == Format::Ascii) min_record = 2 * el.props.size();  // a digit and a separator each
        if (el.count > (avail + 1) / min_record) {
            diag.error(w.at(el.line), "element '" + el.name + "' claims " + std::to_string(el.count) +
                                          " records, more than the " + std::to_string(avail) +
                                          " bytes of data after the header can hold");
            return std::nullopt;
        }
    }

    Body body{elements, -1, -1, {}, false, false};
    body.roles.resize(elements.size());
    for (size_t ei = 0; ei < elements.size(); ++ei) {
        const Element& el = elements[ei];
        body.roles[ei].assign(el.props.size(), Role::Skip);
        if (el.name == "vertex" && body.vertex_element < 0) {
            body.vertex_element = int(ei);
            int found = 0, found_n = 0, found_uv = 0;
            for (size_t pi = 0; pi < el.props.size(); ++pi) {
                const std::string& n = el.props[pi].name;
                Role r = Role::Skip;
                if (n == "x") r = Role::X;
                else if (n == "y") r = Role::Y;
                else if (n == "z") r = Role::Z;
                else if (n == "nx") r = Role::NX;
                else if (n == "ny") r = Role::NY;
                else if (n == "nz") r = Role::NZ;
                else if (n == "u" || n == "s" || n == "texture_u" || n == "texture_s") r = Role::U;
                else if (n == "v" || n == "t" || n == "texture_v" || n == "texture_t") r = Role::V;
                if (r != Role::Skip && el.props[pi].is_list) {
                    diag.error(w.at(el.line), "vertex property '" + n + "' must not be a list");
                    return std::nullopt;
                }
                if (r == Role::X || r == Role::Y || r == Role::Z) ++found;
                if (r == Role::NX || r == Role::NY || r == Role::NZ) ++found_n;
                if (r == Role::U || r == Role::V) ++found_uv;
                body.roles[ei][pi] = r;
            }
            if (found != 3) {
                diag.error(w.at(el.line), "element 'vertex' needs properties x, y and z");
                return std::nullopt;
            }
            body.want_normals = found_n == 3;
            body.want_uvs = found_uv == 2;
            if (found_n != 0 && found_n != 3) diag.warning(w.at(el.line), "vertex normals need nx, ny and nz; ignored");
            if (found_uv == 1) diag.warning(w.at(el.line), "texture coordinates need two properties; ignored");
        } else if (el.name == "face" && body.face_element < 0) {
            body.face_element = int(ei);
            for (size_t pi = 0; pi < el.props.size(); ++pi) {
                const Property& p = el.props[pi];
                if (p.name == "vertex_indices" || p.name == "vertex_index") {
                    if (!p.is_list) {
                        diag.error(w.at(el.line), "face property '" + p.name + "' must be a list");
                        return std::nullopt;
                    }
                    body.roles[ei][pi] = Role::FaceIndices;
                }
            }
        }
    }
    if (body.vertex_element < 0) {
        diag.error(w.at(1), "PLY file has no 'vertex' element");
        return std::nullopt;
    }
    const bool has_face_list = body.face_element >= 0 &&
        std::find(body.roles[size_t(body.face_element)].begin(), body.roles[size_t(body.face_element)].end(),
                  Role::FaceIndices) != body.roles[size_t(body.face_element)].end();
    if (!has_face_list || elements[size_t(body.face_element)].count == 0) {
        diag.error(body.face_element >= 0 ? w.at(elements[size_t(body.face_element)].line) : w.at(1),
                   "PLY file has no faces (expected element 'face' with a 'vertex_indices' list)");
        return std::nullopt;
    }

    TriangleMesh mesh;
    const size_t nv = size_t(elements[size_t(body.vertex_element)].count);
    mesh.positions.resize(nv);
    if (body.want_normals) mesh.normals.resize(nv);
    if (body.want_uvs) mesh.uvs.resize(nv);
    mesh.indices.reserve(size_t(elements[size_t(body.face_element)].count) * 3);

    bool ok;
    if (format == Format::Ascii) {
        AsciiReader r(body_bytes, lines.line_number() + 1);
        ok = read_body(r, body, w, mesh, diag);
    } else if (format == Format::BinaryLE) {
        BinaryReader<false> r(body_bytes, body_offset);
        ok = read_body(r, body, w, mesh, diag);
    } else {
        BinaryReader<true> r(body_bytes, body_offset);
        ok = read_body(r, body, w, mesh, diag);
    }
    if (!ok || diag.error_count() != errors_before) return std::nullopt;
    return mesh;
}

std::optional<TriangleMesh> load_ply(const std::string& path, Diagnostics& diag) {
    std::string err;
    auto data = read_whole_file(path, err);
    if (!data) {
        diag.error(SourceLoc{path, 0, 0, {}}, err);
        return std::nullopt;
    }
    return load_ply_from_memory(*data, path, diag);
}

}  // namespace neumann
