// The C API's named attributes and textures (pipeline/sm_objects.cpp): values round-trip, affine
// matrices keep their last row, arrays name their items, and misuse returns its code and message.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "smash/sm.h"

namespace {

std::string error() { return smGetErrorString(); }

bool has(const std::string& message, const std::string& word) { return message.find(word) != std::string::npos; }

}  // namespace

TEST(SmObjects, AttributeValuesRoundTripAndAffineMatricesKeepTheirLastRow) {
    ASSERT_EQ(smCreateAttribute("objects_tint", SM_COLOR, 3), SM_OK) << error();
    float v[16] = {0.25f, 0.5f, 0.75f};
    float back[16] = {};
    ASSERT_EQ(smGetAttributefv("objects_tint", 3, back), SM_OK);
    EXPECT_EQ(back[0], 0.0f);  // created zero
    ASSERT_EQ(smSetAttributefv("objects_tint", 3, v), SM_OK);
    ASSERT_EQ(smPushAttribute("objects_tint"), SM_OK);
    const float other[3] = {9, 9, 9};
    ASSERT_EQ(smSetAttributefv("objects_tint", 3, other), SM_OK);
    ASSERT_EQ(smPopAttribute("objects_tint"), SM_OK);
    ASSERT_EQ(smGetAttributefv("objects_tint", 3, back), SM_OK);
    EXPECT_EQ(std::vector<float>(back, back + 3), std::vector<float>(v, v + 3));
    EXPECT_EQ(smPopAttribute("objects_tint"), SM_INVALID_OPERATION);
    EXPECT_TRUE(has(error(), "pop() without a matching push()")) << error();

    ASSERT_EQ(smCreateMatrixAttribute("objects_affine", SM_AFFINE_3X4), SM_OK);
    ASSERT_EQ(smGetAttributefv("objects_affine", 16, back), SM_OK);
    EXPECT_EQ(back[0], 1.0f);  // the identity
    EXPECT_EQ(back[1], 0.0f);
    for (int i = 0; i < 16; ++i) v[i] = float(i + 2);
    ASSERT_EQ(smSetAttributefv("objects_affine", 16, v), SM_OK);
    ASSERT_EQ(smGetAttributefv("objects_affine", 16, back), SM_OK);
    EXPECT_EQ(back[11], 13.0f);
    EXPECT_EQ((std::vector<float>(back + 12, back + 16)), (std::vector<float>{0, 0, 0, 1}));
    ASSERT_EQ(smSetAttributefv("objects_affine", 12, v), SM_OK);  // 3 rows are enough for an affine one
    ASSERT_EQ(smCreateMatrixAttribute("objects_projective", SM_PROJECTIVE_4X4), SM_OK);
    EXPECT_EQ(smSetAttributefv("objects_projective", 12, v), SM_INVALID_VALUE);
    EXPECT_TRUE(has(error(), "takes 16 (row-major)")) << error();

    for (const char* a : {"objects_tint", "objects_affine", "objects_projective"})
        EXPECT_EQ(smDestroyAttribute(a), SM_OK);
    EXPECT_EQ(smGetAttributefv("objects_tint", 3, back), SM_INVALID_NAME);
    EXPECT_TRUE(has(error(), "no attribute of that name")) << error();
}

TEST(SmObjects, ArraysNameTheirItemsAndDestroyTogether) {
    ASSERT_EQ(smCreateAttributeArray("objects_alpha", SM_PARAM, 1, 3), SM_OK) << error();
    const float x = 0.5f;
    EXPECT_EQ(smSetAttributefv("objects_alpha[2]", 1, &x), SM_OK) << error();
    EXPECT_EQ(smSetAttributefv("objects_alpha[3]", 1, &x), SM_INVALID_NAME);
    EXPECT_EQ(smCreateAttribute("objects_alpha[1]", SM_PARAM, 1), SM_INVALID_NAME);
    EXPECT_TRUE(has(error(), "the name is taken")) << error();
    ASSERT_EQ(smDestroyAttribute("objects_alpha"), SM_OK) << error();
    EXPECT_EQ(smSetAttributefv("objects_alpha[2]", 1, &x), SM_INVALID_NAME);
    EXPECT_EQ(smCreateAttribute("objects_alpha[1]", SM_PARAM, 1), SM_OK);  // the name is free again
    EXPECT_EQ(smDestroyAttribute("objects_alpha[1]"), SM_OK);
}

TEST(SmObjects, MisuseReturnsTheCodeAndAMessage) {
    struct Case {
        const char* what;
        int rc, code;
        std::vector<std::string> words;
    };
    const float f[16] = {};
    ASSERT_EQ(smCreateTexture("objects_tex", SM_TEXTURE_2D, 3, nullptr), SM_OK) << error();
    ASSERT_EQ(smCreateTexture("objects_cube", SM_TEXTURE_CUBE, 1, nullptr), SM_OK) << error();
    const SmTextureSampler bad_wrap = {{SM_REPEAT, 7, SM_REPEAT}, SM_LINEAR, SM_MIP_NONE, SM_TEXELS_FLOAT32};
    std::vector<Case> cases;
    auto run = [&](const char* what, int rc, int code, std::vector<std::string> words) {
        cases.push_back({what, rc, code, words});
        EXPECT_EQ(rc, code) << what << ": " << error();
        for (const std::string& w : words)
            EXPECT_TRUE(has(error(), w)) << what << ": '" << w << "' not in: " << error();
    };
    run("no name", smCreateAttribute(nullptr, SM_PARAM, 1), SM_INVALID_NAME, {"without a name"});
    run("empty name", smCreateAttribute("", SM_PARAM, 1), SM_INVALID_NAME, {"without a name"});
    run("bad semantic", smCreateAttribute("objects_x", SM_PARAM2US, 2), SM_INVALID_ENUM,
        {"'objects_x'", "SM_PARAM, SM_POINT"});
    run("five components", smCreateAttribute("objects_x", SM_PARAM, 5), SM_INVALID_VALUE, {"5 components", "1 to 4"});
    run("bad shape", smCreateMatrixAttribute("objects_x", 1), SM_INVALID_ENUM, {"SM_AFFINE_3X4"});
    run("array count", smCreateAttributeArray("objects_x", SM_PARAM, 1, 0), SM_INVALID_VALUE, {"1 to 65536 items"});
    run("unknown attribute", smSetAttributefv("objects_none", 1, f), SM_INVALID_NAME,
        {"'objects_none'", "smCreateAttribute"});
    run("name taken by a texture", smCreateAttribute("objects_tex", SM_PARAM, 1), SM_INVALID_NAME, {"taken"});
    run("texture kind", smCreateTexture("objects_y", 3, 1, nullptr), SM_INVALID_ENUM, {"SM_TEXTURE_1D"});
    run("texture channels", smCreateTexture("objects_y", SM_TEXTURE_2D, 0, nullptr), SM_INVALID_VALUE, {"0 channels"});
    run("sampler wrap", smCreateTexture("objects_y", SM_TEXTURE_2D, 1, &bad_wrap), SM_INVALID_ENUM, {"wrap[1]"});
    run("2D with depth", smTexImagef("objects_tex", 4, 4, 2, f), SM_INVALID_VALUE, {"4 x 4 x 2", "2D"});
    run("cube not square", smTexImagef("objects_cube", 4, 2, 6, f), SM_INVALID_VALUE, {"cube"});
    run("too large", smTexImageub("objects_tex", 1 << 17, 1, 1, nullptr), SM_INVALID_VALUE,
        {"1..65536 texels per axis"});
    run("null texels", smTexImageh("objects_tex", 2, 2, 1, nullptr), SM_INVALID_VALUE, {"null pointer"});
    run("unknown texture", smTexImagef("objects_none", 1, 1, 1, f), SM_INVALID_NAME, {"smCreateTexture"});
    // Loads that work: 8-bit and half texels, a cube map with its sizes implied.
    const uint8_t ub[4 * 3] = {0, 128, 255};
    const uint16_t half[2 * 2 * 3] = {0x3c00};
    const float cube[6 * 2 * 2] = {};
    EXPECT_EQ(smTexImageub("objects_tex", 2, 2, 1, ub), SM_OK) << error();
    EXPECT_EQ(smTexImageh("objects_tex", 2, 2, 0, half), SM_OK) << error();
    EXPECT_EQ(smTexImagef("objects_cube", 2, 0, 0, cube), SM_OK) << error();
    EXPECT_EQ(smDestroyTexture("objects_tex"), SM_OK);
    EXPECT_EQ(smDestroyTexture("objects_cube"), SM_OK);
    run("destroyed twice", smDestroyTexture("objects_tex"), SM_INVALID_NAME, {"no texture of that name"});
    EXPECT_GE(cases.size(), 17u);
}
