# vm/fixed: deterministic fixed-point arithmetic for on-chain maths (DESIGN.md, "Numerics of the contract").
# Header-only: every operation is a constexpr, noexcept template over the number of fractional bits.
swarm_library(NAME vm_fixed INTERFACE DEPS swarm::vm::base)
