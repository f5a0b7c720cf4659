#include "robots/runtime/belief_board.hpp"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace swarm::robots {

BeliefBoard::BeliefBoard(std::string dir, uint32_t robot_id, uint32_t robot_count)
    : dir_(std::move(dir)), robot_id_(robot_id), robot_count_(robot_count) {}

std::string BeliefBoard::path_of(uint32_t id, uint64_t exchange) const {
    return dir_ + "/belief-" + std::to_string(id) + "-" + std::to_string(exchange % 2) + ".txt";
}

Result<void> BeliefBoard::publish(const PublishedBelief& belief) {
    std::error_code ec;
    if (!dir_made_) {
        std::filesystem::create_directories(dir_, ec);
        if (ec) return fail_msg("belief directory " + dir_ + ": " + ec.message());
        dir_made_ = true;
    }
    const std::string path = path_of(robot_id_, belief.exchange);
    const std::string tmp = path + ".tmp";
    {
        std::ofstream out(tmp, std::ios::trunc);
        if (!out) return fail_msg("cannot write " + tmp);
        out.precision(17);
        out << "v1 " << belief.robot_id << ' ' << belief.exchange << ' ' << belief.position.x_m << ' '
            << belief.position.y_m << ' ' << belief.landmarks.size() << '\n';
        for (const Point2& p : belief.landmarks) out << p.x_m << ' ' << p.y_m << '\n';
        if (!out.flush()) return fail_msg("cannot write " + tmp);
    }
    std::filesystem::rename(tmp, path, ec);
    if (ec) return fail_msg("cannot rename " + tmp + " to " + path + ": " + ec.message());
    return {};
}

std::vector<PublishedBelief> BeliefBoard::read(uint64_t exchange) const {
    std::vector<PublishedBelief> out;
    for (uint32_t id = 0; id < robot_count_; ++id) {
        if (id == robot_id_) continue;
        std::ifstream in(path_of(id, exchange));
        if (!in) continue;
        std::string tag;
        PublishedBelief b;
        size_t n = 0;
        if (!(in >> tag >> b.robot_id >> b.exchange >> b.position.x_m >> b.position.y_m >> n)) continue;
        if (tag != "v1" || b.robot_id != id || b.exchange != exchange || n > 4096) continue;
        bool ok = true;
        for (size_t i = 0; i < n && ok; ++i) {
            Point2 p;
            ok = static_cast<bool>(in >> p.x_m >> p.y_m);
            if (ok) b.landmarks.push_back(p);
        }
        if (ok) out.push_back(std::move(b));
    }
    return out;
}

}  // namespace swarm::robots
