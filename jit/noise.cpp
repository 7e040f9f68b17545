// Perlin's improved noise and its gradient on SIMD lanes: lattice, permutation hashes, fade and
// interpolation (value and dual-number gradient).
#include "texture.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include <llvm/IR/Constants.h>
#include <llvm/IR/Intrinsics.h>
#include <llvm/IR/IntrinsicsX86.h>

#include "smash/error.hpp"
#include "smash/ir/texture.hpp"

namespace smash::jit {

using llvm::Value;

// The lattice cell (wrapped to the period) and the fraction of each axis of a noise point; the
// permutation table on first use.
void TextureLowering::noise_lattice(const Value* const* p, int n, int dims, Value** cell, Value** frac) {
    if (!perm_) {
        std::vector<llvm::Constant*> v;
        for (int i = 0; i < 512; ++i) v.push_back(b_.getInt32(ir::perlin_permutation[i]));
        auto* type = llvm::ArrayType::get(b_.getInt32Ty(), 512);
        perm_ = new llvm::GlobalVariable(m_, type, true, llvm::GlobalValue::PrivateLinkage,
                                         llvm::ConstantArray::get(type, v), "perlin_permutation");
    }
    auto floor = [&](Value* x) { return b_.CreateUnaryIntrinsic(llvm::Intrinsic::floor, x); };
    for (int a = 0; a < dims; ++a) {
        Value* x = a < n ? const_cast<Value*>(p[a]) : fsplat(0.0f);
        x = b_.CreateSelect(b_.CreateFCmpOLT(b_.CreateUnaryIntrinsic(llvm::Intrinsic::fabs, x), fsplat(INFINITY)), x,
                            fsplat(0.0f));
        // The cell and the fraction are exact in float (x - floor(x) needs no more bits than x);
        // the period is taken on the integer cell, never by adding 256 to x (which would round).
        Value* fl = floor(x);
        Value* wrapped = b_.CreateFSub(fl, b_.CreateFMul(floor(b_.CreateFMul(fl, fsplat(1.0f / 256))), fsplat(256.0f)));
        cell[a] = b_.CreateAnd(b_.CreateFPToSI(wrapped, vi_), isplat(255));
        frac[a] = b_.CreateFSub(x, fl);
    }
}

// Whether the function being lowered may use AVX-512 VBMI's byte permutes (its target features,
// which are the host's).
bool TextureLowering::byte_permutes() const {
    if (width_ != 16) return false;
    const llvm::Function* f = b_.GetInsertBlock()->getParent();
    if (!f->hasFnAttribute("target-features")) return false;
    const llvm::StringRef features = f->getFnAttribute("target-features").getValueAsString();
    return (features + ",").str().find("+avx512vbmi,") != std::string::npos;
}

// perm[index] for every lane of every index vector (16 lanes each, every index in [0, 511]),
// by byte permutes: the table's first 256 entries (the doubled table repeats them, so index & 255
// reads the same) in four 64-byte registers; 64 indices at a time, VPERMI2B picks each one's entry
// among 128 from two registers, the index's bit 7 which two. 14 lookups of a 3D noise take 8
// permutes and 4 blends instead of 14 gathers.
std::vector<Value*> TextureLowering::permute_lookup(const std::vector<Value*>& index) {
    auto* bytes = llvm::FixedVectorType::get(b_.getInt8Ty(), 64);
    if (!perm_bytes_[0])
        for (int r = 0; r < 4; ++r) {
            std::vector<uint8_t> entries(ir::perlin_permutation + 64 * r, ir::perlin_permutation + 64 * (r + 1));
            perm_bytes_[r] = llvm::ConstantDataVector::get(b_.getContext(), entries);
        }
    llvm::Function* vpermi2b = llvm::Intrinsic::getDeclaration(&m_, llvm::Intrinsic::x86_avx512_vpermi2var_qi_512);
    auto* lane_bytes = llvm::FixedVectorType::get(b_.getInt8Ty(), 16);
    std::vector<Value*> out;
    for (size_t first = 0; first < index.size(); first += 4) {
        // Four index vectors' low bytes side by side (the last group repeats its last vector).
        Value* quarter[4];
        for (size_t q = 0; q < 4; ++q)
            quarter[q] = b_.CreateTrunc(index[std::min(first + q, index.size() - 1)], lane_bytes);
        std::vector<int> lo(32), all(64);
        for (int k = 0; k < 32; ++k) lo[size_t(k)] = k;
        for (int k = 0; k < 64; ++k) all[size_t(k)] = k;
        Value* idx = b_.CreateShuffleVector(b_.CreateShuffleVector(quarter[0], quarter[1], lo),
                                            b_.CreateShuffleVector(quarter[2], quarter[3], lo), all);
        Value* low = b_.CreateCall(vpermi2b, {perm_bytes_[0], idx, perm_bytes_[1]});
        Value* high = b_.CreateCall(vpermi2b, {perm_bytes_[2], idx, perm_bytes_[3]});
        Value* entry = b_.CreateSelect(b_.CreateICmpSLT(idx, llvm::ConstantInt::get(bytes, 0)), high, low);
        for (size_t q = 0; q < 4 && first + q < index.size(); ++q) {
            std::vector<int> part(16);
            for (int k = 0; k < 16; ++k) part[size_t(k)] = int(16 * q) + k;
            out.push_back(b_.CreateZExt(b_.CreateShuffleVector(entry, part), vi_));
        }
    }
    return out;
}

// The permutation hash of every lattice corner around the point: corner k (bit a of k: the
// corner's offset on axis a) gets p[p[.. p[X + bx] + Y + by ..] + Z + bz] as Perlin's reference
// (and the 4D extension one level deeper). The two corners that differ on axis a read
// consecutive entries p[h], p[h + 1]: with byte permutes, each its own lookup (permute_lookup);
// else one 64-bit gather fetches both, half the gathered elements of one 32-bit gather per entry
// (every h + 1 stays inside the doubled table).
void TextureLowering::noise_hashes(Value* const* cell, int dims, Value** hash) {
    auto* pairs_type = llvm::FixedVectorType::get(b_.getInt64Ty(), width_);
    const bool permutes = byte_permutes();
    Value* level[16] = {cell[0]};
    for (int a = 0, n = 1; a < dims; ++a, n *= 2) {
        Value* next[16];
        std::vector<Value*> entries;  // byte permutes: p[h], p[h + 1] of each of the level's hashes
        if (permutes) {
            std::vector<Value*> index;
            for (int j = 0; j < n; ++j) index.push_back(level[j]), index.push_back(b_.CreateAdd(level[j], isplat(1)));
            entries = permute_lookup(index);
        }
        for (int j = 0; j < n; ++j) {
            Value *lo, *hi;
            if (permutes) {
                lo = entries[size_t(2 * j)], hi = entries[size_t(2 * j + 1)];
            } else {
                Value* ptrs = b_.CreateInBoundsGEP(b_.getInt32Ty(), perm_, level[j]);
                Value* pair = b_.CreateMaskedGather(pairs_type, ptrs, llvm::Align(4));
                lo = b_.CreateTrunc(pair, vi_);
                hi = b_.CreateTrunc(b_.CreateLShr(pair, llvm::ConstantInt::get(pairs_type, 32)), vi_);
            }
            if (a + 1 < dims) lo = b_.CreateAdd(lo, cell[a + 1]), hi = b_.CreateAdd(hi, cell[a + 1]);
            next[j] = lo;
            next[j | n] = hi;
        }
        for (int j = 0; j < 2 * n; ++j) level[j] = next[j];
    }
    for (int k = 0; k < (1 << dims); ++k) hash[k] = level[k];
}

// Noise is a function of its own per point width (as the gradient and the texture lookups): a
// turbulence calls it once per octave.
Value* TextureLowering::noise(const Value* const* p, int n) {
    const std::string name = "smash_noise" + std::to_string(n);
    llvm::Function* f = m_.getFunction(name);
    if (!f) {
        auto* fty = llvm::FunctionType::get(vf_, {vf_, vf_, vf_, vf_}, false);
        f = declare_shared(name, fty);
        llvm::IRBuilderBase::InsertPointGuard guard(b_);
        b_.SetInsertPoint(&f->getEntryBlock());
        const Value* args[4] = {f->getArg(0), f->getArg(1), f->getArg(2), f->getArg(3)};
        b_.CreateRet(noise_inline(args, n));
    }
    Value* poison = llvm::PoisonValue::get(vf_);
    Value* a[4];
    for (int c = 0; c < 4; ++c) a[c] = c < n ? const_cast<Value*>(p[c]) : poison;
    llvm::CallInst* call = call_shared(f, {a[0], a[1], a[2], a[3]});
    return call;
}

// Ken Perlin's improved noise (2002) in float: the permutation is a constant table read with
// gathers, the 12 gradients are selects.
Value* TextureLowering::noise_inline(const Value* const* p, int n) {
    const int dims = n == 4 ? 4 : 3;
    Value* cell[4];
    Value* frac[4];
    noise_lattice(p, n, dims, cell, frac);
    // The interpolation: in double in the accurate tier (the float version errs by up to
    // ~1.4e-6, above the 2^-20 bound), in float in the fast tier (well inside 2^-11). The corner
    // gradients' dot products, sums of 2 (3 in 4D) terms +-f or +-(f - 1) of the fractions, are
    // taken in float in both tiers, with their selects, then widened: f - 1 and each sum round
    // once (a few 2^-24 per corner, in magnitudes up to 2 or 3), and the interpolation between
    // corners is convex, so the accurate tier stays near 2^-22 + the final rounding.
    const bool wide = tier_ == ir::Tier::Accurate;
    llvm::Type* ft = wide ? static_cast<llvm::Type*>(llvm::FixedVectorType::get(b_.getDoubleTy(), width_)) : vf_;
    auto k = [&](double v) { return llvm::ConstantFP::get(ft, v); };
    auto fade = [&](Value* t) {  // t^3 (t (6t - 15) + 10)
        Value* inner = b_.CreateFAdd(b_.CreateFMul(t, b_.CreateFSub(b_.CreateFMul(t, k(6)), k(15))), k(10));
        return b_.CreateFMul(b_.CreateFMul(b_.CreateFMul(t, t), t), inner);
    };
    auto lerp = [&](Value* t, Value* a, Value* b) { return b_.CreateFAdd(a, b_.CreateFMul(t, b_.CreateFSub(b, a))); };
    auto grad = [&](Value* hash, Value* x, Value* y, Value* z) {
        Value* h = b_.CreateAnd(hash, isplat(15));
        Value* u = b_.CreateSelect(b_.CreateICmpSLT(h, isplat(8)), x, y);
        Value* xz = b_.CreateSelect(b_.CreateOr(b_.CreateICmpEQ(h, isplat(12)), b_.CreateICmpEQ(h, isplat(14))), x, z);
        Value* v = b_.CreateSelect(b_.CreateICmpSLT(h, isplat(4)), y, xz);
        Value* su = b_.CreateSelect(b_.CreateICmpEQ(b_.CreateAnd(h, isplat(1)), isplat(0)), u, b_.CreateFNeg(u));
        Value* sv = b_.CreateSelect(b_.CreateICmpEQ(b_.CreateAnd(h, isplat(2)), isplat(0)), v, b_.CreateFNeg(v));
        return b_.CreateFAdd(su, sv);
    };
    auto widen = [&](Value* v) { return wide ? b_.CreateFPExt(v, ft) : v; };
    if (dims == 4) {
        // The 4D extension (ir::reference_noise4): three permutation levels, then grad4.
        Value* fade4[4];
        for (int a = 0; a < 4; ++a) fade4[a] = fade(widen(frac[a]));
        auto grad4 = [&](Value* hash, Value* const* q) {
            Value* h = b_.CreateAnd(hash, isplat(31));
            Value* a = b_.CreateSelect(b_.CreateICmpSLT(h, isplat(24)), q[0], q[1]);
            Value* bb = b_.CreateSelect(b_.CreateICmpSLT(h, isplat(16)), q[1], q[2]);
            Value* c = b_.CreateSelect(b_.CreateICmpSLT(h, isplat(8)), q[2], q[3]);
            auto sign = [&](Value* v, int bit) {
                return b_.CreateSelect(b_.CreateICmpEQ(b_.CreateAnd(h, isplat(bit)), isplat(0)), v, b_.CreateFNeg(v));
            };
            return b_.CreateFAdd(b_.CreateFAdd(sign(a, 1), sign(bb, 2)), sign(c, 4));
        };
        Value* corner[16];
        Value* hash[16];
        noise_hashes(cell, 4, hash);
        for (int ci = 0; ci < 16; ++ci) {
            Value* q[4];
            for (int a = 0; a < 4; ++a) q[a] = (ci >> a) & 1 ? b_.CreateFSub(frac[a], fsplat(1.0f)) : frac[a];
            corner[ci] = widen(grad4(hash[ci], q));
        }
        for (int a = 0, m = 16; a < 4; ++a, m /= 2)
            for (int j = 0; j < m / 2; ++j) corner[j] = lerp(fade4[a], corner[2 * j], corner[2 * j + 1]);
        Value* r = b_.CreateFMul(corner[0], k(ir::noise_4d_scale));
        return wide ? b_.CreateFPTrunc(r, vf_) : r;
    }
    Value *x = frac[0], *y = frac[1], *z = frac[2];  // the fractions (exact), and f - 1
    Value *x1 = b_.CreateFSub(x, fsplat(1.0f)), *y1 = b_.CreateFSub(y, fsplat(1.0f)),
          *z1 = b_.CreateFSub(z, fsplat(1.0f));
    Value *u = fade(widen(x)), *v = fade(widen(y)), *w = fade(widen(z));
    Value* h[8];  // corner (bx, by, bz) at bx + 2 by + 4 bz
    noise_hashes(cell, 3, h);
    auto g = [&](int c, Value* gx, Value* gy, Value* gz) { return widen(grad(h[c], gx, gy, gz)); };
    Value* r = lerp(w, lerp(v, lerp(u, g(0, x, y, z), g(1, x1, y, z)), lerp(u, g(2, x, y1, z), g(3, x1, y1, z))),
                    lerp(v, lerp(u, g(4, x, y, z1), g(5, x1, y, z1)), lerp(u, g(6, x, y1, z1), g(7, x1, y1, z1))));
    return wide ? b_.CreateFPTrunc(r, vf_) : r;
}

// The gradient is a function of its own per point width, made once per module and called for
// every noise it differentiates (a turbulence has one per octave): its code is large, and
// instruction selection time grows faster than linearly with block size.
void TextureLowering::noise_gradient(const Value* const* p, int n, Value** out) {
    const std::string name = "smash_noise_gradient" + std::to_string(n);
    auto* ret = llvm::ArrayType::get(vf_, 4);
    llvm::Function* f = m_.getFunction(name);
    if (!f) {
        auto* fty = llvm::FunctionType::get(ret, {vf_, vf_, vf_, vf_}, false);
        f = declare_shared(name, fty);
        llvm::IRBuilderBase::InsertPointGuard guard(b_);
        b_.SetInsertPoint(&f->getEntryBlock());
        const Value* args[4] = {f->getArg(0), f->getArg(1), f->getArg(2), f->getArg(3)};
        Value* result[4] = {nullptr, nullptr, nullptr, nullptr};
        noise_gradient_inline(args, n, result);
        Value* agg = llvm::PoisonValue::get(ret);
        for (int c = 0; c < n; ++c) agg = b_.CreateInsertValue(agg, result[c], c);
        b_.CreateRet(agg);
    }
    Value* poison = llvm::PoisonValue::get(vf_);
    Value* a[4];
    for (int c = 0; c < 4; ++c) a[c] = c < n ? const_cast<Value*>(p[c]) : poison;
    llvm::CallInst* call = call_shared(f, {a[0], a[1], a[2], a[3]});
    for (int c = 0; c < n; ++c) out[c] = b_.CreateExtractValue(call, c);
}

// The gradient of noise(p): the same corners and interpolation carried as dual numbers (value,
// d/dp_0 .. d/dp_{dims-1}). A corner's value is linear in the fraction, with the corner's gradient
// vector as its derivative; a lerp by fade(f_a) adds fade'(f_a) (hi - lo) to d/dp_a. Float in both
// tiers: the level of detail it feeds needs no more.
void TextureLowering::noise_gradient_inline(const Value* const* p, int n, Value** out) {
    const int dims = n == 4 ? 4 : 3;
    Value* cell[4];
    Value* frac[4];
    noise_lattice(p, n, dims, cell, frac);
    auto sign = [&](Value* h, int bit, Value* v) {
        return b_.CreateSelect(b_.CreateICmpEQ(b_.CreateAnd(h, isplat(bit)), isplat(0)), v, b_.CreateFNeg(v));
    };
    // grad(h, q) and grad4(h, q) as the reference (ir/texture_reference.cpp), for any q.
    auto grad = [&](Value* hash, Value* const* q) -> Value* {
        if (dims == 3) {
            Value* h = b_.CreateAnd(hash, isplat(15));
            Value* u = b_.CreateSelect(b_.CreateICmpSLT(h, isplat(8)), q[0], q[1]);
            Value* xz = b_.CreateSelect(b_.CreateOr(b_.CreateICmpEQ(h, isplat(12)), b_.CreateICmpEQ(h, isplat(14))),
                                        q[0], q[2]);
            Value* v = b_.CreateSelect(b_.CreateICmpSLT(h, isplat(4)), q[1], xz);
            return b_.CreateFAdd(sign(h, 1, u), sign(h, 2, v));
        }
        Value* h = b_.CreateAnd(hash, isplat(31));
        Value* a = b_.CreateSelect(b_.CreateICmpSLT(h, isplat(24)), q[0], q[1]);
        Value* bb = b_.CreateSelect(b_.CreateICmpSLT(h, isplat(16)), q[1], q[2]);
        Value* c = b_.CreateSelect(b_.CreateICmpSLT(h, isplat(8)), q[2], q[3]);
        return b_.CreateFAdd(b_.CreateFAdd(sign(h, 1, a), sign(h, 2, bb)), sign(h, 4, c));
    };
    const int corners = 1 << dims;
    Value* v[16];
    Value* g[16][4];
    Value* hashes[16];
    noise_hashes(cell, dims, hashes);
    for (int k = 0; k < corners; ++k) {
        Value* hash = hashes[k];
        Value* q[4];
        for (int a = 0; a < dims; ++a) q[a] = (k >> a) & 1 ? b_.CreateFSub(frac[a], fsplat(1.0f)) : frac[a];
        v[k] = grad(hash, q);
        for (int a = 0; a < dims; ++a) {
            Value* e[4];
            for (int i = 0; i < dims; ++i) e[i] = fsplat(i == a ? 1.0f : 0.0f);
            g[k][a] = grad(hash, e);
        }
    }
    for (int a = 0, m = corners; a < dims; ++a, m /= 2) {
        Value* f = frac[a];
        Value* f1 = b_.CreateFSub(f, fsplat(1.0f));
        // fade(f) = f^3 (f (6f - 15) + 10), fade'(f) = 30 f^2 (f - 1)^2
        Value* t =
            b_.CreateFMul(b_.CreateFMul(b_.CreateFMul(f, f), f),
                          b_.CreateFAdd(b_.CreateFMul(f, b_.CreateFSub(b_.CreateFMul(f, fsplat(6.0f)), fsplat(15.0f))),
                                        fsplat(10.0f)));
        Value* dt = b_.CreateFMul(fsplat(30.0f), b_.CreateFMul(b_.CreateFMul(f, f), b_.CreateFMul(f1, f1)));
        for (int k = 0; k < m / 2; ++k) {
            Value *lo = v[2 * k], *hi = v[2 * k + 1];
            for (int i = 0; i < dims; ++i) {
                Value* d = b_.CreateFAdd(g[2 * k][i], b_.CreateFMul(t, b_.CreateFSub(g[2 * k + 1][i], g[2 * k][i])));
                g[k][i] = i == a ? b_.CreateFAdd(d, b_.CreateFMul(dt, b_.CreateFSub(hi, lo))) : d;
            }
            v[k] = b_.CreateFAdd(lo, b_.CreateFMul(t, b_.CreateFSub(hi, lo)));
        }
    }
    // Components noise reads as 0 (non-finite ones) have no derivative.
    for (int a = 0; a < n; ++a) {
        Value* r = dims == 4 ? b_.CreateFMul(g[0][a], fsplat(float(ir::noise_4d_scale))) : g[0][a];
        Value* finite = b_.CreateFCmpOLT(b_.CreateUnaryIntrinsic(llvm::Intrinsic::fabs, const_cast<Value*>(p[a])),
                                         fsplat(INFINITY));
        out[a] = b_.CreateSelect(finite, r, fsplat(0.0f));
    }
}

}  // namespace smash::jit
