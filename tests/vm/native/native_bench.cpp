// Native contract vs EVM bytecode for the same work: an empty call, a storage write and a fixed-point exp.
// Each pair runs one frame directly (execute_native vs vm::execute on pre-analysed code) on the same
// in-memory host, so host overhead is equal; the "gas" counter is what the frame charged.
//
// The EVM side is hand-assembled: each program starts with a one-selector dispatcher, as solc's would.
// Its exp is a 20-term Taylor series of e^x in Q.48 (what a Solidity contract would write without range
// reduction, accurate only for small x); the native exp is vm/fixed's (range reduction, degree-27 series in
// 128-bit, <= 0.51 ulp for every x).
#include <benchmark/benchmark.h>

#include <array>

#include "tests/vm/native/evm_asm.hpp"
#include "tests/vm/native/test_host.hpp"
#include "vm/evm/vm.hpp"
#include "vm/fixed/convert.hpp"
#include "vm/fixed/exp.hpp"
#include "vm/fixed/sqrt.hpp"
#include "vm/native/abi_types.hpp"
#include "vm/native/execute.hpp"

namespace swarm::vm::native {
namespace {

using testing::addr;
using testing::Asm;
namespace op = testing::op;

class BenchContract final : public NativeContract {
  public:
    BenchContract() : NativeContract("bench:ops") {
        method("function nop()", [](CallContext&) {});
        method("function store(uint256 v)", [](CallContext& ctx, uint256 v) { Value<uint256>(ctx, 0).set(v); });
        method("function exp(int256 x) pure returns (int256)", [](CallContext& ctx, Int256 x) -> Outcome<Int256> {
            auto fx = from_raw_int256<48>(x.bits);
            if (!fx) return ctx.revert(to_string(fx.error()));
            if (!ctx.charge(gas::kFixedExp)) return ctx.halt();
            auto e = vm::exp(*fx);
            if (!e) return ctx.revert(to_string(e.error()));
            return Int256{to_raw_int256(*e)};
        });
    }
};

/// PUSH0 CALLDATALOAD PUSH1 0xe0 SHR PUSH4 sel EQ PUSH2 body JUMPI PUSH0 PUSH0 REVERT body: JUMPDEST
Asm dispatcher(std::string_view signature) {
    const Selector s = selector(signature);
    Asm a;
    a.push(uint256{})(op::kCallDataLoad).push(uint256{0xe0})(op::kShr).push(uint256{selector_word(s)})(op::kEq);
    a.push_label("body")(op::kJumpi).push(uint256{}).push(uint256{})(op::kRevert).label("body");
    return a;
}

bytes evm_nop() {
    Asm a = dispatcher("nop()");
    a(op::kStop);
    return a.build();
}

bytes evm_store() {
    Asm a = dispatcher("store(uint256)");
    a.push(uint256{4})(op::kCallDataLoad).push(uint256{})(op::kSstore)(op::kStop);
    return a.build();
}

/// e^x = sum x^i / i!, 20 terms, x in Q.48 from calldata. Stack: [x, term, sum, i].
bytes evm_exp() {
    constexpr uint64_t kOne = uint64_t{1} << 48;
    Asm a = dispatcher("exp(int256)");
    a.push(uint256{4})(op::kCallDataLoad).push(uint256{kOne}).push(uint256{kOne}).push(uint256{1});
    a.label("loop");
    // term = (term * x >> 48) / i
    a(op::dup(3))(op::dup(5))(op::kMul).push(uint256{48})(op::kShr)(op::dup(2))(op::swap(1))(op::kDiv);
    a(op::swap(3))(op::kPop);
    // sum += term
    a(op::dup(3))(op::dup(3))(op::kAdd)(op::swap(2))(op::kPop);
    // ++i; loop while i < 21
    a.push(uint256{1})(op::kAdd)(op::kDup1).push(uint256{21})(op::kGt).push_label("loop")(op::kJumpi);
    a(op::kPop)(op::kSwap1)(op::kPop)(op::kSwap1)(op::kPop).return_top();
    return a.build();
}

struct Fixture {
    Fixture() : host(registry) {
        (void)registry.add(std::make_unique<BenchContract>());
        contract = registry.find("bench:ops");
        host.set_code(kNative, native_code("bench:ops"));
    }
    Message message(const Address& to, bytes_view input) const {
        Message m;
        m.gas = 10'000'000;
        m.recipient = m.code_address = to;
        m.sender = addr(0xe0a);
        m.input = input;
        return m;
    }
    const Address kNative = addr(0x1);
    const Address kEvm = addr(0x2);
    NativeRegistry registry;
    const NativeContract* contract = nullptr;
    testing::TestHost host;
};

/// Runs the frame with inputs[i % size]; with fresh_tx every iteration is a new transaction (cold slots).
void run_native(benchmark::State& state, const std::vector<bytes>& inputs, bool fresh_tx) {
    Fixture f;
    std::vector<Message> ms;
    for (const auto& in : inputs) ms.push_back(f.message(f.kNative, in));
    int64_t gas = 0;
    size_t i = 0;
    for (auto _ : state) {
        const Message& m = ms[i++ % ms.size()];
        if (fresh_tx) f.host.begin_transaction(m.sender, m.recipient);
        const ExecResult r = execute_native(*f.contract, f.host, m);
        if (r.status != StatusCode::success) state.SkipWithError("native call failed");
        gas = m.gas - r.gas_left;
        benchmark::DoNotOptimize(r);
    }
    state.counters["gas"] = static_cast<double>(gas);
}

void run_evm(benchmark::State& state, const bytes& code, const std::vector<bytes>& inputs, bool fresh_tx) {
    Fixture f;
    const AnalyzedCode analyzed = analyze(code);
    std::vector<Message> ms;
    for (const auto& in : inputs) ms.push_back(f.message(f.kEvm, in));
    int64_t gas = 0;
    size_t i = 0;
    for (auto _ : state) {
        const Message& m = ms[i++ % ms.size()];
        if (fresh_tx) f.host.begin_transaction(m.sender, m.recipient);
        const ExecResult r = vm::execute(f.host, m, analyzed);
        if (r.status != StatusCode::success) state.SkipWithError("EVM call failed");
        gas = m.gas - r.gas_left;
        benchmark::DoNotOptimize(r);
    }
    state.counters["gas"] = static_cast<double>(gas);
}

// Half, in Q.48.
const Int256 kHalf{uint256{uint64_t{1} << 47}};

const std::vector<bytes> kNop{abi_encode_call("nop()")};
/// Alternating values, each write in a fresh transaction: a cold write of a non-zero slot with a new
/// non-zero value (EIP-2929 cold 2100 + EIP-2200 modified 2900).
const std::vector<bytes> kStores{abi_encode_call("store(uint256)", uint256{7}),
                                 abi_encode_call("store(uint256)", uint256{8})};
const std::vector<bytes> kExpHalf{abi_encode_call("exp(int256)", kHalf)};

void BM_EmptyCall_Native(benchmark::State& s) {
    run_native(s, kNop, false);
}
void BM_EmptyCall_Evm(benchmark::State& s) {
    run_evm(s, evm_nop(), kNop, false);
}
void BM_StorageWrite_Native(benchmark::State& s) {
    run_native(s, kStores, true);
}
void BM_StorageWrite_Evm(benchmark::State& s) {
    run_evm(s, evm_store(), kStores, true);
}
void BM_Exp_Native(benchmark::State& s) {
    run_native(s, kExpHalf, false);
}
void BM_Exp_Evm(benchmark::State& s) {
    run_evm(s, evm_exp(), kExpHalf, false);
}
/// The bare C++ function, for the compute schedule (gas::kFixedExp).
void BM_Exp_CppOnly(benchmark::State& s) {
    Fixed48 x = Fixed48::from_raw(int64_t{1} << 47);
    for (auto _ : s) {
        benchmark::DoNotOptimize(x);
        auto e = vm::exp(x);
        benchmark::DoNotOptimize(e);
    }
}

/// exp at x <= 0 (the RBF kernel's range, the table-driven path) and the reference series it defers to near
/// rounding ties, over 64 arguments spread on [-34, 0].
template <class Exp>
void exp_nonpositive(benchmark::State& s, Exp fn) {
    std::array<Fixed48, 64> xs{};
    for (size_t i = 0; i < xs.size(); ++i)
        xs[i] = Fixed48::from_raw(-static_cast<int64_t>(i) * (int64_t{34} << 48) / 63);
    size_t i = 0;
    for (auto _ : s) {
        auto e = fn(xs[i++ & 63]);
        benchmark::DoNotOptimize(e);
    }
}
void BM_Exp_NonPositive_CppOnly(benchmark::State& s) {
    exp_nonpositive(s, [](Fixed48 x) { return vm::exp(x); });
}
void BM_Exp_NonPositive_SeriesOnly(benchmark::State& s) {
    exp_nonpositive(s, [](Fixed48 x) { return vm::detail::exp_impl::exp_series<48>(x); });
}

/// The other fixed-point operations gas.hpp prices, as bare C++.
template <class Op>
void fixed_op(benchmark::State& s, Op op) {
    Fixed48 a = Fixed48::from_raw((int64_t{3} << 48) / 7);
    Fixed48 b = Fixed48::from_raw((int64_t{5} << 48) / 3);
    for (auto _ : s) {
        benchmark::DoNotOptimize(a);
        benchmark::DoNotOptimize(b);
        auto r = op(a, b);
        benchmark::DoNotOptimize(r);
    }
}
void BM_Fixed_Mul_CppOnly(benchmark::State& s) {
    fixed_op(s, [](Fixed48 a, Fixed48 b) { return vm::mul(a, b); });
}
void BM_Fixed_Div_CppOnly(benchmark::State& s) {
    fixed_op(s, [](Fixed48 a, Fixed48 b) { return vm::div(a, b); });
}
void BM_Fixed_Sqrt_CppOnly(benchmark::State& s) {
    fixed_op(s, [](Fixed48 a, Fixed48) { return vm::sqrt(a); });
}

BENCHMARK(BM_EmptyCall_Native);
BENCHMARK(BM_EmptyCall_Evm);
BENCHMARK(BM_StorageWrite_Native);
BENCHMARK(BM_StorageWrite_Evm);
BENCHMARK(BM_Exp_Native);
BENCHMARK(BM_Exp_Evm);
BENCHMARK(BM_Exp_CppOnly);
BENCHMARK(BM_Exp_NonPositive_CppOnly);
BENCHMARK(BM_Exp_NonPositive_SeriesOnly);
BENCHMARK(BM_Fixed_Mul_CppOnly);
BENCHMARK(BM_Fixed_Div_CppOnly);
BENCHMARK(BM_Fixed_Sqrt_CppOnly);

}  // namespace
}  // namespace swarm::vm::native

BENCHMARK_MAIN();
