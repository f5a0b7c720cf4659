#include "robots/client/chain_client.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "chain/types/transaction.hpp"

namespace swarm::robots {

namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
/// eth_getLogs ranges are read in chunks below the node's default cap (chain/rpc: 10,000 blocks).
constexpr uint64_t kLogChunkBlocks = 2000;
/// ReportOutcome::report_id when the contract's id could not be read (the views are missing).
constexpr uint64_t kUnknownReportId = std::numeric_limits<uint64_t>::max();

bool contains(const std::string& haystack, std::string_view needle) {
    return haystack.find(needle) != std::string::npos;
}

std::optional<Task> task_of_wire(uint8_t t) {
    if (t == static_cast<uint8_t>(Task::kLandmark)) return Task::kLandmark;
    if (t == static_cast<uint8_t>(Task::kFreeSpace)) return Task::kFreeSpace;
    return std::nullopt;
}


}  // namespace

ChainClient::ChainClient(RpcTransport& transport, const PrivateKey& key, ChainClientConfig config)
    : node_(transport), key_(key), address_(key.address()), config_(std::move(config)), balance_(kNan) {}

ClientResult<void> ChainClient::connect() {
    auto id = node_.chain_id();
    if (!id) return fail(id.error());
    if (config_.chain_id != 0 && *id != config_.chain_id) {
        return fail(ClientFailure{ClientError::kBadResponse,
                                  "the node serves chain " + std::to_string(*id) + ", expected " +
                                      std::to_string(config_.chain_id),
                                  0});
    }
    auto nonce = node_.transaction_count(address_, "pending");
    if (!nonce) return fail(nonce.error());
    if (config_.token_unit > 0.0) {
        token_unit_ = config_.token_unit;
    } else {
        token_unit_ = 1e18;
        if (auto d = node_.call(config_.token, task_tree::encode_decimals()); d) {
            if (auto v = task_tree::decode_uint(*d); v && v->w[0] <= 36 && !v->w[1] && !v->w[2] && !v->w[3]) {
                token_unit_ = std::pow(10.0, static_cast<double>(v->w[0]));
            }
        }
    }
    chain_id_ = *id;
    // Our own reports still waiting keep their nonces; a higher count means the key was used elsewhere too.
    next_nonce_ = std::max(next_nonce_, *nonce);
    connected_ = true;
    reachable_ = true;
    return {};
}

ClientResult<Hash> ChainClient::sign(Tracked& t) const {
    chain::Transaction tx;
    tx.type = config_.eip1559 ? chain::TxType::kDynamicFee : chain::TxType::kLegacy;
    tx.chain_id = chain_id_;
    tx.nonce = t.nonce;
    tx.max_fee_per_gas = config_.max_fee_per_gas;
    tx.max_priority_fee_per_gas = config_.eip1559 ? config_.max_priority_fee_per_gas : config_.max_fee_per_gas;
    tx.gas_limit = config_.gas_limit;
    tx.to = config_.task_tree;
    tx.data = task_tree::encode_submit_report(t.request.x_um, t.request.y_um, static_cast<uint8_t>(t.request.task));
    if (auto r = chain::sign_transaction(tx, key_); !r) {
        return fail(ClientFailure{ClientError::kSigning, std::string(to_string(r.error())), 0});
    }
    t.raw = chain::encode_transaction(tx);
    t.tx_hash = chain::transaction_hash(tx);
    return t.tx_hash;
}

ClientResult<Hash> ChainClient::submit(const ReportRequest& request) {
    if (!connected_) {
        return fail(ClientFailure{ClientError::kUnreachable, "not connected to the node yet (chain id unknown)", 0});
    }
    Tracked t;
    t.request = request;
    t.nonce = next_nonce_;
    auto h = sign(t);
    if (!h) return fail(h.error());
    ++next_nonce_;
    ++stats_.transactions_signed;
    tracked_.push_back(std::move(t));
    ChainUpdate ignored;
    if (reachable_) send(tracked_.back(), ignored);
    return *h;
}

bool ChainClient::note_failure(const ClientFailure& f, ChainUpdate& up) {
    if (f.code == ClientError::kUnreachable) {
        reachable_ = false;
        return true;
    }
    // The same answer every poll (a view the contract lacks, say) is told once, then every 100th time.
    std::string text = to_string(f);
    if (text != last_note_ || ++note_repeats_ % 100 == 0) up.notes.push_back(text);
    if (text != last_note_) note_repeats_ = 0;
    last_note_ = std::move(text);
    return false;
}

void ChainClient::send(Tracked& t, ChainUpdate& up) {
    ++stats_.sends;
    auto r = node_.send_raw_transaction(t.raw);
    if (r) {
        t.state = TxState::kSent;
        t.polls_without_receipt = 0;
        return;
    }
    const ClientFailure& f = r.error();
    if (f.code == ClientError::kUnreachable) {
        reachable_ = false;
        return;
    }
    if (contains(f.message, "already known")) {
        t.state = TxState::kSent;
        return;
    }
    if (contains(f.message, "nonce too low")) {
        // Either this very transaction is already in the chain (a re-send after inclusion), or the nonce was
        // consumed by another transaction of this key; the receipt tells which.
        auto receipt = node_.transaction_receipt(t.tx_hash);
        if (receipt && *receipt) {
            t.state = TxState::kSent;
            return;
        }
        if (!receipt && receipt.error().code == ClientError::kUnreachable) {
            reachable_ = false;
            return;
        }
        if (auto n = node_.transaction_count(address_, "pending"); n) next_nonce_ = std::max(next_nonce_, *n);
    } else if (t.nonce + 1 == next_nonce_) {
        // Rejected for good and nothing signed after it: the nonce is still free for the next report.
        next_nonce_ = t.nonce;
    }
    up.notes.push_back("report " + std::to_string(t.request.request_id) + " (tx " + t.tx_hash.hex() +
                       ") rejected by the node: " + f.message);
    t.state = TxState::kDropped;
}

std::optional<uint64_t> ChainClient::resolve_report_id(const Tracked& t) {
    auto ids_ret = node_.call(config_.task_tree, task_tree::encode_reports_of(address_));
    if (!ids_ret) {
        if (ids_ret.error().code == ClientError::kUnreachable) return std::nullopt;
        return kUnknownReportId;
    }
    auto ids = task_tree::decode_reports_of(*ids_ret);
    if (!ids) return kUnknownReportId;
    // Newest first: the report was just included.
    for (auto it = ids->rbegin(); it != ids->rend(); ++it) {
        if (claimed_ids_.contains(*it)) continue;
        auto ret = node_.call(config_.task_tree, task_tree::encode_get_report(*it));
        if (!ret) {
            if (ret.error().code == ClientError::kUnreachable) return std::nullopt;
            continue;
        }
        auto info = task_tree::decode_get_report(*ret);
        if (!info) continue;
        if (info->robot == address_ && info->x_um == t.request.x_um && info->y_um == t.request.y_um &&
            info->task == static_cast<uint8_t>(t.request.task) && info->block_number == t.block_number) {
            return *it;
        }
    }
    return kUnknownReportId;
}

void ChainClient::follow_reports(ChainUpdate& up) {
    for (Tracked& t : tracked_) {
        if (!reachable_) return;
        if (t.state == TxState::kDropped && !t.outcome_delivered) {
            // Rejected when submit() sent it.
            up.outcomes.push_back({t.request.request_id, ReportStatus::kDropped, 0});
            t.outcome_delivered = true;
            ++stats_.dropped;
        }
        if (t.state == TxState::kDropped || t.state == TxState::kIncluded) continue;
        if (t.state == TxState::kUnsent) {
            send(t, up);
            if (t.state == TxState::kDropped && !t.outcome_delivered) {
                up.outcomes.push_back({t.request.request_id, ReportStatus::kDropped, 0});
                t.outcome_delivered = true;
                ++stats_.dropped;
            }
            continue;
        }
        auto receipt = node_.transaction_receipt(t.tx_hash);
        if (!receipt) {
            (void)note_failure(receipt.error(), up);
            continue;
        }
        if (!*receipt) {
            if (++t.polls_without_receipt % std::max<uint32_t>(1, config_.resend_every_polls) != 0) continue;
            // The node may have lost it (restart, reorg): if its nonce is still free, send the same bytes again.
            auto latest = node_.transaction_count(address_, "latest");
            if (!latest) {
                (void)note_failure(latest.error(), up);
                continue;
            }
            if (*latest > t.nonce) {
                auto again = node_.transaction_receipt(t.tx_hash);
                if (again && !*again) {
                    t.state = TxState::kDropped;
                    up.notes.push_back("report " + std::to_string(t.request.request_id) +
                                       ": nonce consumed by another transaction");
                    if (!t.outcome_delivered) {
                        up.outcomes.push_back({t.request.request_id, ReportStatus::kDropped, 0});
                        t.outcome_delivered = true;
                        ++stats_.dropped;
                    }
                }
                continue;
            }
            ++stats_.resends;
            send(t, up);
            continue;
        }
        const ReceiptInfo& rc = **receipt;
        t.block_number = rc.block_number;
        t.block_hash = rc.block_hash;
        if (!rc.success) {
            t.state = TxState::kDropped;
            up.notes.push_back("report " + std::to_string(t.request.request_id) + " reverted in block " +
                               std::to_string(rc.block_number));
            if (!t.outcome_delivered) {
                up.outcomes.push_back({t.request.request_id, ReportStatus::kDropped, 0});
                t.outcome_delivered = true;
                ++stats_.dropped;
            }
            continue;
        }
        auto id = resolve_report_id(t);
        if (!id) {
            reachable_ = false;
            return;
        }
        t.state = TxState::kIncluded;
        t.report_id = *id;
        if (*id != kUnknownReportId) {
            claimed_ids_[*id] = true;
            report_tasks_[*id] = t.request.chosen_task;
        }
        if (!t.outcome_delivered) {
            up.outcomes.push_back({t.request.request_id, ReportStatus::kIncluded, *id});
            t.outcome_delivered = true;
            ++stats_.included;
        }
    }
    // Forget reports that are settled beyond the reorg horizon.
    while (!tracked_.empty()) {
        const Tracked& f = tracked_.front();
        const bool settled = f.outcome_delivered &&
                             (f.state == TxState::kDropped ||
                              (f.state == TxState::kIncluded && f.block_number + config_.max_reorg_depth < scanned_to_));
        if (!settled) break;
        tracked_.pop_front();
    }
}

std::optional<Task> ChainClient::chosen_task_of(uint64_t report_id) {
    if (auto it = report_tasks_.find(report_id); it != report_tasks_.end()) return it->second;
    auto ret = node_.call(config_.task_tree, task_tree::encode_get_report(report_id));
    if (!ret) {
        if (ret.error().code == ClientError::kUnreachable) return std::nullopt;
        report_tasks_[report_id] = std::nullopt;
        return std::nullopt;
    }
    std::optional<Task> task;
    if (auto info = task_tree::decode_get_report(*ret); info && info->robot == address_) {
        task = task_of_wire(info->task);
        if (task && config_.misreport) task = other(*task);
    }
    report_tasks_[report_id] = task;
    return task;
}

uint8_t ChainClient::report_status_of(uint64_t report_id) {
    auto ret = node_.call(config_.task_tree, task_tree::encode_get_report(report_id));
    if (!ret) {
        if (ret.error().code == ClientError::kUnreachable) reachable_ = false;
        return 0;
    }
    auto info = task_tree::decode_get_report(*ret);
    return info ? info->status : 0;
}

void ChainClient::rollback(uint64_t fork, ChainUpdate& up) {
    ++stats_.reorgs;
    up.reorg = true;
    up.fork_block = fork;
    known_blocks_.erase(known_blocks_.upper_bound(fork), known_blocks_.end());
    const size_t before = rewards_.size();
    std::erase_if(rewards_, [&](const CanonicalReward& r) { return r.block_number > fork; });
    if (rewards_.size() != before) up.rewards_rewritten = true;
    // Report ids may now belong to other reports: re-read them.
    report_tasks_.clear();
    claimed_ids_.clear();
    for (Tracked& t : tracked_) {
        if (t.state == TxState::kIncluded && t.block_number > fork) {
            t.state = TxState::kSent;
            t.polls_without_receipt = 0;
            t.report_id.reset();
        } else if (t.state == TxState::kIncluded && t.report_id && *t.report_id != kUnknownReportId) {
            claimed_ids_[*t.report_id] = true;
            report_tasks_[*t.report_id] = t.request.chosen_task;
        }
    }
    up.notes.push_back("reorg: blocks after " + std::to_string(fork) + " replaced; " +
                       std::to_string(before - rewards_.size()) + " reward(s) re-read");
    scanned_to_ = fork;
}

void ChainClient::scan_logs(uint64_t from, uint64_t to, ChainUpdate& up) {
    std::vector<CanonicalReward> found;
    std::vector<Point2> confirmed;
    std::map<uint64_t, Hash> hashes;
    for (uint64_t lo = from; lo <= to; lo += kLogChunkBlocks) {
        const uint64_t hi = std::min(to, lo + kLogChunkBlocks - 1);
        LogFilter rf{lo, hi, config_.task_tree,
                     {task_tree::reward_topic(), std::nullopt, task_tree::address_topic(address_)}};
        auto logs = node_.get_logs(rf);
        if (!logs) {
            (void)note_failure(logs.error(), up);
            return;
        }
        for (const LogEntry& l : *logs) {
            if (l.removed) continue;
            auto r = task_tree::decode_reward(l);
            if (!r || r->robot != address_) continue;
            hashes[l.block_number] = l.block_hash;
            found.push_back({l.block_number, l.block_hash, l.log_index, r->report_id, tokens(r->amount), std::nullopt});
        }
        LogFilter cf{lo, hi, config_.task_tree, {task_tree::landmark_confirmed_topic()}};
        auto clogs = node_.get_logs(cf);
        if (!clogs) {
            (void)note_failure(clogs.error(), up);
            return;
        }
        for (const LogEntry& l : *clogs) {
            if (l.removed) continue;
            if (auto c = task_tree::decode_landmark_confirmed(l)) {
                hashes[l.block_number] = l.block_hash;
                confirmed.push_back({static_cast<double>(c->x_um) * 1e-6, static_cast<double>(c->y_um) * 1e-6});
            }
        }
    }
    std::map<uint64_t, uint8_t> statuses;
    for (CanonicalReward& r : found) {
        r.chosen_task = chosen_task_of(r.report_id);
        auto st = statuses.find(r.report_id);
        if (st == statuses.end()) st = statuses.emplace(r.report_id, report_status_of(r.report_id)).first;
        r.report_status = st->second;
        rewards_.push_back(r);
        up.new_rewards.push_back(r);
    }
    for (const auto& [n, h] : hashes) known_blocks_[n] = h;
    up.landmarks_confirmed += static_cast<uint32_t>(confirmed.size());
    up.new_grf_points.insert(up.new_grf_points.end(), confirmed.begin(), confirmed.end());
    scanned_to_ = to;
    scanned_any_ = true;
}

bool ChainClient::has_local_work() const noexcept {
    for (const Tracked& t : tracked_) {
        if (t.state == TxState::kUnsent || (t.state == TxState::kDropped && !t.outcome_delivered)) return true;
    }
    return false;
}

bool ChainClient::follow_head(ChainUpdate& up, std::optional<BlockInfo> latest) {
    if (!latest) {
        auto read = node_.latest_block();
        if (!read) {
            (void)note_failure(read.error(), up);
            return false;
        }
        latest = std::move(*read);
    }
    if (scanned_any_) {
        // The fork point: the highest block read before that is still canonical.
        const uint64_t top = std::min(latest->number, scanned_to_);
        std::optional<uint64_t> fork;
        bool any_checked = false;
        for (auto it = known_blocks_.upper_bound(top); it != known_blocks_.begin();) {
            --it;
            any_checked = true;
            Hash canonical;
            if (it->first == latest->number) {
                canonical = latest->hash;
            } else {
                auto b = node_.block_by_number(it->first);
                if (!b) {
                    (void)note_failure(b.error(), up);
                    return false;
                }
                if (!*b) continue;
                canonical = (*b)->hash;
            }
            if (canonical == it->second) {
                fork = it->first;
                break;
            }
        }
        if (!fork) {
            // Nothing read is canonical any more (or nothing recorded at or below the head): re-read it all.
            fork = any_checked || scanned_to_ > latest->number ? std::optional<uint64_t>(0) : scanned_to_;
            if (*fork == 0 && scanned_to_ > 0) {
                rollback(0, up);
                scanned_any_ = false;
            }
        } else if (*fork < scanned_to_) {
            rollback(*fork, up);
        }
    }
    const uint64_t from = scanned_any_ ? scanned_to_ + 1 : 0;
    if (from <= latest->number) scan_logs(from, latest->number, up);
    if (!reachable_) return false;
    if (scanned_to_ == latest->number) known_blocks_[latest->number] = latest->hash;
    while (known_blocks_.size() > config_.max_reorg_depth) known_blocks_.erase(known_blocks_.begin());
    return true;
}

void ChainClient::read_views(ChainUpdate& up) {
    if (auto b = node_.call(config_.task_tree, task_tree::encode_balance_of(address_)); b) {
        if (auto v = task_tree::decode_uint(*b)) balance_ = tokens(task_tree::int256_to_double(*v));
    } else if (note_failure(b.error(), up)) {
        return;
    }
    if (auto p = node_.call(config_.task_tree, task_tree::encode_proposals()); p) {
        if (auto v = task_tree::decode_proposals(*p)) {
            proposals_.clear();
            for (const auto& e : *v) {
                proposals_.push_back({e.id, {static_cast<double>(e.x_um) * 1e-6, static_cast<double>(e.y_um) * 1e-6},
                                      true});
            }
        }
    } else if (note_failure(p.error(), up)) {
        return;
    }
    if (auto c = node_.call(config_.task_tree, task_tree::encode_consensus_set()); c) {
        if (auto v = task_tree::decode_consensus_set(*c)) {
            consensus_.clear();
            for (const auto& e : *v) {
                consensus_.push_back({static_cast<double>(e.x_um) * 1e-6, static_cast<double>(e.y_um) * 1e-6});
            }
        }
    } else if (note_failure(c.error(), up)) {
        return;
    }
    // New free-space reports of every robot grow the navigation GRF (paper V-A, eq. (7)).
    auto count_ret = node_.call(config_.task_tree, task_tree::encode_report_count());
    if (!count_ret) {
        (void)note_failure(count_ret.error(), up);
        return;
    }
    auto count = task_tree::decode_uint(*count_ret);
    if (!count || count->w[1] || count->w[2] || count->w[3]) return;
    const uint64_t n = count->w[0];
    if (reports_read_ > n) reports_read_ = n;
    const uint64_t end = std::min<uint64_t>(n, reports_read_ + config_.max_reports_per_poll);
    views_caught_up_ = false;
    if (!report_id_base_ && reports_read_ < end) {
        // Whether the contract numbers reports from 0 or from 1: id 0 reads back as a real report or not.
        auto ret = node_.call(config_.task_tree, task_tree::encode_get_report(0));
        if (!ret && note_failure(ret.error(), up)) return;
        auto info = ret ? task_tree::decode_get_report(*ret) : ClientResult<task_tree::ReportInfo>{};
        report_id_base_ = (ret && info && info->robot != Address{}) ? 0 : 1;
    }
    for (uint64_t i = reports_read_; i < end; ++i) {
        auto ret = node_.call(config_.task_tree, task_tree::encode_get_report(i + *report_id_base_));
        if (!ret) {
            if (note_failure(ret.error(), up)) return;
            reports_read_ = i + 1;
            continue;
        }
        if (auto info = task_tree::decode_get_report(*ret);
            info && info->task == static_cast<uint8_t>(Task::kFreeSpace)) {
            up.new_grf_points.push_back(
                {static_cast<double>(info->x_um) * 1e-6, static_cast<double>(info->y_um) * 1e-6});
        }
        reports_read_ = i + 1;
    }
    views_caught_up_ = reports_read_ == n;
}

void ChainClient::refresh_statuses(ChainUpdate& up) {
    std::map<uint64_t, uint8_t> now;
    for (const CanonicalReward& r : rewards_) {
        if (r.report_status >= 2 || now.contains(r.report_id)) continue;
        const uint8_t st = report_status_of(r.report_id);
        if (!reachable_) return;
        now[r.report_id] = st;
    }
    for (CanonicalReward& r : rewards_) {
        auto it = now.find(r.report_id);
        if (it != now.end() && it->second != r.report_status && it->second != 0) {
            r.report_status = it->second;
            up.statuses_changed = true;
        }
    }
}

ChainUpdate ChainClient::poll() {
    ChainUpdate up;
    if (!connected_) {
        if (auto r = connect(); !r) {
            if (r.error().code != ClientError::kUnreachable) up.notes.push_back(to_string(r.error()));
            ++stats_.unreachable_polls;
            return up;
        }
        up.reconnected = true;
    }
    const bool was_reachable = reachable_;
    reachable_ = true;
    std::optional<BlockInfo> latest;
    if (was_reachable && polled_head_ && views_caught_up_ && !has_local_work()) {
        auto read = node_.latest_block();
        if (read && read->hash == *polled_head_) {
            up.reachable = true;
            return up;
        }
        if (!read) {
            (void)note_failure(read.error(), up);
            reachable_ = false;
            ++stats_.unreachable_polls;
            return up;
        }
        latest = std::move(*read);
    }
    polled_head_.reset();
    if (!follow_head(up, std::move(latest))) {
        reachable_ = false;
        ++stats_.unreachable_polls;
        return up;
    }
    if (!was_reachable) {
        up.reconnected = true;
        // The node may have restarted with an empty pool: offer every waiting report again, in nonce order,
        // as the same signed bytes (same hash, same nonce).
        if (auto n = node_.transaction_count(address_, "latest"); n) {
            uint64_t highest_ours = 0;
            bool any = false;
            for (const Tracked& t : tracked_) {
                if (t.state != TxState::kDropped) {
                    highest_ours = std::max(highest_ours, t.nonce + 1);
                    any = true;
                }
            }
            if (!any || *n > highest_ours) next_nonce_ = std::max(next_nonce_, *n);
        }
        for (Tracked& t : tracked_) {
            if (t.state == TxState::kSent) t.state = TxState::kUnsent;
        }
        up.notes.push_back("node reachable again at block " + std::to_string(scanned_to_));
    }
    follow_reports(up);
    if (reachable_ && config_.read_views) read_views(up);
    if (!config_.read_views) views_caught_up_ = true;
    if (reachable_ && ++polls_ % std::max<uint32_t>(1, config_.status_every_polls) == 0) refresh_statuses(up);
    up.reachable = reachable_;
    if (!reachable_) ++stats_.unreachable_polls;
    if (reachable_ && scanned_any_) {
        auto it = known_blocks_.find(scanned_to_);
        if (it != known_blocks_.end()) polled_head_ = it->second;
    }
    return up;
}

size_t ChainClient::pending_reports() const noexcept {
    size_t n = 0;
    for (const Tracked& t : tracked_) {
        if (!t.outcome_delivered || t.state == TxState::kUnsent || t.state == TxState::kSent) ++n;
    }
    return n;
}

}  // namespace swarm::robots
