#include "checked.hpp"

#include "smash/error.hpp"

namespace smash::pipeline::detail {

namespace {

std::string where(const ir::Program& vs, size_t vertex, const char* call) {
    return "checked mode: vertex " + std::to_string(vertex) + ", " + call + ": shader '" + vs.name + "'";
}

const char* const fix = "; make the sm* calls follow the shader's SmInput* declarations in number, order and kind";

}  // namespace

std::string slot_type_name(ir::Semantic kind, int width) {
    static const char* kinds[] = {"Param", "Point", "Vector", "Normal", "Color", "TexCoord"};
    return std::string(kinds[int(kind)]) + std::to_string(width) + "f";
}

std::string slot_type_name(const ir::Slot& s) { return s.packed ? "Param2us" : slot_type_name(s.semantic, s.width); }

void check_param(const ir::Program& vs, size_t vertex, int param, ir::Semantic kind, int width, bool generic,
                 const char* call) {
    const int params = int(vs.inputs.size()) - 1;  // the last input comes from smVertex*
    if (param >= params)
        throw Error(where(vs, vertex, call) + " declares " + std::to_string(params) +
                    " parameter input(s) before the position, and this is parameter call " + std::to_string(param + 1) +
                    fix);
    const ir::Slot& s = vs.inputs[param];
    if (s.width != width || (!generic && s.semantic != kind))
        throw Error(where(vs, vertex, call) + " declares input " + std::to_string(param) + " '" + s.name + "' as " +
                    slot_type_name(s) + " but the call supplies " +
                    (generic ? "Param" + std::to_string(width) + "f" : slot_type_name(kind, width)) + fix);
}

void check_vertex(const ir::Program& vs, size_t vertex, int params, int width, const char* call) {
    const int expected = int(vs.inputs.size()) - 1;
    if (vs.inputs.empty()) throw Error(where(vs, vertex, call) + " declares no inputs, so it takes no position" + fix);
    if (params != expected)
        throw Error(where(vs, vertex, call) + " declares " + std::to_string(expected) +
                    " parameter input(s) before the position, but " + std::to_string(params) +
                    " parameter call(s) came before this one" + fix);
    const ir::Slot& s = vs.inputs.back();
    if (s.semantic != ir::Semantic::Point || s.width != width)
        throw Error(where(vs, vertex, call) + " declares its last input '" + s.name + "' as " + slot_type_name(s) +
                    " but the call supplies " + slot_type_name(ir::Semantic::Point, width) + fix);
}

void check_arrays(const ir::Program& vs, const std::vector<int>& sizes) {
    for (size_t i = vs.inputs.size(); i < sizes.size(); ++i)
        if (sizes[i])
            throw Error("checked mode: shader '" + vs.name + "' declares " + std::to_string(vs.inputs.size()) +
                        " input(s) but smParamPointer set array " + std::to_string(i) +
                        " for this draw; set one array per SmInput* declaration, in order");
}

}  // namespace smash::pipeline::detail
