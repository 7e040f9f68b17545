#include "scene.hpp"

#include <glm/gtc/matrix_transform.hpp>

#include "brdf.hpp"
#include "glass.hpp"
#include "marble.hpp"
#include "phong.hpp"
#include "showcase.hpp"
#include "wood.hpp"

namespace smash::examples {

glm::mat4 Camera::view() const { return glm::lookAt(eye, target, up); }

glm::mat4 Camera::projection(int width, int height) const {
    return glm::perspective(glm::radians(fov_y_degrees), float(width) / float(height), near_plane, far_plane);
}

void bind_scene_state(pipeline::Context& ctx, pipeline::CullMode cull) {
    ctx.depth_test(true);
    ctx.depth_write(true);
    ctx.depth_func(pipeline::DepthFunc::Less);
    ctx.cull(cull);
    ctx.clear_color(0, 0, 0, 0);
    ctx.clear_depth(1);
}

glm::mat4 turn(double t) { return glm::rotate(glm::mat4(1), float(t), glm::vec3(0, 1, 0)); }

const std::vector<SceneInfo>& scene_list() {
    static const std::vector<SceneInfo> list = {
        {"phong", "the paper's Blinn-Phong shaders (5.1, 5.2) with checker kd and striped ks textures",
         make_phong_scene},
        {"marble", "Hart et al.'s marble solid texture (7.1, 7.2): linear quadric + 4-octave turbulence, vein tables",
         make_marble_scene},
        {"wood", "Hart et al.'s solid texture as wood (7.1, 7.2): rings of a cylinder quadric + turbulence",
         make_wood_scene},
        {"brdf", "separable BRDFs with material mapping (6.1, 6.2): factorised Cook-Torrance and Ward on a torus",
         make_brdf_scene},
        {"glass", "the marble sphere inside a glass shell blended over it (premultiplied over, back faces first)",
         make_glass_scene},
        {"showcase", "brdf torus, marble, wood and Phong objects on a tiled ground: 1.1 M triangles, five draws",
         make_showcase_scene},
    };
    return list;
}

std::unique_ptr<Scene> make_scene(const std::string& name, ir::Tier tier) {
    std::string known;
    for (const SceneInfo& s : scene_list()) {
        if (name == s.name) return s.make(tier);
        known += known.empty() ? s.name : std::string(", ") + s.name;
    }
    throw Error("unknown scene '" + name + "': the scenes are " + known);
}

}  // namespace smash::examples
