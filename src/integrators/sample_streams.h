// The numbers of one path sample in separate streams: the camera subpath, the light subpath and
// the connections between them. The subpath walks take any stream type (a template parameter, not
// a virtual call per number: they are hot), so the pixel sampler, a keyed random stream or a
// primary-sample-space sampler (samplers/pss_sampler.h, for Metropolis) drive the same walks.
#pragma once
#include <concepts>
#include "math/rng.h"
#include "math/vec.h"

namespace neumann {

/// A source of uniform numbers in [0, 1), consumed in order.
template <class S>
concept SampleStream = requires(S& s) {
    { s.get_1d() } -> std::same_as<float>;
    { s.get_2d() } -> std::same_as<Vec2f>;
};

/// A keyed Pcg32 as a stream (the x coordinate of a 2-D sample drawn first).
struct RngStream {
    Pcg32 rng;
    float get_1d() { return rng.next_float(); }
    Vec2f get_2d() {
        const float a = rng.next_float();
        return {a, rng.next_float()};
    }
};

/// The three streams of one path sample; each may be a different type.
template <SampleStream Camera, SampleStream Light, SampleStream Connection>
struct SampleStreams {
    Camera& camera;          // the camera subpath, after the pixel and lens numbers
    Light& light;            // the light subpath
    Connection& connection;  // numbers the connections draw (lens points, light points)
};
// Spelled out for compilers without deduction for aggregates (clang before 17).
template <class Camera, class Light, class Connection>
SampleStreams(Camera&, Light&, Connection&) -> SampleStreams<Camera, Light, Connection>;

}  // namespace neumann
