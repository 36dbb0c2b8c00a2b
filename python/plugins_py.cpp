// Basis functions and constraints written in Python (issue 14): a callable registered under a name is used
// by the scheduler like a built-in, named in the configuration's scheduler.basis_functions or
// scheduler.constraints. It receives the decision context as an fbsched.DecisionContext whose numpy arrays
// are copies made on first access (so nothing a callable keeps can dangle), and the context itself refuses
// to be read after the call returns.
#include <fmt/format.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <cmath>
#include <map>

#include "bindings.hpp"
#include "fbsched/scheduler/plugins.hpp"
#include "fbsched/util/error.hpp"

namespace fbsched::python {
namespace {

using scheduler::DecisionContext;

// What a Python callable sees: the context of one decision (or one constraint's application).
class PyContext {
 public:
  PyContext(const DecisionContext* ctx, std::span<const int> pairs) : ctx_(ctx), pairs_(pairs) {}
  void expire() { ctx_ = nullptr; }

  const DecisionContext& ctx() const {
    if (!ctx_) throw Error("a DecisionContext is only valid during the call it was given to");
    return *ctx_;
  }
  int num_cells() const { return ctx().num_cells(); }
  template <typename T>
  py::array_t<T> per_pair(auto get) const {
    const DecisionContext& c = ctx();
    py::array_t<T> a(static_cast<py::ssize_t>(pairs_.size()));
    T* w = a.mutable_data();
    for (std::size_t i = 0; i < pairs_.size(); ++i) w[i] = get(c, pairs_[i]);
    return a;
  }
  // A (bands, cells) copy of per-band vectors, or of one band-major vector.
  template <typename T, typename V>
  py::array_t<T> band_cell(const V& per_band) const {
    const int n = num_cells();
    py::array_t<T> a({static_cast<py::ssize_t>(sky::kNumBands), static_cast<py::ssize_t>(n)});
    T* w = a.mutable_data();
    for (int b = 0; b < sky::kNumBands; ++b)
      for (int c = 0; c < n; ++c) {
        if constexpr (requires { per_band[b][c]; })
          w[static_cast<std::size_t>(b) * n + c] =
              per_band[b].empty() ? static_cast<T>(NAN) : static_cast<T>(per_band[b][c]);
        else
          w[static_cast<std::size_t>(b) * n + c] =
              static_cast<T>(per_band[static_cast<std::size_t>(b) * n + c]);
      }
    return a;
  }
  static py::array_t<double> grid_coord(const PyContext& c, bool ra) {
    const sky::SkyGrid& g = *c.ctx().model->grid;
    py::array_t<double> a(g.size());
    for (int i = 0; i < g.size(); ++i) a.mutable_data()[i] = ra ? g.ra_rad(i) : g.dec_rad(i);
    return a;
  }
  template <typename T>
  static py::array_t<T> copy(const std::vector<T>& v) {
    py::array_t<T> a(static_cast<py::ssize_t>(v.size()));
    std::copy(v.begin(), v.end(), a.mutable_data());
    return a;
  }

 private:
  const DecisionContext* ctx_;
  std::span<const int> pairs_;
};

// The registered callables live as long as the process (the registry outlives the interpreter, so they are
// deliberately never released: a release after the interpreter finalised would crash at exit).
std::map<std::string, py::object*>& callables() {
  static auto* m = new std::map<std::string, py::object*>();
  return *m;
}

PyObject* hold(const std::string& kind, const std::string& name, const py::function& fn) {
  py::object*& slot = callables()[kind + ":" + name];
  slot = new py::object(fn);  // a replaced callable is kept too: a scheduler may still hold it
  return slot->ptr();
}

// Calls fn(ctx) with the GIL held, then expires the context so that a kept reference cannot read freed
// memory.
py::object call(PyObject* fn, const DecisionContext& dc, std::span<const int> pairs) {
  auto ctx = std::make_shared<PyContext>(&dc, pairs);
  py::object c = py::cast(ctx);
  py::object r;
  try {
    r = py::reinterpret_borrow<py::function>(fn)(c);
  } catch (...) {
    ctx->expire();
    throw;
  }
  ctx->expire();
  return r;
}

class PyBasisFunction final : public scheduler::BasisFunction {
 public:
  // reward: fn returns rewards (higher preferred, as rubin_scheduler's basis functions do); the scheduler
  // takes their negation as the cost.
  PyBasisFunction(std::string name, PyObject* fn, bool reward)
      : name_(std::move(name)), fn_(fn), sign_(reward ? -1.0f : 1.0f) {}
  std::string name() const override { return name_; }
  void evaluate(const DecisionContext& ctx, std::span<const int> pairs, float* out) override {
    py::gil_scoped_acquire gil;
    const py::object r = call(fn_, ctx, pairs);
    py::array_t<float, py::array::c_style | py::array::forcecast> a;
    try {
      a = py::array_t<float, py::array::c_style | py::array::forcecast>::ensure(r);
    } catch (const py::error_already_set&) {
    }
    if (!a || a.ndim() != 1 || a.size() != static_cast<py::ssize_t>(pairs.size()))
      throw Error(fmt::format("basis function '{}' must return one number per pair ({}), got {}", name_,
                              pairs.size(), py::repr(r).cast<std::string>().substr(0, 80)));
    const float* v = a.data();
    for (std::size_t i = 0; i < pairs.size(); ++i) {
      if (!std::isfinite(v[i]))
        throw Error(fmt::format("basis function '{}' returned {} for pair {} (cell {}, band {})", name_, v[i],
                                i, ctx.cell_of(pairs[i]),
                                ctx.model->observatory->params().band_names[ctx.band_of(pairs[i])]));
      out[i] = sign_ * v[i];
    }
  }

 private:
  std::string name_;
  PyObject* fn_;
  float sign_;
};

class PyConstraint final : public scheduler::Constraint {
 public:
  PyConstraint(std::string name, PyObject* fn) : name_(std::move(name)), fn_(fn) {}
  std::string name() const override { return name_; }
  void apply(const DecisionContext& ctx, std::uint8_t code,
             std::vector<std::uint8_t>& excluded) const override {
    py::gil_scoped_acquire gil;
    const py::object r = call(fn_, ctx, {});
    py::array_t<bool, py::array::c_style | py::array::forcecast> a;
    try {
      a = py::array_t<bool, py::array::c_style | py::array::forcecast>::ensure(r);
    } catch (const py::error_already_set&) {
    }
    // (6, cells) or flat; (cells, 6) has the same size and would be misread (issue 23), so shapes are
    // checked, not only sizes.
    const bool shape_ok =
        a && ((a.ndim() == 1 && a.size() == static_cast<py::ssize_t>(excluded.size())) ||
              (a.ndim() == 2 && a.shape(0) == sky::kNumBands && a.shape(1) == ctx.num_cells()));
    if (!shape_ok)
      throw Error(
          fmt::format("constraint '{}' must return a boolean mask of shape (bands, cells) = ({}, {}), got {}",
                      name_, sky::kNumBands, ctx.num_cells(),
                      a && a.ndim() == 2 ? fmt::format("shape ({}, {})", a.shape(0), a.shape(1))
                                         : py::repr(r).cast<std::string>().substr(0, 80)));
    const bool* ok = a.data();
    for (std::size_t p = 0; p < excluded.size(); ++p)
      if (!ok[p] && excluded[p] == 0) excluded[p] = code;
  }
  std::string describe(const DecisionContext&) const override { return fmt::format("by '{}'", name_); }

 private:
  std::string name_;
  PyObject* fn_;
};

}  // namespace

void add_plugins(py::module_& m) {
  using C = PyContext;
  py::class_<C, std::shared_ptr<C>>(
      m, "DecisionContext",
      "What a Python basis function or constraint sees at one decision. Pairs are (cell, band) with index "
      "band * num_cells + cell, bands in the order u g r i z y. Every array is a copy, made when first read, "
      "owned by Python; the context itself raises fbsched.Error when read after the call returns.\n"
      "Per evaluated pair (basis functions; empty for constraints): pairs, cells, bands, slew_s (f1), "
      "features (n, 7: f1 s, f2 visits, f3 min, f4 min, f5 reference visits, f6 mag, f7 h).\n"
      "Per cell (num_cells,): ra_rad, dec_rad (the cell centres, ICRS), alt_rad, az_rad, airmass, ha_rad, "
      "moon_sep_rad, time_to_set_min, "
      "since_last_tonight_min.\n"
      "Per band and cell (6, num_cells): m5, sky_mag, visits, visits_tonight, coadd (reference visits), "
      "weight (the footprint's target weights).\n"
      "Per band and cell also last_visit_mjd; per cell region (indices into region_names).\n"
      "Scalars: mjd, night_end_mjd, night, num_cells, sun_alt_rad, moon_alt_rad, moon_illumination, "
      "seeing_fwhm500_arcsec, cloud, telescope (dict: alt_rad, az_rad, cumaz_rad, band).\n"
      "A basis function returns a cost: lower is preferred (the paper's policy takes the argmin of the "
      "weighted sum), the opposite of rubin_scheduler's rewards; negate a reward to use it here.")
      .def_property_readonly("num_cells", &C::num_cells, "int: cells of the sky grid (HEALPix or field list)")
      .def_property_readonly(
          "mjd", [](const C& c) { return c.ctx().mjd; }, "float: the decision's time, MJD (UTC)")
      .def_property_readonly(
          "night_end_mjd", [](const C& c) { return c.ctx().night_end_mjd; },
          "float: tonight's end (the Sun back at the night's altitude limit), MJD (UTC)")
      .def_property_readonly(
          "night", [](const C& c) { return c.ctx().state->night_index(); }, "int: the night's index, 0 first")
      .def_property_readonly(
          "pairs", [](const C& c) { return c.per_pair<std::int32_t>([](auto&, int p) { return p; }); },
          "int32 (n,): the evaluated pairs, index band * num_cells + cell (empty for constraints)")
      .def_property_readonly(
          "cells",
          [](const C& c) {
            return c.per_pair<std::int32_t>([](const DecisionContext& x, int p) { return x.cell_of(p); });
          },
          "int32 (n,): each evaluated pair's cell")
      .def_property_readonly(
          "bands",
          [](const C& c) {
            return c.per_pair<std::int32_t>([](const DecisionContext& x, int p) { return x.band_of(p); });
          },
          "int32 (n,): each evaluated pair's band, 0..5 for u..y")
      .def_property_readonly(
          "slew_s",
          [](const C& c) {
            return c.per_pair<float>([](const DecisionContext& x, int p) { return x.slew_s(p); });
          },
          "float32 (n,): f1, the slew time from the telescope's state to each pair, filter change included, "
          "s")
      .def_property_readonly(
          "features",
          [](const C& c) {
            const py::array_t<std::int32_t> pairs = c.per_pair<std::int32_t>([](auto&, int p) { return p; });
            const auto n = pairs.size();
            py::array_t<float> a(
                {static_cast<py::ssize_t>(n), static_cast<py::ssize_t>(scheduler::kNumFeatures)});
            float* w = a.mutable_data();
            for (py::ssize_t i = 0; i < n; ++i) {
              const auto f = c.ctx().features(pairs.data()[i]);
              std::copy(f.begin(), f.end(), w + i * scheduler::kNumFeatures);
            }
            return a;
          },
          "float32 (n, 7): the paper's features of each evaluated pair (Table 2): f1 slew s, f2 visits "
          "tonight, f3 min since the last visit tonight, f4 min since the last visit before tonight, f5 "
          "co-added depth in reference visits, f6 m5 below the band's best, mag, f7 hour angle, h")
      .def_property_readonly(
          "ra_rad", [](const C& c) { return C::grid_coord(c, true); },
          "float64 (num_cells,): cell centres' right ascension, ICRS, rad")
      .def_property_readonly(
          "dec_rad", [](const C& c) { return C::grid_coord(c, false); },
          "float64 (num_cells,): cell centres' declination, ICRS, rad")
      .def_property_readonly(
          "alt_rad", [](const C& c) { return C::copy(c.ctx().cond->alt_rad); },
          "float32 (num_cells,): altitude now, rad")
      .def_property_readonly(
          "az_rad", [](const C& c) { return C::copy(c.ctx().cond->az_rad); },
          "float32 (num_cells,): azimuth now, from north through east, rad")
      .def_property_readonly(
          "airmass", [](const C& c) { return C::copy(c.ctx().cond->airmass); },
          "float32 (num_cells,): airmass now (+inf below the horizon)")
      .def_property_readonly(
          "ha_rad", [](const C& c) { return C::copy(c.ctx().cond->ha_rad); },
          "float32 (num_cells,): hour angle now, rad (positive west of the meridian)")
      .def_property_readonly(
          "moon_sep_rad", [](const C& c) { return C::copy(c.ctx().cond->moon_sep_rad); },
          "float32 (num_cells,): angular distance to the Moon, rad")
      .def_property_readonly(
          "time_to_set_min", [](const C& c) { return C::copy(c.ctx().time_to_set_min); },
          "float32 (num_cells,): minutes until the cell passes the scheduler's airmass horizon")
      .def_property_readonly(
          "since_last_tonight_min", [](const C& c) { return C::copy(c.ctx().since_last_tonight_min); },
          "float32 (num_cells,): minutes since the cell's last visit tonight in any band (inf: none)")
      .def_property_readonly(
          "m5", [](const C& c) { return c.band_cell<float>(c.ctx().cond->m5); },
          "float32 (6, num_cells): five-sigma depth of a visit now, mag (-inf where not computed)")
      .def_property_readonly(
          "sky_mag", [](const C& c) { return c.band_cell<float>(c.ctx().cond->sky_mag); },
          "float32 (6, num_cells): sky brightness now, mag/arcsec^2")
      .def_property_readonly(
          "visits", [](const C& c) { return c.band_cell<std::uint32_t>(c.ctx().state->visits()); },
          "uint32 (6, num_cells): visits so far covering each cell, per band")
      .def_property_readonly(
          "visits_tonight",
          [](const C& c) {
            const auto& s = *c.ctx().state;
            std::vector<std::int32_t> v(static_cast<std::size_t>(s.num_cells()) * sky::kNumBands);
            for (int b = 0; b < sky::kNumBands; ++b)
              for (int x = 0; x < s.num_cells(); ++x) v[s.pair(x, b)] = s.visits_tonight(x, b);
            return c.band_cell<std::int32_t>(v);
          },
          "int32 (6, num_cells): visits tonight covering each cell, per band")
      .def_property_readonly(
          "last_visit_mjd",
          [](const C& c) {
            const auto& s = *c.ctx().state;
            std::vector<double> v(static_cast<std::size_t>(s.num_cells()) * sky::kNumBands);
            for (int b = 0; b < sky::kNumBands; ++b)
              for (int x = 0; x < s.num_cells(); ++x) v[s.pair(x, b)] = s.last_visit_mjd(x, b);
            return c.band_cell<double>(v);
          },
          "float64 (6, num_cells): time of each pair's last visit, MJD (-inf: never)")
      .def_property_readonly(
          "coadd", [](const C& c) { return c.band_cell<float>(c.ctx().state->coadd()); },
          "float32 (6, num_cells): co-added flux so far in reference visits (a zenith, dark, median-seeing "
          "visit adds 1)")
      .def_property_readonly(
          "weight", [](const C& c) { return c.band_cell<float>(c.ctx().model->weight); },
          "float32 (6, num_cells): the footprint's target weight of each pair (0 outside every region)")
      .def_property_readonly(
          "region",
          [](const C& c) {
            const sky::Footprint& fp = *c.ctx().model->footprint;
            py::array_t<std::int32_t> a(static_cast<py::ssize_t>(c.num_cells()));
            for (int x = 0; x < c.num_cells(); ++x) {
              const int r = fp.region_of(x);
              a.mutable_data()[x] = r == sky::Footprint::kNone ? -1 : r;
            }
            return a;
          },
          "int32 (num_cells,): each cell's footprint region, an index into region_names (-1: none)")
      .def_property_readonly(
          "region_names",
          [](const C& c) {
            const sky::Footprint& fp = *c.ctx().model->footprint;
            py::list names;
            for (int r = 0; r < fp.num_regions(); ++r) names.append(fp.region(r).name);
            return names;
          },
          "list of str: the footprint's region names, in the order of region's indices")
      .def_property_readonly(
          "sun_alt_rad", [](const C& c) { return c.ctx().cond->sun_moon.sun.alt_rad; },
          "float: the Sun's altitude now, rad")
      .def_property_readonly(
          "moon_alt_rad", [](const C& c) { return c.ctx().cond->sun_moon.moon.alt_rad; },
          "float: the Moon's altitude now, rad")
      .def_property_readonly(
          "moon_illumination", [](const C& c) { return c.ctx().cond->sun_moon.illumination; },
          "float: the Moon's illuminated fraction, 0 (new) to 1 (full)")
      .def_property_readonly(
          "seeing_fwhm500_arcsec", [](const C& c) { return c.ctx().cond->fwhm500_arcsec; },
          "float: seeing FWHM at 500 nm at zenith now, arcsec (the weather model's or the measured one)")
      .def_property_readonly(
          "cloud", [](const C& c) { return c.ctx().cond->cloud; }, "float: cloud cover fraction now, 0 to 1")
      .def_property_readonly(
          "telescope",
          [](const C& c) {
            const auto& t = c.ctx().telescope;
            py::dict d;
            d["alt_rad"] = t.alt_rad;
            d["az_rad"] = t.az_rad;
            d["cumaz_rad"] = t.cumaz_rad;
            d["band"] = t.band >= 0
                            ? py::object(py::str(c.ctx().model->observatory->params().band_names.str(t.band)))
                            : py::none();
            return d;
          },
          "dict: the telescope's state: alt_rad, az_rad, cumaz_rad (cable wrap), band in the beam (or None)");

  m.def(
      "register_basis_function",
      [](const std::string& name, const py::function& fn, bool replace, bool reward) {
        if (name.empty()) throw Error("a basis function needs a name");
        PyObject* f = hold("bf", name, fn);
        scheduler::register_basis_function(
            name,
            [name, f, reward](const scheduler::SchedulerModel&) {
              return std::make_unique<PyBasisFunction>(name, f, reward);
            },
            replace);
      },
      py::arg("name"), py::arg("fn"), py::arg("replace") = false, py::arg("reward") = false,
      "register_basis_function(name, fn, replace=False, reward=False)\n\n"
      "Registers fn as the basis function `name` (a name taken already, a built-in's included, is an error "
      "unless replace=True), usable in "
      "scheduler.basis_functions like a built-in. fn(ctx: DecisionContext) returns one finite number per "
      "evaluated pair (ctx.pairs), as a sequence or numpy array of that length. By default it is a cost: "
      "lower is preferred (the paper's policy takes the argmin of the weighted sum), the opposite of "
      "rubin_scheduler's rewards. With reward=True it is a reward, higher preferred, as rubin_scheduler's "
      "basis functions return, and the scheduler uses its negation as the cost. Its weight is the matching "
      "entry of scheduler.theta (a positive weight either way). It is called once per decision with the GIL "
      "held.");
  m.def(
      "register_constraint",
      [](const std::string& name, const py::function& fn, bool replace) {
        if (name.empty()) throw Error("a constraint needs a name");
        PyObject* f = hold("constraint", name, fn);
        scheduler::register_constraint(
            name,
            [name, f](const scheduler::SchedulerModel&) { return std::make_unique<PyConstraint>(name, f); },
            replace);
      },
      py::arg("name"), py::arg("fn"), py::arg("replace") = false,
      "register_constraint(name, fn, replace=False)\n\n"
      "Registers fn as the feasibility constraint `name` (a name taken already is an error unless "
      "replace=True), usable in scheduler.constraints like a built-in. "
      "fn(ctx: DecisionContext) returns a boolean mask of shape (6, num_cells) (bands u..y by cells, or the "
      "same flattened): False excludes the pair. Called once per decision with the GIL held.");
}

}  // namespace fbsched::python
