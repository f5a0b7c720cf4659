#include "robots/runtime/setup.hpp"

#include <nlohmann/json.hpp>

#include "robots/common/rng.hpp"

namespace swarm::robots {

namespace {

using nlohmann::json;

const json& at(const json& j, const char* key, const std::string& path) {
    if (!j.is_object() || !j.contains(key)) throw std::runtime_error(path + key + ": missing");
    return j.at(key);
}

double number(const json& j, const char* key, const std::string& path) {
    const json& v = at(j, key, path);
    if (!v.is_number()) throw std::runtime_error(path + key + ": not a number");
    return v.get<double>();
}

SensorNoise noise_of(const json& n, const std::string& path) {
    SensorNoise s;
    s.position_m = number(n, "position_m", path);
    s.heading_rad = number(n, "heading_rad", path);
    s.odometry_linear_mps = number(n, "odometry_linear_mps", path);
    s.odometry_angular_radps = number(n, "odometry_angular_radps", path);
    s.landmark_visible_m = number(n, "landmark_visible_m", path);
    s.landmark_scrutable_m = number(n, "landmark_scrutable_m", path);
    return s;
}

}  // namespace

Result<RobotSetup> setup_from_scenario(std::string_view scenario_json, RobotKind kind, uint64_t seed,
                                       const ControllerOverrides& overrides) {
    try {
        const json s = json::parse(scenario_json);
        RobotSetup out;
        out.kind = kind;
        if (s.contains("name") && s.at("name").is_string()) out.scenario_name = s.at("name").get<std::string>();
        const json& robots = at(s, "robots", "");
        const json& noise = at(robots, "noise", "robots.");
        out.noise = noise_of(at(noise, std::string(to_string(kind)).c_str(), "robots.noise."),
                             "robots.noise." + std::string(to_string(kind)) + ".");
        const json& landmarks = at(s, "landmarks", "");
        SensorRanges ranges;
        ranges.visible_range_m = number(landmarks, "visible_range_m", "landmarks.");
        ranges.scrutable_range_m = number(landmarks, "scrutable_range_m", "landmarks.");
        const json& arena = at(s, "arena", "");
        const json& time = at(s, "time", "");
        const json& controller = at(s, "controller", "");
        const json& chain = at(s, "chain", "");
        const json& body = at(robots, "body", "robots.");

        out.tick_rate_hz = static_cast<uint32_t>(number(time, "tick_rate_hz", "time."));
        if (out.tick_rate_hz == 0) throw std::runtime_error("time.tick_rate_hz: must be >= 1");
        out.chain_enabled = at(chain, "enabled", "chain.").get<bool>();
        out.contract = at(chain, "contract", "chain.").get<std::string>();
        out.communication_range_m = number(controller, "communication_range_m", "controller.");
        out.wmsr_discard = static_cast<uint32_t>(number(controller, "wmsr_discard", "controller."));

        RobotCoreConfig& c = out.core;
        c.kind = kind;
        c.ekf = ekf_config_for(out.noise, ranges);
        if (overrides.sensor_id_association) c.ekf.association = AssociationMode::kSensorId;
        c.fsm.scrutable_range_m = ranges.scrutable_range_m;
        c.fsm.bandit.epsilon = number(controller, "epsilon", "controller.");
        c.fsm.bandit.initial_q = number(controller, "initial_q", "controller.");
        c.landmark_memory_ticks = static_cast<uint32_t>(number(controller, "landmark_memory_ticks", "controller."));
        c.fresh_landmark_reports = at(controller, "fresh_landmark_reports", "controller.").get<bool>();
        c.fsm.min_landmark_observations =
            static_cast<uint32_t>(number(controller, "min_landmark_observations", "controller."));
        // W-MSR baseline (paper V-C): no chain, no rewards, both tasks with equal probability.
        if (!out.chain_enabled) c.fsm.bandit.policy = TaskPolicy::kEqualProbability;
        if (overrides.max_resubmits) c.fsm.max_resubmits = *overrides.max_resubmits;
        if (overrides.report_timeout_ticks) c.fsm.report_timeout_ticks = *overrides.report_timeout_ticks;
        if (overrides.scout_ticks) c.fsm.scout_ticks = *overrides.scout_ticks;
        if (overrides.free_space_walk_ticks) c.fsm.free_space_walk_ticks = *overrides.free_space_walk_ticks;
        if (overrides.task_timeout_ticks) c.fsm.task_timeout_ticks = *overrides.task_timeout_ticks;
        c.navigator.arena = Arena{0.0, 0.0, number(arena, "width_m", "arena."), number(arena, "height_m", "arena.")};
        const std::string navigation = at(controller, "navigation", "controller.").get<std::string>();
        if (navigation != "grf" && navigation != "random") {
            throw std::runtime_error("controller.navigation: '" + navigation + "' is neither grf nor random");
        }
        c.navigator.random_walk_only = navigation == "random";
        // Each robot cruises at its own speed in the scenario's range (earlier experiments: 7-18 cm/s).
        const double vmin = number(controller, "speed_min_mps", "controller.");
        const double vmax = number(controller, "speed_max_mps", "controller.");
        Rng rng(seed);
        c.navigator.controller.max_speed_mps = vmin + (vmax - vmin) * rng.fork(7).uniform01();
        c.navigator.controller.max_turn_radps = std::min(c.navigator.controller.max_turn_radps,
                                                         number(body, "max_angular_radps", "robots.body."));
        // Paper V-C: where confirmed landmarks stay put in the consensus set, robots freeze them in their maps. A
        // landmark that moves away, or leaves the consensus set to be localized again (the small arena), is not
        // pinned: the old place would mislead the filter, or be copied into the next reports.
        const bool relocates = at(landmarks, "relocate_on_confirm", "landmarks.").get<bool>();
        bool leaves_consensus = relocates;
        if (chain.contains("consensus_removal_blocks")) {
            const json& r = chain.at("consensus_removal_blocks");
            if (!r.is_number_unsigned() && !r.is_number_integer())
                throw std::runtime_error("chain.consensus_removal_blocks: must be an integer");
            leaves_consensus = r.get<int64_t>() > 0;
        }
        c.freeze_confirmed_landmarks = !relocates && !leaves_consensus;
        c.freeze_radius_m = number(chain, "cluster_radius_m", "chain.");
        return out;
    } catch (const std::exception& e) {
        return fail_msg(std::string("scenario: ") + e.what());
    }
}

Result<RobotKind> kind_from_scenario(std::string_view scenario_json, uint32_t id) {
    try {
        const json s = json::parse(scenario_json);
        uint64_t ld = 10, hd = 5, mal = 0;
        if (s.contains("robots")) {
            const json& r = s.at("robots");
            if (r.contains("low_drift")) ld = r.at("low_drift").get<uint64_t>();
            if (r.contains("high_drift")) hd = r.at("high_drift").get<uint64_t>();
            if (r.contains("malicious")) mal = r.at("malicious").get<uint64_t>();
        }
        if (id < ld) return RobotKind::kLowDrift;
        if (id < ld + hd) return RobotKind::kHighDrift;
        if (id < ld + hd + mal) return RobotKind::kMalicious;
        return fail_msg("robot id " + std::to_string(id) + " is out of range: the scenario has " +
                        std::to_string(ld + hd + mal) + " robots");
    } catch (const std::exception& e) {
        return fail_msg(std::string("scenario: ") + e.what());
    }
}

}  // namespace swarm::robots
