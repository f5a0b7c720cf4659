#pragma once
/// The swarm-sim command line (simulator/README.md lists the options and exit codes).

#include <ostream>

namespace swarm::sim {

/// Exit codes of swarm-sim.
enum class ExitCode : int {
    kOk = 0,              ///< the run completed, was stopped by a control client or by SIGINT/SIGTERM; --validate ok
    kRuntimeError = 1,    ///< cannot listen, cannot write the truth file
    kBadInput = 2,        ///< bad command line or scenario (the message names the field)
    kClientLost = 3,      ///< a robot or clock client disconnected or timed out and on_disconnect is "stop"
    kConnectTimeout = 4,  ///< not every client connected within clock.connect_timeout_ms
};

/// Parses the command line, loads and validates the scenario, and runs the simulator. `out` gets the
/// machine-readable lines (first "listening HOST:PORT", last "ended REASON tick=N"; the normalized scenario with
/// --print-scenario); `err` gets the log and error messages. Never throws. Returns an ExitCode value.
int sim_main(int argc, char** argv, std::ostream& out, std::ostream& err);

}  // namespace swarm::sim
