// Pinhole, thin-lens and orthographic cameras. Besides generating rays they can be connected to from a surface
// point (sample_Wi) and report their importance and its densities (We, pdf_We), which light tracing
// and bidirectional methods need (Veach 1997, ch. 10; pbrt-v3 16.1).
// Conventions: the image's right is forward x up (up x forward when mirrored); fov is the full angle across the shorter side.
// An orthographic camera is a delta in direction (every ray leaves along forward), the mirror image
// of a directional light: a surface point can never be joined to it by a sampled connection, so
// sample_Wi finds none and the integrators that join paths to the camera refuse it
// (integrators/registry.h, camera_support_error).
#pragma once
#include <optional>
#include "math/ray.h"
#include "math/spectrum.h"
#include "math/frame.h"

namespace neumann {

enum class Projection { Perspective, Orthographic };

struct CameraDesc {
    Projection projection = Projection::Perspective;
    Vec3f position{0, 0, 0};
    Vec3f look_at{0, 0, -1};
    Vec3f up{0, 1, 0};
    float fov_deg = 40;      // perspective
    float ortho_extent = 2;  // orthographic: the view's size in world units across the image's shorter side
    int width = 512, height = 512;
    float aperture_radius = 0;  // 0 = pinhole
    float focus_distance = 1;
    // The image's right is up x forward instead of forward x up: the mirror image, as pbrt's
    // left-handed camera space sees a scene (scene_file/pbrt/).
    bool mirrored = false;
};

struct CameraWiSample {
    Spectrum importance;  // We of the connecting ray
    Vec3f wi;             // unit, from the reference point toward the lens
    float distance;
    float pdf_w;          // solid-angle density at the reference point of choosing this lens point
    Vec2f raster;         // where on the film (pixels, continuous) the connection lands
    Vec3f p_lens;
};

class Camera {
  public:
    Camera() = default;
    explicit Camera(const CameraDesc& desc);

    /// Ray through raster position (continuous pixel coordinates, (0,0) top-left) with lens sample u_lens.
    Ray generate_ray(Vec2f raster, Vec2f u_lens) const;
    /// Importance of a ray leaving the lens at p_lens in direction dir (unit); raster receives its
    /// film position. Zero when it misses the film.
    Spectrum We(const Vec3f& p_lens, const Vec3f& dir, Vec2f* raster = nullptr) const;
    /// Position (area) and direction (solid angle) densities of generating that ray.
    void pdf_We(const Vec3f& dir, float& pdf_pos_a, float& pdf_dir_w) const;
    /// Connects a reference point to a sampled lens point; nullopt when it falls outside the film.
    std::optional<CameraWiSample> sample_Wi(const Vec3f& ref_p, Vec2f u_lens) const;
    /// Film position of a direction seen from the lens centre; false when outside the image.
    bool raster_of(const Vec3f& p_lens, const Vec3f& dir, Vec2f& raster) const;

    int width() const { return desc_.width; }
    int height() const { return desc_.height; }
    const CameraDesc& desc() const { return desc_; }
    const Vec3f& position() const { return desc_.position; }
    const Vec3f& forward() const { return frame_.n; }
    bool is_pinhole() const { return !is_orthographic() && desc_.aperture_radius <= 0; }
    bool is_orthographic() const { return desc_.projection == Projection::Orthographic; }
    /// Whether generate_ray reads its lens sample (a thin lens does; a pinhole and an orthographic
    /// camera do not).
    bool reads_lens_sample() const { return !is_orthographic() && !is_pinhole(); }

  private:
    CameraDesc desc_;
    Frame frame_;         // s = right, t = up, n = forward (world)
    float half_w_ = 1, half_h_ = 1;   // image plane extent at distance 1 (orthographic: in world units)
    float lens_area_ = 1;
};

}  // namespace neumann
