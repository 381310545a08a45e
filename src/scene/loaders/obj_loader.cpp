// Wavefront OBJ reader: one pass over the file in memory collects positions, uvs, normals and
// fan-triangulated corners; a second pass builds per-vertex arrays from distinct (v, vt, vn) tuples.
#include "scene/loaders/obj_loader.h"

#include <algorithm>
#include <cctype>
#include <unordered_map>
#include <unordered_set>
#include "core/read_file.h"
#include "scene/loaders/text_scan.h"

namespace neumann {

using detail::NumberStatus;
using detail::Token;
using detail::Tokenizer;

namespace {

std::string quoted(std::string_view s) {
    std::string r;
    r.reserve(s.size() + 2);
    r += '\'';
    r.append(s);
    r += '\'';
    return r;
}

// Reads up to n floats from the tokenizer; returns how many were read, -1 after an error.
int read_floats(Tokenizer& tk, float* out, int n_min, int n_max, std::string_view stmt, const FileLocator& w,
                uint32_t line, Diagnostics& diag, bool finite_message_is_vertex) {
    int n = 0;
    for (; n < n_max; ++n) {
        Token t = tk.next();
        if (t.empty()) break;
        NumberStatus st = detail::parse_float(t.text, out[n]);
        if (st == NumberStatus::Invalid) {
            diag.error(w.at(line, t.column), "invalid number " + quoted(t.text) + " in '" + std::string(stmt) + "' statement");
            return -1;
        }
        if (st == NumberStatus::NonFinite) {
            diag.error(w.at(line, t.column),
                       std::string(finite_message_is_vertex ? "non-finite vertex coordinate " : "non-finite value ") +
                           quoted(t.text) + " in '" + std::string(stmt) + "' statement");
            return -1;
        }
    }
    if (n < n_min) {
        diag.error(w.at(line, 0), "'" + std::string(stmt) + "' statement needs at least " + std::to_string(n_min) +
                                      " numbers, found " + std::to_string(n));
        return -1;
    }
    return n;
}

struct Corner {
    int32_t v, vt, vn;  // 0-based; -1 when absent
};

// Resolves one OBJ index (1-based, or negative = relative to the end) against count elements.
bool resolve_index(int64_t idx, size_t count, int32_t& out) {
    if (idx > 0 && uint64_t(idx) <= count) { out = int32_t(idx - 1); return true; }
    if (idx < 0 && uint64_t(-idx) <= count) { out = int32_t(int64_t(count) + idx); return true; }
    return false;
}

}  // namespace

namespace {

std::string lower(std::string_view s) {
    std::string r(s);
    for (char& c : r) c = char(std::tolower(static_cast<unsigned char>(c)));
    return r;
}

bool is_number(std::string_view s) {
    float v;
    return detail::parse_float(s, v) == NumberStatus::Ok;
}

// Reads a map_ statement after its keyword: options, then the rest of the line as the file name.
// -o/-s/-bm are applied; options with no visible effect on a filtered lookup are skipped quietly;
// the others are warned about once per file (through warn).
template <class Warn>
void read_map(Tokenizer& tk, const Token& key, bool is_bump, const std::string& texture_dir, const FileLocator& w,
              uint32_t ln, ObjTexture& out, Diagnostics& diag, Warn&& warn) {
    ObjTexture tex;
    tex.loc = w.at(ln, key.column);
    for (;;) {
        Tokenizer probe = tk;
        const Token t = probe.next();
        if (t.empty() || t.text[0] != '-' || is_number(t.text)) break;
        tk = probe;
        const std::string opt(t.text);
        // Up to max numeric arguments; a non-number ends them (it is the next option or the file).
        auto numbers = [&](float* v, int max) {
            int n = 0;
            for (; n < max; ++n) {
                Tokenizer p2 = tk;
                const Token a = p2.next();
                if (a.empty()) break;
                const NumberStatus st = detail::parse_float(a.text, v[n]);
                if (st == NumberStatus::NonFinite) {
                    diag.error(w.at(ln, a.column), "non-finite value " + quoted(a.text) + " for option " + quoted(opt) +
                                                       " in " + quoted(key.text));
                    return -1;
                }
                if (st != NumberStatus::Ok) break;
                tk = p2;
            }
            if (n == 0) diag.error(w.at(ln, t.column), "option " + quoted(opt) + " in " + quoted(key.text) + " needs a number");
            return n == 0 ? -1 : n;
        };
        auto word = [&]() {
            Tokenizer p2 = tk;
            const Token a = p2.next();
            if (a.empty()) return std::string();
            tk = p2;
            return lower(a.text);
        };
        float v[3];
        if (opt == "-o" || opt == "-s") {
            const int n = numbers(v, 3);
            if (n < 0) return;
            Vec2f& dst = opt == "-o" ? tex.offset : tex.scale;
            dst.x = v[0];
            if (n >= 2) dst.y = v[1];
            else if (opt == "-s") dst.y = v[0];  // one number scales both axes
        } else if (opt == "-bm") {
            if (numbers(v, 1) < 0) return;
            tex.bump_multiplier = v[0];  // read on every map, used by bump maps only
        } else if (opt == "-boost" || opt == "-texres") {
            if (numbers(v, 1) < 0) return;  // mip-map sharpening and resolution: nothing to do
        } else if (opt == "-blendu" || opt == "-blendv") {
            word();  // blending across the seam of a repeating texture: lookups wrap anyway
        } else if (opt == "-clamp" || opt == "-cc") {
            if (word() == "on") warn(t, quoted(key.text) + " option '" + opt + " on'");
        } else if (opt == "-imfchan") {
            // Bump maps read the luminance ('l') already; any other channel choice is not honoured.
            if (const std::string c = word(); !(is_bump && c == "l")) warn(t, quoted(key.text) + " option " + quoted(opt));
        } else if (opt == "-mm" || opt == "-t") {
            if (numbers(v, opt == "-mm" ? 2 : 3) < 0) return;
            warn(t, quoted(key.text) + " option " + quoted(opt));
        } else {
            warn(t, quoted(key.text) + " option " + quoted(opt));
            while (is_number(Tokenizer(tk).next().text)) tk.next();
        }
    }
    const Token f = tk.rest();
    if (f.empty()) {
        diag.error(w.at(ln, key.column), quoted(key.text) + " needs a file name");
        return;
    }
    tex.file = join_path(texture_dir, std::string(f.text));
    out = std::move(tex);
}

}  // namespace

bool parse_mtl(std::string_view text, const std::string& name, const std::string& texture_dir,
               std::vector<ObjMaterial>& materials, Diagnostics& diag) {
    const FileLocator w{name};
    const int errors_before = diag.error_count();
    detail::LineReader lines(text);
    std::string_view raw;
    ObjMaterial* cur = nullptr;
    bool cur_has_d = false;  // 'd' wins over 'Tr' (some exporters write Tr with the meaning of d)
    std::unordered_set<std::string> warned;  // once per file and statement (or option)
    auto warn_unsupported = [&](const Token& at, uint32_t ln, const std::string& what) {
        if (warned.insert(what).second)
            diag.warning(w.at(ln, at.column), "unsupported MTL " + what + " (ignored)");
    };
    while (lines.next(raw)) {
        const uint32_t ln = lines.line_number();
        Tokenizer tk(detail::strip_comment(raw));
        Token key = tk.next();
        if (key.empty()) continue;
        const std::string_view k = key.text;
        if (k == "newmtl") {
            Token n = tk.rest();
            if (n.empty()) { diag.error(w.at(ln, key.column), "'newmtl' needs a material name"); continue; }
            for (const auto& m : materials)
                if (m.name == n.text)
                    diag.warning(w.at(ln, n.column), "material " + quoted(n.text) + " is defined again (first at line " +
                                                         std::to_string(m.loc.line) + "); the later one is used");
            materials.push_back({});
            cur = &materials.back();
            cur->name = std::string(n.text);
            cur->loc = w.at(ln, key.column);
            cur_has_d = false;
            continue;
        }
        if (!cur) {
            diag.warning(w.at(ln, key.column), quoted(k) + " before any 'newmtl' is ignored");
            continue;
        }
        auto read_color = [&](Spectrum& c) {
            float v[3];
            int n = read_floats(tk, v, 1, 3, k, w, ln, diag, false);
            if (n == 1) c = Spectrum(v[0]);
            else if (n == 2) diag.error(w.at(ln, key.column), quoted(k) + " needs 1 or 3 numbers, found 2");
            else if (n == 3) c = Spectrum(v[0], v[1], v[2]);
            return n == 1 || n == 3;
        };
        auto read_scalar = [&](float& x) {
            float v;
            if (read_floats(tk, &v, 1, 1, k, w, ln, diag, false) != 1) return false;
            x = v;
            return true;
        };
        auto read_opacity = [&](bool is_tr) {
            if (const Token halo = Tokenizer(tk).next(); !is_tr && halo.text == "-halo") {
                // Opacity that varies with the viewing angle; the plain factor after it is used.
                warn_unsupported(halo, ln, "statement 'd -halo'");
                tk.next();
            }
            float v;
            if (!read_scalar(v)) return;
            if (v < 0 || v > 1) {
                diag.warning(w.at(ln, key.column), quoted(k) + " " + std::to_string(v) + " outside [0, 1]; clamped");
                v = std::clamp(v, 0.0f, 1.0f);
            }
            if (!is_tr) { cur->d = v; cur_has_d = true; }
            else if (!cur_has_d) cur->d = 1 - v;
        };
        // Map and statement names are matched regardless of case (exporters write map_bump, map_Bump, map_kd).
        const std::string lk = lower(k);
        if (lk == "kd") read_color(cur->kd);
        else if (lk == "ks") read_color(cur->ks);
        else if (lk == "ke") read_color(cur->ke);
        else if (lk == "ns") read_scalar(cur->ns);
        else if (lk == "ni") read_scalar(cur->ni);
        else if (lk == "d") read_opacity(false);
        else if (lk == "tr") read_opacity(true);
        else if (lk == "illum") {
            Token t = tk.next();
            int64_t v = 0;
            if (!detail::parse_int(t.text, v) || v < 0 || v > 10)
                diag.error(w.at(ln, t.empty() ? key.column : t.column), "invalid illum model " + quoted(t.text) + " (expected 0..10)");
            else cur->illum = int(v);
        } else if (lk == "map_kd" || lk == "map_ks" || lk == "map_ns" || lk == "map_d" || lk == "bump" ||
                   lk == "map_bump" || lk == "norm") {
            const bool is_bump = lk == "bump" || lk == "map_bump";
            ObjTexture& dst = lk == "map_kd" ? cur->map_kd : lk == "map_ks" ? cur->map_ks : lk == "map_ns" ? cur->map_ns
                            : lk == "map_d" ? cur->map_d : is_bump ? cur->bump : cur->normal;
            read_map(tk, key, is_bump, texture_dir, w, ln, dst, diag,
                     [&](const Token& at, const std::string& what) { warn_unsupported(at, ln, what); });
        } else if (lk == "ka" || lk == "map_ka") {
            // Ambient colour: a rasteriser's stand-in for indirect light, which a path tracer computes.
        } else if (lk == "tf") {
            // The transmission filter of glass; white (what most exporters write) changes nothing.
            Spectrum tf(1.0f);
            if (read_color(tf) && tf != Spectrum(1.0f)) warn_unsupported(key, ln, "statement " + quoted(k));
        } else {
            warn_unsupported(key, ln, "statement " + quoted(k));
        }
    }
    return diag.error_count() == errors_before;
}

std::optional<ObjLoadResult> load_obj_from_string(std::string_view text, const std::string& name,
                                                  Diagnostics& diag, const std::string& base_dir) {
    const FileLocator w{name};
    const int errors_before = diag.error_count();
    std::vector<Vec3f> positions, normals;
    std::vector<Vec2f> uvs;
    std::vector<Corner> corners;         // 3 per triangle
    std::vector<uint32_t> tri_material;  // per triangle; only filled once a usemtl was seen
    std::vector<std::string> material_names;
    std::unordered_map<std::string, uint32_t> material_index;
    std::vector<SourceLoc> usemtl_locs;  // first use of each name
    std::vector<ObjMaterial> materials;
    std::unordered_set<std::string> warned_keywords;
    bool any_usemtl = false;
    uint32_t current_material = 0;  // index into material_names, valid once any_usemtl
    bool any_vt = false, any_vn = false;
    std::vector<Corner> face;

    detail::LineReader lines(text);
    std::string_view raw;
    while (lines.next(raw)) {
        const uint32_t ln = lines.line_number();
        const std::string_view line = detail::strip_comment(raw);
        Tokenizer tk(line);
        const Token key = tk.next();
        if (key.empty()) continue;
        const std::string_view k = key.text;
        if (k == "v") {
            float v[3];
            if (read_floats(tk, v, 3, 3, k, w, ln, diag, true) == 3) positions.push_back({v[0], v[1], v[2]});
            else positions.push_back({0, 0, 0});  // keep later indices aligned with the file
            // A 4th value (w) or vertex colours may follow; they are ignored.
        } else if (k == "vt") {
            float v[2] = {0, 0};
            if (read_floats(tk, v, 1, 2, k, w, ln, diag, false) < 0) v[0] = v[1] = 0;
            uvs.push_back({v[0], v[1]});
        } else if (k == "vn") {
            float v[3];
            if (read_floats(tk, v, 3, 3, k, w, ln, diag, false) == 3) normals.push_back({v[0], v[1], v[2]});
            else normals.push_back({0, 0, 1});
        } else if (k == "f") {
            face.clear();
            bool ok = true;
            for (Token t = tk.next(); !t.empty(); t = tk.next()) {
                // v, v/vt, v//vn or v/vt/vn
                std::string_view parts[3];
                int np = 0;
                size_t b = 0;
                for (size_t i = 0; i <= t.text.size(); ++i) {
                    if (i == t.text.size() || t.text[i] == '/') {
                        if (np < 3) parts[np] = t.text.substr(b, i - b);
                        ++np;
                        b = i + 1;
                    }
                }
                Corner c{-1, -1, -1};
                int64_t idx = 0;
                if (np > 3 || parts[0].empty() || !detail::parse_int(parts[0], idx)) {
                    diag.error(w.at(ln, t.column), "invalid face vertex " + quoted(t.text) + " (expected v, v/vt, v//vn or v/vt/vn)");
                    ok = false;
                    break;
                }
                if (!resolve_index(idx, positions.size(), c.v)) {
                    diag.error(w.at(ln, t.column), "position index " + std::to_string(idx) + " out of range (" +
                                                       std::to_string(positions.size()) + " positions defined so far)");
                    ok = false;
                    break;
                }
                if (np >= 2 && !parts[1].empty()) {
                    if (!detail::parse_int(parts[1], idx)) {
                        diag.error(w.at(ln, t.column), "invalid face vertex " + quoted(t.text) + " (expected v, v/vt, v//vn or v/vt/vn)");
                        ok = false;
                        break;
                    }
                    if (!resolve_index(idx, uvs.size(), c.vt)) {
                        diag.error(w.at(ln, t.column), "texture coordinate index " + std::to_string(idx) + " out of range (" +
                                                           std::to_string(uvs.size()) + " defined so far)");
                        ok = false;
                        break;
                    }
                }
                if (np == 3) {
                    if (parts[2].empty() || !detail::parse_int(parts[2], idx)) {
                        diag.error(w.at(ln, t.column), "invalid face vertex " + quoted(t.text) + " (expected v, v/vt, v//vn or v/vt/vn)");
                        ok = false;
                        break;
                    }
                    if (!resolve_index(idx, normals.size(), c.vn)) {
                        diag.error(w.at(ln, t.column), "normal index " + std::to_string(idx) + " out of range (" +
                                                           std::to_string(normals.size()) + " defined so far)");
                        ok = false;
                        break;
                    }
                }
                face.push_back(c);
            }
            if (!ok) continue;
            if (face.size() < 3) {
                diag.error(w.at(ln, key.column), "face with " + std::to_string(face.size()) +
                                                     " vertices (a face needs at least 3)");
                continue;
            }
            for (const Corner& c : face) {
                any_vt |= c.vt >= 0;
                any_vn |= c.vn >= 0;
            }
            // Fan triangulation: (0, i, i+1); exact for the convex polygons exporters write.
            for (size_t i = 1; i + 1 < face.size(); ++i) {
                corners.push_back(face[0]);
                corners.push_back(face[i]);
                corners.push_back(face[i + 1]);
                if (any_usemtl) tri_material.push_back(current_material);
            }
        } else if (k == "usemtl") {
            Token n = tk.rest();
            if (!any_usemtl) {
                // Faces so far had no material: give them the "" entry so indices stay per triangle.
                any_usemtl = true;
                if (!corners.empty()) {
                    material_names.push_back("");
                    material_index[""] = 0;
                    usemtl_locs.push_back(w.at(0));
                    tri_material.assign(corners.size() / 3, 0);
                }
            }
            auto [it, inserted] = material_index.try_emplace(std::string(n.text), uint32_t(material_names.size()));
            if (inserted) {
                material_names.emplace_back(n.text);
                usemtl_locs.push_back(w.at(ln, n.empty() ? key.column : n.column));
            }
            current_material = it->second;
        } else if (k == "mtllib") {
            Token f = tk.rest();
            if (f.empty()) { diag.warning(w.at(ln, key.column), "'mtllib' without a file name"); continue; }
            const std::string path = join_path(base_dir, std::string(f.text));
            std::string err;
            auto data = read_whole_file(path, err);
            if (!data) {
                diag.warning(w.at(ln, f.column), "material library not loaded: " + err);
                continue;
            }
            parse_mtl(*data, path, base_dir, materials, diag);
        } else if (k == "o" || k == "g" || k == "s" || k == "l" || k == "p") {
            // Object/group names and smoothing groups do not change the triangles; lines and points
            // have no area to render.
        } else if (warned_keywords.insert(std::string(k)).second) {
            diag.warning(w.at(ln, key.column), "unsupported OBJ statement " + quoted(k) + " ignored");
        }
    }

    for (size_t i = 0; i < material_names.size(); ++i) {
        if (material_names[i].empty()) continue;
        const bool defined = std::any_of(materials.begin(), materials.end(),
                                         [&](const ObjMaterial& m) { return m.name == material_names[i]; });
        if (!defined) {
            std::vector<std::string> known;
            for (const auto& m : materials) known.push_back(m.name);
            std::string hint = closest_match(material_names[i], known);
            diag.warning(usemtl_locs[i], "material " + quoted(material_names[i]) + " is not defined in any mtllib" +
                                             (hint.empty() ? std::string() : "; did you mean " + quoted(hint) + "?"));
        }
    }
    if (diag.error_count() != errors_before) return std::nullopt;

    ObjLoadResult result;
    TriangleMesh& mesh = result.mesh;
    result.materials = std::move(materials);
    mesh.material_names = std::move(material_names);
    mesh.face_material = std::move(tri_material);
    mesh.indices.resize(corners.size());

    if (!any_vt && !any_vn) {
        // Positions only: keep the file's vertex list and numbering as they are.
        mesh.positions = std::move(positions);
        for (size_t i = 0; i < corners.size(); ++i) mesh.indices[i] = uint32_t(corners[i].v);
        return result;
    }

    // One output vertex per distinct (v, vt, vn); the chains hang off the position index so the
    // lookup touches a few entries instead of hashing.
    struct Slot {
        int32_t vt, vn;
        uint32_t out, next;
    };
    constexpr uint32_t none = ~0u;
    std::vector<uint32_t> head(positions.size(), none);
    std::vector<Slot> slots;
    slots.reserve(corners.size() / 2 + 16);
    std::vector<bool> has_normal;
    mesh.positions.reserve(positions.size());
    for (size_t i = 0; i < corners.size(); ++i) {
        const Corner& c = corners[i];
        uint32_t s = head[size_t(c.v)];
        while (s != none && (slots[s].vt != c.vt || slots[s].vn != c.vn)) s = slots[s].next;
        if (s == none) {
            const uint32_t out = uint32_t(mesh.positions.size());
            mesh.positions.push_back(positions[size_t(c.v)]);
            if (any_vt) mesh.uvs.push_back(c.vt >= 0 ? uvs[size_t(c.vt)] : Vec2f{0, 0});
            if (any_vn) {
                mesh.normals.push_back(c.vn >= 0 ? normals[size_t(c.vn)] : Vec3f{0, 0, 0});
                has_normal.push_back(c.vn >= 0);
            }
            slots.push_back({c.vt, c.vn, out, head[size_t(c.v)]});
            s = uint32_t(slots.size() - 1);
            head[size_t(c.v)] = s;
        }
        mesh.indices[i] = slots[s].out;
    }
    if (any_vn) {
        // Vertices without a vn (files that give normals to only some faces) get the
        // area-weighted average of their triangles' geometric normals.
        size_t missing = std::count(has_normal.begin(), has_normal.end(), false);
        if (missing > 0) {
            for (size_t t = 0; t < mesh.indices.size(); t += 3) {
                const uint32_t a = mesh.indices[t], b = mesh.indices[t + 1], c = mesh.indices[t + 2];
                const Vec3f n = cross(mesh.positions[b] - mesh.positions[a], mesh.positions[c] - mesh.positions[a]);
                for (uint32_t v : {a, b, c})
                    if (!has_normal[v]) mesh.normals[v] += n;
            }
            for (size_t v = 0; v < mesh.normals.size(); ++v) {
                if (has_normal[v]) continue;
                const float len = length(mesh.normals[v]);
                mesh.normals[v] = len > 0 ? mesh.normals[v] / len : Vec3f{0, 0, 1};
            }
        }
    }
    return result;
}

std::optional<ObjLoadResult> load_obj(const std::string& path, Diagnostics& diag) {
    std::string err;
    auto data = read_whole_file(path, err);
    if (!data) {
        diag.error(SourceLoc{path, 0, 0, {}}, err);
        return std::nullopt;
    }
    return load_obj_from_string(*data, path, diag, parent_folder(path));
}

}  // namespace neumann
