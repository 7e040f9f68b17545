// expect: the cross product needs two 3-component operands
#include <smash/frontend/attribute.hpp>
#include <smash/frontend/operators.hpp>
#include <smash/frontend/shader.hpp>
#include <smash/frontend/value.hpp>
#include <smash/frontend/variable.hpp>
void f() {
    using namespace smash;
    SmInputParam2f a, b;
    auto c = a & b;
}
