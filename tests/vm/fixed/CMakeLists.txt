# Fixed-point tests: exactness proofs in integers, dense and random grids against long double (and, for the
# part of exp's range where long double's 64-bit mantissa is too short, against __float128 when the toolchain
# has libquadmath), and a digest that must be the same in Debug and Release builds.
include(CheckCXXSourceCompiles)
set(CMAKE_REQUIRED_LIBRARIES quadmath)
check_cxx_source_compiles("#include <quadmath.h>
int main() { return static_cast<int>(expq(static_cast<__float128>(0))); }" SWARM_HAVE_QUADMATH)
unset(CMAKE_REQUIRED_LIBRARIES)

swarm_test(NAME vm_fixed_test
    SOURCES fixed_arith_test.cpp fixed_exp_test.cpp fixed_sqrt_test.cpp fixed_convert_test.cpp
            fixed_accumulator_test.cpp fixed_digest_test.cpp
    DEPS swarm::vm::fixed
    TIMEOUT 120)
if(SWARM_HAVE_QUADMATH AND TARGET vm_fixed_test)
    target_compile_definitions(vm_fixed_test PRIVATE SWARM_HAVE_QUADMATH=1)
    target_link_libraries(vm_fixed_test PRIVATE quadmath)
endif()
