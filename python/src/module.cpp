// The compiled part of the Python module flexdyn (docs/python.md): the model document and the
// run entry point of the C++ library. The Python classes around them (flexdyn.Model,
// flexdyn.run, flexdyn.Results) are in python/flexdyn/.

#include <pybind11/functional.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <signal.h>

#include <atomic>
#include <optional>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include "flexdyn/io/model_document.hpp"
#include "flexdyn/run.hpp"

namespace py = pybind11;

namespace {

using flexdyn::io::ModelDocument;

/// A model_summary entry's value as a Python int, float or str.
py::object summary_value(const std::variant<long long, double, std::string>& value) {
  return std::visit([](const auto& v) -> py::object { return py::cast(v); }, value);
}

py::dict summary(const ModelDocument& document) {
  py::dict result;
  for (const flexdyn::io::SummaryEntry& entry : flexdyn::io::model_summary(document.model())) {
    result[py::str(entry.key)] = summary_value(entry.value);
  }
  return result;
}

using KeyValues = std::vector<std::pair<std::string, std::string>>;

std::vector<flexdyn::io::Override> overrides(const KeyValues& kv) {
  std::vector<flexdyn::io::Override> out;
  out.reserve(kv.size());
  for (const auto& [key_path, value] : kv) out.push_back({key_path, value});
  return out;
}

/// Raises ModelError for the checks that need the assembled system (flexdyn::model_problems),
/// as `flexdyn check` makes them.
const ModelDocument& checked(const ModelDocument& document) {
  std::vector<std::string> problems = flexdyn::model_problems(document.model());
  if (!problems.empty()) throw flexdyn::io::ModelError(std::move(problems));
  return document;
}

/// What a run returns to Python: the exit code, the result directory and the summary's message.
struct Outcome {
  int exit_code;
  std::string dir;
  std::string message;
};

/// Runs the document's model with the GIL released. `on_progress` (a Python callable or None)
/// gets a dict per progress report, with the GIL held; an exception it raises stops the run
/// (as an interrupt does) and is raised again here once the run has written its rows.
/// `interrupt_on_signal` (the caller is the main thread) turns SIGINT and SIGTERM into a clean
/// stop, reported as exit code kExitInterrupted.
Outcome run(const ModelDocument& document, const std::string& out_dir, bool quiet,
            bool progress_line, std::optional<bool> vtk, std::optional<int> threads,
            py::object on_progress, bool interrupt_on_signal) {
  std::atomic<bool> stop{false};
  std::optional<py::error_already_set> callback_error;
  std::optional<flexdyn::InterruptOnSignal> signals;
  if (interrupt_on_signal) signals.emplace();

  flexdyn::RunOptions options;
  options.out_dir = out_dir;
  options.quiet = quiet;
  options.progress = progress_line;
  options.vtk = vtk;
  options.threads = threads;
  // The solver watches one flag: the signal guard's on the main thread (a failed callback
  // requests the stop through it), else the run's own.
  options.interrupt = signals ? signals->flag() : &stop;
  const bool has_callback = !on_progress.is_none();
  options.on_progress = [&](const flexdyn::RunProgress& p) {
    if (!has_callback || callback_error || options.interrupt->load()) return;
    py::gil_scoped_acquire gil;
    try {
      py::dict report;
      report["time"] = p.time;
      report["fraction"] = p.fraction;
      report["steps"] = p.steps;
      report["elapsed"] = p.elapsed;
      on_progress(report);
    } catch (py::error_already_set& error) {
      callback_error.emplace(std::move(error));
      if (signals) signals->request();
      stop = true;
    }
  };

  flexdyn::RunOutcome outcome;
  {
    py::gil_scoped_release no_gil;
    outcome = flexdyn::run(document.model(), options);
  }
  if (callback_error) throw std::move(*callback_error);
  return {outcome.exit_code, outcome.dir.string(), outcome.message};
}

}  // namespace

PYBIND11_MODULE(_flexdyn, m) {
  m.doc() = "flexdyn's solver (use the package flexdyn, docs/python.md)";

  // io::ModelError becomes flexdyn.ModelError (python/flexdyn/_errors.py) with all messages.
  py::register_exception_translator([](std::exception_ptr error) {
    try {
      if (error) std::rethrow_exception(error);
    } catch (const flexdyn::io::ModelError& e) {
      py::object type = py::module_::import("flexdyn._errors").attr("ModelError");
      py::object instance = type(e.messages());
      PyErr_SetObject(type.ptr(), instance.ptr());
    }
  });

  py::class_<ModelDocument>(m, "Document")
      .def_static(
          "load",
          [](const std::string& path, const KeyValues& kv) {
            return ModelDocument(checked(ModelDocument::load(path, overrides(kv))));
          },
          py::arg("path"), py::arg("overrides"))
      .def_static(
          "from_text",
          [](const std::string& text, const std::string& name) {
            return ModelDocument(checked(ModelDocument::from_text(text, name)));
          },
          py::arg("text"), py::arg("name"))
      .def(
          "update",
          [](ModelDocument& d, const KeyValues& kv) {
            ModelDocument edited = d;  // unchanged unless the edited model passes every check
            edited.update(overrides(kv));
            d = std::move(checked(edited));
          },
          py::arg("overrides"))
      .def("to_yaml", &ModelDocument::to_yaml)
      .def("summary", &summary)
      .def_property_readonly("source", &ModelDocument::source)
      .def("copy", [](const ModelDocument& d) { return ModelDocument(d); });

  py::class_<Outcome>(m, "Outcome")
      .def_readonly("exit_code", &Outcome::exit_code)
      .def_readonly("dir", &Outcome::dir)
      .def_readonly("message", &Outcome::message);

  m.def("run", &run, py::arg("document"), py::arg("out_dir"), py::arg("quiet"),
        py::arg("progress_line"), py::arg("vtk"), py::arg("threads"), py::arg("on_progress"),
        py::arg("interrupt_on_signal"));

  m.attr("kExitOk") = flexdyn::kExitOk;
  m.attr("kExitSolverFailed") = flexdyn::kExitSolverFailed;
  m.attr("kExitBadInput") = flexdyn::kExitBadInput;
  m.attr("kExitInterrupted") = flexdyn::kExitInterrupted;
}
