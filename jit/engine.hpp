// Internal, in the LLVM backend plugin: the host target machine and the code generator that turns
// a lowered kernel module into a relocatable object (loader.hpp links it).
#pragma once

#include <memory>
#include <mutex>
#include <string>

#include <llvm/IR/LLVMContext.h>
#include <llvm/IR/Module.h>
#include <llvm/Target/TargetMachine.h>
#include <llvm/Target/TargetOptions.h>

namespace smash::jit {

class Engine {
public:
    // The shared engine, created on first use.
    static Engine& get();

    const std::string& cpu() const { return cpu_; }
    const std::string& features() const { return features_; }
    bool has_feature(const std::string& f) const;
    // Optimises the module and generates its relocatable object. Thread-safe; calls from different
    // threads compile in parallel. `quick`: the first tier's cheap pipeline (see kernel.hpp).
    std::string compile_object(llvm::Module& module, const std::string& symbol, bool quick = false);

private:
    Engine();
    std::unique_ptr<llvm::TargetMachine> create_target_machine() const;

    const llvm::Target* target_ = nullptr;
    std::string triple_, cpu_, features_;
    std::mutex mutex_;
};

}  // namespace smash::jit
