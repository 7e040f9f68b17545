// expect: adding two Points has no meaning
#include <smash/frontend/attribute.hpp>
#include <smash/frontend/operators.hpp>
#include <smash/frontend/shader.hpp>
#include <smash/frontend/value.hpp>
#include <smash/frontend/variable.hpp>
void f() {
    using namespace smash;
    SmInputPoint3f a, b;
    auto c = a + b;
}
