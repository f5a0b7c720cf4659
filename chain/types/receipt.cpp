#include "chain/types/receipt.hpp"

#include "vm/rlp/rlp.hpp"

namespace swarm::chain {

bytes encode_receipt(const Receipt& receipt) {
    rlp::Encoder e;
    e.begin_list()
        .add_uint(uint64_t{receipt.success ? 1u : 0u})
        .add_uint(receipt.cumulative_gas_used)
        .add_string(bytes_view{receipt.bloom.bytes.data(), receipt.bloom.bytes.size()})
        .add_raw(encode_logs(receipt.logs))
        .end_list();
    bytes body = std::move(e).finish();
    if (receipt.type == TxType::kLegacy) return body;
    bytes out;
    out.push_back(static_cast<uint8_t>(receipt.type));
    out += body;
    return out;
}

}  // namespace swarm::chain
