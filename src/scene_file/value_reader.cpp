#include "scene_file/value_reader.h"

namespace neumann {

Transform read_transform(ValueReader& r, const Value& v, const std::string& path) {
    if (!r.expect_object(v, path, "'transform'")) return {};
    Transform scale, rotate, translate, matrix;
    if (const Value* s = v.find("scale")) {
        std::string p = member_path(path, "scale");
        if (s->is_number()) {
            auto n = r.number(*s, p);
            if (n && *n != 0) scale = Transform::scale(Vec3f(*n));
            else if (n) r.error(*s, p, "scale must not be zero");
        } else if (auto sv = r.vec3(*s, p)) {
            if (sv->x == 0 || sv->y == 0 || sv->z == 0) r.error(*s, p, "scale must not be zero");
            else scale = Transform::scale(*sv);
        }
    }
    auto one_rotation = [&](const Value& rv, const std::string& p) -> Transform {
        if (!r.expect_object(rv, p, "a rotation")) return {};
        auto axis = r.get_vec3(rv, "axis", p, true);
        float angle = r.get_float(rv, "angle", p, 0);
        if (!rv.find("angle")) r.error(rv, p, "missing required key 'angle' (degrees)");
        r.check_keys(rv, p, "a rotation", {"axis", "angle"});
        if (!axis) return {};
        if (length_squared(*axis) == 0) { r.error(rv, member_path(p, "axis"), "rotation axis must not be zero"); return {}; }
        return Transform::rotate(angle, *axis);
    };
    if (const Value* rv = v.find("rotate")) {
        std::string p = member_path(path, "rotate");
        if (rv->is_array()) {
            for (size_t i = 0; i < rv->array.size(); ++i) rotate = one_rotation(rv->array[i], index_path(p, i)) * rotate;
        } else {
            rotate = one_rotation(*rv, p);
        }
    }
    if (auto t = r.get_vec3(v, "translate", path, false)) translate = Transform::translate(*t);
    if (const Value* m = v.find("matrix")) {
        std::string p = member_path(path, "matrix");
        if (!m->is_array() || m->array.size() != 16) {
            r.error(*m, p, "'matrix' must be an array of 16 numbers (row-major 4x4)");
        } else {
            Mat4 mm;
            bool ok = true;
            for (size_t i = 0; i < 16; ++i) {
                auto n = r.number(m->array[i], index_path(p, i));
                if (!n) { ok = false; break; }
                mm.m[i / 4][i % 4] = *n;
            }
            if (ok) {
                auto inv = mm.inverse();
                if (!inv) r.error(*m, p, "'matrix' is singular");
                else matrix = Transform(mm, *inv);
            }
        }
    }
    r.check_keys(v, path, "'transform'", {"scale", "rotate", "translate", "matrix"});
    return translate * rotate * scale * matrix;
}

}  // namespace neumann
