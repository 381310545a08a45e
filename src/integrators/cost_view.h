// The traversal-cost view: what the acceleration structure did for each pixel's camera rays (or
// whole path-tracer walks), counted inside its traversal kernels (Accel::intersect_counted):
// nodes visited, boxes and triangles tested, kD-tree cells entered. One EXR layer per counter
// (cost.nodes, cost.boxes, cost.triangles, cost.cells: means over the pixel's samples) and, as
// the image, a heat map of one of them with a colour bar and its scale. docs/acceleration_costs.md.
#pragma once
#include <string>
#include "integrators/params.h"
#include "integrators/pixel_integrator.h"

namespace neumann {

class CostIntegrator : public PixelIntegrator {
  public:
    static ParamSpec params();
    explicit CostIntegrator(const ParamSet& p = ParamSet(params()));
    const char* name() const override { return "cost"; }
    RenderResult render(const Scene& scene, const RenderOptions& options) const override;
    bool false_color_image() const override { return true; }

    /// The camera ray of sample `index` of pixel (x, y), the sampler positioned there: the ray
    /// every camera-path integrator traces first (so the cost view counts the rays they trace).
    static Ray camera_ray(const Scene& scene, const PixelFilter& filter, int x, int y, Sampler& sampler);

    /// The counts of one camera sample: the camera ray's closest-hit traversal, and with `path`
    /// the walk a path tracer makes from it (closest hits and shadow rays, up to max_depth
    /// scattering events, no Russian roulette). Adds the rays traced to rays.
    static TraversalCounts sample_counts(const Scene& scene, const Ray& camera_ray, Sampler& sampler, bool path,
                                         int max_depth, uint64_t& rays);

  protected:
    Spectrum sample_pixel(int x, int y, int index, Sampler& sampler, PixelContext& ctx) const override;
    std::vector<std::string> sample_layer_names() const override;
    void begin_pass(const Scene& scene, const RenderOptions& options, const PassInfo& pass) const override;
    void complete_image(Image& image) const override;

  private:
    int counter_;       // the counter the image shows: 0 nodes, 1 boxes, 2 triangles, 3 cells
    bool path_;
    float scale_max_;   // 0: the image's largest mean
    bool color_bar_;
    mutable std::string accel_name_;  // of the scene being rendered, for the label (set per pass)
};

}  // namespace neumann
