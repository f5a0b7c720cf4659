#include "robots/runtime/runner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "robots/behaviour/wmsr.hpp"
#include "robots/client/chain_client.hpp"
#include "robots/common/rng.hpp"
#include "robots/controller/robot_core.hpp"
#include "robots/runtime/belief_board.hpp"
#include "robots/runtime/outputs.hpp"
#include "robots/runtime/reward_model.hpp"
#include "simulator/protocol/client.hpp"

namespace swarm::robots {

namespace proto = swarm::sim::protocol;

namespace {

using Clock = std::chrono::steady_clock;

/// Lines to stderr as "swarm-robot[ID] level: text", filtered by level.
class Log {
  public:
    Log(std::ostream& out, LogLevel min, uint32_t id) : out_(out), min_(min), id_(id) {}
    void operator()(LogLevel level, const std::string& text) const {
        if (level < min_) return;
        static constexpr const char* kNames[] = {"debug", "info", "warn", "error"};
        out_ << "swarm-robot[" << id_ << "] " << kNames[static_cast<int>(level)] << ": " << text << '\n';
        out_.flush();
    }

  private:
    std::ostream& out_;
    LogLevel min_;
    uint32_t id_;
};

std::string trim(std::string s) {
    const auto not_space = [](unsigned char c) { return !std::isspace(c); };
    s.erase(s.begin(), std::find_if(s.begin(), s.end(), not_space));
    s.erase(std::find_if(s.rbegin(), s.rend(), not_space).base(), s.end());
    return s;
}

Result<std::string> read_text(const std::string& path, const char* what) {
    std::ifstream in(path, std::ios::binary);
    if (!in) return fail_msg(std::string(what) + " file '" + path + "': cannot open");
    std::ostringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

LandmarkRange range_of(const proto::LandmarkObservation& o) {
    return o.scrutable != 0 ? LandmarkRange::kScrutable : LandmarkRange::kVisible;
}

/// The tick loop state of one robot.
class Robot {
  public:
    Robot(const RobotOptions& o, const Log& log) : o_(o), log_(log) {}

    int run(const std::atomic<bool>& stop);

  private:
    int start();
    int on_frame(const proto::SensorFrame& f);
    void poll_chain(uint64_t tick, ChainInput& in);
    void exchange_beliefs(uint64_t tick);
    std::string summary() const;
    static constexpr int kRunEnded = -1;  ///< on_frame: the run ended normally
    int error(const std::string& message) const {
        log_(LogLevel::kError, message);
        return 1;
    }

    const RobotOptions& o_;
    const Log& log_;
    std::optional<proto::Client> sim_;
    proto::Welcome welcome_;
    RobotSetup setup_;
    std::optional<RunOutputs> out_;
    std::optional<PrivateKey> key_;
    std::unique_ptr<HttpRpcTransport> transport_;
    std::unique_ptr<ChainClient> chain_;
    std::optional<BeliefBoard> board_;
    std::optional<RobotCore> core_;
    std::vector<LandmarkObservation> observations_;
    std::vector<ReportOutcome> local_outcomes_;  ///< outcomes to hand to the FSM on the next tick
    std::vector<ReportOutcome> outcomes_;
    std::vector<Point2> grf_points_;
    std::vector<Point2> merged_beliefs_;
    bool chain_was_reachable_ = true;
    uint64_t robot_seed_ = 0;  ///< derived from the run's seed and the robot id
    uint64_t ticks_ = 0;
    uint64_t rewards_seen_ = 0;
    uint64_t landmarks_confirmed_seen_ = 0;
    uint64_t last_tick_ = 0;
    std::string end_reason_ = "unknown";
};

int Robot::start() {
    std::optional<RobotKind> scenario_kind;
    if (!o_.scenario_file.empty()) {
        auto text = read_text(o_.scenario_file, "scenario");
        if (!text) return error(text.error().message);
        auto k = kind_from_scenario(*text, o_.id);
        if (!k) return error(o_.scenario_file + ": " + k.error().message);
        scenario_kind = *k;
    }
    if (!o_.key_file.empty()) {
        auto key = load_key_file(o_.key_file);
        if (!key) return error(key.error().message);
        key_ = *key;
    }

    // The simulator may still be starting: retry the connection until the deadline. The Hello is signed with the
    // robot's chain key (PROTOCOL.md, "Authentication"); a simulator started with --no-auth ignores the signature.
    const std::string where = o_.sim_host + ":" + std::to_string(o_.sim_port);
    proto::Credential credential;
    if (key_) credential = *key_;
    auto joined = proto::Client::join(o_.sim_host, o_.sim_port, proto::Role::kRobot, o_.id, 0, credential,
                                      std::chrono::milliseconds(o_.connect_timeout_ms));
    if (!joined) {
        const auto& e = joined.error();
        if (e.code == proto::ProtocolError::kConnectFailed)
            return error("simulator " + where + ": " + std::string(proto::to_string(e.code)));
        return error("simulator " + where + " refused robot " + std::to_string(o_.id) + ": " +
                     (e.text.empty() ? std::string(proto::to_string(e.code)) : e.text));
    }
    sim_.emplace(std::move(joined->client));
    welcome_ = joined->welcome;
    auto kind = robot_kind_from_wire(welcome_.robot_type);
    if (!kind) return error("simulator sent unknown robot type " + std::to_string(welcome_.robot_type));
    if (scenario_kind && *scenario_kind != *kind) {
        return error("robot " + std::to_string(o_.id) + " is " + std::string(to_string(*scenario_kind)) + " in " +
                     o_.scenario_file + " but " + std::string(to_string(*kind)) +
                     " in the simulator's scenario (different scenario files?)");
    }
    // One stream per robot: the run's seed with the robot's id, so robots of one run differ (speed, task draws,
    // walks) and a run stays a pure function of its seed.
    robot_seed_ = Rng(o_.seed).fork(0x524f424f54ull + o_.id).next_u64();
    auto setup = setup_from_scenario(welcome_.scenario_json, *kind, robot_seed_, o_.overrides);
    if (!setup) return error(setup.error().message);
    setup_ = std::move(*setup);

    auto out = RunOutputs::open(o_.out_dir, !setup_.chain_enabled);
    if (!out) return error(out.error().message);
    out_.emplace(std::move(*out));

    if (setup_.chain_enabled) {
        if (o_.rpc_url.empty()) return error("the scenario uses the chain: --rpc URL is required");
        if (!key_) return error("the scenario uses the chain: --key FILE is required");
        auto ep = parse_http_url(o_.rpc_url);
        if (!ep) return error(ep.error().message);
        transport_ = std::make_unique<HttpRpcTransport>(*ep, 2000);
        ChainClientConfig cc;
        cc.task_tree = o_.task_tree;
        cc.eip1559 = !o_.legacy_transactions;
        cc.misreport = *kind == RobotKind::kMalicious;
        chain_ = std::make_unique<ChainClient>(*transport_, *key_, cc);
        if (auto r = chain_->connect(); !r) {
            log_(LogLevel::kWarn, "node " + o_.rpc_url + " not ready (" + to_string(r.error()) + "); will retry");
            chain_was_reachable_ = false;
        }
        log_(LogLevel::kInfo, "robot " + std::to_string(o_.id) + " (" + std::string(to_string(*kind)) +
                                  ") address " + chain_->address().hex() + ", task tree " + o_.task_tree.hex());
    } else {
        std::string dir = o_.peer_dir;
        if (dir.empty()) {
            dir = (std::filesystem::path(o_.out_dir).lexically_normal().parent_path() / "wmsr-beliefs").string();
        }
        board_.emplace(dir, o_.id, welcome_.robot_count);
        log_(LogLevel::kInfo, "robot " + std::to_string(o_.id) + " (" + std::string(to_string(*kind)) +
                                  "): no chain, W-MSR beliefs in " + dir);
    }
    return 0;
}

void Robot::poll_chain(uint64_t tick, ChainInput& in) {
    ChainUpdate up = chain_->poll();
    for (const std::string& n : up.notes) {
        log_(LogLevel::kInfo, n);
        out_->chain_event(tick, "note", n);
    }
    if (!up.reachable && chain_was_reachable_) {
        log_(LogLevel::kWarn, "node " + o_.rpc_url + " unreachable; reports wait signed until it is back");
        out_->chain_event(tick, "unreachable", o_.rpc_url);
    }
    if (up.reachable && !chain_was_reachable_) {
        out_->chain_event(tick, "reachable", "head " + std::to_string(chain_->head_number()) + ", next nonce " +
                                                 std::to_string(chain_->next_nonce()));
    }
    chain_was_reachable_ = up.reachable;
    if (up.reorg) out_->chain_event(tick, "reorg", "fork at block " + std::to_string(up.fork_block));
    for (const ReportOutcome& oc : up.outcomes) {
        outcomes_.push_back(oc);
        out_->outcome(tick, oc);
    }
    TaskBandit& bandit = core_->fsm().bandit();
    if (up.rewards_rewritten || up.statuses_changed || !up.new_rewards.empty()) rebuild_bandit(bandit, chain_->canonical_rewards());
    if (up.rewards_rewritten) {
        out_->chain_event(tick, "rewards_rebuilt",
                          std::to_string(chain_->canonical_rewards().size()) + " canonical rewards");
    }
    for (const CanonicalReward& r : up.new_rewards) {
        ++rewards_seen_;
        out_->reward(tick, r, bandit.q(Task::kLandmark), bandit.q(Task::kFreeSpace),
                     up.rewards_rewritten ? "reorg" : "new");
        log_(LogLevel::kDebug, "reward " + std::to_string(r.amount) + " for report " + std::to_string(r.report_id));
    }
    landmarks_confirmed_seen_ += up.landmarks_confirmed;
    grf_points_.insert(grf_points_.end(), up.new_grf_points.begin(), up.new_grf_points.end());
    in.proposals = chain_->proposals();
    in.consensus = chain_->consensus();
    in.balance = chain_->balance();
}

void Robot::exchange_beliefs(uint64_t tick) {
    const uint64_t k = tick / o_.wmsr_every_ticks;
    std::vector<LandmarkEstimate> own_estimates;
    core_->slam().landmarks(own_estimates);
    std::vector<Point2> own;
    for (const LandmarkEstimate& l : own_estimates) own.push_back(l.position);
    const Pose2 pose = core_->slam().pose();
    std::vector<PublishedBelief> peers;
    if (k > 0) {
        for (PublishedBelief& b : board_->read(k - 1)) {
            if (std::hypot(b.position.x_m - pose.x_m, b.position.y_m - pose.y_m) <= setup_.communication_range_m) {
                peers.push_back(std::move(b));
            }
        }
    }
    std::vector<PeerMap> maps;
    for (const PublishedBelief& b : peers) maps.push_back({b.robot_id, b.landmarks});
    WmsrConfig wc;
    wc.discard = setup_.wmsr_discard;
    merged_beliefs_ = wmsr_merge_map(own, maps, wc);
    for (size_t i = 0; i < own.size(); ++i) {
        out_->wmsr(tick, own_estimates[i].id, own[i], merged_beliefs_[i], static_cast<uint32_t>(maps.size()));
    }
    std::vector<Point2> published = merged_beliefs_;
    if (setup_.kind == RobotKind::kMalicious) {
        // The malicious robot of the baseline lies about every landmark: it publishes each one 0.21 m away
        // (0.15 m on both axes), inside the 0.3 m association radius, so its beliefs are merged unless W-MSR
        // discards them.
        for (Point2& p : published) {
            p.x_m += 0.15;
            p.y_m += 0.15;
        }
    }
    if (auto r = board_->publish({o_.id, k, {pose.x_m, pose.y_m}, published}); !r) {
        log_(LogLevel::kWarn, r.error().message);
    }
}

int Robot::on_frame(const proto::SensorFrame& f) {
    const double dt = 1.0 / static_cast<double>(setup_.tick_rate_hz);
    if (!core_) {
        // The first position reading is the prior, with the sensor's variance (uniform noise: a^2 / 3).
        const double pv = std::max(1e-8, setup_.noise.position_m * setup_.noise.position_m / 3.0);
        const double hv = std::max(1e-8, setup_.noise.heading_rad * setup_.noise.heading_rad / 3.0);
        Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
        cov(0, 0) = pv;
        cov(1, 1) = pv;
        cov(2, 2) = hv;
        core_.emplace(setup_.core, robot_seed_, Pose2{f.position_x_m, f.position_y_m, f.position_yaw_rad}, cov);
    }
    SensorInput sensors;
    sensors.odometry = {f.odometry_linear_mps, f.odometry_angular_radps, dt, (f.flags & proto::kFrameCollided) != 0};
    sensors.position = PositionReading{f.position_x_m, f.position_y_m, f.position_yaw_rad};
    observations_.clear();
    for (const proto::LandmarkObservation& l : f.landmarks) {
        observations_.push_back({l.dx_m, l.dy_m, l.landmark_id, range_of(l)});
    }
    sensors.landmarks = observations_;

    ChainInput in;
    outcomes_.clear();
    grf_points_.clear();
    outcomes_.insert(outcomes_.end(), local_outcomes_.begin(), local_outcomes_.end());
    local_outcomes_.clear();
    in.balance = std::numeric_limits<double>::quiet_NaN();
    if (chain_) {
        bool poll_now = f.tick % std::max<uint32_t>(1, o_.chain_poll_ticks) == 0;
        if (welcome_.mode == 0 && welcome_.ticks_per_slot > 0) {
            // Lockstep: the head changes only at slot boundaries (the simulator starts a slot's first tick after
            // every node imported the slot's block), so a poll in between could only find what the last one did.
            poll_now = f.tick % welcome_.ticks_per_slot == 0 || chain_->has_local_work();
        }
        if (poll_now) {
            poll_chain(f.tick, in);
        } else {
            in.proposals = chain_->proposals();
            in.consensus = chain_->consensus();
            in.balance = chain_->balance();
        }
    }
    in.outcomes = outcomes_;
    in.new_grf_points = grf_points_;
    // Rewards reach the bandit in poll_chain (eq. (10), with reorg rebuilds), not through the FSM's ledger.
    const TickResult r = core_->tick(sensors, in);

    if (r.report) {
        if (chain_) {
            const uint64_t nonce = chain_->next_nonce();
            auto h = chain_->submit(*r.report);
            if (h) {
                out_->report(f.tick, *r.report, nonce, *h);
                log_(LogLevel::kDebug, "report " + std::to_string(r.report->request_id) + " tx " + h->hex());
            } else {
                log_(LogLevel::kWarn, "report " + std::to_string(r.report->request_id) +
                                          " not sent: " + to_string(h.error()));
                local_outcomes_.push_back({r.report->request_id, ReportStatus::kDropped, 0});
                out_->outcome(f.tick, local_outcomes_.back());
            }
        } else {
            // W-MSR: nothing goes on chain; the report is settled locally so the FSM carries on.
            out_->report(f.tick, *r.report, 0, Hash{});
            local_outcomes_.push_back({r.report->request_id, ReportStatus::kIncluded, r.report->request_id});
        }
    }
    if (board_ && f.tick % std::max<uint32_t>(1, o_.wmsr_every_ticks) == 0) exchange_beliefs(f.tick);

    // Answer after the report is with the node, so the slot's sync phase sees it (PROTOCOL.md, lockstep).
    if (auto s = sim_->send(proto::Command{f.tick, r.command.v_mps, r.command.omega_radps}); !s) {
        // The run may have ended while this tick was computed: the RunEnded is then already in the socket.
        for (;;) {
            auto m = sim_->receive(200);
            if (!m) break;
            if (const auto* e = std::get_if<proto::RunEnded>(&*m)) {
                end_reason_ = std::string(proto::to_string(e->reason));
                log_(LogLevel::kInfo, "run ended (" + end_reason_ + ") at tick " + std::to_string(e->tick));
                return kRunEnded;
            }
        }
        return error("simulator: cannot send the command of tick " + std::to_string(f.tick) + ": " +
                     std::string(proto::to_string(s.error())));
    }
    TickRecord rec = r.record;
    rec.tick = f.tick;
    out_->tick(rec);
    ++ticks_;
    last_tick_ = f.tick;
    // Readers (the launcher, tests) follow the files during the run.
    if (ticks_ % 10 == 0) out_->flush();
    return 0;
}

std::string Robot::summary() const {
    nlohmann::json j;
    j["robot_id"] = o_.id;
    j["kind"] = std::string(to_string(setup_.kind));
    j["end"] = end_reason_;
    j["ticks"] = ticks_;
    j["last_tick"] = last_tick_;
    if (core_) {
        const TaskBandit& b = core_->fsm().bandit();
        j["q_landmark"] = b.q(Task::kLandmark);
        j["q_free_space"] = b.q(Task::kFreeSpace);
        j["rewards_landmark"] = b.reward_count(Task::kLandmark);
        j["rewards_free_space"] = b.reward_count(Task::kFreeSpace);
        j["reports_sent"] = core_->fsm().reports_sent();
        j["landmarks_in_map"] = core_->slam().landmark_count();
    }
    j["reward_events"] = rewards_seen_;
    j["landmarks_confirmed_seen"] = landmarks_confirmed_seen_;
    if (chain_) {
        const ChainClientStats& s = chain_->stats();
        j["address"] = chain_->address().hex();
        const double bal = chain_->balance();
        j["balance"] = std::isnan(bal) ? nlohmann::json(nullptr) : nlohmann::json(bal);
        j["transactions_signed"] = s.transactions_signed;
        j["sends"] = s.sends;
        j["resends"] = s.resends;
        j["included"] = s.included;
        j["dropped"] = s.dropped;
        j["reorgs"] = s.reorgs;
        j["unreachable_polls"] = s.unreachable_polls;
        j["pending_reports"] = chain_->pending_reports();
        j["next_nonce"] = chain_->next_nonce();
    }
    return j.dump(2);
}

int Robot::run(const std::atomic<bool>& stop) {
    if (int rc = start(); rc != 0) return rc;
    log_(LogLevel::kInfo, "connected to the simulator: " + std::to_string(welcome_.robot_count) + " robots, " +
                              std::to_string(welcome_.tick_rate_hz) + " ticks/s, " +
                              (welcome_.mode == 0 ? "lockstep" : "realtime"));
    int rc = 0;
    for (;;) {
        if (stop.load()) {
            end_reason_ = "signal";
            log_(LogLevel::kInfo, "stopping on signal");
            break;
        }
        auto m = sim_->receive(200);
        if (!m) {
            if (m.error() == proto::ProtocolError::kTimeout) continue;
            if (m.error() == proto::ProtocolError::kConnectionClosed) {
                end_reason_ = "closed";
                rc = error("simulator closed the connection before the run ended");
            } else {
                end_reason_ = "protocol error";
                rc = error("simulator: " + std::string(proto::to_string(m.error())));
            }
            break;
        }
        if (const auto* f = std::get_if<proto::SensorFrame>(&*m)) {
            if (int e = on_frame(*f); e != 0) {
                if (e != kRunEnded) {
                    end_reason_ = "error";
                    rc = e;
                }
                break;
            }
        } else if (const auto* e = std::get_if<proto::RunEnded>(&*m)) {
            end_reason_ = std::string(proto::to_string(e->reason));
            log_(LogLevel::kInfo, "run ended (" + end_reason_ + ") at tick " + std::to_string(e->tick));
            break;
        } else if (const auto* n = std::get_if<proto::ErrorNotice>(&*m)) {
            end_reason_ = "refused";
            rc = error("simulator closed the connection: " + n->message);
            break;
        } else {
            log_(LogLevel::kWarn, "ignoring unexpected " + std::string(proto::to_string(proto::type_of(*m))));
        }
    }
    sim_->close();
    if (out_) out_->finish(summary());
    return rc;
}

}  // namespace

std::optional<LogLevel> log_level_from_string(std::string_view s) noexcept {
    if (s == "debug") return LogLevel::kDebug;
    if (s == "info") return LogLevel::kInfo;
    if (s == "warn") return LogLevel::kWarn;
    if (s == "error") return LogLevel::kError;
    return std::nullopt;
}

Result<PrivateKey> load_key_file(const std::string& path) {
    auto text = read_text(path, "key");
    if (!text) return fail(text.error());
    std::string hex = trim(*text);
    if (!hex.empty() && hex.front() == '{') {
        try {
            const auto j = nlohmann::json::parse(hex);
            if (!j.contains("privateKey") || !j.at("privateKey").is_string()) {
                return fail_msg("key file '" + path + "': missing string field \"privateKey\"");
            }
            hex = trim(j.at("privateKey").get<std::string>());
        } catch (const std::exception& e) {
            return fail_msg("key file '" + path + "': bad JSON: " + e.what());
        }
    }
    if (hex.size() >= 2 && hex[0] == '0' && (hex[1] == 'x' || hex[1] == 'X')) hex = hex.substr(2);
    if (hex.size() != 64) return fail_msg("key file '" + path + "': the private key must be 64 hex digits");
    auto raw = from_hex(hex);
    if (!raw) return fail_msg("key file '" + path + "': the private key is not hex");
    auto key = PrivateKey::from_bytes(*raw);
    if (!key) return fail_msg("key file '" + path + "': not a valid secp256k1 private key");
    return *key;
}

int run_robot(const RobotOptions& options, const std::atomic<bool>& stop, std::ostream& log) {
    const Log logger(log, options.log_level, options.id);
    try {
        Robot robot(options, logger);
        return robot.run(stop);
    } catch (const std::exception& e) {
        logger(LogLevel::kError, std::string("unexpected failure: ") + e.what());
        return 1;
    }
}

}  // namespace swarm::robots
