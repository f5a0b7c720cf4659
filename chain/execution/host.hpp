#pragma once
/// The chain's implementation of vm::Host: everything around the interpreter that EVMC/evmone leave to the
/// host. For each nested call or create it takes a state checkpoint and reverts state, logs and access
/// lists when the frame fails; it moves value, derives CREATE/CREATE2 addresses, checks collisions
/// (EIP-684, EIP-7610), charges the code deposit (200 gas per byte) and enforces EIP-170 and EIP-3541, and
/// dispatches precompiles before EVM code. SELFDESTRUCT follows EIP-6780.
/// Not thread-safe; one ExecutionHost per transaction.

#include <cstdint>
#include <span>
#include <vector>

#include "chain/state/state.hpp"
#include "chain/types/log.hpp"
#include "vm/evm/host.hpp"
#include "vm/native/registry.hpp"

namespace swarm::chain {

/// Block hashes for BLOCKHASH. Implementations answer for the 256 blocks before the current one.
class BlockHashSource {
  public:
    virtual ~BlockHashSource() = default;
    /// The hash of block `number`, or zero when unknown.
    virtual Hash block_hash(int64_t number) const noexcept = 0;
};

/// EIP-170: the largest deployable code.
inline constexpr size_t kMaxCodeSize = 24576;
/// EIP-3860: the largest initcode (2 * kMaxCodeSize).
inline constexpr size_t kMaxInitcodeSize = 2 * kMaxCodeSize;
/// Yellow Paper G_codedeposit: gas per byte of deployed code.
inline constexpr int64_t kCodeDepositGasPerByte = 200;

/// CREATE address: the last 20 bytes of keccak256(rlp([sender, nonce])).
Address create_address(const Address& sender, uint64_t nonce);
/// CREATE2 address (EIP-1014): the last 20 bytes of keccak256(0xff ++ sender ++ salt ++ keccak256(initcode)).
Address create2_address(const Address& sender, const Hash& salt, bytes_view initcode);

/// The host of one transaction. A depth-0 create (the transaction's own) expects the caller to have bumped
/// the sender's nonce already, as transition() does; nested creates bump it here.
class ExecutionHost final : public vm::Host {
  public:
    /// `state`, `tx_context`, `block_hashes` (may be null: every BLOCKHASH is zero) and `natives` (may be null:
    /// no native contracts, so marker code fails as the undefined opcode 0xEF) must outlive the host.
    ExecutionHost(State& state, const vm::TxContext& tx_context, const BlockHashSource* block_hashes,
                  const vm::native::NativeRegistry* natives = nullptr) noexcept
        : state_(state), tx_context_(tx_context), block_hashes_(block_hashes), natives_(natives) {}

    bool account_exists(const Address& addr) const noexcept override;
    uint256 get_storage(const Address& addr, const uint256& key) const noexcept override;
    vm::StorageStatus set_storage(const Address& addr, const uint256& key, const uint256& value) noexcept override;
    uint256 get_balance(const Address& addr) const noexcept override;
    size_t get_code_size(const Address& addr) const noexcept override;
    Hash get_code_hash(const Address& addr) const noexcept override;
    size_t copy_code(const Address& addr, size_t offset, std::span<uint8_t> out) const noexcept override;
    bool selfdestruct(const Address& addr, const Address& beneficiary) noexcept override;
    vm::ExecResult call(const vm::Message& msg) noexcept override;
    const vm::TxContext& get_tx_context() const noexcept override { return tx_context_; }
    Hash get_block_hash(int64_t number) const noexcept override;
    void emit_log(const Address& addr, bytes_view data, std::span<const Hash> topics) noexcept override;
    vm::AccessStatus access_account(const Address& addr) noexcept override;
    vm::AccessStatus access_storage(const Address& addr, const uint256& key) noexcept override;
    uint256 get_transient_storage(const Address& addr, const uint256& key) const noexcept override;
    void set_transient_storage(const Address& addr, const uint256& key, const uint256& value) noexcept override;

    /// The logs of the frames that did not revert, in emission order.
    const std::vector<Log>& logs() const noexcept { return logs_; }
    /// Moves the logs out (the host's list is left empty).
    std::vector<Log> take_logs() noexcept { return std::move(logs_); }

  private:
    vm::ExecResult call_frame(const vm::Message& msg);
    vm::ExecResult create_frame(const vm::Message& msg);
    /// Runs the code at msg.code_address: a precompile, or EVM bytecode (empty code succeeds at once).
    vm::ExecResult run_code(const vm::Message& msg, bytes_view input);

    State& state_;
    const vm::TxContext& tx_context_;
    const BlockHashSource* block_hashes_;
    const vm::native::NativeRegistry* natives_;
    std::vector<Log> logs_;
};

}  // namespace swarm::chain
