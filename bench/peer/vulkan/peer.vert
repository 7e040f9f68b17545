#version 450
// The peer scene's vertex shader (peer_scene.cpp's glsl_vertex_shader()) for Vulkan: explicit
// locations and the uniforms in a block; the body is word for word the GL one.
#extension GL_GOOGLE_include_directive : require
#include "scene.glsl"
layout(location = 0) in vec3 pm;
layout(location = 1) in vec3 nm;
layout(location = 2) in vec2 uv_in;
layout(location = 0) out vec3 nv;
layout(location = 1) out vec3 hv;
layout(location = 2) out vec3 ec;
layout(location = 3) out vec2 uv;
layout(location = 4) out vec3 xm;
void main() {
    vec4 pv4 = modelview * vec4(pm, 1.0);  vec3 pv = pv4.xyz;
    gl_Position = perspective * pv4;
    nv  = normalize(normal_matrix * nm);
    vec3 lvv = light_position - pv;
    float rsq = 1.0 / dot(lvv, lvv);
    lvv *= sqrt(rsq);
    ec  = light_color * rsq * max(0.0, dot(nv, lvv));
    vec3 vv = -normalize(pv);
    hv  = normalize(lvv + vv);
    uv  = uv_in;   xm = pm;   // xm (model-space position) is only read by marble
}
