#pragma once
/// Event logs (ABI spec, "Events"): topic 0 is keccak256 of the canonical signature unless the event is
/// anonymous; each indexed parameter is one more topic; the other parameters are abi-encoded in the data.
/// An indexed value type (uintN, intN, address, bool, bytesN) is its 32-byte ABI word; an indexed bytes or
/// string is keccak256 of its contents; an indexed array or tuple is keccak256 of its in-place encoding (the
/// elements' encodings concatenated, each padded to 32 bytes, without lengths or offsets).

#include <span>
#include <vector>

#include "vm/abi/abi_type.hpp"
#include "vm/abi/abi_value.hpp"
#include "vm/abi/codec.hpp"
#include "vm/abi/error.hpp"
#include "vm/abi/signature.hpp"
#include "vm/base/bytes.hpp"
#include "vm/base/result.hpp"
#include "vm/base/types.hpp"

namespace swarm::vm {

/// The topics and data of one log entry, as a receipt carries them.
struct AbiLog {
    std::vector<Hash> topics;
    bytes data;

    friend bool operator==(const AbiLog&, const AbiLog&) = default;
};

/// The topic of one indexed value (see the file comment). Errors as abi_encode.
Result<Hash, AbiError> encode_topic(const AbiType& type, const AbiValue& value);

/// The log of event e with arguments `args` (one per input, in declaration order). Returns too_many_values
/// when the count differs, too_many_indexed past the topic limit, errors as abi_encode otherwise.
Result<AbiLog, AbiError> encode_event(const AbiEvent& e, std::span<const AbiValue> args);

/// The arguments of event e from a log, in declaration order. An indexed value type is decoded from its topic
/// (strictly, as abi_decode would); an indexed bytes, string, array or tuple cannot be recovered and is
/// returned as the 32-byte topic hash (an AbiValue holding 32 bytes). Returns bad_topics when the number of
/// topics differs or topic 0 is not e's, errors as abi_decode for the data.
Result<std::vector<AbiValue>, AbiError> decode_event(const AbiEvent& e, std::span<const Hash> topics, bytes_view data,
                                                     const AbiDecodeOptions& options = {});

}  // namespace swarm::vm
