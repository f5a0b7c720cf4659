#pragma once
/// swarm::Result<T, E>: the one error convention of the project (STYLE.md, ERRORS).
///
/// A function that can fail on untrusted input returns Result<T, E> where E is the module's
/// `enum class [[nodiscard]] ...Error` (with a `to_string(E)` overload) or the generic swarm::Error below.
/// Asserts are for programmer bugs only; untrusted input always gets an error value.

#include <string>
#include <utility>

#include <tl/expected.hpp>

namespace swarm {

/// A generic error with a human-readable message, for edges (config files, CLI, I/O) where a
/// per-module enum would carry too little context.
struct Error {
    std::string message;
};

inline const std::string& to_string(const Error& e) noexcept { return e.message; }

template <class T, class E = Error>
using Result = tl::expected<T, E>;

/// Wraps an error value for returning from a function that returns Result<T, E>.
template <class E>
[[nodiscard]] inline tl::unexpected<std::decay_t<E>> fail(E&& e) {
    return tl::unexpected<std::decay_t<E>>(std::forward<E>(e));
}

/// Shorthand for a generic error with a message.
[[nodiscard]] inline tl::unexpected<Error> fail_msg(std::string message) {
    return tl::unexpected<Error>(Error{std::move(message)});
}

}  // namespace swarm
