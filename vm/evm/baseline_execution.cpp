// The baseline interpreter: it runs the bytecode as is (analysis only pads it and marks JUMPDESTs), with
// threaded dispatch (computed goto), the stack as a fixed array with a top pointer, and gas and stack
// requirements checked per instruction from kInstructionTraits before the instruction runs.
#include <cstdlib>
#include <utility>

#include "vm/evm/arithmetic.hpp"
#include "vm/evm/instructions.hpp"
#include "vm/evm/vm.hpp"

namespace swarm::vm {

namespace {

/// PUSHn immediate: n big-endian bytes at p. Reads up to 7 bytes past the immediate, which the code
/// padding (AnalyzedCode::kPadding) keeps in bounds.
template <int N>
[[gnu::always_inline]] inline uint256 load_push(const uint8_t* p) noexcept {
    uint256 r;
    constexpr int kFullLimbs = N / 8;
    constexpr int kPartialBytes = N % 8;
    if constexpr (kPartialBytes != 0) {
        r.w[kFullLimbs] = load64_be(p) >> (64 - 8 * kPartialBytes);
        p += kPartialBytes;
    }
    for (int i = kFullLimbs - 1; i >= 0; --i) {
        r.w[i] = load64_be(p);
        p += 8;
    }
    return r;
}

/// The frame's stack: kStackLimit items above one unused slot, so the top pointer starts at the slot
/// below the first item. The space is aligned to kAlignment, a power of two above its size, so the
/// height is (top mod kAlignment) / 32: the loop checks the stack from the top pointer alone and keeps
/// no bottom pointer in a register. Freed spaces are kept per thread for the next frame.
class StackSpace {
  public:
    static constexpr uintptr_t kAlignment = 65536;
    static_assert((kStackLimit + 1) * sizeof(uint256) <= kAlignment);

    StackSpace() noexcept {
        Pool& pool = pool_;
        if (pool.count > 0) {
            items_ = pool.free[--pool.count];
        } else {
            items_ = static_cast<uint256*>(std::aligned_alloc(kAlignment, kAlignment));
        }
    }
    StackSpace(const StackSpace&) = delete;
    StackSpace& operator=(const StackSpace&) = delete;
    ~StackSpace() {
        Pool& pool = pool_;
        if (items_ != nullptr && pool.count < Pool::kMaxKept) {
            pool.free[pool.count++] = items_;
        } else {
            std::free(items_);
        }
    }
    uint256* bottom() const noexcept { return items_; }

  private:
    /// Enough for the deepest common call chains; deeper frames allocate and free their own.
    struct Pool {
        static constexpr int kMaxKept = 16;
        uint256* free[kMaxKept]{};
        int count = 0;
        ~Pool() {
            for (int i = 0; i < count; ++i) std::free(free[i]);
        }
    };
    static thread_local Pool pool_;
    uint256* items_ = nullptr;
};

thread_local StackSpace::Pool StackSpace::pool_;

/// Bytes between the stack bottom and `top`: 32 times the stack height.
inline uintptr_t stack_bytes(const uint256* top) noexcept {
    return reinterpret_cast<uintptr_t>(top) & (StackSpace::kAlignment - 1);
}

/// Runs the frame to its end. `gas` is the frame's gas on entry and the gas left on return.
StatusCode run(ExecutionState& st, uint256* const bottom, int64_t& gas_io) noexcept {
    // clang-format off
#define SWARM_EVM_U &&undefined
    static void* const kDispatch[256] = {
        /* 0x00 */ &&op_stop, &&op_add, &&op_mul, &&op_sub, &&op_div, &&op_sdiv, &&op_mod, &&op_smod,
        /* 0x08 */ &&op_addmod, &&op_mulmod, &&op_exp, &&op_signextend,
        /* 0x0c */ SWARM_EVM_U, SWARM_EVM_U, SWARM_EVM_U, SWARM_EVM_U,
        /* 0x10 */ &&op_lt, &&op_gt, &&op_slt, &&op_sgt, &&op_eq, &&op_iszero, &&op_and, &&op_or,
        /* 0x18 */ &&op_xor, &&op_not, &&op_byte, &&op_shl, &&op_shr, &&op_sar, SWARM_EVM_U, SWARM_EVM_U,
        /* 0x20 */ &&op_keccak256, SWARM_EVM_U, SWARM_EVM_U, SWARM_EVM_U,
        /* 0x24 */ SWARM_EVM_U, SWARM_EVM_U, SWARM_EVM_U, SWARM_EVM_U,
        /* 0x28 */ SWARM_EVM_U, SWARM_EVM_U, SWARM_EVM_U, SWARM_EVM_U,
        /* 0x2c */ SWARM_EVM_U, SWARM_EVM_U, SWARM_EVM_U, SWARM_EVM_U,
        /* 0x30 */ &&op_address, &&op_balance, &&op_origin, &&op_caller,
        /* 0x34 */ &&op_callvalue, &&op_calldataload, &&op_calldatasize, &&op_calldatacopy,
        /* 0x38 */ &&op_codesize, &&op_codecopy, &&op_gasprice, &&op_extcodesize,
        /* 0x3c */ &&op_extcodecopy, &&op_returndatasize, &&op_returndatacopy, &&op_extcodehash,
        /* 0x40 */ &&op_blockhash, &&op_coinbase, &&op_timestamp, &&op_number,
        /* 0x44 */ &&op_prevrandao, &&op_gaslimit, &&op_chainid, &&op_selfbalance,
        /* 0x48 */ &&op_basefee, &&op_blobhash, &&op_blobbasefee, SWARM_EVM_U,
        /* 0x4c */ SWARM_EVM_U, SWARM_EVM_U, SWARM_EVM_U, SWARM_EVM_U,
        /* 0x50 */ &&op_pop, &&op_mload, &&op_mstore, &&op_mstore8, &&op_sload, &&op_sstore, &&op_jump, &&op_jumpi,
        /* 0x58 */ &&op_pc, &&op_msize, &&op_gas, &&op_jumpdest, &&op_tload, &&op_tstore, &&op_mcopy, &&op_push0,
        /* 0x60 */ &&op_push1, &&op_push2, &&op_push3, &&op_push4, &&op_push5, &&op_push6, &&op_push7, &&op_push8,
        /* 0x68 */ &&op_push9, &&op_push10, &&op_push11, &&op_push12,
        /* 0x6c */ &&op_push13, &&op_push14, &&op_push15, &&op_push16,
        /* 0x70 */ &&op_push17, &&op_push18, &&op_push19, &&op_push20,
        /* 0x74 */ &&op_push21, &&op_push22, &&op_push23, &&op_push24,
        /* 0x78 */ &&op_push25, &&op_push26, &&op_push27, &&op_push28,
        /* 0x7c */ &&op_push29, &&op_push30, &&op_push31, &&op_push32,
        /* 0x80 */ &&op_dup1, &&op_dup2, &&op_dup3, &&op_dup4, &&op_dup5, &&op_dup6, &&op_dup7, &&op_dup8,
        /* 0x88 */ &&op_dup9, &&op_dup10, &&op_dup11, &&op_dup12, &&op_dup13, &&op_dup14, &&op_dup15, &&op_dup16,
        /* 0x90 */ &&op_swap1, &&op_swap2, &&op_swap3, &&op_swap4, &&op_swap5, &&op_swap6, &&op_swap7, &&op_swap8,
        /* 0x98 */ &&op_swap9, &&op_swap10, &&op_swap11, &&op_swap12,
        /* 0x9c */ &&op_swap13, &&op_swap14, &&op_swap15, &&op_swap16,
        /* 0xa0 */ &&op_log0, &&op_log1, &&op_log2, &&op_log3, &&op_log4, SWARM_EVM_U, SWARM_EVM_U, SWARM_EVM_U,
        /* 0xa8 */ SWARM_EVM_U, SWARM_EVM_U, SWARM_EVM_U, SWARM_EVM_U,
        /* 0xac */ SWARM_EVM_U, SWARM_EVM_U, SWARM_EVM_U, SWARM_EVM_U,
        /* 0xb0 */ SWARM_EVM_U, SWARM_EVM_U, SWARM_EVM_U, SWARM_EVM_U,
        /* 0xb4 */ SWARM_EVM_U, SWARM_EVM_U, SWARM_EVM_U, SWARM_EVM_U,
        /* 0xb8 */ SWARM_EVM_U, SWARM_EVM_U, SWARM_EVM_U, SWARM_EVM_U,
        /* 0xbc */ SWARM_EVM_U, SWARM_EVM_U, SWARM_EVM_U, SWARM_EVM_U,
        /* 0xc0 */ SWARM_EVM_U, SWARM_EVM_U, SWARM_EVM_U, SWARM_EVM_U,
        /* 0xc4 */ SWARM_EVM_U, SWARM_EVM_U, SWARM_EVM_U, SWARM_EVM_U,
        /* 0xc8 */ SWARM_EVM_U, SWARM_EVM_U, SWARM_EVM_U, SWARM_EVM_U,
        /* 0xcc */ SWARM_EVM_U, SWARM_EVM_U, SWARM_EVM_U, SWARM_EVM_U,
        /* 0xd0 */ SWARM_EVM_U, SWARM_EVM_U, SWARM_EVM_U, SWARM_EVM_U,
        /* 0xd4 */ SWARM_EVM_U, SWARM_EVM_U, SWARM_EVM_U, SWARM_EVM_U,
        /* 0xd8 */ SWARM_EVM_U, SWARM_EVM_U, SWARM_EVM_U, SWARM_EVM_U,
        /* 0xdc */ SWARM_EVM_U, SWARM_EVM_U, SWARM_EVM_U, SWARM_EVM_U,
        /* 0xe0 */ SWARM_EVM_U, SWARM_EVM_U, SWARM_EVM_U, SWARM_EVM_U,
        /* 0xe4 */ SWARM_EVM_U, SWARM_EVM_U, SWARM_EVM_U, SWARM_EVM_U,
        /* 0xe8 */ SWARM_EVM_U, SWARM_EVM_U, SWARM_EVM_U, SWARM_EVM_U,
        /* 0xec */ SWARM_EVM_U, SWARM_EVM_U, SWARM_EVM_U, SWARM_EVM_U,
        /* 0xf0 */ &&op_create, &&op_call, &&op_callcode, &&op_return,
        /* 0xf4 */ &&op_delegatecall, &&op_create2, SWARM_EVM_U, SWARM_EVM_U,
        /* 0xf8 */ SWARM_EVM_U, SWARM_EVM_U, &&op_staticcall, SWARM_EVM_U,
        /* 0xfc */ SWARM_EVM_U, &&op_revert, &&op_invalid, &&op_selfdestruct,
    };
#undef SWARM_EVM_U
    // clang-format on

    const uint8_t* const code = st.code.padded_code();
    const uint8_t* pc = code;
    uint256* top = bottom;
    int64_t gas = gas_io;
    StatusCode status = StatusCode::success;

#define SWARM_EVM_DISPATCH() goto* kDispatch[*pc]

    // Stack overflow, then underflow, then base gas: the order evmone and geth check them in.
#define SWARM_EVM_CHECK(OPCODE)                                                      \
    do {                                                                             \
        constexpr InstructionTraits kTraits = kInstructionTraits[OPCODE];            \
        if constexpr (kTraits.stack_change > 0) {                                    \
            if (stack_bytes(top) == kStackLimit * sizeof(uint256)) [[unlikely]]      \
                goto stack_overflow;                                                 \
        }                                                                            \
        if constexpr (kTraits.stack_req > 0) {                                       \
            if (stack_bytes(top) < kTraits.stack_req * sizeof(uint256)) [[unlikely]] \
                goto stack_underflow;                                                \
        }                                                                            \
        if constexpr (kTraits.base_gas > 0) {                                        \
            if ((gas -= kTraits.base_gas) < 0) [[unlikely]]                          \
                goto out_of_gas;                                                     \
        }                                                                            \
    } while (false)

#define SWARM_EVM_NEXT()      \
    do {                      \
        ++pc;                 \
        SWARM_EVM_DISPATCH(); \
    } while (false)

#define SWARM_EVM_BINARY(OPCODE, EXPR) \
    SWARM_EVM_CHECK(OPCODE);           \
    {                                  \
        const uint256& a = top[0];     \
        const uint256& b = top[-1];    \
        top[-1] = (EXPR);              \
    }                                  \
    --top;                             \
    SWARM_EVM_NEXT()

#define SWARM_EVM_UNARY(OPCODE, EXPR) \
    SWARM_EVM_CHECK(OPCODE);          \
    {                                 \
        const uint256& a = top[0];    \
        top[0] = (EXPR);              \
    }                                 \
    SWARM_EVM_NEXT()

#define SWARM_EVM_PUSH_VALUE(OPCODE, EXPR) \
    SWARM_EVM_CHECK(OPCODE);               \
    top[1] = (EXPR);                       \
    ++top;                                 \
    SWARM_EVM_NEXT()

#define SWARM_EVM_OUT_OF_LINE(OPCODE, CALL)                 \
    SWARM_EVM_CHECK(OPCODE);                                \
    {                                                       \
        const OpResult r = (CALL);                          \
        gas = r.gas_left;                                   \
        if (r.status != StatusCode::success) [[unlikely]] { \
            status = r.status;                              \
            goto done;                                      \
        }                                                   \
    }                                                       \
    top += kInstructionTraits[OPCODE].stack_change;         \
    SWARM_EVM_NEXT()

#define SWARM_EVM_PUSH(N)                           \
    op_push##N : SWARM_EVM_CHECK(OP_PUSH1 + N - 1); \
    top[1] = load_push<N>(pc + 1);                  \
    ++top;                                          \
    pc += N + 1;                                    \
    SWARM_EVM_DISPATCH();

#define SWARM_EVM_DUP(N)                          \
    op_dup##N : SWARM_EVM_CHECK(OP_DUP1 + N - 1); \
    top[1] = top[1 - N];                          \
    ++top;                                        \
    SWARM_EVM_NEXT();

#define SWARM_EVM_SWAP(N)                           \
    op_swap##N : SWARM_EVM_CHECK(OP_SWAP1 + N - 1); \
    std::swap(top[0], top[-N]);                     \
    SWARM_EVM_NEXT();

#define SWARM_EVM_LOG(N) op_log##N : SWARM_EVM_OUT_OF_LINE(OP_LOG0 + N, op_log(st, top, gas, N));

    SWARM_EVM_DISPATCH();

op_stop:
    status = StatusCode::success;
    goto done;

op_add:
    SWARM_EVM_BINARY(OP_ADD, arith::add(a, b));
op_mul:
    SWARM_EVM_BINARY(OP_MUL, arith::mul(a, b));
op_sub:
    SWARM_EVM_BINARY(OP_SUB, arith::sub(a, b));
op_div:
    SWARM_EVM_BINARY(OP_DIV, arith::div(a, b));
op_sdiv:
    SWARM_EVM_BINARY(OP_SDIV, arith::sdiv(a, b));
op_mod:
    SWARM_EVM_BINARY(OP_MOD, arith::mod(a, b));
op_smod:
    SWARM_EVM_BINARY(OP_SMOD, arith::smod(a, b));
op_addmod:
    SWARM_EVM_CHECK(OP_ADDMOD);
    top[-2] = arith::addmod(top[0], top[-1], top[-2]);
    top -= 2;
    SWARM_EVM_NEXT();
op_mulmod:
    SWARM_EVM_CHECK(OP_MULMOD);
    top[-2] = arith::mulmod(top[0], top[-1], top[-2]);
    top -= 2;
    SWARM_EVM_NEXT();
op_exp:
    SWARM_EVM_CHECK(OP_EXP);
    // EIP-160: 50 gas per byte of the exponent.
    if ((gas -= gas::kExpByteCost * count_significant_bytes(top[-1])) < 0) goto out_of_gas;
    top[-1] = arith::exp(top[0], top[-1]);
    --top;
    SWARM_EVM_NEXT();
op_signextend:
    SWARM_EVM_BINARY(OP_SIGNEXTEND, signextend(a, b));

op_lt:
    SWARM_EVM_BINARY(OP_LT, uint256{arith::lt(a, b) ? 1u : 0u});
op_gt:
    SWARM_EVM_BINARY(OP_GT, uint256{arith::lt(b, a) ? 1u : 0u});
op_slt:
    SWARM_EVM_BINARY(OP_SLT, uint256{arith::slt(a, b) ? 1u : 0u});
op_sgt:
    SWARM_EVM_BINARY(OP_SGT, uint256{arith::slt(b, a) ? 1u : 0u});
op_eq:
    SWARM_EVM_BINARY(OP_EQ, uint256{a == b ? 1u : 0u});
op_iszero:
    SWARM_EVM_UNARY(OP_ISZERO, uint256{a ? 0u : 1u});
op_and:
    SWARM_EVM_BINARY(OP_AND, a & b);
op_or:
    SWARM_EVM_BINARY(OP_OR, a | b);
op_xor:
    SWARM_EVM_BINARY(OP_XOR, a ^ b);
op_not:
    SWARM_EVM_UNARY(OP_NOT, ~a);
op_byte:
    SWARM_EVM_BINARY(OP_BYTE, byte(a, b));
op_shl:
    SWARM_EVM_BINARY(OP_SHL, arith::shl(b, a));
op_shr:
    SWARM_EVM_BINARY(OP_SHR, arith::shr(b, a));
op_sar:
    SWARM_EVM_BINARY(OP_SAR, arith::sar(b, a));

op_keccak256:
    SWARM_EVM_OUT_OF_LINE(OP_KECCAK256, op_keccak256(st, top, gas));

op_address:
    SWARM_EVM_PUSH_VALUE(OP_ADDRESS, to_word(st.msg.recipient));
op_balance:
    SWARM_EVM_OUT_OF_LINE(OP_BALANCE, op_balance(st, top, gas));
op_origin:
    SWARM_EVM_PUSH_VALUE(OP_ORIGIN, to_word(st.host.get_tx_context().origin));
op_caller:
    SWARM_EVM_PUSH_VALUE(OP_CALLER, to_word(st.msg.sender));
op_callvalue:
    SWARM_EVM_PUSH_VALUE(OP_CALLVALUE, st.msg.value);
op_calldataload:
    SWARM_EVM_CHECK(OP_CALLDATALOAD);
    {
        const bytes_view input = st.msg.input;
        const uint256 offset = top[0];
        if (!offset.fits64() || offset.w[0] >= input.size()) {
            top[0] = uint256{};
        } else if (input.size() - offset.w[0] >= 32) {
            top[0] = load_word(input.data() + offset.w[0]);
        } else {
            uint8_t buf[32]{};
            std::memcpy(buf, input.data() + offset.w[0], input.size() - offset.w[0]);
            top[0] = load_word(buf);
        }
    }
    SWARM_EVM_NEXT();
op_calldatasize:
    SWARM_EVM_PUSH_VALUE(OP_CALLDATASIZE, uint256{static_cast<uint64_t>(st.msg.input.size())});
op_calldatacopy:
    SWARM_EVM_OUT_OF_LINE(OP_CALLDATACOPY, op_calldatacopy(st, top, gas));
op_codesize:
    SWARM_EVM_PUSH_VALUE(OP_CODESIZE, uint256{static_cast<uint64_t>(st.code.size())});
op_codecopy:
    SWARM_EVM_OUT_OF_LINE(OP_CODECOPY, op_codecopy(st, top, gas));
op_gasprice:
    SWARM_EVM_PUSH_VALUE(OP_GASPRICE, st.host.get_tx_context().gas_price);
op_extcodesize:
    SWARM_EVM_OUT_OF_LINE(OP_EXTCODESIZE, op_extcodesize(st, top, gas));
op_extcodecopy:
    SWARM_EVM_OUT_OF_LINE(OP_EXTCODECOPY, op_extcodecopy(st, top, gas));
op_returndatasize:
    SWARM_EVM_PUSH_VALUE(OP_RETURNDATASIZE, uint256{static_cast<uint64_t>(st.return_data.size())});
op_returndatacopy:
    SWARM_EVM_OUT_OF_LINE(OP_RETURNDATACOPY, op_returndatacopy(st, top, gas));
op_extcodehash:
    SWARM_EVM_OUT_OF_LINE(OP_EXTCODEHASH, op_extcodehash(st, top, gas));

op_blockhash:
    SWARM_EVM_OUT_OF_LINE(OP_BLOCKHASH, op_blockhash(st, top, gas));
op_coinbase:
    SWARM_EVM_PUSH_VALUE(OP_COINBASE, to_word(st.host.get_tx_context().coinbase));
op_timestamp:
    SWARM_EVM_PUSH_VALUE(OP_TIMESTAMP, uint256{static_cast<uint64_t>(st.host.get_tx_context().timestamp)});
op_number:
    SWARM_EVM_PUSH_VALUE(OP_NUMBER, uint256{static_cast<uint64_t>(st.host.get_tx_context().block_number)});
op_prevrandao:
    SWARM_EVM_PUSH_VALUE(OP_PREVRANDAO, st.host.get_tx_context().prev_randao);
op_gaslimit:
    SWARM_EVM_PUSH_VALUE(OP_GASLIMIT, uint256{static_cast<uint64_t>(st.host.get_tx_context().gas_limit)});
op_chainid:
    SWARM_EVM_PUSH_VALUE(OP_CHAINID, st.host.get_tx_context().chain_id);
op_selfbalance:
    SWARM_EVM_PUSH_VALUE(OP_SELFBALANCE, st.host.get_balance(st.msg.recipient));
op_basefee:
    SWARM_EVM_PUSH_VALUE(OP_BASEFEE, st.host.get_tx_context().base_fee);
op_blobhash:
    SWARM_EVM_OUT_OF_LINE(OP_BLOBHASH, op_blobhash(st, top, gas));
op_blobbasefee:
    SWARM_EVM_PUSH_VALUE(OP_BLOBBASEFEE, st.host.get_tx_context().blob_base_fee);

op_pop:
    SWARM_EVM_CHECK(OP_POP);
    --top;
    SWARM_EVM_NEXT();
op_mload:
    SWARM_EVM_CHECK(OP_MLOAD);
    if (!check_memory_fixed(st, gas, top[0], 32)) goto out_of_gas;
    top[0] = load_word(st.memory.data() + top[0].w[0]);
    SWARM_EVM_NEXT();
op_mstore:
    SWARM_EVM_CHECK(OP_MSTORE);
    if (!check_memory_fixed(st, gas, top[0], 32)) goto out_of_gas;
    store_word(st.memory.data() + top[0].w[0], top[-1]);
    top -= 2;
    SWARM_EVM_NEXT();
op_mstore8:
    SWARM_EVM_CHECK(OP_MSTORE8);
    if (!check_memory_fixed(st, gas, top[0], 1)) goto out_of_gas;
    st.memory.data()[top[0].w[0]] = static_cast<uint8_t>(top[-1].w[0]);
    top -= 2;
    SWARM_EVM_NEXT();
op_sload:
    SWARM_EVM_OUT_OF_LINE(OP_SLOAD, op_sload(st, top, gas));
op_sstore:
    SWARM_EVM_OUT_OF_LINE(OP_SSTORE, op_sstore(st, top, gas));
op_jump:
    SWARM_EVM_CHECK(OP_JUMP);
    if (!top[0].fits64() || !st.code.is_jumpdest(top[0].w[0])) [[unlikely]]
        goto bad_jump_destination;
    pc = code + top[0].w[0];
    --top;
    SWARM_EVM_DISPATCH();
op_jumpi:
    SWARM_EVM_CHECK(OP_JUMPI);
    if (top[-1]) {
        if (!top[0].fits64() || !st.code.is_jumpdest(top[0].w[0])) [[unlikely]]
            goto bad_jump_destination;
        pc = code + top[0].w[0];
    } else {
        ++pc;
    }
    top -= 2;
    SWARM_EVM_DISPATCH();
op_pc:
    SWARM_EVM_PUSH_VALUE(OP_PC, uint256{static_cast<uint64_t>(pc - code)});
op_msize:
    SWARM_EVM_PUSH_VALUE(OP_MSIZE, uint256{static_cast<uint64_t>(st.memory.size())});
op_gas:
    SWARM_EVM_PUSH_VALUE(OP_GAS, uint256{static_cast<uint64_t>(gas)});
op_jumpdest:
    SWARM_EVM_CHECK(OP_JUMPDEST);
    SWARM_EVM_NEXT();
op_tload:
    SWARM_EVM_OUT_OF_LINE(OP_TLOAD, op_tload(st, top, gas));
op_tstore:
    SWARM_EVM_OUT_OF_LINE(OP_TSTORE, op_tstore(st, top, gas));
op_mcopy:
    SWARM_EVM_OUT_OF_LINE(OP_MCOPY, op_mcopy(st, top, gas));
op_push0:
    SWARM_EVM_PUSH_VALUE(OP_PUSH0, uint256{});

    SWARM_EVM_PUSH(1)
    SWARM_EVM_PUSH(2)
    SWARM_EVM_PUSH(3)
    SWARM_EVM_PUSH(4)
    SWARM_EVM_PUSH(5)
    SWARM_EVM_PUSH(6)
    SWARM_EVM_PUSH(7)
    SWARM_EVM_PUSH(8)
    SWARM_EVM_PUSH(9)
    SWARM_EVM_PUSH(10)
    SWARM_EVM_PUSH(11)
    SWARM_EVM_PUSH(12)
    SWARM_EVM_PUSH(13)
    SWARM_EVM_PUSH(14)
    SWARM_EVM_PUSH(15)
    SWARM_EVM_PUSH(16)
    SWARM_EVM_PUSH(17)
    SWARM_EVM_PUSH(18)
    SWARM_EVM_PUSH(19)
    SWARM_EVM_PUSH(20)
    SWARM_EVM_PUSH(21)
    SWARM_EVM_PUSH(22)
    SWARM_EVM_PUSH(23)
    SWARM_EVM_PUSH(24)
    SWARM_EVM_PUSH(25)
    SWARM_EVM_PUSH(26)
    SWARM_EVM_PUSH(27)
    SWARM_EVM_PUSH(28)
    SWARM_EVM_PUSH(29)
    SWARM_EVM_PUSH(30)
    SWARM_EVM_PUSH(31)
    SWARM_EVM_PUSH(32)

    SWARM_EVM_DUP(1)
    SWARM_EVM_DUP(2)
    SWARM_EVM_DUP(3)
    SWARM_EVM_DUP(4)
    SWARM_EVM_DUP(5)
    SWARM_EVM_DUP(6)
    SWARM_EVM_DUP(7)
    SWARM_EVM_DUP(8)
    SWARM_EVM_DUP(9)
    SWARM_EVM_DUP(10)
    SWARM_EVM_DUP(11)
    SWARM_EVM_DUP(12)
    SWARM_EVM_DUP(13)
    SWARM_EVM_DUP(14)
    SWARM_EVM_DUP(15)
    SWARM_EVM_DUP(16)

    SWARM_EVM_SWAP(1)
    SWARM_EVM_SWAP(2)
    SWARM_EVM_SWAP(3)
    SWARM_EVM_SWAP(4)
    SWARM_EVM_SWAP(5)
    SWARM_EVM_SWAP(6)
    SWARM_EVM_SWAP(7)
    SWARM_EVM_SWAP(8)
    SWARM_EVM_SWAP(9)
    SWARM_EVM_SWAP(10)
    SWARM_EVM_SWAP(11)
    SWARM_EVM_SWAP(12)
    SWARM_EVM_SWAP(13)
    SWARM_EVM_SWAP(14)
    SWARM_EVM_SWAP(15)
    SWARM_EVM_SWAP(16)

    SWARM_EVM_LOG(0)
    SWARM_EVM_LOG(1)
    SWARM_EVM_LOG(2)
    SWARM_EVM_LOG(3)
    SWARM_EVM_LOG(4)

op_create:
    SWARM_EVM_OUT_OF_LINE(OP_CREATE, op_create(st, top, gas));
op_call:
    SWARM_EVM_OUT_OF_LINE(OP_CALL, op_call(st, top, gas));
op_callcode:
    SWARM_EVM_OUT_OF_LINE(OP_CALLCODE, op_callcode(st, top, gas));
op_delegatecall:
    SWARM_EVM_OUT_OF_LINE(OP_DELEGATECALL, op_delegatecall(st, top, gas));
op_create2:
    SWARM_EVM_OUT_OF_LINE(OP_CREATE2, op_create2(st, top, gas));
op_staticcall:
    SWARM_EVM_OUT_OF_LINE(OP_STATICCALL, op_staticcall(st, top, gas));
op_return:
op_revert:
    // RETURN and REVERT have the same requirements and differ only in the status.
    SWARM_EVM_CHECK(OP_RETURN);
    if (!check_memory(st, gas, top[0], top[-1])) goto out_of_gas;
    if (top[-1]) {
        st.output_offset = static_cast<size_t>(top[0].w[0]);
        st.output_size = static_cast<size_t>(top[-1].w[0]);
    }
    status = *pc == OP_RETURN ? StatusCode::success : StatusCode::revert;
    goto done;
op_invalid:
    status = StatusCode::invalid_instruction;
    goto done;
op_selfdestruct:
    SWARM_EVM_CHECK(OP_SELFDESTRUCT);
    {
        const OpResult r = op_selfdestruct(st, top, gas);
        gas = r.gas_left;
        status = r.status;
    }
    goto done;

undefined:
    status = StatusCode::undefined_instruction;
    goto done;
stack_overflow:
    status = StatusCode::stack_overflow;
    goto done;
stack_underflow:
    status = StatusCode::stack_underflow;
    goto done;
out_of_gas:
    status = StatusCode::out_of_gas;
    goto done;
bad_jump_destination:
    status = StatusCode::bad_jump_destination;
    goto done;

#undef SWARM_EVM_DISPATCH
#undef SWARM_EVM_CHECK
#undef SWARM_EVM_NEXT
#undef SWARM_EVM_BINARY
#undef SWARM_EVM_UNARY
#undef SWARM_EVM_PUSH_VALUE
#undef SWARM_EVM_OUT_OF_LINE
#undef SWARM_EVM_PUSH
#undef SWARM_EVM_DUP
#undef SWARM_EVM_SWAP
#undef SWARM_EVM_LOG

done:
    gas_io = gas;
    return status;
}

}  // namespace

ExecResult execute(Host& host, const Message& msg, const AnalyzedCode& code) noexcept {
    ExecResult result;
    StackSpace stack;
    if (stack.bottom() == nullptr) {
        result.status = StatusCode::internal_error;
        return result;
    }
    ExecutionState st{host, msg, code};
    int64_t gas = msg.gas;
    result.status = run(st, stack.bottom(), gas);
    // Only success and revert return gas; every exceptional halt consumes the frame's gas.
    if (result.status == StatusCode::success || result.status == StatusCode::revert) {
        result.gas_left = gas;
        if (st.output_size != 0) result.output.assign(st.memory.data() + st.output_offset, st.output_size);
    }
    if (result.status == StatusCode::success) result.gas_refund = st.gas_refund;
    return result;
}

ExecResult execute(Host& host, const Message& msg, bytes_view code) noexcept {
    return execute(host, msg, analyze(code));
}

}  // namespace swarm::vm
