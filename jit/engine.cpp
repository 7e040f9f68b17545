#include "engine.hpp"

#include <unistd.h>

#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <mutex>
#include <string>
#include <vector>

#include <llvm/Config/llvm-config.h>
#include <llvm/ExecutionEngine/JITLink/JITLink.h>
#include <llvm/ExecutionEngine/Orc/CompileUtils.h>
#include <llvm/ExecutionEngine/Orc/JITTargetMachineBuilder.h>
#include <llvm/ExecutionEngine/Orc/ObjectLinkingLayer.h>
#include <llvm/ExecutionEngine/Orc/ThreadSafeModule.h>
#include <llvm/IR/LegacyPassManager.h>
#include <llvm/IR/PassTimingInfo.h>
#include <llvm/IR/Verifier.h>
#include <llvm/Passes/PassBuilder.h>
#include <llvm/Transforms/Scalar/EarlyCSE.h>
#include <llvm/Transforms/Scalar/SROA.h>
#include <llvm/Transforms/Scalar/SimplifyCFG.h>
#include <llvm/Support/CommandLine.h>
#include <llvm/Support/MemoryBuffer.h>
#include <llvm/Support/TargetSelect.h>
#include <llvm/Support/raw_ostream.h>
#include <llvm/Transforms/Utils/Cloning.h>

#include "smash/error.hpp"

namespace smash::jit {

namespace {

template <class T>
T unwrap(llvm::Expected<T> value, const char* what) {
    if (!value) throw Error(std::string("JIT: ") + what + ": " + llvm::toString(value.takeError()));
    return std::move(*value);
}

void check(llvm::Error err, const char* what) {
    if (err) throw Error(std::string("JIT: ") + what + ": " + llvm::toString(std::move(err)));
}

// The SLEEF entry points kernels call, resolved to this process's libsleef. Only the variants
// for ISAs the host has are ever called; all are listed so that one table serves every width.
#define SMASH_SLEEF_ISA(X, W, ISA)                                                              \
    X(sinf##W##_u10##ISA) X(cosf##W##_u10##ISA) X(sinf##W##_u35##ISA) X(cosf##W##_u35##ISA)     \
    X(expf##W##_u10##ISA) X(exp2f##W##_u10##ISA) X(exp2f##W##_u35##ISA) X(logf##W##_u10##ISA)  \
    X(logf##W##_u35##ISA) X(log2f##W##_u10##ISA) X(log2f##W##_u35##ISA) X(powf##W##_u10##ISA)
#define SMASH_SLEEF_ALL(X) SMASH_SLEEF_ISA(X, 16, avx512f) SMASH_SLEEF_ISA(X, 8, avx2) SMASH_SLEEF_ISA(X, 4, sse4)

// SMASH_PERF_MAP=1: each linked function's address, size and name appended to
// /tmp/perf-<pid>.map, the file perf reads to name JIT code (a debug knob).
class PerfMap : public llvm::orc::ObjectLinkingLayer::Plugin {
public:
    PerfMap() : file_(std::fopen(("/tmp/perf-" + std::to_string(getpid()) + ".map").c_str(), "a")) {}
    ~PerfMap() override {
        if (file_) std::fclose(file_);
    }
    void modifyPassConfig(llvm::orc::MaterializationResponsibility& mr, llvm::jitlink::LinkGraph&,
                          llvm::jitlink::PassConfiguration& config) override {
        // Kernels are named by their JITDylib ("phong0.w16.accurate#3"), helpers by it and their own name.
        const std::string owner = mr.getTargetJITDylib().getName();
        config.PostFixupPasses.push_back([this, owner](llvm::jitlink::LinkGraph& g) {
            std::lock_guard lock(mutex_);
            for (const llvm::jitlink::Symbol* sym : g.defined_symbols())
                if (file_ && sym->hasName() && sym->getSize() > 0 &&
                    (static_cast<unsigned>(sym->getBlock().getSection().getMemProt()) &
                     static_cast<unsigned>(llvm::orc::MemProt::Exec)))
                    std::fprintf(file_, "%llx %llx %s:%s\n", static_cast<unsigned long long>(sym->getAddress().getValue()),
                                 static_cast<unsigned long long>(sym->getSize()), owner.c_str(), sym->getName().str().c_str());
            if (file_) std::fflush(file_);
            return llvm::Error::success();
        });
    }
    llvm::Error notifyFailed(llvm::orc::MaterializationResponsibility&) override { return llvm::Error::success(); }
    llvm::Error notifyRemovingResources(llvm::orc::JITDylib&, llvm::orc::ResourceKey) override {
        return llvm::Error::success();
    }
    void notifyTransferringResources(llvm::orc::JITDylib&, llvm::orc::ResourceKey, llvm::orc::ResourceKey) override {}

private:
    std::FILE* file_;
    std::mutex mutex_;
};

}  // namespace

}  // namespace smash::jit

// sleef.h declares each ISA's functions only when this file is compiled for that ISA; the kernels
// call them, this file only takes their addresses, so plain declarations serve.
extern "C" {
#define SMASH_X(name) void Sleef_##name();
SMASH_SLEEF_ALL(SMASH_X)
#undef SMASH_X
}

namespace smash::jit {

namespace {
// Set once exit has begun (an atexit handler registered as the engine is made, so it runs after
// the destructors of the caches made later and before those of objects made earlier): a kernel
// freed then keeps its code, since LLVM's own statics may already be gone.
std::atomic<bool> g_exiting{false};
}  // namespace

Engine& Engine::get() {
    // Never destroyed: kernels held by a program's static objects may outlive any order of
    // destruction; the process's end frees everything.
    static Engine* engine = [] {
        auto* e = new Engine;
        std::atexit([] { g_exiting = true; });
        return e;
    }();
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
    auto jtmb = unwrap(llvm::orc::JITTargetMachineBuilder::detectHost(), "detecting the host CPU");
    jtmb.setCodeGenOptLevel(llvm::CodeGenOptLevel::Aggressive);
    cpu_ = jtmb.getCPU();
    features_ = jtmb.getFeatures().getString();
    jtmb_ = std::make_unique<llvm::orc::JITTargetMachineBuilder>(jtmb);
    // Concurrent compilation: each module is compiled (in the thread that looks it up) with a
    // target machine of its own, so kernels for different shaders compile in parallel.
    jit_ = unwrap(llvm::orc::LLJITBuilder().setJITTargetMachineBuilder(jtmb).setSupportConcurrentCompilation(true).create(),
                  "creating the LLJIT");

    if (std::getenv("SMASH_PERF_MAP"))
        if (auto* layer = llvm::dyn_cast<llvm::orc::ObjectLinkingLayer>(&jit_->getObjLinkingLayer()))
            layer->addPlugin(std::make_unique<PerfMap>());

    llvm::orc::SymbolMap symbols;
    auto& jd = jit_->getMainJITDylib();
#define SMASH_X(name)                                                                               \
    symbols[jit_->mangleAndIntern("Sleef_" #name)] = llvm::orc::ExecutorSymbolDef(                 \
        llvm::orc::ExecutorAddr::fromPtr(&Sleef_##name), llvm::JITSymbolFlags::Exported | llvm::JITSymbolFlags::Callable);
    SMASH_SLEEF_ALL(SMASH_X)
#undef SMASH_X
    check(jd.define(llvm::orc::absoluteSymbols(std::move(symbols))), "defining the SLEEF symbols");
}

bool Engine::has_feature(const std::string& f) const {
    return features_.find("+" + f + ",") != std::string::npos ||
           (features_.size() >= f.size() + 1 && features_.compare(features_.size() - f.size() - 1, std::string::npos, "+" + f) == 0);
}

const std::string& Engine::llvm_version() const {
    static const std::string version = LLVM_VERSION_STRING;
    return version;
}

std::string Engine::compile_object(llvm::Module& module, const std::string& symbol, bool quick) {
    // A target machine per call: LLVM's pass pipeline and target machines are not shared across
    // threads, and creating one costs well under a millisecond.
    std::unique_ptr<llvm::TargetMachine> tm;
    {
        std::lock_guard lock(mutex_);
        tm = unwrap(jtmb_->createTargetMachine(), "creating a target machine");
    }
    // Quick: FastISel and the fast register allocator. Neither changes a result: the IR has no
    // fast-math flags, and instruction selection maps each IEEE operation to the same one.
    if (quick) tm->setOptLevel(llvm::CodeGenOptLevel::None);
    module.setDataLayout(tm->createDataLayout());
    module.setTargetTriple(tm->getTargetTriple().str());
    if (std::getenv("SMASH_VERIFY_LLVM") && llvm::verifyModule(module, &llvm::errs()))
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


    if (std::getenv("SMASH_DUMP_LLVM")) {
        std::lock_guard lock(mutex_);
        llvm::errs() << "; optimised LLVM IR of " << symbol << "\n" << module << "\n";
    }
    if (std::getenv("SMASH_DUMP_ASM")) {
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
    // The same code generator the LLJIT's compile layer runs (SimpleCompiler), kept as bytes.
    std::unique_ptr<llvm::MemoryBuffer> object = unwrap(llvm::orc::SimpleCompiler(*tm)(module), "generating code");

    if (llvm::TimePassesIsEnabled) {  // SMASH_LLVM_ARGS=-time-passes: one report per kernel
        std::lock_guard lock(mutex_);
        llvm::reportAndResetTimings(&llvm::errs());
    }
    return std::string(object->getBuffer());
}

Engine::Linked Engine::link(const std::string& object, const std::string& name, const std::string& symbol) {
    static std::atomic<uint64_t> serial{0};
    // A JITDylib per kernel: every object defines the same symbol, and a kernel's code can later
    // be freed with its JITDylib. SLEEF comes from the main JITDylib.
    llvm::Expected<llvm::orc::JITDylib&> created = jit_->createJITDylib(name + "#" + std::to_string(serial.fetch_add(1)));
    if (!created) throw Error("JIT: creating a JITDylib: " + llvm::toString(created.takeError()));
    llvm::orc::JITDylib& jd = *created;
    jd.addToLinkOrder(jit_->getMainJITDylib());
    auto free_code = [this](llvm::orc::JITDylib* d) {
        if (g_exiting) return;
        // An error here leaves the code mapped: harmless, so it is not reported.
        llvm::consumeError(jit_->getExecutionSession().removeJITDylib(*d));
        --live_;
    };
    ++live_;
    std::shared_ptr<void> code(&jd, [free_code](void* d) { free_code(static_cast<llvm::orc::JITDylib*>(d)); });
    check(jit_->addObjectFile(jd, llvm::MemoryBuffer::getMemBufferCopy(object, name)), "adding the kernel object");
    return {unwrap(jit_->lookup(jd, symbol), "linking the kernel").toPtr<void*>(), std::move(code)};
}

}  // namespace smash::jit
