// What the scene tests share: smash's frame of a library scene, the views they are checked in,
// and the check of a frame against its double-precision reference (asserted for the accurate
// tier, reported for both).
#pragma once

#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "reference.hpp"
#include "scenes/scene.hpp"

namespace smash::scene_test {

inline constexpr int width = 160, height = 120;

// One context per scene, bound once; each frame() prepares the view and reads the colours back.
class SmashFrames {
public:
    explicit SmashFrames(examples::Scene& scene, int samples = 1) : scene_(scene), ctx_(options(samples)) {
        scene_.bind(ctx_);
    }
    std::vector<float> frame(const examples::View& view) {
        scene_.prepare(view);
        scene_.frame(ctx_);
        std::vector<float> rgba(size_t(4) * ctx_.width() * ctx_.height());
        ctx_.read_color(rgba.data());
        return rgba;
    }

private:
    static pipeline::ContextOptions options(int samples) {
        pipeline::ContextOptions o;
        o.width = width, o.height = height, o.threads = 2, o.samples = samples;
        return o;
    }
    examples::Scene& scene_;
    pipeline::Context ctx_;
};

struct NamedView {
    const char* name;
    examples::View view;
};

// The scene's own camera at t = 0, and at t = 0.7 one 1.7 times as far, to the right and above,
// so that the textures are minified over the whole object.
inline std::vector<NamedView> views(const examples::Scene& scene) {
    examples::Camera far = scene.default_camera();
    const glm::vec3 back = far.eye - far.target;
    far.eye = far.target + 1.7f * glm::length(back) * glm::normalize(glm::normalize(back) + glm::vec3(0.6f, 0.5f, 0));
    far.fov_y_degrees = 40;
    return {{"default_t0", {width, height, scene.default_camera(), 0.0}}, {"far_t0.7", {width, height, far, 0.7}}};
}

// Coverage must match pixel for pixel and be finite in both tiers (rasterisation is never
// relaxed); the accurate tier must reach 70 dB. Prints and records the numbers of both tiers.
inline void check(const std::string& scene, const NamedView& v, ir::Tier tier, const reference::Frame& ref,
                  const std::vector<float>& rgba) {
    const reference::Comparison c = reference::compare(ref, rgba);
    const std::string key = scene + "." + v.name + (tier == ir::Tier::Accurate ? ".accurate" : ".fast");
    std::printf("%-32s PSNR %7.3f dB  max abs %.4g at (%d, %d)  peak %.3f  covered %lld  coverage mismatches %lld%s\n",
                key.c_str(), c.psnr, c.max_abs, c.worst_x, c.worst_y, c.peak, (long long)c.covered,
                (long long)c.coverage_mismatch,
                ref.tie.empty() ? "" : ("  depth ties left out " + std::to_string(c.depth_ties)).c_str());
    const int draws = 1 + *std::max_element(ref.draw.begin(), ref.draw.end());
    for (int d = 0; draws > 1 && d < draws; ++d) {
        const reference::Comparison cd = reference::compare(ref, rgba, d);
        std::printf("%-32s   draw %d: PSNR %7.3f dB  max abs %.4g at (%d, %d)  covered %lld\n", "", d, cd.psnr,
                    cd.max_abs, cd.worst_x, cd.worst_y, (long long)cd.covered);
    }
    testing::Test::RecordProperty(key + ".psnr_db", std::to_string(c.psnr));
    testing::Test::RecordProperty(key + ".max_abs", std::to_string(c.max_abs));
    EXPECT_GT(c.covered, width * height / 50) << key << ": the scene should be in view";
    EXPECT_EQ(c.coverage_mismatch, 0) << key;
    EXPECT_EQ(c.non_finite, 0) << key;
    EXPECT_LE(c.depth_ties, c.covered / 100) << key << ": depth ties are silhouette accidents, not the picture";
    if (tier == ir::Tier::Accurate) {
        EXPECT_GE(c.psnr, 70.0) << key << ": worst pixel (" << c.worst_x << ", " << c.worst_y << ")";
    }
}

// Renders every view in the accurate and then the fast tier and checks each frame against
// make_reference(scene, view, samples) (computed once per view). With samples 4 or 8, smash
// multisamples and so does the reference (the accurate tier only: the fast tier's figures are
// only reported).
template <class SceneType, class MakeReference>
void check_scene(const std::string& name, MakeReference make_reference, int samples = 1) {
    std::vector<reference::Frame> refs;
    const std::string label = samples == 1 ? name : name + "." + std::to_string(samples) + "x";
    for (ir::Tier tier : {ir::Tier::Accurate, ir::Tier::Fast}) {
        if (samples > 1 && tier == ir::Tier::Fast) break;
        SceneType scene(tier);
        SmashFrames frames(scene, samples);
        const std::vector<NamedView> vs = views(scene);
        for (size_t i = 0; i < vs.size(); ++i) {
            const std::vector<float> rgba = frames.frame(vs[i].view);
            if (refs.size() <= i) refs.push_back(make_reference(scene, vs[i].view, samples));
            check(label, vs[i], tier, refs[i], rgba);
        }
    }
}

}  // namespace smash::scene_test
