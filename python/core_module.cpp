// pipewalker/python/core_module.cpp — the compiled part of the Python module (`pipewalker._core`).
//
// Thin bindings of the libraries the executable uses: job files (io/), V of one design and the
// JSON `speed --json` prints (app/), design lists evaluated like a sweep on TBB threads
// with the GIL released (sweep/evaluate.hpp), a step with the arrays and attributes `simulate`
// writes (from memory: io/file_attributes.hpp's lists, no file),
// the sweep and the optimiser, the key table, and the geometry and envelope use the plots need
// (core/body_frame.hpp, core/limit_use.hpp). pipewalker/__init__.py shapes the results.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>
#include <variant>
#include <vector>

#include "app/optimize.hpp"
#include "app/pareto.hpp"
#include "app/simulate.hpp"
#include "app/speed.hpp"
#include "app/stop_signal.hpp"
#include "app/sweep.hpp"
#include "core/body_frame.hpp"
#include "core/drive_limits.hpp"
#include "core/limit_use.hpp"
#include "core/model.hpp"
#include "core/parameters.hpp"
#include "core/speed_limit.hpp"
#include "core/step.hpp"
#include "io/job.hpp"
#include "io/file_attributes.hpp"
#include "io/hdf5.hpp"
#include "io/optimize_file.hpp"
#include "job/keys.hpp"
#include "io/step_file.hpp"
#include "io/sweep_fields.hpp"
#include "sweep/evaluate.hpp"
#include "sweep/run.hpp"
#include "sweep/sensitivity_run.hpp"
#include "sweep/threads.hpp"
#include "sweep/uncertainty_run.hpp"

namespace py = pybind11;

namespace {

using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;

// Attributes as Python values of the stored types (numpy scalars and arrays), in list order.
py::dict attrs_of(const pw::Attributes& list) {
  py::module_ np = py::module_::import("numpy");
  py::dict d;
  for (const pw::Attribute& a : list)
    std::visit(
        [&](const auto& v) {
          using V = std::decay_t<decltype(v)>;
          if constexpr (std::is_same_v<V, std::string>) d[py::str(a.name)] = py::str(v);
          else if constexpr (std::is_same_v<V, double>) d[py::str(a.name)] = np.attr("float64")(v);
          else if constexpr (std::is_same_v<V, std::int32_t>) d[py::str(a.name)] = np.attr("int32")(v);
          else if constexpr (std::is_same_v<V, std::int64_t>) d[py::str(a.name)] = np.attr("int64")(v);
          else if constexpr (std::is_same_v<V, std::uint64_t>) d[py::str(a.name)] = np.attr("uint64")(v);
          else d[py::str(a.name)] = py::array_t<typename V::value_type>(py::ssize_t(v.size()), v.data());
        },
        a.value);
  return d;
}

std::string speed_json_of(const pw::Job& job) {
  const pw::app::SpeedRun run = pw::app::speed_job(job);  // what `pipewalker speed --json` prints
  return pw::app::speed_json(run);
}

// Design list -> {field: array}, the fields of the sweep files (io/sweep_fields.hpp), and with
// `margins` speed_margin, torque_margin (design, leg, joint). Ctrl-C (the GIL released, Python's
// handler cannot run) stops between blocks of 16 designs: KeyboardInterrupt.
py::dict speed_many(const pw::Job& job, const std::vector<std::string>& keys, const std::vector<Array>& arrays,
                    int threads, bool margins) {
  // Ctrl-C from here on stops the call: a signal already pending raises now, and the handler is
  // ours before the columns are copied (a SIGINT in the copy would otherwise be left to Python's
  // handler, which cannot run until the whole call returns).
  if (PyErr_CheckSignals() != 0) throw py::error_already_set();
  pw::app::ScopedStopHandler on_ctrl_c;
  std::vector<std::vector<double>> columns;
  for (const auto& a : arrays) {
    if (a.ndim() != 1) throw pw::InputError("speed_many: expected 1-D arrays of values, got " + std::to_string(a.ndim()) + "-D");
    columns.emplace_back(a.data(), a.data() + a.shape(0));
  }
  pw::SweepColumns c;
  pw::DesignMargins m;
  bool complete = true;
  {
    py::gil_scoped_release release;
    pw::check_threads(threads, "threads");
    const pw::PointSet points = pw::points_from_columns(keys, columns);
    complete = pw::evaluate_design_list(job, points, threads, c, &on_ctrl_c.flag(), margins ? &m : nullptr);  // [define], [scenarios]
  }
  if (!complete) {
    PyErr_SetNone(PyExc_KeyboardInterrupt);
    throw py::error_already_set();
  }
  auto out = [](const auto& v) {
    using T = typename std::decay_t<decltype(v)>::value_type;
    py::array_t<T> a(static_cast<py::ssize_t>(v.size()));
    std::copy(v.begin(), v.end(), a.mutable_data());
    return a;
  };
  py::dict d;  // one entry per field of io/sweep_fields.hpp
#define PW_X(name, ...) d[#name] = out(c.name);
  PW_DESIGN_FIELDS(PW_X)
#undef PW_X
  if (margins) {
    const py::ssize_t n = py::ssize_t(c.V.size());
    d["speed_margin"] = Array({n, py::ssize_t(pw::kLegs), py::ssize_t(2)}, m.speed.data());
    d["torque_margin"] = Array({n, py::ssize_t(pw::kLegs), py::ssize_t(2)}, m.torque.data());
  }
  if (c.scenarios > 0) {  // every scenario's V_exact, (design, scenario)
    py::array_t<double> a({static_cast<py::ssize_t>(c.size()), static_cast<py::ssize_t>(c.scenarios)});
    std::copy(c.V_exact_scenario.begin(), c.V_exact_scenario.end(), a.mutable_data());
    d[std::string(pw::kScenarioFieldName).c_str()] = a;
  }
  return d;
}

// The job's [scenarios]: {key: values over the scenarios} in key order (empty without).
py::dict scenarios_of(const pw::Job& job) {
  py::dict d;
  for (const auto& v : pw::scenario_set(job).variables()) {
    py::array_t<double> a(static_cast<py::ssize_t>(v.values.size()));
    std::copy(v.values.begin(), v.values.end(), a.mutable_data());
    d[v.key.c_str()] = a;
  }
  return d;
}

// The attributes of every per-design field, {field: {attribute: value}} (io/file_attributes.hpp).
py::dict field_attributes() {
  py::dict d;
  for (const pw::DesignFieldInfo& f : pw::design_fields()) d[py::str(std::string(f.name))] = attrs_of(pw::field_attributes(f));
  return d;
}

// One step at `speed` as `pipewalker simulate` writes it, from memory: {"arrays": {name: (dims,
// array, attrs)}, "coords": {name: (array, attrs)}, "attrs": the file's root attributes,
// "warnings": [...]}.
py::dict simulate(const pw::Job& job, double speed) {
  pw::app::SimulateRun run;
  pw::Attributes root;
  {
    py::gil_scoped_release release;
    run = pw::app::simulate_job(job, speed);
    root = pw::common_attributes("step", job);
    for (pw::Attribute& a : pw::step_attributes(run.model, run.step)) root.push_back(std::move(a));
  }
  const int n = run.step.n_samples;
  py::dict arrays;
#define PW_X(name, type, dims, units, long_name)                                                          \
  {                                                                                                      \
    const pw::StepArrayInfo info{#name, #type, dims, units, long_name};                                  \
    std::vector<py::ssize_t> shape;                                                                      \
    for (auto k : pw::step_array_shape(info, n)) shape.push_back(py::ssize_t(k));                        \
    py::array_t<type> a(shape);                                                                          \
    if (std::size_t(a.size()) != run.step.name.size() * sizeof(run.step.name[0]) / sizeof(type))         \
      throw std::logic_error("simulate: " #name " does not match its shape");                            \
    std::memcpy(a.mutable_data(), run.step.name.data(), std::size_t(a.size()) * sizeof(type));           \
    py::tuple dn = py::cast(pw::split_words(dims));                                                      \
    arrays[#name] = py::make_tuple(dn, a, attrs_of(pw::step_array_attributes(info)));                    \
  }
  PW_STEP_ARRAYS(PW_X)
#undef PW_X
  py::dict coords;
  for (const pw::StepCoordinate& c : pw::step_coordinates(n)) {
    py::dict a = attrs_of({{"units", c.units}, {"long_name", c.long_name}});
    if (c.labels.empty()) coords[py::str(c.name)] = py::make_tuple(py::array_t<std::int32_t>(py::ssize_t(c.numbers.size()), c.numbers.data()), a);
    else coords[py::str(c.name)] = py::make_tuple(py::cast(c.labels), a);
  }
  py::dict d;
  d["arrays"] = arrays;
  d["coords"] = coords;
  d["attrs"] = attrs_of(root);
  d["warnings"] = run.warnings;
  return d;
}

// The job rebuilt from its resolved text (job/keys.hpp: parses back to the same job, needing no
// file), given back the text and overrides its outputs record (python/pipewalker's pickling).
pw::Job job_from_resolved(const std::string& resolved, const std::string& path, const std::string& text,
                          const std::vector<std::string>& overrides) {
  pw::Job job = pw::parse_job(resolved, path);
  job.text = text;
  job.overrides = overrides;
  return job;
}

py::dict summary_dict(const pw::SweepSummary& s) {
  py::dict d;
  d["output"] = s.output;
  d["n_designs"] = s.n_designs;
  d["computed"] = s.computed;
  d["skipped"] = s.skipped;
  d["compute_seconds"] = s.compute_seconds;
  d["write_seconds"] = s.write_seconds;
  d["run_seconds"] = s.run_seconds;
  d["designs_per_second"] = s.designs_per_second;
  d["threads"] = s.threads;
  d["interrupted"] = s.interrupted;
  d["chunks_done"] = s.chunks_done;
  d["chunks_total"] = s.chunks_total;
  d["chunk_directory"] = pw::chunk_directory(s.output);
  d["summary"] = pw::summary_line(s);
  return d;
}

// Ctrl-C during a sweep (the GIL released, Python's handler cannot run): stop between blocks of
// designs as the executable does (app/stop_signal.hpp); finished chunks stay for resume.
py::dict sweep(const pw::Job& job, const std::string& output, bool resume, bool force, int threads, bool quiet,
               const std::string& shard) {
  pw::SweepSummary s;
  if (PyErr_CheckSignals() != 0) throw py::error_already_set();  // a Ctrl-C already pending
  {
    pw::app::ScopedStopHandler on_ctrl_c;
    py::gil_scoped_release release;
    const pw::SweepOptions opt =
        pw::app::sweep_options({.output = output, .shard = shard, .threads = threads, .resume = resume, .force = force,
                                .quiet = quiet, .stop = &on_ctrl_c.flag()});
    s = pw::app::sweep_job(job, opt);  // the checks and the run of `pipewalker sweep` (app/sweep.hpp)
  }
  return summary_dict(s);
}

// `pipewalker sensitivity` / `pipewalker uncertainty` (kind "sensitivity", "uncertainty"): the
// same checks and run; the file holds the study's group.
py::dict study(const pw::Job& given, const std::string& kind, const std::string& output, bool resume, bool force,
               int threads, bool quiet, const std::string& shard) {
  const auto study = pw::from_word<pw::Study>(kind);
  if (!study || *study == pw::Study::Sweep) throw pw::InputError("study: expected \"sensitivity\" or \"uncertainty\"");
  pw::SweepSummary s;
  if (PyErr_CheckSignals() != 0) throw py::error_already_set();  // a Ctrl-C already pending
  {
    pw::app::ScopedStopHandler on_ctrl_c;
    py::gil_scoped_release release;
    const pw::SweepOptions opt =
        pw::app::sweep_options({.output = output, .shard = shard, .threads = threads, .resume = resume, .force = force,
                                .quiet = quiet, .stop = &on_ctrl_c.flag()});
    pw::Job job = given;
    job.study = *study;
    pw::app::check_sweep_output(job, opt);
    s = *study == pw::Study::Sensitivity ? pw::run_sensitivity(job, opt).sweep : pw::run_uncertainty(job, opt).sweep;
  }
  return summary_dict(s);
}

py::dict optimize(const pw::Job& job, const std::string& from, const std::string& output, bool force) {
  pw::app::OptimizeRun run;
  {
    py::gil_scoped_release release;
    run = pw::app::optimize_job(job, {from, output, force});
  }
  py::dict d;
  d["output"] = run.output;
  d["json"] = run.json;
  d["text"] = run.text;
  d["warnings"] = run.warnings;
  return d;
}

// `optimize` without a file: the /optimum group as data (io/optimize_file.hpp's optimum_group, what
// the file would hold): {"attrs", "variables": {name: (dims, array, attrs)}, "json", "warnings"}.
py::dict optimize_in_memory(const pw::Job& job, const std::string& from) {
  pw::app::OptimizeRun run;
  pw::GroupData g;
  {
    py::gil_scoped_release release;
    run = pw::app::optimize_job(job, {.from = from, .output = "", .force = false, .write_file = false});
    g = pw::optimum_group(*run.record);
  }
  py::dict vars;
  for (const pw::GroupVariable& v : g.variables) {
    std::vector<py::ssize_t> shape(v.shape.begin(), v.shape.end());
    py::object values = std::visit(
        [&](const auto& x) -> py::object {
          using T = typename std::decay_t<decltype(x)>::value_type;
          if constexpr (std::is_same_v<T, std::string>) return py::cast(x);
          else {
            py::array_t<T> a(shape);
            std::copy(x.begin(), x.end(), a.mutable_data());
            return py::object(std::move(a));
          }
        },
        v.data);
    vars[py::str(v.name)] = py::make_tuple(py::cast(v.dims), values, attrs_of(v.attrs));
  }
  py::dict d;
  d["attrs"] = attrs_of(g.attrs);
  d["variables"] = vars;
  d["json"] = run.json;
  d["warnings"] = run.warnings;
  return d;
}

// `pipewalker pareto` (app/pareto.hpp): the front written to `output`; the command's JSON.
py::dict pareto(const pw::Job& job, const std::string& output, bool resume, bool force, int threads) {
  pw::app::ParetoRunResult run;
  if (PyErr_CheckSignals() != 0) throw py::error_already_set();  // a Ctrl-C already pending
  {
    pw::app::ScopedStopHandler stop;  // Ctrl-C stops after a generation; the checkpoint continues it
    py::gil_scoped_release release;
    pw::app::ParetoRequest req;
    req.output = output;
    req.resume = resume;
    req.force = force;
    req.threads = threads;
    req.quiet = true;
    req.stop = &stop.flag();
    run = pw::app::pareto_job(job, req);
  }
  if (run.interrupted) {  // as pw.sweep: KeyboardInterrupt, the checkpoint kept
    const std::string why = "pareto interrupted after generation " + std::to_string(run.generations) +
                            "; resume=True continues from " + run.checkpoint;
    PyErr_SetString(PyExc_KeyboardInterrupt, why.c_str());
    throw py::error_already_set();
  }
  py::dict d;
  d["output"] = run.output;
  d["json"] = run.json;
  d["text"] = run.text;
  return d;
}

py::list keys() {
  py::list out;
  for (const auto& k : pw::job_keys()) {
    py::dict d;
    d["key"] = k.key;
    d["unit"] = k.unit;
    d["default"] = k.default_value;
    d["description"] = k.description;
    d["table"] = k.table;
    d["numeric"] = k.numeric;
    out.append(d);
  }
  return out;
}

// q[n][8][2] -> hip (8, 3), knee (n, 8, 3), foot (n, 8, 3) in S [m].
py::tuple leg_points(const pw::Job& job, const Array& q) {
  if (q.ndim() != 3 || q.shape(1) != pw::kLegs || q.shape(2) != 2)
    throw pw::InputError("leg_points: expected q of shape (samples, 8, 2)");
  const pw::Model model = pw::make_model(job.design);
  const auto n = q.shape(0);
  Array hip({py::ssize_t(pw::kLegs), py::ssize_t(3)}), knee({n, py::ssize_t(pw::kLegs), py::ssize_t(3)}),
      foot({n, py::ssize_t(pw::kLegs), py::ssize_t(3)});
  auto Q = q.unchecked<3>();
  auto H = hip.mutable_unchecked<2>();
  auto K = knee.mutable_unchecked<3>();
  auto F = foot.mutable_unchecked<3>();
  for (int i = 0; i < pw::kLegs; ++i) {
    const pw::Vec3 a = pw::hip_position(model, i);
    for (int k = 0; k < 3; ++k) H(i, k) = a[std::size_t(k)];
  }
  for (py::ssize_t s = 0; s < n; ++s)
    for (int i = 0; i < pw::kLegs; ++i) {
      const pw::LegPoints p = pw::leg_points(model, i, Q(s, i, 0), Q(s, i, 1));
      for (int k = 0; k < 3; ++k) {
        K(s, i, k) = p.knee[std::size_t(k)];
        F(s, i, k) = p.foot[std::size_t(k)];
      }
    }
  return py::make_tuple(hip, knee, foot);
}

// (qdot, M) of one joint, any equal shapes -> use, condition code.
py::tuple limit_use(const pw::Job& job, int joint, const Array& qdot, const Array& torque) {
  if (joint != 0 && joint != 1) throw pw::InputError("joint: expected 0 (hip) or 1 (knee)");
  if (qdot.size() != torque.size()) throw pw::InputError("limit_use: qdot and torque differ in size");
  const pw::DriveLimits& dl = pw::joint_drive(job.design, joint);
  std::vector<py::ssize_t> shape(qdot.shape(), qdot.shape() + qdot.ndim());
  Array use(shape);
  py::array_t<std::int8_t> cond(shape);
  const double* w = qdot.data();
  const double* m = torque.data();
  double* u = use.mutable_data();
  std::int8_t* c = cond.mutable_data();
  for (py::ssize_t i = 0; i < qdot.size(); ++i) {
    const pw::LimitUse x = pw::limit_use(dl, w[i], m[i]);
    u[i] = x.use;
    c[i] = static_cast<std::int8_t>(x.condition);
  }
  return py::make_tuple(use, cond);
}

Array envelope_polygon(const pw::Job& job, int joint) {
  if (joint != 0 && joint != 1) throw pw::InputError("joint: expected 0 (hip) or 1 (knee)");
  const auto pts = pw::envelope_polygon(pw::joint_drive(job.design, joint));
  Array out({py::ssize_t(pts.size()), py::ssize_t(2)});
  auto o = out.mutable_unchecked<2>();
  for (std::size_t i = 0; i < pts.size(); ++i) {
    o(py::ssize_t(i), 0) = pts[i][0];
    o(py::ssize_t(i), 1) = pts[i][1];
  }
  return out;
}

// Psi(w) of (5.6) for joint 0 (hip) or 1 (knee), elementwise.
Array envelope_psi(const pw::Job& job, int joint, const Array& w) {
  if (joint != 0 && joint != 1) throw pw::InputError("joint: expected 0 (hip) or 1 (knee)");
  const pw::DriveLimits& dl = pw::joint_drive(job.design, joint);
  Array out(std::vector<py::ssize_t>(w.shape(), w.shape() + w.ndim()));
  for (py::ssize_t i = 0; i < w.size(); ++i) out.mutable_data()[i] = pw::envelope_psi(dl, w.data()[i]);
  return out;
}

// The sample/leg/joint of largest envelope use of a step given as qdot, torque (samples, 8, 2).
py::dict closest_limit(const pw::Job& job, const Array& qdot, const Array& torque, int leg, int joint) {
  if (qdot.ndim() != 3 || qdot.shape(1) != pw::kLegs || qdot.shape(2) != 2 || torque.size() != qdot.size())
    throw pw::InputError("closest_limit: expected qdot and torque of shape (samples, 8, 2)");
  pw::StepTrajectory step;
  step.n_samples = static_cast<int>(qdot.shape(0));
  step.qdot.assign(qdot.data(), qdot.data() + qdot.size());
  step.torque.assign(torque.data(), torque.data() + torque.size());
  const pw::ClosestLimit c = pw::closest_limit(pw::make_model(job.design), step, leg, joint);
  py::dict d;
  d["sample"] = c.sample;
  d["leg"] = c.leg;
  d["joint"] = c.joint;
  d["use"] = c.at.use;
  d["condition"] = std::string(pw::word(c.at.condition));
  return d;
}

py::dict parameter_values(const pw::Job& job) {
  py::dict d;
  for (const auto& p : pw::parameter_table()) d[py::str(std::string(p.key))] = p.get(job.design);
  return d;
}

py::tuple parameter_info(const std::string& key) {
  const pw::ParameterSpec* p = pw::find_parameter(key);
  if (!p) throw pw::InputError(key + ": unknown parameter (expected a numeric job key, see `pipewalker keys`)");
  return py::make_tuple(std::string(p->unit), std::string(p->description));
}

}  // namespace

PYBIND11_MODULE(_core, m) {
  m.doc() = "pipewalker's C++ core (see the package pipewalker)";
  m.attr("__version__") = PIPEWALKER_VERSION;
  m.attr("STRINGS_CHECKSUM") = pw::h5::kStringsChecksum;
  m.attr("SCENARIO_FIELD") = std::string(pw::kScenarioFieldName);  // every scenario's V_exact
  m.attr("SCENARIO_FIELD_LONG_NAME") = std::string(pw::kScenarioFieldLongName);  // the attribute of the words' checksum
  py::register_exception<pw::InputError>(m, "InputError", PyExc_ValueError);

  py::class_<pw::Job>(m, "JobData")
      .def_readonly("path", &pw::Job::path)
      .def_readonly("text", &pw::Job::text)
      .def_readonly("overrides", &pw::Job::overrides)
      .def("fingerprint", [](const pw::Job& j) { return pw::job_fingerprint(j); })
      .def("has_sweep", [](const pw::Job& j) { return j.sweep.present(); })
      .def("has_optimize", [](const pw::Job& j) { return j.optimize.present; })
      .def("has_sensitivity", [](const pw::Job& j) { return j.sensitivity.present; })
      .def("has_uncertainty", [](const pw::Job& j) { return j.uncertainty.present; });

  m.def("load_job", &pw::load_job, py::arg("path"), py::arg("overrides"));
  m.def("parse_job", &pw::parse_job, py::arg("text"), py::arg("path"), py::arg("overrides"));
  m.def("speed_json", &speed_json_of, py::arg("job"));
  m.def("speed_many", &speed_many, py::arg("job"), py::arg("keys"), py::arg("values"), py::arg("threads"),
        py::arg("margins"));
  m.def("field_attributes", &field_attributes);
  m.def("key_attributes", [](const std::string& key) { return attrs_of(pw::key_attributes(key)); }, py::arg("key"));
  m.def("simulate", &simulate, py::arg("job"), py::arg("speed"));
  m.def("resolved_text", [](const pw::Job& j) { return pw::resolved_job_text(j); }, py::arg("job"));
  m.def("job_from_resolved", &job_from_resolved, py::arg("resolved"), py::arg("path"), py::arg("text"),
        py::arg("overrides"));
  m.def("set_invocation", &pw::set_invocation, py::arg("command"));
  m.def("scenarios", &scenarios_of, py::arg("job"));
  m.def("sweep", &sweep, py::arg("job"), py::arg("output"), py::arg("resume"), py::arg("force"), py::arg("threads"),
        py::arg("quiet"), py::arg("shard"));
  m.def("study", &study, py::arg("job"), py::arg("kind"), py::arg("output"), py::arg("resume"), py::arg("force"),
        py::arg("threads"), py::arg("quiet"), py::arg("shard"));
  m.def("default_sweep_output", [](const pw::Job& j) { return pw::default_sweep_output(j); });
  m.def("optimize", &optimize, py::arg("job"), py::arg("start_from"), py::arg("output"), py::arg("force"));
  m.def("optimize_in_memory", &optimize_in_memory, py::arg("job"), py::arg("start_from"));
  m.def("pareto", &pareto, py::arg("job"), py::arg("output"), py::arg("resume"), py::arg("force"), py::arg("threads"));
  m.def("keys", &keys);
  m.def("parameter_values", &parameter_values, py::arg("job"));
  m.def("parameter_info", &parameter_info, py::arg("key"));
  m.def("leg_points", &leg_points, py::arg("job"), py::arg("q"));
  m.def("limit_use", &limit_use, py::arg("job"), py::arg("joint"), py::arg("qdot"), py::arg("torque"));
  m.def("envelope_polygon", &envelope_polygon, py::arg("job"), py::arg("joint"));
  m.def("envelope_psi", &envelope_psi, py::arg("job"), py::arg("joint"), py::arg("w"));
  m.def("closest_limit", &closest_limit, py::arg("job"), py::arg("qdot"), py::arg("torque"), py::arg("leg"),
        py::arg("joint"));
  m.def("joint_names", [] {
    py::list l;
    for (std::string_view w : pw::kJointNames) l.append(std::string(w));
    return l;
  });
  m.def("condition_names", [] {
    py::dict d;
    for (int c = 0; c <= int(pw::LimitCondition::BrakingLimit); ++c)
      d[py::int_(c)] = std::string(pw::word(static_cast<pw::LimitCondition>(c)));
    return d;
  });
}
