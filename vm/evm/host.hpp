#pragma once
/// The EVM's only window on the world. The interpreter is pure: state, accounts, nested calls, precompiles
/// and native contracts all sit behind Host, implemented in chain/ (and by test fakes).

#include <cstdint>
#include <span>
#include <vector>

#include "vm/base/bytes.hpp"
#include "vm/base/types.hpp"
#include "vm/base/uint256.hpp"

namespace swarm::vm {

/// How an execution ended. Anything but success and revert consumes all gas given to the frame.
enum class [[nodiscard]] StatusCode : uint8_t {
    success,
    revert,                      ///< REVERT: state rolled back, remaining gas returned, output is revert data
    out_of_gas,
    invalid_instruction,         ///< the designated INVALID (0xfe)
    undefined_instruction,       ///< an opcode not defined in Cancun
    stack_overflow,
    stack_underflow,
    bad_jump_destination,
    invalid_memory_access,       ///< RETURNDATACOPY past the end of the return data
    call_depth_exceeded,
    static_mode_violation,       ///< a state change inside STATICCALL
    precompile_failure,
    contract_validation_failure, ///< created code starting with 0xEF (EIP-3541) or over 24,576 bytes (EIP-170)
    argument_out_of_range,       ///< offsets or sizes too large to ever fit in memory
    insufficient_balance,
    nonce_overflow,
    address_collision,           ///< CREATE/CREATE2 into an account with code or nonce (EIP-684)
    internal_error,
};

const char* to_string(StatusCode s) noexcept;

enum class CallKind : uint8_t { call, delegatecall, callcode, create, create2 };

/// One call frame's inputs. STATICCALL is `call` with is_static set.
struct Message {
    CallKind kind = CallKind::call;
    bool is_static = false;
    int32_t depth = 0;            ///< 0 for the transaction's own frame
    int64_t gas = 0;
    Address recipient;            ///< whose storage and balance the frame acts on (the new address for creates)
    Address sender;               ///< CALLER
    Address code_address;         ///< whose code runs (differs from recipient for DELEGATECALL/CALLCODE)
    bytes_view input;             ///< calldata, or initcode for creates
    uint256 value;                ///< CALLVALUE (for DELEGATECALL: the parent's value, no transfer)
    Hash create2_salt;
};

/// One call frame's outcome.
struct ExecResult {
    StatusCode status = StatusCode::success;
    int64_t gas_left = 0;
    int64_t gas_refund = 0;       ///< EIP-3529 refund counter accumulated by this frame (may be negative)
    bytes output;                 ///< return data or revert data
    Address create_address;       ///< for successful creates
};

/// Block and transaction context (the environment opcodes).
struct TxContext {
    uint256 gas_price;            ///< effective gas price (GASPRICE)
    Address origin;               ///< ORIGIN
    Address coinbase;             ///< COINBASE
    int64_t block_number = 0;
    int64_t timestamp = 0;
    int64_t gas_limit = 0;        ///< block gas limit (GASLIMIT)
    uint256 prev_randao;          ///< PREVRANDAO (post-merge DIFFICULTY)
    uint256 chain_id;
    uint256 base_fee;
    uint256 blob_base_fee;
    std::vector<Hash> blob_hashes;
};

enum class AccessStatus : uint8_t { cold, warm };

/// The effect of an SSTORE on a slot, from which the interpreter derives gas and refunds
/// (EIP-2200 net metering with EIP-2929 and EIP-3529 costs). "original" is the value at the start of the
/// transaction, "current" before this SSTORE, "new" the value written.
enum class StorageStatus : uint8_t {
    assigned,          ///< none of the cases below (current != original, or a no-op write)
    added,             ///< original = current = 0, new != 0
    deleted,           ///< original = current != 0, new = 0
    modified,          ///< original = current != 0, new != 0, new != current
    deleted_added,     ///< original != 0, current = 0, new != 0 (undo a delete)
    modified_deleted,  ///< original != 0, current != 0 and != original, new = 0
    deleted_restored,  ///< original != 0, current = 0, new = original
    added_deleted,     ///< original = 0, current != 0, new = 0
    modified_restored, ///< original != 0, current != original and != 0, new = original
};

/// The world as the interpreter sees it. All methods are called on the executing thread only.
class Host {
public:
    virtual ~Host() = default;

    /// True when the account exists (EIP-161: non-empty or touched-and-kept accounts).
    virtual bool account_exists(const Address& addr) const noexcept = 0;
    /// Storage value, 0 for unset slots.
    virtual uint256 get_storage(const Address& addr, const uint256& key) const noexcept = 0;
    /// Writes a slot and classifies the write for gas accounting.
    virtual StorageStatus set_storage(const Address& addr, const uint256& key, const uint256& value) noexcept = 0;
    virtual uint256 get_balance(const Address& addr) const noexcept = 0;
    virtual size_t get_code_size(const Address& addr) const noexcept = 0;
    /// keccak256 of the code; zero for non-existent accounts (EIP-1052).
    virtual Hash get_code_hash(const Address& addr) const noexcept = 0;
    /// Copies code[offset, offset+out.size()) into out (clamped); returns the number of bytes copied.
    virtual size_t copy_code(const Address& addr, size_t offset, std::span<uint8_t> out) const noexcept = 0;
    /// SELFDESTRUCT per EIP-6780. Returns true when this is the first selfdestruct of addr in the transaction.
    virtual bool selfdestruct(const Address& addr, const Address& beneficiary) noexcept = 0;
    /// A nested call or create. The host does value transfer, snapshots, precompiles and native contracts.
    virtual ExecResult call(const Message& msg) noexcept = 0;
    virtual const TxContext& get_tx_context() const noexcept = 0;
    /// Hash of block `number`, zero when out of the last-256 window.
    virtual Hash get_block_hash(int64_t number) const noexcept = 0;
    virtual void emit_log(const Address& addr, bytes_view data, std::span<const Hash> topics) noexcept = 0;
    /// Marks an account warm (EIP-2929) and returns its status before.
    virtual AccessStatus access_account(const Address& addr) noexcept = 0;
    /// Marks a slot warm (EIP-2929) and returns its status before.
    virtual AccessStatus access_storage(const Address& addr, const uint256& key) noexcept = 0;
    /// EIP-1153 transient storage.
    virtual uint256 get_transient_storage(const Address& addr, const uint256& key) const noexcept = 0;
    virtual void set_transient_storage(const Address& addr, const uint256& key, const uint256& value) noexcept = 0;
};

}  // namespace swarm::vm
