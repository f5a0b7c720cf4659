#include "simulator/sim/truth.hpp"

#include <cmath>
#include <cstdio>

namespace swarm::sim {

std::optional<TruthFormat> truth_format_for_path(std::string_view path) noexcept {
    auto ends_with = [&](std::string_view suffix) {
        return path.size() > suffix.size() && path.substr(path.size() - suffix.size()) == suffix;
    };
    if (ends_with(".csv")) return TruthFormat::kCsv;
    if (ends_with(".jsonl")) return TruthFormat::kJsonl;
    return std::nullopt;
}

std::string format_fixed6(double v) {
    if (!std::isfinite(v) || std::fabs(v) > 9.0e12) return "nan";
    const long long micro = std::llround(v * 1e6);
    const unsigned long long mag =
        micro < 0 ? static_cast<unsigned long long>(-micro) : static_cast<unsigned long long>(micro);
    char buf[40];
    std::snprintf(buf, sizeof buf, "%s%llu.%06llu", micro < 0 ? "-" : "", mag / 1000000ULL, mag % 1000000ULL);
    return buf;
}

namespace {
constexpr size_t kSpillBytes = 1 << 20;

void append_u64(std::string& s, uint64_t v) {
    s += std::to_string(v);
}
}  // namespace

TruthWriter::TruthWriter(std::ostream& out, TruthFormat format, const Scenario& scenario, uint64_t sample_every)
    : out_(out), format_(format), scenario_(scenario), sample_every_(sample_every == 0 ? 1 : sample_every) {}

void TruthWriter::header(const World& world) {
    if (format_ == TruthFormat::kCsv) {
        buf_ += "tick,time_ms,record,id,index,x_m,y_m,yaw_rad\n";
        return;
    }
    // The header's strings are the scenario name and fixed identifiers; the name is escaped minimally (quotes,
    // backslashes, control characters) so the line stays valid JSON.
    std::string name;
    for (char c : scenario_.name) {
        if (c == '"' || c == '\\') {
            name += '\\';
            name += c;
        } else if (static_cast<unsigned char>(c) < 0x20) {
            char esc[8];
            std::snprintf(esc, sizeof esc, "\\u%04x", static_cast<unsigned>(static_cast<unsigned char>(c)));
            name += esc;
        } else {
            name += c;
        }
    }
    buf_ += "{\"record\":\"header\",\"version\":1,\"scenario\":\"" + name + "\",\"seed\":";
    append_u64(buf_, scenario_.seed);
    buf_ += ",\"tick_rate_hz\":";
    append_u64(buf_, scenario_.time.tick_rate_hz);
    buf_ += ",\"duration_ticks\":";
    append_u64(buf_, scenario_.time.duration_ticks);
    buf_ += ",\"sample_every\":";
    append_u64(buf_, sample_every_);
    buf_ += ",\"arena\":{\"width_m\":" + format_fixed6(world.config().walls.width_m()) +
            ",\"height_m\":" + format_fixed6(world.config().walls.height_m()) + "},\"robots\":[";
    bool first = true;
    for (const RobotState& r : world.robots()) {
        buf_ += first ? "" : ",";
        first = false;
        buf_ += "{\"id\":" + std::to_string(r.id) + ",\"type\":\"" + std::string(to_string(r.type)) + "\"}";
    }
    buf_ += "]}\n";
}

void TruthWriter::events(const World& world, std::span<const WorldEvent> events) {
    (void)world;
    for (const WorldEvent& e : events) {
        const std::string kind(to_string(e.kind));
        if (format_ == TruthFormat::kCsv) {
            buf_ += std::to_string(e.tick) + "," + std::to_string(time_ms(e.tick)) + "," + kind + "," +
                    std::to_string(e.landmark_id) + "," + std::to_string(e.index) + "," +
                    format_fixed6(e.position.x_m) + "," + format_fixed6(e.position.y_m) + ",\n";
        } else {
            buf_ += "{\"record\":\"" + kind + "\",\"tick\":" + std::to_string(e.tick) +
                    ",\"time_ms\":" + std::to_string(time_ms(e.tick)) + ",\"id\":" + std::to_string(e.landmark_id) +
                    ",\"index\":" + std::to_string(e.index) + ",\"x_m\":" + format_fixed6(e.position.x_m) +
                    ",\"y_m\":" + format_fixed6(e.position.y_m) + "}\n";
        }
    }
    maybe_spill();
}

void TruthWriter::robot_disconnected(const World& world, uint64_t tick, uint32_t robot_id) {
    (void)world;
    if (format_ == TruthFormat::kCsv) {
        buf_ += std::to_string(tick) + "," + std::to_string(time_ms(tick)) + ",robot_disconnected," +
                std::to_string(robot_id) + ",,,,\n";
    } else {
        buf_ += "{\"record\":\"robot_disconnected\",\"tick\":" + std::to_string(tick) +
                ",\"time_ms\":" + std::to_string(time_ms(tick)) + ",\"id\":" + std::to_string(robot_id) + "}\n";
    }
}

bool TruthWriter::sample(const World& world, bool force) {
    const uint64_t tick = world.tick();
    if (last_sample_tick_ && *last_sample_tick_ == tick) return false;
    if (!force && tick % sample_every_ != 0) return false;
    last_sample_tick_ = tick;
    const std::string t = std::to_string(tick);
    const std::string ms = std::to_string(time_ms(tick));
    if (format_ == TruthFormat::kCsv) {
        const std::string prefix = t + "," + ms + ",";
        for (const RobotState& r : world.robots()) {
            buf_ += prefix;
            buf_ += "robot,";
            buf_ += std::to_string(r.id);
            buf_ += ",,";
            buf_ += format_fixed6(r.pose.x_m);
            buf_ += ',';
            buf_ += format_fixed6(r.pose.y_m);
            buf_ += ',';
            buf_ += format_fixed6(r.pose.yaw_rad);
            buf_ += '\n';
        }
        for (const Landmark& lm : world.landmarks()) {
            buf_ += prefix + "landmark," + std::to_string(lm.id) + "," + std::to_string(lm.index) + "," +
                    format_fixed6(lm.position.x_m) + "," + format_fixed6(lm.position.y_m) + ",\n";
        }
    } else {
        buf_ += "{\"record\":\"sample\",\"tick\":" + t + ",\"time_ms\":" + ms + ",\"robots\":[";
        bool first = true;
        for (const RobotState& r : world.robots()) {
            buf_ += first ? "{\"id\":" : ",{\"id\":";
            first = false;
            buf_ += std::to_string(r.id);
            buf_ += ",\"x_m\":";
            buf_ += format_fixed6(r.pose.x_m);
            buf_ += ",\"y_m\":";
            buf_ += format_fixed6(r.pose.y_m);
            buf_ += ",\"yaw_rad\":";
            buf_ += format_fixed6(r.pose.yaw_rad);
            buf_ += '}';
        }
        buf_ += "],\"landmarks\":[";
        first = true;
        for (const Landmark& lm : world.landmarks()) {
            buf_ += first ? "{\"id\":" : ",{\"id\":";
            first = false;
            buf_ += std::to_string(lm.id) + ",\"index\":" + std::to_string(lm.index) +
                    ",\"x_m\":" + format_fixed6(lm.position.x_m) + ",\"y_m\":" + format_fixed6(lm.position.y_m) +
                    ",\"confirmed\":" + (lm.confirmed ? "true" : "false") + "}";
        }
        buf_ += "]}\n";
    }
    maybe_spill();
    return true;
}

void TruthWriter::end(const World& world, protocol::EndReason reason) {
    const uint64_t tick = world.tick();
    const std::string r(protocol::to_string(reason));
    if (format_ == TruthFormat::kCsv) {
        buf_ += std::to_string(tick) + "," + std::to_string(time_ms(tick)) + ",end,,,,,\n";
    } else {
        buf_ += "{\"record\":\"end\",\"tick\":" + std::to_string(tick) +
                ",\"time_ms\":" + std::to_string(time_ms(tick)) + ",\"reason\":\"" + r + "\"}\n";
    }
}

void TruthWriter::maybe_spill() {
    if (buf_.size() >= kSpillBytes) {
        out_.write(buf_.data(), static_cast<std::streamsize>(buf_.size()));
        buf_.clear();
    }
}

bool TruthWriter::flush() {
    if (!buf_.empty()) out_.write(buf_.data(), static_cast<std::streamsize>(buf_.size()));
    buf_.clear();
    out_.flush();
    return static_cast<bool>(out_);
}

}  // namespace swarm::sim
