#pragma once
/// NativeContract: a contract written in C++ that looks like a solc-compiled one from outside. A subclass
/// registers its methods by Solidity declaration in its constructor:
///
///   class Counter final : public NativeContract {
///   public:
///       Counter() : NativeContract("swarm:counter") {
///           method("function add(uint256 by) returns (uint256)", &Counter::add);
///           method("function value() view returns (uint256)", &Counter::value);
///           event(kAdded);
///       }
///   private:
///       Outcome<uint256> add(CallContext& ctx, uint256 by) const { ... }
///       uint256 value(CallContext& ctx) const { ... }
///   };
///
/// A handler takes (CallContext&, parameters...) and returns its result either plainly or as Outcome<T>
/// (to be able to revert); several results are a std::tuple. Declarations are parsed by vm/abi
/// (parse_function_signature and friends). The declaration's parameter types must be
/// exactly the handler's C++ types (abi_types.hpp); when the declaration has no `returns (...)` the outputs
/// come from the C++ return type, unnamed. A mismatch, an unparsable declaration or two methods with one
/// selector make the definition invalid (definition_error()), which NativeRegistry::add refuses.
///
/// Contracts hold no state of their own (state is in the account's storage, reached through the context);
/// a definition is immutable after construction and may be shared by all threads.

#include <algorithm>
#include <cstdint>
#include <functional>
#include <string>
#include <string_view>
#include <tuple>
#include <type_traits>
#include <vector>

#include "vm/abi/signature.hpp"
#include "vm/base/bytes.hpp"
#include "vm/native/abi_types.hpp"
#include "vm/native/context.hpp"
#include "vm/native/event.hpp"

namespace swarm::vm::native {

namespace contract_detail {

template <class F>
struct HandlerTraits : HandlerTraits<decltype(&F::operator())> {};

#define SWARM_NATIVE_HANDLER_TRAITS(QUALIFIERS)                          \
    template <class C, class Ret, class... Args>                         \
    struct HandlerTraits<Ret (C::*)(CallContext&, Args...) QUALIFIERS> { \
        using Class = C;                                                 \
        using Return = Ret;                                              \
        using ArgsTuple = std::tuple<std::remove_cvref_t<Args>...>;      \
    };
SWARM_NATIVE_HANDLER_TRAITS()
SWARM_NATIVE_HANDLER_TRAITS(const)
SWARM_NATIVE_HANDLER_TRAITS(noexcept)
SWARM_NATIVE_HANDLER_TRAITS(const noexcept)
#undef SWARM_NATIVE_HANDLER_TRAITS

template <class Ret, class... Args>
struct HandlerTraits<Ret (*)(CallContext&, Args...)> {
    using Return = Ret;
    using ArgsTuple = std::tuple<std::remove_cvref_t<Args>...>;
};
template <class Ret, class... Args>
struct HandlerTraits<Ret (*)(CallContext&, Args...) noexcept> : HandlerTraits<Ret (*)(CallContext&, Args...)> {};

/// Outcome<T> -> T; anything else unchanged.
template <class X>
struct Unwrap {
    using Type = X;
    static constexpr bool kOutcome = false;
};
template <class T>
struct Unwrap<Result<T, Halt>> {
    using Type = T;
    static constexpr bool kOutcome = true;
};

template <class T>
struct IsTuple : std::false_type {};
template <class... Ts>
struct IsTuple<std::tuple<Ts...>> : std::true_type {};

template <class T>
std::vector<std::string> output_types() {
    if constexpr (std::is_void_v<T>) {
        return {};
    } else if constexpr (IsTuple<T>::value) {
        return std::apply([](const auto&... v) { return abi_type_names<std::decay_t<decltype(v)>...>(); }, T{});
    } else {
        return {AbiTraits<T>::name()};
    }
}

template <class Tuple>
std::vector<std::string> tuple_type_names() {
    return std::apply([](const auto&... v) { return abi_type_names<std::decay_t<decltype(v)>...>(); }, Tuple{});
}

template <class T>
void encode_output(bytes& out, const T& v) {
    if constexpr (IsTuple<T>::value)
        std::apply([&](const auto&... m) { abi_encode_into(out, m...); }, v);
    else
        abi_encode_into(out, v);
}

}  // namespace contract_detail

/// One registered method.
struct Method {
    uint32_t selector = 0;  ///< selector_word() of the function's selector
    AbiFunction function;
    /// Decodes the arguments (after the selector), runs the handler and encodes its result into `out`.
    std::function<void(CallContext&, bytes_view args, bytes& out)> invoke;
};

class NativeContract {
  public:
    NativeContract(const NativeContract&) = delete;
    NativeContract& operator=(const NativeContract&) = delete;
    virtual ~NativeContract() = default;

    /// The kind name (e.g. "swarm:token"); the account's code is 0xEF 0x00 followed by it.
    const std::string& kind() const noexcept { return kind_; }
    /// Empty when the definition is valid, else the first problem found.
    const std::string& definition_error() const noexcept { return definition_error_; }

    /// The methods, sorted by selector.
    const std::vector<Method>& methods() const noexcept { return methods_; }
    /// The method with `selector`, or nullptr.
    const Method* find_method(uint32_t selector) const noexcept;
    /// The contract's interface: its methods, the events and errors it registered, fallback and receive.
    /// vm::to_json(abi()) (vm/abi/json) is its JSON ABI exactly as solc prints it; that writer lives outside
    /// this library because it is tooling, not consensus code.
    ContractAbi abi() const;

    /// Runs one frame: selector dispatch, payable and view checks, argument decoding and the handler.
    /// On success `out` holds the return data; failures are recorded in ctx. Called by execute_native.
    void dispatch(CallContext& ctx, bytes& out) const;

  protected:
    explicit NativeContract(std::string kind) : kind_(std::move(kind)) {}

    /// Registers a method from its Solidity declaration and a handler (a member function of the subclass,
    /// a function pointer or a lambda taking CallContext& first).
    template <class F>
    void method(std::string_view declaration, F handler);

    /// Lists an event or custom error in the ABI (an invalid one makes the definition invalid).
    void event(const EventDeclaration& e);
    void error(const ErrorDeclaration& e);

    /// The fallback function: runs for unknown selectors and short calldata (after receive for empty
    /// calldata), getting the whole calldata and returning raw output (solc's fallback(bytes) returns (bytes)).
    void fallback(StateMutability mutability, std::function<Outcome<bytes>(CallContext&, bytes_view)> handler);
    /// The receive function: runs for empty calldata; always payable.
    void receive(std::function<Outcome<void>(CallContext&)> handler);

  private:
    void add_method(Method m);
    void set_error(std::string e) {
        if (definition_error_.empty()) definition_error_ = std::move(e);
    }

    std::string kind_;
    std::string definition_error_;
    std::vector<Method> methods_;
    std::vector<AbiEvent> events_;
    std::vector<AbiCustomError> errors_;
    std::function<Outcome<bytes>(CallContext&, bytes_view)> fallback_;
    StateMutability fallback_mutability_ = StateMutability::nonpayable;
    std::function<Outcome<void>(CallContext&)> receive_;
};

template <class F>
void NativeContract::method(std::string_view text, F handler) {
    using Traits = contract_detail::HandlerTraits<F>;
    using Args = typename Traits::ArgsTuple;
    using Ret = typename Traits::Return;
    using Produced = typename contract_detail::Unwrap<Ret>::Type;  // what the ABI outputs encode

    auto parsed = parse_function_signature(text);
    if (!parsed) {
        set_error(std::string(text) + ": " + std::string(to_string(parsed.error())));
        return;
    }
    if (!same_types(parsed->inputs, contract_detail::tuple_type_names<Args>())) {
        set_error(std::string(text) + ": parameter types differ from the handler's C++ types");
        return;
    }
    const std::vector<std::string> outs = contract_detail::output_types<Produced>();
    if (parsed->outputs.empty()) {
        for (const auto& t : outs) {
            auto type = parse_abi_type(t);
            if (!type) {
                set_error(std::string(text) + ": " + std::string(to_string(type.error())));
                return;
            }
            parsed->outputs.push_back(AbiParam{"", std::move(*type), false, {}});
        }
    } else if (!same_types(parsed->outputs, outs)) {
        set_error(std::string(text) + ": return types differ from the handler's C++ return type");
        return;
    }

    Method m;
    m.selector = selector_word(parsed->selector());
    m.function = std::move(*parsed);
    auto* self = this;
    m.invoke = [handler, self](CallContext& ctx, bytes_view args, bytes& out) {
        Args values{};
        const uint64_t budget = static_cast<uint64_t>(ctx.gas_left()) / gas::kDecodeWord;
        AbiReader reader(args, budget);
        const bool decoded = abi_decode_tuple(reader, 0, values);
        if (!decoded && reader.budget_exhausted()) {
            (void)ctx.fail_with(StatusCode::out_of_gas);
            return;
        }
        if (!ctx.charge(static_cast<int64_t>(reader.words_read()) * gas::kDecodeWord)) return;
        // solc's ABI decoder v2 reverts with empty data on malformed input.
        if (!decoded) {
            (void)ctx.revert_data({});
            return;
        }
        auto call = [&](auto&... a) -> Ret {
            if constexpr (std::is_member_function_pointer_v<F>) {
                using C = typename Traits::Class;
                return (static_cast<C*>(self)->*handler)(ctx, a...);
            } else {
                (void)self;
                return handler(ctx, a...);
            }
        };
        if constexpr (std::is_void_v<Ret>) {
            std::apply(call, values);
        } else if constexpr (contract_detail::Unwrap<Ret>::kOutcome) {
            Ret r = std::apply(call, values);
            if (!ctx.ok()) return;
            if (!r) {
                (void)ctx.revert_data({});  // a Halt without a recorded reason: a bare revert()
                return;
            }
            if constexpr (!std::is_void_v<Produced>) contract_detail::encode_output(out, *r);
        } else {
            Ret r = std::apply(call, values);
            if (!ctx.ok()) return;
            contract_detail::encode_output(out, r);
        }
    };
    add_method(std::move(m));
}

}  // namespace swarm::vm::native
