#pragma once
/// The swarm-sim server: owns the world of one run, listens on loopback TCP for robot controllers, node clock feeds
/// and the launcher (simulator/protocol/PROTOCOL.md), drives the ticks in lockstep or realtime mode and writes the
/// ground truth.
///
/// Single-threaded inside: run() executes everything on the calling thread (one Asio io_context). Malformed input
/// from a client, a failed authentication or a message its role may not send closes that client with a logged
/// reason; it never stops the simulator. Connections are capped (ServerOptions), and an unauthenticated client
/// takes no part in the run, so it can neither hold a lockstep tick nor end the run.

#include <cstdint>
#include <memory>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "simulator/protocol/auth.hpp"
#include "simulator/protocol/messages.hpp"
#include "simulator/scenario/scenario.hpp"
#include "vm/base/result.hpp"
#include "vm/base/types.hpp"

namespace swarm::sim {

/// Who may connect (PROTOCOL.md, "Authentication").
struct ClientAuth {
    /// false: every Hello is taken for what it claims and proofs are ignored (swarm-sim --no-auth, tests).
    bool required = false;
    /// When required: robot i's chain address at index i, at least one per robot of the scenario, all distinct
    /// (entries past the robots are nodes without a robot). A robot must sign its Hello with list[id]'s key, a clock
    /// client with the key of any listed address (one connection per address).
    std::vector<Address> robot_addresses;
    /// When required: the control secret. nullopt: no control client is accepted at all.
    std::optional<protocol::Secret> control_secret;
};

struct ServerOptions {
    std::string host = "127.0.0.1";  ///< listen address (loopback by default)
    uint16_t port = 0;               ///< 0: an ephemeral port, see Server::port()
    std::string truth_path;          ///< ground-truth file (.csv or .jsonl); empty: none
    uint64_t sample_every = 0;       ///< 0: the scenario's truth.sample_every
    bool handle_signals = false;     ///< SIGINT / SIGTERM end the run cleanly (EndReason::kInterrupted)
    std::ostream* log = nullptr;     ///< human-readable log lines; nullptr: silent. Must outlive the server.
    ClientAuth auth;                 ///< default: no authentication
    /// Connections that have not completed their Hello yet. When one more arrives the oldest of them is closed
    /// (ErrorNotice kBusy), so idle sockets can neither pile up nor lock honest clients out.
    uint32_t max_pending_clients = 64;
    /// Connections that completed their Hello (robots, clock and control clients together); a Hello beyond it is
    /// refused with kBusy. 0: two per robot (its controller and its node) plus clock.clock_clients plus 8.
    uint32_t max_clients = 0;
    /// A connection must send its Hello within this time of being accepted.
    uint32_t handshake_timeout_ms = 5000;
};

/// What a run did.
struct RunSummary {
    protocol::EndReason reason = protocol::EndReason::kCompleted;
    uint64_t ticks = 0;               ///< ticks simulated
    uint64_t slots = 0;               ///< slot barriers completed (lockstep with clock clients)
    uint64_t slot_disagreements = 0;  ///< slots whose heads or mempools did not agree
    uint64_t clients_lost = 0;        ///< robots / clock clients that disconnected or timed out while running
    bool truth_ok = true;             ///< false when writing the ground-truth file failed
};

class Server {
  public:
    /// Builds the world (seeded placement), opens the truth file and starts listening. Fails with a message when
    /// the world cannot be built, the truth path has no .csv/.jsonl extension or cannot be opened, the address
    /// cannot be bound, or options.auth is required with a robot address list that has fewer addresses than robots
    /// or an address twice. The scenario must be valid (validate()).
    static Result<std::unique_ptr<Server>> create(const Scenario& scenario, ServerOptions options);

    ~Server();
    Server(const Server&) = delete;
    Server& operator=(const Server&) = delete;

    /// The bound port (the chosen one when options.port was 0).
    uint16_t port() const noexcept;

    /// Waits for every robot (and scenario.clock.clock_clients barrier clients), runs the ticks and returns when the
    /// run ends (duration reached, Stop, signal, lost client under on_disconnect "stop", or connect timeout). Call
    /// once.
    RunSummary run();

    /// Ends the run as if a control client had sent Stop. Thread-safe; may be called before or during run().
    void request_stop();

    struct Impl;

  private:
    explicit Server(std::unique_ptr<Impl> impl);
    std::unique_ptr<Impl> impl_;
};

}  // namespace swarm::sim
