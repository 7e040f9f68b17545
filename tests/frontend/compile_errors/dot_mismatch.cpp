// expect: the dot product needs operands of one dimension
#include <smash/frontend/attribute.hpp>
#include <smash/frontend/operators.hpp>
#include <smash/frontend/shader.hpp>
#include <smash/frontend/value.hpp>
#include <smash/frontend/variable.hpp>
void f() {
    using namespace smash;
    SmInputParam2f a;
    SmInputParam3f b;
    auto c = (a | b);
}
