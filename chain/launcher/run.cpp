#include "chain/launcher/run.hpp"

#include <unistd.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>
#include <vector>

#include "chain/launcher/genesis_writer.hpp"
#include "chain/launcher/nodes.hpp"
#include "chain/launcher/process.hpp"
#include "chain/launcher/rpc_client.hpp"
#include "chain/natives/natives.hpp"
#include "simulator/protocol/client.hpp"
#include "simulator/scenario/scenario.hpp"
#include "vm/crypto/keccak.hpp"

namespace swarm::chain::launcher {

namespace {

namespace fs = std::filesystem;
namespace proto = sim::protocol;
using nlohmann::json;
using Clock = std::chrono::steady_clock;

/// One true landmark as the simulator placed it.
struct TrueLandmark {
    uint32_t id = 0;
    uint32_t index = 0;
    double x_m = 0;
    double y_m = 0;
    uint64_t placed_tick = 0;
    bool confirmed = false;
};

/// One LandmarkConfirmed event of the task tree, matched to the nearest true landmark.
struct Confirmation {
    uint64_t chain_landmark_id = 0;
    uint64_t block_number = 0;
    double x_m = 0;
    double y_m = 0;
    std::optional<uint32_t> true_id;
    double error_m = -1;
    uint64_t sent_tick = 0;
};

/// "127.0.0.1:4000" -> ("127.0.0.1", 4000).
std::optional<std::pair<std::string, uint16_t>> split_host_port(const std::string& s) {
    const auto colon = s.rfind(':');
    if (colon == std::string::npos) return std::nullopt;
    unsigned port = 0;
    const auto [end, ec] = std::from_chars(s.data() + colon + 1, s.data() + s.size(), port);
    if (ec != std::errc{} || end != s.data() + s.size() || port == 0 || port > 65535) return std::nullopt;
    return std::make_pair(s.substr(0, colon), static_cast<uint16_t>(port));
}

/// A token amount in whole tokens with two decimals (18-decimal token), for the progress line.
std::string tokens(const uint256& base_units) {
    const uint256 cents = base_units / uint256{10'000'000'000'000'000u};
    const std::string s = to_string(cents);
    if (s.size() <= 2) return "0." + std::string(2 - s.size(), '0') + s;
    return s.substr(0, s.size() - 2) + "." + s.substr(s.size() - 2);
}

/// int256 word (two's complement) -> micrometres as int64 (positions are far below 2^63).
int64_t word_to_int64(bytes_view w) {
    uint64_t low = 0;
    for (size_t i = 24; i < 32; ++i) low = (low << 8) | w[i];
    return static_cast<int64_t>(low);
}

/// balanceOf(address) calldata.
bytes balance_of_call(const Address& a) {
    bytes data = *from_hex("70a08231");
    data.append(12, 0);
    data.append(a.view());
    return data;
}

class Runner {
  public:
    explicit Runner(RunOptions o) : o_(std::move(o)) {}

    int run() {
        if (int rc = prepare(); rc != 0) return rc;
        int rc = launch();
        if (rc == 0 && !failure_.empty()) rc = 1;
        rc = std::max(rc, shutdown());
        write_outputs();
        if (!failure_.empty()) std::cerr << "error: " << failure_ << "\n";
        return rc;
    }

  private:
    // ---- set-up -----------------------------------------------------------------------------------------

    int prepare() {
        auto s = sim::load_scenario(o_.scenario_path);
        if (!s) {
            std::cerr << "error: " << s.error().message << "\n";
            return 2;
        }
        scenario_ = std::move(*s);
        if (o_.seed) scenario_.seed = *o_.seed;
        if (o_.duration_ticks) scenario_.time.duration_ticks = *o_.duration_ticks;
        if (!o_.mode.empty())
            scenario_.clock.mode = o_.mode == "realtime" ? sim::ClockMode::kRealtime : sim::ClockMode::kLockstep;
        lockstep_ = scenario_.clock.mode == sim::ClockMode::kLockstep;
        robots_ = scenario_.robot_count();
        chain_ = scenario_.chain.enabled;

        auto bin = [&](const std::string& given, const std::string& name,
                       const std::vector<std::string>& rel) -> std::optional<std::string> {
            auto b = find_binary(given, name, rel);
            if (!b) {
                std::cerr << "error: " << b.error().message << "\n";
                return std::nullopt;
            }
            return *b;
        };
        auto sim_bin = bin(o_.sim_bin, "sim", {"swarm-sim", "../../simulator/sim/swarm-sim"});
        if (!sim_bin) return 1;
        sim_bin_ = *sim_bin;
        if (chain_) {
            auto node_bin = bin(o_.node_bin, "node", {"swarm-node", "../node/swarm-node"});
            if (!node_bin) return 1;
            node_bin_ = *node_bin;
        }
        {
            auto robot_bin = bin(o_.robot_bin, "robot", {"swarm-robot", "../../robots/controller/swarm-robot"});
            if (!robot_bin) return 1;
            robot_bin_ = *robot_bin;
        }

        dir_ = o_.out.empty() ? "runs/" + scenario_.name + "-seed" + std::to_string(scenario_.seed) : o_.out;
        std::error_code ec;
        fs::create_directories(dir_, ec);
        if (ec) {
            std::cerr << "error: --out: cannot create " << dir_ << ": " << ec.message() << "\n";
            return 1;
        }
        dir_ = fs::absolute(dir_).string();
        scenario_path_ = fs::absolute(o_.scenario_path).string();

        if (chain_) {
            GenesisOptions g;
            g.scenario_path = scenario_path_;
            g.seed = scenario_.seed;
            auto plan = make_genesis(g);
            if (!plan) {
                std::cerr << "error: " << plan.error().message << "\n";
                return 2;
            }
            if (auto w = write_genesis(*plan, dir_); !w) {
                std::cerr << "error: " << w.error().message << "\n";
                return 1;
            }
            auto abi = write_abi_files(dir_);
            if (!abi) {
                std::cerr << "error: " << abi.error().message << "\n";
                return 1;
            }
            abi_ = *abi;
            plan_ = std::move(*plan);
            auto h = genesis_hash(plan_.genesis);
            if (h) genesis_hash_ = to_hex_0x(h->view());
        } else if (auto w = write_robot_keys(robot_keys(scenario_.seed, robots_), dir_); !w) {
            // Without the chain the robots still sign their Hello to the simulator with these keys.
            std::cerr << "error: " << w.error().message << "\n";
            return 1;
        }
        // The control secret: swarm-sim reads it from a 0600 file, removed once it listens; the launcher keeps it
        // in memory for its own control connection. Never on a command line (world-readable in /proc).
        auto secret = proto::generate_secret();
        if (!secret) {
            std::cerr << "error: control secret: " << secret.error().message << "\n";
            return 1;
        }
        control_secret_ = *secret;
        return 0;
    }

    std::string path(const std::string& name) const { return (fs::path(dir_) / name).string(); }

    int launch() {
        if (int rc = start_sim(); rc != 0) return rc;
        if (chain_)
            if (int rc = start_nodes(); rc != 0) return rc;
        if (int rc = connect_control(); rc != 0) return rc;
        if (int rc = start_robots(); rc != 0) return rc;
        return supervise();
    }

    int start_sim() {
        const std::string secret_path = path("control.secret");
        std::error_code ec;
        fs::remove(secret_path, ec);  // a previous run's, if it died before removing it
        if (auto w = proto::write_secret_file(secret_path, control_secret_); !w) return fail_with(w.error().message);
        std::vector<std::string> argv{sim_bin_, "--scenario", scenario_path_, "--seed", std::to_string(scenario_.seed),
                                      "--port", "0", "--mode", lockstep_ ? "lockstep" : "realtime",
                                      "--truth-out", path("truth.csv"),
                                      "--duration-ticks", std::to_string(scenario_.time.duration_ticks),
                                      "--robot-addresses", robot_addresses_path(dir_),
                                      "--control-secret-file", secret_path};
        // Lockstep: every node is a clock client and the launcher a barrier control client (it sends the chain's
        // confirmations before each seal phase ends, so they land at a deterministic tick).
        const uint32_t barrier = lockstep_ ? (chain_ ? robots_ : 0) + 1 : 0;
        argv.insert(argv.end(), {"--clock-clients", std::to_string(barrier)});
        auto p = Process::start("swarm-sim", argv, path("sim.log"));
        if (!p) {
            fs::remove(secret_path, ec);
            return fail_with(p.error().message);
        }
        sim_ = std::make_unique<Process>(std::move(*p));
        // swarm-sim has read the secret once it listens (or it has exited): the file goes either way.
        struct RemoveSecret {
            std::string path;
            ~RemoveSecret() {
                std::error_code e;
                fs::remove(path, e);
            }
        } remove_secret{secret_path};
        size_t offset = 0;
        const auto deadline = Clock::now() + std::chrono::seconds(20);
        while (sim_port_ == 0) {
            for (const auto& line : read_new_lines(sim_->log_path(), offset)) {
                // As for the nodes' port lines, the announcement may follow a partial stderr line.
                const auto at = line.rfind("listening ");
                if (at == std::string::npos) continue;
                if (auto hp = split_host_port(line.substr(at + 10))) {
                    sim_host_ = hp->first;
                    sim_port_ = hp->second;
                }
            }
            if (sim_port_ != 0) break;
            if (auto st = sim_->poll()) return fail_with(death_notice(*sim_, *st) + "\n  (exited before listening)");
            if (stop_requested()) return fail_with("stopped by a signal while swarm-sim was starting");
            if (Clock::now() > deadline) return fail_with("swarm-sim printed no 'listening' line within 20 s (log " +
                                                          sim_->log_path() + ")");
            std::this_thread::sleep_for(std::chrono::milliseconds(10));
        }
        sim_address_ = sim_host_ + ":" + std::to_string(sim_port_);
        return 0;
    }

    int start_nodes() {
        for (uint32_t i = 0; i < robots_; ++i) {
            NodeLaunch l;
            l.index = i;
            l.node_bin = node_bin_;
            l.datadir = path("node-" + std::to_string(i) + "/data");
            l.genesis_path = path("genesis.json");
            l.key_path = key_file_path(dir_, i);
            l.log_path = path("node-" + std::to_string(i) + ".log");
            for (size_t t : dial_targets(nodes_.size())) l.peers.push_back(nodes_[t].p2p_address());
            // A present in-turn signer's block must reach every node before the first out-of-turn signer takes
            // over (after slot_timeout / (N + 1), chain/node): at least a second per step, however many nodes
            // share the machine's cores.
            const uint64_t slot_timeout_ms = std::max<uint64_t>(10'000, 1'000 * (uint64_t{robots_} + 1));
            if (lockstep_)
                l.extra_args = {"--clock", "external", "--sim", sim_address_, "--slot-timeout-ms",
                                std::to_string(slot_timeout_ms)};
            auto node = start_node(l);
            if (!node) return fail_with(node.error().message);
            nodes_.push_back(std::move(*node));
        }
        rpc_ = std::make_unique<RpcClient>("127.0.0.1", nodes_[0].rpc_port, 5000);
        return 0;
    }

    int connect_control() {
        auto joined =
            proto::Client::join(sim_host_, sim_port_, proto::Role::kControl, 0,
                                lockstep_ ? proto::kHelloFlagSlotBarrier : 0, control_secret_, std::chrono::seconds(5));
        if (!joined) {
            const auto& e = joined.error();
            if (e.code == proto::ProtocolError::kConnectFailed)
                return fail_with("cannot connect to swarm-sim at " + sim_address_ + ": " +
                                 std::string(proto::to_string(e.code)));
            return fail_with("swarm-sim refused the control client: " + std::string(proto::to_string(e.code)) + " " +
                             e.text);
        }
        control_ = std::make_unique<proto::Client>(std::move(joined->client));
        welcome_ = joined->welcome;
        if (auto s = control_->send(proto::Message{proto::QueryLandmarks{}}); !s)
            return fail_with("swarm-sim control connection: " + std::string(proto::to_string(s.error())));
        return 0;
    }

    int start_robots() {
        for (uint32_t i = 0; i < robots_; ++i) {
            const std::string out = path("robot-" + std::to_string(i));
            std::error_code ec;
            fs::create_directories(out, ec);
            std::vector<std::string> argv{robot_bin_, "--sim", sim_address_, "--id", std::to_string(i),
                                          "--scenario", scenario_path_, "--seed", std::to_string(scenario_.seed),
                                          "--out", out, "--key", key_file_path(dir_, i)};
            if (chain_) {
                argv.insert(argv.end(),
                            {"--rpc", nodes_[i].rpc_url(), "--task-tree", natives::task_tree_address().hex()});
            }
            auto p = Process::start("robot " + std::to_string(i), argv, path("robot-" + std::to_string(i) + ".log"));
            if (!p) return fail_with(p.error().message);
            robots_procs_.push_back(std::move(*p));
        }
        return 0;
    }

    // ---- the run ------------------------------------------------------------------------------------------

    int supervise() {
        started_ = Clock::now();
        open_csvs();
        auto next_sample = Clock::now();
        while (!ended_) {
            if (stop_requested() && !stopped_by_signal_) {
                // Ask the simulator to end the run, then wait a little for its RunEnded (final tick, ground truth).
                stopped_by_signal_ = true;
                (void)control_->send(proto::Message{proto::Stop{}});
                stop_deadline_ = Clock::now() + std::chrono::seconds(3);
            }
            if (stopped_by_signal_ && Clock::now() > stop_deadline_) break;
            // Drain the control connection (events, slot rounds).
            for (int n = 0; n < 64 && !ended_; ++n) {
                auto m = control_->receive(n == 0 ? 50 : 0);
                if (!m) {
                    if (m.error() == proto::ProtocolError::kTimeout) break;
                    if (m.error() == proto::ProtocolError::kConnectionClosed) {
                        ended_ = true;
                        if (end_reason_.empty()) end_reason_ = "connection closed";
                        break;
                    }
                    return fail_with("swarm-sim control connection: " + std::string(proto::to_string(m.error())));
                }
                handle(*m);
                if (!failure_.empty()) return 1;
            }
            if (ended_) break;
            if (!stopped_by_signal_)
                if (auto dead = check_processes(); !dead.empty()) return fail_with(dead);
            if (Clock::now() >= next_sample) {
                if (!lockstep_) process_confirmations(std::nullopt);
                sample();
                (void)control_->send(proto::Message{proto::QueryLandmarks{}});
                next_sample = Clock::now() + std::chrono::seconds(1);
            }
        }
        ended_at_ = Clock::now();
        if (chain_ && !lockstep_) process_confirmations(std::nullopt);
        sample();
        if (!o_.quiet) std::cerr << "\n";
        return 0;
    }

    void handle(const proto::Message& m) {
        if (const auto* e = std::get_if<proto::LandmarkEvent>(&m)) {
            note_tick(e->tick);
            on_landmark_event(*e);
        } else if (const auto* l = std::get_if<proto::LandmarkList>(&m)) {
            note_tick(l->tick);
            for (const auto& i : l->landmarks)
                if (!landmarks_.contains(i.landmark_id))
                    landmarks_[i.landmark_id] = {i.landmark_id, i.index, i.x_m, i.y_m, i.placed_tick, i.confirmed != 0};
        } else if (const auto* s = std::get_if<proto::Slot>(&m)) {
            note_tick(s->tick);
            on_slot(*s);
        } else if (const auto* r = std::get_if<proto::SlotReport>(&m)) {
            ++slots_;
            sync_attempts_ += r->sync_attempts;
            if (!r->pending_agreed) ++pending_disagreements_;
            if (!r->heads_agree) ++head_disagreements_;
            last_report_head_ = r->head_hash;
        } else if (const auto* c = std::get_if<proto::ClientEvent>(&m)) {
            if (c->kind == proto::ClientEventKind::kDisconnected)
                std::cerr << "\nswarm run: " << (c->role == proto::Role::kRobot ? "robot " : "clock client ") << c->id
                          << " disconnected at tick " << c->tick << (c->reason.empty() ? "" : ": " + c->reason)
                          << "\n";
        } else if (const auto* end = std::get_if<proto::RunEnded>(&m)) {
            ended_ = true;
            note_tick(end->tick);
            final_tick_ = end->tick;
            end_reason_ = std::string(proto::to_string(end->reason));
        } else if (const auto* err = std::get_if<proto::ErrorNotice>(&m)) {
            failure_ = "swarm-sim closed the control connection: " + err->message;
        }
    }

    void note_tick(uint64_t t) {
        tick_ = std::max(tick_, t);
        if (tick_ > 0 && !first_tick_) first_tick_ = std::make_pair(tick_, Clock::now());
    }

    /// Simulated over wall time since the first tick seen (start-up and waiting for clients excluded).
    double realtime_factor(Clock::time_point now) const {
        if (!first_tick_) return 0;
        const double w = std::chrono::duration<double>(now - first_tick_->second).count();
        return w > 0 ? static_cast<double>(tick_ - first_tick_->first) / scenario_.time.tick_rate_hz / w : 0;
    }

    void on_landmark_event(const proto::LandmarkEvent& e) {
        static constexpr const char* kKinds[] = {"?", "placed", "confirmed", "removed", "rejected"};
        const auto k = static_cast<size_t>(e.kind);
        if (landmarks_csv_)
            landmarks_csv_ << e.tick << "," << (k < 5 ? kKinds[k] : "?") << "," << e.landmark_id << "," << e.index << ","
                           << e.x_m << "," << e.y_m << ",,,\n";
        switch (e.kind) {
            case proto::LandmarkEventKind::kPlaced:
                landmarks_[e.landmark_id] = {e.landmark_id, e.index, e.x_m, e.y_m, e.tick, false};
                break;
            case proto::LandmarkEventKind::kConfirmed:
                if (auto it = landmarks_.find(e.landmark_id); it != landmarks_.end()) it->second.confirmed = true;
                ++sim_confirmed_;
                break;
            case proto::LandmarkEventKind::kRemoved:
                landmarks_.erase(e.landmark_id);
                break;
            case proto::LandmarkEventKind::kRejected:
                ++rejected_;
                break;
        }
    }

    /// Lockstep: a barrier round. Sync rounds are answered at once; before answering a seal round the chain's new
    /// confirmations up to the last agreed head are sent, so the simulator applies them at this slot's first tick.
    void on_slot(const proto::Slot& s) {
        if (s.phase == proto::SlotPhase::kSeal && chain_) process_confirmations(last_report_head_);
        proto::SlotDone d;
        d.slot_number = s.slot_number;
        d.phase = s.phase;
        d.attempt = s.attempt;
        if (auto r = control_->send(proto::Message{d}); !r)
            failure_ = "swarm-sim control connection: " + std::string(proto::to_string(r.error()));
    }

    /// Reads LandmarkConfirmed logs of the task tree from node 0 (up to the block `head` when given, else to the
    /// latest block), matches each to the nearest true landmark and sends ConfirmLandmark for a first confirmation.
    void process_confirmations(std::optional<Hash> head) {
        if (!chain_ || !rpc_) return;
        uint64_t to = 0;
        if (head) {
            if (head->is_zero()) return;
            auto b = rpc_->call("eth_getBlockByHash", json::array({to_hex_0x(head->view()), false}));
            if (!b || !b->is_object()) return;
            auto n = parse_quantity((*b)["number"]);
            if (!n) return;
            to = n->low64();
        } else {
            auto n = rpc_->block_number();
            if (!n) return;
            to = *n;
        }
        if (to < next_log_block_) return;
        static const Hash kTopic = keccak256(as_bytes("LandmarkConfirmed(uint256,int256,int256)"));
        auto logs = rpc_->call("eth_getLogs", json::array({json{{"address", natives::task_tree_address().hex()},
                                                                {"topics", json::array({to_hex_0x(kTopic.view())})},
                                                                {"fromBlock", to_hex_quantity(uint256{next_log_block_})},
                                                                {"toBlock", to_hex_quantity(uint256{to})}}}));
        if (!logs || !logs->is_array()) return;  // retried at the next sample with the same range
        next_log_block_ = to + 1;
        for (const auto& log : *logs) {
            auto data = from_hex(log.value("data", std::string()));
            if (!data || data->size() < 64 || !log.contains("topics") || log["topics"].size() < 2) continue;
            Confirmation c;
            auto id = parse_uint256(log["topics"][1].get<std::string>());
            c.chain_landmark_id = id ? id->low64() : 0;
            auto bn = parse_quantity(log.value("blockNumber", json("0x0")));
            c.block_number = bn ? bn->low64() : 0;
            c.x_m = static_cast<double>(word_to_int64(bytes_view{data->data(), 32})) / 1e6;
            c.y_m = static_cast<double>(word_to_int64(bytes_view{data->data() + 32, 32})) / 1e6;
            c.sent_tick = tick_;
            // The nearest true landmark in the world; the error is the paper's consensus error (distance to it).
            // Unconfirmed ones first: where landmarks relocate, a confirmed one is about to move away. Where they
            // stay (the bundled small arena), the same landmark is confirmed again after it left the consensus set.
            const TrueLandmark* best = nullptr;
            double best_d = 0;
            for (const auto& [lid, l] : landmarks_) {
                if (l.confirmed && scenario_.landmarks.relocate_on_confirm) continue;
                const double d = std::hypot(l.x_m - c.x_m, l.y_m - c.y_m);
                if (!best || d < best_d) {
                    best = &l;
                    best_d = d;
                }
            }
            if (best && best_d <= scenario_.landmarks.visible_range_m) {
                c.true_id = best->id;
                c.error_m = best_d;
                if (!best->confirmed) {
                    landmarks_[best->id].confirmed = true;
                    (void)control_->send(proto::Message{proto::ConfirmLandmark{best->id}});
                }
            } else if (best) {
                c.error_m = best_d;  // no true landmark close enough: recorded, not confirmed in the world
            }
            if (landmarks_csv_)
                landmarks_csv_ << tick_ << ",chain_confirmed," << (c.true_id ? std::to_string(*c.true_id) : "") << ",,"
                               << ",," << c.x_m << "," << c.y_m << "," << c.error_m << "\n";
            confirmations_.push_back(c);
        }
    }

    /// Returns a death notice when a process ended before the run did, else "".
    std::string check_processes() {
        if (auto st = sim_->poll(); st && !ended_) return death_notice(*sim_, *st);
        for (auto& n : nodes_)
            if (auto st = n.process.poll()) return death_notice(n.process, *st);
        for (auto& r : robots_procs_)
            if (auto st = r.poll(); st && !ended_) return death_notice(r, *st);
        return "";
    }

    /// Resident set size of a child process in bytes (0 when it has gone).
    static uint64_t rss_bytes(pid_t pid) {
        std::ifstream statm("/proc/" + std::to_string(pid) + "/statm");
        uint64_t size = 0, resident = 0;
        if (!(statm >> size >> resident)) return 0;
        return resident * static_cast<uint64_t>(::sysconf(_SC_PAGESIZE));
    }

    /// Updates the peak of the summed RSS of every process of the run (and per kind).
    void sample_memory() {
        uint64_t nodes = 0, robots = 0, sim = sim_ ? rss_bytes(sim_->pid()) : 0;
        for (auto& n : nodes_) nodes += rss_bytes(n.process.pid());
        for (auto& r : robots_procs_) robots += rss_bytes(r.pid());
        const uint64_t total = nodes + robots + sim;
        if (total > peak_rss_.total) peak_rss_ = {total, nodes, robots, sim};
    }

    void sample() {
        sample_memory();
        const double wall_s = std::chrono::duration<double>(Clock::now() - started_).count();
        const double sim_s = static_cast<double>(tick_) / scenario_.time.tick_rate_hz;
        const double rtf = realtime_factor(Clock::now());
        std::optional<uint64_t> block;
        std::optional<uint256> richest, poorest;
        if (rpc_) {
            if (auto b = rpc_->block_number()) block = *b;
            for (uint32_t i = 0; i < robots_ && i < plan_.robots.size(); ++i) {
                auto r = rpc_->eth_call(natives::token_address(), balance_of_call(plan_.robots[i].address));
                if (!r || r->size() != 32) {
                    richest.reset();
                    poorest.reset();
                    break;
                }
                const uint256 v = load_be(*r);
                balances_[i] = v;
                if (!richest || v > *richest) richest = v;
                if (!poorest || v < *poorest) poorest = v;
                if (balances_csv_) balances_csv_ << sim_s << "," << *block << "," << i << "," << to_string(v) << "\n";
            }
        }
        if (block) last_block_ = *block;
        if (progress_csv_)
            progress_csv_ << std::fixed << std::setprecision(3) << wall_s << "," << tick_ << "," << sim_s << ","
                          << (block ? std::to_string(*block) : "") << "," << confirmations_.size() << ","
                          << sim_confirmed_ << "," << (richest ? to_string(*richest) : "") << ","
                          << (poorest ? to_string(*poorest) : "") << "," << rtf << "\n";
        if (o_.quiet) return;
        std::ostringstream line;
        line << std::fixed << std::setprecision(1) << "t " << sim_s << " s  blocks " << (block ? std::to_string(*block) : "-")
             << "  confirmed " << confirmations_.size() << "  tokens max " << (richest ? tokens(*richest) : "-") << " min "
             << (poorest ? tokens(*poorest) : "-") << "  x" << std::setprecision(2) << rtf << " real time";
        if (::isatty(2))
            std::cerr << "\r" << line.str() << "\033[K" << std::flush;
        else
            std::cerr << line.str() << "\n";
    }

    // ---- the end --------------------------------------------------------------------------------------------

    int shutdown() {
        // Controllers end on RunEnded; give them a moment to write their files, then stop whatever is left.
        const auto deadline = Clock::now() + std::chrono::seconds(ended_ && !stopped_by_signal_ ? 10 : 0);
        for (;;) {
            bool running = false;
            for (auto& r : robots_procs_) running |= !r.poll().has_value();
            if (!running) {
                // The simulator closes after its clients do: hang up the control connection so it can exit now.
                control_.reset();
                running = sim_ && !sim_->poll().has_value();
            }
            if (!running || Clock::now() >= deadline) break;
            std::this_thread::sleep_for(std::chrono::milliseconds(10));
        }
        collect_heads();
        // An idle kept-alive RPC connection would hold node 0's HTTP server for its keep-alive timeout.
        rpc_.reset();
        std::vector<Process*> all;
        for (auto& r : robots_procs_) all.push_back(&r);
        if (sim_) all.push_back(sim_.get());
        for (auto& n : nodes_) all.push_back(&n.process);
        stop_all(all);
        int rc = 0;
        if (sim_) {
            if (auto st = sim_->poll(); st && st->code != 0 && st->code != -1 && failure_.empty() && !stopped_by_signal_) {
                failure_ = death_notice(*sim_, *st);
                rc = 1;
            }
        }
        return rc;
    }

    void collect_heads() {
        for (auto& n : nodes_) {
            RpcClient c("127.0.0.1", n.rpc_port, 2000);
            auto b = c.call("eth_getBlockByNumber", json::array({"latest", false}));
            json h = {{"node", heads_.size()}};
            if (b && b->is_object()) {
                h["number"] = (*b)["number"];
                h["hash"] = (*b)["hash"];
                h["stateRoot"] = (*b)["stateRoot"];
            }
            heads_.push_back(h);
        }
    }

    void open_csvs() {
        progress_csv_.open(path("progress.csv"));
        progress_csv_ << "wall_s,tick,sim_s,block,chain_confirmations,sim_confirmed,richest,poorest,realtime_factor\n";
        balances_csv_.open(path("balances.csv"));
        balances_csv_ << "sim_s,block,robot,balance\n";
        landmarks_csv_.open(path("landmarks.csv"));
        landmarks_csv_ << "tick,kind,landmark_id,index,x_m,y_m,consensus_x_m,consensus_y_m,error_m\n";
    }

    void write_outputs() {
        progress_csv_.close();
        balances_csv_.close();
        landmarks_csv_.close();
        // summary.json holds only what the (scenario, seed) pair determines, so two lockstep runs compare equal;
        // wall-clock figures go to run.json.
        json s;
        s["scenario"] = scenario_.name;
        s["seed"] = scenario_.seed;
        s["mode"] = lockstep_ ? "lockstep" : "realtime";
        s["contract"] = scenario_.chain.contract;
        s["robots"] = robots_;
        s["durationTicks"] = scenario_.time.duration_ticks;
        s["finalTick"] = final_tick_ ? final_tick_ : tick_;
        s["endReason"] = end_reason_.empty() ? (stopped_by_signal_ ? "interrupted" : "unknown") : end_reason_;
        s["genesisHash"] = genesis_hash_;
        s["slots"] = slots_;
        s["slotHeadDisagreements"] = head_disagreements_;
        s["heads"] = heads_;
        bool agree = !heads_.empty();
        for (const auto& h : heads_) agree = agree && h.contains("hash") && h["hash"] == heads_[0]["hash"];
        s["headsAgree"] = agree;
        json conf = json::array();
        double sum_after_10 = 0;
        size_t n_after_10 = 0;
        for (size_t i = 0; i < confirmations_.size(); ++i) {
            const auto& c = confirmations_[i];
            conf.push_back({{"chainLandmarkId", c.chain_landmark_id},
                            {"block", c.block_number},
                            {"x_m", c.x_m},
                            {"y_m", c.y_m},
                            {"trueLandmarkId", c.true_id ? json(*c.true_id) : json(nullptr)},
                            {"error_m", c.error_m}});
            if (i >= 10 && c.error_m >= 0) {
                sum_after_10 += c.error_m;
                ++n_after_10;
            }
        }
        s["confirmations"] = conf;
        s["landmarksConfirmedInWorld"] = sim_confirmed_;
        s["meanErrorAfter10th_m"] = n_after_10 ? json(sum_after_10 / static_cast<double>(n_after_10)) : json(nullptr);
        json bal = json::array();
        for (uint32_t i = 0; i < robots_; ++i) {
            json b = {{"robot", i}, {"type", std::string(sim::to_string(scenario_.robot_type(i)))}};
            if (i < plan_.robots.size()) b["address"] = plan_.robots[i].address.hex();
            if (auto it = balances_.find(i); it != balances_.end()) b["tokens"] = to_string(it->second);
            bal.push_back(b);
        }
        s["finalBalances"] = bal;
        if (chain_) {
            json c = contracts_json(abi_);
            for (auto& [name, entry] : c.items()) entry.erase("abi");  // paths differ between run directories
            s["contracts"] = c;
        }
        (void)write_json_atomic(path("summary.json"), s);

        const double wall_s = std::chrono::duration<double>(ended_at_ - started_).count();
        const double sim_s = static_cast<double>(final_tick_ ? final_tick_ : tick_) / scenario_.time.tick_rate_hz;
        json r = {{"wall_s", wall_s},
                  {"sim_s", sim_s},
                  {"realtimeFactor", realtime_factor(ended_at_)},
                  {"sim", sim_address_},
                  {"failure", failure_},
                  {"abi", abi_},
                  {"syncAttempts", sync_attempts_},
                  {"slotsWithPendingDisagreement", pending_disagreements_},
                  {"peakTotalRssMB", static_cast<double>(peak_rss_.total) / 1048576.0},
                  {"rssAtPeakMB", {{"nodes", static_cast<double>(peak_rss_.nodes) / 1048576.0},
                                   {"robots", static_cast<double>(peak_rss_.robots) / 1048576.0},
                                   {"sim", static_cast<double>(peak_rss_.sim) / 1048576.0}}},
                  {"nodes", json::array()},
                  {"logs", json::array()}};
        for (auto& n : nodes_) r["nodes"].push_back(n.rpc_url());
        r["pids"] = json::array();
        if (sim_) r["pids"].push_back(sim_->pid());
        for (auto& n : nodes_) r["pids"].push_back(n.process.pid());
        for (auto& p : robots_procs_) r["pids"].push_back(p.pid());
        if (sim_) r["logs"].push_back(sim_->log_path());
        for (auto& n : nodes_) r["logs"].push_back(n.process.log_path());
        for (auto& p : robots_procs_) r["logs"].push_back(p.log_path());
        (void)write_json_atomic(path("run.json"), r);
        std::cerr << "swarm run: " << s["endReason"].get<std::string>() << " at tick " << s["finalTick"] << ", "
                  << last_block_ << " blocks, " << confirmations_.size() << " confirmations, "
                  << std::fixed << std::setprecision(2) << realtime_factor(ended_at_)
                  << "x real time, peak RSS of all processes " << std::setprecision(0)
                  << static_cast<double>(peak_rss_.total) / 1048576.0 << " MB; results in " << dir_ << "\n";
    }

    int fail_with(const std::string& message) {
        if (failure_.empty()) failure_ = message;
        return 1;
    }

    struct RssPeak {
        uint64_t total = 0, nodes = 0, robots = 0, sim = 0;
    };
    RssPeak peak_rss_;  ///< sampled once a second (run.json: wall-clock facts stay out of summary.json)
    RunOptions o_;
    sim::Scenario scenario_;
    bool lockstep_ = true;
    bool chain_ = true;
    uint32_t robots_ = 0;
    std::string sim_bin_, node_bin_, robot_bin_;
    std::string dir_, scenario_path_;
    GenesisPlan plan_;
    json abi_ = json::object();
    std::string genesis_hash_;

    std::unique_ptr<Process> sim_;
    std::string sim_host_ = "127.0.0.1";
    uint16_t sim_port_ = 0;
    std::string sim_address_;
    std::vector<RunningNode> nodes_;
    std::vector<Process> robots_procs_;
    std::unique_ptr<RpcClient> rpc_;
    std::unique_ptr<proto::Client> control_;
    proto::Secret control_secret_;
    proto::Welcome welcome_;

    Clock::time_point started_ = Clock::now();
    Clock::time_point ended_at_ = Clock::now();
    bool ended_ = false;
    bool stopped_by_signal_ = false;
    Clock::time_point stop_deadline_;
    std::string end_reason_;
    std::string failure_;
    uint64_t tick_ = 0;
    std::optional<std::pair<uint64_t, Clock::time_point>> first_tick_;
    uint64_t final_tick_ = 0;
    uint64_t slots_ = 0;
    uint64_t sync_attempts_ = 0;
    uint64_t pending_disagreements_ = 0;
    uint64_t head_disagreements_ = 0;
    Hash last_report_head_;
    uint64_t next_log_block_ = 0;
    uint64_t last_block_ = 0;
    uint64_t sim_confirmed_ = 0;
    uint64_t rejected_ = 0;
    std::map<uint32_t, TrueLandmark> landmarks_;
    std::vector<Confirmation> confirmations_;
    std::map<uint32_t, uint256> balances_;
    std::vector<json> heads_;
    std::ofstream progress_csv_, balances_csv_, landmarks_csv_;
};

}  // namespace

int run_scenario(const RunOptions& options) {
    Runner r(options);
    return r.run();
}

}  // namespace swarm::chain::launcher
