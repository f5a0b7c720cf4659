#pragma once
/// Strict reading of a native contract's genesis "params" object (chain/block/README.md, "native" entries).
///
/// A ParamsReader walks one JSON object: each getter reads an optional field (absent keeps the caller's
/// default), checks its type and range, and records the first problem as an Error whose message names the
/// field by its full path ("native[0].params.decimals: must be in 0..255 (got 300)"). finish() then rejects
/// every field nobody asked for ("native[0].params.nmae: unknown field (known fields here: decimals, ...)"),
/// so typos are caught. Never throws (nlohmann is used with type checks before every access). Not
/// thread-safe; one reader per object.

#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include "vm/base/result.hpp"
#include "vm/base/types.hpp"
#include "vm/base/uint256.hpp"

namespace swarm::chain::natives {

/// Parses `text` as a JSON object. Fails naming `where` when it is not valid JSON or not an object.
Result<nlohmann::json> parse_params_object(std::string_view text, const std::string& where);

/// Reads fields of one JSON object (see the file comment). The object must outlive the reader.
class ParamsReader {
  public:
    /// `object` must be a JSON object; `where` is its path, prefixed to every message ("native[0].params").
    ParamsReader(const nlohmann::json& object, std::string where);

    /// The field's full path ("native[0].params.name").
    std::string path(std::string_view key) const;

    /// Each getter: when the field is present and valid, stores it in `out` and returns true; when absent,
    /// leaves `out` and returns false; when present but invalid, records the error (first one wins),
    /// leaves `out` and returns false.
    bool string(std::string_view key, std::string& out);
    /// Integers may be JSON numbers, decimal strings or 0x-hex strings (as everywhere in genesis files).
    bool uint256_field(std::string_view key, uint256& out);
    bool uint64_range(std::string_view key, uint64_t& out, uint64_t min, uint64_t max);
    /// A signed integer in [min, max]: a JSON number or a decimal string with an optional minus sign.
    bool int64_range(std::string_view key, int64_t& out, int64_t min, int64_t max);
    bool boolean(std::string_view key, bool& out);
    bool address(std::string_view key, Address& out);
    /// A nested object: returns it (and marks the key known) or nullptr when absent or not an object (the
    /// latter records an error).
    const nlohmann::json* object(std::string_view key);
    /// A nested array: as object().
    const nlohmann::json* array(std::string_view key);

    /// Records an error about `key` ("<path>: <message>") unless one is already recorded.
    void error(std::string_view key, const std::string& message);
    /// True while no error has been recorded.
    bool ok() const noexcept { return !error_.has_value(); }

    /// The first recorded error, else an Error for the first field that no getter asked about, else success.
    Result<void> finish() const;

  private:
    const nlohmann::json* find(std::string_view key);

    const nlohmann::json& object_;
    std::string where_;
    std::set<std::string, std::less<>> known_;
    std::optional<Error> error_;
};

/// Reads one integer JSON value (number, decimal or 0x-hex string). Fails with "<what>: ..." messages.
Result<uint256> parse_uint256_value(const nlohmann::json& v, const std::string& what);

}  // namespace swarm::chain::natives
