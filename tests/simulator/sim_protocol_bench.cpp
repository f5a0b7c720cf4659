// Lockstep through the protocol: the server in-process, N trivial robot controllers connected over loopback.
// Reports ticks per second from the first frame to RunEnded.
//
//   sim_protocol_bench [robots=100] [ticks=2000]
//
// Each controller runs on its own thread with the blocking client, as N controller processes would.
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <thread>
#include <vector>

#include "simulator/protocol/client.hpp"
#include "simulator/sim/server.hpp"

using namespace swarm::sim;
namespace proto = swarm::sim::protocol;

namespace {

std::atomic<int64_t> g_first_frame_ns{0};
std::atomic<int> g_failures{0};

int64_t now_ns() {
    return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch())
        .count();
}

proto::Command answer(const proto::SensorFrame& f) {
    if (f.tick == 0) {
        int64_t expected = 0;
        g_first_frame_ns.compare_exchange_strong(expected, now_ns());
    }
    const double turn = (f.flags & proto::kFrameCollided) ? 2.0 : 0.2;
    return proto::Command{f.tick, 0.15, turn};
}

// Handles one message; returns false when the robot is done (RunEnded or an error).
bool handle(proto::Client& c, const proto::Message& m) {
    if (std::holds_alternative<proto::RunEnded>(m)) return false;
    if (const auto* f = std::get_if<proto::SensorFrame>(&m)) {
        if (!c.send(answer(*f))) {
            ++g_failures;
            return false;
        }
    }
    return true;
}

void one_robot(proto::Client c) {
    for (;;) {
        auto m = c.receive(30000);
        if (!m) {
            ++g_failures;
            return;
        }
        if (!handle(c, *m)) return;
    }
}

}  // namespace

int main(int argc, char** argv) {
    const uint32_t robots = argc > 1 ? static_cast<uint32_t>(std::strtoul(argv[1], nullptr, 10)) : 100;
    const uint64_t ticks = argc > 2 ? std::strtoull(argv[2], nullptr, 10) : 2000;

    Scenario s;
    s.name = "protocol-bench";
    s.arena.width_m = 8.0;
    s.arena.height_m = 8.0;
    s.robots.low_drift = robots * 2 / 3;
    s.robots.high_drift = robots - s.robots.low_drift;
    s.landmarks.count = 10;
    s.time.duration_ticks = ticks;
    if (auto v = validate(s); !v) {
        std::fprintf(stderr, "scenario: %s\n", v.error().message.c_str());
        return 1;
    }
    auto server = Server::create(s, ServerOptions{});
    if (!server) {
        std::fprintf(stderr, "server: %s\n", server.error().message.c_str());
        return 1;
    }
    const uint16_t port = (*server)->port();
    RunSummary summary;
    std::thread sim([&] { summary = (*server)->run(); });

    // Connect everybody first (the run starts when the last robot says Hello).
    std::vector<proto::Client> clients;
    for (uint32_t id = 0; id < robots; ++id) {
        auto c = proto::Client::connect("127.0.0.1", port);
        if (!c || !c->handshake(proto::Role::kRobot, id)) {
            std::fprintf(stderr, "robot %u could not connect\n", id);
            return 1;
        }
        clients.push_back(std::move(*c));
    }
    std::vector<std::thread> threads;
    for (auto& c : clients) threads.emplace_back(one_robot, std::move(c));
    for (auto& t : threads) t.join();
    const int64_t t_end = now_ns();
    sim.join();
    const double run_s = static_cast<double>(t_end - g_first_frame_ns.load()) / 1e9;
    std::printf("robots=%u ticks=%llu end=%s failures=%d run_s=%.3f ticks_per_s=%.1f frames_per_s=%.0f\n", robots,
                static_cast<unsigned long long>(summary.ticks), std::string(proto::to_string(summary.reason)).c_str(),
                g_failures.load(), run_s, static_cast<double>(summary.ticks) / run_s,
                static_cast<double>(summary.ticks) * robots / run_s);
    return g_failures.load() == 0 && summary.reason == proto::EndReason::kCompleted ? 0 : 1;
}
