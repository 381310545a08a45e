#include "integrators/pixel_integrator.h"

#include <chrono>
#include <mutex>

#include "core/parallel.h"
#include "core/process_group.h"
#include "film/film.h"
#include "film/filter.h"
#include "integrators/pass_planner.h"
#include "integrators/pixel_layers.h"
#include "integrators/splat_recorder.h"

namespace neumann {

Spectrum CameraPathIntegrator::sample_pixel(int x, int y, int, Sampler& sampler, PixelContext& ctx) const {
    Vec2f offset = ctx.filter.sample_offset(sampler.get_pixel_2d());
    // A pinhole or orthographic camera does not read the lens sample: skipped, not computed.
    Vec2f lens{0, 0};
    if (ctx.scene.camera.reads_lens_sample()) lens = sampler.get_2d();
    else sampler.skip(2);
    Ray ray = ctx.scene.camera.generate_ray({float(x) + 0.5f + offset.x, float(y) + 0.5f + offset.y}, lens);
    ++ctx.counters.rays;
    return Li(ctx.scene, ray, sampler, ctx.options, ctx.counters);
}

Spectrum LightPathIntegrator::sample_pixel(int x, int y, int index, Sampler& sampler, PixelContext& ctx) const {
    // The pixel slot only numbers the path (its sampler is keyed by the same slot).
    const uint64_t path = uint64_t(uint32_t(y)) * uint64_t(uint32_t(ctx.scene.camera.width())) + uint64_t(uint32_t(x));
    trace_light_path(path, index, sampler, ctx);
    return Spectrum(0.0f);
}

void PixelIntegrator::begin_pass(const Scene&, const RenderOptions&, const PassInfo&) const {}
void PixelIntegrator::end_pass(const Scene&, const RenderOptions&, const PassInfo&) const {}

double PixelIntegrator::light_splat_samples(const Scene& scene, const RenderOptions& options, int spp) {
    // Light paths start from the window's sample slots only, and splats from all of them may land
    // anywhere: a crop traces window/image as many, so each counts that much more.
    const int w = scene.camera.width(), h = scene.camera.height();
    const CropWindow window = render_window(options.crop, w, h);
    return double(spp) * (double(window.width()) * double(window.height())) / (double(w) * double(h));
}

RenderResult PixelIntegrator::render(const Scene& scene, const RenderOptions& options) const {
    using clock = std::chrono::steady_clock;
    const auto start = clock::now();
    auto elapsed = [&] { return std::chrono::duration<double>(clock::now() - start).count(); };
    auto cancelled = [&] { return options.cancel && options.cancel->load(std::memory_order_relaxed); };

    // With a crop, the films cover the window only, while samples keep the pixel coordinates of the
    // whole image (so a crop is bit for bit that window of the full render).
    const int full_width = scene.camera.width(), full_height = scene.camera.height();
    const CropWindow window = render_window(options.crop, full_width, full_height);
    const int width = window.width(), height = window.height();
    constexpr int tile = 16;
    const int tiles_x = (width + tile - 1) / tile, tiles_y = (height + tile - 1) / tile;
    const int64_t tile_count = int64_t(tiles_x) * tiles_y;
    // Film coordinates of tile t, [x0, x1) x [y0, y1); the image's are (window.x0 + x, window.y0 + y).
    auto tile_rect = [&](int64_t t) {
        const int x0 = int(t % tiles_x) * tile, y0 = int(t / tiles_x) * tile;
        return CropWindow{x0, y0, std::min(x0 + tile, width), std::min(y0 + tile, height)};
    };
    // A distributed render: rank r renders the tiles t with t % ranks == r, every sample of them,
    // so each pixel's samples are still summed by one process in one order; rank 0 applies every
    // rank's splats in the one-process order and gathers the tiles' sums at the end.
    const ProcessGroup* group = distributed(options.group) ? options.group : nullptr;
    const int rank = group ? group->rank() : 0, ranks = group ? group->size() : 1;
    const int64_t owned_tiles = tile_count > rank ? (tile_count - rank + ranks - 1) / ranks : 0;
    PassPlanner planner(options, max_pass_samples());
    const int sampler_spp = planner.unbounded() ? 1024 : planner.target();

    Film film(width, height);
    const LayerLayout layout = layer_layout(options.layers);
    const std::vector<std::string> own_layers = sample_layer_names();
    const int own_count = int(own_layers.size());
    const int channel_count = layout.count + own_count;  // the integrator's own layers after the driver's
    if (channel_count > 0) film.enable_channels(channel_count);
    film.enable_saves();
    std::vector<Film*> films{&film};
    for (Film* f : extra_splat_films()) films.push_back(f);
    const PixelFilter filter(options.filter);
    std::vector<PathCounters> counters(size_t(max_thread_index()) + 1);
    std::vector<SplatRecorder> splats{static_cast<size_t>(tile_count)};
    std::vector<uint8_t> touched(static_cast<size_t>(tile_count), uint8_t(0));
    RenderResult result;
    int spp_done = 0;
    int pass_index = 0;

    // Checkpoints: the films, the samples done and the integrator's own state; the samplers
    // are keyed by (seed, pixel, sample index), so nothing else is needed to continue.
    auto save = [&] {
        StateWriter w;
        w.tag("pixel-driver");
        w.tag(name());
        w.put(int32_t(spp_done));
        w.put(int32_t(pass_index));
        w.put(uint64_t(films.size()));
        for (const Film* f : films) f->save(w);
        uint64_t rays = 0, invalid = 0;
        for (const auto& c : counters) { rays += c.rays; invalid += c.invalid; }
        w.put(rays);
        w.put(invalid);
        save_state(w);
        options.checkpoint->write(w.take(), spp_done);
    };
    if (options.resume) {
        StateReader r(*options.resume);
        bool ok = r.expect("pixel-driver") && r.expect(name());
        spp_done = r.get<int32_t>();
        pass_index = r.get<int32_t>();
        ok = ok && r.get<uint64_t>() == films.size();
        for (Film* f : films) ok = ok && f->load(r);
        counters[0].rays = r.get<uint64_t>();
        counters[0].invalid = r.get<uint64_t>();
        ok = ok && load_state(r) && r.ok() && r.at_end() && spp_done >= 0 && spp_done <= planner.target();
        if (!ok) {
            result.error = "the checkpoint's state does not fit this render";
            result.image = Image(width, height);
            return result;
        }
    }
    double last_checkpoint_s = 0;

    // Progress, also from inside long passes (a tile that finishes reports when a second has passed).
    std::mutex progress_mutex;
    double last_report_s = -1;
    std::string status;  // pass_status() after the last finished pass
    auto report = [&](double spp_progress) {
        if (!options.progress) return;
        const RenderProgress p = make_progress(options, elapsed(), spp_done, spp_progress, double(width) * height, status);
        last_report_s = p.elapsed_s;
        options.progress(p);
    };

    // A distributed pass's splats: every rank's recorders of its tiles to rank 0, which then
    // holds the recorders of all tiles (and applies them as one process would).
    auto gather_splats = [&]() -> bool {
        StateWriter w;
        if (rank != 0)
            for (int64_t t = rank; t < tile_count; t += ranks) {
                if (splats[size_t(t)].empty()) continue;
                w.put(t);
                splats[size_t(t)].save(w);
                splats[size_t(t)].release();
            }
        const std::vector<std::string> parts = group->gather(w.bytes());
        if (rank != 0) return true;
        for (int64_t t = 0; t < tile_count; ++t)
            if (t % ranks != 0) splats[size_t(t)].release();
        const size_t pixels = size_t(width) * size_t(height);
        for (size_t from = 1; from < parts.size(); ++from) {
            StateReader r(parts[from]);
            while (!r.at_end()) {
                const int64_t t = r.get<int64_t>();
                if (!r.ok() || t < 0 || t >= tile_count || t % ranks != int64_t(from) || !splats[size_t(t)].load(r, pixels))
                    return false;
            }
        }
        return true;
    };
    // At the end: the camera-sample sums and the integrator's per-pixel state of every tile to
    // rank 0.
    auto gather_tiles = [&]() -> bool {
        StateWriter w;
        if (rank != 0)
            for (int64_t t = rank; t < tile_count; t += ranks) {
                const CropWindow r = tile_rect(t);
                w.put(t);
                film.export_rect(w, r.x0, r.y0, r.x1, r.y1);
                save_pixel_state(w, r.x0, r.y0, r.x1, r.y1);
            }
        const std::vector<std::string> parts = group->gather(w.bytes());
        for (size_t from = 1; from < parts.size(); ++from) {
            StateReader r(parts[from]);
            while (!r.at_end()) {
                const int64_t t = r.get<int64_t>();
                if (!r.ok() || t < 0 || t >= tile_count || t % ranks != int64_t(from)) return false;
                const CropWindow b = tile_rect(t);
                if (!film.import_rect(r, b.x0, b.y0, b.x1, b.y1) || !load_pixel_state(r, b.x0, b.y0, b.x1, b.y1) || !r.ok())
                    return false;
            }
        }
        return true;
    };

    for (;;) {
        const int n = decide_next_pass(planner, options, spp_done, elapsed(), cancelled());
        if (n == 0) break;
        if (n < 0) { result.cancelled = true; break; }
        const int first = spp_done;
        const auto pass_start = clock::now();
        const PassInfo pass{pass_index, first, n};
        begin_pass(scene, options, pass);
        std::fill(touched.begin(), touched.end(), uint8_t(0));
        for (Film* f : films) f->save_splats();
        // Tiles are handed out in order. With one sample per pixel in the pass (large images),
        // each tile's splats are applied as soon as every tile before it is done, so the memory
        // they take stays small; with more, the order (sample, tile, pixel) needs the whole pass.
        const bool apply_as_tiles_finish = n == 1 && !group;
        std::atomic<int64_t> next_tile{0}, tiles_done{0};
        std::atomic<bool> interrupted{false};
        std::mutex apply_mutex;
        std::vector<uint8_t> finished(size_t(tile_count), uint8_t(0));
        int64_t applied = 0;
        auto render_tile = [&](int64_t t) {
            PathCounters& c = counters[size_t(this_thread_index())];
            const CropWindow rect = tile_rect(t);
            const int x0 = rect.x0, y0 = rect.y0, x1 = rect.x1, y1 = rect.y1;
            SplatRecorder& rec = splats[size_t(t)];
            rec.begin(window, (x1 - x0) * (y1 - y0), n, options.clamp);
            film.save_rect(x0, y0, x1, y1);
            touched[size_t(t)] = 1;
            Sampler sampler(options.sampler, sampler_spp, options.seed);
            PixelContext ctx{scene, options, filter, rec, c, sampler_spp};
            // The layers look at the camera ray from a sampler of their own with the same keys: the
            // ray of the default sample_pixel (and BDPT's), whatever the integrator does with its
            // own sampler, and the image stays bit for bit what it is without layers.
            Sampler layer_sampler(options.sampler, sampler_spp, options.seed);
            std::vector<double> layer_values(size_t(channel_count), 0.0);
            if (own_count > 0) ctx.sample_layers = layer_values.data() + layout.count;
            for (int y = y0; y < y1; ++y)
                for (int x = x0; x < x1; ++x) {
                    // Checked per pixel, so that Ctrl-C is answered within a fraction of a second
                    // at any resolution; the unfinished pass is then dropped as a whole.
                    if (cancelled()) { interrupted.store(true, std::memory_order_relaxed); return; }
                    const int px = window.x0 + x, py = window.y0 + y;
                    for (int s = first; s < first + n; ++s) {
                        rec.next_sample();
                        if (own_count > 0) std::fill(layer_values.begin() + layout.count, layer_values.end(), 0.0);
                        sampler.start_pixel_sample(px, py, s);
                        Spectrum L = sample_pixel(px, py, s, sampler, ctx);
                        if (!L.is_valid()) { ++c.invalid; L = Spectrum(0.0f); }
                        L = clamp_max_component(L, options.clamp);  // splats: clamped by the recorder
                        film.add_sample(x, y, L);
                        if (channel_count == 0) continue;
                        if (layout.first_hit) {
                            layer_sampler.start_pixel_sample(px, py, s);
                            const Vec2f offset = filter.sample_offset(layer_sampler.get_pixel_2d());
                            const Vec2f lens = layer_sampler.get_2d();
                            const Ray ray = scene.camera.generate_ray(
                                {float(px) + 0.5f + offset.x, float(py) + 0.5f + offset.y}, lens);
                            ++c.rays;
                            first_hit_values(scene, ray, layout, layer_values.data());
                        }
                        if (layout.squares >= 0)
                            for (int k = 0; k < 3; ++k) layer_values[layout.squares + k] = double(L[k]) * double(L[k]);
                        film.add_channels(x, y, layer_values.data());
                    }
                }
            rec.finish();
            if (apply_as_tiles_finish) {
                std::lock_guard<std::mutex> lock(apply_mutex);
                finished[size_t(t)] = 1;
                for (; applied < tile_count && finished[size_t(applied)]; ++applied) {
                    splats[size_t(applied)].apply_sample(0, films.data(), films.size());
                    splats[size_t(applied)].release();
                }
            }
            const int64_t done = tiles_done.fetch_add(1) + 1;
            if (options.progress && progress_mutex.try_lock()) {
                std::lock_guard<std::mutex> lock(progress_mutex, std::adopt_lock);
                if (elapsed() - last_report_s >= 1.0) report(first + double(n) * double(done) / double(owned_tiles));
            }
        };
        parallel_for(0, thread_count(), [&](int64_t) {
            for (;;) {
                if (interrupted.load(std::memory_order_relaxed)) return;
                const int64_t t = rank + next_tile.fetch_add(1) * ranks;
                if (t >= tile_count) return;
                render_tile(t);
            }
        });
        // A pass interrupted on any rank is dropped on all.
        const bool dropped = any_rank(group, interrupted.load());
        if (dropped) {
            // Leave the films as the last finished pass left them.
            for (int64_t t = 0; t < tile_count; ++t) {
                splats[size_t(t)].release();
                if (!touched[size_t(t)]) continue;
                const CropWindow r = tile_rect(t);
                film.restore_rect(r.x0, r.y0, r.x1, r.y1);
            }
            for (Film* f : films) f->restore_splats();
            result.cancelled = true;
            break;
        }
        if (group && !gather_splats()) {
            // Only rank 0 sees this; its caller ends the group (the others wait for the next pass).
            result.error = "a rank sent splats that do not fit this render";
            result.image = Image(width, height);
            return result;
        }
        if (!apply_as_tiles_finish && writes_results(group)) {
            // Splats in the fixed order (sample, tile, pixel, creation); see splat_recorder.h.
            bool any_splats = false;
            for (const SplatRecorder& rec : splats) any_splats |= !rec.empty();
            if (any_splats)
                for (int s = 0; s < n; ++s)
                    for (const SplatRecorder& rec : splats)
                        if (!rec.empty()) rec.apply_sample(s, films.data(), films.size());
        }
        end_pass(scene, options, pass);
        status = pass_status();
        ++pass_index;
        planner.finished(n, std::chrono::duration<double>(clock::now() - pass_start).count());
        spp_done += n;
        report(double(spp_done));
        if (options.checkpoint && options.checkpoint->every_s > 0 &&
            elapsed() - last_checkpoint_s >= options.checkpoint->every_s) {
            save();
            last_checkpoint_s = elapsed();
        }
        if (options.pass_finished) {
            const RenderProgress p = make_progress(options, elapsed(), spp_done, spp_done, double(width) * height, status);
            options.pass_finished(p, [&] {
                Image image = film.develop(light_splat_samples(scene, options, spp_done));
                complete_image(image);
                return image;
            });
        }
    }

    if (options.checkpoint) save();  // at the end, and after Ctrl-C (the finished passes)
    if (group) {
        if (!gather_tiles()) result.error = "a rank sent tiles that do not fit this render";
        uint64_t sums[2] = {0, 0};
        for (const auto& c : counters) { sums[0] += c.rays; sums[1] += c.invalid; }
        group->sum_to_root(sums, 2);
        for (auto& c : counters) c = PathCounters{};
        counters[0].rays = sums[0];
        counters[0].invalid = sums[1];
    }
    result.image = film.develop(light_splat_samples(scene, options, std::max(spp_done, 1)));
    complete_image(result.image);
    if (layout.count > 0) result.layers = develop_layers(film, layout, spp_done);
    {
        const size_t pixels = size_t(width) * size_t(height);
        const double n = double(std::max(spp_done, 1));
        for (int k = 0; k < own_count; ++k) {
            ImageChannel c{own_layers[size_t(k)], std::vector<float>(pixels)};
            for (size_t i = 0; i < pixels; ++i) c.values[i] = float(film.channel_sum(i, layout.count + k) / n);
            result.layers.push_back(std::move(c));
        }
    }
    result.spp = spp_done;
    result.seconds = elapsed();
    result.samples = uint64_t(spp_done) * uint64_t(width) * uint64_t(height);
    for (const auto& c : counters) { result.rays += c.rays; result.invalid_samples += c.invalid; }
    return result;
}

}  // namespace neumann
