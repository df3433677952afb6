// deprit._deprit: the extension module of the Python package (docs/python.md). The
// Pythonic surface (keyword arguments, Fractions, SymPy, the default progress on stderr) is
// python/deprit/__init__.py; this file binds the engine: models, theories, exact series,
// their broadcast evaluation, and the generic propagator for any number of pairs.
#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cstddef>
#include <exception>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "deprit/io/json.hpp"
#include "deprit/io/latex.hpp"
#include "deprit/io/model_file.hpp"
#include "deprit/io/text.hpp"
#include "deprit/kernel/calculus.hpp"
#include "deprit/kernel/evaluate.hpp"
#include "deprit/kernel/key.hpp"
#include "deprit/kernel/series.hpp"
#include "deprit/model/documents.hpp"
#include "deprit/model/problem.hpp"
#include "deprit/numerics/problem_coordinates.hpp"
#include "deprit/numerics/propagator.hpp"
#include "deprit/numerics/theory_evaluator.hpp"
#include "deprit/numerics/theory_layout.hpp"

namespace py = pybind11;

namespace deprit::python {
namespace {

// Thrown from the progress callback when Python has a pending exception (Ctrl-C's
// KeyboardInterrupt, or the callback's own): the computation unwinds, and the error, still
// set, is raised once the GIL is held again.
struct PythonError {};

// A model (a Problem) shared by the theories made from it.
struct Model {
  std::shared_ptr<const Problem> problem;
};

// A series with, when known, the phase space its brackets and momentum derivatives need.
struct PySeries {
  Series series;
  std::shared_ptr<const PhaseSpace> space;
};

struct PyTheory {
  SeriesDocument doc;
  std::shared_ptr<const Problem> problem;  // null for a theory without a "model" property
  std::shared_ptr<const PhaseSpace> space;

  std::string property(const std::string& key) const {
    for (const auto& [k, v] : doc.properties)
      if (k == key) return v;
    return {};
  }
};

std::shared_ptr<const PhaseSpace> space_of(const std::shared_ptr<const Problem>& problem) {
  if (!problem) return nullptr;
  return std::make_shared<const PhaseSpace>(problem->phase_space());
}

py::object python_int(const mpz_class& z) {
  const std::string text = z.get_str();
  PyObject* o = PyLong_FromString(text.c_str(), nullptr, 10);
  if (!o) throw py::error_already_set();
  return py::reinterpret_steal<py::object>(o);
}

// An int or a fractions.Fraction (anything with integer numerator and denominator).
Rational rational_of(const py::handle& value) {
  if (py::isinstance<py::bool_>(value)) throw py::type_error("expected an int or a fractions.Fraction, not a bool");
  if (py::isinstance<py::int_>(value)) return Rational::parse(py::str(value).cast<std::string>());
  if (py::hasattr(value, "numerator") && py::hasattr(value, "denominator")) {
    const py::object n = value.attr("numerator"), d = value.attr("denominator");
    if (py::isinstance<py::int_>(n) && py::isinstance<py::int_>(d))
      return Rational::parse(py::str(n).cast<std::string>() + "/" + py::str(d).cast<std::string>());
  }
  throw py::type_error("expected an int or a fractions.Fraction, not " +
                       py::str(py::type::handle_of(value).attr("__name__")).cast<std::string>());
}

PySeries combine_spaces(Series s, const PySeries& a, const PySeries& b) {
  return PySeries{std::move(s), a.space ? a.space : b.space};
}

const PhaseSpace& require_space(const PySeries& s, const char* what) {
  if (!s.space)
    throw std::invalid_argument(std::string(what) +
                                " needs the canonical pairs: take the series from a theory with its model");
  return *s.space;
}

std::size_t symbol_index(const Series& s, const std::string& name) {
  if (auto i = s.symbols()->find_symbol(name)) return *i;
  throw std::invalid_argument("'" + name + "' is not a symbol of the series");
}

PySeries diff(const PySeries& f, const std::string& name) {
  const auto& syms = *f.series.symbols();
  if (auto a = syms.find_angle(name)) return {partial_angle(f.series, *a), f.space};
  const std::size_t i = symbol_index(f.series, name);
  if (f.space)
    for (const auto& pair : f.space->pairs())
      if (pair.momentum == i) return {partial_momentum(f.series, i, *f.space), f.space};
  return {partial_symbol(f.series, i), f.space};
}

PySeries average(const PySeries& f, const std::string& angle) {
  const auto a = f.series.symbols()->find_angle(angle);
  if (!a) throw std::invalid_argument("'" + angle + "' is not an angle of the series");
  return {average_over(f.series, *a), f.space};
}

py::list terms_of(const Series& s) {
  py::list out;
  const py::object fraction = py::module_::import("fractions").attr("Fraction");
  for (const auto& term : s.terms()) {
    const TermSpec t = s.unpack(term);
    py::tuple exponents(t.exponents.size()), multipliers(t.multipliers.size());
    for (std::size_t i = 0; i < t.exponents.size(); ++i) exponents[i] = py::int_(t.exponents[i]);
    for (std::size_t j = 0; j < t.multipliers.size(); ++j) multipliers[j] = py::int_(t.multipliers[j]);
    out.append(py::make_tuple(fraction(python_int(t.coef.numerator()), python_int(t.coef.denominator())), exponents,
                              t.is_sin ? "sin" : "cos", multipliers));
  }
  return out;
}

std::string latex_of(const Series& s) {
  LatexNotation notation;
  for (const auto& n : s.symbols()->symbols()) notation.names[n] = default_latex_name(n);
  for (const auto& n : s.symbols()->angles()) notation.names[n] = default_latex_name(n);
  std::string out;
  for (const auto& line : to_latex_lines(s, notation)) out += (out.empty() ? "" : " ") + line;
  return out.empty() ? "0" : out;
}

// The series at the given values (every symbol and angle by name), the arrays broadcast
// against each other by NumPy and the samples evaluated in C++ without the GIL.
py::object evaluate_at(const PySeries& f, const py::dict& values) {
  const auto& syms = *f.series.symbols();
  std::vector<std::string> names = syms.symbols();
  names.insert(names.end(), syms.angles().begin(), syms.angles().end());
  for (const auto& [key, value] : values) {
    const std::string k = py::str(key).cast<std::string>();
    if (std::find(names.begin(), names.end(), k) == names.end())
      throw std::invalid_argument("'" + k + "' is not a symbol or angle of the series");
  }
  py::list arrays;
  bool all_scalar = true;
  for (const auto& n : names) {
    if (!values.contains(n.c_str())) throw std::invalid_argument("no value for '" + n + "'");
    const py::object v = values[n.c_str()];
    auto a = py::array_t<double, py::array::forcecast>::ensure(v);
    if (!a) throw py::type_error("the value of '" + n + "' is not a number or an array of numbers");
    if (a.ndim() != 0) all_scalar = false;
    arrays.append(a);
  }
  const py::module_ np = py::module_::import("numpy");
  std::vector<py::array_t<double, py::array::c_style | py::array::forcecast>> columns;
  std::vector<py::ssize_t> shape;
  if (arrays.empty()) {
    columns.clear();
  } else {
    const py::list broadcast = np.attr("broadcast_arrays")(*arrays);
    for (const auto& a : broadcast)
      columns.push_back(np.attr("ascontiguousarray")(a, "float64").cast<py::array_t<double, py::array::c_style>>());
    const py::array& first = columns.front();
    shape.assign(first.shape(), first.shape() + first.ndim());
  }
  py::array_t<double> out(shape);
  const std::size_t count = static_cast<std::size_t>(out.size());
  double* result = out.mutable_data();
  std::vector<const double*> inputs;
  for (const auto& c : columns) inputs.push_back(c.data());
  {
    py::gil_scoped_release release;
    evaluate_columns(f.series, inputs, count, result);
  }
  if (all_scalar) return py::float_(result[0]);
  return out;
}

// The propagator of a theory with P canonical pairs, behind a common interface.
class AnyPropagator {
 public:
  virtual ~AnyPropagator() = default;
  virtual std::size_t pairs() const = 0;
  virtual std::vector<std::string> columns() const = 0;
  virtual std::vector<double> mean() const = 0;
  virtual std::vector<double> frequencies() const = 0;
  // Row k of out (2P values) is the state at times[k]; secular: the mean state.
  virtual void states(const double* times, std::size_t count, double* out, bool secular) const = 0;
};

template <std::size_t P>
class PairsPropagator final : public AnyPropagator {
  using Impl = Propagator<double, InterpretedTheory<double, P>, ProblemCoordinates<double, P>, P>;

 public:
  PairsPropagator(const PyTheory& theory, const std::vector<std::pair<std::string, double>>& params,
                  const std::vector<std::pair<std::string, double>>& state, bool series_method)
      : impl_(make(theory, params, state, series_method)) {}

  std::size_t pairs() const override { return P; }
  std::vector<std::string> columns() const override {
    const auto& n = impl_->coordinates().coordinate_names();
    return {n.begin(), n.end()};
  }
  std::vector<double> mean() const override { return {impl_->mean().begin(), impl_->mean().end()}; }
  std::vector<double> frequencies() const override {
    return {impl_->frequencies().begin(), impl_->frequencies().end()};
  }
  void states(const double* times, std::size_t count, double* out, bool secular) const override {
    for (std::size_t k = 0; k < count; ++k) {
      const auto x = impl_->state(times[k], secular ? TheoryTerms::secular : TheoryTerms::full);
      for (std::size_t c = 0; c < 2 * P; ++c) out[k * 2 * P + c] = x[c];
    }
  }

 private:
  static std::unique_ptr<Impl> make(const PyTheory& theory, const std::vector<std::pair<std::string, double>>& params,
                                    const std::vector<std::pair<std::string, double>>& given, bool series_method) {
    const Problem& problem = *theory.problem;
    std::vector<const Series*> evaluated;
    for (const auto& [name, s] : theory.doc.series) {
      const bool frequency = name.rfind("n_", 0) == 0;
      const bool transformation = name.size() > 1 && name[0] == 'T' &&
                                  (name.find("_direct_") != std::string::npos ||
                                   name.find("_inverse_") != std::string::npos);
      if (frequency || transformation) evaluated.push_back(&s);
    }
    ProblemCoordinates<double, P> coordinates(problem, params, divisor_symbols(evaluated));
    const auto& names = coordinates.coordinate_names();
    CanonicalState<double, P> x{};
    std::array<bool, 2 * P> seen{};
    std::string list;
    for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
    for (const auto& [name, value] : given) {
      const auto it = std::find(names.begin(), names.end(), name);
      if (it == names.end())
        throw std::invalid_argument("state: '" + name + "' is not a coordinate of the model (give " + list + ")");
      const auto k = static_cast<std::size_t>(it - names.begin());
      x[k] = value;
      seen[k] = true;
    }
    for (std::size_t k = 0; k < 2 * P; ++k)
      if (!seen[k]) throw std::invalid_argument("state has no value for '" + names[k] + "' (give " + list + ")");
    InterpretedTheory<double, P> evaluator(theory.doc, layout_of(problem));
    return std::make_unique<Impl>(std::move(evaluator), std::move(coordinates), x,
                                  series_method ? MeanMethod::series : MeanMethod::newton);
  }

  std::unique_ptr<Impl> impl_;
};

template <std::size_t... P>
std::unique_ptr<AnyPropagator> make_propagator(const PyTheory& theory,
                                               const std::vector<std::pair<std::string, double>>& params,
                                               const std::vector<std::pair<std::string, double>>& state,
                                               bool series_method, std::index_sequence<P...>) {
  if (!theory.problem)
    throw std::invalid_argument("the theory has no \"model\" property: regenerate it with deprit generate --model FILE");
  std::unique_ptr<AnyPropagator> out;
  const std::size_t pairs = theory.problem->pairs.size();
  static_cast<void>(
      ((pairs == P + 1 ? (out = std::make_unique<PairsPropagator<P + 1>>(theory, params, state, series_method), true)
                       : false) ||
       ...));
  if (!out)
    throw std::invalid_argument("the model '" + theory.problem->name + "' has " + std::to_string(pairs) +
                                " canonical pairs; deprit propagates at most " + std::to_string(kMaxAngles));
  return out;
}

PyTheory generate(const Model& model, int order, bool transforms, const std::string& gauge,
                  const std::optional<py::function>& progress) {
  const Problem& problem = *model.problem;
  std::optional<Theory> theory;
  {
    py::gil_scoped_release release;
    const StageProgress report = [&](int stage, int m, std::size_t terms, double seconds) {
      py::gil_scoped_acquire acquire;
      if (PyErr_CheckSignals() != 0) throw PythonError{};
      if (progress) {
        try {
          (*progress)(stage, m, terms, seconds);
        } catch (py::error_already_set& e) {
          e.restore();
          throw PythonError{};
        }
      }
    };
    // Between the orders of the transformation triangles, which run on the pool's threads
    // too: Python handles signals on its main thread only, so that thread looks, and the
    // others stop at their next order once it has seen one.
    std::atomic<bool> interrupted{false};
    const std::thread::id main_thread = std::this_thread::get_id();
    const BetweenOrders between_orders = [&] {
      if (interrupted.load(std::memory_order_relaxed)) throw PythonError{};
      if (std::this_thread::get_id() != main_thread) return;
      py::gil_scoped_acquire acquire;
      if (PyErr_CheckSignals() != 0) {
        interrupted = true;
        throw PythonError{};
      }
    };
    try {
      theory.emplace(build_theory(problem, order, report, transforms, gauge, between_orders));
    } catch (const PythonError&) {
      // The exception is raised below, with the GIL held.
    }
  }
  if (!theory) throw py::error_already_set();
  PyTheory out;
  out.doc = SeriesDocument{theory->symbols, named_series(*theory),
                           {{"order", std::to_string(order)}, {"gauge", gauge}, {"model", problem.text}}};
  out.problem = model.problem;
  out.space = space_of(out.problem);
  return out;
}

PyTheory load_theory(const std::string& path) {
  PyTheory out;
  out.doc = read_series_file(path);
  if (auto problem = theory_model(out.doc, path)) out.problem = std::make_shared<const Problem>(std::move(*problem));
  out.space = space_of(out.problem);
  return out;
}

}  // namespace
}  // namespace deprit::python

PYBIND11_MODULE(_deprit, m) {
  using namespace deprit;
  using namespace deprit::python;
  m.doc() = "The deprit engine (pybind11); use the package deprit, which wraps it.";

  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const ParseError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const std::invalid_argument& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const std::domain_error& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const std::out_of_range& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const std::length_error& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const std::runtime_error& e) {
      PyErr_SetString(PyExc_OSError, e.what());
    }
  });

  py::class_<Model>(m, "Model", "A perturbation problem read from a deprit-model-1 file (docs/models.md).")
      .def_property_readonly("name", [](const Model& x) { return x.problem->name; })
      .def_property_readonly("description", [](const Model& x) { return x.problem->description; })
      .def_property_readonly("text", [](const Model& x) { return x.problem->text; }, "The model file's text.")
      .def_property_readonly("pairs", [](const Model& x) { return x.problem->pairs; },
                             "The canonical pairs (angle, momentum).")
      .def_property_readonly("symbols", [](const Model& x) { return x.problem->symbols->symbols(); })
      .def_property_readonly("angles", [](const Model& x) { return x.problem->symbols->angles(); })
      .def_property_readonly("parameters", [](const Model& x) { return x.problem->parameters; })
      .def_property_readonly("gauges", [](const Model& x) { return x.problem->gauges; })
      .def_property_readonly("plan", [](const Model& x) {
        std::vector<std::string> angles;
        for (const auto& s : x.problem->plan) angles.push_back(s.angle);
        return angles;
      }, "The angles the stages eliminate, in order.")
      .def("__repr__", [](const Model& x) { return "<deprit.Model '" + x.problem->name + "'>"; });

  m.def("_read_model_file", [](const std::string& path) { return Model{std::make_shared<const Problem>(read_model_file(path))}; });
  m.def("_read_model", [](const std::string& text, const std::string& source) {
    return Model{std::make_shared<const Problem>(read_model(text, source))};
  });

  py::class_<PySeries>(m, "Series", "An exact Poisson series (docs/python.md).")
      .def("__len__", [](const PySeries& s) { return s.series.size(); })
      .def("_terms", [](const PySeries& s) { return terms_of(s.series); })
      .def_property_readonly("symbols", [](const PySeries& s) { return s.series.symbols()->symbols(); },
                             "The symbol names, in the order of a term's exponents.")
      .def_property_readonly("angles", [](const PySeries& s) { return s.series.symbols()->angles(); },
                             "The angle names, in the order of a term's multipliers.")
      .def("_add", [](const PySeries& a, const PySeries& b) { return combine_spaces(a.series + b.series, a, b); })
      .def("_sub", [](const PySeries& a, const PySeries& b) { return combine_spaces(a.series - b.series, a, b); })
      .def("_mul", [](const PySeries& a, const PySeries& b) { return combine_spaces(a.series * b.series, a, b); })
      .def("_scale", [](const PySeries& a, const py::handle& k) { return PySeries{a.series * rational_of(k), a.space}; })
      .def("_shift", [](const PySeries& a, const py::handle& k) {
        return PySeries{a.series + Series::constant(a.series.symbols(), rational_of(k)), a.space};
      })
      .def("_neg", [](const PySeries& a) { return PySeries{-a.series, a.space}; })
      .def("_eq", [](const PySeries& a, const PySeries& b) {
        return *a.series.symbols() == *b.series.symbols() && a.series == b.series;
      })
      .def("_bracket", [](const PySeries& f, const PySeries& g) {
        const PhaseSpace& space = require_space(f.space ? f : g, "the Poisson bracket");
        return combine_spaces(poisson_bracket(f.series, g.series, space), f, g);
      })
      .def("_diff", &diff)
      .def("_average", &average)
      .def("_evaluate", &evaluate_at)
      .def("_text", [](const PySeries& s) { return to_text(s.series); })
      .def("_latex", [](const PySeries& s) { return latex_of(s.series); })
      .def_property_readonly("has_phase_space", [](const PySeries& s) { return s.space != nullptr; });

  py::class_<PyTheory>(m, "Theory", "A theory: named series with the order, gauge and model they were made with.")
      .def("names", [](const PyTheory& t) {
        std::vector<std::string> out;
        for (const auto& [n, s] : t.doc.series) out.push_back(n);
        return out;
      }, "The series' names, in the file's order.")
      .def("_get", [](const PyTheory& t, const std::string& name) -> std::optional<PySeries> {
        if (const Series* s = t.doc.find(name)) return PySeries{*s, t.space};
        return std::nullopt;
      })
      .def("_save", [](const PyTheory& t, const std::string& path) { write_series_file(path, t.doc); })
      .def("_latex_document", [](const PyTheory& t) { return theory_latex_document(t.doc); })
      .def("_latex_equation", [](const PyTheory& t, const std::string& name) {
        return series_latex_equation(t.doc, name);
      })
      .def("_property", &PyTheory::property)
      .def("_model", [](const PyTheory& t) -> std::optional<Model> {
        if (!t.problem) return std::nullopt;
        return Model{t.problem};
      });

  m.def("_generate", &generate, py::arg("model"), py::arg("order"), py::arg("transforms"), py::arg("gauge"),
        py::arg("progress"));
  m.def("_load_theory", &load_theory, py::arg("path"));

  py::class_<AnyPropagator>(m, "_Propagator")
      .def_property_readonly("columns", &AnyPropagator::columns)
      .def_property_readonly("mean", [](const AnyPropagator& p) {
        const auto v = p.mean();
        return py::array_t<double>(static_cast<py::ssize_t>(v.size()), v.data());
      })
      .def_property_readonly("frequencies", [](const AnyPropagator& p) {
        const auto v = p.frequencies();
        return py::array_t<double>(static_cast<py::ssize_t>(v.size()), v.data());
      })
      .def("states", [](const AnyPropagator& p, const py::array_t<double, py::array::c_style | py::array::forcecast>& times,
                        bool secular) {
        const std::size_t n = static_cast<std::size_t>(times.size()), w = 2 * p.pairs();
        std::vector<py::ssize_t> shape(times.shape(), times.shape() + times.ndim());
        shape.push_back(static_cast<py::ssize_t>(w));
        py::array_t<double> out(shape);
        const double* t = times.data();
        double* o = out.mutable_data();
        {
          py::gil_scoped_release release;
          p.states(t, n, o, secular);
        }
        return out;
      }, py::arg("times"), py::arg("secular") = false);

  m.def("_propagator", [](const PyTheory& theory, const std::vector<std::pair<std::string, double>>& params,
                          const std::vector<std::pair<std::string, double>>& state, bool series_method) {
    return make_propagator(theory, params, state, series_method, std::make_index_sequence<kMaxAngles>{});
  });
}
