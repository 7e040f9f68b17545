// The example scenes of smash-render: each binds its shaders, attributes, textures and vertex
// arrays to a pipeline::Context and draws one frame for a camera and an animation time. Every
// scene uses only the public API, so a reader can copy one into their own renderer; its data
// (meshes, texels, parameters) is public so the tests' double-precision references can read it.
#pragma once

#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include <glm/glm.hpp>
#include <smash/smash.hpp>

namespace smash::examples {

// A pinhole camera: eye looking at target, y field of view in degrees, GL depth range.
struct Camera {
    glm::vec3 eye{0, 0, 3}, target{0, 0, 0}, up{0, 1, 0};
    float fov_y_degrees = 45, near_plane = 0.1f, far_plane = 100;

    glm::mat4 view() const;                             // world -> eye (camera at the origin, looking down -z)
    glm::mat4 projection(int width, int height) const;  // eye -> clip, aspect width / height
};

// What one frame shows: image size, camera, animation time t (seconds; the scenes turn their
// models by t radians about y, so t = 2 pi is a full turn).
struct View {
    int width = 1920, height = 1080;
    Camera camera;
    double t = 0;
};

class Scene {
public:
    virtual ~Scene() = default;
    // The camera the scene is framed for.
    virtual Camera default_camera() const { return Camera{}; }
    // Binds shaders, GL state and vertex arrays; called once per context.
    virtual void bind(pipeline::Context& ctx) = 0;
    // Sets the attributes (matrices, light) for one frame.
    virtual void prepare(const View& view) = 0;
    // Clears and draws one frame, then finishes it.
    virtual void frame(pipeline::Context& ctx) = 0;
    // One line for the EXR header: shaders, meshes, parameters.
    virtual std::string description() const = 0;
    virtual size_t triangles() const = 0;
    // The shaders it draws with, each once: a tool may save them, or replace them (with loaded
    // shader files, say) before bind().
    virtual std::vector<SmShader*> shaders() = 0;
};

// The state the example scenes draw with: depth test GL_LESS with depth writes, `cull`, cleared
// to (0, 0, 0, 0) and depth 1.
void bind_scene_state(pipeline::Context& ctx, pipeline::CullMode cull = pipeline::CullMode::None);
// A model's turn at animation time t: t radians about y.
glm::mat4 turn(double t);

struct SceneInfo {
    const char* name;
    const char* summary;
    std::unique_ptr<Scene> (*make)(ir::Tier tier);
};

// Every scene, in the order --list shows them.
const std::vector<SceneInfo>& scene_list();
// The scene called `name` in the given tier; throws smash::Error naming the known scenes.
std::unique_ptr<Scene> make_scene(const std::string& name, ir::Tier tier);

}  // namespace smash::examples
