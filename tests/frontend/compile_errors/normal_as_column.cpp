// expect: a Normal on the right of a matrix
#include <smash/frontend/attribute.hpp>
#include <smash/frontend/operators.hpp>
#include <smash/frontend/shader.hpp>
#include <smash/frontend/value.hpp>
#include <smash/frontend/variable.hpp>
void f(const smash::SmAttributeAffXform3x4f& m) {
    using namespace smash;
    SmInputNormal3f n;
    auto c = m * n;
}
