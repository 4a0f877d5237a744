// pareto_job: `pipewalker pareto` without its command line (app/) — see app/pareto.hpp.
#include "app/pareto.hpp"

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>

#include <nlohmann/json.hpp>

#include "app/design_outputs.hpp"
#include "core/parameters.hpp"
#include "io/output_safety.hpp"
#include "io/pareto_file.hpp"
#include "optim/objective.hpp"
#include "optim/pareto_adapter.hpp"
#include "sweep/evaluate.hpp"
#include "sweep/progress.hpp"

namespace pw::app {
namespace {

namespace fs = std::filesystem;

// The robot's front: variables -> designs (with [define]) -> the sweep's evaluation of the whole
// population on TBB (evaluate_design_list) -> objectives and constraints (expressions of the
// outputs and keys). Violation: the gait constraints' breach in metres (plus 0.001) for a design
// that cannot walk; each broken constraint side by c / max(|bound|, 1e-12); 10 where a derived
// value is not allowed.
class RobotFront final : public optim::MultiObjective {
 public:
  RobotFront(const Job& job, std::vector<optim::Variable> vars, std::shared_ptr<const optim::GoalSpec> goal, int threads)
      : job_(job), vars_(std::move(vars)), threads_(threads),
        gait_(optim::make_speed_objective(job.design, vars_, job.define)),
        goal_(optim::make_goal_state(std::move(goal))) {}

  std::size_t dimension() const override { return vars_.size(); }
  std::size_t objective_count() const override { return goal_.spec->objectives.size(); }
  std::vector<double> lower_bounds() const override {
    std::vector<double> v;
    for (const auto& x : vars_) v.push_back(x.lower);
    return v;
  }
  std::vector<double> upper_bounds() const override {
    std::vector<double> v;
    for (const auto& x : vars_) v.push_back(x.upper);
    return v;
  }

  void evaluate(std::span<const double> x, std::span<double> f, std::span<double> v) override {
    const std::size_t dim = vars_.size(), nobj = objective_count(), nout = design_output_names().size();
    const std::size_t n = x.size() / dim;
    std::vector<Design> designs(n);
    std::vector<char> valid(n, 1);
    std::vector<std::string> keys;
    for (const auto& var : vars_) keys.push_back(var.key);
    std::vector<std::vector<double>> values(dim);  // [variable][valid design]
    for (std::size_t i = 0; i < n; ++i) {
      const std::span<const double> xi = x.subspan(i * dim, dim);
      if (optim::build_design(gait_, xi, designs[i])) {
        valid[i] = 0;
        continue;
      }
      for (std::size_t k = 0; k < dim; ++k) values[k].push_back(xi[k]);
    }
    SweepColumns columns;
    evaluate_design_list(job_, points_from_columns(keys, values), threads_, columns);  // [define], [scenarios]
    std::vector<double> out(nout);
    for (std::size_t i = 0, row = 0; i < n; ++i) {
      if (!valid[i]) {
        for (std::size_t k = 0; k < nobj; ++k) f[i * nobj + k] = 0.0;
        v[i] = 10.0;
        outputs.insert(outputs.end(), nout, std::nan(""));
        continue;
      }
      output_row(columns, row++, out);
      outputs.insert(outputs.end(), out.begin(), out.end());
      goal_.outputs = out;
      goal_.expressions.set(designs[i], out);
      for (std::size_t k = 0; k < nobj; ++k) {
        const double e = optim::objective_value(goal_, k);
        f[i * nobj + k] = goal_.spec->objectives[k].sense == Sense::Maximize ? -e : e;
      }
      double viol = 0.0;
      if (!optim::walks(goal_)) {
        viol += 1e-3;
        const std::vector<double> c = optim::constraints(gait_, x.subspan(i * dim, dim));
        for (double cj : c) viol += std::max(0.0, cj);
      }
      for (std::size_t j = 0; j < goal_.sides.size(); ++j) {
        const double c = optim::side_c(goal_, j);
        if (c > 0) viol += c / std::max(std::abs(goal_.sides[j].bound), 1e-12);
      }
      v[i] = viol;
    }
  }

  std::vector<double> outputs;  // (E, outputs) of every evaluation, in order

 private:
  const Job& job_;
  std::vector<optim::Variable> vars_;
  int threads_;
  optim::SpeedObjective gait_;  // builds designs, gives the gait constraints (no goal: no evaluation)
  optim::GoalState goal_;       // expressions of the outputs and keys (this thread's)
};

std::string output_path(const ParetoRequest& r, const Job& job) {
  if (!r.output.empty()) return r.output;
  if (!job.output.file.empty()) return job.output.file;
  return (fs::path("results") / (fs::path(job.path).stem().string() + ".h5")).string();
}

// The checkpoint, two files next to the output: OUT.checkpoint (rewritten after every generation:
// a header naming the job's fingerprint and the number E of evaluations, then the adapter's
// bytes) and OUT.checkpoint-log (appended: one row per evaluation, its x, f, v, generation and
// outputs as doubles). The log is appended before the checkpoint is renamed into place, so it
// always holds at least E rows; rows past E (a kill in between) are cut on resume.
constexpr const char* kMagic = "pipewalker pareto checkpoint 2";

std::string checkpoint_log_path(const std::string& checkpoint) { return checkpoint + "-log"; }

void write_checkpoint(const std::string& path, std::uint64_t fingerprint, std::uint64_t evaluations, const std::string& state) {
  const std::string tmp = path + ".tmp-" + std::to_string(::getpid());
  {
    std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
    const std::string head = std::string(kMagic) + " " + std::to_string(fingerprint) + " " + std::to_string(evaluations) + "\n";
    f.write(head.data(), std::streamsize(head.size()));
    f.write(state.data(), std::streamsize(state.size()));
    f.flush();
    if (!f) throw std::runtime_error("cannot write the checkpoint '" + tmp + "': " + std::strerror(errno));
  }
  // rename(2) replaces the old checkpoint atomically: a kill at any moment leaves the old or the
  // new one whole. No fsync per generation (a checkpoint is rewritten many times a second); after
  // a power loss a damaged checkpoint is refused by --resume, and --force starts over.
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const int err = errno;
    std::remove(tmp.c_str());
    throw std::runtime_error("cannot write the checkpoint '" + path + "': " + std::strerror(err));
  }
}

struct Checkpoint {
  std::string state;
  std::uint64_t evaluations = 0;
};

// The adapter's bytes and E of a checkpoint of this job; InputError otherwise.
Checkpoint read_checkpoint(const std::string& path, std::uint64_t fingerprint) {
  std::ifstream f(path, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  const std::string b = ss.str();
  if (b.compare(0, std::strlen(kMagic), kMagic) != 0) throw InputError(path + ": not a pareto checkpoint; --force starts over");
  const std::string head = std::string(kMagic) + " " + std::to_string(fingerprint) + " ";
  if (b.compare(0, head.size(), head) != 0)
    throw InputError(path + ": a checkpoint of another job (or another pipewalker version); --force starts over");
  const auto nl = b.find('\n', head.size());
  if (nl == std::string::npos) throw InputError(path + ": the checkpoint is damaged; --force starts over");
  Checkpoint c;
  c.evaluations = std::stoull(b.substr(head.size(), nl - head.size()));
  c.state = b.substr(nl + 1);
  return c;
}

// The log's first `evaluations` rows into a history and the outputs; the log cut to them.
void read_checkpoint_log(const std::string& path, std::uint64_t evaluations, std::size_t dim, std::size_t nobj, std::size_t nout,
                         optim::ParetoState& h, std::vector<double>& outputs) {
  const std::size_t row = dim + nobj + 2 + nout;
  std::error_code ec;
  const auto bytes = fs::file_size(path, ec);
  if (ec || bytes < evaluations * row * sizeof(double))
    throw InputError(path + ": the checkpoint's log is missing or shorter than the checkpoint; --force starts over");
  std::vector<double> v(evaluations * row);
  std::ifstream f(path, std::ios::binary);
  f.read(reinterpret_cast<char*>(v.data()), std::streamsize(v.size() * sizeof(double)));
  if (!f) throw InputError(path + ": cannot read the checkpoint's log; --force starts over");
  f.close();
  fs::resize_file(path, evaluations * row * sizeof(double), ec);
  for (std::size_t i = 0; i < evaluations; ++i) {
    const double* r = v.data() + i * row;
    h.x.insert(h.x.end(), r, r + dim);
    h.f.insert(h.f.end(), r + dim, r + dim + nobj);
    h.v.push_back(r[dim + nobj]);
    h.generation_of.push_back(std::int32_t(r[dim + nobj + 1]));
    outputs.insert(outputs.end(), r + dim + nobj + 2, r + row);
  }
}

// Appends evaluations [from, state.evaluations()) to the log.
void append_checkpoint_log(const std::string& path, const optim::ParetoState& s, std::size_t from, std::size_t dim,
                           std::size_t nobj, const std::vector<double>& outputs, std::size_t nout) {
  std::ofstream f(path, std::ios::binary | std::ios::app);
  std::vector<double> r(dim + nobj + 2 + nout);
  for (std::size_t i = from; i < s.evaluations(); ++i) {
    std::copy_n(s.x.begin() + std::ptrdiff_t(i * dim), dim, r.begin());
    std::copy_n(s.f.begin() + std::ptrdiff_t(i * nobj), nobj, r.begin() + std::ptrdiff_t(dim));
    r[dim + nobj] = s.v[i];
    r[dim + nobj + 1] = s.generation_of[i];
    std::copy_n(outputs.begin() + std::ptrdiff_t(i * nout), nout, r.begin() + std::ptrdiff_t(dim + nobj + 2));
    f.write(reinterpret_cast<const char*>(r.data()), std::streamsize(r.size() * sizeof(double)));
  }
  f.flush();
  if (!f) throw std::runtime_error("cannot write the checkpoint's log '" + path + "': " + std::strerror(errno));
}

// Test-only: PIPEWALKER_TEST_PARETO_KILL_AFTER=K kills the process (SIGKILL) once generation K's
// checkpoint is written. Only tests set it.
int kill_after_generation() {
  const char* e = std::getenv("PIPEWALKER_TEST_PARETO_KILL_AFTER");
  return e && *e ? std::atoi(e) : -1;
}

// A checkpoint after the first generation, then after a generation at least this long after the
// last one (PIPEWALKER_CHECKPOINT_SECONDS, default 1 s), and after the generation a test kills at.
double checkpoint_interval_seconds() {
  const char* e = std::getenv("PIPEWALKER_CHECKPOINT_SECONDS");
  if (e && *e) {
    char* end = nullptr;
    const double v = std::strtod(e, &end);
    if (end && *end == '\0' && v >= 0) return v;
  }
  return 1.0;
}

std::string num(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

}  // namespace

std::string pareto_checkpoint_path(const std::string& output) { return output + ".checkpoint"; }

ParetoRunResult pareto_job(const Job& job, const ParetoRequest& req) {
  const ParetoSpec& spec = job.pareto;
  if (!spec.present) throw InputError(job.path + ": no [pareto] table (objectives, variables, ...)");
  std::vector<optim::Variable> vars;
  for (const auto& v : spec.variables) vars.push_back({v.key, v.lower, v.upper});
  auto goal = std::make_shared<optim::GoalSpec>();
  goal->objectives = spec.objectives;
  goal->constraints = spec.constraints;
  goal->evaluator = std::make_shared<SweepDesignEvaluator>(scenario_set(job));
  std::unique_ptr<RobotFront> front;
  try {
    front = std::make_unique<RobotFront>(job, vars, goal, req.threads);
  } catch (const std::invalid_argument& e) {
    throw InputError(job.path + ": [pareto]: " + e.what());
  }

  ParetoRunResult run;
  const std::string out = output_path(req, job);
  check_output_path(out, {{"job file", job.path}}, "output");
  std::error_code ec;
  if (fs::exists(out, ec) && !req.force) throw InputError("output '" + out + "' exists; use --force to overwrite");
  remove_stale_part_files(out);
  run.checkpoint = pareto_checkpoint_path(out);
  const std::uint64_t fp = job_fingerprint(job);
  const std::string log = checkpoint_log_path(run.checkpoint);
  const std::size_t dim = vars.size(), nobj = spec.objectives.size(), nout = design_output_names().size();
  std::string resume;
  optim::ParetoState history;
  std::size_t logged = 0;  // evaluations in the log
  if (fs::exists(run.checkpoint, ec)) {
    if (req.resume) {
      Checkpoint c = read_checkpoint(run.checkpoint, fp);
      read_checkpoint_log(log, c.evaluations, dim, nobj, nout, history, front->outputs);
      resume = std::move(c.state);
      logged = c.evaluations;
    } else if (!req.force) {
      throw InputError("'" + run.checkpoint + "' holds an interrupted run of " + out +
                       ": --resume continues it, --force starts over");
    }
  }
  if (resume.empty()) fs::remove(log, ec);  // a fresh run: a fresh log

  optim::ParetoOptions options;
  options.method = spec.method;
  options.population = spec.population;
  options.generations = spec.generations;
  options.seed = spec.seed;
  for (std::size_t k = 0; k < spec.reference.size(); ++k)
    options.reference.push_back(spec.objectives[k].sense == Sense::Maximize ? -spec.reference[k] : spec.reference[k]);

  const int kill_after = kill_after_generation();
  const bool log_lines = !req.quiet && !::isatty(STDERR_FILENO);
  Progress progress("pareto", std::uint64_t(spec.population) * std::uint64_t(spec.generations + 1), req.quiet);
  optim::ParetoHooks hooks;
  const double interval = checkpoint_interval_seconds();
  auto last_checkpoint = std::chrono::steady_clock::now();
  hooks.want_checkpoint = [&](int g) {
    return g == 0 || g == kill_after ||
           std::chrono::duration<double>(std::chrono::steady_clock::now() - last_checkpoint).count() >= interval;
  };
  hooks.checkpoint = [&](int g, const std::string& bytes, const optim::ParetoState& st) {
    last_checkpoint = std::chrono::steady_clock::now();
    append_checkpoint_log(log, st, logged, dim, nobj, front->outputs, nout);
    logged = st.evaluations();
    write_checkpoint(run.checkpoint, fp, logged, bytes);
    if (g == kill_after) std::raise(SIGKILL);
  };
  hooks.progress = [&](int g, double hv, std::size_t n) {
    progress.add(std::uint64_t(spec.population));
    if (log_lines)
      std::fprintf(stderr, "pareto: generation %d/%d: %zu designs on the front, hypervolume %s\n", g, spec.generations, n,
                   num(hv).c_str());
  };
  if (req.stop) hooks.stop = [&](int) { return req.stop->load(); };
  optim::ParetoResult r;
  try {
    r = optim::evolve_front(*front, options, hooks, resume, std::move(history));
  } catch (const std::invalid_argument& e) {
    throw InputError(run.checkpoint + ": " + e.what());
  }
  progress.finish();
  const optim::ParetoState& s = r.state;
  run.generations = s.generation;
  run.evaluations = long(s.evaluations());
  run.seconds = r.seconds;
  run.evaluation_seconds = r.evaluation_seconds;
  run.algorithm_seconds = r.algorithm_seconds;
  run.bookkeeping_seconds = r.bookkeeping_seconds;
  run.checkpoint_seconds = r.checkpoint_seconds;
  if (s.generation < spec.generations) {  // stopped: the checkpoint continues it
    run.interrupted = true;
    return run;
  }

  auto user = [&](std::size_t k, double fmin) { return spec.objectives[k].sense == Sense::Maximize ? -fmin : fmin; };
  ParetoRecord rec;
  rec.method = std::string(word(spec.method));
  for (const auto& v : vars) {
    rec.variables.push_back(v.key);
    rec.units.push_back(std::string(find_parameter(v.key)->unit));
  }
  for (const auto& o : spec.objectives) {
    rec.objectives.push_back(o.expr);
    rec.senses.push_back(std::string(word(o.sense)));
  }
  rec.outputs = design_output_names();
  for (std::size_t k = 0; k < nobj; ++k) rec.reference.push_back(user(k, s.reference[k]));
  rec.population = spec.population;
  rec.generations = spec.generations;
  rec.seed = std::int64_t(spec.seed);
  rec.seconds = r.seconds;
  rec.evaluation_seconds = r.evaluation_seconds;
  rec.points = s.x;
  rec.objective_values.resize(s.f.size());
  for (std::size_t i = 0; i < s.evaluations(); ++i)
    for (std::size_t k = 0; k < nobj; ++k) rec.objective_values[i * nobj + k] = user(k, s.f[i * nobj + k]);
  rec.output_values = front->outputs;
  rec.violation = s.v;
  rec.generation = s.generation_of;
  rec.rank = r.rank;
  for (auto i : r.front) rec.front.push_back(std::int64_t(i));
  rec.hypervolume = s.hypervolume;
  write_pareto_file(out, req.force || req.resume, job, rec);
  fs::remove(run.checkpoint, ec);
  fs::remove(log, ec);
  run.output = out;

  using nlohmann::ordered_json;
  ordered_json j;
  j["method"] = rec.method;
  ordered_json objs = ordered_json::array();
  for (const auto& o : spec.objectives) objs.push_back({{"expr", o.expr}, {"sense", std::string(word(o.sense))}});
  j["objectives"] = objs;
  ordered_json fr = ordered_json::array();
  for (auto i : r.front) {
    ordered_json p = ordered_json::object(), o = ordered_json::object();
    for (std::size_t k = 0; k < dim; ++k) p[vars[k].key] = s.x[i * dim + k];
    for (std::size_t k = 0; k < nobj; ++k) o[spec.objectives[k].expr] = rec.objective_values[i * nobj + k];
    fr.push_back({{"point", p}, {"objectives", o}});
  }
  j["front"] = fr;
  j["hypervolume"] = s.hypervolume.empty() ? 0.0 : s.hypervolume.back();
  j["reference"] = rec.reference;
  j["generations"] = s.generation;
  j["evaluations"] = s.evaluations();
  j["seconds"] = r.seconds;
  j["evaluation_seconds"] = r.evaluation_seconds;
  j["algorithm_seconds"] = r.algorithm_seconds;
  j["bookkeeping_seconds"] = r.bookkeeping_seconds;
  j["checkpoint_seconds"] = r.checkpoint_seconds;
  j["output"] = out;
  run.json = j.dump() + "\n";

  std::string& t = run.text;
  t += "job          " + job.path + "\n";
  t += "method       " + rec.method + ", population " + std::to_string(spec.population) + ", " +
       std::to_string(spec.generations) + " generations, seed " + std::to_string(spec.seed) + "\n";
  t += "evaluations  " + std::to_string(s.evaluations()) + " in " + num(r.seconds) + " s (" + num(r.evaluation_seconds) +
       " s evaluating)\n";
  t += "front        " + std::to_string(r.front.size()) + " designs, hypervolume " + num(j["hypervolume"].get<double>()) + "\n\n";
  std::string head = "objectives: ";
  for (const auto& o : spec.objectives) head += o.expr + "  ";
  head += "| variables: ";
  for (const auto& v : vars) head += v.key + "  ";
  t += head + "\n";
  for (auto i : r.front) {
    std::string row;
    for (std::size_t k = 0; k < nobj; ++k) row += num(rec.objective_values[i * nobj + k]) + "  ";
    row += "| ";
    for (std::size_t k = 0; k < dim; ++k) row += num(s.x[i * dim + k]) + "  ";
    t += row + "\n";
  }
  t += "wrote " + out + "\n";
  return run;
}

}  // namespace pw::app
