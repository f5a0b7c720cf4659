#pragma once
/// CallContext: everything a native method sees of one call frame — msg.sender, msg.value, the block, its
/// own storage (as a StorageBackend for the typed handles), events, reverts, gas, and calls to other accounts.
///
/// Failure is sticky. Running out of gas, writing in a static frame or a view method, or calling revert()
/// marks the frame failed; from then on every storage read returns 0 and every write, log or call is a
/// no-op, and the frame ends with that failure whatever the handler returns. A handler therefore needs no
/// error checks around storage access; it returns `ctx.revert("reason")` to revert, and may test ok() to stop
/// a long loop early. Not thread-safe: one frame, one thread.

#include <cstdint>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

#include "vm/base/bytes.hpp"
#include "vm/base/result.hpp"
#include "vm/base/types.hpp"
#include "vm/base/uint256.hpp"
#include "vm/evm/host.hpp"
#include "vm/native/abi_types.hpp"
#include "vm/native/event.hpp"
#include "vm/native/gas.hpp"
#include "vm/native/storage.hpp"

namespace swarm::vm::native {

/// The error side of a handler's result: "the frame has failed; the context knows how".
struct Halt {};

/// What a method handler returns: its result, or Halt after ctx.revert(...) or another failure.
template <class T>
using Outcome = Result<T, Halt>;

/// The outcome of a call to another account.
struct CallResult {
    StatusCode status = StatusCode::success;
    bytes output;          ///< return data, or revert data
    int64_t gas_used = 0;  ///< gas the callee consumed (excluding the stipend it was given)

    bool ok() const noexcept { return status == StatusCode::success; }
};

/// A failed typed call (call_method): the callee's status and output, or bad_return when it succeeded but
/// its return data did not decode as the expected types (solc reverts in that case too).
struct CallFailure {
    StatusCode status = StatusCode::revert;
    bytes output;
    bool bad_return = false;
};

class CallContext final : public StorageBackend {
  public:
    /// A frame for `msg` on `host`, with msg.gas to spend. The context borrows both for its lifetime.
    CallContext(Host& host, const Message& msg) noexcept;

    // ---- environment ------------------------------------------------------------------------------------
    /// The account whose storage and balance this frame acts on (address(this)).
    const Address& self() const noexcept { return msg_.recipient; }
    /// msg.sender.
    const Address& sender() const noexcept { return msg_.sender; }
    /// msg.value (already credited to self() by the host).
    const uint256& value() const noexcept { return msg_.value; }
    /// The full calldata, selector included.
    bytes_view calldata() const noexcept { return msg_.input; }
    /// True in a STATICCALL frame (or one nested inside it).
    bool is_static() const noexcept { return msg_.is_static; }
    int32_t depth() const noexcept { return msg_.depth; }
    const Message& message() const noexcept { return msg_; }
    const TxContext& tx() const noexcept { return host_.get_tx_context(); }
    int64_t block_number() const noexcept { return tx().block_number; }
    /// block.timestamp in seconds.
    int64_t timestamp() const noexcept { return tx().timestamp; }
    const Address& origin() const noexcept { return tx().origin; }
    /// The host, for what the context does not wrap. Using it bypasses gas metering and the static check.
    Host& host() noexcept { return host_; }

    // ---- gas --------------------------------------------------------------------------------------------
    int64_t gas_left() const noexcept { return gas_left_; }
    /// Refund counter so far (EIP-3529; may be negative inside the frame).
    int64_t gas_refund() const noexcept { return gas_refund_; }
    /// Charges `gas` (see gas.hpp for the compute schedule). Returns false, failing the frame with
    /// out_of_gas, when not enough is left (or gas is negative).
    bool charge(int64_t gas) noexcept;

    // ---- storage (the StorageBackend the typed handles use) ---------------------------------------------
    /// SLOAD of self()'s slot: 2100 gas cold, 100 warm (EIP-2929). 0 once the frame has failed.
    uint256 load(const uint256& slot) noexcept override;
    /// SSTORE: EIP-2200 sentry, EIP-2929 cold surcharge, net-metered cost and EIP-3529 refund. Fails the
    /// frame with static_mode_violation in a static frame or a view/pure method.
    void store(const uint256& slot, const uint256& value) noexcept override;
    void charge_hash(size_t size) noexcept override { (void)charge(gas::keccak_cost(size)); }
    /// EIP-1153 TLOAD/TSTORE (100 gas each); TSTORE is a write for the static check.
    uint256 tload(const uint256& slot) noexcept;
    void tstore(const uint256& slot, const uint256& value) noexcept;

    // ---- other accounts ---------------------------------------------------------------------------------
    /// BALANCE: 2600 cold / 100 warm.
    uint256 balance(const Address& addr) noexcept;
    /// EXTCODESIZE: 2600 cold / 100 warm.
    size_t code_size(const Address& addr) noexcept;

    /// CALL (or STATICCALL when `is_static`) with EVM semantics: 2600/100 account access, 9000 for value
    /// (+25000 to a non-existent account) and a 2300 stipend, at most all but 1/64 of the gas left
    /// (`gas` caps it further when given), depth + 1, plus 3 gas per word of input (the memory the EVM
    /// would have paid for). A call beyond depth 1024 or with more value than self() holds does not happen
    /// and returns call_depth_exceeded / insufficient_balance with the gas kept. In a static frame or a
    /// view/pure method the call is a STATICCALL (as solc compiles calls in view functions), and value fails
    /// this frame with static_mode_violation. The callee's refund counter is added to this frame's.
    CallResult call(const Address& to, const uint256& value, bytes_view input, std::optional<int64_t> gas = {},
                    bool is_static = false) noexcept;
    CallResult static_call(const Address& to, bytes_view input, std::optional<int64_t> gas = {}) noexcept {
        return call(to, uint256{}, input, gas, true);
    }

    /// Calls `canonical_signature` (e.g. "mint(address,uint256)") on `to` with ABI-encoded args and decodes
    /// the return data as R (void, one type, or std::tuple of several). Returns the failure otherwise; a
    /// handler usually bubbles it with `return ctx.revert_data(f.output)`.
    template <class R = void, class... A>
    Result<R, CallFailure> call_method(const Address& to, std::string_view canonical_signature, const A&... args) {
        const bytes input = abi_encode_call(canonical_signature, args...);
        CallResult r = call(to, uint256{}, input);
        if (!r.ok()) return fail(CallFailure{r.status, std::move(r.output), false});
        if constexpr (std::is_void_v<R>) {
            return {};
        } else {
            AbiReader reader(r.output, static_cast<uint64_t>(gas_left_ > 0 ? gas_left_ : 0) / gas::kDecodeWord);
            R value{};
            bool ok = false;
            if constexpr (
                requires { std::tuple_size<R>::value; } && !requires { typename R::value_type; }) {
                ok = abi_decode_tuple(reader, 0, value);
            } else {
                std::tuple<R> t;
                ok = abi_decode_tuple(reader, 0, t);
                if (ok) value = std::move(std::get<0>(t));
            }
            if (!charge(static_cast<int64_t>(reader.words_read()) * gas::kDecodeWord))
                return fail(CallFailure{StatusCode::out_of_gas, {}, false});
            if (!ok) return fail(CallFailure{StatusCode::revert, std::move(r.output), true});
            return value;
        }
    }

    // ---- events -----------------------------------------------------------------------------------------
    /// LOGn from self(): 375 + 375 per topic + 8 per data byte. Fails the frame in a static frame.
    void emit_log(std::span<const Hash> topics, bytes_view data) noexcept;
    template <class... A>
    void emit(const Event<A...>& event, const std::type_identity_t<A>&... args) {
        if (!ok()) return;
        std::vector<Hash> topics;
        bytes data;
        event.encode(topics, data, args...);
        emit_log(topics, data);
    }

    // ---- ending the frame -------------------------------------------------------------------------------
    /// Reverts with solc's Error(string) payload. Use as `return ctx.revert("reason");`.
    tl::unexpected<Halt> revert(std::string_view reason) noexcept;
    /// Reverts with raw revert data (a bubbled callee revert, or empty as solc's bare revert()).
    tl::unexpected<Halt> revert_data(bytes data) noexcept;
    /// Reverts with Panic(code) (0x01 assert, 0x11 overflow, 0x12 division by zero, 0x32 out of bounds).
    tl::unexpected<Halt> panic(uint64_t code) noexcept;
    /// Reverts with a custom error.
    template <class... A>
    tl::unexpected<Halt> revert_error(const ErrorDef<A...>& error, const std::type_identity_t<A>&... args) {
        return revert_data(error.encode(args...));
    }
    /// Fails the frame with `status` (anything but success/revert consumes all gas).
    tl::unexpected<Halt> fail_with(StatusCode status) noexcept;
    /// Propagates the current failure: `if (!ctx.ok()) return ctx.halt();`.
    tl::unexpected<Halt> halt() noexcept { return tl::unexpected<Halt>(Halt{}); }

    /// True while the frame has not failed or reverted.
    bool ok() const noexcept override { return status_ == StatusCode::success; }
    StatusCode status() const noexcept { return status_; }
    /// Revert data after revert(); empty otherwise.
    const bytes& revert_output() const noexcept { return output_; }

    /// Forbids writes for the rest of the frame (execute_native sets it for view and pure methods).
    void set_read_only() noexcept { read_only_ = true; }
    bool writes_forbidden() const noexcept { return msg_.is_static || read_only_; }

  private:
    Host& host_;
    const Message& msg_;
    int64_t gas_left_;
    int64_t gas_refund_ = 0;
    StatusCode status_ = StatusCode::success;
    bytes output_;
    bool read_only_ = false;
};

}  // namespace swarm::vm::native
