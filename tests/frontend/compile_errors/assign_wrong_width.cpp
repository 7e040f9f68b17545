// expect: different number of components than the variable
#include <smash/frontend/attribute.hpp>
#include <smash/frontend/operators.hpp>
#include <smash/frontend/shader.hpp>
#include <smash/frontend/value.hpp>
#include <smash/frontend/variable.hpp>
void f() {
    using namespace smash;
    SmInputParam2f a;
    SmOutputColor3f c;
    c = a;
}
