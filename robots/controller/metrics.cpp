#include "robots/controller/metrics.hpp"

#include <charconv>
#include <cmath>

namespace swarm::robots {

namespace {

class Row {
  public:
    explicit Row(std::ostream& out) : out_(out) {}
    ~Row() { out_ << '\n'; }
    Row(const Row&) = delete;
    Row& operator=(const Row&) = delete;

    Row& operator()(double v) {
        sep();
        if (std::isnan(v)) {
            out_ << "nan";
            return *this;
        }
        char buf[32];
        const auto res = std::to_chars(buf, buf + sizeof buf, v);
        out_.write(buf, res.ptr - buf);
        return *this;
    }
    Row& operator()(uint64_t v) {
        sep();
        out_ << v;
        return *this;
    }
    Row& operator()(int64_t v) {
        sep();
        out_ << v;
        return *this;
    }
    Row& operator()(std::string_view s) {
        sep();
        out_ << s;
        return *this;
    }

  private:
    void sep() {
        if (!first_) out_ << ',';
        first_ = false;
    }
    std::ostream& out_;
    bool first_ = true;
};

}  // namespace

void write_tick_header(std::ostream& out) {
    out << "tick,state,task,est_x_m,est_y_m,est_yaw_rad,true_x_m,true_y_m,true_yaw_rad,pose_error_m,yaw_error_rad,"
           "position_sigma_m,q_landmark,q_free_space,rewards_landmark,rewards_free_space,balance,reports_sent,"
           "landmarks_in_map,grf_points,v_mps,omega_radps\n";
}

void write_tick_row(std::ostream& out, const TickRecord& r) {
    Row{out}(r.tick)(to_string(r.state))(to_string(r.task))(r.estimate.x_m)(r.estimate.y_m)(r.estimate.yaw_rad)(
        r.truth.x_m)(r.truth.y_m)(r.truth.yaw_rad)(r.pose_error_m)(r.yaw_error_rad)(r.position_sigma_m)(r.q_landmark)(
        r.q_free_space)(r.rewards_landmark)(r.rewards_free_space)(r.balance)(r.reports_sent)(
        uint64_t{r.landmarks_in_map})(uint64_t{r.grf_points})(r.command.v_mps)(r.command.omega_radps);
}

void write_report_header(std::ostream& out) {
    out << "tick,request_id,x_um,y_um,task,chosen_task,attempt\n";
}

void write_report_row(std::ostream& out, const ReportRecord& r) {
    Row{out}(r.tick)(r.request.request_id)(r.request.x_um)(r.request.y_um)(to_string(r.request.task))(
        to_string(r.request.chosen_task))(uint64_t{r.request.attempt});
}

void write_reward_header(std::ostream& out) {
    out << "tick,report_id,task,amount\n";
}

void write_reward_row(std::ostream& out, const RewardRecord& r) {
    Row{out}(r.tick)(r.report_id)(r.attributed ? to_string(r.task) : std::string_view{"unknown"})(r.amount);
}

}  // namespace swarm::robots
