#version 450
// The peer scene's phong fragment shader (peer_scene.cpp) for Vulkan: explicit locations and
// bindings; the body is word for word the GL one.
layout(location = 0) in vec3 nv;
layout(location = 1) in vec3 hv;
layout(location = 2) in vec3 ec;
layout(location = 3) in vec2 uv;
layout(set = 0, binding = 1) uniform sampler2D kd_tex;
layout(set = 0, binding = 2) uniform sampler2D ks_tex;
layout(location = 0) out vec4 frag;
void main() {
    vec3 kd = texture(kd_tex, uv).rgb;
    vec3 ks = texture(ks_tex, uv).rgb;
    float c = max(dot(normalize(hv), normalize(nv)), 0.0);
    vec3 fc = (kd + ks * pow(c, 40.0)) * ec;
    frag = vec4(fc, 1.0);
}
