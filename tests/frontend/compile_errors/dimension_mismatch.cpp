// expect: operands have different dimensions
#include <smash/frontend/attribute.hpp>
#include <smash/frontend/operators.hpp>
#include <smash/frontend/shader.hpp>
#include <smash/frontend/value.hpp>
#include <smash/frontend/variable.hpp>
void f() {
    using namespace smash;
    SmInputVector3f a;
    SmInputTexCoord2f b;
    auto c = a * b;
}
