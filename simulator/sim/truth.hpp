#pragma once
/// Ground-truth output of a run: robot poses and landmark positions (every `sample_every` ticks and at the end),
/// every landmark event (placed, confirmed, removed) and robot disconnection, as CSV or JSONL. Rows come in the
/// order things happened. Numbers are written with exactly six decimals by integer arithmetic, so the same run
/// gives a byte-identical file. The formats are documented in simulator/README.md.

#include <cstdint>
#include <optional>
#include <ostream>
#include <string>
#include <string_view>

#include "simulator/protocol/messages.hpp"
#include "simulator/scenario/scenario.hpp"
#include "simulator/world/world.hpp"

namespace swarm::sim {

enum class TruthFormat : uint8_t { kCsv, kJsonl };

/// kCsv for a path ending in ".csv", kJsonl for ".jsonl"; nullopt otherwise.
std::optional<TruthFormat> truth_format_for_path(std::string_view path) noexcept;

/// `v` rounded to the nearest multiple of 1e-6 and written with six decimals ("-0.500000", "12.000001"); values
/// that round to zero print as "0.000000". Non-finite values print as "nan". Deterministic, locale-free.
std::string format_fixed6(double v);

/// Writes ground truth to a stream. Not thread-safe. Output is buffered; call flush() (the destructor does not).
class TruthWriter {
  public:
    /// `out` must outlive the writer. `sample_every` >= 1.
    TruthWriter(std::ostream& out, TruthFormat format, const Scenario& scenario, uint64_t sample_every);

    /// The file header (CSV column names; JSONL a "header" record with the run parameters and robot types).
    void header(const World& world);
    /// One record per event, in order.
    void events(const World& world, std::span<const WorldEvent> events);
    /// A robot lost its controller at `tick`.
    void robot_disconnected(const World& world, uint64_t tick, uint32_t robot_id);
    /// A sample (every robot pose, every landmark) at the world's current tick, when that tick is a multiple of
    /// sample_every or `force` is set, and only once per tick. Returns true when it wrote one.
    bool sample(const World& world, bool force = false);
    /// The closing record ("end", with the reason and final tick).
    void end(const World& world, protocol::EndReason reason);

    /// Hands buffered output to the stream and flushes it. Returns false when the stream failed.
    bool flush();

  private:
    void maybe_spill();
    uint64_t time_ms(uint64_t tick) const { return scenario_.sim_time_ms(tick); }

    std::ostream& out_;
    TruthFormat format_;
    const Scenario& scenario_;
    uint64_t sample_every_;
    std::optional<uint64_t> last_sample_tick_;
    std::string buf_;
};

}  // namespace swarm::sim
