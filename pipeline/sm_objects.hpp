// Internal: the C API's attributes and textures, found by name (sm_objects.cpp), as the shader
// calls (sm_shader_values.cpp) see them.
#pragma once

#include <cstdint>
#include <string>

#include "smash/frontend/attribute.hpp"
#include "smash/ir/program.hpp"

namespace smash::capi {

struct AttributeInfo {
    uint32_t id = 0;
    bool matrix = false;
    SmMatrixShape shape = SmMatrixShape::General;  // matrices
    SmKind kind = SmKind::Param;                   // tuples
    int width = 0;                                 // tuples
};

struct TextureInfo {
    uint32_t id = 0;
    ir::TextureKind kind = ir::TextureKind::Tex2D;
    int channels = 0;
};

// Throw Coded{SM_INVALID_NAME} naming `where` for a name the C API has no object of.
AttributeInfo find_attribute(const char* name, const std::string& where);
TextureInfo find_texture(const char* name, const std::string& where);

// SM_PARAM .. SM_TEXCOORD as a kind; false for anything else (SM_PARAM2US too).
bool kind_of_semantic(unsigned semantic, SmKind& kind);

}  // namespace smash::capi
