#include "contracts/task_tree/task_tree.hpp"

#include <algorithm>
#include <deque>
#include <mutex>
#include <set>
#include <tuple>
#include <vector>

#include "contracts/task_tree/clustering.hpp"
#include "contracts/task_tree/grf.hpp"
#include "contracts/token/token.hpp"
#include "vm/crypto/keccak.hpp"
#include "vm/fixed/wide.hpp"
#include "vm/native/event.hpp"
#include "vm/native/storage.hpp"

namespace swarm::contracts::task_tree {

using vm::native::Array;
using vm::native::CallContext;
using vm::native::CallFailure;
using vm::native::Event;
using vm::native::Int256;
using vm::native::Mapping;
using vm::native::Outcome;
using vm::native::StorageBackend;
using vm::native::Value;

namespace {

// ---- storage layout ---------------------------------------------------------------------------------------
//   slot 0   address token | uint8 mode (byte 20) | uint8 grfNoiseShift (byte 21)
//   slot 1   uint64 swarmSize | uint64 qrNum | uint64 qrDen | uint32 maxDescentSteps | uint32 neighbourCap
//   slot 2   uint256 initialSupply (T0)
//   slot 3   uint256 landmarkInflation (I_L, resolved)
//   slot 4   uint64 explorationNum | uint64 explorationDen | uint64 removalDelayBlocks | uint32 redescentCap
//   slot 5   int64 rootLengthScaleUm | int64 landmarkLengthScaleUm | int64 freeLengthScaleUm
//   slot 6   int64 rootToleranceUm | int64 landmarkToleranceUm | int64 distanceScaleUm
//   slot 7   uint256 perRobotBalance
//   slot 8   uint256 reportCount
//   slot 9   uint256 digest (keccak chain over every submitReport and the external values it read)
//   slot 10  uint256 outstandingDeposits
//   slot 11  mapping(uint256 => Report) reports
//   slot 12  mapping(address => uint256[]) reportsOf
//   slot 13  mapping(address => uint256) depositsOf
//   slot 14  Landmark[] landmarks
//   slot 15  uint256 removalCursor (first landmark that may still be active)

/// struct Report { address robot; uint8 task; uint8 status; uint64 blockNumber; int64 x; int64 y;
///                 int64 varianceReduction; uint64 settledCount; uint256 deposit; int256 reward; }
struct ReportSlots {
    static constexpr uint64_t kSlots = 4;
    ReportSlots(StorageBackend& s, const uint256& base) noexcept
        : robot(s, base, 0),
          task(s, base, 20),
          status(s, base, 21),
          block_number(s, base, 22),
          x(s, base + 1, 0),
          y(s, base + 1, 8),
          variance_reduction(s, base + 1, 16),
          settled_count(s, base + 1, 24),
          deposit(s, base + 2),
          reward(s, base + 3) {}
    Value<Address> robot;
    Value<uint8_t> task;
    Value<uint8_t> status;
    Value<uint64_t> block_number;
    Value<int64_t> x;
    Value<int64_t> y;
    Value<int64_t> variance_reduction;
    Value<uint64_t> settled_count;  ///< reportCount when the report was settled (won or lost); 0 before
    Value<uint256> deposit;
    Value<Int256> reward;
};

/// struct Landmark { int64 x; int64 y; uint64 confirmedBlock; bool active; uint64 confirmCount; }
struct LandmarkSlots {
    static constexpr uint64_t kSlots = 2;
    LandmarkSlots(StorageBackend& s, const uint256& base) noexcept
        : x(s, base, 0), y(s, base, 8), confirmed_block(s, base, 16), active(s, base, 24), confirm_count(s, base + 1) {}
    Value<int64_t> x;
    Value<int64_t> y;
    Value<uint64_t> confirmed_block;
    Value<bool> active;
    Value<uint64_t> confirm_count;  ///< reportCount after the report whose settlement confirmed it
};

struct TreeStorage {
    explicit TreeStorage(StorageBackend& s) noexcept
        : token(s, 0, 0),
          mode(s, 0, 20),
          noise_shift(s, 0, 21),
          distance_penalty(s, 0, 22),
          swarm_size(s, 1, 0),
          q_num(s, 1, 8),
          q_den(s, 1, 16),
          max_steps(s, 1, 24),
          neighbour_cap(s, 1, 28),
          initial_supply(s, 2),
          landmark_inflation(s, 3),
          explore_num(s, 4, 0),
          explore_den(s, 4, 8),
          removal_delay(s, 4, 16),
          redescent_cap(s, 4, 24),
          root_sigma(s, 5, 0),
          landmark_sigma(s, 5, 8),
          free_sigma(s, 5, 16),
          root_tol(s, 6, 0),
          landmark_tol(s, 6, 8),
          distance_scale(s, 6, 16),
          per_robot(s, 7),
          report_count(s, 8),
          digest(s, 9),
          outstanding(s, 10),
          reports(s, 11),
          reports_of(s, 12),
          deposits_of(s, 13),
          landmarks(s, 14),
          removal_cursor(s, 15) {}
    Value<Address> token;
    Value<uint8_t> mode;
    Value<uint8_t> noise_shift;
    Value<uint8_t> distance_penalty;
    Value<uint64_t> swarm_size;
    Value<uint64_t> q_num;
    Value<uint64_t> q_den;
    Value<uint32_t> max_steps;
    Value<uint32_t> neighbour_cap;
    Value<uint256> initial_supply;
    Value<uint256> landmark_inflation;
    Value<uint64_t> explore_num;
    Value<uint64_t> explore_den;
    Value<uint64_t> removal_delay;
    Value<uint32_t> redescent_cap;
    Value<int64_t> root_sigma;
    Value<int64_t> landmark_sigma;
    Value<int64_t> free_sigma;
    Value<int64_t> root_tol;
    Value<int64_t> landmark_tol;
    Value<int64_t> distance_scale;
    Value<uint256> per_robot;
    Value<uint256> report_count;
    Value<uint256> digest;
    Value<uint256> outstanding;
    Mapping<uint256, ReportSlots> reports;
    Mapping<Address, Array<uint256>> reports_of;
    Mapping<Address, uint256> deposits_of;
    Array<LandmarkSlots> landmarks;
    Value<uint256> removal_cursor;
};

/// Gas per report visited by a cluster query (a map lookup and a few comparisons).
constexpr int64_t kVisitGas = 20;
/// Gas per fixed-point multiply-add (MUL + ADD).
constexpr int64_t kMadGas = vm::native::gas::kFixedMul + vm::native::gas::kFixedAdd;
/// Undo records kept per account: enough for eth_call, estimateGas and short reorgs.
constexpr size_t kUndoDepth = 32;

const Event<uint256, Address, Int256> kReward{
    "event Reward(uint256 indexed reportId, address indexed robot, int256 amount)"};
const Event<uint256, Int256, Int256> kLandmarkConfirmed{
    "event LandmarkConfirmed(uint256 indexed landmarkId, int256 x, int256 y)"};
const Event<uint256> kLandmarkRemoved{"event LandmarkRemoved(uint256 indexed landmarkId)"};

constexpr std::string_view kBadTask = "TaskTree: task must be 1 (landmark) or 2 (free space)";
constexpr std::string_view kBadCoordinate = "TaskTree: coordinate out of range";
constexpr std::string_view kZeroBalance = "TaskTree: nothing to deposit (zero token balance)";
constexpr std::string_view kTooManyProposals = "TaskTree: too many open proposals";
constexpr std::string_view kUnknownReport = "TaskTree: unknown report";
constexpr std::string_view kUnknownLandmark = "TaskTree: unknown landmark";
constexpr std::string_view kBadNode = "TaskTree: node must be 0, 1 or 2";
constexpr std::string_view kMathFailure = "TaskTree: arithmetic failure";
constexpr std::string_view kTokenFailure = "TaskTree: token call failed";

/// The decoded parameters (what the caches are built for).
struct Decoded {
    TaskTreeParams p;
    GrfParams root, landmark, free;
    uint256 il;  ///< I_L
    friend bool operator==(const Decoded& a, const Decoded& b) noexcept {
        return a.p.mode == b.p.mode && a.p.token == b.p.token && a.p.swarm_size == b.p.swarm_size &&
               a.p.q_r_num == b.p.q_r_num && a.p.q_r_den == b.p.q_r_den && a.il == b.il &&
               a.p.exploration_factor_num == b.p.exploration_factor_num &&
               a.p.exploration_factor_den == b.p.exploration_factor_den &&
               a.p.root_length_scale_um == b.p.root_length_scale_um &&
               a.p.landmark_length_scale_um == b.p.landmark_length_scale_um &&
               a.p.free_length_scale_um == b.p.free_length_scale_um && a.p.grf_noise_shift == b.p.grf_noise_shift &&
               a.p.root_tolerance_um == b.p.root_tolerance_um &&
               a.p.landmark_tolerance_um == b.p.landmark_tolerance_um &&
               a.p.max_descent_steps == b.p.max_descent_steps && a.p.neighbour_cap == b.p.neighbour_cap &&
               a.p.distance_scale_um == b.p.distance_scale_um && a.p.removal_delay_blocks == b.p.removal_delay_blocks &&
               a.p.distance_penalty == b.p.distance_penalty;
    }
};

Result<GrfParams, MathError> grf_params(int64_t sigma, uint32_t noise_shift, uint32_t cap) {
    auto g = make_grf_params(sigma * sigma, Fixed48::from_raw(Fixed48::kOneRaw >> noise_shift));
    if (!g) return g;
    g->neighbour_cap = cap;
    return g;
}

/// Reads the parameters from storage (gas-metered when s is a CallContext).
std::optional<Decoded> read_params(StorageBackend& s) {
    TreeStorage t(s);
    Decoded d;
    d.p.token = t.token.get();
    d.p.mode = t.mode.get() == 1 ? Mode::m : Mode::h;
    d.p.grf_noise_shift = t.noise_shift.get();
    d.p.swarm_size = t.swarm_size.get();
    d.p.q_r_num = t.q_num.get();
    d.p.q_r_den = t.q_den.get();
    d.p.max_descent_steps = t.max_steps.get();
    d.p.neighbour_cap = t.neighbour_cap.get();
    d.p.initial_supply = t.initial_supply.get();
    d.il = t.landmark_inflation.get();
    d.p.landmark_inflation = d.il;
    d.p.exploration_factor_num = t.explore_num.get();
    d.p.exploration_factor_den = t.explore_den.get();
    d.p.removal_delay_blocks = t.removal_delay.get();
    d.p.root_length_scale_um = t.root_sigma.get();
    d.p.landmark_length_scale_um = t.landmark_sigma.get();
    d.p.free_length_scale_um = t.free_sigma.get();
    d.p.root_tolerance_um = t.root_tol.get();
    d.p.landmark_tolerance_um = t.landmark_tol.get();
    d.p.distance_scale_um = t.distance_scale.get();
    d.p.distance_penalty = t.distance_penalty.get() != 0;
    d.p.per_robot_balance = t.per_robot.get();
    if (!s.ok() || !validate(d.p)) return std::nullopt;
    auto r = grf_params(d.p.root_length_scale_um, d.p.grf_noise_shift, d.p.neighbour_cap);
    auto l = grf_params(d.p.landmark_length_scale_um, d.p.grf_noise_shift, d.p.neighbour_cap);
    auto f = grf_params(d.p.free_length_scale_um, d.p.grf_noise_shift, d.p.neighbour_cap);
    if (!r || !l || !f) return std::nullopt;
    d.root = *r;
    d.landmark = *l;
    d.free = *f;
    return d;
}

/// What the cache mirrors of one report (all of it is also in storage).
struct Rep {
    Address robot;
    Point p;
    uint8_t task = 0;
    uint8_t status = 0;
    uint256 deposit;
    int64_t varred = 0;             ///< Fixed48 raw
    uint32_t n_local = UINT32_MAX;  ///< index in N1 (task 1) or N2 (task 2)
    uint64_t settled_at = 0;        ///< reportCount when settled (then retired from N0 and N1); 0 before
};

/// One committed submitReport, to undo it when storage turns out not to contain it.
struct UndoEntry {
    uint256 digest_before;
    GrfClustering::Undo root;
    GrfClustering::Undo leaf;
    uint8_t task = 0;
    std::vector<GrfClustering::Undo> n2_landmarks;   ///< landmark points added to N2, in order
    std::vector<std::pair<uint32_t, Rep>> old_reps;  ///< mirror entries before their first change
    std::vector<uint32_t> retired;                   ///< reports retired from N0 (and N1) by settlement
};

/// The task tree's maths state for one account: a pure function of the account's storage.
struct Tree {
    Tree(const Decoded& d)
        : prm(d),
          root(d.root, d.p.max_descent_steps, d.p.root_tolerance_um, kRedescentCap),
          n1(d.landmark, d.p.max_descent_steps, d.p.landmark_tolerance_um, kRedescentCap),
          n2(d.free, d.p.max_descent_steps, 0, kRedescentCap) {}

    Decoded prm;
    GrfClustering root, n1, n2;
    std::vector<uint32_t> n1_ids;                       ///< N1 index -> report id
    std::vector<uint32_t> n2_ids;                       ///< N2 index -> report id, or UINT32_MAX for a landmark of G
    std::vector<std::pair<Point, uint64_t>> landmarks;  ///< centres in N2 and the report count at confirmation
    std::vector<Rep> reps;
    std::set<uint32_t> pending;  ///< reports holding a deposit
    uint256 digest;
    std::deque<UndoEntry> undo;
    UndoEntry* open = nullptr;  ///< the entry of the transaction being executed

    uint64_t exps() const { return root.grf().exp_count() + n1.grf().exp_count() + n2.grf().exp_count(); }
    uint64_t mads() const { return root.grf().mad_count() + n1.grf().mad_count() + n2.grf().mad_count(); }
    uint64_t visits() const { return root.visits() + n1.visits() + n2.visits(); }
    GrfClustering& mut_root() { return root; }

    void set_rep(uint32_t id, const Rep& r) {
        if (open) {
            const bool seen =
                std::any_of(open->old_reps.begin(), open->old_reps.end(), [&](const auto& e) { return e.first == id; });
            if (!seen && id < reps.size()) open->old_reps.emplace_back(id, reps[id]);
        }
        reps[id] = r;
        if (r.status == kStatusPending && r.deposit)
            pending.insert(id);
        else
            pending.erase(id);
    }

    /// Takes a settled report out of the N0 and N1 linkage (it stays in the fields).
    void retire(uint32_t id) {
        root.retire(id);
        if (reps[id].task == kTaskLandmark) n1.retire(reps[id].n_local);
        if (open) open->retired.push_back(id);
    }

    /// Undoes the most recent entry.
    void pop() {
        UndoEntry e = std::move(undo.back());
        undo.pop_back();
        for (auto it = e.n2_landmarks.rbegin(); it != e.n2_landmarks.rend(); ++it) {
            n2.pop_back(*it);
            n2_ids.pop_back();
            landmarks.pop_back();
        }
        for (auto it = e.retired.rbegin(); it != e.retired.rend(); ++it) {
            root.unretire(*it);
            if (reps[*it].task == kTaskLandmark) n1.unretire(reps[*it].n_local);
        }
        for (auto it = e.old_reps.rbegin(); it != e.old_reps.rend(); ++it) {
            reps[it->first] = it->second;
            if (it->second.status == kStatusPending && it->second.deposit)
                pending.insert(it->first);
            else
                pending.erase(it->first);
        }
        const uint32_t id = static_cast<uint32_t>(reps.size() - 1);
        if (e.task == kTaskLandmark) {
            n1.pop_back(e.leaf);
            n1_ids.pop_back();
        } else {
            n2.pop_back(e.leaf);
            n2_ids.pop_back();
        }
        root.pop_back(e.root);
        pending.erase(id);
        reps.pop_back();
        digest = e.digest_before;
    }
};

int64_t to_i64(const Int256& v, bool& ok) {
    const bool neg = v.is_negative();
    const uint256 mag = neg ? -v.bits : v.bits;
    if (mag > uint256{static_cast<uint64_t>(kMaxCoordinateUm)}) {
        ok = false;
        return 0;
    }
    ok = true;
    const int64_t m = static_cast<int64_t>(mag.w[0]);
    return neg ? -m : m;
}

Int256 from_u256(const uint256& v) {
    return Int256{v};
}
Int256 neg_u256(const uint256& v) {
    return Int256{-v};
}

void put_word(bytes& b, const uint256& v) {
    uint8_t w[32];
    store_be(w, v);
    b.append(w, 32);
}

/// (1 - d) of eq. 4 as Fixed48 raw, d = |a - b| / scale: capped at 1 (so the result is in [0, 1]), or with
/// `uncapped` capped at kMaxPenaltyDistance only (the result may be negative).
constexpr int64_t kMaxPenaltyDistance = 64;
int64_t one_minus_distance(Point a, Point b, int64_t scale, bool uncapped = false) {
    const vm::wide::i128 dx = vm::wide::i128{a.x_um} - b.x_um, dy = vm::wide::i128{a.y_um} - b.y_um;
    const uint256 d2{static_cast<uint64_t>(dx * dx + dy * dy),
                     static_cast<uint64_t>(static_cast<vm::wide::u128>(dx * dx + dy * dy) >> 64), 0, 0};
    const uint256 s2 = uint256{static_cast<uint64_t>(scale)} * uint256{static_cast<uint64_t>(scale)};
    if (d2 >= s2 && !uncapped) return 0;
    const uint256 cap2 = s2 * uint256{static_cast<uint64_t>(kMaxPenaltyDistance * kMaxPenaltyDistance)};
    const uint256 dc2 = d2 < cap2 ? d2 : cap2;
    // sqrt(d2 / s2) * 2^48 = isqrt(d2 * 2^96 / s2), below 2^48 * kMaxPenaltyDistance (the quotient below 2^108).
    const uint256 q = (dc2 << 96) / s2;
    const vm::wide::u128 qq = (static_cast<vm::wide::u128>(q.w[1]) << 64) | q.w[0];
    const int64_t d = static_cast<int64_t>(vm::wide::isqrt(qq).root);
    return Fixed48::kOneRaw - d;
}

class TaskTree final : public vm::native::NativeContract {
  public:
    TaskTree() : NativeContract(std::string(kKind)) {
        method("function submitReport(int256 x, int256 y, uint8 task) returns (uint256 reportId)", &TaskTree::submit);
        method("function balanceOf(address account) view returns (uint256)", &TaskTree::balance_of);
        method("function totalSupply() view returns (uint256)", &TaskTree::total_supply);
        method("function reportCount() view returns (uint256)", &TaskTree::report_count);
        method(
            "function getReport(uint256 id) view returns (address robot, int256 x, int256 y, uint8 task, uint256 "
            "deposit, int256 reward, uint8 status, uint64 blockNumber)",
            &TaskTree::get_report);
        method("function reportsOf(address robot) view returns (uint256[] ids)", &TaskTree::reports_of);
        method("function depositsOf(address robot) view returns (uint256)", &TaskTree::deposits_of);
        method("function outstandingDeposits() view returns (uint256)", &TaskTree::outstanding);
        method("function proposals() view returns (uint256[] ids, int256[] xs, int256[] ys, uint256[] deposits)",
               &TaskTree::proposals);
        method("function consensusSet() view returns (uint256[] landmarkIds, int256[] xs, int256[] ys)",
               &TaskTree::consensus_set);
        method("function landmarkCount() view returns (uint256)", &TaskTree::landmark_count);
        method("function getLandmark(uint256 id) view returns (int256 x, int256 y, uint64 confirmedBlock, bool active)",
               &TaskTree::get_landmark);
        method(
            "function clusters(uint8 node) view returns (uint256[] ids, int256[] xs, int256[] ys, uint256[] sizes, "
            "uint256[] deposits)",
            &TaskTree::clusters);
        method("function clusterOf(uint8 node, uint256 reportId) view returns (uint256[] members)",
               &TaskTree::cluster_of);
        method(
            "function params() view returns (uint8 mode, address token, uint64 swarmSize, uint64 qrNum, uint64 qrDen, "
            "uint256 initialSupply, uint256 landmarkInflation, uint64 explorationNum, uint64 explorationDen, "
            "int64 rootLengthScaleUm, int64 landmarkLengthScaleUm, int64 freeLengthScaleUm, uint8 grfNoiseShift, "
            "int64 rootToleranceUm, int64 landmarkToleranceUm, uint32 maxDescentSteps, uint32 neighbourCap, "
            "int64 distanceScaleUm, uint64 removalDelayBlocks)",
            &TaskTree::params);
        event(kReward);
        event(kLandmarkConfirmed);
        event(kLandmarkRemoved);
    }

  private:
    using ParamsTuple =
        std::tuple<uint8_t, Address, uint64_t, uint64_t, uint64_t, uint256, uint256, uint64_t, uint64_t, int64_t,
                   int64_t, int64_t, uint8_t, int64_t, int64_t, uint32_t, uint32_t, int64_t, uint64_t>;

    // ---- cache ------------------------------------------------------------------------------------------

    /// Storage read without gas (the cache is not part of consensus; its gas never depends on it).
    class RawStorage final : public StorageBackend {
      public:
        RawStorage(vm::Host& h, const Address& a) : h_(h), a_(a) {}
        uint256 load(const uint256& slot) noexcept override { return h_.get_storage(a_, slot); }
        void store(const uint256&, const uint256&) noexcept override {}

      private:
        vm::Host& h_;
        Address a_;
    };

    /// The cached tree of ctx.self(), in step with storage: undoes entries that storage does not contain and
    /// rebuilds from storage when the cache cannot be brought in step. Caller holds mutex_.
    Tree* sync(CallContext& ctx, const Decoded& d) const {
        RawStorage raw(ctx.host(), ctx.self());
        TreeStorage t(raw);
        const uint256 digest = t.digest.get();
        const uint64_t count = t.report_count.get().w[0];
        auto& slot = trees_[ctx.self()];
        if (slot && slot->prm == d) {
            Tree& tr = *slot;
            if (tr.digest == digest && tr.reps.size() == count) return &tr;
            // Undo what storage does not have: first the transactions after a digest storage is at (a
            // reverted call), else back to the longest common prefix of reports and landmarks (a reorg).
            bool known = false;
            for (const UndoEntry& e : tr.undo) known = known || e.digest_before == digest;
            if (known) {
                while (!(tr.digest == digest && tr.reps.size() == count) && !tr.undo.empty()) tr.pop();
                if (tr.digest == digest && tr.reps.size() == count) return &tr;
            }
            const uint64_t keep = common_prefix(tr, raw, count);
            while (tr.reps.size() > keep && !tr.undo.empty()) tr.pop();
            // Another history (a reorg, a different chain): keep the geometry if storage starts with the
            // same reports and landmarks, replay the rest and refresh the mirror.
            if (catch_up(tr, raw, count)) {
                tr.digest = digest;
                return &tr;
            }
        }
        slot = std::make_unique<Tree>(d);
        if (!catch_up(*slot, raw, count)) {
            slot.reset();
            return nullptr;
        }
        slot->digest = digest;
        return slot.get();
    }

    /// The number of leading reports that the cache and storage have alike (positions, tasks, and the
    /// landmarks confirmed among them).
    static uint64_t common_prefix(const Tree& tr, StorageBackend& raw, uint64_t count) {
        TreeStorage t(raw);
        uint64_t p = std::min<uint64_t>(tr.reps.size(), count);
        for (uint64_t id = 0; id < p; ++id) {
            ReportSlots s = t.reports[uint256{id}];
            const Rep& r = tr.reps[id];
            if (s.x.get() != r.p.x_um || s.y.get() != r.p.y_um || s.task.get() != r.task) {
                p = id;
                break;
            }
        }
        // Retirements (settlements) are part of the geometry: the first report count where they differ.
        for (uint64_t id = 0; id < p; ++id) {
            const uint64_t sc = t.reports[uint256{id}].settled_count.get(), cc = tr.reps[id].settled_at;
            if (sc == cc) continue;
            const uint64_t m = sc == 0 ? cc : cc == 0 ? sc : std::min(sc, cc);
            if (m >= 1 && m <= p) p = m - 1;
        }
        const uint64_t nl = t.landmarks.length().w[0];
        for (size_t i = 0; i < tr.landmarks.size(); ++i) {
            if (tr.landmarks[i].second > p) break;
            LandmarkSlots l = t.landmarks.at(uint256{i});
            if (i >= nl || l.x.get() != tr.landmarks[i].first.x_um || l.y.get() != tr.landmarks[i].first.y_um ||
                l.confirm_count.get() != tr.landmarks[i].second) {
                p = std::min<uint64_t>(p, tr.landmarks[i].second - 1);
                break;
            }
        }
        // A landmark storage confirmed within the prefix that the cache lacks.
        if (tr.landmarks.size() < nl) {
            const uint64_t c = t.landmarks.at(uint256{tr.landmarks.size()}).confirm_count.get();
            if (c >= 1 && c < p) p = c - 1;
        }
        return p;
    }

    /// Brings `tr` to storage's `count` reports: checks that the cached reports and landmarks are storage's
    /// (else returns false and tr must be discarded), inserts the missing ones in chain order (landmarks
    /// after the report whose settlement confirmed them) and reloads every report's status and deposit.
    static bool catch_up(Tree& tr, StorageBackend& raw, uint64_t count) {
        TreeStorage t(raw);
        const uint64_t have = tr.reps.size();
        const uint64_t nl = t.landmarks.length().w[0];
        if (have > count || tr.landmarks.size() > nl) return false;
        // Reports by the report count at which storage settled (retired) them.
        std::map<uint64_t, std::vector<uint32_t>> retire_at;
        for (uint64_t id = 0; id < count; ++id) {
            const uint64_t sc = t.reports[uint256{id}].settled_count.get();
            if (sc != 0) retire_at[sc].push_back(static_cast<uint32_t>(id));
        }
        for (uint64_t id = 0; id < have; ++id) {
            ReportSlots s = t.reports[uint256{id}];
            const Rep& r = tr.reps[id];
            if (s.x.get() != r.p.x_um || s.y.get() != r.p.y_um || s.task.get() != r.task) return false;
            const uint64_t sc = s.settled_count.get();
            if ((sc != 0 && sc <= have ? sc : 0) != r.settled_at) return false;
        }
        for (size_t i = 0; i < tr.landmarks.size(); ++i) {
            LandmarkSlots l = t.landmarks.at(uint256{i});
            if (l.x.get() != tr.landmarks[i].first.x_um || l.y.get() != tr.landmarks[i].first.y_um ||
                l.confirm_count.get() != tr.landmarks[i].second)
                return false;
        }
        if (tr.landmarks.size() < nl &&
            t.landmarks.at(uint256{tr.landmarks.size()}).confirm_count.get() < std::max<uint64_t>(have, 1))
            return false;
        tr.undo.clear();
        uint64_t next_landmark = tr.landmarks.size();
        auto add_landmarks = [&](uint64_t reports) {
            while (next_landmark < nl) {
                LandmarkSlots l = t.landmarks.at(uint256{next_landmark});
                if (l.confirm_count.get() != reports) break;
                const Point c{l.x.get(), l.y.get()};
                if (!tr.n2.insert(c)) return false;
                tr.n2_ids.push_back(UINT32_MAX);
                tr.landmarks.emplace_back(c, reports);
                ++next_landmark;
            }
            return true;
        };
        if (!add_landmarks(have)) return false;
        auto retire = [&](uint64_t reports) {
            const auto it = retire_at.find(reports);
            if (it == retire_at.end()) return;
            for (uint32_t id : it->second) {
                tr.reps[id].settled_at = reports;
                tr.root.retire(id);
                if (tr.reps[id].task == kTaskLandmark) tr.n1.retire(tr.reps[id].n_local);
            }
        };
        for (uint64_t id = have; id < count; ++id) {
            ReportSlots s = t.reports[uint256{id}];
            Rep r;
            r.robot = s.robot.get();
            r.task = s.task.get();
            r.p = {s.x.get(), s.y.get()};
            r.varred = s.variance_reduction.get();
            if (!tr.root.insert(r.p)) return false;
            if (r.task == kTaskLandmark) {
                r.n_local = static_cast<uint32_t>(tr.n1_ids.size());
                if (!tr.n1.insert(r.p)) return false;
                tr.n1_ids.push_back(static_cast<uint32_t>(id));
            } else {
                r.n_local = static_cast<uint32_t>(tr.n2_ids.size());
                if (!tr.n2.insert(r.p)) return false;
                tr.n2_ids.push_back(static_cast<uint32_t>(id));
            }
            tr.reps.push_back(r);
            retire(id + 1);
            if (!add_landmarks(id + 1)) return false;
        }
        tr.pending.clear();
        for (uint64_t id = 0; id < count; ++id) {
            ReportSlots s = t.reports[uint256{id}];
            Rep& r = tr.reps[id];
            r.status = s.status.get();
            r.deposit = s.deposit.get();
            if (r.status == kStatusPending && r.deposit) tr.pending.insert(static_cast<uint32_t>(id));
        }
        return true;
    }

    /// Charges the maths done since the counters were (e0, m0, v0).
    static bool charge_work(CallContext& ctx, const Tree& tr, uint64_t e0, uint64_t m0, uint64_t v0) {
        const uint64_t e = tr.exps() - e0, m = tr.mads() - m0, v = tr.visits() - v0;
        const uint64_t gas = e * vm::native::gas::kFixedExp + m * kMadGas + v * kVisitGas;
        return ctx.charge(static_cast<int64_t>(std::min<uint64_t>(gas, INT64_MAX)));
    }

    // ---- submitReport -----------------------------------------------------------------------------------

    struct TxState {
        CallContext& ctx;
        TreeStorage& st;
        Tree& tr;
        const Decoded& d;
        bytes inputs;  ///< external values read, for the digest
        bool failed = false;
        bytes failure;
    };

    static bool token_ok(TxState& tx, Result<void, CallFailure> r) {
        if (!r) {
            if (!tx.failed) {
                tx.failed = true;
                tx.failure = std::move(r.error().output);
            }
            return false;
        }
        return true;
    }

    static uint256 wallet(TxState& tx, const Address& robot) {
        auto b = token::balance_of(tx.ctx, tx.d.p.token, robot);
        if (!b) {
            tx.failed = true;
            return {};
        }
        put_word(tx.inputs, *b);
        return *b;
    }

    /// Writes a report's deposit, status and reward change, emits Reward and updates the mirror.
    static void account(TxState& tx, uint32_t id, const uint256& new_deposit, uint8_t status, const Int256& amount) {
        Rep r = tx.tr.reps[id];
        ReportSlots s = tx.st.reports[uint256{id}];
        const uint256 old = r.deposit;
        if (old != new_deposit) {
            s.deposit.set(new_deposit);
            auto dep = tx.st.deposits_of[r.robot];
            dep.set(dep.get() - old + new_deposit);
            tx.st.outstanding.set(tx.st.outstanding.get() - old + new_deposit);
        }
        if (status != r.status) s.status.set(status);
        if (amount.bits) s.reward.set(Int256{s.reward.get().bits + amount.bits});
        tx.ctx.emit(kReward, uint256{id}, r.robot, amount);
        r.deposit = new_deposit;
        r.status = status;
        const bool settled = status == kStatusWon || status == kStatusLost;
        if (settled) {
            r.settled_at = tx.tr.reps.size();
            s.settled_count.set(r.settled_at);
        }
        tx.tr.set_rep(id, r);
        if (settled) tx.tr.retire(id);
    }

    /// eq. 6's task term: varred * I_E with I_E = num / (den |S|) I_L, rounded down.
    static uint256 exploration_reward(const Decoded& d, int64_t varred) {
        if (d.p.mode == Mode::m || varred <= 0) return {};
        const uint256 num = d.il * uint256{d.p.exploration_factor_num} * uint256{static_cast<uint64_t>(varred)};
        const uint256 den = uint256{d.p.exploration_factor_den} * uint256{d.p.swarm_size} *
                            uint256{static_cast<uint64_t>(Fixed48::kOneRaw)};
        return num / den;
    }

    /// eq. 3, second branch: every free-space report of a landmark-free cluster gets its deposit back at
    /// once, plus eq. 6's task reward; its deposit becomes 0.
    static void refund(TxState& tx, uint32_t id) {
        const Rep r = tx.tr.reps[id];
        const uint256 m0 = r.deposit;
        const uint256 task = exploration_reward(tx.d, r.varred);
        token_ok(tx, token::transfer(tx.ctx, tx.d.p.token, r.robot, m0));
        if (task) token_ok(tx, token::mint(tx.ctx, tx.d.p.token, r.robot, task));
        account(tx, id, uint256{}, kStatusRefunded, from_u256(m0 + task));
    }

    /// A sufficiently verified root cluster: the weighted voting game and eqs. 2-6 for its unsettled reports.
    static void settle(TxState& tx, const std::vector<uint32_t>& live) {
        Tree& tr = tx.tr;
        uint256 wl, we;
        std::vector<uint32_t> cl, ce;
        for (uint32_t id : live) {
            const Rep& r = tr.reps[id];
            (r.task == kTaskLandmark ? cl : ce).push_back(id);
            (r.task == kTaskLandmark ? wl : we) += r.deposit;
        }
        // Asset superiority: C_W holds at least half of the deposits; C_L is checked first (ties go to C_L).
        const bool landmark_wins = (wl + wl) >= (wl + we);
        // The winners are the winning coalition's reports that hold a deposit: a refunded free-space report
        // was paid by eq. 3's second branch already and is not paid again (nor counted in |C_W|).
        std::vector<uint32_t> winners;
        for (uint32_t id : landmark_wins ? cl : ce)
            if (tr.reps[id].status == kStatusPending) winners.push_back(id);
        const std::vector<uint32_t>& losers = landmark_wins ? ce : cl;
        const uint256 pool = landmark_wins ? we : wl;
        const uint256 n_w{winners.size()};
        const uint256 share = winners.empty() ? uint256{} : pool / n_w;
        const uint64_t rem = winners.empty() ? 0 : (pool % n_w).w[0];

        // Penalties first, on the assets before any payment of this settlement (eq. 3, third branch).
        // A robot with several such reports pays for each in report order, on what the earlier ones left.
        std::vector<std::pair<uint32_t, uint256>> burns;
        std::map<Address, uint256> left;
        for (uint32_t id : losers) {
            const Rep& r = tr.reps[id];
            if (r.task != kTaskFreeSpace || r.deposit || r.status != kStatusRefunded) continue;
            auto it = left.find(r.robot);
            if (it == left.end()) it = left.emplace(r.robot, wallet(tx, r.robot)).first;
            const uint256 w = it->second;
            const uint256 all = w + tx.st.deposits_of[r.robot].get();
            const uint256 pen = all * uint256{tx.d.p.q_r_num} / uint256{tx.d.p.q_r_den};
            const uint256 b = pen < w ? pen : w;
            it->second = w - b;
            burns.emplace_back(id, b);
        }

        // eq. 4's task terms for winning landmark reports: per N1 cluster, over its unsettled reports.
        std::vector<uint256> task(winners.size());
        std::vector<uint256> penalty(winners.size());  // eq. 4's negative terms (distance_penalty only)
        if (landmark_wins && tx.d.p.mode == Mode::h && tx.d.il) {
            // Per N1 cluster (named by its first member): (1 - d) of each pending member, and their sum.
            struct Group {
                std::map<uint32_t, int64_t> weight;  // report id -> (1 - d) in Fixed48 raw
                vm::wide::u128 sum = 0;              // of the positive weights (all of them unless distance_penalty)
                bool ok = false;
            };
            std::map<uint32_t, Group> groups;
            for (size_t i = 0; i < winners.size(); ++i) {
                const Rep& r = tr.reps[winners[i]];
                auto members = tr.n1.cluster_of(r.n_local);
                if (!members) continue;
                auto [it, fresh] = groups.try_emplace(members->front());
                Group& g = it->second;
                if (fresh) {
                    std::vector<Point> obs;
                    std::vector<uint256> dep;
                    std::vector<uint32_t> ids;
                    for (uint32_t local : *members) {
                        const uint32_t rid = tr.n1_ids[local];
                        const Rep& m = tr.reps[rid];
                        if (m.status != kStatusPending) continue;
                        obs.push_back(m.p);
                        dep.push_back(m.deposit);
                        ids.push_back(rid);
                    }
                    auto centre = cluster_centre(obs, dep);
                    if (centre) {
                        g.ok = true;
                        for (size_t k = 0; k < ids.size(); ++k) {
                            const int64_t v =
                                one_minus_distance(obs[k], *centre, tx.d.p.distance_scale_um, tx.d.p.distance_penalty);
                            g.weight[ids[k]] = v;
                            if (v > 0) g.sum += static_cast<vm::wide::u128>(v);
                        }
                    }
                }
                const auto own_it = g.weight.find(winners[i]);
                const int64_t own = own_it == g.weight.end() ? 0 : own_it->second;
                if (!g.ok || g.sum == 0 || own == 0) continue;
                const uint256 s{static_cast<uint64_t>(g.sum), static_cast<uint64_t>(g.sum >> 64), 0, 0};
                if (own > 0)
                    task[i] = tx.d.il * uint256{static_cast<uint64_t>(own)} / s;
                else
                    penalty[i] = tx.d.il * uint256{static_cast<uint64_t>(-own)} / s;
            }
        }
        if (!landmark_wins)
            for (size_t i = 0; i < winners.size(); ++i) task[i] = exploration_reward(tx.d, tr.reps[winners[i]].varred);

        Point centre{};
        if (landmark_wins) {
            std::vector<Point> obs;
            std::vector<uint256> dep;
            for (uint32_t id : cl) {
                obs.push_back(tr.reps[id].p);
                dep.push_back(tr.reps[id].deposit);
            }
            auto c = cluster_centre(obs, dep);
            if (!c) {
                tx.failed = true;
                return;
            }
            centre = *c;
        }

        // Pay winners (eqs. 2, 3 first branch, 4, 6), settle losers (eqs. 2-3), in report order.
        for (size_t i = 0; i < winners.size(); ++i) {
            const uint32_t id = winners[i];
            const Rep r = tr.reps[id];
            const uint256 m0 = r.deposit + share + uint256{i < rem ? 1u : 0u};
            const uint256 t = m0 ? task[i] : uint256{};
            // A penalty withholds part of m0 (at most all of it); the withheld tokens leave the supply.
            const uint256 pen = penalty[i] < m0 ? penalty[i] : m0;
            if (m0 != pen) token_ok(tx, token::transfer(tx.ctx, tx.d.p.token, r.robot, m0 - pen));
            if (pen) token_ok(tx, token::burn(tx.ctx, tx.d.p.token, tx.ctx.self(), pen));
            if (t) token_ok(tx, token::mint(tx.ctx, tx.d.p.token, r.robot, t));
            account(tx, id, uint256{}, kStatusWon, from_u256(m0 - pen + t));
        }
        for (uint32_t id : losers) {
            const Rep r = tr.reps[id];
            uint256 burned;
            for (const auto& [bid, amount] : burns)
                if (bid == id) burned = amount;
            if (burned) token_ok(tx, token::burn(tx.ctx, tx.d.p.token, r.robot, burned));
            account(tx, id, uint256{}, kStatusLost, neg_u256(burned));
        }

        if (landmark_wins) {
            LandmarkSlots l = tx.st.landmarks.push();
            const uint256 lid = tx.st.landmarks.length() - 1;
            l.x.set(centre.x_um);
            l.y.set(centre.y_um);
            l.confirmed_block.set(static_cast<uint64_t>(tx.ctx.block_number()));
            l.active.set(true);
            l.confirm_count.set(tr.reps.size());
            tx.ctx.emit(kLandmarkConfirmed, lid, Int256::from_int64(centre.x_um), Int256::from_int64(centre.y_um));
            GrfClustering::Undo u;
            if (!tr.n2.insert(centre, &u)) {
                tx.failed = true;
                return;
            }
            tr.n2_ids.push_back(UINT32_MAX);
            tr.landmarks.emplace_back(centre, tr.reps.size());
            if (tr.open) tr.open->n2_landmarks.push_back(std::move(u));
        }
    }

    /// Refunds or settles the root cluster `members` (ascending).
    static void evaluate(TxState& tx, const std::vector<uint32_t>& members, const uint256& supply) {
        Tree& tr = tx.tr;
        bool all_free = true;
        uint256 w;
        std::vector<uint32_t> live;
        for (uint32_t id : members) {
            const Rep& r = tr.reps[id];
            if (r.task != kTaskFreeSpace) all_free = false;
            if (r.status == kStatusPending || r.status == kStatusRefunded) live.push_back(id);
            if (r.status == kStatusPending) w += r.deposit;
        }
        if (all_free) {
            for (uint32_t id : live)
                if (tr.reps[id].status == kStatusPending && tr.reps[id].deposit) refund(tx, id);
            return;
        }
        // §III: sufficiently verified when the deposits reach 2/3 q_r T: 3 den W >= 2 num T.
        const uint256 lhs = uint256{3} * uint256{tx.d.p.q_r_den} * w;
        const uint256 rhs = uint256{2} * uint256{tx.d.p.q_r_num} * supply;
        if (w && lhs >= rhs) settle(tx, live);
    }

    Outcome<uint256> submit(CallContext& ctx, const Int256& xi, const Int256& yi, uint8_t task) const {
        if (task != kTaskLandmark && task != kTaskFreeSpace) return ctx.revert(kBadTask);
        bool okx = false, oky = false;
        const Point p{to_i64(xi, okx), to_i64(yi, oky)};
        if (!okx || !oky) return ctx.revert(kBadCoordinate);
        const std::optional<Decoded> d = read_params(ctx);
        if (!ctx.ok()) return ctx.halt();
        if (!d) return ctx.revert("TaskTree: invalid parameters in storage");
        const Address robot = ctx.sender();

        auto bal = token::balance_of(ctx, d->p.token, robot);
        if (!bal) return ctx.ok() ? ctx.revert_data(bal.error().output) : ctx.halt();
        const uint256 deposit = *bal * uint256{d->p.q_r_num} / uint256{d->p.q_r_den};
        if (!deposit) return ctx.revert(kZeroBalance);
        const bytes ts = vm::native::abi_encode_call("totalSupply()");
        vm::native::CallResult sr = ctx.static_call(d->p.token, ts);
        if (!sr.ok() || sr.output.size() < 32) return ctx.ok() ? ctx.revert(kTokenFailure) : ctx.halt();
        const uint256 supply = load_be32(sr.output.data());

        // The deposit moves into the task tree's own balance (burn + mint: the minter needs no allowance).
        if (auto b = token::burn(ctx, d->p.token, robot, deposit); !b)
            return ctx.ok() ? ctx.revert_data(b.error().output) : ctx.halt();
        if (auto m = token::mint(ctx, d->p.token, ctx.self(), deposit); !m)
            return ctx.ok() ? ctx.revert_data(m.error().output) : ctx.halt();

        std::lock_guard lock(mutex_);
        Tree* trp = sync(ctx, *d);
        if (!trp) return ctx.revert(kMathFailure);
        Tree& tr = *trp;
        TreeStorage st(ctx);
        const uint32_t id = static_cast<uint32_t>(tr.reps.size());

        tr.undo.emplace_back();
        UndoEntry& entry = tr.undo.back();
        entry.digest_before = tr.digest;
        entry.task = task;
        tr.open = &entry;
        const uint64_t e0 = tr.exps(), m0 = tr.mads(), v0 = tr.visits();

        TxState tx{ctx, st, tr, *d, {}, false, {}};
        put_word(tx.inputs, *bal);
        put_word(tx.inputs, supply);
        auto abort = [&](std::string_view reason, bool raw) -> tl::unexpected<vm::native::Halt> {
            tr.open = nullptr;
            tr.pop();
            if (!ctx.ok()) return ctx.halt();
            if (raw && !tx.failure.empty()) return ctx.revert_data(tx.failure);
            return ctx.revert(reason);
        };

        // The geometry: N0 always; N1 for landmarks; N2 (with eq. 6's reduction, before the report joins O_F).
        Rep r;
        r.robot = robot;
        r.p = p;
        r.task = task;
        r.status = kStatusPending;
        r.deposit = deposit;
        if (!tr.root.insert(p, &entry.root)) {
            tr.undo.pop_back();
            tr.open = nullptr;
            slot_reset(ctx.self());
            return ctx.revert(kMathFailure);
        }
        bool leaf_ok = true;
        if (task == kTaskLandmark) {
            r.n_local = static_cast<uint32_t>(tr.n1_ids.size());
            leaf_ok = static_cast<bool>(tr.n1.insert(p, &entry.leaf));
            tr.n1_ids.push_back(id);
        } else {
            if (d->p.mode == Mode::h) {
                auto red = tr.n2.grf().variance_reduction(p, p);
                leaf_ok = static_cast<bool>(red);
                if (red) r.varred = red->raw();
            }
            r.n_local = static_cast<uint32_t>(tr.n2_ids.size());
            leaf_ok = leaf_ok && static_cast<bool>(tr.n2.insert(p, &entry.leaf));
            tr.n2_ids.push_back(id);
        }
        tr.reps.push_back(r);
        tr.pending.insert(id);
        if (!leaf_ok) return abort(kMathFailure, false);

        ReportSlots s = st.reports[uint256{id}];
        s.robot.set(robot);
        s.task.set(task);
        s.status.set(kStatusPending);
        s.block_number.set(static_cast<uint64_t>(ctx.block_number()));
        s.x.set(p.x_um);
        s.y.set(p.y_um);
        s.variance_reduction.set(r.varred);
        s.deposit.set(deposit);
        s.reward.set(neg_u256(deposit));
        st.reports_of[robot].push(uint256{id});
        auto dep = st.deposits_of[robot];
        dep.set(dep.get() + deposit);
        st.outstanding.set(st.outstanding.get() + deposit);
        st.report_count.set(uint256{id + 1u});
        ctx.emit(kReward, uint256{id}, robot, neg_u256(deposit));

        // Settlement of the root clusters the report touched (Fig. 3 B-D), each once. Settlement does not
        // move root end points, so the clusters found here serve the proposal count below as well.
        std::vector<uint8_t> seen(tr.reps.size(), 0);
        std::vector<std::vector<uint32_t>> evaluated;
        for (uint32_t t : tr.root.last_touched()) {
            if (seen[t]) continue;
            auto members = tr.root.cluster_of(t);
            if (!members) return abort(kMathFailure, false);
            for (uint32_t m : *members) seen[m] = 1;
            evaluate(tx, *members, supply);
            if (tx.failed || !ctx.ok()) return abort(kTokenFailure, true);
            evaluated.push_back(std::move(*members));
        }

        // At most floor(1 / q_r) open proposals with positive deposits.
        uint64_t open_count = 0;
        for (const auto& members : evaluated)
            if (std::any_of(members.begin(), members.end(), [&](uint32_t m) { return tr.pending.contains(m); }))
                ++open_count;
        for (uint32_t pid : tr.pending) {
            if (seen[pid]) continue;
            auto members = tr.root.cluster_of(pid);
            if (!members) return abort(kMathFailure, false);
            for (uint32_t m : *members) seen[m] = 1;
            ++open_count;
        }
        if (open_count > d->p.q_r_den / d->p.q_r_num) return abort(kTooManyProposals, false);

        // The small-arena rule: landmarks leave G removal_delay_blocks after confirmation.
        if (d->p.removal_delay_blocks) {
            uint256 cursor = st.removal_cursor.get();
            const uint256 n = st.landmarks.length();
            const uint64_t now = static_cast<uint64_t>(ctx.block_number());
            const uint256 start = cursor;
            while (cursor < n) {
                LandmarkSlots l = st.landmarks.at(cursor);
                if (l.confirmed_block.get() + d->p.removal_delay_blocks > now) break;
                if (l.active.get()) {
                    l.active.set(false);
                    ctx.emit(kLandmarkRemoved, cursor);
                }
                cursor += 1;
            }
            if (cursor != start) st.removal_cursor.set(cursor);
        }

        // The digest chains this report and every external value the transaction read.
        bytes msg;
        put_word(msg, tr.digest);
        put_word(msg, uint256{id});
        msg.append(robot.view());
        put_word(msg, xi.bits);
        put_word(msg, yi.bits);
        msg.push_back(task);
        put_word(msg, uint256{static_cast<uint64_t>(ctx.block_number())});
        msg.append(tx.inputs);
        const Hash h = keccak256(msg);
        const uint256 digest = load_be(h.view());
        st.digest.set(digest);
        tr.digest = digest;

        if (!charge_work(ctx, tr, e0, m0, v0) || tx.failed || !ctx.ok()) return abort(kTokenFailure, true);
        tr.open = nullptr;
        while (tr.undo.size() > kUndoDepth) tr.undo.pop_front();
        return uint256{id};
    }

    void slot_reset(const Address& a) const { trees_.erase(a); }

    // ---- views ------------------------------------------------------------------------------------------

    Outcome<uint256> balance_of(CallContext& ctx, const Address& account) const {
        TreeStorage st(ctx);
        auto r = token::balance_of(ctx, st.token.get(), account);
        if (!r) return ctx.ok() ? ctx.revert_data(r.error().output) : ctx.halt();
        return *r;
    }
    Outcome<uint256> total_supply(CallContext& ctx) const {
        TreeStorage st(ctx);
        const bytes in = vm::native::abi_encode_call("totalSupply()");
        vm::native::CallResult r = ctx.static_call(st.token.get(), in);
        if (!r.ok() || r.output.size() < 32) return ctx.ok() ? ctx.revert(kTokenFailure) : ctx.halt();
        return load_be32(r.output.data());
    }
    uint256 report_count(CallContext& ctx) const { return TreeStorage(ctx).report_count.get(); }
    Outcome<std::tuple<Address, Int256, Int256, uint8_t, uint256, Int256, uint8_t, uint64_t>> get_report(
        CallContext& ctx, const uint256& id) const {
        TreeStorage st(ctx);
        if (id >= st.report_count.get()) return ctx.revert(kUnknownReport);
        ReportSlots s = st.reports[id];
        return std::tuple{s.robot.get(),
                          Int256::from_int64(s.x.get()),
                          Int256::from_int64(s.y.get()),
                          s.task.get(),
                          s.deposit.get(),
                          s.reward.get(),
                          s.status.get(),
                          s.block_number.get()};
    }
    std::vector<uint256> reports_of(CallContext& ctx, const Address& robot) const {
        TreeStorage st(ctx);
        Array<uint256> a = st.reports_of[robot];
        const uint64_t n = a.length().w[0];
        std::vector<uint256> out;
        for (uint64_t i = 0; i < n && ctx.ok(); ++i) out.push_back(a.at(uint256{i}).get());
        return out;
    }
    uint256 deposits_of(CallContext& ctx, const Address& robot) const {
        return TreeStorage(ctx).deposits_of[robot].get();
    }
    uint256 outstanding(CallContext& ctx) const { return TreeStorage(ctx).outstanding.get(); }

    using Columns = std::tuple<std::vector<uint256>, std::vector<Int256>, std::vector<Int256>, std::vector<uint256>>;

    Outcome<Columns> proposals(CallContext& ctx) const {
        const std::optional<Decoded> d = read_params(ctx);
        if (!d) return ctx.ok() ? ctx.revert(kMathFailure) : ctx.halt();
        std::lock_guard lock(mutex_);
        Tree* tr = sync(ctx, *d);
        if (!tr) return ctx.revert(kMathFailure);
        const uint64_t v0 = tr->visits();
        Columns out;
        std::set<uint32_t> seen;
        for (uint32_t pid : tr->pending) {
            if (seen.contains(pid)) continue;
            auto members = tr->root.cluster_of(pid);
            if (!members) return ctx.revert(kMathFailure);
            seen.insert(members->begin(), members->end());
            std::vector<Point> obs;
            std::vector<uint256> dep;
            uint256 sum;
            for (uint32_t m : *members) {
                const Rep& r = tr->reps[m];
                if (r.status != kStatusPending || !r.deposit) continue;
                obs.push_back(r.p);
                dep.push_back(r.deposit);
                sum += r.deposit;
            }
            auto c = cluster_centre(obs, dep);
            if (!c) continue;
            std::get<0>(out).push_back(uint256{members->front()});
            std::get<1>(out).push_back(Int256::from_int64(c->x_um));
            std::get<2>(out).push_back(Int256::from_int64(c->y_um));
            std::get<3>(out).push_back(sum);
        }
        if (!ctx.charge(static_cast<int64_t>(tr->visits() - v0) * kVisitGas)) return ctx.halt();
        return out;
    }

    std::tuple<std::vector<uint256>, std::vector<Int256>, std::vector<Int256>> consensus_set(CallContext& ctx) const {
        TreeStorage st(ctx);
        const uint64_t delay = st.removal_delay.get();
        const uint64_t now = static_cast<uint64_t>(ctx.block_number());
        const uint64_t n = st.landmarks.length().w[0];
        std::tuple<std::vector<uint256>, std::vector<Int256>, std::vector<Int256>> out;
        for (uint64_t i = 0; i < n && ctx.ok(); ++i) {
            LandmarkSlots l = st.landmarks.at(uint256{i});
            if (!l.active.get()) continue;
            if (delay && l.confirmed_block.get() + delay <= now) continue;
            std::get<0>(out).push_back(uint256{i});
            std::get<1>(out).push_back(Int256::from_int64(l.x.get()));
            std::get<2>(out).push_back(Int256::from_int64(l.y.get()));
        }
        return out;
    }
    uint256 landmark_count(CallContext& ctx) const { return TreeStorage(ctx).landmarks.length(); }
    Outcome<std::tuple<Int256, Int256, uint64_t, bool>> get_landmark(CallContext& ctx, const uint256& id) const {
        TreeStorage st(ctx);
        if (id >= st.landmarks.length()) return ctx.revert(kUnknownLandmark);
        LandmarkSlots l = st.landmarks.at(id);
        const uint64_t delay = st.removal_delay.get();
        const bool active =
            l.active.get() && !(delay && l.confirmed_block.get() + delay <= static_cast<uint64_t>(ctx.block_number()));
        return std::tuple{Int256::from_int64(l.x.get()), Int256::from_int64(l.y.get()), l.confirmed_block.get(),
                          active};
    }

    /// Node `node`'s clustering, the report ids of a local index list.
    static GrfClustering* node_of(Tree& tr, uint8_t node) {
        return node == kNodeRoot        ? &tr.root
               : node == kNodeLandmark  ? &tr.n1
               : node == kNodeFreeSpace ? &tr.n2
                                        : nullptr;
    }
    static uint32_t report_of(const Tree& tr, uint8_t node, uint32_t local) {
        return node == kNodeRoot ? local : node == kNodeLandmark ? tr.n1_ids[local] : tr.n2_ids[local];
    }

    Outcome<std::tuple<std::vector<uint256>, std::vector<Int256>, std::vector<Int256>, std::vector<uint256>,
                       std::vector<uint256>>>
    clusters(CallContext& ctx, uint8_t node) const {
        if (node > kNodeFreeSpace) return ctx.revert(kBadNode);
        const std::optional<Decoded> d = read_params(ctx);
        if (!d) return ctx.ok() ? ctx.revert(kMathFailure) : ctx.halt();
        std::lock_guard lock(mutex_);
        Tree* tr = sync(ctx, *d);
        if (!tr) return ctx.revert(kMathFailure);
        GrfClustering* c = node_of(*tr, node);
        const uint64_t v0 = tr->visits();
        std::tuple<std::vector<uint256>, std::vector<Int256>, std::vector<Int256>, std::vector<uint256>,
                   std::vector<uint256>>
            out;
        for (const auto& members : c->clusters()) {
            std::vector<Point> obs;
            std::vector<uint256> w;
            std::vector<uint256> ones;
            uint256 sum;
            uint64_t size = 0;
            uint32_t first = UINT32_MAX;
            for (uint32_t local : members) {
                const uint32_t rid = report_of(*tr, node, local);
                if (rid == UINT32_MAX) continue;  // a landmark of G in O_F
                first = std::min(first, rid);
                const Rep& r = tr->reps[rid];
                obs.push_back(r.p);
                w.push_back(r.deposit);
                ones.push_back(uint256{1});
                sum += r.deposit;
                ++size;
            }
            if (size == 0) continue;
            // eq. 5 with the deposits; a cluster without deposits is centred on its plain mean.
            auto centre = sum ? cluster_centre(obs, w) : cluster_centre(obs, ones);
            if (!centre) continue;
            std::get<0>(out).push_back(uint256{first});
            std::get<1>(out).push_back(Int256::from_int64(centre->x_um));
            std::get<2>(out).push_back(Int256::from_int64(centre->y_um));
            std::get<3>(out).push_back(uint256{size});
            std::get<4>(out).push_back(sum);
        }
        if (!ctx.charge(static_cast<int64_t>(tr->visits() - v0) * kVisitGas)) return ctx.halt();
        return out;
    }

    Outcome<std::vector<uint256>> cluster_of(CallContext& ctx, uint8_t node, const uint256& report_id) const {
        if (node > kNodeFreeSpace) return ctx.revert(kBadNode);
        const std::optional<Decoded> d = read_params(ctx);
        if (!d) return ctx.ok() ? ctx.revert(kMathFailure) : ctx.halt();
        std::lock_guard lock(mutex_);
        Tree* tr = sync(ctx, *d);
        if (!tr) return ctx.revert(kMathFailure);
        if (report_id >= uint256{tr->reps.size()}) return ctx.revert(kUnknownReport);
        const Rep& r = tr->reps[report_id.w[0]];
        uint32_t local = static_cast<uint32_t>(report_id.w[0]);
        if (node == kNodeLandmark || node == kNodeFreeSpace) {
            const uint8_t want = node == kNodeLandmark ? kTaskLandmark : kTaskFreeSpace;
            if (r.task != want) return std::vector<uint256>{};
            local = r.n_local;
        }
        const uint64_t v0 = tr->visits();
        auto members = node_of(*tr, node)->cluster_of(local);
        if (!members) return ctx.revert(kMathFailure);
        std::vector<uint256> out;
        for (uint32_t m : *members) {
            const uint32_t rid = report_of(*tr, node, m);
            if (rid != UINT32_MAX) out.push_back(uint256{rid});
        }
        if (!ctx.charge(static_cast<int64_t>(tr->visits() - v0) * kVisitGas)) return ctx.halt();
        return out;
    }

    ParamsTuple params(CallContext& ctx) const {
        TreeStorage t(ctx);
        return ParamsTuple{
            t.mode.get(),          t.token.get(),          t.swarm_size.get(),         t.q_num.get(),
            t.q_den.get(),         t.initial_supply.get(), t.landmark_inflation.get(), t.explore_num.get(),
            t.explore_den.get(),   t.root_sigma.get(),     t.landmark_sigma.get(),     t.free_sigma.get(),
            t.noise_shift.get(),   t.root_tol.get(),       t.landmark_tol.get(),       t.max_steps.get(),
            t.neighbour_cap.get(), t.distance_scale.get(), t.removal_delay.get()};
    }

    mutable std::mutex mutex_;
    mutable std::map<Address, std::unique_ptr<Tree>> trees_;
};

}  // namespace

bytes code() {
    return vm::native::native_code(kKind);
}

Address default_task_tree_address() noexcept {
    Address a;
    a.bytes[18] = static_cast<uint8_t>(kDefaultTaskTreeAddressLow >> 8);
    a.bytes[19] = static_cast<uint8_t>(kDefaultTaskTreeAddressLow);
    return a;
}

Address default_token_address() noexcept {
    Address a;
    a.bytes[18] = static_cast<uint8_t>(kDefaultTokenAddressLow >> 8);
    a.bytes[19] = static_cast<uint8_t>(kDefaultTokenAddressLow);
    return a;
}

const char* to_string(TaskTreeError e) noexcept {
    switch (e) {
        case TaskTreeError::invalid_quota:
            return "task tree: q_r_num / q_r_den must satisfy 1 <= num <= den <= 2^32";
        case TaskTreeError::invalid_swarm_size:
            return "task tree: swarm_size must be at least 1";
        case TaskTreeError::invalid_length_scale:
            return "task tree: length scales must be in 1..2^30 um";
        case TaskTreeError::invalid_noise:
            return "task tree: grf_noise_shift must be in 0..30";
        case TaskTreeError::invalid_tolerance:
            return "task tree: tolerances must not be negative";
        case TaskTreeError::invalid_steps:
            return "task tree: max_descent_steps and neighbour_cap must be in 1..256";
        case TaskTreeError::invalid_distance:
            return "task tree: distance_scale_um must be at least 1";
        case TaskTreeError::invalid_exploration:
            return "task tree: exploration_factor_den must be at least 1";
        case TaskTreeError::zero_token:
            return "task tree: token address is zero";
        case TaskTreeError::supply_overflow:
            return "task tree: swarm_size * per_robot_balance overflows";
    }
    return "task tree: unknown error";
}

uint256 initial_supply(const TaskTreeParams& params) noexcept {
    if (params.initial_supply) return params.initial_supply;
    return uint256{params.swarm_size} * params.per_robot_balance;
}

uint256 landmark_inflation(const TaskTreeParams& params) noexcept {
    if (params.landmark_inflation) return params.landmark_inflation;
    return initial_supply(params) / uint256{15};
}

Result<void, TaskTreeError> validate(const TaskTreeParams& p) noexcept {
    constexpr uint64_t kMaxQuota = uint64_t{1} << 32;
    if (p.q_r_num < 1 || p.q_r_num > p.q_r_den || p.q_r_den > kMaxQuota) return fail(TaskTreeError::invalid_quota);
    if (p.swarm_size == 0) return fail(TaskTreeError::invalid_swarm_size);
    constexpr int64_t kMaxSigma = int64_t{1} << 30;
    for (int64_t s : {p.root_length_scale_um, p.landmark_length_scale_um, p.free_length_scale_um})
        if (s < 1 || s > kMaxSigma) return fail(TaskTreeError::invalid_length_scale);
    if (p.grf_noise_shift > 30) return fail(TaskTreeError::invalid_noise);
    if (p.root_tolerance_um < 0 || p.landmark_tolerance_um < 0) return fail(TaskTreeError::invalid_tolerance);
    if (p.max_descent_steps < 1 || p.max_descent_steps > 256 || p.neighbour_cap < 1 || p.neighbour_cap > 256)
        return fail(TaskTreeError::invalid_steps);
    if (p.distance_scale_um < 1) return fail(TaskTreeError::invalid_distance);
    if (p.exploration_factor_den == 0) return fail(TaskTreeError::invalid_exploration);
    if (p.token.is_zero()) return fail(TaskTreeError::zero_token);
    if (!p.initial_supply && p.per_robot_balance && uint256::max() / p.per_robot_balance < uint256{p.swarm_size})
        return fail(TaskTreeError::supply_overflow);
    return {};
}

Result<std::map<uint256, uint256>, TaskTreeError> genesis_storage(const TaskTreeParams& params) {
    if (auto v = validate(params); !v) return fail(v.error());
    vm::native::MapStorage storage;
    TreeStorage t(storage);
    t.token.set(params.token);
    t.mode.set(params.mode == Mode::m ? 1 : 0);
    t.noise_shift.set(static_cast<uint8_t>(params.grf_noise_shift));
    t.swarm_size.set(params.swarm_size);
    t.q_num.set(params.q_r_num);
    t.q_den.set(params.q_r_den);
    t.max_steps.set(params.max_descent_steps);
    t.neighbour_cap.set(params.neighbour_cap);
    t.initial_supply.set(initial_supply(params));
    t.landmark_inflation.set(landmark_inflation(params));
    t.explore_num.set(params.exploration_factor_num);
    t.explore_den.set(params.exploration_factor_den);
    t.removal_delay.set(params.removal_delay_blocks);
    t.redescent_cap.set(kRedescentCap);
    t.root_sigma.set(params.root_length_scale_um);
    t.landmark_sigma.set(params.landmark_length_scale_um);
    t.free_sigma.set(params.free_length_scale_um);
    t.root_tol.set(params.root_tolerance_um);
    t.landmark_tol.set(params.landmark_tolerance_um);
    t.distance_scale.set(params.distance_scale_um);
    t.distance_penalty.set(params.distance_penalty ? 1 : 0);
    t.per_robot.set(params.per_robot_balance);
    return storage.slots();
}

std::unique_ptr<vm::native::NativeContract> make_task_tree() {
    return std::make_unique<TaskTree>();
}

Result<const vm::native::NativeContract*, vm::native::RegistryError> register_task_tree(
    vm::native::NativeRegistry& registry) {
    return registry.add(make_task_tree());
}

}  // namespace swarm::contracts::task_tree
