// The primary-sample-space state of a Metropolis chain (Kelemen, Szirmay-Kalos, Antal & Csonka
// 2002): the uniforms a path sample consumed, in three streams (camera subpath, light subpath,
// connections), mutated lazily. A number is only brought up to date when a path reads it: a large
// step since it was last read makes it a fresh uniform, and each small step since then perturbs it
// once, so a chain pays for the numbers its paths use, not for the longest path it ever made.
// Every number changed by a proposal keeps a backup, so a rejection puts the state back exactly.
// The streams are SampleStreams (integrators/sample_streams.h): the BDPT walks run on them as is.
#pragma once
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>
#include "core/state_io.h"
#include "math/constants.h"
#include "math/rng.h"
#include "math/vec.h"

namespace neumann {

enum class SmallStep : uint8_t {
    Exponential,  // Kelemen et al.: |d| = s2 exp(-log(s2 / s1) u), s1 = s2 / 64, random sign
    Gaussian,     // d ~ N(0, sigma^2); n steps at once are one N(0, n sigma^2)
};

/// Symmetric perturbations on the unit circle [0, 1) (wrapped, so that the proposal density of
/// x -> y equals that of y -> x).
struct Perturbation {
    SmallStep kind = SmallStep::Exponential;
    float size = 1.0f / 64;  // s2 for Exponential, sigma for Gaussian
    float test_drift = 0;    // added to every step: an asymmetric proposal, for negative controls only

    static float wrap(float x) {
        x -= std::floor(x);
        return x < 1.0f ? x : 0.0f;  // x - floor(x) can round up to 1
    }
    /// x after `steps` small steps (steps >= 1), drawing from rng; `spare` holds the second normal
    /// of the last Box-Muller pair (NaN: none).
    float apply(float x, int64_t steps, Pcg32& rng, float& spare) const {
        if (kind == SmallStep::Gaussian) {
            const float sigma = steps == 1 ? size : size * std::sqrt(float(steps));
            return wrap(x + sigma * gaussian(rng, spare) + test_drift * float(steps));
        }
        const float s2 = size, log_ratio = std::log(64.0f);
        for (int64_t i = 0; i < steps; ++i) {
            const float u = rng.next_float();
            const float d = s2 * std::exp(-log_ratio * rng.next_float());
            x = wrap((u < 0.5f ? x + d : x - d) + test_drift);
        }
        return x;
    }
    /// A standard normal: two from two uniforms (Box-Muller), the second kept in `spare` for the
    /// next call.
    static float gaussian(Pcg32& rng, float& spare) {
        if (!std::isnan(spare)) {
            const float z = spare;
            spare = std::numeric_limits<float>::quiet_NaN();
            return z;
        }
        const float u1 = 1.0f - rng.next_float();  // (0, 1]
        const float u2 = rng.next_float();
        const float r = std::sqrt(-2.0f * std::log(u1));
        const float phi = 2.0f * pi * u2;
        spare = r * std::sin(phi);
        return r * std::cos(phi);
    }
};

/// What the three streams of one chain share: the iteration counter, the last large step and the
/// random numbers the mutations draw.
struct MutationClock {
    int64_t iteration = 0;        // the proposal being evaluated (0: the chain's start state)
    int64_t last_large = 0;       // the last accepted large step (the start state counts as one)
    bool large = false;           // the proposal being evaluated is a large step
    Perturbation small;
    Pcg32 rng;
    float spare_normal = std::numeric_limits<float>::quiet_NaN();  // Gaussian steps: see Perturbation::gaussian
};

class MetropolisStream {
  public:
    MetropolisStream() = default;
    explicit MetropolisStream(MutationClock* clock) : clock_(clock) {}

    float get_1d() {
        const size_t i = next_++;
        if (i == x_.size()) x_.push_back({});
        bring_up_to_date(i);
        return x_[i].value;
    }
    Vec2f get_2d() {
        const float a = get_1d();
        return {a, get_1d()};
    }

    /// Sets number i of the start state (before it is first read), e.g. a raster position
    /// stratified in a pixel.
    void preset(size_t i, float v) {
        if (x_.size() <= i) x_.resize(i + 1);
        x_[i].value = v;
        x_[i].modified = clock_->iteration;
    }
    /// Replays from the first number (before each evaluation of a path).
    void start() { next_ = 0; }
    /// Keeps the proposal: the backups are dropped.
    void accept() { changed_.clear(); }
    /// Puts every number the proposal changed back as it was.
    void reject() {
        for (size_t i : changed_) x_[i].restore();
        changed_.clear();
    }
    size_t size() const { return x_.size(); }
    float value(size_t i) const { return x_[i].value; }

    /// Between proposals (nothing pending), for checkpoints.
    void save(StateWriter& w) const { w.put_vector(x_); }
    bool load(StateReader& r) {
        changed_.clear();
        next_ = 0;
        return r.get_vector(x_);
    }

  private:
    struct Number {
        float value = 0, saved_value = 0;
        int64_t modified = -1, saved_modified = -1;  // iteration it is up to date for (-1: never read)
        void restore() { value = saved_value; modified = saved_modified; }
    };

    void bring_up_to_date(size_t i) {
        Number& x = x_[i];
        MutationClock& c = *clock_;
        if (x.modified == c.iteration) return;
        x.saved_value = x.value;
        x.saved_modified = x.modified;
        changed_.push_back(i);
        // A large step makes the number fresh. So does one accepted since it was last read: its
        // value then is a uniform, and a uniform perturbed on the circle stays uniform, so the
        // small steps since need not be drawn. Otherwise one small step per accepted state since
        // it was read, and this proposal's.
        if (c.large || x.modified < c.last_large) x.value = c.rng.next_float();
        else if (c.iteration > x.modified) x.value = c.small.apply(x.value, c.iteration - x.modified, c.rng, c.spare_normal);
        x.modified = c.iteration;
    }

    MutationClock* clock_ = nullptr;
    std::vector<Number> x_;
    std::vector<size_t> changed_;
    size_t next_ = 0;
};

/// The three streams of one chain and their clock: propose, evaluate (start(), then read the
/// streams), then accept or reject.
class MetropolisStreams {
  public:
    MetropolisStreams(uint64_t seed, uint64_t chain, Perturbation small)
        : camera(&clock_), light(&clock_), connection(&clock_) {
        rekey(seed, chain);
        clock_.small = small;
        clock_.large = true;  // the start state: every number fresh
    }
    MetropolisStreams(const MetropolisStreams&) = delete;
    MetropolisStreams& operator=(const MetropolisStreams&) = delete;

    /// Begins the next proposal (large: every number fresh; otherwise a small step of each).
    void propose(bool large) {
        ++clock_.iteration;
        clock_.large = large;
    }
    void start() { camera.start(); light.start(); connection.start(); }
    void accept() {
        if (clock_.large) clock_.last_large = clock_.iteration;
        camera.accept(); light.accept(); connection.accept();
    }
    void reject() {
        camera.reject(); light.reject(); connection.reject();
        --clock_.iteration;
    }
    /// From now on the mutations draw from the stream keyed (seed, chain): a chain that starts from
    /// a bootstrap sample's state (made with that sample's key) moves on its own.
    void rekey(uint64_t seed, uint64_t chain) {
        clock_.rng = Pcg32::stream(seed, chain, 0x6d6c74ull);
        clock_.spare_normal = std::numeric_limits<float>::quiet_NaN();
    }
    /// The chain's own random numbers (step kind, acceptance), beside the mutations' draws.
    Pcg32& rng() { return clock_.rng; }
    int64_t iteration() const { return clock_.iteration; }

    /// The whole chain state between proposals, for checkpoints.
    void save(StateWriter& w) const {
        w.put(clock_.iteration);
        w.put(clock_.last_large);
        w.put(clock_.large);
        w.put(clock_.small);
        w.put(clock_.rng.raw_state());
        w.put(clock_.rng.raw_increment());
        w.put(clock_.spare_normal);
        camera.save(w);
        light.save(w);
        connection.save(w);
    }
    bool load(StateReader& r) {
        clock_.iteration = r.get<int64_t>();
        clock_.last_large = r.get<int64_t>();
        clock_.large = r.get<bool>();
        clock_.small = r.get<Perturbation>();
        const uint64_t state = r.get<uint64_t>(), inc = r.get<uint64_t>();
        clock_.rng.set_raw(state, inc);
        clock_.spare_normal = r.get<float>();
        return camera.load(r) && light.load(r) && connection.load(r) && r.ok();
    }

    MetropolisStream camera, light, connection;

  private:
    MutationClock clock_;
};

}  // namespace neumann
