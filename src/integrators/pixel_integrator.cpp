#include "integrators/pixel_integrator.h"

#include <chrono>

#include "core/parallel.h"
#include "film/film.h"
#include "film/filter.h"

namespace neumann {

Spectrum PixelIntegrator::sample_pixel(int x, int y, int, Sampler& sampler, PixelContext& ctx) const {
    Vec2f offset = ctx.filter.sample_offset(sampler.get_pixel_2d());
    Vec2f lens = sampler.get_2d();
    Ray ray = ctx.scene.camera.generate_ray({float(x) + 0.5f + offset.x, float(y) + 0.5f + offset.y}, lens);
    ++ctx.counters.rays;
    return Li(ctx.scene, ray, sampler, ctx.options, ctx.counters);
}

RenderResult PixelIntegrator::render(const Scene& scene, const RenderOptions& options) const {
    using clock = std::chrono::steady_clock;
    const auto start = clock::now();
    auto elapsed = [&] { return std::chrono::duration<double>(clock::now() - start).count(); };

    const int width = scene.camera.width(), height = scene.camera.height();
    constexpr int tile = 16;
    const int tiles_x = (width + tile - 1) / tile, tiles_y = (height + tile - 1) / tile;
    const bool timed = options.time_budget_s > 0;
    const int spp_target = options.spp > 0 ? options.spp : (timed ? (1 << 30) : 1);

    Film film(width, height);
    const PixelFilter filter(scene.settings.filter);
    std::vector<PathCounters> counters(size_t(max_thread_index()) + 1);
    RenderResult result;
    int spp_done = 0;
    int pass_spp = 1;
    double last_pass_s = 0;

    while (spp_done < spp_target) {
        if (options.cancel && options.cancel->load()) { result.cancelled = true; break; }
        int n = std::min(pass_spp, spp_target - spp_done);
        if (timed && spp_done > 0) {
            // Finish whole passes only: start this one when it is predicted to end inside the budget.
            double per_sample = last_pass_s / double(std::max(1, pass_spp));
            double left = options.time_budget_s - elapsed();
            int affordable = int(left / std::max(per_sample, 1e-9));
            if (affordable < 1) break;
            n = std::min(n, affordable);
        }
        const int first = spp_done;
        const auto pass_start = clock::now();
        parallel_for(0, int64_t(tiles_x) * tiles_y, [&](int64_t t) {
            PathCounters& c = counters[size_t(this_thread_index())];
            const int sampler_spp = spp_target == (1 << 30) ? 1024 : spp_target;
            Sampler sampler(scene.settings.sampler, sampler_spp, options.seed);
            PixelContext ctx{scene, options, filter, film, c, sampler_spp};
            const int x0 = int(t % tiles_x) * tile, y0 = int(t / tiles_x) * tile;
            for (int y = y0; y < std::min(y0 + tile, height); ++y)
                for (int x = x0; x < std::min(x0 + tile, width); ++x)
                    for (int s = first; s < first + n; ++s) {
                        sampler.start_pixel_sample(x, y, s);
                        Spectrum L = sample_pixel(x, y, s, sampler, ctx);
                        if (!L.is_valid()) { ++c.invalid; L = Spectrum(0.0f); }
                        film.add_sample(x, y, L);
                    }
        });
        last_pass_s = std::chrono::duration<double>(clock::now() - pass_start).count();
        last_pass_s = std::max(last_pass_s, 1e-6);
        spp_done += n;
        pass_spp = n;
        // Grow passes towards ~0.5 s each: responsive to Ctrl-C, cheap in overhead.
        if (last_pass_s < 0.25) pass_spp = std::min(pass_spp * 2, 4096);
        else if (last_pass_s > 1.0 && pass_spp > 1) pass_spp = std::max(1, pass_spp / 2);
        if (options.progress) {
            RenderProgress p;
            p.elapsed_s = elapsed();
            p.spp_done = spp_done;
            p.samples_per_second = double(spp_done) * width * height / std::max(p.elapsed_s, 1e-9);
            double f_spp = options.spp > 0 ? double(spp_done) / options.spp : 0;
            double f_time = timed ? p.elapsed_s / options.time_budget_s : 0;
            p.fraction = std::min(1.0, std::max(f_spp, f_time));
            p.eta_s = p.fraction > 0 ? p.elapsed_s * (1 - p.fraction) / p.fraction : 0;
            options.progress(p);
        }
    }

    result.image = film.develop(std::max(spp_done, 1));  // splats: divided by the passes' samples per pixel
    result.spp = spp_done;
    result.seconds = elapsed();
    result.samples = uint64_t(spp_done) * uint64_t(width) * uint64_t(height);
    for (const auto& c : counters) { result.rays += c.rays; result.invalid_samples += c.invalid; }
    return result;
}

}  // namespace neumann
