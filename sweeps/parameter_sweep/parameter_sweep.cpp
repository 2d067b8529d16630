// The pooled rounds of a parameter sweep. Each grid point's sweep runs its own
// plan and strategy, unchanged, on a driver thread of its own; a driver only does
// the bracket arithmetic between rounds and blocks while its round is solved.
// The coordinator (the calling thread) waits until every driver under way has
// asked for its next round or finished, solves all those tasks as one round of
// the executor (threads here, or MPI ranks), hands each driver its results and
// lets new grid points start, in grid order, as others finish.
//
// Determinism: a task's numbers are a function of the task alone, and what a
// driver asks for next depends only on its own results, so every grid point's
// tasks — and its τ* — are those of the single sweep of its values, whatever the
// thread count, the ranks, or concurrent_points. Run-wide ids are given in the
// order the pooled rounds take the tasks (drivers in grid order): the same ids
// again when a resumed run replays the plan.
#include "sweeps/parameter_sweep.hpp"

#include <algorithm>
#include <condition_variable>
#include <deque>
#include <map>
#include <mutex>
#include <thread>

#include "engine/errors.hpp"
#include "engine/validate.hpp"
#include "sweeps/campaign/bytes.hpp"
#include "sweeps/campaign/round_executor.hpp"
#include "sweeps/time_sweep/sweep_plan.hpp"
#include "sweeps/time_sweep/tau_task.hpp"

namespace attain {

namespace {

using time_sweep::StartOutcome;
using time_sweep::TauTask;
using time_sweep::TauTaskSolver;

struct PointTask {
  int id = 0;  // run-wide
  int point = 0;
  const TauTaskSolver* solver = nullptr;  // the grid point's (not packed: a remote rank has its own)
  TauTask task;
};

std::string pack_point_task(const PointTask& t) {
  campaign::ByteWriter w;
  w.i64(t.id);
  w.i64(t.point);
  w.str(time_sweep::pack_tau_task(t.task));
  return w.take();
}

// The round executor's client: a grid point's task, solved by that point's solver.
class PointTaskClient {
 public:
  using Task = PointTask;
  using Part = StartOutcome;
  using Result = PointTauResult;
  using Scratch = Rk4Workspace;

  // floor: the cost floor every point's solver shares (it depends on phi_tolerance
  // and the solver options, which are not swept).
  PointTaskClient(const ParameterGrid& grid, double floor) : grid_(grid), floor_(floor) {}

  [[nodiscard]] int task_id(const PointTask& t) const { return t.id; }
  [[nodiscard]] std::string pack_task(const PointTask& t) const { return pack_point_task(t); }
  [[nodiscard]] int parts(const PointTask& t) const { return t.solver->parts(t.task); }
  [[nodiscard]] Rk4Workspace make_scratch() const { return {}; }
  [[nodiscard]] StartOutcome solve_part(const PointTask& t, int part, Rk4Workspace& ws) const {
    return t.solver->solve_part(t.task, part, ws);
  }
  [[nodiscard]] bool settles(const StartOutcome& o) const { return o.solution.cost <= floor_; }
  [[nodiscard]] PointTauResult assemble(const PointTask& t, std::vector<std::optional<StartOutcome>>& parts,
                                        Rk4Workspace& ws) const {
    PointTauResult r;
    static_cast<TauResult&>(r) = t.solver->assemble(t.task, parts, ws);
    r.point_task = r.id;
    r.id = t.id;
    r.point = t.point;
    r.values = grid_.values(t.point);
    return r;
  }
  void check_resumed(const PointTask& t, const PointTauResult& r) const {
    if (r.point != t.point || r.point_task != t.task.id)
      throw InputError("cannot resume: stored task " + std::to_string(t.id) + " is task " +
                       std::to_string(r.point_task) + " of grid point " + std::to_string(r.point) +
                       ", but this spec plans task " + std::to_string(t.task.id) + " of grid point " +
                       std::to_string(t.point) + " under that id");
    if (r.values != grid_.values(t.point))
      throw InputError("cannot resume: stored task " + std::to_string(t.id) + " was solved at " +
                       describe_values(r.values) + ", but grid point " + std::to_string(t.point) + " of this spec is " +
                       grid_.describe(t.point));
    TauResult local = r;
    local.id = r.point_task;
    t.solver->check_resumed(t.task, local);
  }

 private:
  [[nodiscard]] std::string describe_values(const std::vector<double>& v) const {
    std::string s;
    for (std::size_t a = 0; a < v.size() && a < grid_.axes.size(); ++a)
      s += (a ? ", " : "") + grid_.axes[a].name + " = " + format_number(v[a]);
    return s;
  }

  const ParameterGrid& grid_;
  double floor_;
};

double shared_floor(const ParameterSweepConfig& c) { return TauTaskSolver(c.base).floor(); }

// Thrown into a waiting driver when the run ends early (stopped, or an error
// elsewhere); not a std::exception, so that nothing on the way mistakes it for a
// task's failure.
struct DriverAborted {};

class PooledRounds {
 public:
  PooledRounds(const ParameterSweepConfig& config, campaign::Campaign<PointTauResult>& campaign)
      : config_(config), campaign_(campaign), client_(config.grid, shared_floor(config)) {}

  ParameterSweepOutcome run();

 private:
  enum class State { kRunning, kWaiting, kDone };

  // One grid point's sweep, on its own thread.
  class Driver final : public time_sweep::RoundRunner {
   public:
    Driver(PooledRounds& pool, int point)
        : pool_(pool), point_(point), config_(pool.config_.grid.config_at(pool.config_.base, point)) {
      thread_ = std::thread([this] { main(); });
    }
    ~Driver() override {
      if (!thread_.joinable()) return;
      {
        std::lock_guard lock(pool_.mutex_);
        pool_.aborted_ = pool_.aborted_ || state_ != State::kDone;  // never join a driver left waiting
      }
      pool_.driver_wake_.notify_all();
      thread_.join();
    }
    Driver(const Driver&) = delete;
    Driver& operator=(const Driver&) = delete;

    std::vector<TauResult> run_round(const TauTaskSolver& solver, const std::vector<TauTask>& tasks) override {
      if (tasks.empty()) return {};  // nothing to pool (the RoundRunner contract)
      std::unique_lock lock(pool_.mutex_);
      solver_ = &solver;
      request_ = tasks;
      state_ = State::kWaiting;
      pool_.coordinator_wake_.notify_one();
      pool_.driver_wake_.wait(lock, [&] { return state_ == State::kRunning || pool_.aborted_; });
      if (state_ != State::kRunning) throw DriverAborted{};
      return std::move(response_);
    }

   private:
    friend class PooledRounds;

    void main() {
      try {
        PointOutcome o;
        o.point = point_;
        o.sweep = time_sweep::run_plan(config_, *this);
        // Before the tasks' controls go: the polish starts from them.
        if (pool_.config_.polish) o.polish = polish_keeping_the_sweep(config_, o.sweep);
        o.policy = make_policy(config_, o.sweep, o.polish);
        // The policy keeps the one control the table needs; the memory of the others goes.
        for (TauResult& t : o.sweep.tasks) std::vector<double>().swap(t.u);
        o.run_ids = run_ids_;
        outcome_ = std::move(o);
      } catch (const DriverAborted&) {
      } catch (...) {
        error_ = std::current_exception();
      }
      std::lock_guard lock(pool_.mutex_);
      state_ = State::kDone;
      pool_.coordinator_wake_.notify_one();
    }

    PooledRounds& pool_;
    int point_;
    TimeSweepConfig config_;
    std::thread thread_;
    // Guarded by pool_.mutex_ (outcome_, error_ and run_ids_ are handed over by the
    // state changes and the join):
    State state_ = State::kRunning;
    const TauTaskSolver* solver_ = nullptr;
    std::vector<TauTask> request_;
    std::vector<TauResult> response_;
    std::vector<int> run_ids_;
    std::exception_ptr error_;
    PointOutcome outcome_;
  };

  void abort_all(std::vector<std::unique_ptr<Driver>>& live) {
    {
      std::lock_guard lock(mutex_);
      aborted_ = true;
    }
    driver_wake_.notify_all();
    live.clear();  // joins
  }

  const ParameterSweepConfig& config_;
  campaign::Campaign<PointTauResult>& campaign_;
  PointTaskClient client_;
  std::mutex mutex_;
  std::condition_variable coordinator_wake_, driver_wake_;
  bool aborted_ = false;
};

ParameterSweepOutcome PooledRounds::run() {
  const auto points = static_cast<int>(config_.grid.size());
  ParameterSweepOutcome out;
  out.points.resize(static_cast<std::size_t>(points));
  std::vector<std::unique_ptr<Driver>> live;                                            // in grid order
  live.reserve(static_cast<std::size_t>(std::min(config_.concurrent_points, points)));  // no throw once started
  int next_point = 0, next_id = 0;
  try {
    for (;;) {
      while (static_cast<int>(live.size()) < config_.concurrent_points && next_point < points)
        live.push_back(std::make_unique<Driver>(*this, next_point++));
      if (live.empty()) break;
      std::vector<std::unique_ptr<Driver>> done;
      std::vector<PointTask> tasks;
      std::vector<Driver*> asking;
      std::vector<std::size_t> asked;  // tasks per asking driver
      {
        std::unique_lock lock(mutex_);
        coordinator_wake_.wait(lock, [&] {
          return std::all_of(live.begin(), live.end(), [](const auto& d) { return d->state_ != State::kRunning; });
        });
        for (auto it = live.begin(); it != live.end();) {
          if ((*it)->state_ == State::kDone) {
            done.push_back(std::move(*it));
            it = live.erase(it);
          } else {
            ++it;
          }
        }
        for (const auto& d : live) {
          asking.push_back(d.get());
          asked.push_back(d->request_.size());
          for (TauTask& t : d->request_) {
            d->run_ids_.push_back(next_id);
            tasks.push_back({next_id++, d->point_, d->solver_, std::move(t)});
          }
          d->request_.clear();
        }
      }
      for (auto& d : done) {
        d->thread_.join();
        if (d->error_) std::rethrow_exception(d->error_);
        out.points[static_cast<std::size_t>(d->point_)] = std::move(d->outcome_);
      }
      if (tasks.empty()) continue;
      std::vector<PointTauResult> results = campaign_.run_round(client_, tasks);
      out.tasks += static_cast<std::int64_t>(results.size());
      ++out.rounds;
      {
        std::lock_guard lock(mutex_);
        // Results come in task order, and the tasks were taken driver by driver.
        std::size_t k = 0;
        for (std::size_t a = 0; a < asking.size(); ++a) {
          Driver* d = asking[a];
          d->response_.clear();
          for (std::size_t j = 0; j < asked[a]; ++j, ++k) {
            ATTAIN_ASSERT(results[k].point == d->point_, "a pooled result goes back to its grid point");
            const int own_id = results[k].point_task;
            TauResult r = std::move(results[k]);
            r.id = own_id;
            d->response_.push_back(std::move(r));
          }
          d->state_ = State::kRunning;
        }
      }
      driver_wake_.notify_all();
    }
  } catch (...) {
    abort_all(live);
    throw;
  }
  return out;
}

}  // namespace

ParameterSweepOutcome run_parameter_sweep(const ParameterSweepConfig& config, const PointSink& sink,
                                          const std::vector<PointTauResult>* resume, const StopRequest& stop,
                                          campaign::RemoteSolver<PointTauResult>* remote) {
  config.validate();
  campaign::Campaign<PointTauResult> campaign({config.base.threads, sink, resume, stop, remote});
  PooledRounds pool(config, campaign);
  return pool.run();
}

struct PointTaskServer::State {
  // A grid point's problem, built the first time one of its tasks arrives.
  struct PointSolver {
    explicit PointSolver(TimeSweepConfig c) : config(std::move(c)), solver(config) {}
    TimeSweepConfig config;
    TauTaskSolver solver;  // refers to config
  };
  explicit State(const ParameterSweepConfig& c)
      : config(c), client(config.grid, shared_floor(c)), campaign({c.base.threads, {}, nullptr, {}, nullptr, true}) {}
  ParameterSweepConfig config;
  PointTaskClient client;
  campaign::Campaign<PointTauResult> campaign;
  // The grid points seen lately: the pooled rounds hold at most concurrent_points
  // of them, so older ones are let go (their memory: N·m bounds, per point).
  std::map<int, std::unique_ptr<PointSolver>> solvers;
  std::deque<int> seen;
};

PointTaskServer::PointTaskServer(const ParameterSweepConfig& config) : state_(std::make_unique<State>(config)) {}
PointTaskServer::~PointTaskServer() = default;

std::vector<PointTauResult> PointTaskServer::solve(const std::vector<std::string>& packed) {
  std::vector<PointTask> tasks;
  for (const std::string& p : packed) {
    campaign::ByteReader r(p);
    PointTask t;
    t.id = static_cast<int>(r.i64());
    t.point = static_cast<int>(r.i64());
    t.task = time_sweep::unpack_tau_task(r.str());
    auto& s = state_->solvers[t.point];
    if (!s) {
      s = std::make_unique<State::PointSolver>(state_->config.grid.config_at(state_->config.base, t.point));
      state_->seen.push_back(t.point);
    }
    t.solver = &s->solver;
    tasks.push_back(std::move(t));
  }
  // Let go of points beyond twice the pooled width, none of this batch's.
  const auto keep = static_cast<std::size_t>(2 * state_->config.concurrent_points);
  std::vector<int> in_batch;
  for (const PointTask& t : tasks) in_batch.push_back(t.point);
  std::size_t look = state_->seen.size();
  while (state_->seen.size() > keep && look-- > 0) {
    const int oldest = state_->seen.front();
    state_->seen.pop_front();
    if (std::find(in_batch.begin(), in_batch.end(), oldest) != in_batch.end())
      state_->seen.push_back(oldest);
    else
      state_->solvers.erase(oldest);
  }
  return state_->campaign.run_round(state_->client, tasks);
}

}  // namespace attain
