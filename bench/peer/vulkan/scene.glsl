// The peer scene's uniforms (docs/peer-scene.md) as one std140 block, shared by the Vulkan peer's
// three shaders; VulkanRenderer fills it at these offsets. The projection's depth row is remapped
// on the host so that clip z lies in [0, w] (Vulkan) and maps to the same window depth as GL's
// [-w, w].
layout(set = 0, binding = 0, std140) uniform Scene {
    mat4 modelview;       // offset 0
    mat4 perspective;     // 64
    mat3 normal_matrix;   // 128 (three vec4 columns)
    vec3 light_position;  // 176
    vec3 light_color;     // 192
    mat3 A;               // 208: marble's quadric
};
