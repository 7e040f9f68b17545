// Internal: the one process-wide LLVM ORC JIT (session, compile layer, host target machine).
#pragma once

#include <atomic>
#include <memory>
#include <mutex>
#include <string>

#include <llvm/ExecutionEngine/Orc/JITTargetMachineBuilder.h>
#include <llvm/ExecutionEngine/Orc/LLJIT.h>
#include <llvm/IR/LLVMContext.h>
#include <llvm/IR/Module.h>
#include <llvm/Target/TargetMachine.h>

namespace smash::jit {

class Engine {
public:
    // The shared engine, created on first use.
    static Engine& get();

    const std::string& cpu() const { return cpu_; }
    const std::string& features() const { return features_; }
    bool has_feature(const std::string& f) const;
    const std::string& llvm_version() const;
    // Optimises the module and generates its relocatable object. Thread-safe; calls from different
    // threads compile in parallel. `quick`: the first tier's cheap pipeline (see kernel.hpp).
    std::string compile_object(llvm::Module& module, const std::string& symbol, bool quick = false);
    // Links an object (compiled here or loaded from the disk cache) into a JITDylib of its own,
    // named `name` for profilers. `address` is `symbol`'s; releasing the last copy of `code`
    // frees the JITDylib's memory (never while the kernel can run: a Kernel owns it). Thread-safe.
    struct Linked {
        void* address = nullptr;
        std::shared_ptr<void> code;
    };
    Linked link(const std::string& object, const std::string& name, const std::string& symbol);
    // JITDylibs linked and not yet freed (tests of the bounded process cache).
    size_t live_code() const { return live_.load(); }

private:
    Engine();
    std::unique_ptr<llvm::orc::LLJIT> jit_;
    std::unique_ptr<llvm::orc::JITTargetMachineBuilder> jtmb_;
    std::string cpu_, features_;
    std::mutex mutex_;
    std::atomic<size_t> live_{0};
};

}  // namespace smash::jit
