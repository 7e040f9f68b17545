// The value types of the IR: float tuples of 1 to 4 components and boolean lane masks.
#pragma once

#include <cstdint>
#include <string>

namespace smash::ir {

enum class Scalar : uint8_t {
    Void,  // statements (outputs) produce no value
    F32,   // IEEE binary32 per component
    Bool,  // a per-lane truth value (comparison results, select conditions)
};

struct Type {
    Scalar scalar = Scalar::Void;
    uint8_t width = 0;  // components, 1..4 (0 for Void)

    static constexpr Type f32(int n) { return {Scalar::F32, static_cast<uint8_t>(n)}; }
    static constexpr Type boolean(int n = 1) { return {Scalar::Bool, static_cast<uint8_t>(n)}; }
    static constexpr Type none() { return {Scalar::Void, 0}; }

    constexpr bool is_float() const { return scalar == Scalar::F32; }
    constexpr bool is_bool() const { return scalar == Scalar::Bool; }
    constexpr bool is_void() const { return scalar == Scalar::Void; }
    friend constexpr bool operator==(Type, Type) = default;
};

// "f32x3", "bool", "void".
std::string to_string(Type t);

}  // namespace smash::ir
