#include "robots/runtime/outputs.hpp"

#include <charconv>
#include <cmath>
#include <filesystem>

namespace swarm::robots {

namespace {

/// Appends one comma-separated row; the destructor ends the line.
class CsvRow {
  public:
    explicit CsvRow(std::ostream& out) : out_(out) {}
    ~CsvRow() { out_ << '\n'; }
    CsvRow(const CsvRow&) = delete;
    CsvRow& operator=(const CsvRow&) = delete;

    CsvRow& num(double v) {
        sep();
        if (!std::isfinite(v)) {
            out_ << (std::isnan(v) ? "nan" : (v > 0 ? "inf" : "-inf"));
            return *this;
        }
        char buf[32];
        const auto res = std::to_chars(buf, buf + sizeof buf, v);
        out_.write(buf, res.ptr - buf);
        return *this;
    }
    CsvRow& u(uint64_t v) {
        sep();
        out_ << v;
        return *this;
    }
    CsvRow& i(int64_t v) {
        sep();
        out_ << v;
        return *this;
    }
    CsvRow& s(std::string_view v) {
        sep();
        // CSV without quoting: keep the separator out of free text.
        for (char c : v) out_ << (c == ',' || c == '\n' ? ';' : c);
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

std::string_view task_name(Task t) { return t == Task::kLandmark ? "landmark" : "free_space"; }

}  // namespace

Result<RunOutputs> RunOutputs::open(const std::string& dir, bool wmsr) {
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    if (ec) return fail_msg("output directory " + dir + ": " + ec.message());
    RunOutputs o;
    o.dir_ = dir;
    auto open_one = [&](std::ofstream& f, const char* name, const char* header) -> bool {
        f.open(dir + "/" + name, std::ios::trunc);
        if (!f) return false;
        if (header != nullptr) f << header;
        return true;
    };
    if (!open_one(o.ticks_, "ticks.csv", nullptr)) return fail_msg("cannot write " + dir + "/ticks.csv");
    write_tick_header(o.ticks_);
    if (!open_one(o.reports_, "reports.csv", "tick,request_id,attempt,x_um,y_um,task,chosen_task,nonce,tx_hash\n") ||
        !open_one(o.outcomes_, "outcomes.csv", "tick,request_id,status,report_id\n") ||
        !open_one(o.rewards_, "rewards.csv",
                  "tick,block_number,log_index,report_id,attributed,task,amount,report_status,q_landmark,q_free_space,"
                  "source\n") ||
        !open_one(o.chain_, "chain.csv", "tick,event,detail\n")) {
        return fail_msg("cannot write the CSV files in " + dir);
    }
    if (wmsr && !open_one(o.wmsr_, "wmsr.csv", "tick,landmark,own_x_m,own_y_m,merged_x_m,merged_y_m,peers\n")) {
        return fail_msg("cannot write " + dir + "/wmsr.csv");
    }
    return o;
}

void RunOutputs::tick(const TickRecord& r) { write_tick_row(ticks_, r); }

void RunOutputs::report(uint64_t tick, const ReportRequest& r, uint64_t nonce, const Hash& tx_hash) {
    CsvRow{reports_}.u(tick).u(r.request_id).u(r.attempt).i(r.x_um).i(r.y_um).s(task_name(r.task)).s(
        task_name(r.chosen_task)).u(nonce).s(tx_hash.hex());
}

void RunOutputs::outcome(uint64_t tick, const ReportOutcome& o) {
    CsvRow{outcomes_}.u(tick).u(o.request_id).s(o.status == ReportStatus::kIncluded ? "included" : "dropped").u(
        o.report_id);
}

void RunOutputs::reward(uint64_t tick, const CanonicalReward& r, double q_landmark, double q_free_space,
                        std::string_view source) {
    CsvRow{rewards_}.u(tick).u(r.block_number).u(r.log_index).u(r.report_id).u(r.chosen_task ? 1 : 0).s(
        r.chosen_task ? task_name(*r.chosen_task) : "none").num(r.amount).u(r.report_status).num(q_landmark).num(q_free_space).s(source);
}

void RunOutputs::chain_event(uint64_t tick, std::string_view event, std::string_view detail) {
    CsvRow{chain_}.u(tick).s(event).s(detail);
}

void RunOutputs::wmsr(uint64_t tick, uint32_t landmark, Point2 own, Point2 merged, uint32_t peers) {
    if (!wmsr_.is_open()) return;
    CsvRow{wmsr_}.u(tick).u(landmark).num(own.x_m).num(own.y_m).num(merged.x_m).num(merged.y_m).u(peers);
}

void RunOutputs::flush() {
    for (std::ofstream* f : {&ticks_, &reports_, &outcomes_, &rewards_, &chain_, &wmsr_}) {
        if (f->is_open()) f->flush();
    }
}

void RunOutputs::finish(const std::string& summary_json) {
    std::ofstream s(dir_ + "/summary.json", std::ios::trunc);
    s << summary_json << '\n';
    flush();
}

}  // namespace swarm::robots
