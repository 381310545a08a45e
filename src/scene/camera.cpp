#include "scene/camera.h"

#include "math/warps.h"

namespace neumann {

Camera::Camera(const CameraDesc& desc) : desc_(desc) {
    Vec3f forward = normalize(desc.look_at - desc.position);
    Vec3f right = normalize(cross(forward, desc.up));
    Vec3f up = cross(right, forward);
    frame_ = Frame(desc.mirrored ? -right : right, up, forward);
    float half_short = is_orthographic() ? 0.5f * desc.ortho_extent : std::tan(radians(desc.fov_deg) * 0.5f);
    float aspect = float(desc.width) / float(desc.height);
    if (aspect >= 1) { half_h_ = half_short; half_w_ = half_short * aspect; }
    else { half_w_ = half_short; half_h_ = half_short / aspect; }
    lens_area_ = is_pinhole() || is_orthographic() ? 1.0f : pi * sqr(desc.aperture_radius);
}

Ray Camera::generate_ray(Vec2f raster, Vec2f u_lens) const {
    float sx = (2 * raster.x / float(desc_.width) - 1) * half_w_;
    float sy = (1 - 2 * raster.y / float(desc_.height)) * half_h_;
    Vec3f dir_cam{sx, sy, 1};
    Vec3f origin_cam{0, 0, 0};
    if (is_orthographic()) {
        // Parallel rays: the raster position moves the origin, not the direction.
        origin_cam = {sx, sy, 0};
        dir_cam = {0, 0, 1};
    } else if (!is_pinhole()) {
        Vec2f d = square_to_disk_concentric(u_lens) * desc_.aperture_radius;
        Vec3f focus = dir_cam * desc_.focus_distance;  // on the plane of focus (z = focus distance)
        origin_cam = {d.x, d.y, 0};
        dir_cam = focus - origin_cam;
    }
    Ray r;
    r.o = desc_.position + frame_.to_world(origin_cam);
    r.d = normalize(frame_.to_world(dir_cam));
    return r;
}

bool Camera::raster_of(const Vec3f& p_lens, const Vec3f& dir, Vec2f& raster) const {
    Vec3f d = frame_.to_local(dir);
    if (d.z <= 0) return false;
    Vec3f lens = frame_.to_local(p_lens - desc_.position);
    if (is_orthographic()) {
        // The film is the lens plane itself; only the forward direction carries importance (a
        // delta), so any other direction is outside the image.
        if (d.z < 1 - 1e-5f) return false;
        raster.x = (lens.x / half_w_ + 1) * 0.5f * float(desc_.width);
        raster.y = (1 - lens.y / half_h_) * 0.5f * float(desc_.height);
        return raster.x >= 0 && raster.x < float(desc_.width) && raster.y >= 0 && raster.y < float(desc_.height);
    }
    // The point on the plane of focus the ray passes through, projected back through the lens centre.
    float dist = is_pinhole() ? 1.0f : desc_.focus_distance;
    float t = dist / d.z;
    Vec3f focus = Vec3f(lens.x, lens.y, 0) + d * t;
    float sx = focus.x / dist, sy = focus.y / dist;
    raster.x = (sx / half_w_ + 1) * 0.5f * float(desc_.width);
    raster.y = (1 - sy / half_h_) * 0.5f * float(desc_.height);
    return raster.x >= 0 && raster.x < float(desc_.width) && raster.y >= 0 && raster.y < float(desc_.height);
}

Spectrum Camera::We(const Vec3f& p_lens, const Vec3f& dir, Vec2f* raster) const {
    Vec2f r;
    if (!raster_of(p_lens, dir, r)) return {};
    if (raster) *raster = r;
    float cos_theta = dot(dir, frame_.n);
    float film_area = 4 * half_w_ * half_h_;  // image plane area at distance 1
    // Orthographic: W = delta(dir - forward) / A_film with the delta left out, as for delta lights.
    if (is_orthographic()) return Spectrum(1.0f / film_area);
    // W = 1 / (A_film * A_lens * cos^4): the importance that makes each pixel's measurement the
    // average radiance over its solid angle (pbrt-v3 eq. 16.3).
    return Spectrum(1.0f / (film_area * lens_area_ * sqr(sqr(cos_theta))));
}

void Camera::pdf_We(const Vec3f& dir, float& pdf_pos_a, float& pdf_dir_w) const {
    float cos_theta = dot(dir, frame_.n);
    Vec2f r;
    if (cos_theta <= 0 || !raster_of(desc_.position, dir, r)) { pdf_pos_a = pdf_dir_w = 0; return; }
    float film_area = 4 * half_w_ * half_h_;
    if (is_orthographic()) {  // uniform on the film (world area), a delta in direction (density 1 by convention)
        pdf_pos_a = 1 / film_area;
        pdf_dir_w = 1;
        return;
    }
    pdf_pos_a = 1 / lens_area_;
    pdf_dir_w = 1 / (film_area * cos_theta * cos_theta * cos_theta);
}

std::optional<CameraWiSample> Camera::sample_Wi(const Vec3f& ref_p, Vec2f u_lens) const {
    // No sampled direction reaches a camera whose importance is a delta in direction.
    if (is_orthographic()) return std::nullopt;
    Vec3f p_lens = desc_.position;
    if (!is_pinhole()) {
        Vec2f d = square_to_disk_concentric(u_lens) * desc_.aperture_radius;
        p_lens = desc_.position + frame_.to_world(Vec3f(d.x, d.y, 0));
    }
    Vec3f to_lens = p_lens - ref_p;
    float dist2 = length_squared(to_lens);
    if (dist2 == 0) return std::nullopt;
    float dist = std::sqrt(dist2);
    Vec3f wi = to_lens / dist;
    Vec2f raster;
    Spectrum we = We(p_lens, -wi, &raster);
    if (we.is_black()) return std::nullopt;
    float cos_lens = std::abs(dot(wi, frame_.n));
    CameraWiSample s;
    s.importance = we;
    s.wi = wi;
    s.distance = dist;
    s.pdf_w = dist2 / (cos_lens * lens_area_);
    s.raster = raster;
    s.p_lens = p_lens;
    return s;
}

}  // namespace neumann
