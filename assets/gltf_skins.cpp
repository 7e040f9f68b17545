// glTF morph targets' weights and skins, evaluated on the CPU once per load: a morphed mesh is
// drawn with the node's (else the mesh's) default weights, a skinned mesh posed by its joints'
// node transforms in the drawn scene (glTF 3.7.3: joint matrix = the joint's world transform x
// its inverse bind matrix; the skinned mesh's own node transform is ignored).
#include <algorithm>
#include <cmath>

#include "gltf_reader.hpp"

namespace smash::assets::detail {

std::vector<float> Reader::morph_weights(const Instance& inst, const tinygltf::Primitive& prim,
                                         const std::string& where) const {
    const tinygltf::Node& node = m_.nodes[size_t(inst.node)];
    const tinygltf::Mesh& mesh = m_.meshes[size_t(inst.mesh)];
    const size_t targets = prim.targets.size();
    if (poses_ && !(*poses_)[size_t(inst.node)].weights.empty()) {  // animated (counted against the targets at load)
        const std::vector<double>& w = (*poses_)[size_t(inst.node)].weights;
        std::vector<float> out(targets, 0.0f);
        for (size_t t = 0; t < std::min(targets, w.size()); ++t) out[t] = float(w[t]);
        return out;
    }
    const bool from_node = !node.weights.empty();
    const std::vector<double>& w = from_node ? node.weights : mesh.weights;
    const std::string wname = from_node ? "nodes[" + std::to_string(inst.node) + "].weights"
                                        : "meshes[" + std::to_string(inst.mesh) + "].weights";
    if (!w.empty() && w.size() != targets)
        fail(wname + " has " + std::to_string(w.size()) + " values, but " + where + " has " + std::to_string(targets) +
             " morph targets; give one weight per target");
    std::vector<float> out(targets, 0.0f);
    for (size_t t = 0; t < w.size(); ++t) {
        if (!std::isfinite(w[t]))
            fail(wname + "[" + std::to_string(t) + "] is " + number(w[t]) + "; weights must be finite");
        out[t] = float(w[t]);
    }
    return out;
}

void Reader::skin(const Instance& inst, const tinygltf::Primitive& prim, const std::string& where, Mesh& mesh) const {
    const int s = m_.nodes[size_t(inst.node)].skin;
    const std::string node = "nodes[" + std::to_string(inst.node) + "]";
    if (size_t(s) >= m_.skins.size())
        fail(node + ".skin: " + std::to_string(s) + " is not below the " + std::to_string(m_.skins.size()) + " skins");
    const tinygltf::Skin& sk = m_.skins[size_t(s)];
    const std::string sname = "skins[" + std::to_string(s) + "]";
    if (sk.joints.empty()) fail(sname + " has no joints; a skin names at least one joint node");
    // Joint matrices: the joint's world transform (in the drawn scene) x its inverse bind matrix.
    std::vector<glm::dmat4> joint(sk.joints.size());
    std::vector<float> ibm;
    if (sk.inverseBindMatrices >= 0) {
        const Elements e = accessor(sk.inverseBindMatrices, sname + ".inverseBindMatrices", {TINYGLTF_TYPE_MAT4},
                                    {TINYGLTF_COMPONENT_TYPE_FLOAT});
        if (e.count < sk.joints.size())
            fail(sname + ".inverseBindMatrices has " + std::to_string(e.count) + " matrices for " +
                 std::to_string(sk.joints.size()) + " joints; give one per joint");
        ibm = floats(e, sname + ".inverseBindMatrices", true);
    }
    for (size_t j = 0; j < sk.joints.size(); ++j) {
        const int n = sk.joints[j];
        const std::string jname = sname + ".joints[" + std::to_string(j) + "]";
        if (n < 0 || size_t(n) >= m_.nodes.size())
            fail(jname + ": " + std::to_string(n) + " is not below the " + std::to_string(m_.nodes.size()) + " nodes");
        if (!node_drawn_[size_t(n)])
            fail(jname + ": nodes[" + std::to_string(n) +
                 "] is not in the drawn scene; a skin's joints belong to the scene of the mesh they pose");
        glm::dmat4 b(1.0);
        if (!ibm.empty())
            for (int c = 0; c < 4; ++c)
                for (int r = 0; r < 4; ++r) b[c][r] = ibm[16 * j + size_t(4 * c + r)];  // column-major, as glTF
        joint[j] = node_world_[size_t(n)] * b;
    }
    // Every JOINTS_k / WEIGHTS_k pair (k = 0, 1, ...): four influences each.
    const size_t n = mesh.vertex_count();
    std::vector<Elements> joints_sets, weight_sets;
    for (int k = 0;; ++k) {
        const std::string jn = "JOINTS_" + std::to_string(k), wn = "WEIGHTS_" + std::to_string(k);
        const auto ja = prim.attributes.find(jn), wa = prim.attributes.find(wn);
        if (ja == prim.attributes.end() && wa == prim.attributes.end()) break;
        if (ja == prim.attributes.end() || wa == prim.attributes.end())
            fail(where + " has " + (ja == prim.attributes.end() ? wn + " without " + jn : jn + " without " + wn) +
                 "; skinning attributes come in pairs");
        const Elements je = accessor(ja->second, where + ".attributes." + jn, {TINYGLTF_TYPE_VEC4},
                                     {TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT});
        const Elements we = accessor(wa->second, where + ".attributes." + wn, {TINYGLTF_TYPE_VEC4},
                                     {TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE,
                                      TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT});
        for (const Elements* e : {&je, &we})
            if (e->count != n)
                fail(where + ".attributes." + (e == &je ? jn : wn) + " has " + std::to_string(e->count) +
                     " elements, POSITION " + std::to_string(n));
        if (we.component_type != TINYGLTF_COMPONENT_TYPE_FLOAT && !we.normalized)
            fail("accessors[" + std::to_string(we.index) + "] (" + where + ".attributes." + wn +
                 ") holds unsigned integers that are not normalized; weights in bytes or shorts must be normalized "
                 "(glTF 3.7.3.1)");
        joints_sets.push_back(je), weight_sets.push_back(we);
    }
    if (joints_sets.empty())
        fail(where + " is drawn by " + node + " with " + sname +
             ", but has no JOINTS_0 and WEIGHTS_0 attributes to skin it by");
    std::vector<std::vector<float>> joint_values, weight_values;
    for (size_t k = 0; k < joints_sets.size(); ++k) {
        joint_values.push_back(floats(joints_sets[k], where + ".attributes.JOINTS_" + std::to_string(k), false));
        weight_values.push_back(floats(weight_sets[k], where + ".attributes.WEIGHTS_" + std::to_string(k), true));
    }
    for (size_t v = 0; v < n; ++v) {
        glm::dmat4 m(0.0);
        double sum = 0;
        for (size_t k = 0; k < joints_sets.size(); ++k)
            for (size_t i = 0; i < 4; ++i) {
                const uint32_t j = uint32_t(joint_values[k][4 * v + i]);
                const double w = weight_values[k][4 * v + i];
                const std::string at = where + ".attributes.";
                if (j >= joint.size())
                    fail(at + "JOINTS_" + std::to_string(k) + "[" + std::to_string(v) + "]: joint " +
                         std::to_string(j) + " is not below the " + std::to_string(joint.size()) + " joints of " +
                         sname);
                if (w < 0)
                    fail(at + "WEIGHTS_" + std::to_string(k) + "[" + std::to_string(v) + "]: weight " + number(w) +
                         " is negative; skin weights are 0 or more");
                if (w > 0) m += w * joint[j], sum += w;
            }
        if (!(sum > 0))
            fail(where + ".attributes.WEIGHTS_0[" + std::to_string(v) +
                 "]: the vertex's weights sum to 0; every skinned vertex " +
                 "needs a joint of weight above 0 (the weights sum to 1)");
        m /= sum;  // exporters' weights sum to 1 within rounding
        const glm::dmat3 linear(m);
        const double det = glm::determinant(linear);
        // Normals by the cofactor matrix (det x the inverse transpose, defined also where det is 0),
        // its sign the determinant's so that a mirroring blend keeps normals outward.
        const glm::dmat3 cofactor(glm::cross(linear[1], linear[2]), glm::cross(linear[2], linear[0]),
                                  glm::cross(linear[0], linear[1]));
        float* p = &mesh.positions[3 * v];
        const glm::dvec4 w = m * glm::dvec4(p[0], p[1], p[2], 1.0);
        if (!std::isfinite(w.x + w.y + w.z))
            fail(where + ": vertex " + std::to_string(v) + " skinned by " + sname +
                 " is not finite; check the joints' transforms");
        p[0] = float(w.x), p[1] = float(w.y), p[2] = float(w.z);
        float* nv = &mesh.normals[3 * v];
        glm::dvec3 nn = cofactor * glm::dvec3(nv[0], nv[1], nv[2]) * (det < 0 ? -1.0 : 1.0);
        const double l = glm::length(nn);
        nn = l > 0 && std::isfinite(l) ? nn / l : glm::dvec3(0, 0, 1);
        nv[0] = float(nn.x), nv[1] = float(nn.y), nv[2] = float(nn.z);
        if (!mesh.tangents.empty()) {
            float* t = &mesh.tangents[4 * v];
            glm::dvec3 tt = linear * glm::dvec3(t[0], t[1], t[2]);
            const double lt = glm::length(tt);
            tt = lt > 0 && std::isfinite(lt) ? tt / lt : glm::dvec3(1, 0, 0);
            t[0] = float(tt.x), t[1] = float(tt.y), t[2] = float(tt.z);
            if (det < 0) t[3] = -t[3];
        }
    }
    mesh.skinned = true;
}

}  // namespace smash::assets::detail
