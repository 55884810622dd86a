// vtolkit._core: the compiled half of the Python module `vtolkit`.
//
// A thin layer over the one path the CLI uses (src/scenario -> src/registry -> src/io):
//   load_scenario_file / load_scenario_text (+ --set overrides via parse_override)
//   -> run_scenario -> TimeSeries / RunMetrics / SimulationReport -> summary_json / write_csv.
// Nothing here re-implements parsing, defaults, metrics or output formatting; the pure-Python
// package (python/vtolkit) adds argument conversion, the Result object and the plots.
//
// The GIL is released while scenarios are parsed and run, so Python threads run in parallel.
// ConfigError becomes vtolkit.ScenarioError (defined in vtolkit/_errors.py) with file, line,
// column, key and message attributes and the CLI's message as its text.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <array>
#include <atomic>
#include <cstddef>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "aero/aero_config.hpp"
#include "campaign/campaign.hpp"
#include "io/atomic_file.hpp"
#include "io/run_output.hpp"
#include "registry/registry.hpp"
#include "registry/parameters.hpp"
#include "registry/registry.hpp"
#include "registry/registry.hpp"
#include "reproduce/reproduce.hpp"
#include "scenario/scenario.hpp"

namespace py = pybind11;
using namespace vtolkit;
using namespace vtolkit::app;

namespace {

using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;

/// The scenario named by (kind, text): kind "file" reads the file `text` (errors name it as the
/// CLI does), kind "text" parses `text` as YAML with `source` naming it in messages. `sets` are
/// "key.path=value" strings, exactly the CLI's --set arguments.
Scenario load(const std::string& kind, const std::string& text, const std::string& source,
              const std::vector<std::string>& sets) {
  std::vector<Override> overrides;
  overrides.reserve(sets.size());
  for (const auto& a : sets) overrides.push_back(parse_override(a));
  if (kind == "file") return load_scenario_file(text, overrides);
  if (kind == "text") return load_scenario_text(text, source, overrides);
  throw std::invalid_argument("scenario kind must be 'file' or 'text', got '" + kind + "'");
}

Scenario load_without_gil(const std::string& kind, const std::string& text,
                          const std::string& source, const std::vector<std::string>& sets) {
  py::gil_scoped_release nogil;
  return load(kind, text, source, sets);
}

/// Set `value` at the dotted `key` of nested dicts ("gains.c11" -> d["gains"]["c11"]).
void set_nested(py::dict d, const std::string& key, py::object value) {
  std::size_t start = 0;
  for (std::size_t dot = key.find('.'); dot != std::string::npos; dot = key.find('.', start)) {
    const std::string part = key.substr(start, dot - start);
    if (!d.contains(part.c_str())) d[part.c_str()] = py::dict();
    d = d[part.c_str()].cast<py::dict>();
    start = dot + 1;
  }
  d[key.substr(start).c_str()] = value;
}

/// The typed, validated configuration (defaults filled in) as nested dicts: every parameter the
/// registry declares for the scenario's controller and model, the initial state in the model's
/// coordinates.
py::dict config_dict(const Scenario& s) {
  py::dict model, controller, initial, simulation, out;
  model["type"] = s.model.type;
  model["gravity"] = s.model.gravity;
  if (s.model.rigid_body) {
    const auto& rb = *s.model.rigid_body;
    model["mass"] = rb.mass;
    py::dict inertia;
    inertia["xx"] = rb.Ixx;
    inertia["yy"] = rb.Iyy;
    inertia["zz"] = rb.Izz;
    model["inertia"] = inertia;
    model["eccentricity"] = rb.eccentricity;
    model["quaternion_gain"] = rb.quaternion_gain;
    py::dict plant_error;  // the plant's own parameters as factors of these (docs/realism.md#plant-error)
    plant_error["mass"] = rb.plant_error.mass;
    plant_error["inertia"] = rb.plant_error.inertia;
    plant_error["lever"] = rb.plant_error.lever;
    model["plant_error"] = plant_error;
    model["aero"] = s.model.aero && s.model.aero->enabled() ? s.model.aero->type : std::string("none");
  } else {
    model["epsilon"] = s.model.epsilon;
  }

  controller["type"] = s.controller.type;
  for (const auto& [key, v] : s.controller.values) {
    switch (v.kind) {
      case ParamKind::number:
      case ParamKind::integer: set_nested(controller, key, py::float_(v.number)); break;
      case ParamKind::boolean: set_nested(controller, key, py::bool_(v.flag)); break;
      default: set_nested(controller, key, py::str(v.text)); break;
    }
  }

  if (const auto& rb = s.initial_state.rigid_body) {
    const bool cg = rb->coordinates == Coordinates::centre_of_gravity;
    initial["coordinates"] = cg ? "centre_of_gravity" : "control_point";
    const char* const p[] = {"x", "y", "z"};
    const char* const v[] = {"vx", "vy", "vz"};
    const char* const lp[] = {"lambda_x", "lambda_y", "lambda_z"};
    const char* const lv[] = {"sigma_x", "sigma_y", "sigma_z"};
    for (int i = 0; i < 3; ++i) {
      initial[cg ? p[i] : lp[i]] = rb->position[i];
      initial[cg ? v[i] : lv[i]] = rb->velocity[i];
    }
    if (rb->quaternion_given) {
      const char* const q[] = {"qw", "qx", "qy", "qz"};
      for (int i = 0; i < 4; ++i) initial[q[i]] = rb->quaternion[i];
    } else {
      initial["roll"] = rb->euler[0];
      initial["pitch"] = rb->euler[1];
      initial["yaw"] = rb->euler[2];
    }
    initial["omega_x"] = rb->body_rate[0];
    initial["omega_y"] = rb->body_rate[1];
    initial["omega_z"] = rb->body_rate[2];
  } else {
    const bool cg = s.initial_state.coordinates == Coordinates::centre_of_gravity;
    initial["coordinates"] = cg ? "centre_of_gravity" : "control_point";
    const char* const cp_names[] = {"lambda_x", "sigma_x", "lambda_y", "sigma_y", "theta", "omega"};
    const char* const cg_names[] = {"x", "vx", "y", "vy", "theta", "omega"};
    for (std::size_t i = 0; i < 6; ++i) initial[cg ? cg_names[i] : cp_names[i]] = s.initial_state.values[i];
  }

  const auto& o = s.simulation.options;
  simulation["duration"] = o.duration;
  simulation["sample_period"] = o.sample_period;
  simulation["integrator"] = std::string(to_string(o.integrator));
  simulation["rtol"] = o.rtol;
  simulation["atol"] = o.atol;
  simulation["initial_step"] = o.initial_step;
  simulation["max_step"] = o.max_step;
  simulation["fixed_step"] = o.fixed_step;
  simulation["control_rate"] = o.control_rate;
  simulation["max_steps"] = o.max_steps;
  simulation["locate_events"] = o.locate_events;
  simulation["divergence_threshold"] = o.divergence_threshold;
  simulation["settle_tolerance"] = s.simulation.settle_tolerance;
  simulation["recovery_position"] = s.simulation.hover.position;
  simulation["recovery_speed"] = s.simulation.hover.speed;
  simulation["recovery_tilt"] = s.simulation.hover.tilt;
  simulation["recovery_rate"] = s.simulation.hover.rate;

  out["source"] = s.source;
  out["name"] = s.name;
  out["description"] = s.description;
  out["model"] = model;
  out["controller"] = controller;
  out["initial_state"] = initial;
  out["simulation"] = simulation;
  return out;
}

/// A finished run: the scenario it ran and its result, kept together so that the CSV and summary
/// are written by the same functions as the CLI's.
struct Run {
  Scenario scenario;
  RunResult result;
};

py::array readonly(py::array a) {
  a.attr("setflags")(py::arg("write") = false);
  return a;
}

/// The row-major series as a read-only (rows, columns) array that views the run's own storage.
py::array series_array(py::object self) {
  const Run& r = self.cast<const Run&>();
  const TimeSeries& s = r.result.series;
  const auto cols = static_cast<py::ssize_t>(s.columns.size());
  const auto rows = static_cast<py::ssize_t>(s.rows());
  if (rows == 0) return readonly(py::array_t<double>(std::vector<py::ssize_t>{0, cols}));
  constexpr auto w = static_cast<py::ssize_t>(sizeof(double));
  return readonly(py::array_t<double>({rows, cols}, {cols * w, w}, s.data.data(), self));
}

/// Rows of a (..., n) array, checking the last dimension.
struct Rows {
  Array a;
  py::ssize_t count;
  bool single;  ///< a 1-D array (one row)
  const double* row(py::ssize_t i) const { return a.data() + (count == 1 ? 0 : i) * a.shape(a.ndim() - 1); }
};

Rows rows_of(const py::handle& obj, py::ssize_t n, const char* what) {
  Array a = Array::ensure(obj);
  if (!a) throw py::type_error(std::string(what) + ": expected an array of numbers");
  if (a.ndim() < 1 || a.ndim() > 2 || a.shape(a.ndim() - 1) != n)
    throw py::value_error(std::string(what) + ": expected shape (" + std::to_string(n) + ",) or (N, " +
                          std::to_string(n) + ")");
  const py::ssize_t count = a.ndim() == 1 ? 1 : a.shape(0);
  return {a, count, a.ndim() == 1};
}

py::array_t<double> new_rows(py::ssize_t count, bool single, py::ssize_t n) {
  if (single) return py::array_t<double>(n);
  return py::array_t<double>(std::vector<py::ssize_t>{count, n});
}

PvtolState<double> cg_state(const double* v) { return {v[0], v[1], v[2], v[3], v[4], v[5]}; }
ControlPointState<double> cp_state(const double* v) { return {v[0], v[1], v[2], v[3], v[4], v[5]}; }

/// Any registered controller of a scenario, one evaluation at a time (the registry's
/// ControllerInstance: the object `vtolkit run` integrates, with its float twin).
struct Controller {
  Scenario scenario;
  std::shared_ptr<ControllerInstance> c;

  std::vector<double> vec(const py::object& obj, std::size_t n, const char* what) const {
    const Rows r = rows_of(obj, static_cast<py::ssize_t>(n), what);
    if (!r.single) throw py::value_error(std::string(what) + ": expected one vector of " + std::to_string(n));
    return std::vector<double>(r.row(0), r.row(0) + n);
  }
  std::vector<double> memory_of(const py::object& memory, double t, const std::vector<double>& x) const {
    if (memory.is_none()) return c->initial_memory(t, x);
    if (c->memory_size() == 0) {
      const Array a = Array::ensure(memory);
      if (a && a.size() == 0) return {};
    }
    return vec(memory, c->memory_size(), "memory");
  }

  py::array_t<double> initial_memory(const py::object& state, double t) const {
    const auto x = vec(state, c->state_names().size(), "state");
    const auto m = c->initial_memory(t, x);
    py::array_t<double> out(static_cast<py::ssize_t>(m.size()));
    std::copy(m.begin(), m.end(), out.mutable_data());
    return out;
  }

  py::dict compute(const py::object& state, const py::object& memory, double t, bool in_float) const {
    const auto x = vec(state, c->state_names().size(), "state");
    const auto m = memory_of(memory, t, x);
    py::dict r;
    if (in_float) {
      std::vector<double> u;
      {
        py::gil_scoped_release nogil;
        u = c->evaluate_float(t, x, m);
      }
      const auto in = c->input_names();
      for (std::size_t i = 0; i < in.size(); ++i) r[in[i].c_str()] = u[i];
      return r;
    }
    ControllerEvaluation e;
    {
      py::gil_scoped_release nogil;
      e = c->evaluate(t, x, m);
    }
    const auto in = c->input_names(), dn = c->diagnostic_names();
    for (std::size_t i = 0; i < in.size(); ++i) r[in[i].c_str()] = e.input[i];
    for (std::size_t i = 0; i < dn.size(); ++i) r[dn[i].c_str()] = e.diagnostics[i];
    py::array_t<double> mem(static_cast<py::ssize_t>(m.size())), rate(static_cast<py::ssize_t>(m.size()));
    std::copy(m.begin(), m.end(), mem.mutable_data());
    std::copy(e.memory_rate.begin(), e.memory_rate.end(), rate.mutable_data());
    r["memory"] = mem;
    r["memory_rate"] = rate;
    r["singular"] = e.singular;
    r["finite"] = e.finite;
    return r;
  }
};

/// The registry's PVTOL model with its coordinate transforms.
struct Model {
  Scenario scenario;
  Pvtol<double> plant;

  py::array_t<double> derivative(const py::object& state, const py::object& input) const {
    const Rows s = rows_of(state, 6, "state");
    const Rows u = rows_of(input, 2, "input");
    if (s.count != u.count && s.count != 1 && u.count != 1)
      throw py::value_error("state and input: different numbers of rows (" + std::to_string(s.count) +
                            " and " + std::to_string(u.count) + ")");
    const py::ssize_t n = std::max(s.count, u.count);
    py::array_t<double> out = new_rows(n, s.single && u.single, 6);
    double* o = out.mutable_data();
    for (py::ssize_t i = 0; i < n; ++i) {
      const double* ui = u.row(i);
      const PvtolState<double> d = plant.derivative(cg_state(s.row(i)), {ui[0], ui[1]});
      const double v[] = {d.x, d.vx, d.y, d.vy, d.theta, d.omega};
      std::copy(std::begin(v), std::end(v), o + 6 * i);
    }
    return out;
  }

  py::array_t<double> to_control_point_rows(const py::object& state) const {
    const Rows s = rows_of(state, 6, "state");
    py::array_t<double> out = new_rows(s.count, s.single, 6);
    double* o = out.mutable_data();
    for (py::ssize_t i = 0; i < s.count; ++i) {
      const ControlPointState<double> p = to_control_point(cg_state(s.row(i)), plant.params.epsilon);
      const double v[] = {p.lambda_x, p.sigma_x, p.lambda_y, p.sigma_y, p.theta, p.omega};
      std::copy(std::begin(v), std::end(v), o + 6 * i);
    }
    return out;
  }

  py::array_t<double> to_centre_of_gravity_rows(const py::object& point) const {
    const Rows s = rows_of(point, 6, "control-point state");
    py::array_t<double> out = new_rows(s.count, s.single, 6);
    double* o = out.mutable_data();
    for (py::ssize_t i = 0; i < s.count; ++i) {
      const PvtolState<double> c = to_centre_of_gravity(cp_state(s.row(i)), plant.params.epsilon);
      const double v[] = {c.x, c.vx, c.y, c.vy, c.theta, c.omega};
      std::copy(std::begin(v), std::end(v), o + 6 * i);
    }
    return out;
  }
};

const char* kind_name(ParamKind k) {
  switch (k) {
    case ParamKind::number: return "number";
    case ParamKind::integer: return "integer";
    case ParamKind::text: return "text";
    case ParamKind::choice: return "choice";
    case ParamKind::boolean: return "boolean";
  }
  return "?";
}

/// The parameter table `vtolkit list` prints.
py::list components() {
  py::list out;
  for (const auto& c : component_specs()) {
    py::list params;
    for (const auto& p : c.params) {
      py::dict d;
      d["key"] = p.key;
      d["kind"] = kind_name(p.kind);
      d["default"] = p.default_text;
      d["required"] = p.required;
      d["units"] = p.units;
      d["meaning"] = p.meaning;
      d["choices"] = p.choices;
      d["models"] = p.plants;
      if (p.kind == ParamKind::number || p.kind == ParamKind::integer) {
        d["min"] = p.min > -1e299 ? py::object(py::float_(p.min)) : py::object(py::none());
        d["max"] = p.max < 1e299 ? py::object(py::float_(p.max)) : py::object(py::none());
        d["min_exclusive"] = p.min_exclusive;
      }
      params.append(d);
    }
    py::dict d;
    d["section"] = c.section;
    d["name"] = c.name;
    d["models"] = c.models;
    d["summary"] = c.summary;
    d["thesis"] = c.thesis;
    d["params"] = params;
    out.append(d);
  }
  return out;
}

/// Set from Python (another thread) to interrupt a running campaign, as SIGINT does for `vtolkit mc`.
/// Polled from Python (the progress bar) while the C++ runs without the GIL: the current
/// campaign's runs written and total, and how many campaigns have started.
struct StopFlag {
  std::atomic<bool> stop{false};
  ProgressCounters counters;
};

py::dict campaign(const std::string& file, const std::vector<std::string>& sets,
                  std::string output_dir, unsigned threads, bool resume, bool progress,
                  StopFlag& flag) {
  CampaignOutcome r;
  CampaignSpec spec;
  {
    py::gil_scoped_release nogil;
    std::vector<Override> overrides;
    for (const auto& a : sets) overrides.push_back(parse_override(a));
    spec = load_campaign_file(file, overrides);
    if (output_dir.empty()) output_dir = "out/mc/" + spec.name;  // as `vtolkit mc`
    CampaignOptions o;
    o.output_dir = output_dir;
    o.threads = threads;
    o.resume = resume;
    o.progress = progress;
    o.stop = &flag.stop;
    o.counters = &flag.counters;
    r = run_campaign(spec, o);
  }
  py::dict d;
  d["name"] = spec.name;
  d["source"] = spec.source;
  d["runs"] = spec.runs;
  d["controllers"] = [&] {
    std::vector<std::string> labels;
    for (const auto& v : spec.controllers) labels.push_back(v.label);
    return labels;
  }();
  d["output_dir"] = output_dir;
  d["complete"] = r.complete;
  d["runs_done"] = r.runs_done;
  d["runs_resumed"] = r.runs_resumed;
  d["seconds"] = r.seconds;
  d["summary_table"] = r.summary_table;
  return d;
}

void translate_config_error(const ConfigError& e) {
  try {
    py::object cls = py::module_::import("vtolkit._errors").attr("ScenarioError");
    py::object exc = cls(e.what(), py::arg("file") = e.file(), py::arg("line") = e.line(),
                         py::arg("column") = e.column(), py::arg("key") = e.key(),
                         py::arg("message") = e.message());
    PyErr_SetObject(cls.ptr(), exc.ptr());
  } catch (py::error_already_set&) {
    PyErr_SetString(PyExc_ValueError, e.what());  // vtolkit._errors unavailable: plain ValueError
  }
}

}  // namespace

PYBIND11_MODULE(_core, m) {
  m.doc() = "vtolkit compiled core: scenarios, the registry's runner, controllers and models";

  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const ConfigError& e) {
      translate_config_error(e);
    }
  });

  m.def(
      "resolve",
      [](const std::string& kind, const std::string& text, const std::string& source,
         const std::vector<std::string>& sets) {
        const Scenario s = load_without_gil(kind, text, source, sets);
        py::dict d = config_dict(s);
        d["resolved_yaml"] = s.resolved_yaml;
        return d;
      },
      py::arg("kind"), py::arg("text"), py::arg("source"), py::arg("sets"),
      "Load and validate a scenario; its typed configuration (defaults filled in) and resolved YAML.");

  py::class_<Run, std::shared_ptr<Run>>(m, "Run", "A finished run: scenario, series, metrics, report")
      .def_property_readonly("columns", [](const Run& r) { return r.result.series.columns; })
      .def_property_readonly("data", &series_array,
                             "(rows, columns) read-only array viewing the sampled series")
      .def_property_readonly("resolved_yaml", [](const Run& r) { return r.scenario.resolved_yaml; })
      .def_property_readonly("config", [](const Run& r) { return config_dict(r.scenario); })
      .def("summary_json", [](const Run& r) { return summary_json(r.scenario, r.result); },
           "The JSON summary, the text `vtolkit run --summary` writes")
      .def("csv",
           [](const Run& r) {
             std::ostringstream o;
             write_csv(o, r.result.series);
             return o.str();
           },
           "The CSV text `vtolkit run -o` writes")
      .def("write_csv",
           [](const Run& r, const std::string& path) {
             py::gil_scoped_release nogil;
             write_file_atomically(path, [&](std::ostream& o) { write_csv(o, r.result.series); });
           },
           py::arg("path"), "Write the CSV atomically (temporary file + rename), as the CLI does")
      .def("write_summary",
           [](const Run& r, const std::string& path) {
             const std::string text = summary_json(r.scenario, r.result);
             py::gil_scoped_release nogil;
             write_file_atomically(path, [&](std::ostream& o) { o << text; });
           },
           py::arg("path"), "Write the JSON summary atomically");

  m.def(
      "run",
      [](const std::string& kind, const std::string& text, const std::string& source,
         const std::vector<std::string>& sets, bool record_series) {
        auto r = std::make_shared<Run>();
        {
          py::gil_scoped_release nogil;
          r->scenario = load(kind, text, source, sets);
          r->result = run_scenario(r->scenario, record_series);
        }
        return r;
      },
      py::arg("kind"), py::arg("text"), py::arg("source"), py::arg("sets"),
      py::arg("record_series") = true,
      "Load a scenario (kind 'file' or 'text', overrides as CLI --set strings) and run it with the "
      "registry's run_scenario, without the GIL.");

  py::class_<Controller, std::shared_ptr<Controller>>(m, "Controller",
                                                      "Any registered controller of a scenario, step by step")
      .def(py::init([](const std::string& kind, const std::string& text, const std::string& source,
                       const std::vector<std::string>& sets) {
             auto c = std::make_shared<Controller>();
             c->scenario = load_without_gil(kind, text, source, sets);
             c->c = std::shared_ptr<ControllerInstance>(make_controller(c->scenario));
             return c;
           }),
           py::arg("kind"), py::arg("text"), py::arg("source"), py::arg("sets"))
      .def("compute", &Controller::compute, py::arg("state"), py::arg("memory") = py::none(), py::arg("t") = 0.0,
           py::arg("float") = false)
      .def("initial_memory", &Controller::initial_memory, py::arg("state"), py::arg("t") = 0.0)
      .def_property_readonly("config", [](const Controller& c) { return config_dict(c.scenario); })
      .def_property_readonly("state_names", [](const Controller& c) { return c.c->state_names(); })
      .def_property_readonly("input_names", [](const Controller& c) { return c.c->input_names(); })
      .def_property_readonly("diagnostic_names", [](const Controller& c) { return c.c->diagnostic_names(); })
      .def_property_readonly("memory_names", [](const Controller& c) { return c.c->memory_names(); })
      .def_property_readonly("memory_size", [](const Controller& c) { return c.c->memory_size(); })
      .def_property_readonly("initial_state", [](const Controller& c) { return c.c->scenario_initial_state(); });

  py::class_<Model, std::shared_ptr<Model>>(m, "Model", "The registry's PVTOL model")
      .def(py::init([](const std::string& kind, const std::string& text, const std::string& source,
                       const std::vector<std::string>& sets) {
             auto p = std::make_shared<Model>();
             p->scenario = load_without_gil(kind, text, source, sets);
             p->plant = make_pvtol(p->scenario.model);
             return p;
           }),
           py::arg("kind"), py::arg("text"), py::arg("source"), py::arg("sets"))
      .def("derivative", &Model::derivative, py::arg("state"), py::arg("input"))
      .def("to_control_point", &Model::to_control_point_rows, py::arg("state"))
      .def("to_centre_of_gravity", &Model::to_centre_of_gravity_rows, py::arg("point"))
      .def_property_readonly("config", [](const Model& p) { return config_dict(p.scenario); })
      .def_property_readonly("gravity", [](const Model& p) { return p.plant.params.gravity; })
      .def_property_readonly("epsilon", [](const Model& p) { return p.plant.params.epsilon; });

  py::class_<StopFlag, std::shared_ptr<StopFlag>>(m, "StopFlag", "Interrupts a running campaign")
      .def(py::init<>())
      .def("set", [](StopFlag& f) { f.stop.store(true); })
      .def("is_set", [](const StopFlag& f) { return f.stop.load(); })
      .def("progress",
           [](const StopFlag& f) {
             return py::make_tuple(f.counters.stage.load(), f.counters.done.load(), f.counters.total.load());
           },
           "(campaigns started, runs written of the current one, its total runs)");
  m.def("campaign", &campaign, py::arg("file"), py::arg("sets"), py::arg("output_dir"),
        py::arg("threads"), py::arg("resume"), py::arg("progress"), py::arg("stop"),
        "Run (or resume) a campaign file with the campaign engine of `vtolkit mc`, without the GIL");
  m.def("components", &components, "The parameter table `vtolkit list` prints");
  m.def(
      "controllers",
      [] {
        py::list l;
        for (const auto& e : controller_registry()) {
          py::dict d;
          d["name"] = e.name;
          d["plants"] = e.plants;
          d["summary"] = e.summary;
          d["thesis"] = e.thesis;
          l.append(d);
        }
        return l;
      },
      "Every registered controller: name, the plants it runs on, summary, thesis reference");
  m.def(
      "plant_metrics",
      [](const std::string& model) {
        py::list l;
        for (const auto& mspec : plant_entry(model).metrics) l.append(py::make_tuple(mspec.name, mspec.unit, mspec.definition));
        return l;
      },
      py::arg("model"), "(name, unit, definition) of every metric of a model type, in runs.csv order");
  m.def("columns",
        [](const std::string& kind, const std::string& text, const std::string& source,
           const std::vector<std::string>& sets) {
          return run_columns(load_without_gil(kind, text, source, sets));
        },
        py::arg("kind"), py::arg("text"), py::arg("source"), py::arg("sets"),
        "CSV column names of a run of this scenario");
  m.def(
      "reproduce",
      [](const std::string& name, const std::string& output_dir, bool plot, unsigned threads,
         std::shared_ptr<StopFlag> flag) {
        ReproduceOptions o;
        o.output_dir = output_dir;
        o.plot = plot;
        o.threads = threads;
        if (flag) o.counters = &flag->counters;
        ReproduceResult r;
        {
          py::gil_scoped_release release;
          r = reproduce(name, o);
        }
        py::dict d;
        d["output_dir"] = r.output_dir;
        d["files"] = r.files;
        d["report"] = r.report;
        return d;
      },
      py::arg("name"), py::arg("output_dir") = "", py::arg("plot") = true, py::arg("threads") = 0,
      py::arg("progress") = nullptr,
      "Run a thesis reproduction as `vtolkit reproduce NAME [--plot]` does");
  m.def("reproductions",
        [] {
          py::list l;
          for (const auto& r : reproductions()) l.append(py::make_tuple(r.name, r.thesis, r.files));
          return l;
        },
        "(name, thesis caption, files) of every reproduction");
  m.def("format_double", &format_double, py::arg("value"),
        "Shortest decimal text that reads back to exactly `value` (the CSV's formatting)");
}
