#include "vulkan.hpp"

#include <vulkan/vulkan.h>

#include <algorithm>
#include <chrono>
#include <cstring>
#include <fstream>
#include <iterator>
#include <optional>
#include <vector>

namespace smash::peer {

namespace {

using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

void check(VkResult r, const char* what) {
    if (r != VK_SUCCESS)
        throw std::runtime_error(std::string("vulkan: ") + what + " failed (VkResult " + std::to_string(r) + ")");
}

constexpr VkFormat colour_format = VK_FORMAT_R32G32B32A32_SFLOAT, depth_format = VK_FORMAT_D32_SFLOAT;

// scene.glsl's std140 block: its offsets in floats.
constexpr size_t ubo_floats = 64;
constexpr size_t ubo_modelview = 0, ubo_perspective = 16, ubo_normal = 32, ubo_light_position = 44,
                 ubo_light_color = 48, ubo_a = 52;

}  // namespace

struct VulkanRenderer::Impl {
    struct Buffer {
        VkBuffer buffer = VK_NULL_HANDLE;
        VkDeviceMemory memory = VK_NULL_HANDLE;
        void* mapped = nullptr;
    };
    struct Texture {
        VkImage image = VK_NULL_HANDLE;
        VkDeviceMemory memory = VK_NULL_HANDLE;
        VkImageView view = VK_NULL_HANDLE;
    };
    struct Pipeline {
        VkPipeline pipeline = VK_NULL_HANDLE;
        VkCommandBuffer frame = VK_NULL_HANDLE, query_frame = VK_NULL_HANDLE;
        double compile_ms = 0, first_frame_ms = 0;
    };

    const PeerScene& scene;
    std::string spirv_dir;
    VkInstance instance = VK_NULL_HANDLE;
    VkPhysicalDevice physical = VK_NULL_HANDLE;
    VkPhysicalDeviceProperties properties{};
    VkPhysicalDeviceMemoryProperties memory_properties{};
    bool precise_queries = false;
    uint32_t queue_family = 0;
    VkDevice device = VK_NULL_HANDLE;
    VkQueue queue = VK_NULL_HANDLE;
    VkCommandPool pool = VK_NULL_HANDLE;
    VkFence fence = VK_NULL_HANDLE;
    VkQueryPool query_pool = VK_NULL_HANDLE;
    Buffer vertices, indices, uniforms, permutation, readback;
    Texture colour, depth, kd_tex, ks_tex, kd_tab, ks_tab;
    VkSampler mip_sampler = VK_NULL_HANDLE, table_sampler = VK_NULL_HANDLE;
    VkRenderPass render_pass = VK_NULL_HANDLE;
    VkFramebuffer framebuffer = VK_NULL_HANDLE;
    VkDescriptorSetLayout set_layout = VK_NULL_HANDLE;
    VkPipelineLayout pipeline_layout = VK_NULL_HANDLE;
    VkDescriptorPool descriptor_pool = VK_NULL_HANDLE;
    VkDescriptorSet sets[2] = {};  // phong: the 2D textures; marble: the 1D tables and the permutation
    VkCommandBuffer readback_cmd = VK_NULL_HANDLE;
    std::optional<Pipeline> pipelines[2];

    Impl(const PeerScene& s, std::string dir) : scene(s), spirv_dir(std::move(dir)) {
        make_device();
        make_resources();
        upload_textures();
        make_render_pass();
        make_descriptors();
    }

    ~Impl() {
        if (!device) {
            if (instance) vkDestroyInstance(instance, nullptr);
            return;
        }
        vkDeviceWaitIdle(device);
        for (auto& p : pipelines)
            if (p) vkDestroyPipeline(device, p->pipeline, nullptr);
        vkDestroyPipelineLayout(device, pipeline_layout, nullptr);
        vkDestroyDescriptorPool(device, descriptor_pool, nullptr);
        vkDestroyDescriptorSetLayout(device, set_layout, nullptr);
        vkDestroyFramebuffer(device, framebuffer, nullptr);
        vkDestroyRenderPass(device, render_pass, nullptr);
        vkDestroySampler(device, mip_sampler, nullptr);
        vkDestroySampler(device, table_sampler, nullptr);
        for (Texture* t : {&colour, &depth, &kd_tex, &ks_tex, &kd_tab, &ks_tab}) {
            vkDestroyImageView(device, t->view, nullptr);
            vkDestroyImage(device, t->image, nullptr);
            vkFreeMemory(device, t->memory, nullptr);
        }
        for (Buffer* b : {&vertices, &indices, &uniforms, &permutation, &readback}) {
            vkDestroyBuffer(device, b->buffer, nullptr);
            vkFreeMemory(device, b->memory, nullptr);  // unmaps
        }
        if (query_pool) vkDestroyQueryPool(device, query_pool, nullptr);
        vkDestroyFence(device, fence, nullptr);
        vkDestroyCommandPool(device, pool, nullptr);
        vkDestroyDevice(device, nullptr);
        vkDestroyInstance(instance, nullptr);
    }

    void make_device() {
        VkApplicationInfo app{.sType = VK_STRUCTURE_TYPE_APPLICATION_INFO};
        app.pApplicationName = "smash bench/peer";
        app.apiVersion = VK_API_VERSION_1_0;
        VkInstanceCreateInfo ici{.sType = VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO};
        ici.pApplicationInfo = &app;
        const VkResult r = vkCreateInstance(&ici, nullptr, &instance);
        if (r == VK_ERROR_INCOMPATIBLE_DRIVER || r == VK_ERROR_INITIALIZATION_FAILED)
            throw VulkanUnavailable("the Vulkan loader found no usable ICD (VkResult " + std::to_string(r) + ")");
        check(r, "vkCreateInstance");
        uint32_t n = 0;
        vkEnumeratePhysicalDevices(instance, &n, nullptr);
        if (n == 0) throw VulkanUnavailable("the ICD offers no physical device");
        std::vector<VkPhysicalDevice> devices(n);
        check(vkEnumeratePhysicalDevices(instance, &n, devices.data()), "vkEnumeratePhysicalDevices");
        physical = devices[0];
        vkGetPhysicalDeviceProperties(physical, &properties);
        vkGetPhysicalDeviceMemoryProperties(physical, &memory_properties);
        VkPhysicalDeviceFeatures features{};
        vkGetPhysicalDeviceFeatures(physical, &features);
        precise_queries = features.occlusionQueryPrecise;

        vkGetPhysicalDeviceQueueFamilyProperties(physical, &n, nullptr);
        std::vector<VkQueueFamilyProperties> families(n);
        vkGetPhysicalDeviceQueueFamilyProperties(physical, &n, families.data());
        const auto graphics = std::find_if(families.begin(), families.end(),
                                           [](const auto& f) { return f.queueFlags & VK_QUEUE_GRAPHICS_BIT; });
        if (graphics == families.end())
            throw VulkanUnavailable(std::string(properties.deviceName) + " has no graphics queue");
        queue_family = uint32_t(graphics - families.begin());

        const float priority = 1;
        VkDeviceQueueCreateInfo qci{.sType = VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO};
        qci.queueFamilyIndex = queue_family;
        qci.queueCount = 1;
        qci.pQueuePriorities = &priority;
        VkPhysicalDeviceFeatures enabled{};
        enabled.occlusionQueryPrecise = features.occlusionQueryPrecise;
        VkDeviceCreateInfo dci{.sType = VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO};
        dci.queueCreateInfoCount = 1;
        dci.pQueueCreateInfos = &qci;
        dci.pEnabledFeatures = &enabled;
        check(vkCreateDevice(physical, &dci, nullptr, &device), "vkCreateDevice");
        vkGetDeviceQueue(device, queue_family, 0, &queue);

        VkCommandPoolCreateInfo pci{.sType = VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
        pci.queueFamilyIndex = queue_family;
        check(vkCreateCommandPool(device, &pci, nullptr, &pool), "vkCreateCommandPool");
        VkFenceCreateInfo fci{.sType = VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
        check(vkCreateFence(device, &fci, nullptr, &fence), "vkCreateFence");
        if (precise_queries) {
            VkQueryPoolCreateInfo qpi{.sType = VK_STRUCTURE_TYPE_QUERY_POOL_CREATE_INFO};
            qpi.queryType = VK_QUERY_TYPE_OCCLUSION;
            qpi.queryCount = 1;
            check(vkCreateQueryPool(device, &qpi, nullptr, &query_pool), "vkCreateQueryPool");
        }
    }

    uint32_t memory_type(uint32_t type_bits, VkMemoryPropertyFlags wanted) const {
        for (uint32_t i = 0; i < memory_properties.memoryTypeCount; ++i)
            if ((type_bits & (1u << i)) && (memory_properties.memoryTypes[i].propertyFlags & wanted) == wanted)
                return i;
        throw std::runtime_error("vulkan: no memory type with the properties wanted");
    }

    VkDeviceMemory allocate(const VkMemoryRequirements& req, VkMemoryPropertyFlags wanted) {
        VkMemoryAllocateInfo mai{.sType = VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO};
        mai.allocationSize = req.size;
        mai.memoryTypeIndex = memory_type(req.memoryTypeBits, wanted);
        VkDeviceMemory m = VK_NULL_HANDLE;
        check(vkAllocateMemory(device, &mai, nullptr, &m), "vkAllocateMemory");
        return m;
    }

    // A host-visible, coherent, mapped buffer (a CPU driver's memory is host memory anyway).
    Buffer make_buffer(VkDeviceSize size, VkBufferUsageFlags usage, const void* data = nullptr) {
        Buffer b;
        VkBufferCreateInfo bci{.sType = VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO};
        bci.size = size;
        bci.usage = usage;
        check(vkCreateBuffer(device, &bci, nullptr, &b.buffer), "vkCreateBuffer");
        VkMemoryRequirements req;
        vkGetBufferMemoryRequirements(device, b.buffer, &req);
        b.memory = allocate(req, VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT);
        check(vkBindBufferMemory(device, b.buffer, b.memory, 0), "vkBindBufferMemory");
        check(vkMapMemory(device, b.memory, 0, VK_WHOLE_SIZE, 0, &b.mapped), "vkMapMemory");
        if (data) std::memcpy(b.mapped, data, size);
        return b;
    }

    Texture make_image(VkImageType type, VkFormat format, uint32_t w, uint32_t h, uint32_t levels,
                       VkImageUsageFlags usage, VkImageAspectFlags aspect) {
        Texture t;
        VkImageCreateInfo ici{.sType = VK_STRUCTURE_TYPE_IMAGE_CREATE_INFO};
        ici.imageType = type;
        ici.format = format;
        ici.extent = {w, h, 1};
        ici.mipLevels = levels;
        ici.arrayLayers = 1;
        ici.samples = VK_SAMPLE_COUNT_1_BIT;
        ici.tiling = VK_IMAGE_TILING_OPTIMAL;
        ici.usage = usage;
        ici.initialLayout = VK_IMAGE_LAYOUT_UNDEFINED;
        check(vkCreateImage(device, &ici, nullptr, &t.image), "vkCreateImage");
        VkMemoryRequirements req;
        vkGetImageMemoryRequirements(device, t.image, &req);
        t.memory = allocate(req, 0);
        check(vkBindImageMemory(device, t.image, t.memory, 0), "vkBindImageMemory");
        VkImageViewCreateInfo vci{.sType = VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO};
        vci.image = t.image;
        vci.viewType = type == VK_IMAGE_TYPE_1D ? VK_IMAGE_VIEW_TYPE_1D : VK_IMAGE_VIEW_TYPE_2D;
        vci.format = format;
        vci.subresourceRange = {aspect, 0, levels, 0, 1};
        check(vkCreateImageView(device, &vci, nullptr, &t.view), "vkCreateImageView");
        return t;
    }

    void make_resources() {
        vertices = make_buffer(scene.vertices.size() * sizeof(float), VK_BUFFER_USAGE_VERTEX_BUFFER_BIT,
                               scene.vertices.data());
        indices = make_buffer(scene.indices.size() * sizeof(uint32_t), VK_BUFFER_USAGE_INDEX_BUFFER_BIT,
                              scene.indices.data());
        // GL clip z in [-w, w] to Vulkan's [0, w] with the same window depth: z' = (z + w) / 2,
        // computed from the exact double projection and rounded once.
        glm::dmat4 p = scene.perspective_d;
        for (int c = 0; c < 4; ++c) p[c][2] = 0.5 * (p[c][2] + p[c][3]);
        const glm::mat4 perspective(p);
        float ubo[ubo_floats] = {};
        std::memcpy(ubo + ubo_modelview, &scene.modelview[0][0], 16 * sizeof(float));
        std::memcpy(ubo + ubo_perspective, &perspective[0][0], 16 * sizeof(float));
        const glm::mat3 a(scene.marble_a);
        for (int c = 0; c < 3; ++c)
            for (int r = 0; r < 3; ++r) {
                ubo[ubo_normal + 4 * c + r] = scene.normal_matrix[c][r];
                ubo[ubo_a + 4 * c + r] = a[c][r];
            }
        for (int k = 0; k < 3; ++k) {
            ubo[ubo_light_position + k] = scene.light_position[k];
            ubo[ubo_light_color + k] = scene.light_color[k];
        }
        uniforms = make_buffer(sizeof ubo, VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT, ubo);
        permutation = make_buffer(sizeof perlin_permutation, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, perlin_permutation);
        readback =
            make_buffer(VkDeviceSize(scene.width) * scene.height * 4 * sizeof(float), VK_BUFFER_USAGE_TRANSFER_DST_BIT);

        const auto w = uint32_t(scene.width), h = uint32_t(scene.height);
        colour = make_image(VK_IMAGE_TYPE_2D, colour_format, w, h, 1,
                            VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT,
                            VK_IMAGE_ASPECT_COLOR_BIT);
        depth = make_image(VK_IMAGE_TYPE_2D, depth_format, w, h, 1, VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT,
                           VK_IMAGE_ASPECT_DEPTH_BIT);
        const VkImageUsageFlags sampled = VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT;
        auto mips = [&](const MipChain& c) {
            return make_image(VK_IMAGE_TYPE_2D, VK_FORMAT_R8G8B8A8_UNORM, uint32_t(c[0].width), uint32_t(c[0].height),
                              uint32_t(c.size()), sampled, VK_IMAGE_ASPECT_COLOR_BIT);
        };
        auto table = [&](const TextureLevel& l) {
            return make_image(VK_IMAGE_TYPE_1D, VK_FORMAT_R8G8B8A8_UNORM, uint32_t(l.width), 1, 1, sampled,
                              VK_IMAGE_ASPECT_COLOR_BIT);
        };
        kd_tex = mips(scene.kd_tex);
        ks_tex = mips(scene.ks_tex);
        kd_tab = table(scene.kd_tab);
        ks_tab = table(scene.ks_tab);

        // GL's GL_LINEAR_MIPMAP_LINEAR / GL_LINEAR with repeat, no anisotropy; the tables have one
        // level (maxLod 0: GL_LINEAR minification without mipmaps).
        VkSamplerCreateInfo sci{.sType = VK_STRUCTURE_TYPE_SAMPLER_CREATE_INFO};
        sci.magFilter = sci.minFilter = VK_FILTER_LINEAR;
        sci.mipmapMode = VK_SAMPLER_MIPMAP_MODE_LINEAR;
        sci.addressModeU = sci.addressModeV = sci.addressModeW = VK_SAMPLER_ADDRESS_MODE_REPEAT;
        sci.maxLod = float(scene.kd_tex.size() - 1);
        check(vkCreateSampler(device, &sci, nullptr, &mip_sampler), "vkCreateSampler");
        sci.mipmapMode = VK_SAMPLER_MIPMAP_MODE_NEAREST;
        sci.maxLod = 0;
        check(vkCreateSampler(device, &sci, nullptr, &table_sampler), "vkCreateSampler");
    }

    VkCommandBuffer allocate_commands() {
        VkCommandBufferAllocateInfo ai{.sType = VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
        ai.commandPool = pool;
        ai.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
        ai.commandBufferCount = 1;
        VkCommandBuffer cb = VK_NULL_HANDLE;
        check(vkAllocateCommandBuffers(device, &ai, &cb), "vkAllocateCommandBuffers");
        VkCommandBufferBeginInfo bi{.sType = VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
        check(vkBeginCommandBuffer(cb, &bi), "vkBeginCommandBuffer");
        return cb;
    }

    // Submits and waits (vkQueueSubmit + vkWaitForFences: glFinish's equivalent).
    void submit(VkCommandBuffer cb) {
        VkSubmitInfo si{.sType = VK_STRUCTURE_TYPE_SUBMIT_INFO};
        si.commandBufferCount = 1;
        si.pCommandBuffers = &cb;
        check(vkQueueSubmit(queue, 1, &si, fence), "vkQueueSubmit");
        check(vkWaitForFences(device, 1, &fence, VK_TRUE, UINT64_MAX), "vkWaitForFences");
        check(vkResetFences(device, 1, &fence), "vkResetFences");
    }

    void upload_textures() {
        struct Upload {
            const TextureLevel* level;
            VkImage image;
            uint32_t mip;
        };
        std::vector<Upload> uploads;
        for (auto [chain, image] : {std::pair{&scene.kd_tex, kd_tex.image}, std::pair{&scene.ks_tex, ks_tex.image}})
            for (size_t k = 0; k < chain->size(); ++k) uploads.push_back({&(*chain)[k], image, uint32_t(k)});
        uploads.push_back({&scene.kd_tab, kd_tab.image, 0});
        uploads.push_back({&scene.ks_tab, ks_tab.image, 0});
        VkDeviceSize size = 0;
        for (const Upload& u : uploads) size += u.level->rgba8.size();
        Buffer staging = make_buffer(size, VK_BUFFER_USAGE_TRANSFER_SRC_BIT);

        const VkCommandBuffer cb = allocate_commands();
        auto barrier = [&](VkImage image, uint32_t levels, VkImageLayout from, VkImageLayout to, VkAccessFlags src,
                           VkAccessFlags dst, VkPipelineStageFlags src_stage, VkPipelineStageFlags dst_stage) {
            VkImageMemoryBarrier b{.sType = VK_STRUCTURE_TYPE_IMAGE_MEMORY_BARRIER};
            b.srcAccessMask = src;
            b.dstAccessMask = dst;
            b.oldLayout = from;
            b.newLayout = to;
            b.srcQueueFamilyIndex = b.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
            b.image = image;
            b.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, levels, 0, 1};
            vkCmdPipelineBarrier(cb, src_stage, dst_stage, 0, 0, nullptr, 0, nullptr, 1, &b);
        };
        const std::pair<VkImage, uint32_t> images[] = {{kd_tex.image, uint32_t(scene.kd_tex.size())},
                                                       {ks_tex.image, uint32_t(scene.ks_tex.size())},
                                                       {kd_tab.image, 1},
                                                       {ks_tab.image, 1}};
        for (auto [image, levels] : images)
            barrier(image, levels, VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 0,
                    VK_ACCESS_TRANSFER_WRITE_BIT, VK_PIPELINE_STAGE_TOP_OF_PIPE_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT);
        VkDeviceSize offset = 0;
        for (const Upload& u : uploads) {
            std::memcpy(static_cast<uint8_t*>(staging.mapped) + offset, u.level->rgba8.data(), u.level->rgba8.size());
            VkBufferImageCopy copy{};
            copy.bufferOffset = offset;
            copy.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, u.mip, 0, 1};
            copy.imageExtent = {uint32_t(u.level->width), uint32_t(u.level->height), 1};
            vkCmdCopyBufferToImage(cb, staging.buffer, u.image, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1, &copy);
            offset += u.level->rgba8.size();
        }
        for (auto [image, levels] : images)
            barrier(image, levels, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL,
                    VK_ACCESS_TRANSFER_WRITE_BIT, VK_ACCESS_SHADER_READ_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT,
                    VK_PIPELINE_STAGE_FRAGMENT_SHADER_BIT);
        check(vkEndCommandBuffer(cb), "vkEndCommandBuffer");
        submit(cb);
        vkFreeCommandBuffers(device, pool, 1, &cb);
        vkDestroyBuffer(device, staging.buffer, nullptr);
        vkFreeMemory(device, staging.memory, nullptr);
    }

    void make_render_pass() {
        // Cleared on load (glClear's colour (0,0,0,0) and depth 1); the colour is left ready to copy.
        VkAttachmentDescription att[2] = {};
        att[0].format = colour_format;
        att[0].samples = VK_SAMPLE_COUNT_1_BIT;
        att[0].loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;
        att[0].storeOp = VK_ATTACHMENT_STORE_OP_STORE;
        att[0].stencilLoadOp = VK_ATTACHMENT_LOAD_OP_DONT_CARE;
        att[0].stencilStoreOp = VK_ATTACHMENT_STORE_OP_DONT_CARE;
        att[0].initialLayout = VK_IMAGE_LAYOUT_UNDEFINED;
        att[0].finalLayout = VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL;
        att[1] = att[0];
        att[1].format = depth_format;
        att[1].storeOp = VK_ATTACHMENT_STORE_OP_DONT_CARE;
        att[1].finalLayout = VK_IMAGE_LAYOUT_DEPTH_STENCIL_ATTACHMENT_OPTIMAL;
        const VkAttachmentReference colour_ref{0, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL};
        const VkAttachmentReference depth_ref{1, VK_IMAGE_LAYOUT_DEPTH_STENCIL_ATTACHMENT_OPTIMAL};
        VkSubpassDescription sub{};
        sub.pipelineBindPoint = VK_PIPELINE_BIND_POINT_GRAPHICS;
        sub.colorAttachmentCount = 1;
        sub.pColorAttachments = &colour_ref;
        sub.pDepthStencilAttachment = &depth_ref;
        // The previous frame's (or copy's) use of the attachments before this frame's clear; this
        // frame's colour writes before the copy back.
        const VkPipelineStageFlags attachment_stages = VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT |
                                                       VK_PIPELINE_STAGE_EARLY_FRAGMENT_TESTS_BIT |
                                                       VK_PIPELINE_STAGE_LATE_FRAGMENT_TESTS_BIT;
        const VkAccessFlags attachment_writes =
            VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT | VK_ACCESS_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT;
        VkSubpassDependency deps[2] = {};
        deps[0].srcSubpass = VK_SUBPASS_EXTERNAL;
        deps[0].dstSubpass = 0;
        deps[0].srcStageMask = attachment_stages | VK_PIPELINE_STAGE_TRANSFER_BIT;
        deps[0].dstStageMask = attachment_stages;
        deps[0].srcAccessMask = attachment_writes | VK_ACCESS_TRANSFER_READ_BIT;
        deps[0].dstAccessMask = attachment_writes | VK_ACCESS_DEPTH_STENCIL_ATTACHMENT_READ_BIT;
        deps[1].srcSubpass = 0;
        deps[1].dstSubpass = VK_SUBPASS_EXTERNAL;
        deps[1].srcStageMask = VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT;
        deps[1].dstStageMask = VK_PIPELINE_STAGE_TRANSFER_BIT;
        deps[1].srcAccessMask = VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT;
        deps[1].dstAccessMask = VK_ACCESS_TRANSFER_READ_BIT;
        VkRenderPassCreateInfo rpi{.sType = VK_STRUCTURE_TYPE_RENDER_PASS_CREATE_INFO};
        rpi.attachmentCount = 2;
        rpi.pAttachments = att;
        rpi.subpassCount = 1;
        rpi.pSubpasses = &sub;
        rpi.dependencyCount = 2;
        rpi.pDependencies = deps;
        check(vkCreateRenderPass(device, &rpi, nullptr, &render_pass), "vkCreateRenderPass");
        const VkImageView views[2] = {colour.view, depth.view};
        VkFramebufferCreateInfo fbi{.sType = VK_STRUCTURE_TYPE_FRAMEBUFFER_CREATE_INFO};
        fbi.renderPass = render_pass;
        fbi.attachmentCount = 2;
        fbi.pAttachments = views;
        fbi.width = uint32_t(scene.width);
        fbi.height = uint32_t(scene.height);
        fbi.layers = 1;
        check(vkCreateFramebuffer(device, &fbi, nullptr, &framebuffer), "vkCreateFramebuffer");

        // The copy back of the colour attachment, recorded once.
        readback_cmd = allocate_commands();
        VkBufferImageCopy copy{};
        copy.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
        copy.imageExtent = {uint32_t(scene.width), uint32_t(scene.height), 1};
        vkCmdCopyImageToBuffer(readback_cmd, colour.image, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, readback.buffer, 1,
                               &copy);
        VkMemoryBarrier host{.sType = VK_STRUCTURE_TYPE_MEMORY_BARRIER};
        host.srcAccessMask = VK_ACCESS_TRANSFER_WRITE_BIT;
        host.dstAccessMask = VK_ACCESS_HOST_READ_BIT;
        vkCmdPipelineBarrier(readback_cmd, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_PIPELINE_STAGE_HOST_BIT, 0, 1, &host, 0,
                             nullptr, 0, nullptr);
        check(vkEndCommandBuffer(readback_cmd), "vkEndCommandBuffer");
    }

    void make_descriptors() {
        const VkShaderStageFlags both = VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT;
        const VkDescriptorSetLayoutBinding bindings[] = {
            {0, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, 1, both, nullptr},
            {1, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 1, VK_SHADER_STAGE_FRAGMENT_BIT, nullptr},
            {2, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 1, VK_SHADER_STAGE_FRAGMENT_BIT, nullptr},
            {3, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1, VK_SHADER_STAGE_FRAGMENT_BIT, nullptr}};
        VkDescriptorSetLayoutCreateInfo li{.sType = VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO};
        li.bindingCount = uint32_t(std::size(bindings));
        li.pBindings = bindings;
        check(vkCreateDescriptorSetLayout(device, &li, nullptr, &set_layout), "vkCreateDescriptorSetLayout");
        VkPipelineLayoutCreateInfo pli{.sType = VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO};
        pli.setLayoutCount = 1;
        pli.pSetLayouts = &set_layout;
        check(vkCreatePipelineLayout(device, &pli, nullptr, &pipeline_layout), "vkCreatePipelineLayout");

        const VkDescriptorPoolSize sizes[] = {{VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, 2},
                                              {VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 4},
                                              {VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 2}};
        VkDescriptorPoolCreateInfo dpi{.sType = VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
        dpi.maxSets = 2;
        dpi.poolSizeCount = uint32_t(std::size(sizes));
        dpi.pPoolSizes = sizes;
        check(vkCreateDescriptorPool(device, &dpi, nullptr, &descriptor_pool), "vkCreateDescriptorPool");
        const VkDescriptorSetLayout layouts[2] = {set_layout, set_layout};
        VkDescriptorSetAllocateInfo ai{.sType = VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO};
        ai.descriptorPool = descriptor_pool;
        ai.descriptorSetCount = 2;
        ai.pSetLayouts = layouts;
        check(vkAllocateDescriptorSets(device, &ai, sets), "vkAllocateDescriptorSets");

        const VkDescriptorBufferInfo ubo{uniforms.buffer, 0, VK_WHOLE_SIZE};
        const VkDescriptorBufferInfo perm{permutation.buffer, 0, VK_WHOLE_SIZE};
        for (int s = 0; s < 2; ++s) {
            const bool phong = s == int(Shading::phong);
            const VkDescriptorImageInfo kd{phong ? mip_sampler : table_sampler, phong ? kd_tex.view : kd_tab.view,
                                           VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL};
            const VkDescriptorImageInfo ks{phong ? mip_sampler : table_sampler, phong ? ks_tex.view : ks_tab.view,
                                           VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL};
            VkWriteDescriptorSet w[4] = {};
            for (uint32_t b = 0; b < 4; ++b) {
                w[b].sType = VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET;
                w[b].dstSet = sets[s];
                w[b].dstBinding = b;
                w[b].descriptorCount = 1;
                w[b].descriptorType = bindings[b].descriptorType;
            }
            w[0].pBufferInfo = &ubo;
            w[1].pImageInfo = &kd;
            w[2].pImageInfo = &ks;
            w[3].pBufferInfo = &perm;
            vkUpdateDescriptorSets(device, 4, w, 0, nullptr);
        }
    }

    VkShaderModule load_module(const std::string& name) {
        const std::string path = spirv_dir + "/" + name + ".spv";
        std::ifstream f(path, std::ios::binary | std::ios::ate);
        const std::streamoff size = f ? std::streamoff(f.tellg()) : -1;
        if (size <= 0) throw std::runtime_error("vulkan: cannot read the SPIR-V file " + path);
        std::vector<uint32_t> words(size_t(size + 3) / 4);
        f.seekg(0);
        if (!f.read(reinterpret_cast<char*>(words.data()), size) || size % 4 != 0 || words[0] != 0x07230203u)
            throw std::runtime_error("vulkan: " + path + " is not a SPIR-V module");
        VkShaderModuleCreateInfo smi{.sType = VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO};
        smi.codeSize = size_t(size);
        smi.pCode = words.data();
        VkShaderModule m = VK_NULL_HANDLE;
        if (vkCreateShaderModule(device, &smi, nullptr, &m) != VK_SUCCESS)
            throw std::runtime_error("vulkan: vkCreateShaderModule refused " + path);
        return m;
    }

    VkCommandBuffer record_frame(VkPipeline pipeline, Shading which, bool query) {
        const VkCommandBuffer cb = allocate_commands();
        if (query) vkCmdResetQueryPool(cb, query_pool, 0, 1);
        VkClearValue clear[2] = {};
        clear[0].color = {{0, 0, 0, 0}};
        clear[1].depthStencil = {1.0f, 0};
        VkRenderPassBeginInfo rbi{.sType = VK_STRUCTURE_TYPE_RENDER_PASS_BEGIN_INFO};
        rbi.renderPass = render_pass;
        rbi.framebuffer = framebuffer;
        rbi.renderArea = {{0, 0}, {uint32_t(scene.width), uint32_t(scene.height)}};
        rbi.clearValueCount = 2;
        rbi.pClearValues = clear;
        vkCmdBeginRenderPass(cb, &rbi, VK_SUBPASS_CONTENTS_INLINE);
        vkCmdBindPipeline(cb, VK_PIPELINE_BIND_POINT_GRAPHICS, pipeline);
        vkCmdBindDescriptorSets(cb, VK_PIPELINE_BIND_POINT_GRAPHICS, pipeline_layout, 0, 1, &sets[int(which)], 0,
                                nullptr);
        const VkDeviceSize zero = 0;
        vkCmdBindVertexBuffers(cb, 0, 1, &vertices.buffer, &zero);
        vkCmdBindIndexBuffer(cb, indices.buffer, 0, VK_INDEX_TYPE_UINT32);
        if (query) vkCmdBeginQuery(cb, query_pool, 0, VK_QUERY_CONTROL_PRECISE_BIT);
        vkCmdDrawIndexed(cb, uint32_t(scene.indices.size()), 1, 0, 0, 0);
        if (query) vkCmdEndQuery(cb, query_pool, 0);
        vkCmdEndRenderPass(cb);
        check(vkEndCommandBuffer(cb), "vkEndCommandBuffer");
        return cb;
    }

    Pipeline build(Shading which) {
        Pipeline p;
        const auto t0 = Clock::now();
        const VkShaderModule vs = load_module("peer.vert");
        VkShaderModule fs = VK_NULL_HANDLE;
        try {
            fs = load_module(std::string(shading_name(which)) + ".frag");
        } catch (...) {
            vkDestroyShaderModule(device, vs, nullptr);
            throw;
        }
        VkPipelineShaderStageCreateInfo stages[2] = {};
        for (auto& s : stages) {
            s.sType = VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO;
            s.pName = "main";
        }
        stages[0].stage = VK_SHADER_STAGE_VERTEX_BIT;
        stages[0].module = vs;
        stages[1].stage = VK_SHADER_STAGE_FRAGMENT_BIT;
        stages[1].module = fs;

        const VkVertexInputBindingDescription binding{0, PeerScene::floats_per_vertex * sizeof(float),
                                                      VK_VERTEX_INPUT_RATE_VERTEX};
        const VkVertexInputAttributeDescription attributes[3] = {{0, 0, VK_FORMAT_R32G32B32_SFLOAT, 0},
                                                                 {1, 0, VK_FORMAT_R32G32B32_SFLOAT, 3 * sizeof(float)},
                                                                 {2, 0, VK_FORMAT_R32G32_SFLOAT, 6 * sizeof(float)}};
        VkPipelineVertexInputStateCreateInfo vi{.sType = VK_STRUCTURE_TYPE_PIPELINE_VERTEX_INPUT_STATE_CREATE_INFO};
        vi.vertexBindingDescriptionCount = 1;
        vi.pVertexBindingDescriptions = &binding;
        vi.vertexAttributeDescriptionCount = 3;
        vi.pVertexAttributeDescriptions = attributes;
        VkPipelineInputAssemblyStateCreateInfo ia{.sType = VK_STRUCTURE_TYPE_PIPELINE_INPUT_ASSEMBLY_STATE_CREATE_INFO};
        ia.topology = VK_PRIMITIVE_TOPOLOGY_TRIANGLE_LIST;
        const VkViewport viewport{0, 0, float(scene.width), float(scene.height), 0, 1};
        const VkRect2D scissor{{0, 0}, {uint32_t(scene.width), uint32_t(scene.height)}};
        VkPipelineViewportStateCreateInfo vps{.sType = VK_STRUCTURE_TYPE_PIPELINE_VIEWPORT_STATE_CREATE_INFO};
        vps.viewportCount = 1;
        vps.pViewports = &viewport;
        vps.scissorCount = 1;
        vps.pScissors = &scissor;
        VkPipelineRasterizationStateCreateInfo rs{.sType = VK_STRUCTURE_TYPE_PIPELINE_RASTERIZATION_STATE_CREATE_INFO};
        rs.polygonMode = VK_POLYGON_MODE_FILL;
        rs.cullMode = VK_CULL_MODE_NONE;
        rs.frontFace = VK_FRONT_FACE_COUNTER_CLOCKWISE;
        rs.lineWidth = 1;
        VkPipelineMultisampleStateCreateInfo ms{.sType = VK_STRUCTURE_TYPE_PIPELINE_MULTISAMPLE_STATE_CREATE_INFO};
        ms.rasterizationSamples = VK_SAMPLE_COUNT_1_BIT;
        VkPipelineDepthStencilStateCreateInfo ds{.sType = VK_STRUCTURE_TYPE_PIPELINE_DEPTH_STENCIL_STATE_CREATE_INFO};
        ds.depthTestEnable = VK_TRUE;
        ds.depthWriteEnable = VK_TRUE;
        ds.depthCompareOp = VK_COMPARE_OP_LESS;
        VkPipelineColorBlendAttachmentState blend{};
        blend.colorWriteMask =
            VK_COLOR_COMPONENT_R_BIT | VK_COLOR_COMPONENT_G_BIT | VK_COLOR_COMPONENT_B_BIT | VK_COLOR_COMPONENT_A_BIT;
        VkPipelineColorBlendStateCreateInfo cbs{.sType = VK_STRUCTURE_TYPE_PIPELINE_COLOR_BLEND_STATE_CREATE_INFO};
        cbs.attachmentCount = 1;
        cbs.pAttachments = &blend;
        VkGraphicsPipelineCreateInfo gpi{.sType = VK_STRUCTURE_TYPE_GRAPHICS_PIPELINE_CREATE_INFO};
        gpi.stageCount = 2;
        gpi.pStages = stages;
        gpi.pVertexInputState = &vi;
        gpi.pInputAssemblyState = &ia;
        gpi.pViewportState = &vps;
        gpi.pRasterizationState = &rs;
        gpi.pMultisampleState = &ms;
        gpi.pDepthStencilState = &ds;
        gpi.pColorBlendState = &cbs;
        gpi.layout = pipeline_layout;
        gpi.renderPass = render_pass;
        const VkResult r = vkCreateGraphicsPipelines(device, VK_NULL_HANDLE, 1, &gpi, nullptr, &p.pipeline);
        vkDestroyShaderModule(device, vs, nullptr);
        vkDestroyShaderModule(device, fs, nullptr);
        check(r, (std::string("vkCreateGraphicsPipelines (") + shading_name(which) + ")").c_str());
        p.compile_ms = ms_since(t0);

        p.frame = record_frame(p.pipeline, which, false);
        if (precise_queries) p.query_frame = record_frame(p.pipeline, which, true);
        const auto t1 = Clock::now();
        submit(p.frame);
        p.first_frame_ms = ms_since(t1);
        return p;
    }
};

VulkanRenderer::VulkanRenderer(const PeerScene& scene, std::string spirv_dir)
    : impl_(std::make_unique<Impl>(scene, std::move(spirv_dir))) {}
VulkanRenderer::~VulkanRenderer() = default;

std::string VulkanRenderer::renderer() const {
    const VkPhysicalDeviceProperties& p = impl_->properties;
    auto version = [](uint32_t v) {
        return std::to_string(VK_VERSION_MAJOR(v)) + "." + std::to_string(VK_VERSION_MINOR(v)) + "." +
               std::to_string(VK_VERSION_PATCH(v));
    };
    return std::string(p.deviceName) + ", Vulkan " + version(p.apiVersion) + ", driver version " +
           std::to_string(p.driverVersion) + ", " + std::to_string(p.limits.subPixelPrecisionBits) + " sub-pixel bits";
}

int VulkanRenderer::subpixel_bits() const { return int(impl_->properties.limits.subPixelPrecisionBits); }

VulkanTiming VulkanRenderer::render(Shading which, Image& out, int frames, int warmup) {
    Impl& v = *impl_;
    auto& pipeline = v.pipelines[int(which)];
    if (!pipeline) pipeline = v.build(which);

    VulkanTiming t;
    t.compile_ms = pipeline->compile_ms;
    t.first_frame_ms = pipeline->first_frame_ms;
    for (int i = 0; i < warmup; ++i) {
        const bool query = i == 0 && v.precise_queries;
        v.submit(query ? pipeline->query_frame : pipeline->frame);
        if (query) {
            uint64_t n = 0;
            check(vkGetQueryPoolResults(v.device, v.query_pool, 0, 1, sizeof n, &n, sizeof n,
                                        VK_QUERY_RESULT_64_BIT | VK_QUERY_RESULT_WAIT_BIT),
                  "vkGetQueryPoolResults");
            t.samples_passed = int64_t(n);
        }
    }
    std::vector<double> ms(size_t(std::max(frames, 1)));
    for (double& m : ms) {
        const auto t0 = Clock::now();
        v.submit(pipeline->frame);
        m = ms_since(t0);
    }
    t.frames = int(ms.size());
    t.min_ms = *std::min_element(ms.begin(), ms.end());
    std::nth_element(ms.begin(), ms.begin() + ms.size() / 2, ms.end());
    t.median_ms = ms[ms.size() / 2];
    if (ms.size() % 2 == 0)
        t.median_ms = 0.5 * (t.median_ms + *std::max_element(ms.begin(), ms.begin() + ms.size() / 2));

    v.submit(v.readback_cmd);
    out.resize(v.scene.width, v.scene.height);
    std::memcpy(out.rgba.data(), v.readback.mapped, out.rgba.size() * sizeof(float));
    return t;
}

}  // namespace smash::peer
