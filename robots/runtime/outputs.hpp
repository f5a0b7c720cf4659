#pragma once
/// The per-robot output files of one run, in the directory given by --out (issue 7: time series of pose error,
/// Q-values, chosen task, balance, reports sent and their rewards):
///
///   ticks.csv     one row per tick (robots/controller/metrics.hpp TickRecord). The simulator's frames carry no
///                 ground truth, so the truth and error columns are "nan"; join on `tick` with swarm-sim's
///                 --truth-out file (robot id, tick, true pose) to get the pose error.
///   reports.csv   tick,request_id,attempt,x_um,y_um,task,chosen_task,nonce,tx_hash — every signed report
///   outcomes.csv  tick,request_id,status,report_id — included / dropped as the chain client saw it
///   rewards.csv   tick,block_number,log_index,report_id,attributed,task,amount,report_status,q_landmark,
///                 q_free_space,source —
///                 every Reward event and the Q-values after applying it (source "new", or "reorg" for the
///                 rows of a rebuild after a reorganisation)
///   chain.csv     tick,event,detail — node unreachable/reachable, reorgs, rejections
///   wmsr.csv      tick,landmark,own_x_m,own_y_m,merged_x_m,merged_y_m,peers — W-MSR mode only
///   summary.json  final Q-values, counts and balance, written at the end
///
/// Doubles are written in the shortest form that reads back exactly ("nan" when unknown). Not thread-safe.

#include <cstdint>
#include <fstream>
#include <optional>
#include <string>
#include <string_view>

#include "robots/client/chain_client.hpp"
#include "robots/controller/metrics.hpp"
#include "vm/base/result.hpp"

namespace swarm::robots {

class RunOutputs {
  public:
    /// Creates `dir` if needed and opens the files (truncating). Fails with a message naming the file.
    static Result<RunOutputs> open(const std::string& dir, bool wmsr);

    void tick(const TickRecord& r);
    void report(uint64_t tick, const ReportRequest& r, uint64_t nonce, const Hash& tx_hash);
    void outcome(uint64_t tick, const ReportOutcome& o);
    void reward(uint64_t tick, const CanonicalReward& r, double q_landmark, double q_free_space,
                std::string_view source);
    void chain_event(uint64_t tick, std::string_view event, std::string_view detail);
    void wmsr(uint64_t tick, uint32_t landmark, Point2 own, Point2 merged, uint32_t peers);
    /// Writes summary.json (a JSON object given as text) and flushes everything.
    void finish(const std::string& summary_json);
    void flush();

    [[nodiscard]] const std::string& dir() const noexcept { return dir_; }

  private:
    std::string dir_;
    std::ofstream ticks_, reports_, outcomes_, rewards_, chain_, wmsr_;
};

}  // namespace swarm::robots
