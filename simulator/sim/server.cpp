#include "simulator/sim/server.hpp"

#include <algorithm>
#include <array>
#include <asio.hpp>
#include <chrono>
#include <csignal>
#include <deque>
#include <fstream>
#include <map>
#include <set>

#include "simulator/protocol/codec.hpp"
#include "simulator/sim/truth.hpp"
#include "simulator/world/world.hpp"

namespace swarm::sim {

namespace proto = protocol;
using asio::ip::tcp;
using SteadyClock = std::chrono::steady_clock;

namespace {
constexpr auto kCloseGrace = std::chrono::seconds(2);
// A client that stops reading would make us buffer frames without bound (realtime mode keeps sending).
constexpr size_t kMaxPendingWriteBytes = 16u << 20;
// Before its Hello a client may send nothing longer than a Hello (75 bytes with a signature): an unauthenticated
// connection cannot make us buffer more than one read.
constexpr uint32_t kMaxFrameBytesBeforeHello = 128;
// Lines about unauthenticated clients (refused, evicted, timed out) per second; the rest are counted.
constexpr uint32_t kLimitedLogLinesPerSecond = 20;
// After a failed accept (out of descriptors, say) wait this long instead of spinning.
constexpr auto kAcceptRetryDelay = std::chrono::milliseconds(100);
}  // namespace

// One client connection. Owned by Impl::conns; Asio handlers hold extra references while they are pending.
struct Conn : std::enable_shared_from_this<Conn> {
    enum class State { kHello, kActive, kClosing, kClosed };

    Conn(tcp::socket s, uint64_t serial_number)
        : socket(std::move(s)),
          hello_timer(socket.get_executor()),
          serial(serial_number),
          reader(kMaxFrameBytesBeforeHello) {}

    std::string name() const {
        if (state == State::kHello) return "client #" + std::to_string(serial);
        switch (role) {
            case proto::Role::kRobot:
                return "robot " + std::to_string(id);
            case proto::Role::kClock:
                return "clock client " + std::to_string(id) + " (#" + std::to_string(serial) +
                       (clock_robot ? ", robot " + std::to_string(*clock_robot) + "'s node)" : ")");
            case proto::Role::kControl:
                return std::string(barrier ? "barrier " : "") + "control client #" + std::to_string(serial);
        }
        return "client #" + std::to_string(serial);
    }

    tcp::socket socket;
    asio::steady_timer hello_timer;
    uint64_t serial;
    State state = State::kHello;
    proto::Role role = proto::Role::kRobot;
    uint32_t id = 0;
    bool barrier = false;  // takes part in the lockstep slot barrier
    Hash nonce;            // the Challenge's nonce, which the Hello's proof must cover
    std::optional<uint32_t> clock_robot;  // an authenticated clock client: the robot whose key it signed with
    proto::FrameReader reader;
    std::array<uint8_t, 16384> rbuf{};
    bytes pending;
    bytes writing;
    bool write_in_flight = false;
    bool awaiting_command = false;
    bool awaiting_slot = false;
    proto::SlotDone last_done;
};
using ConnPtr = std::shared_ptr<Conn>;

struct Server::Impl {
    enum class Phase { kWaiting, kRunning, kEnded };
    enum class Stage { kIdle, kSlotRound, kSyncRetry, kCommands };

    Impl(const Scenario& s, ServerOptions o, World w)
        : scenario(s),
          opts(std::move(o)),
          world(std::move(w)),
          scenario_json(to_json(scenario)),
          acceptor(io),
          signals(io),
          watchdog(io),
          tick_timer(io),
          connect_timer(io),
          grace_timer(io),
          accept_retry_timer(io),
          robots(scenario.robot_count(), nullptr),
          clocks(std::max<size_t>(scenario.robot_count(), opts.auth.robot_addresses.size()), nullptr),
          commands(scenario.robot_count()),
          ticks_per_slot(scenario.ticks_per_slot()),
          lockstep(scenario.clock.mode == ClockMode::kLockstep),
          max_clients(opts.max_clients ? opts.max_clients
                                       : 2 * scenario.robot_count() + scenario.clock.clock_clients + 8) {
        for (uint32_t i = 0; i < opts.auth.robot_addresses.size(); ++i)
            address_index.emplace(opts.auth.robot_addresses[i], i);
    }

    // ---- logging ----
    void log(const std::string& line) {
        if (opts.log) *opts.log << "swarm-sim: " << line << '\n' << std::flush;
    }
    std::string at_tick() const { return " (tick " + std::to_string(world.tick()) + ")"; }

    // For lines an outsider can cause by the thousand (refused, evicted or idle unauthenticated connections): at
    // most kLimitedLogLinesPerSecond a second, the rest counted and summed up in the next window.
    void log_limited(const std::string& line) {
        const auto now = SteadyClock::now();
        if (now - limited_window_start >= std::chrono::seconds(1)) {
            flush_limited_log();
            limited_window_start = now;
        }
        if (limited_lines < kLimitedLogLinesPerSecond) {
            ++limited_lines;
            log(line);
        } else {
            ++limited_suppressed;
        }
    }
    void flush_limited_log() {
        if (limited_suppressed > 0)
            log(std::to_string(limited_suppressed) + " more lines about unauthenticated clients left out (at most " +
                std::to_string(kLimitedLogLinesPerSecond) + " a second)");
        limited_lines = 0;
        limited_suppressed = 0;
    }

    // ---- connection plumbing ----
    void start_accept() {
        acceptor.async_accept([this](const asio::error_code& ec, tcp::socket sock) {
            if (phase == Phase::kEnded || !acceptor.is_open()) return;
            if (ec) {
                log_limited("accept failed: " + ec.message());
                accept_retry_timer.expires_after(kAcceptRetryDelay);
                accept_retry_timer.async_wait([this](const asio::error_code& e) {
                    if (!e) start_accept();
                });
                return;
            }
            on_accept(std::move(sock));
            start_accept();
        });
    }

    void on_accept(tcp::socket sock) {
        asio::error_code ignored;
        sock.set_option(tcp::no_delay(true), ignored);
        auto c = std::make_shared<Conn>(std::move(sock), next_serial++);
        conns.emplace(c->serial, c);
        pending.insert(c->serial);
        auto nonce = proto::random_nonce();
        if (!nonce) return drop(*c, proto::ErrorCode::kBusy, "cannot make a challenge: " + nonce.error().message);
        c->nonce = *nonce;
        send(*c, proto::Challenge{proto::kProtocolVersion, c->nonce});
        const uint32_t timeout_ms = opts.handshake_timeout_ms;
        c->hello_timer.expires_after(std::chrono::milliseconds(timeout_ms));
        c->hello_timer.async_wait([this, timeout_ms, weak = std::weak_ptr<Conn>(c)](const asio::error_code& e) {
            auto conn = weak.lock();
            if (!e && conn && conn->state == Conn::State::kHello)
                drop(*conn, proto::ErrorCode::kTimeout, "no Hello within " + std::to_string(timeout_ms) + " ms");
        });
        // Too many connections waiting for their Hello: the oldest goes, so that idle sockets cannot lock out a
        // client that answers its challenge at once.
        if (pending.size() > opts.max_pending_clients) {
            const auto oldest = conns.find(*pending.begin());
            if (oldest != conns.end())
                drop(*oldest->second, proto::ErrorCode::kBusy,
                     "evicted: more than " + std::to_string(opts.max_pending_clients) +
                         " connections are waiting for their Hello");
        }
        if (c->state == Conn::State::kHello) read(c);
    }

    void read(const ConnPtr& c) {
        c->socket.async_read_some(asio::buffer(c->rbuf), [this, c](const asio::error_code& ec, size_t n) {
            if (c->state == Conn::State::kClosing || c->state == Conn::State::kClosed) return;
            if (ec) {
                lost(*c, ec == asio::error::eof ? "connection closed by peer" : "read error: " + ec.message());
                return;
            }
            c->reader.feed(c->rbuf.data(), n);
            for (;;) {
                auto body = c->reader.next();
                if (!body) {
                    drop(*c, proto::ErrorCode::kMalformedFrame,
                         std::string("bad frame: ") + std::string(proto::to_string(body.error())));
                    return;
                }
                if (!*body) break;
                auto msg = proto::decode(**body);
                if (!msg && c->state == Conn::State::kHello && hello_of_other_version(**body)) {
                    drop(*c, proto::ErrorCode::kVersionMismatch,
                         "protocol version " + std::to_string((**body)[1] | ((**body)[2] << 8)) +
                             ", this simulator speaks " + std::to_string(proto::kProtocolVersion));
                    return;
                }
                if (!msg) {
                    const auto type = static_cast<proto::MessageType>((**body)[0]);
                    drop(*c, proto::ErrorCode::kMalformedFrame,
                         "bad " + std::string(proto::to_string(type)) + " message (type " +
                             std::to_string((**body)[0]) + "): " + std::string(proto::to_string(msg.error())));
                    return;
                }
                on_message(*c, *msg);
                if (c->state == Conn::State::kClosing || c->state == Conn::State::kClosed) return;
            }
            read(c);
        });
    }

    // A Hello frame that does not decode but names another protocol version (an older client whose Hello had
    // other fields): worth a kVersionMismatch rather than a bare decoding error.
    static bool hello_of_other_version(bytes_view body) {
        if (body.size() < 3 || body[0] != static_cast<uint8_t>(proto::MessageType::kHello)) return false;
        return (body[1] | (body[2] << 8)) != proto::kProtocolVersion;
    }

    void flush(Conn& c) {
        if (c.write_in_flight || c.pending.empty() || c.state == Conn::State::kClosed) return;
        c.writing.swap(c.pending);
        c.pending.clear();
        c.write_in_flight = true;
        asio::async_write(c.socket, asio::buffer(c.writing),
                          [this, self = c.shared_from_this()](const asio::error_code& ec, size_t) {
                              self->write_in_flight = false;
                              self->writing.clear();
                              if (self->state == Conn::State::kClosed) return;
                              if (ec) {
                                  lost(*self, "write error: " + ec.message());
                                  return;
                              }
                              if (!self->pending.empty())
                                  flush(*self);
                              else if (self->state == Conn::State::kClosing)
                                  finalize(*self);
                          });
    }

    void send(Conn& c, const proto::Message& m) {
        if (c.state == Conn::State::kClosed) return;
        proto::append_frame(c.pending, m);
        after_append(c);
    }

    void after_append(Conn& c) {
        if (c.pending.size() > kMaxPendingWriteBytes && c.state == Conn::State::kActive) {
            c.pending.clear();
            drop(c, proto::ErrorCode::kTimeout, "not reading its frames (more than 16 MiB queued)");
            return;
        }
        flush(c);
    }

    void close_after_flush(Conn& c) {
        c.state = Conn::State::kClosing;
        if (!c.write_in_flight && c.pending.empty())
            finalize(c);
        else
            flush(c);
    }

    // Closes the socket and forgets the connection. The object stays alive until pending handlers finish.
    void finalize(Conn& c) {
        if (c.state == Conn::State::kClosed) return;
        c.state = Conn::State::kClosed;
        asio::error_code ignored;
        c.socket.shutdown(tcp::socket::shutdown_both, ignored);
        c.socket.close(ignored);
        c.hello_timer.cancel();
        pending.erase(c.serial);
        auto it = conns.find(c.serial);
        if (it != conns.end()) {
            asio::post(io, [keep = std::move(it->second)] {});
            conns.erase(it);
        }
        if (phase == Phase::kEnded && conns.empty()) io.stop();
    }

    // We close the client: tell it why, then close once the notice is written.
    void drop(Conn& c, proto::ErrorCode code, const std::string& reason) {
        if (c.state == Conn::State::kClosing || c.state == Conn::State::kClosed) return;
        const std::string line = "closing " + c.name() + ": " + reason + at_tick();
        if (c.state == Conn::State::kHello)
            log_limited(line);
        else
            log(line);
        pending.erase(c.serial);
        const bool was_active = c.state == Conn::State::kActive;
        if (was_active) --active_clients;
        proto::append_frame(c.pending, proto::ErrorNotice{code, reason});
        c.state = Conn::State::kClosing;
        if (was_active) detach(c, reason);
        close_after_flush(c);
    }

    // The peer went away (or the socket failed).
    void lost(Conn& c, const std::string& reason) {
        if (c.state == Conn::State::kClosed) return;
        const bool was_active = c.state == Conn::State::kActive;
        if (was_active) --active_clients;
        if (c.state == Conn::State::kHello)
            log_limited(c.name() + " disconnected before its Hello: " + reason + at_tick());
        else if (c.state != Conn::State::kClosing)
            log(c.name() + " disconnected: " + reason + at_tick());
        pending.erase(c.serial);
        c.state = Conn::State::kClosing;
        if (was_active) detach(c, reason);
        finalize(c);
    }

    // Removes a connection that had a role from the run's bookkeeping and applies on_disconnect.
    void detach(Conn& c, const std::string& reason) {
        const bool running = phase == Phase::kRunning;
        bool counts = false;
        if (c.role == proto::Role::kRobot) {
            if (c.id < robots.size() && robots[c.id] == &c) robots[c.id] = nullptr;
            commands[c.id] = {};
            if (c.awaiting_command) {
                c.awaiting_command = false;
                --outstanding_commands;
            }
            counts = true;
            if (running && truth) truth->robot_disconnected(world, world.tick(), c.id);
        }
        if (c.clock_robot && clocks[*c.clock_robot] == &c) clocks[*c.clock_robot] = nullptr;
        if (c.barrier) {
            auto it = std::find(round_members.begin(), round_members.end(), &c);
            if (it != round_members.end()) round_members.erase(it);
            if (c.awaiting_slot) {
                c.awaiting_slot = false;
                --outstanding_slot;
            }
            counts = true;
        }
        if (!counts || phase == Phase::kEnded) return;
        broadcast_control(
            proto::ClientEvent{world.tick(), proto::ClientEventKind::kDisconnected, c.role, c.id, reason});
        if (!running) return;
        ++summary.clients_lost;
        if (scenario.clock.on_disconnect == DisconnectPolicy::kStop) {
            log("on_disconnect is \"stop\": ending the run");
            request_end(proto::EndReason::kClientLost);
        } else {
            schedule_pump();
        }
    }

    void broadcast_control(const proto::Message& m) {
        for (auto& [serial, c] : conns)
            if (c->state == Conn::State::kActive && c->role == proto::Role::kControl) send(*c, m);
    }

    size_t barrier_participants() const {
        size_t n = 0;
        for (const auto& [serial, c] : conns)
            if (c->state == Conn::State::kActive && c->barrier) ++n;
        return n;
    }

    // ---- messages ----
    void on_message(Conn& c, const proto::Message& m) {
        if (c.state == Conn::State::kHello) {
            if (const auto* h = std::get_if<proto::Hello>(&m)) {
                on_hello(c, *h);
            } else {
                drop(c, proto::ErrorCode::kUnexpectedMessage,
                     "the first message must be Hello, got " + std::string(proto::to_string(proto::type_of(m))));
            }
            return;
        }
        switch (c.role) {
            case proto::Role::kRobot:
                if (const auto* cmd = std::get_if<proto::Command>(&m)) return on_command(c, *cmd);
                break;
            case proto::Role::kClock:
                if (const auto* d = std::get_if<proto::SlotDone>(&m)) return on_slot_done(c, *d);
                break;
            case proto::Role::kControl:
                if (const auto* conf = std::get_if<proto::ConfirmLandmark>(&m)) {
                    pending_confirms.push_back(conf->landmark_id);  // applied when the next tick begins
                    return;
                }
                if (std::holds_alternative<proto::QueryLandmarks>(m)) return send(c, landmark_list());
                if (std::holds_alternative<proto::Stop>(m)) {
                    log(c.name() + " asked to stop" + at_tick());
                    return request_end(proto::EndReason::kStopped);
                }
                if (const auto* d = std::get_if<proto::SlotDone>(&m); d && c.barrier) return on_slot_done(c, *d);
                break;
        }
        drop(c, proto::ErrorCode::kUnexpectedMessage,
             "a " + std::string(proto::to_string(c.role)) + " client may not send " +
                 std::string(proto::to_string(proto::type_of(m))));
    }

    void on_hello(Conn& c, const proto::Hello& h) {
        c.hello_timer.cancel();
        if (h.version != proto::kProtocolVersion) {
            return drop(c, proto::ErrorCode::kVersionMismatch,
                        "protocol version " + std::to_string(h.version) + ", this simulator speaks " +
                            std::to_string(proto::kProtocolVersion));
        }
        const uint8_t allowed_flags = h.role == proto::Role::kControl ? proto::kHelloFlagSlotBarrier : 0;
        if (h.flags & ~allowed_flags)
            return drop(c, proto::ErrorCode::kMalformedFrame, "unknown Hello flags " + std::to_string(h.flags));
        if (active_clients >= max_clients)
            return drop(c, proto::ErrorCode::kBusy,
                        "no room: " + std::to_string(active_clients) + " clients are connected (the cap)");
        // The cheap checks first: a squatter on a connected id costs no signature recovery.
        if (h.role == proto::Role::kRobot) {
            if (h.id >= robots.size())
                return drop(c, proto::ErrorCode::kBadRobotId,
                            "robot id " + std::to_string(h.id) + " out of range (the scenario has " +
                                std::to_string(robots.size()) + " robots)");
            if (robots[h.id])
                return drop(c, proto::ErrorCode::kRobotIdTaken,
                            "robot " + std::to_string(h.id) + " is already connected");
        }
        if (opts.auth.required) {
            std::string refused = authenticate(c, h);
            if (!refused.empty()) return drop(c, proto::ErrorCode::kAuthFailed, refused);
        }
        if (h.role == proto::Role::kRobot) robots[h.id] = &c;
        if (c.clock_robot) clocks[*c.clock_robot] = &c;
        pending.erase(c.serial);
        ++active_clients;
        c.reader.set_max_frame_bytes(proto::kMaxFrameBytes);
        c.state = Conn::State::kActive;
        c.role = h.role;
        c.id = h.id;
        c.barrier = h.role == proto::Role::kClock ||
                    (h.role == proto::Role::kControl && (h.flags & proto::kHelloFlagSlotBarrier));
        proto::Welcome w;
        w.role = h.role;
        w.id = h.id;
        w.robot_type = h.role == proto::Role::kRobot ? static_cast<uint8_t>(scenario.robot_type(h.id)) : 0;
        w.mode = static_cast<uint8_t>(scenario.clock.mode);
        w.robot_count = scenario.robot_count();
        w.tick_rate_hz = scenario.time.tick_rate_hz;
        w.ticks_per_slot = ticks_per_slot;
        w.duration_ticks = scenario.time.duration_ticks;
        w.seed = scenario.seed;
        w.arena_width_m = world.config().walls.width_m();
        w.arena_height_m = world.config().walls.height_m();
        w.scenario_json = scenario_json;
        send(c, w);
        log(c.name() + " connected" + at_tick());
        if (c.role == proto::Role::kRobot || c.barrier)
            broadcast_control(proto::ClientEvent{world.tick(), proto::ClientEventKind::kConnected, c.role, c.id, {}});
        if (phase == Phase::kWaiting) maybe_start();
    }

    // Checks the Hello's proof against what the role needs (PROTOCOL.md, "Authentication"); sets c.clock_robot
    // for a clock client. Returns why the client is refused, empty when it may join.
    std::string authenticate(Conn& c, const proto::Hello& h) {
        const ClientAuth& auth = opts.auth;
        switch (h.role) {
            case proto::Role::kRobot: {
                const std::string who = "robot " + std::to_string(h.id);
                if (h.proof.size() != proto::kSignatureProofBytes)
                    return who + ": the Hello carries no signature (a robot signs it with its chain key)";
                auto signer = proto::proof_signer(c.nonce, h);
                if (!signer) return who + ": bad signature (" + std::string(to_string(signer.error())) + ")";
                if (*signer != auth.robot_addresses[h.id])
                    return who + ": signed by " + signer->hex() + ", not by robot " + std::to_string(h.id) +
                           "'s key (" + auth.robot_addresses[h.id].hex() + ")";
                return {};
            }
            case proto::Role::kClock: {
                if (h.proof.size() != proto::kSignatureProofBytes)
                    return "clock client: the Hello carries no signature (a node signs it with its signer key)";
                auto signer = proto::proof_signer(c.nonce, h);
                if (!signer) return "clock client: bad signature (" + std::string(to_string(signer.error())) + ")";
                const auto it = address_index.find(*signer);
                if (it == address_index.end())
                    return "clock client: signed by " + signer->hex() + ", which is no robot's key";
                if (clocks[it->second])
                    return "clock client: robot " + std::to_string(it->second) + "'s node (" + signer->hex() +
                           ") is already connected";
                c.clock_robot = it->second;
                return {};
            }
            case proto::Role::kControl:
                if (!auth.control_secret)
                    return "control client: this simulator accepts none (it was started without a control secret)";
                if (h.proof.size() != proto::kMacProofBytes)
                    return "control client: the Hello carries no MAC of the control secret";
                if (!proto::mac_proof_matches(*auth.control_secret, c.nonce, h))
                    return "control client: wrong MAC (not made with this run's control secret)";
                return {};
        }
        return "unknown role";
    }

    void on_command(Conn& c, const proto::Command& cmd) {
        if (phase != Phase::kRunning) {
            return drop(c, proto::ErrorCode::kUnexpectedMessage, "Command before the run started");
        }
        if (lockstep) {
            if (stage != Stage::kCommands || !c.awaiting_command)
                return drop(c, proto::ErrorCode::kUnexpectedMessage,
                            "Command for tick " + std::to_string(cmd.tick) + " without a pending SensorFrame");
            if (cmd.tick != world.tick())
                return drop(
                    c, proto::ErrorCode::kBadTick,
                    "Command for tick " + std::to_string(cmd.tick) + ", expected " + std::to_string(world.tick()));
            commands[c.id] = {cmd.linear_mps, cmd.angular_radps};
            c.awaiting_command = false;
            if (--outstanding_commands == 0) pump();
            return;
        }
        // Realtime: the latest command wins and is held until the next one.
        if (cmd.tick > world.tick())
            return drop(
                c, proto::ErrorCode::kBadTick,
                "Command for future tick " + std::to_string(cmd.tick) + " (now " + std::to_string(world.tick()) + ")");
        commands[c.id] = {cmd.linear_mps, cmd.angular_radps};
    }

    void on_slot_done(Conn& c, const proto::SlotDone& d) {
        if (!lockstep) return;  // realtime: Slot is a notification; answers are not awaited
        auto key = [](uint64_t slot, proto::SlotPhase ph, uint32_t attempt) {
            return std::tuple(slot, static_cast<uint8_t>(ph), attempt);
        };
        const auto got = key(d.slot_number, d.phase, d.attempt);
        const auto want = key(slot_number, slot_phase, slot_attempt);
        if (got < want) return;  // a late answer to an earlier round: harmless
        if (got != want || !c.awaiting_slot || stage != Stage::kSlotRound)
            return drop(c, proto::ErrorCode::kUnexpectedMessage,
                        "SlotDone for slot " + std::to_string(d.slot_number) + " phase " +
                            std::to_string(static_cast<int>(d.phase)) + " attempt " + std::to_string(d.attempt) +
                            " that was not asked for");
        c.awaiting_slot = false;
        c.last_done = d;
        if (--outstanding_slot == 0) pump();
    }

    proto::LandmarkList landmark_list() const {
        proto::LandmarkList l;
        l.tick = world.tick();
        for (const Landmark& lm : world.landmarks())
            l.landmarks.push_back({lm.id, lm.index, lm.position.x_m, lm.position.y_m, lm.placed_tick,
                                   static_cast<uint8_t>(lm.confirmed ? 1 : 0)});
        return l;
    }

    // ---- run control ----
    void maybe_start() {
        for (Conn* r : robots)
            if (!r) return;
        if (barrier_participants() < scenario.clock.clock_clients) return;
        start_run();
    }

    void start_run() {
        phase = Phase::kRunning;
        connect_timer.cancel();
        log("all clients connected; running " + std::to_string(scenario.time.duration_ticks) + " ticks in " +
            std::string(to_string(scenario.clock.mode)) + " mode");
        wait_started = SteadyClock::now();
        if (lockstep) {
            stage = Stage::kIdle;
            start_watchdog();
            schedule_pump();
        } else {
            rt_start = SteadyClock::now();
            rt_fired = 0;
            tick_timer.expires_at(rt_start);
            tick_timer.async_wait([this](const asio::error_code& ec) {
                if (!ec) on_realtime_tick();
            });
        }
    }

    void request_end(proto::EndReason reason) {
        if (phase == Phase::kEnded) return;
        if (phase == Phase::kWaiting) return end(reason);
        if (!stop_requested) {
            stop_requested = true;
            stop_reason = reason;
        }
        schedule_pump();
    }

    void schedule_pump() {
        if (pump_posted) return;
        pump_posted = true;
        asio::post(io, [this] {
            pump_posted = false;
            pump();
        });
    }

    // Advances the lockstep run as far as the answers received allow.
    void pump() {
        if (pumping || phase != Phase::kRunning) return;
        pumping = true;
        int budget = 1024;  // yield to I/O now and then when nothing blocks (no robot connected)
        while (phase == Phase::kRunning) {
            if (stop_requested) {
                end(stop_reason);
                break;
            }
            if (!lockstep) break;
            if (stage == Stage::kCommands) {
                if (outstanding_commands > 0) break;
                finish_tick();
                stage = Stage::kIdle;
                if (--budget == 0) {
                    schedule_pump();
                    break;
                }
                continue;
            }
            if (stage == Stage::kSlotRound) {
                if (outstanding_slot > 0) break;
                slot_round_done();
                continue;
            }
            if (stage == Stage::kSyncRetry) break;
            begin_tick();
        }
        pumping = false;
    }

    void begin_tick() {
        const uint64_t t = world.tick();
        if (t >= scenario.time.duration_ticks) return end(proto::EndReason::kCompleted);
        if (t > 0 && t % ticks_per_slot == 0 && barrier_tick != t) {
            barrier_tick = t;
            if (barrier_participants() > 0) {
                slot_number = t / ticks_per_slot;
                sync_rounds = 0;
                start_slot_round(proto::SlotPhase::kSync, 0);
                return;
            }
        }
        apply_confirms();
        sense_and_send();
    }

    void start_slot_round(proto::SlotPhase ph, uint32_t attempt) {
        slot_phase = ph;
        slot_attempt = attempt;
        round_members.clear();
        outstanding_slot = 0;
        const uint64_t t = world.tick();
        const proto::Slot msg{slot_number, scenario.sim_time_ms(t), t, ph, attempt};
        for (auto& [serial, c] : conns) {
            if (c->state != Conn::State::kActive || !c->barrier) continue;
            c->awaiting_slot = true;
            round_members.push_back(c.get());
            ++outstanding_slot;
            send(*c, msg);
        }
        stage = Stage::kSlotRound;
        wait_started = SteadyClock::now();
    }

    bool pending_agree() const {
        const proto::SlotDone* first = nullptr;
        for (const Conn* c : round_members) {
            if (c->role != proto::Role::kClock) continue;
            if (!first)
                first = &c->last_done;
            else if (c->last_done.pending_tx_count != first->pending_tx_count ||
                     c->last_done.pending_digest != first->pending_digest)
                return false;
        }
        return true;
    }

    void slot_round_done() {
        if (slot_phase == proto::SlotPhase::kSync) {
            ++sync_rounds;
            const bool agreed = pending_agree();
            if (agreed || slot_attempt + 1 >= scenario.clock.max_sync_attempts) {
                pending_agreed = agreed;
                if (!agreed)
                    log("slot " + std::to_string(slot_number) + ": mempools still differ after " +
                        std::to_string(sync_rounds) + " sync rounds; sealing anyway");
                start_slot_round(proto::SlotPhase::kSeal, 0);
            } else if (scenario.clock.sync_retry_ms > 0) {
                stage = Stage::kSyncRetry;
                tick_timer.expires_after(std::chrono::milliseconds(scenario.clock.sync_retry_ms));
                tick_timer.async_wait([this](const asio::error_code& ec) {
                    if (ec || phase != Phase::kRunning || stage != Stage::kSyncRetry) return;
                    start_slot_round(proto::SlotPhase::kSync, slot_attempt + 1);
                    pump();
                });
            } else {
                start_slot_round(proto::SlotPhase::kSync, slot_attempt + 1);
            }
            return;
        }
        // Seal round answered by everyone.
        proto::SlotReport report;
        report.slot_number = slot_number;
        report.sync_attempts = sync_rounds;
        report.pending_agreed = pending_agreed ? 1 : 0;
        bool heads_agree = true;
        bool have_head = false;
        for (const Conn* c : round_members) {
            if (c->role != proto::Role::kClock) continue;
            if (!have_head) {
                report.head_hash = c->last_done.head_hash;
                have_head = true;
            } else if (c->last_done.head_hash != report.head_hash) {
                heads_agree = false;
            }
        }
        report.heads_agree = heads_agree ? 1 : 0;
        ++summary.slots;
        if (!heads_agree || !pending_agreed) {
            ++summary.slot_disagreements;
            if (!heads_agree) log("slot " + std::to_string(slot_number) + ": clock clients report different heads");
        }
        broadcast_control(report);
        stage = Stage::kIdle;
    }

    void apply_confirms() {
        while (!pending_confirms.empty()) {
            const uint32_t id = pending_confirms.front();
            pending_confirms.pop_front();
            if (auto r = world.confirm_landmark(id); !r) {
                log("ConfirmLandmark " + std::to_string(id) + " rejected: " + std::string(to_string(r.error())) +
                    at_tick());
                broadcast_control(
                    proto::LandmarkEvent{world.tick(), proto::LandmarkEventKind::kRejected, id, 0, 0.0, 0.0});
            }
        }
        drain_events();
    }

    void drain_events() {
        const auto& events = world.events();
        if (events.empty()) return;
        if (truth) truth->events(world, events);
        for (const WorldEvent& e : events) {
            proto::LandmarkEvent le;
            le.tick = e.tick;
            le.kind = static_cast<proto::LandmarkEventKind>(static_cast<uint8_t>(e.kind));
            le.landmark_id = e.landmark_id;
            le.index = e.index;
            le.x_m = e.position.x_m;
            le.y_m = e.position.y_m;
            broadcast_control(le);
        }
        world.clear_events();
    }

    void sense_and_send() {
        world.sense_all(readings);
        if (lockstep) {
            std::fill(commands.begin(), commands.end(), Velocity{});
            outstanding_commands = 0;
        }
        for (uint32_t id = 0; id < robots.size(); ++id) {
            Conn* c = robots[id];
            if (!c) continue;
            const SensorReading& r = readings[id];
            frame.tick = r.tick;
            frame.odometry_linear_mps = r.odometry.linear_mps;
            frame.odometry_angular_radps = r.odometry.angular_radps;
            frame.position_x_m = r.position.x_m;
            frame.position_y_m = r.position.y_m;
            frame.position_yaw_rad = r.position.yaw_rad;
            frame.flags = static_cast<uint8_t>((r.in_scrutable ? proto::kFrameInScrutable : 0) |
                                               (r.collided ? proto::kFrameCollided : 0));
            frame.landmarks.resize(r.landmarks.size());
            for (size_t k = 0; k < r.landmarks.size(); ++k) {
                const LandmarkReading& l = r.landmarks[k];
                frame.landmarks[k] = {l.landmark_id, l.dx_m, l.dy_m, static_cast<uint8_t>(l.scrutable ? 1 : 0)};
            }
            proto::append_frame(c->pending, frame);
            if (lockstep) {
                c->awaiting_command = true;
                ++outstanding_commands;
            }
            after_append(*c);
        }
        stage = Stage::kCommands;
        wait_started = SteadyClock::now();
    }

    void finish_tick() {
        world.step(commands);
        drain_events();
        if (truth) truth->sample(world, world.tick() == scenario.time.duration_ticks);
        summary.ticks = world.tick();
    }

    void on_realtime_tick() {
        if (phase != Phase::kRunning) return;
        if (stop_requested) return end(stop_reason);
        if (rt_fired > 0) finish_tick();
        ++rt_fired;
        const uint64_t t = world.tick();
        if (t >= scenario.time.duration_ticks) return end(proto::EndReason::kCompleted);
        if (t > 0 && t % ticks_per_slot == 0) {
            // Realtime: nodes seal by their own clocks; Slot is only a notification.
            const proto::Slot msg{t / ticks_per_slot, scenario.sim_time_ms(t), t, proto::SlotPhase::kSeal, 0};
            for (auto& [serial, c] : conns)
                if (c->state == Conn::State::kActive && c->barrier) send(*c, msg);
        }
        apply_confirms();
        sense_and_send();
        const uint64_t ns = rt_fired * 1'000'000'000ULL / scenario.time.tick_rate_hz;
        tick_timer.expires_at(rt_start + std::chrono::nanoseconds(ns));
        tick_timer.async_wait([this](const asio::error_code& ec) {
            if (!ec) on_realtime_tick();
        });
    }

    // Lockstep: closes clients that keep the run waiting longer than clock.tick_timeout_ms.
    void start_watchdog() {
        const uint32_t timeout_ms = scenario.clock.tick_timeout_ms;
        if (timeout_ms == 0) return;
        const auto period = std::chrono::milliseconds(std::clamp<uint32_t>(timeout_ms / 10, 1, 500));
        watchdog.expires_after(period);
        watchdog.async_wait([this, timeout_ms](const asio::error_code& ec) {
            if (ec || phase != Phase::kRunning) return;
            const bool waiting = (stage == Stage::kCommands && outstanding_commands > 0) ||
                                 (stage == Stage::kSlotRound && outstanding_slot > 0);
            if (waiting && SteadyClock::now() - wait_started > std::chrono::milliseconds(timeout_ms)) {
                std::vector<ConnPtr> late;
                for (auto& [serial, c] : conns)
                    if (c->state == Conn::State::kActive && (c->awaiting_command || c->awaiting_slot))
                        late.push_back(c);
                for (auto& c : late)
                    drop(*c, proto::ErrorCode::kTimeout,
                         std::string(c->awaiting_command ? "no Command" : "no SlotDone") + " within " +
                             std::to_string(timeout_ms) + " ms");
                schedule_pump();
            }
            start_watchdog();
        });
    }

    void end(proto::EndReason reason) {
        if (phase == Phase::kEnded) return;
        phase = Phase::kEnded;
        summary.reason = reason;
        summary.ticks = world.tick();
        log("run ended: " + std::string(proto::to_string(reason)) + at_tick());
        if (truth) {
            drain_events();
            truth->sample(world, true);
            truth->end(world, reason);
            summary.truth_ok = truth->flush();
            truth_file.close();
            if (!summary.truth_ok || truth_file.fail()) {
                summary.truth_ok = false;
                log("writing the ground truth failed: " + opts.truth_path);
            }
        }
        asio::error_code ignored;
        acceptor.close(ignored);
        signals.cancel(ignored);
        watchdog.cancel();
        tick_timer.cancel();
        connect_timer.cancel();
        accept_retry_timer.cancel();
        flush_limited_log();
        const proto::RunEnded msg{reason, world.tick()};
        std::vector<ConnPtr> all;
        for (auto& [serial, c] : conns) all.push_back(c);
        for (auto& c : all) {
            if (c->state == Conn::State::kActive) {
                send(*c, msg);
                close_after_flush(*c);
            } else if (c->state == Conn::State::kHello) {
                finalize(*c);
            }
        }
        if (conns.empty()) {
            io.stop();
        } else {
            grace_timer.expires_after(kCloseGrace);
            grace_timer.async_wait([this](const asio::error_code& ec) {
                if (!ec) io.stop();
            });
        }
    }

    Scenario scenario;
    ServerOptions opts;
    World world;
    std::string scenario_json;

    asio::io_context io{1};
    tcp::acceptor acceptor;
    asio::signal_set signals;
    asio::steady_timer watchdog;
    asio::steady_timer tick_timer;
    asio::steady_timer connect_timer;
    asio::steady_timer grace_timer;
    asio::steady_timer accept_retry_timer;

    std::map<uint64_t, ConnPtr> conns;  // serial order: deterministic iteration
    std::set<uint64_t> pending;         // serials of the connections still waiting for their Hello, oldest first
    uint64_t next_serial = 1;
    std::vector<Conn*> robots;  // by robot id; nullptr when not connected
    std::vector<Conn*> clocks;  // by robot id: its node's authenticated clock connection; nullptr when none
    std::map<Address, uint32_t> address_index;  // robot address -> robot id (authentication)
    size_t active_clients = 0;                  // connections that completed their Hello
    SteadyClock::time_point limited_window_start;
    uint32_t limited_lines = 0;
    uint64_t limited_suppressed = 0;

    std::ofstream truth_file;
    std::unique_ptr<TruthWriter> truth;

    Phase phase = Phase::kWaiting;
    Stage stage = Stage::kIdle;
    std::vector<SensorReading> readings;
    std::vector<Velocity> commands;
    size_t outstanding_commands = 0;
    proto::SensorFrame frame;

    uint64_t ticks_per_slot;
    bool lockstep;
    uint32_t max_clients;
    uint64_t barrier_tick = 0;
    uint64_t slot_number = 0;
    proto::SlotPhase slot_phase = proto::SlotPhase::kSync;
    uint32_t slot_attempt = 0;
    uint32_t sync_rounds = 0;
    bool pending_agreed = true;
    size_t outstanding_slot = 0;
    std::vector<Conn*> round_members;

    std::deque<uint32_t> pending_confirms;
    bool stop_requested = false;
    proto::EndReason stop_reason = proto::EndReason::kStopped;
    bool pumping = false;
    bool pump_posted = false;
    SteadyClock::time_point wait_started;
    SteadyClock::time_point rt_start;
    uint64_t rt_fired = 0;
    RunSummary summary;
};

Server::Server(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Server::~Server() = default;

Result<std::unique_ptr<Server>> Server::create(const Scenario& scenario, ServerOptions options) {
    if (auto v = validate(scenario); !v) return fail(v.error());
    if (options.auth.required) {
        const auto& list = options.auth.robot_addresses;
        if (list.size() < scenario.robot_count())
            return fail_msg("the robot address list has " + std::to_string(list.size()) +
                            " addresses, fewer than the scenario's " + std::to_string(scenario.robot_count()) +
                            " robots");
        std::set<Address> seen(list.begin(), list.end());
        if (seen.size() != list.size()) return fail_msg("the robot address list names an address twice");
    }
    if (options.max_pending_clients == 0) return fail_msg("max_pending_clients must be at least 1");
    auto config = make_world_config(scenario);
    if (!config) return fail(config.error());
    auto world = World::create(std::move(*config));
    if (!world) return fail_msg("world: " + std::string(to_string(world.error())));
    auto impl = std::make_unique<Impl>(scenario, std::move(options), std::move(*world));
    Impl& s = *impl;

    if (!s.opts.truth_path.empty()) {
        const auto format = truth_format_for_path(s.opts.truth_path);
        if (!format)
            return fail_msg("truth output " + s.opts.truth_path + ": the file name must end in .csv or .jsonl");
        s.truth_file.open(s.opts.truth_path, std::ios::binary | std::ios::trunc);
        if (!s.truth_file) return fail_msg("truth output " + s.opts.truth_path + ": cannot open for writing");
        const uint64_t every = s.opts.sample_every ? s.opts.sample_every : scenario.truth.sample_every;
        s.truth = std::make_unique<TruthWriter>(s.truth_file, *format, s.scenario, every);
        s.truth->header(s.world);
    }
    s.drain_events();  // the initial placements (nobody listens yet except the truth file)
    if (s.truth) s.truth->sample(s.world, true);

    asio::error_code ec;
    const auto address = asio::ip::make_address(s.opts.host, ec);
    if (ec) return fail_msg("listen address " + s.opts.host + ": " + ec.message());
    const tcp::endpoint endpoint(address, s.opts.port);
    s.acceptor.open(endpoint.protocol(), ec);
    if (!ec) s.acceptor.set_option(tcp::acceptor::reuse_address(true), ec);
    if (!ec) s.acceptor.bind(endpoint, ec);
    if (!ec) s.acceptor.listen(asio::socket_base::max_listen_connections, ec);
    if (ec)
        return fail_msg("cannot listen on " + s.opts.host + ":" + std::to_string(s.opts.port) + ": " + ec.message());
    if (s.opts.handle_signals) {
        // Installed here, before the caller announces the port, so that a signal sent right after the
        // announcement is queued for run() instead of killing the process.
        s.signals.add(SIGINT, ec);
        if (!ec) s.signals.add(SIGTERM, ec);
        if (ec) return fail_msg("cannot install signal handlers: " + ec.message());
    }
    return std::unique_ptr<Server>(new Server(std::move(impl)));
}

uint16_t Server::port() const noexcept {
    asio::error_code ec;
    const auto ep = impl_->acceptor.local_endpoint(ec);
    return ec ? 0 : ep.port();
}

RunSummary Server::run() {
    Impl& s = *impl_;
    if (s.opts.handle_signals) {
        s.signals.async_wait([&s](const asio::error_code& ec, int signo) {
            if (ec) return;
            s.log(std::string("received ") + (signo == SIGINT ? "SIGINT" : "SIGTERM") + "; shutting down");
            s.request_end(proto::EndReason::kInterrupted);
        });
    }
    s.start_accept();
    if (s.scenario.clock.connect_timeout_ms > 0) {
        s.connect_timer.expires_after(std::chrono::milliseconds(s.scenario.clock.connect_timeout_ms));
        s.connect_timer.async_wait([&s](const asio::error_code& ec) {
            if (ec || s.phase != Impl::Phase::kWaiting) return;
            std::string missing;
            for (uint32_t id = 0; id < s.robots.size(); ++id)
                if (!s.robots[id]) missing += (missing.empty() ? "" : ", ") + std::to_string(id);
            s.log("not every client connected within " + std::to_string(s.scenario.clock.connect_timeout_ms) +
                  " ms (missing robots: " + (missing.empty() ? "none" : missing) + "; barrier clients " +
                  std::to_string(s.barrier_participants()) + " of " + std::to_string(s.scenario.clock.clock_clients) +
                  ")");
            s.end(proto::EndReason::kConnectTimeout);
        });
    }
    s.io.run();
    if (s.phase != Impl::Phase::kEnded) s.end(proto::EndReason::kInterrupted);
    return s.summary;
}

void Server::request_stop() {
    asio::post(impl_->io, [s = impl_.get()] { s->request_end(proto::EndReason::kStopped); });
}

}  // namespace swarm::sim
