// Units of the packet pipeline and the chain that connects them: shading units that load
// programs by depth, units that forward what they do not understand, parallel copies that all
// receive broadcast packets. This is the control path; vertices and fragments travel in SoA
// batches (see context.hpp) but obey the same layout.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "smash/kernel/shader_kernel.hpp"
#include "smash/pipeline/packet.hpp"

namespace smash::pipeline {

// What a shading unit can run (the paper's section 3: "vertex shaders might not have texture
// units, and fragment shaders may have a limited number of registers and operations").
struct UnitCaps {
    int max_temporaries = 4096;  // values live at once (see ProgramInfo::temporaries)
    int max_constants = 4096;    // constant-register floats (attribute words)
    int max_instructions = 1 << 20;
    bool textures = true;  // texture lookups allowed
};

// The resources a program needs, as a unit's capabilities count them.
struct ProgramInfo {
    int temporaries = 0;  // most SSA values live at one instruction (linear scan over the program)
    int constants = 0;    // Program::uniform_words()
    int instructions = 0;
    bool textures = false;  // samples a texture (Program::textures)
};
ProgramInfo program_info(const ir::Program& p);

// The programs a pipeline can load; a Program packet carries an index into this table.
class ProgramTable {
public:
    uint32_t add(const SmShader& shader);        // the same shader gets the same handle
    const SmShader& get(uint32_t handle) const;  // throws smash::Error for an unknown handle
    size_t size() const { return shaders_.size(); }

private:
    std::vector<SmShader> shaders_;
};

class Unit {
public:
    virtual ~Unit() = default;
    virtual std::string name() const = 0;
    // Takes one packet and appends what it sends on to `out` (nothing when it absorbs it).
    virtual void receive(const Packet& p, std::vector<Packet>& out) = 0;

    size_t packets_received() const { return received_; }

protected:
    size_t received_ = 0;
};

// Forwards every packet unchanged: the rasterizer's and compositor's place in the control path.
class ForwardingUnit : public Unit {
public:
    explicit ForwardingUnit(std::string name) : name_(std::move(name)) {}
    std::string name() const override { return name_; }
    void receive(const Packet& p, std::vector<Packet>& out) override;

private:
    std::string name_;
};

// A programmable unit. A Program packet with depth counter 0 is loaded (after checking the
// program against the unit's capabilities; smash::Error if it exceeds them) and absorbed; with a
// non-zero counter it is decremented and forwarded. Other packets are forwarded unchanged.
class ShadingUnit : public Unit {
public:
    ShadingUnit(std::string name, UnitCaps caps, const ProgramTable* programs)
        : name_(std::move(name)), caps_(caps), programs_(programs) {}
    std::string name() const override { return name_; }
    void receive(const Packet& p, std::vector<Packet>& out) override;

    const UnitCaps& caps() const { return caps_; }
    // The loaded program (invalid until one is loaded) and how many loads happened.
    const SmShader& program() const { return program_; }
    size_t loads() const { return loads_; }
    // Constant registers: the attribute values (and texture uploads) loaded for the next draw.
    UniformSnapshot& constants() { return constants_; }

    // Throws smash::Error naming the shader, the unit and the capability it exceeds.
    static void check(const SmShader& shader, const std::string& unit, const UnitCaps& caps);

private:
    std::string name_;
    UnitCaps caps_;
    const ProgramTable* programs_;
    SmShader program_;
    size_t loads_ = 0;
    UniformSnapshot constants_;
};

// Stages in sequence, each with one or more parallel copies of a unit.
class Chain {
public:
    void add_stage(std::vector<std::unique_ptr<Unit>> copies);
    // Sends a packet in at the first stage and returns the packets that leave the last one. A
    // broadcast packet goes to every copy of a stage; the copies' streams re-join, so it travels
    // on once (as forwarded by copy 0). Other packets go to copy 0.
    std::vector<Packet> send(const Packet& p);

    int stages() const { return int(stages_.size()); }
    int copies(int stage) const { return int(stages_.at(stage).size()); }
    Unit& unit(int stage, int copy) { return *stages_.at(stage).at(copy); }

private:
    std::vector<std::vector<std::unique_ptr<Unit>>> stages_;
};

}  // namespace smash::pipeline
