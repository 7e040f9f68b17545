// The compositor's names (blend.hpp); its arithmetic is compositor.hpp, the stage compositor_stage.hpp.
#include "compositor.hpp"

namespace smash::pipeline {

const char* to_string(BlendEquation e) {
    switch (e) {
    case BlendEquation::Add: return "Add";
    case BlendEquation::Subtract: return "Subtract";
    case BlendEquation::ReverseSubtract: return "ReverseSubtract";
    case BlendEquation::Min: return "Min";
    case BlendEquation::Max: return "Max";
    }
    return nullptr;
}

const char* to_string(BlendFactor f) {
    switch (f) {
    case BlendFactor::Zero: return "Zero";
    case BlendFactor::One: return "One";
    case BlendFactor::SrcColor: return "SrcColor";
    case BlendFactor::OneMinusSrcColor: return "OneMinusSrcColor";
    case BlendFactor::DstColor: return "DstColor";
    case BlendFactor::OneMinusDstColor: return "OneMinusDstColor";
    case BlendFactor::SrcAlpha: return "SrcAlpha";
    case BlendFactor::OneMinusSrcAlpha: return "OneMinusSrcAlpha";
    case BlendFactor::DstAlpha: return "DstAlpha";
    case BlendFactor::OneMinusDstAlpha: return "OneMinusDstAlpha";
    case BlendFactor::ConstantColor: return "ConstantColor";
    case BlendFactor::OneMinusConstantColor: return "OneMinusConstantColor";
    case BlendFactor::ConstantAlpha: return "ConstantAlpha";
    case BlendFactor::OneMinusConstantAlpha: return "OneMinusConstantAlpha";
    case BlendFactor::SrcAlphaSaturate: return "SrcAlphaSaturate";
    }
    return nullptr;
}

}  // namespace smash::pipeline
