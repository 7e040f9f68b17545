// Packets: the unit of traffic between the pipeline's units (docs/architecture.md, "Packets"). A
// header word (type, length, depth counter, broadcast flag) and up to 255 payload words.
#pragma once

#include <array>
#include <cstdint>
#include <initializer_list>
#include <span>

namespace smash::pipeline {

// Packet types the pipeline's own units understand. Every unit forwards other types unchanged,
// so a pipeline built with extra units can carry their packets through the standard ones.
enum class PacketType : uint8_t {
    Vertex = 1,    // a vertex: the bound vertex shader's input words, position last
    Fragment = 2,  // a fragment: interpolated words, depth (Param1f), position (Param2us)
    Program = 3,   // a shader program: word 0 is the program's handle in the context
    Begin = 4,     // smBegin: word 0 is the primitive mode
    End = 5,       // smEnd
};

inline constexpr int max_packet_words = 255;

// The header as one 32-bit word: type in bits 0-7, length in 8-15, depth counter in 16-23,
// broadcast flag in bit 24.
struct PacketHeader {
    uint8_t type = 0;
    uint8_t length = 0;      // payload words, not counting the header
    uint8_t depth = 0;       // Program packets: shading units still to pass before loading
    bool broadcast = false;  // delivered to every parallel copy of a unit

    uint32_t pack() const {
        return uint32_t(type) | uint32_t(length) << 8 | uint32_t(depth) << 16 | uint32_t(broadcast) << 24;
    }
    static PacketHeader unpack(uint32_t w) {
        return {uint8_t(w), uint8_t(w >> 8), uint8_t(w >> 16), ((w >> 24) & 1) != 0};
    }
    friend bool operator==(const PacketHeader&, const PacketHeader&) = default;
};

// A packet with its payload inline. Throws smash::Error if built with more than 255 words.
struct Packet {
    PacketHeader header;
    std::array<uint32_t, max_packet_words> words{};

    Packet() = default;
    Packet(uint8_t type, std::span<const uint32_t> payload, uint8_t depth = 0, bool broadcast = false);
    Packet(uint8_t type, std::initializer_list<uint32_t> payload, uint8_t depth = 0, bool broadcast = false)
        : Packet(type, std::span<const uint32_t>(payload.begin(), payload.size()), depth, broadcast) {}
    Packet(PacketType type, std::initializer_list<uint32_t> payload, uint8_t depth = 0, bool broadcast = false)
        : Packet(static_cast<uint8_t>(type), payload, depth, broadcast) {}

    PacketType type() const { return static_cast<PacketType>(header.type); }
    int length() const { return header.length; }
    friend bool operator==(const Packet& a, const Packet& b);
};

}  // namespace smash::pipeline
