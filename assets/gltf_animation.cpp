// glTF animations (glTF 2.0, 3.11 and appendix C): every channel checked and its keyframes read
// at load; pose() samples them at a time and reads the scene's geometry again with the animated
// node transforms and morph weights.
#include <algorithm>
#include <cmath>

#include "gltf_reader.hpp"

namespace smash::assets {

namespace detail {

namespace {

glm::dquat shortest_slerp(glm::dquat a, glm::dquat b, double s) {
    double d = glm::dot(a, b);
    if (d < 0) b = -b, d = -d;  // the shorter arc: q and -q are one rotation
    if (d > 0.9995) return glm::normalize(a * (1 - s) + b * s);
    const double theta = std::acos(std::min(d, 1.0));
    const double sa = std::sin((1 - s) * theta) / std::sin(theta), sb = std::sin(s * theta) / std::sin(theta);
    return glm::normalize(a * sa + b * sb);
}

}  // namespace

void Reader::read_animations(Asset& asset, std::vector<std::vector<Channel>>& out) const {
    for (size_t a = 0; a < m_.animations.size(); ++a) {
        const tinygltf::Animation& anim = m_.animations[a];
        const std::string aname = "animations[" + std::to_string(a) + "]";
        std::vector<Channel> channels;
        Animation info;
        info.name = aname + (anim.name.empty() ? "" : " '" + anim.name + "'");
        info.start = INFINITY, info.end = -INFINITY;
        for (size_t c = 0; c < anim.channels.size(); ++c) {
            const tinygltf::AnimationChannel& ch = anim.channels[c];
            const std::string cname = aname + ".channels[" + std::to_string(c) + "]";
            if (ch.target_node < 0) {  // a target in an extension smash does not read
                asset.notes.push_back(cname + ": no target node; skipped");
                continue;
            }
            if (size_t(ch.target_node) >= m_.nodes.size())
                fail(cname + ".target.node: " + std::to_string(ch.target_node) + " is not below the " +
                     std::to_string(m_.nodes.size()) + " nodes");
            Channel out_channel;
            out_channel.node = ch.target_node;
            const std::string& path = ch.target_path;
            if (path == "translation") out_channel.path = Channel::Translation;
            else if (path == "rotation") out_channel.path = Channel::Rotation;
            else if (path == "scale") out_channel.path = Channel::Scale;
            else if (path == "weights") out_channel.path = Channel::Weights;
            else fail(cname + ".target.path: '" + path + "' is not translation, rotation, scale or weights");
            const tinygltf::Node& node = m_.nodes[size_t(ch.target_node)];
            const std::string nname = "nodes[" + std::to_string(ch.target_node) + "]";
            if (!node.matrix.empty() && out_channel.path != Channel::Weights)
                fail(cname + " animates the " + path + " of " + nname + ", which has a matrix; an animated node's " +
                     "transform must be given as translation, rotation and scale (glTF 3.11)");
            size_t targets = 1;
            if (out_channel.path == Channel::Weights) {
                if (node.mesh < 0 || size_t(node.mesh) >= m_.meshes.size())
                    fail(cname + " animates the morph weights of " + nname + ", which has no mesh");
                const tinygltf::Mesh& mesh = m_.meshes[size_t(node.mesh)];
                targets = mesh.primitives.empty() ? 0 : mesh.primitives[0].targets.size();
                for (size_t p = 1; p < mesh.primitives.size(); ++p)
                    if (mesh.primitives[p].targets.size() != targets)
                        fail("meshes[" + std::to_string(node.mesh) + "]: primitives[0] has " + std::to_string(targets) +
                             " morph targets and primitives[" + std::to_string(p) + "] " +
                             std::to_string(mesh.primitives[p].targets.size()) +
                             "; every primitive has as many (glTF 3.7.2.2)");
                if (targets == 0)
                    fail(cname + " animates the morph weights of " + nname + ", whose mesh has no morph targets");
            }
            if (ch.sampler < 0 || size_t(ch.sampler) >= anim.samplers.size())
                fail(cname + ".sampler: " + std::to_string(ch.sampler) + " is not below the " +
                     std::to_string(anim.samplers.size()) + " samplers of " + aname);
            const tinygltf::AnimationSampler& s = anim.samplers[size_t(ch.sampler)];
            const std::string sname = aname + ".samplers[" + std::to_string(ch.sampler) + "]";
            if (s.interpolation.empty() || s.interpolation == "LINEAR") out_channel.interpolation = Channel::Linear;
            else if (s.interpolation == "STEP") out_channel.interpolation = Channel::Step;
            else if (s.interpolation == "CUBICSPLINE") out_channel.interpolation = Channel::Cubic;
            else fail(sname + ".interpolation: '" + s.interpolation + "' is not LINEAR, STEP or CUBICSPLINE");
            const Elements in =
                accessor(s.input, sname + ".input", {TINYGLTF_TYPE_SCALAR}, {TINYGLTF_COMPONENT_TYPE_FLOAT});
            out_channel.times = floats(in, sname + ".input", true);
            for (size_t k = 1; k < out_channel.times.size(); ++k)
                if (!(out_channel.times[k] > out_channel.times[k - 1]))
                    fail(sname + ".input[" + std::to_string(k) + "]: " + number(out_channel.times[k]) +
                         " is not after " + number(out_channel.times[k - 1]) + "; keyframe times increase strictly");
            if (out_channel.interpolation == Channel::Cubic && out_channel.times.size() < 2)
                fail(sname + ": CUBICSPLINE needs at least 2 keyframes, the input has 1");
            const bool rotation = out_channel.path == Channel::Rotation;
            const int type = out_channel.path == Channel::Weights ? TINYGLTF_TYPE_SCALAR
                             : rotation                           ? TINYGLTF_TYPE_VEC4
                                                                  : TINYGLTF_TYPE_VEC3;
            const std::initializer_list<int> float_only = {TINYGLTF_COMPONENT_TYPE_FLOAT};
            const std::initializer_list<int> normalized = {
                TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_COMPONENT_TYPE_BYTE, TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE,
                TINYGLTF_COMPONENT_TYPE_SHORT, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT};
            const Elements o = accessor(s.output, sname + ".output (" + path + ")", {type},
                                        rotation || out_channel.path == Channel::Weights ? normalized : float_only);
            if (o.component_type != TINYGLTF_COMPONENT_TYPE_FLOAT && !o.normalized)
                fail("accessors[" + std::to_string(o.index) + "] (" + sname + ".output) holds integers that are not " +
                     "normalized; animated rotations and weights in integers must be normalized (glTF 3.11)");
            const char* interpolation = out_channel.interpolation == Channel::Cubic  ? "CUBICSPLINE"
                                        : out_channel.interpolation == Channel::Step ? "STEP"
                                                                                     : "LINEAR";
            const size_t per_key = (out_channel.interpolation == Channel::Cubic ? 3 : 1) * targets;
            if (o.count != in.count * per_key)
                fail(sname + ".output has " + std::to_string(o.count) + " elements for " + std::to_string(in.count) +
                     " keyframes; " + path + " with " + interpolation +
                     (targets > 1 ? " of " + std::to_string(targets) + " targets" : "") + " needs " +
                     std::to_string(in.count * per_key));
            out_channel.values = floats(o, sname + ".output", true);
            out_channel.width = int(targets) * o.components;
            info.start = std::min(info.start, double(out_channel.times.front()));
            info.end = std::max(info.end, double(out_channel.times.back()));
            channels.push_back(std::move(out_channel));
        }
        info.channels = channels.size();
        if (channels.empty()) info.start = info.end = 0;
        asset.animations.push_back(info);
        out.push_back(std::move(channels));
    }
}

// A channel's value at time t (clamped to its keyframes), `width` floats.
std::vector<double> Reader::sample(const Channel& c, double t) {
    const size_t w = size_t(c.width), keys = c.times.size();
    const bool cubic = c.interpolation == Channel::Cubic;
    // Keyframe k's value (for CUBICSPLINE: in-tangent, value, out-tangent).
    auto value = [&](size_t k, int part) {
        std::vector<double> v(w);
        const size_t at = cubic ? (3 * k + size_t(part)) * w : k * w;
        for (size_t i = 0; i < w; ++i) v[i] = c.values[at + i];
        return v;
    };
    std::vector<double> out;
    if (keys == 1 || t <= c.times.front()) out = value(0, 1);
    else if (t >= c.times.back()) out = value(keys - 1, 1);
    else {
        const size_t k = size_t(std::upper_bound(c.times.begin(), c.times.end(), float(t)) - c.times.begin()) - 1;
        const size_t k1 = std::min(k + 1, keys - 1);
        const double t0 = c.times[k], t1 = c.times[k1], td = t1 - t0;
        const double s = td > 0 ? std::clamp((t - t0) / td, 0.0, 1.0) : 0.0;
        if (c.interpolation == Channel::Step) {
            out = value(k, 1);
        } else if (cubic) {  // glTF appendix C: Hermite with the keyframes' tangents times the interval
            const std::vector<double> v0 = value(k, 1), b0 = value(k, 2), v1 = value(k1, 1), a1 = value(k1, 0);
            const double s2 = s * s, s3 = s2 * s;
            out.resize(w);
            for (size_t i = 0; i < w; ++i)
                out[i] = (2 * s3 - 3 * s2 + 1) * v0[i] + td * (s3 - 2 * s2 + s) * b0[i] + (-2 * s3 + 3 * s2) * v1[i] +
                         td * (s3 - s2) * a1[i];
        } else if (c.path == Channel::Rotation) {  // spherical linear interpolation
            const std::vector<double> a = value(k, 1), b = value(k1, 1);
            const glm::dquat q = shortest_slerp(glm::normalize(glm::dquat(a[3], a[0], a[1], a[2])),
                                                glm::normalize(glm::dquat(b[3], b[0], b[1], b[2])), s);
            out = {q.x, q.y, q.z, q.w};
        } else {
            const std::vector<double> a = value(k, 1), b = value(k1, 1);
            out.resize(w);
            for (size_t i = 0; i < w; ++i) out[i] = a[i] + s * (b[i] - a[i]);
        }
    }
    if (c.path == Channel::Rotation) {  // unit again (CUBICSPLINE, normalised integers)
        const double l = std::sqrt(out[0] * out[0] + out[1] * out[1] + out[2] * out[2] + out[3] * out[3]);
        if (l > 0)
            for (double& x : out) x /= l;
        else out = {0, 0, 0, 1};
    }
    return out;
}

}  // namespace detail

void pose(Asset& asset, int animation, double t) {
    if (!asset.source || animation < 0 || size_t(animation) >= asset.source->animations.size())
        detail::fail(asset.path, "animation " + std::to_string(animation) + " is not one of the file's " +
                                     std::to_string(asset.animations.size()) + " animations (numbered from 0)");
    if (!std::isfinite(t)) detail::fail(asset.path, "animation time " + detail::number(t) + " is not finite");
    const detail::Source& src = *asset.source;
    std::vector<detail::NodePose> poses(src.model.nodes.size());
    for (const detail::Channel& c : src.animations[size_t(animation)]) {
        const std::vector<double> v = detail::Reader::sample(c, t);
        detail::NodePose& p = poses[size_t(c.node)];
        switch (c.path) {
        case detail::Channel::Translation: p.translation = true, p.t = glm::dvec3(v[0], v[1], v[2]); break;
        case detail::Channel::Rotation: p.rotation = true, p.r = glm::dquat(v[3], v[0], v[1], v[2]); break;
        case detail::Channel::Scale: p.scale = true, p.s = glm::dvec3(v[0], v[1], v[2]); break;
        case detail::Channel::Weights: p.weights.assign(v.begin(), v.end()); break;
        }
    }
    detail::Reader reader(asset.path, src.model, src.options);
    Asset posed;
    posed.materials = asset.materials;
    reader.read_geometry(posed, &poses);
    if (posed.meshes.size() != asset.meshes.size())
        detail::fail(asset.path, "animation " + std::to_string(animation) + " changed the number of meshes");
    asset.meshes = std::move(posed.meshes);
    asset.cameras = std::move(posed.cameras);
    asset.lights = std::move(posed.lights);
}

}  // namespace smash::assets
