// The glTF node graph: transforms, the walk from the scene's roots with its cycle and
// second-parent checks, and the cameras and KHR_lights_punctual lights the nodes place.
#include <cmath>

#include <glm/gtc/quaternion.hpp>

#include "gltf_reader.hpp"

namespace smash::assets::detail {

glm::dmat4 Reader::local_matrix(int n) const {
    const tinygltf::Node& node = m_.nodes[size_t(n)];
    const NodePose* pose = poses_ ? &(*poses_)[size_t(n)] : nullptr;
    if (pose && (pose->translation || pose->rotation || pose->scale)) {  // animated parts replace the node's own
        glm::dmat4 t(1.0), s(1.0);
        glm::dquat q(1, 0, 0, 0);
        if (pose->translation) t[3] = glm::dvec4(pose->t, 1);
        else if (node.translation.size() == 3)
            t[3] = glm::dvec4(node.translation[0], node.translation[1], node.translation[2], 1);
        if (pose->rotation) q = pose->r;
        else if (node.rotation.size() == 4)
            q = glm::normalize(glm::dquat(node.rotation[3], node.rotation[0], node.rotation[1], node.rotation[2]));
        const glm::dvec3 sv = pose->scale              ? pose->s
                              : node.scale.size() == 3 ? glm::dvec3(node.scale[0], node.scale[1], node.scale[2])
                                                       : glm::dvec3(1);
        s[0][0] = sv.x, s[1][1] = sv.y, s[2][2] = sv.z;
        return t * glm::mat4_cast(q) * s;
    }
    const std::string name = "nodes[" + std::to_string(n) + "]";
    auto finite = [&](const std::vector<double>& v, const char* what) {
        for (double x : v)
            if (!std::isfinite(x)) fail(name + "." + what + " holds " + number(x) + "; every value must be finite");
    };
    if (node.matrix.size() == 16) {
        finite(node.matrix, "matrix");
        glm::dmat4 m;
        for (int c = 0; c < 4; ++c)
            for (int r = 0; r < 4; ++r) m[c][r] = node.matrix[size_t(4 * c + r)];  // column-major, as glTF
        return m;
    }
    if (!node.matrix.empty()) fail(name + ".matrix has " + std::to_string(node.matrix.size()) + " values, not 16");
    glm::dmat4 t(1.0), r(1.0), s(1.0);
    if (!node.translation.empty()) {
        if (node.translation.size() != 3)
            fail(name + ".translation has " + std::to_string(node.translation.size()) + " values, not 3");
        finite(node.translation, "translation");
        t[3] = glm::dvec4(node.translation[0], node.translation[1], node.translation[2], 1);
    }
    if (!node.rotation.empty()) {
        if (node.rotation.size() != 4)
            fail(name + ".rotation has " + std::to_string(node.rotation.size()) + " values, not 4");
        finite(node.rotation, "rotation");
        const glm::dquat q(node.rotation[3], node.rotation[0], node.rotation[1], node.rotation[2]);  // w, x, y, z
        if (!(glm::length(q) > 0)) fail(name + ".rotation is the zero quaternion; give a unit quaternion x, y, z, w");
        r = glm::mat4_cast(glm::normalize(q));
    }
    if (!node.scale.empty()) {
        if (node.scale.size() != 3) fail(name + ".scale has " + std::to_string(node.scale.size()) + " values, not 3");
        finite(node.scale, "scale");
        s[0][0] = node.scale[0], s[1][1] = node.scale[1], s[2][2] = node.scale[2];
    }
    return t * r * s;
}

// Depth-first from the scene's roots, parents before children; a child reached twice is a
// second parent or a cycle, both invalid (glTF 3.5.2: the nodes form disjoint strict trees).
void Reader::walk_nodes(std::vector<Instance>& instances, Asset& asset) const {
    std::vector<int> roots;
    if (!m_.scenes.empty()) {
        const int s = m_.defaultScene >= 0 ? m_.defaultScene : 0;
        if (size_t(s) >= m_.scenes.size())
            fail("scene " + std::to_string(s) + " is not below the " + std::to_string(m_.scenes.size()) + " scenes");
        roots = m_.scenes[size_t(s)].nodes;
        if (m_.scenes.size() > 1)
            asset.notes.push_back("drew scenes[" + std::to_string(s) + "] of " + std::to_string(m_.scenes.size()));
    } else {
        std::vector<bool> child(m_.nodes.size(), false);
        for (const tinygltf::Node& n : m_.nodes)
            for (int c : n.children)
                if (c >= 0 && size_t(c) < child.size()) child[size_t(c)] = true;
        for (size_t n = 0; n < m_.nodes.size(); ++n)
            if (!child[n]) roots.push_back(int(n));
    }
    std::vector<int> parent(m_.nodes.size(), -2);  // -2 unvisited, -1 a root
    node_world_.assign(m_.nodes.size(), glm::dmat4(1.0));
    node_drawn_.assign(m_.nodes.size(), 0);
    struct Item {
        int node, parent;
        glm::dmat4 parent_world;
    };
    std::vector<Item> stack;
    for (size_t i = roots.size(); i-- > 0;) {
        const int r = roots[i];
        if (r < 0 || size_t(r) >= m_.nodes.size())
            fail("scenes: node " + std::to_string(r) + " is not below the " + std::to_string(m_.nodes.size()) +
                 " nodes");
        stack.push_back({r, -1, glm::dmat4(1.0)});
    }
    while (!stack.empty()) {
        const Item it = stack.back();
        stack.pop_back();
        const std::string name = "nodes[" + std::to_string(it.node) + "]";
        if (parent[size_t(it.node)] != -2) {
            // Reached again: through its own descendants (a cycle) or from a second parent.
            std::string chain = name;
            bool cycle = false;
            for (int a = it.parent; a >= 0; a = parent[size_t(a)]) {
                chain = "nodes[" + std::to_string(a) + "] -> " + chain;
                if (a == it.node) {
                    cycle = true;
                    break;
                }
            }
            if (cycle) fail("the node graph has a cycle: " + chain + "; a node cannot be its own ancestor");
            const int first = parent[size_t(it.node)];
            fail(name + " has two parents (" + (first >= 0 ? "nodes[" + std::to_string(first) + "]" : "the scene") +
                 " and " + (it.parent >= 0 ? "nodes[" + std::to_string(it.parent) + "]" : "the scene") +
                 "); a glTF node has at most one");
        }
        parent[size_t(it.node)] = it.parent;
        const tinygltf::Node& node = m_.nodes[size_t(it.node)];
        const glm::dmat4 world = it.parent_world * local_matrix(it.node);
        node_world_[size_t(it.node)] = world, node_drawn_[size_t(it.node)] = 1;
        if (node.mesh >= 0) {
            if (size_t(node.mesh) >= m_.meshes.size())
                fail(name + ".mesh: " + std::to_string(node.mesh) + " is not below the " +
                     std::to_string(m_.meshes.size()) + " meshes");
            instances.push_back({it.node, node.mesh, world});
        }
        if (node.camera >= 0) {
            if (size_t(node.camera) >= m_.cameras.size())
                fail(name + ".camera: " + std::to_string(node.camera) + " is not below the " +
                     std::to_string(m_.cameras.size()) + " cameras");
            const tinygltf::Camera& c = m_.cameras[size_t(node.camera)];
            const std::string cname = "cameras[" + std::to_string(node.camera) + "]";
            if (c.type == "perspective") {
                const tinygltf::PerspectiveCamera& p = c.perspective;
                if (!(p.yfov > 0 && p.yfov < M_PI) || !(p.znear > 0) || !(p.zfar >= 0) ||
                    (p.zfar > 0 && !(p.zfar > p.znear)))
                    fail(cname + ": yfov " + number(p.yfov) + ", znear " + number(p.znear) + ", zfar " +
                         number(p.zfar) + " is not a perspective camera (0 < yfov < pi, 0 < znear < zfar)");
                Camera cam;
                cam.name = cname + (c.name.empty() ? "" : " '" + c.name + "'") + " (" + name + ")";
                cam.world = glm::mat4(world);
                cam.yfov_radians = float(p.yfov), cam.znear = float(p.znear), cam.zfar = float(p.zfar);
                cam.aspect = float(p.aspectRatio);
                asset.cameras.push_back(cam);
            } else {
                asset.notes.push_back(cname + ": " + c.type +
                                      " camera skipped (smash-render takes perspective cameras)");
            }
        }
        const auto light = node.extensions.find("KHR_lights_punctual");
        if (light != node.extensions.end() && light->second.Has("light")) {
            const int l = light->second.Get("light").GetNumberAsInt();
            if (l < 0 || size_t(l) >= m_.lights.size())
                fail(name + ".extensions.KHR_lights_punctual.light: " + std::to_string(l) + " is not below the " +
                     std::to_string(m_.lights.size()) + " lights");
            const tinygltf::Light& g = m_.lights[size_t(l)];
            Light out;
            out.name =
                "KHR_lights_punctual.lights[" + std::to_string(l) + "]" + (g.name.empty() ? "" : " '" + g.name + "'");
            if (g.type == "directional") out.type = Light::Type::Directional;
            else if (g.type == "point") out.type = Light::Type::Point;
            else if (g.type == "spot") out.type = Light::Type::Spot;
            else fail(out.name + ": type '" + g.type + "' is not directional, point or spot");
            if (g.color.size() == 3) out.color = glm::vec3(g.color[0], g.color[1], g.color[2]);
            out.intensity = float(g.intensity);
            out.range = float(g.range);
            if (!std::isfinite(out.intensity) || !std::isfinite(out.color.x + out.color.y + out.color.z))
                fail(out.name + ": colour and intensity must be finite");
            if (!(out.range >= 0) || !std::isfinite(out.range))
                fail(out.name + ": range " + number(g.range) + " is not a positive distance");
            if (out.type == Light::Type::Spot) {
                out.inner_cone = float(g.spot.innerConeAngle), out.outer_cone = float(g.spot.outerConeAngle);
                if (!(out.inner_cone >= 0 && out.inner_cone < out.outer_cone && out.outer_cone <= M_PI / 2 + 1e-6))
                    fail(out.name + ": the spot's cone angles " + number(g.spot.innerConeAngle) + " and " +
                         number(g.spot.outerConeAngle) + " are not 0 <= innerConeAngle < outerConeAngle <= pi/2");
            }
            out.position = glm::vec3(world * glm::dvec4(0, 0, 0, 1));
            out.direction = glm::vec3(glm::normalize(glm::dvec3(world * glm::dvec4(0, 0, -1, 0))));
            asset.lights.push_back(out);
        }
        for (size_t i = node.children.size(); i-- > 0;) {
            const int c = node.children[i];
            if (c < 0 || size_t(c) >= m_.nodes.size())
                fail(name + ".children[" + std::to_string(i) + "]: " + std::to_string(c) + " is not below the " +
                     std::to_string(m_.nodes.size()) + " nodes");
            stack.push_back({c, it.node, world});
        }
    }
}

}  // namespace smash::assets::detail
