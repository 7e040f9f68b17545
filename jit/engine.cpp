#include "engine.hpp"

#include <cstdio>
#include <cstdlib>
#include <mutex>
#include <string>
#include <vector>

#include <llvm/IR/LegacyPassManager.h>
#include <llvm/IR/PassTimingInfo.h>
#include <llvm/IR/Verifier.h>
#include <llvm/MC/TargetRegistry.h>
#include <llvm/Passes/PassBuilder.h>
#include <llvm/Support/CommandLine.h>
#include <llvm/Support/MemoryBuffer.h>
#include <llvm/Support/TargetSelect.h>
#include <llvm/Support/raw_ostream.h>
#include <llvm/TargetParser/Host.h>
#include <llvm/TargetParser/SubtargetFeature.h>
#include <llvm/Transforms/Scalar/EarlyCSE.h>
#include <llvm/Transforms/Scalar/SROA.h>
#include <llvm/Transforms/Scalar/SimplifyCFG.h>
#include <llvm/Transforms/Utils/Cloning.h>

#include "backend.hpp"
#include "lower.hpp"
#include "smash/env.hpp"
#include "smash/error.hpp"

namespace smash::jit {

Engine& Engine::get() {
    // Never destroyed: kernels held by a program's static objects may outlive any order of
    // destruction; the process's end frees everything.
    static Engine* engine = new Engine;
    return *engine;
}

Engine::Engine() {
    llvm::InitializeNativeTarget();
    llvm::InitializeNativeTargetAsmPrinter();
    // SMASH_LLVM_ARGS: options for LLVM itself, e.g. "-time-passes" (a debug knob).
    if (const char* args = std::getenv("SMASH_LLVM_ARGS")) {
        static std::vector<std::string> words;
        static std::vector<const char*> argv{"smash"};
        std::string w;
        for (const char* c = args;; ++c) {
            if (*c == ' ' || *c == 0) {
                if (!w.empty()) words.push_back(w), w.clear();
                if (*c == 0) break;
            } else {
                w += *c;
            }
        }
        for (const std::string& x : words) argv.push_back(x.c_str());
        llvm::cl::ParseCommandLineOptions(static_cast<int>(argv.size()), argv.data(), "smash");
    }
    // The host: its triple, CPU name and every feature it reports (what ORC's detectHost does).
    triple_ = llvm::sys::getProcessTriple();
    std::string error;
    target_ = llvm::TargetRegistry::lookupTarget(triple_, error);
    if (!target_) throw Error("JIT: no LLVM target for the host '" + triple_ + "': " + error);
    cpu_ = llvm::sys::getHostCPUName().str();
    llvm::SubtargetFeatures features;
    for (const auto& feature : llvm::sys::getHostCPUFeatures())
        features.AddFeature(feature.getKey(), feature.getValue());
    features_ = features.getString();
}

// As ORC's JITTargetMachineBuilder makes it: JIT=true picks the large code model on x86-64, which
// the kernels' relocations and smash's loader assume.
std::unique_ptr<llvm::TargetMachine> Engine::create_target_machine() const {
    std::unique_ptr<llvm::TargetMachine> tm(
        target_->createTargetMachine(triple_, cpu_, features_, llvm::TargetOptions(), std::nullopt, std::nullopt,
                                     llvm::CodeGenOptLevel::Aggressive, /*JIT=*/true));
    if (!tm) throw Error("JIT: LLVM could not create a target machine for " + triple_ + " (" + cpu_ + ")");
    return tm;
}

bool Engine::has_feature(const std::string& f) const {
    return features_.find("+" + f + ",") != std::string::npos ||
           (features_.size() >= f.size() + 1 &&
            features_.compare(features_.size() - f.size() - 1, std::string::npos, "+" + f) == 0);
}

std::string Engine::compile_object(llvm::Module& module, const std::string& symbol, bool quick) {
    // A target machine per call: LLVM's pass pipeline and target machines are not shared across
    // threads, and creating one costs well under a millisecond.
    std::unique_ptr<llvm::TargetMachine> tm;
    {
        std::lock_guard lock(mutex_);
        tm = create_target_machine();
    }
    // Quick: FastISel and the fast register allocator. Neither changes a result: the IR has no
    // fast-math flags, and instruction selection maps each IEEE operation to the same one.
    if (quick) tm->setOptLevel(llvm::CodeGenOptLevel::None);
    module.setDataLayout(tm->createDataLayout());
    module.setTargetTriple(tm->getTargetTriple().str());
    if (env_switch("SMASH_VERIFY_LLVM", false) && llvm::verifyModule(module, &llvm::errs()))
        throw Error("JIT: the generated LLVM IR for '" + symbol + "' does not verify (see stderr)");

    llvm::LoopAnalysisManager lam;
    llvm::FunctionAnalysisManager fam;
    llvm::CGSCCAnalysisManager cgam;
    llvm::ModuleAnalysisManager mam;
    llvm::PassBuilder pb(tm.get());
    pb.registerModuleAnalyses(mam);
    pb.registerCGSCCAnalyses(cgam);
    pb.registerFunctionAnalyses(fam);
    pb.registerLoopAnalyses(lam);
    pb.crossRegisterProxies(lam, fam, cgam, mam);
    if (quick) {
        // The first tier's IR passes: variables into registers, repeated subexpressions once,
        // dead blocks gone. -O1 took 10-12 ms of a phong kernel's 20 (as long as -O3's pipeline,
        // which runs the same function passes more often); these take 1-2 ms, and the code is
        // still register-allocated SSA for the fast instruction selector.
        llvm::FunctionPassManager fpm;
        fpm.addPass(llvm::SROAPass(llvm::SROAOptions::ModifyCFG));
        fpm.addPass(llvm::EarlyCSEPass());
        fpm.addPass(llvm::SimplifyCFGPass());
        llvm::ModulePassManager mpm;
        mpm.addPass(llvm::createModuleToFunctionPassAdaptor(std::move(fpm)));
        mpm.run(module, mam);
    } else {
        pb.buildPerModuleDefaultPipeline(llvm::OptimizationLevel::O3).run(module, mam);
    }

    if (env_switch("SMASH_DUMP_LLVM", false)) {
        std::lock_guard lock(mutex_);
        llvm::errs() << "; optimised LLVM IR of " << symbol << "\n" << module << "\n";
    }
    if (env_switch("SMASH_DUMP_ASM", false)) {
        std::unique_ptr<llvm::Module> copy = llvm::CloneModule(module);
        llvm::SmallString<0> text;
        llvm::raw_svector_ostream os(text);
        llvm::legacy::PassManager pm;
        if (!tm->addPassesToEmitFile(pm, os, nullptr, llvm::CodeGenFileType::AssemblyFile)) {
            pm.run(*copy);
            std::lock_guard lock(mutex_);
            llvm::errs() << "; assembly of " << symbol << "\n" << text << "\n";
        }
    }
    // The code generator for one module: the object as bytes.
    llvm::SmallString<0> object;
    {
        llvm::raw_svector_ostream os(object);
        llvm::legacy::PassManager pm;
        llvm::MCContext* mc = nullptr;
        if (tm->addPassesToEmitMC(pm, mc, os))
            throw Error("JIT: the target machine for " + triple_ + " cannot emit objects");
        pm.run(module);
    }

    if (llvm::TimePassesIsEnabled) {  // SMASH_LLVM_ARGS=-time-passes: one report per kernel
        std::lock_guard lock(mutex_);
        llvm::reportAndResetTimings(&llvm::errs());
    }
    return std::string(object.str());
}

namespace {

// What smash_jit calls through the plugin's entry point.
class LlvmBackend final : public Backend {
public:
    const std::string& cpu() const override { return Engine::get().cpu(); }
    std::string compile(const ir::Program& p, int width, const std::string& symbol, const std::string& name,
                        bool quick) override {
        Engine& engine = Engine::get();
        LoweredModule lowered = lower_program(p, width, symbol, engine.cpu(), engine.features());
        return engine.compile_object(*lowered.module, name, quick);
    }
};

}  // namespace

}  // namespace smash::jit

extern "C" __attribute__((visibility("default"))) smash::jit::Backend* smash_jit_llvm_backend_v1() {
    static smash::jit::LlvmBackend* backend = new smash::jit::LlvmBackend;  // never destroyed, like the engine
    return backend;
}
