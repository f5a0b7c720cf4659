#include "robots/client/task_tree_abi.hpp"

#include <array>
#include <cmath>

#include "vm/abi/codec.hpp"
#include "vm/abi/signature.hpp"

namespace swarm::robots::task_tree {

namespace {

using vm::AbiFunction;
using vm::AbiValue;

ClientFailure abi_fail(std::string message) { return {ClientError::kAbi, std::move(message), 0}; }

/// The function of `signature` (checked by the unit tests; a typo would fail every encode/decode).
const AbiFunction& function(std::string_view signature) {
    // Parsed once per signature; the signatures are string literals of this file.
    static thread_local std::vector<std::pair<std::string, AbiFunction>> cache;
    for (const auto& [s, f] : cache) {
        if (s == signature) return f;
    }
    auto f = vm::parse_function_signature(signature);
    cache.emplace_back(std::string(signature), f ? *f : AbiFunction{});
    return cache.back().second;
}

constexpr std::string_view kSubmitReport = "function submitReport(int256 x, int256 y, uint8 task) returns (uint256)";
constexpr std::string_view kBalanceOf = "function balanceOf(address) view returns (uint256)";
constexpr std::string_view kReportCount = "function reportCount() view returns (uint256)";
constexpr std::string_view kDecimals = "function decimals() view returns (uint8)";
constexpr std::string_view kGetReport =
    "function getReport(uint256 id) view returns (address robot, int256 x, int256 y, uint8 task, uint256 deposit, "
    "int256 reward, uint8 status, uint64 blockNumber)";
constexpr std::string_view kReportsOf = "function reportsOf(address robot) view returns (uint256[] ids)";
constexpr std::string_view kProposals =
    "function proposals() view returns (uint256[] ids, int256[] xs, int256[] ys, uint256[] deposits)";
constexpr std::string_view kConsensusSet =
    "function consensusSet() view returns (uint256[] landmarkIds, int256[] xs, int256[] ys)";

bytes encode(std::string_view signature, std::span<const AbiValue> args) {
    auto r = vm::encode_call(function(signature), args);
    return r ? *r : bytes{};
}

ClientResult<std::vector<AbiValue>> decode(std::string_view signature, bytes_view ret) {
    auto r = vm::decode_return(function(signature), ret);
    if (!r) return fail(abi_fail(std::string(function(signature).name) + ": " + std::string(vm::to_string(r.error()))));
    return std::move(*r);
}

std::optional<uint64_t> to_u64(const uint256& v) noexcept {
    if (v.w[1] != 0 || v.w[2] != 0 || v.w[3] != 0) return std::nullopt;
    return v.w[0];
}

/// The words of a decoded uint256[] / int256[] value.
ClientResult<std::vector<uint256>> words(const AbiValue& v, const char* what) {
    const AbiValue::List* list = v.list();
    if (list == nullptr) return fail(abi_fail(std::string(what) + ": not an array"));
    std::vector<uint256> out;
    out.reserve(list->size());
    for (const AbiValue& e : *list) {
        const uint256* w = e.word();
        if (w == nullptr) return fail(abi_fail(std::string(what) + ": not an integer"));
        out.push_back(*w);
    }
    return out;
}

ClientResult<uint64_t> u64_of(const uint256& v, const char* what) {
    auto r = to_u64(v);
    if (!r) return fail(abi_fail(std::string(what) + ": over 64 bits"));
    return *r;
}

ClientResult<int64_t> i64_of(const uint256& v, const char* what) {
    auto r = int256_to_int64(v);
    if (!r) return fail(abi_fail(std::string(what) + ": outside int64"));
    return *r;
}

}  // namespace

Address default_address() noexcept { return *Address::from_hex("0x0000000000000000000000000000000000005002"); }
Address token_address() noexcept { return *Address::from_hex("0x0000000000000000000000000000000000005001"); }

double int256_to_double(const uint256& v) noexcept {
    const bool negative = (v.w[3] >> 63) != 0;
    const uint256 m = negative ? -v : v;
    double d = 0.0;
    for (int i = 3; i >= 0; --i) d = d * 18446744073709551616.0 + static_cast<double>(m.w[i]);
    return negative ? -d : d;
}

std::optional<int64_t> int256_to_int64(const uint256& v) noexcept {
    const bool negative = (v.w[3] >> 63) != 0;
    const uint64_t fill = negative ? ~0ull : 0ull;
    if (v.w[1] != fill || v.w[2] != fill || v.w[3] != fill) return std::nullopt;
    if (negative != ((v.w[0] >> 63) != 0)) return std::nullopt;
    return static_cast<int64_t>(v.w[0]);
}

Hash address_topic(const Address& a) noexcept {
    Hash h;
    for (size_t i = 0; i < 20; ++i) h.bytes[12 + i] = a.bytes[i];
    return h;
}

bytes encode_submit_report(int64_t x_um, int64_t y_um, uint8_t task) {
    const std::array<AbiValue, 3> args{AbiValue::of_int(x_um), AbiValue::of_int(y_um),
                                       AbiValue::of_uint(uint256{task})};
    return encode(kSubmitReport, args);
}

bytes encode_balance_of(const Address& robot) {
    const std::array<AbiValue, 1> args{AbiValue::of_address(robot)};
    return encode(kBalanceOf, args);
}

bytes encode_report_count() { return encode(kReportCount, {}); }
bytes encode_decimals() { return encode(kDecimals, {}); }

bytes encode_get_report(uint64_t id) {
    const std::array<AbiValue, 1> args{AbiValue::of_uint(uint256{id})};
    return encode(kGetReport, args);
}

bytes encode_reports_of(const Address& robot) {
    const std::array<AbiValue, 1> args{AbiValue::of_address(robot)};
    return encode(kReportsOf, args);
}

bytes encode_proposals() { return encode(kProposals, {}); }
bytes encode_consensus_set() { return encode(kConsensusSet, {}); }

ClientResult<uint256> decode_uint(bytes_view ret) {
    if (ret.size() != 32) return fail(abi_fail("expected one 32-byte word, got " + std::to_string(ret.size()) + " bytes"));
    return load_be(ret);
}

ClientResult<ReportInfo> decode_get_report(bytes_view ret) {
    auto v = decode(kGetReport, ret);
    if (!v) return fail(v.error());
    const auto& f = *v;
    ReportInfo r;
    r.robot = *f[0].address();
    auto x = i64_of(*f[1].word(), "getReport.x");
    auto y = i64_of(*f[2].word(), "getReport.y");
    if (!x) return fail(x.error());
    if (!y) return fail(y.error());
    r.x_um = *x;
    r.y_um = *y;
    r.task = static_cast<uint8_t>(f[3].word()->w[0]);
    r.deposit = *f[4].word();
    r.reward = int256_to_double(*f[5].word());
    r.status = static_cast<uint8_t>(f[6].word()->w[0]);
    r.block_number = f[7].word()->w[0];
    return r;
}

ClientResult<std::vector<uint64_t>> decode_reports_of(bytes_view ret) {
    auto v = decode(kReportsOf, ret);
    if (!v) return fail(v.error());
    auto ws = words((*v)[0], "reportsOf.ids");
    if (!ws) return fail(ws.error());
    std::vector<uint64_t> out;
    for (const uint256& w : *ws) {
        auto id = u64_of(w, "reportsOf.ids");
        if (!id) return fail(id.error());
        out.push_back(*id);
    }
    return out;
}

ClientResult<std::vector<ProposalEntry>> decode_proposals(bytes_view ret) {
    auto v = decode(kProposals, ret);
    if (!v) return fail(v.error());
    auto ids = words((*v)[0], "proposals.ids");
    auto xs = words((*v)[1], "proposals.xs");
    auto ys = words((*v)[2], "proposals.ys");
    auto ds = words((*v)[3], "proposals.deposits");
    if (!ids || !xs || !ys || !ds) return fail(abi_fail("proposals: malformed arrays"));
    if (xs->size() != ids->size() || ys->size() != ids->size() || ds->size() != ids->size()) {
        return fail(abi_fail("proposals: arrays of different lengths"));
    }
    std::vector<ProposalEntry> out;
    for (size_t i = 0; i < ids->size(); ++i) {
        auto id = u64_of((*ids)[i], "proposals.ids");
        auto x = i64_of((*xs)[i], "proposals.xs");
        auto y = i64_of((*ys)[i], "proposals.ys");
        if (!id || !x || !y) return fail(abi_fail("proposals: value out of range"));
        out.push_back({*id, *x, *y, (*ds)[i]});
    }
    return out;
}

ClientResult<std::vector<ConsensusEntry>> decode_consensus_set(bytes_view ret) {
    auto v = decode(kConsensusSet, ret);
    if (!v) return fail(v.error());
    auto ids = words((*v)[0], "consensusSet.landmarkIds");
    auto xs = words((*v)[1], "consensusSet.xs");
    auto ys = words((*v)[2], "consensusSet.ys");
    if (!ids || !xs || !ys) return fail(abi_fail("consensusSet: malformed arrays"));
    if (xs->size() != ids->size() || ys->size() != ids->size()) {
        return fail(abi_fail("consensusSet: arrays of different lengths"));
    }
    std::vector<ConsensusEntry> out;
    for (size_t i = 0; i < ids->size(); ++i) {
        auto id = u64_of((*ids)[i], "consensusSet.landmarkIds");
        auto x = i64_of((*xs)[i], "consensusSet.xs");
        auto y = i64_of((*ys)[i], "consensusSet.ys");
        if (!id || !x || !y) return fail(abi_fail("consensusSet: value out of range"));
        out.push_back({*id, *x, *y});
    }
    return out;
}

Hash reward_topic() { return vm::event_topic("Reward(uint256,address,int256)"); }
Hash landmark_confirmed_topic() { return vm::event_topic("LandmarkConfirmed(uint256,int256,int256)"); }
Hash landmark_removed_topic() { return vm::event_topic("LandmarkRemoved(uint256)"); }

ClientResult<RewardLog> decode_reward(const LogEntry& log) {
    if (log.topics.size() != 3 || log.topics[0] != reward_topic()) return fail(abi_fail("not a Reward log"));
    if (log.data.size() != 32) return fail(abi_fail("Reward: data is not one word"));
    auto id = u64_of(load_be(log.topics[1].view()), "Reward.reportId");
    if (!id) return fail(id.error());
    RewardLog r;
    r.report_id = *id;
    for (size_t i = 0; i < 12; ++i) {
        if (log.topics[2].bytes[i] != 0) return fail(abi_fail("Reward: robot topic is not an address"));
    }
    for (size_t i = 0; i < 20; ++i) r.robot.bytes[i] = log.topics[2].bytes[12 + i];
    r.amount = int256_to_double(load_be(log.data));
    return r;
}

ClientResult<LandmarkConfirmedLog> decode_landmark_confirmed(const LogEntry& log) {
    if (log.topics.size() != 2 || log.topics[0] != landmark_confirmed_topic()) {
        return fail(abi_fail("not a LandmarkConfirmed log"));
    }
    if (log.data.size() != 64) return fail(abi_fail("LandmarkConfirmed: data is not two words"));
    auto id = u64_of(load_be(log.topics[1].view()), "LandmarkConfirmed.landmarkId");
    auto x = i64_of(load_be(bytes_view(log.data).substr(0, 32)), "LandmarkConfirmed.x");
    auto y = i64_of(load_be(bytes_view(log.data).substr(32, 32)), "LandmarkConfirmed.y");
    if (!id) return fail(id.error());
    if (!x) return fail(x.error());
    if (!y) return fail(y.error());
    return LandmarkConfirmedLog{*id, *x, *y};
}

}  // namespace swarm::robots::task_tree
