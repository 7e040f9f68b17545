// Texture lookups: the descriptor, wrap modes, per-level filtered fetches and the level of detail.
#include "texture.hpp"

#include <cmath>
#include <cstddef>
#include <string>

#include <llvm/IR/Intrinsics.h>
#include <llvm/IR/IntrinsicsX86.h>

#include "smash/error.hpp"
#include "smash/ir/texture.hpp"

namespace smash::jit {

using ir::Wrap;
using llvm::Value;

Value* TextureLowering::descriptor(const ir::TextureBinding& t, Value* uniforms) {
    Value* at = b_.CreateConstInBoundsGEP1_64(b_.getFloatTy(), uniforms, t.offset);
    return b_.CreateAlignedLoad(b_.getPtrTy(), at, llvm::Align(4), "texture");
}

Value* TextureLowering::scalar_i32(Value* desc, size_t offset) {
    return b_.CreateLoad(b_.getInt32Ty(), b_.CreateConstInBoundsGEP1_64(b_.getInt8Ty(), desc, offset));
}

// At 16 lanes (AVX-512) the descriptor's 16-entry array is one vector and each lane's entry one
// permute (vpermd), not a gather.
Value* TextureLowering::level_i32(Value* desc, size_t array_offset, Value* level) {
    static_assert(ir::max_levels == 16);
    Value* base = b_.CreateConstInBoundsGEP1_64(b_.getInt8Ty(), desc, array_offset);
    if (width_ != 16) return gather_i32(base, level);
    Value* table = b_.CreateAlignedLoad(vi_, base, llvm::Align(4));
    return b_.CreateIntrinsic(llvm::Intrinsic::x86_avx512_permvar_si_512, {}, {table, level});
}

// Texel indices reach here in [-1, n] (repeat, after the coordinate's fraction was taken),
// [-1, 2n] (mirror) or anywhere (clamp); every result is inside [0, n).
Value* TextureLowering::wrap(Value* i, Value* n, Wrap mode) {
    switch (mode) {
    case Wrap::Repeat: {
        Value* r = b_.CreateSelect(b_.CreateICmpSLT(i, isplat(0)), b_.CreateAdd(i, n), i);
        return b_.CreateSelect(b_.CreateICmpSGE(r, n), b_.CreateSub(r, n), r);
    }
    case Wrap::Clamp:
        return b_.CreateBinaryIntrinsic(llvm::Intrinsic::smax,
                                        b_.CreateBinaryIntrinsic(llvm::Intrinsic::smin, i, b_.CreateSub(n, isplat(1))),
                                        isplat(0));
    case Wrap::Mirror: {
        Value* n2 = b_.CreateShl(n, 1);
        Value* r = b_.CreateSelect(b_.CreateICmpSLT(i, isplat(0)), b_.CreateAdd(i, n2), i);
        r = b_.CreateSelect(b_.CreateICmpSGE(r, n2), b_.CreateSub(r, n2), r);
        return b_.CreateSelect(b_.CreateICmpSLT(r, n), r, b_.CreateSub(b_.CreateSub(n2, isplat(1)), r));
    }
    }
    return i;
}

// One level's filtered lookup is a function of its own, made once per sampler state in the module
// and called for every lookup and level that shares it: instruction selection, which dominates
// compile time and grows faster than linearly with block size, then sees one copy instead of
// four for a shader with two trilinear textures.
void TextureLowering::sample_level(const ir::TextureBinding& t, Value* desc, Value* level, bool level_zero,
                                   const Value* const* u, int dims, Value* layer, const Wrap* wraps, Value** out) {
    const std::string name = "smash_sample_k" + std::to_string(int(t.kind)) + "c" + std::to_string(t.channels) + "f" +
                             std::to_string(t.filter) + "t" + std::to_string(t.format) + "w" +
                             std::to_string(int(wraps[0])) + std::to_string(int(wraps[1])) +
                             std::to_string(int(wraps[2])) + "d" + std::to_string(dims) + (level_zero ? "z" : "l") +
                             (layer ? "y" : "n");
    llvm::Type* ptr = b_.getPtrTy();
    auto* ret = llvm::ArrayType::get(vf_, 4);
    llvm::Function* f = m_.getFunction(name);
    if (!f) {
        auto* fty = llvm::FunctionType::get(ret, {ptr, vi_, vf_, vf_, vf_, vi_}, false);
        f = declare_shared(name, fty);
        llvm::IRBuilderBase::InsertPointGuard guard(b_);
        b_.SetInsertPoint(&f->getEntryBlock());
        const Value* args[3] = {f->getArg(2), f->getArg(3), f->getArg(4)};
        Value* result[4] = {nullptr, nullptr, nullptr, nullptr};
        sample_level_inline(t, f->getArg(0), level_zero ? nullptr : f->getArg(1), level_zero, args, dims,
                            layer ? f->getArg(5) : nullptr, wraps, result);
        Value* agg = llvm::PoisonValue::get(ret);
        for (int c = 0; c < t.channels; ++c) agg = b_.CreateInsertValue(agg, result[c], c);
        b_.CreateRet(agg);
    }
    Value* poison_i = llvm::PoisonValue::get(vi_);
    Value* poison_f = llvm::PoisonValue::get(vf_);
    llvm::CallInst* call = call_shared(
        f, {desc, level ? level : poison_i, const_cast<Value*>(u[0]), dims > 1 ? const_cast<Value*>(u[1]) : poison_f,
            dims > 2 ? const_cast<Value*>(u[2]) : poison_f, layer ? layer : poison_i});
    for (int c = 0; c < t.channels; ++c) out[c] = b_.CreateExtractValue(call, c);
}

void TextureLowering::sample_level_inline(const ir::TextureBinding& t, Value* desc, Value* level, bool level_zero,
                                          const Value* const* u, int dims, Value* layer, const Wrap* wraps,
                                          Value** out) {
    const size_t sizes[3] = {offsetof(ir::TextureData, width), offsetof(ir::TextureData, height),
                             offsetof(ir::TextureData, depth)};
    // Level sizes follow from level 0 (each level halves, down to 1; cube faces stay 6), so only
    // the level's first texel needs a per-lane gather.
    auto per_level = [&](size_t field) {
        return level_zero ? b_.CreateVectorSplat(width_, scalar_i32(desc, field)) : level_i32(desc, field, level);
    };
    auto level_size = [&](int axis) {
        Value* n0 = b_.CreateVectorSplat(width_, scalar_i32(desc, sizes[axis]));
        if (level_zero || (t.kind == ir::TextureKind::Cube && axis == 2)) return n0;
        return b_.CreateBinaryIntrinsic(llvm::Intrinsic::smax, b_.CreateLShr(n0, level), isplat(1));
    };
    const bool linear = static_cast<ir::Filter>(t.filter) == ir::Filter::Linear;
    Value* n[3] = {nullptr, nullptr, nullptr};
    Value *i0[3], *f[3];
    for (int a = 0; a < dims; ++a) {
        n[a] = level_size(a);
        Value* fn = b_.CreateSIToFP(n[a], vf_);
        Value* ua = const_cast<Value*>(u[a]);
        auto floor = [&](Value* x) { return b_.CreateUnaryIntrinsic(llvm::Intrinsic::floor, x); };
        // Repeat and mirror take the (doubled) period's fraction first, exactly, so that huge
        // coordinates keep their sub-texel position; then non-finite values read 0 and the
        // rest is clamped to +-2^24 so the integer conversion is defined.
        if (wraps[a] == Wrap::Repeat) ua = b_.CreateFSub(ua, floor(ua));
        if (wraps[a] == Wrap::Mirror) {
            Value* half = b_.CreateFMul(ua, fsplat(0.5f));
            ua = b_.CreateFMul(b_.CreateFSub(half, floor(half)), fsplat(2.0f));
        }
        Value* x = b_.CreateFMul(ua, fn);
        if (linear) x = b_.CreateFSub(x, fsplat(0.5f));
        Value* finite = b_.CreateFCmpOLT(b_.CreateUnaryIntrinsic(llvm::Intrinsic::fabs, x), fsplat(INFINITY));
        x = b_.CreateSelect(finite, x, fsplat(0.0f));
        x = b_.CreateMinNum(b_.CreateMaxNum(x, fsplat(-16777216.0f)), fsplat(16777216.0f));
        Value* fl = floor(x);
        i0[a] = b_.CreateFPToSI(fl, vi_);
        f[a] = b_.CreateFSub(x, fl);
    }
    Value* offset = per_level(offsetof(ir::TextureData, offset));
    Value* texels = b_.CreateLoad(
        b_.getPtrTy(), b_.CreateConstInBoundsGEP1_64(b_.getInt8Ty(), desc, offsetof(ir::TextureData, texels)));
    const int corners = linear ? 1 << dims : 1;
    Value* idx[3][2];
    for (int a = 0; a < dims; ++a) {
        idx[a][0] = wrap(i0[a], n[a], wraps[a]);
        if (linear) idx[a][1] = wrap(b_.CreateAdd(i0[a], isplat(1)), n[a], wraps[a]);
    }
    // Per axis, the weights of the texel below and above; RGBA8 bytes are scaled by 1/255 through
    // the first axis's weights (nearest filtering: through the one texel's weight).
    const bool unorm8 = static_cast<ir::TexelFormat>(t.format) == ir::TexelFormat::Unorm8;
    Value* wts[3][2] = {};
    for (int a = 0; a < dims && linear; ++a) {
        wts[a][0] = b_.CreateFSub(fsplat(1.0f), f[a]), wts[a][1] = f[a];
        if (a == 0 && unorm8)
            for (Value*& w : wts[a]) w = b_.CreateFMul(w, fsplat(1.0f / 255.0f));
    }
    // The corners' texel indices: offset + ((z * height + y) * width + x), z the 3D slice or the
    // cube face; row[k] without the x.
    Value* row[8];
    for (int k = 0; k < corners; ++k) {
        Value* z = dims == 3 ? idx[2][(k >> 2) & 1] : layer ? layer : isplat(0);
        Value* y = dims >= 2 ? idx[1][(k >> 1) & 1] : isplat(0);
        Value* h = dims >= 2 ? n[1] : isplat(1);
        row[k] = b_.CreateAdd(offset, b_.CreateMul(b_.CreateAdd(b_.CreateMul(z, h), y), n[0]));
    }
    Value* packed[8] = {};
    if (unorm8 && linear && dims == 2 && !layer && level_zero && width_ == 16) {
        const Value* y[2] = {idx[1][0], idx[1][1]};
        fetch_window(desc, texels, row, idx[0], y, packed);
    } else if (unorm8 && linear) {
        fetch_pairs(texels, row, idx[0], corners, packed);
    }
    for (int c = 0; c < t.channels; ++c) out[c] = nullptr;
    for (int k = 0; k < corners; ++k) {
        Value* w = linear ? nullptr : unorm8 ? fsplat(1.0f / 255.0f) : nullptr;
        for (int a = 0; a < dims && linear; ++a) w = w ? b_.CreateFMul(w, wts[a][(k >> a) & 1]) : wts[a][(k >> a) & 1];
        Value* texel = b_.CreateAdd(row[k], idx[0][k & 1]);
        if (unorm8 && !packed[k]) packed[k] = gather_i32(texels, texel);
        Value* word = unorm8 ? nullptr : b_.CreateShl(texel, 2);
        for (int c = 0; c < t.channels; ++c) {
            Value* g;
            if (unorm8) {  // byte c of the RGBA8 word
                Value* byte = b_.CreateAnd(c ? b_.CreateLShr(packed[k], isplat(8 * c)) : packed[k], isplat(255));
                g = b_.CreateUIToFP(byte, vf_);
            } else {
                g = gather_f32(texels, c ? b_.CreateAdd(word, isplat(c)) : word);
            }
            out[c] = !w ? g : out[c] ? math_.mul_add(w, g, out[c]) : b_.CreateFMul(w, g);
        }
    }
}

// The RGBA8 words of bilinear corners k (x index x[k & 1] in row[k]) in pairs: the two texels of a
// row are neighbours (x[1] = x[0] +- 1) or one texel (clamped, mirrored at an edge) in all lanes
// but those a repeat wraps around the edge, so one 64-bit gather at the smaller index reads both.
// (TextureData keeps a readable word after the last texel for the pair at the very end.) Lanes
// whose texels are apart take single gathers, in a block entered only when some lane needs it.
void TextureLowering::fetch_pairs(Value* texels, Value* const* row, Value* const* x, int corners, Value** out) {
    auto* pairs_type = llvm::FixedVectorType::get(b_.getInt64Ty(), width_);
    Value* lo = b_.CreateBinaryIntrinsic(llvm::Intrinsic::smin, x[0], x[1]);
    Value* d = b_.CreateSub(x[1], x[0]);
    Value* high[2] = {b_.CreateICmpEQ(d, isplat(-1)), b_.CreateICmpEQ(d, isplat(1))};  // x[i] = lo + 1
    for (int k = 0; k < corners; k += 2) {
        Value* ptrs = b_.CreateInBoundsGEP(b_.getInt32Ty(), texels, b_.CreateAdd(row[k], lo));
        Value* pair = b_.CreateMaskedGather(pairs_type, ptrs, llvm::Align(4));
        Value* first = b_.CreateTrunc(pair, vi_);
        Value* second = b_.CreateTrunc(b_.CreateLShr(pair, 32), vi_);
        for (int i = 0; i < 2; ++i) out[k + i] = b_.CreateSelect(high[i], second, first);
    }
    Value* apart = b_.CreateICmpUGT(b_.CreateAdd(d, isplat(1)), isplat(2));  // |d| > 1
    when_any(b_, apart, "texels_apart", out, corners, [&] {
        for (int k = 0; k < corners; ++k) {
            Value* ptrs = b_.CreateInBoundsGEP(b_.getInt32Ty(), texels, b_.CreateAdd(row[k], x[k & 1]));
            out[k] = b_.CreateMaskedGather(vi_, ptrs, llvm::Align(4), apart, out[k]);
        }
    });
}

// The four RGBA8 words of a level-0 bilinear 2D lookup (corner k at x[k & 1], y[k >> 1]) where a
// 16-lane vector's texels lie within 16 columns and 4 rows of the level, as where a texture is
// magnified: those 4 rows of 16 words are 4 loads, and each corner of each lane is picked from
// them by two VPERMI2D and a blend, instead of gathers. The same words, so the same bits. Vectors
// whose texels spread wider, or wrap around an edge, take fetch_pairs.
void TextureLowering::fetch_window(Value* desc, Value* texels, Value* const* row, Value* const* x,
                                   const Value* const* y, Value** out) {
    Value* n0 = scalar_i32(desc, offsetof(ir::TextureData, width));
    Value* n1 = scalar_i32(desc, offsetof(ir::TextureData, height));
    Value* y0 = const_cast<Value*>(y[0]);
    Value* y1 = const_cast<Value*>(y[1]);
    // The window's corner: the lanes' smallest indices, moved in so that it lies inside the level.
    Value* xw = b_.CreateBinaryIntrinsic(llvm::Intrinsic::smin, b_.CreateIntMinReduce(x[0], true),
                                         b_.CreateSub(n0, b_.getInt32(16)));
    Value* yw = b_.CreateBinaryIntrinsic(llvm::Intrinsic::smin, b_.CreateIntMinReduce(y0, true),
                                         b_.CreateSub(n1, b_.getInt32(4)));
    Value* dx = b_.CreateSub(x[0], b_.CreateVectorSplat(width_, xw));
    Value* dy = b_.CreateSub(y0, b_.CreateVectorSplat(width_, yw));
    Value* lanes = b_.CreateAnd(b_.CreateAnd(b_.CreateICmpEQ(x[1], b_.CreateAdd(x[0], isplat(1))),
                                             b_.CreateICmpEQ(y1, b_.CreateAdd(y0, isplat(1)))),
                                b_.CreateAnd(b_.CreateICmpULE(dx, isplat(14)), b_.CreateICmpULE(dy, isplat(2))));
    Value* fits =
        b_.CreateAnd(b_.CreateAnd(b_.CreateICmpSGE(n0, b_.getInt32(16)), b_.CreateICmpSGE(n1, b_.getInt32(4))),
                     b_.CreateAndReduce(lanes));
    llvm::Function* f = b_.GetInsertBlock()->getParent();
    llvm::BasicBlock* window = llvm::BasicBlock::Create(b_.getContext(), "texels_window", f);
    llvm::BasicBlock* spread = llvm::BasicBlock::Create(b_.getContext(), "texels_spread", f);
    llvm::BasicBlock* done = llvm::BasicBlock::Create(b_.getContext(), "texels_window.done", f);
    b_.CreateCondBr(fits, window, spread);

    b_.SetInsertPoint(window);
    Value* first =
        b_.CreateAdd(scalar_i32(desc, offsetof(ir::TextureData, offset)), b_.CreateAdd(b_.CreateMul(yw, n0), xw));
    Value* rows[4];
    for (int r = 0; r < 4; ++r) {
        Value* at =
            b_.CreateInBoundsGEP(b_.getInt32Ty(), texels, b_.CreateAdd(first, b_.CreateMul(b_.getInt32(r), n0)));
        rows[r] = b_.CreateAlignedLoad(vi_, at, llvm::Align(4));
    }
    Value* i0 = b_.CreateAdd(b_.CreateShl(dy, 4), dx);
    Value* words[4];
    for (int k = 0; k < 4; ++k) {
        Value* i = b_.CreateAdd(i0, isplat((k & 1) + 16 * (k >> 1)));
        Value* lo = b_.CreateIntrinsic(llvm::Intrinsic::x86_avx512_vpermi2var_d_512, {}, {rows[0], i, rows[1]});
        Value* hi = b_.CreateIntrinsic(llvm::Intrinsic::x86_avx512_vpermi2var_d_512, {}, {rows[2], i, rows[3]});
        words[k] = b_.CreateSelect(b_.CreateICmpNE(b_.CreateAnd(i, isplat(32)), isplat(0)), hi, lo);
    }
    b_.CreateBr(done);

    b_.SetInsertPoint(spread);
    Value* gathered[4];
    fetch_pairs(texels, row, x, 4, gathered);
    llvm::BasicBlock* spread_end = b_.GetInsertBlock();
    b_.CreateBr(done);

    b_.SetInsertPoint(done);
    for (int k = 0; k < 4; ++k) {
        llvm::PHINode* phi = b_.CreatePHI(vi_, 2);
        phi->addIncoming(words[k], window);
        phi->addIncoming(gathered[k], spread_end);
        out[k] = phi;
    }
}

void TextureLowering::sample(const ir::TextureBinding& t, Value* uniforms, const Value* const* coord, Value* lod,
                             Value** out) {
    Value* desc = descriptor(t, uniforms);
    Wrap wraps[3] = {static_cast<Wrap>(t.wrap[0]), static_cast<Wrap>(t.wrap[1]), static_cast<Wrap>(t.wrap[2])};
    const Value* u[3] = {coord[0], nullptr, nullptr};
    int dims = ir::coordinate_width(t.kind);
    Value* layer = nullptr;
    Value* st[2];
    if (t.kind == ir::TextureKind::Cube) {
        // The major axis picks the face (ties: x, then y, then z), as the reference sampler.
        Value* d[3] = {const_cast<Value*>(coord[0]), const_cast<Value*>(coord[1]), const_cast<Value*>(coord[2])};
        Value* a[3];
        for (int k = 0; k < 3; ++k) a[k] = b_.CreateUnaryIntrinsic(llvm::Intrinsic::fabs, d[k]);
        Value* xmaj = b_.CreateAnd(b_.CreateFCmpOGE(a[0], a[1]), b_.CreateFCmpOGE(a[0], a[2]));
        Value* ymaj = b_.CreateAnd(b_.CreateNot(xmaj), b_.CreateFCmpOGE(a[1], a[2]));
        Value* pos[3];
        for (int k = 0; k < 3; ++k) pos[k] = b_.CreateFCmpOGE(d[k], fsplat(0.0f));
        auto sel = [&](Value* c, Value* x, Value* y) { return b_.CreateSelect(c, x, y); };
        Value* nx = b_.CreateFNeg(d[0]);
        Value* ny = b_.CreateFNeg(d[1]);
        Value* nz = b_.CreateFNeg(d[2]);
        Value* sc = sel(xmaj, sel(pos[0], nz, d[2]), sel(ymaj, d[0], sel(pos[2], d[0], nx)));
        Value* tc = sel(xmaj, ny, sel(ymaj, sel(pos[1], d[2], nz), ny));
        Value* ma = sel(xmaj, a[0], sel(ymaj, a[1], a[2]));
        ma = b_.CreateSelect(b_.CreateFCmpOGT(ma, fsplat(0.0f)), ma, fsplat(1.0f));
        Value* face = sel(xmaj, sel(pos[0], isplat(0), isplat(1)),
                          sel(ymaj, sel(pos[1], isplat(2), isplat(3)), sel(pos[2], isplat(4), isplat(5))));
        st[0] = b_.CreateFMul(fsplat(0.5f), b_.CreateFAdd(b_.CreateFDiv(sc, ma), fsplat(1.0f)));
        st[1] = b_.CreateFMul(fsplat(0.5f), b_.CreateFAdd(b_.CreateFDiv(tc, ma), fsplat(1.0f)));
        u[0] = st[0], u[1] = st[1];
        dims = 2;
        layer = face;
        wraps[0] = wraps[1] = Wrap::Clamp;
    } else {
        for (int a = 1; a < dims; ++a) u[a] = coord[a];
    }
    const auto mip = static_cast<ir::MipFilter>(t.mip);
    if (mip == ir::MipFilter::None) {
        sample_level(t, desc, nullptr, true, u, dims, layer, wraps, out);
        return;
    }
    Value* top_i = b_.CreateSub(scalar_i32(desc, offsetof(ir::TextureData, levels)), b_.getInt32(1));
    Value* top = b_.CreateVectorSplat(width_, b_.CreateSIToFP(top_i, b_.getFloatTy()));
    Value* l = b_.CreateSelect(b_.CreateFCmpORD(lod, lod), lod, fsplat(0.0f));
    l = b_.CreateMinNum(b_.CreateMaxNum(l, fsplat(0.0f)), top);
    if (mip == ir::MipFilter::Nearest) {
        Value* level = b_.CreateFPToSI(
            b_.CreateMinNum(b_.CreateUnaryIntrinsic(llvm::Intrinsic::floor, b_.CreateFAdd(l, fsplat(0.5f))), top), vi_);
        sample_level(t, desc, level, false, u, dims, layer, wraps, out);
        return;
    }
    Value* fl = b_.CreateUnaryIntrinsic(llvm::Intrinsic::floor, l);
    Value* frac = b_.CreateFSub(l, fl);
    Value* l0 = b_.CreateFPToSI(fl, vi_);
    Value* l1 = b_.CreateBinaryIntrinsic(llvm::Intrinsic::smin, b_.CreateAdd(l0, isplat(1)),
                                         b_.CreateVectorSplat(width_, top_i));
    // The first level: level 0's lookup (its descriptor words broadcast, not gathered per lane)
    // when every lane reads it, as where the texture is magnified; the per-lane one otherwise.
    // Then the second level only where its weight is not 0 (magnified lanes, l = 0, read one),
    // and only when some lane needs it.
    for (int k = 0; k < t.channels; ++k) out[k] = llvm::PoisonValue::get(vf_);
    Value* above = b_.CreateICmpNE(l0, isplat(0));
    Value* none_above = b_.CreateVectorSplat(width_, b_.CreateNot(b_.CreateOrReduce(above)));
    when_any(b_, none_above, "level_zero", out, t.channels,
             [&] { sample_level(t, desc, nullptr, true, u, dims, layer, wraps, out); });
    when_any(b_, above, "level_any", out, t.channels,
             [&] { sample_level(t, desc, l0, false, u, dims, layer, wraps, out); });
    Value* blend = b_.CreateFCmpOGT(frac, fsplat(0.0f));
    when_any(b_, blend, "second_level", out, t.channels, [&] {
        Value* c[4];
        sample_level(t, desc, l1, false, u, dims, layer, wraps, c);
        for (int k = 0; k < t.channels; ++k)
            out[k] = b_.CreateSelect(blend, math_.mul_add(frac, b_.CreateFSub(c[k], out[k]), out[k]), out[k]);
    });
}

// log2 of the larger squared derivative length in texels, halved: the level whose texels match
// the pixel footprint. Cube maps take directions as unit vectors (a face spans 2 units).
Value* TextureLowering::lod(const ir::TextureBinding& t, Value* uniforms, const Value* const* dx,
                            const Value* const* dy, int n) {
    Value* desc = descriptor(t, uniforms);
    const size_t sizes[3] = {offsetof(ir::TextureData, width), offsetof(ir::TextureData, height),
                             offsetof(ir::TextureData, depth)};
    Value *sx = nullptr, *sy = nullptr;
    for (int a = 0; a < n; ++a) {
        Value* size =
            b_.CreateSIToFP(scalar_i32(desc, t.kind == ir::TextureKind::Cube ? sizes[0] : sizes[a]), b_.getFloatTy());
        if (t.kind == ir::TextureKind::Cube) size = b_.CreateFMul(size, llvm::ConstantFP::get(b_.getFloatTy(), 0.5));
        Value* s = b_.CreateVectorSplat(width_, size);
        Value* x = b_.CreateFMul(const_cast<Value*>(dx[a]), s);
        Value* y = b_.CreateFMul(const_cast<Value*>(dy[a]), s);
        sx = sx ? b_.CreateFAdd(sx, b_.CreateFMul(x, x)) : b_.CreateFMul(x, x);
        sy = sy ? b_.CreateFAdd(sy, b_.CreateFMul(y, y)) : b_.CreateFMul(y, y);
    }
    Value* rho2 = b_.CreateSelect(b_.CreateFCmpOGT(sx, sy), sx, sy);
    // A footprint of at most one texel (magnified; also zero or NaN) is the base level exactly,
    // whatever the rounding of log2 near 1: then a lane's LOD is its own, and a chunk of such
    // lanes (where a texture is magnified) takes no log2 at all.
    Value* minified = b_.CreateFCmpOGT(rho2, fsplat(1.0f));
    Value* result[1] = {fsplat(0.0f)};
    when_any(b_, minified, "minified", result, 1, [&] {
        Value* l = b_.CreateFMul(fsplat(0.5f), math_.lod_log2(rho2));
        Value* top = b_.CreateVectorSplat(
            width_, b_.CreateSIToFP(b_.CreateSub(scalar_i32(desc, offsetof(ir::TextureData, levels)), b_.getInt32(1)),
                                    b_.getFloatTy()));
        l = b_.CreateMinNum(b_.CreateMaxNum(l, fsplat(0.0f)), top);
        result[0] = b_.CreateSelect(minified, l, fsplat(0.0f));
    });
    return result[0];
}

}  // namespace smash::jit
