// expect: tuples have 1 to 4 components
#include <smash/frontend/attribute.hpp>
#include <smash/frontend/operators.hpp>
#include <smash/frontend/shader.hpp>
#include <smash/frontend/value.hpp>
#include <smash/frontend/variable.hpp>
void f() {
    smash::SmExpr<smash::SmKind::Param, 5>* p = nullptr;
    (void)sizeof(*p);
}
