#pragma once
/// The swarm-sim server: owns the world of one run, listens on loopback TCP for robot controllers, node clock feeds
/// and the launcher (simulator/protocol/PROTOCOL.md), drives the ticks in lockstep or realtime mode and writes the
/// ground truth.
///
/// Single-threaded inside: run() executes everything on the calling thread (one Asio io_context). Malformed input
/// from a client closes that client with a logged reason; it never stops the simulator.

#include <cstdint>
#include <memory>
#include <ostream>
#include <string>

#include "simulator/protocol/messages.hpp"
#include "simulator/scenario/scenario.hpp"
#include "vm/base/result.hpp"

namespace swarm::sim {

struct ServerOptions {
    std::string host = "127.0.0.1";  ///< listen address (loopback by default; the protocol has no authentication)
    uint16_t port = 0;               ///< 0: an ephemeral port, see Server::port()
    std::string truth_path;          ///< ground-truth file (.csv or .jsonl); empty: none
    uint64_t sample_every = 0;       ///< 0: the scenario's truth.sample_every
    bool handle_signals = false;     ///< SIGINT / SIGTERM end the run cleanly (EndReason::kInterrupted)
    std::ostream* log = nullptr;     ///< human-readable log lines; nullptr: silent. Must outlive the server.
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
    /// the world cannot be built, the truth path has no .csv/.jsonl extension or cannot be opened, or the address
    /// cannot be bound. The scenario must be valid (validate()).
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
