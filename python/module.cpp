// dfmdem._core: the Python binding of the run driver (pybind11 + numpy).
// Arrays of the engines are returned as read-only numpy views of the C++
// memory (no copies), valid until the next step; python/dfmdem/__init__.py
// is the public face (scenario as a file, a string or a dict).
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cstdint>
#include <string>
#include <vector>

#include "coupling/coupled.hpp"
#include "dem/engine.hpp"
#include "dfmdem/version.hpp"
#include "fluid/dfm.hpp"
#include "scenario/run_scenario.hpp"
#include "scenario/scenario_reader.hpp"
#include "sim/simulation.hpp"

namespace py = pybind11;
using namespace dfmdem;

namespace {

static_assert(sizeof(Vec3) == 3 * sizeof(double), "Vec3 must be three packed doubles for the numpy views");

// A read-only view of n elements (x cols) of T at data, kept alive by owner.
template <typename T>
py::array view(const T* data, std::size_t n, std::size_t cols, py::handle owner) {
  std::vector<py::ssize_t> shape{static_cast<py::ssize_t>(n)}, strides{static_cast<py::ssize_t>(cols * sizeof(T))};
  if (cols > 1) {
    shape.push_back(static_cast<py::ssize_t>(cols));
    strides.push_back(sizeof(T));
  }
  py::array a(py::dtype::of<T>(), shape, strides, data, owner);
  a.attr("setflags")(py::arg("write") = false);
  return a;
}

py::array vec3_view(const std::vector<Vec3>& v, py::handle owner) {
  return view(v.empty() ? nullptr : &v[0].x, v.size(), 3, owner);
}

template <typename T>
py::array scalar_view(const std::vector<T>& v, py::handle owner) {
  return view(v.data(), v.size(), 1, owner);
}

py::dict outcome_dict(const RunOutcome& o) {
  py::dict d;
  d["sim_time"] = o.sim_time;
  d["wall_time"] = o.wall_time;
  d["steps"] = o.steps;
  d["eroded_mass"] = o.eroded_mass;
  d["m_e_fines"] = o.m_e_fines;
  d["m_e_total"] = o.m_e_total;
  d["eroded"] = o.eroded;
  d["coarse_escaped"] = o.coarse_escaped;
  return d;
}

}  // namespace

PYBIND11_MODULE(_core, m) {
  m.doc() = "dfmdem: coupled DEM-DFM simulation of suffusion (C++ core)";
  m.attr("__version__") = kVersion;
  py::register_exception<ScenarioError>(m, "ScenarioError", PyExc_ValueError);
  m.def("default_scenario", [] { return std::string(default_scenario_toml()); },
        "The embedded default scenario (TOML text).");
  m.def("apply_overrides", &apply_overrides, py::arg("text"), py::arg("name"), py::arg("overrides"),
        "The scenario text with `--set key=value` overrides applied.");

  py::class_<Simulation>(m, "Simulation")
      .def(py::init([](const std::string& text, const std::string& source, const std::string& out_dir,
                       const std::string& plot_script, bool overwrite) {
             RunOptions opt;
             opt.plot_script = plot_script;
             opt.overwrite = overwrite;
             py::gil_scoped_release release;
             return std::make_unique<Simulation>(text, source, out_dir, opt);
           }),
           py::arg("text"), py::arg("source"), py::arg("out_dir"), py::arg("plot_script") = "",
           py::arg("overwrite") = false)
      .def("step", [](Simulation& s, std::uint64_t n) { py::gil_scoped_release r; s.step(n); }, py::arg("n") = 1)
      .def("run_until", [](Simulation& s, double t) { py::gil_scoped_release r; s.run_until(t); }, py::arg("t"))
      .def("run", [](Simulation& s) { py::gil_scoped_release r; s.run(); })
      .def("finish", [](Simulation& s) { return outcome_dict(s.finish()); })
      .def_property_readonly("finished", &Simulation::finished)
      .def_property_readonly("kind", &Simulation::kind)
      .def_property_readonly("time", &Simulation::time)
      .def_property_readonly("steps", &Simulation::steps)
      .def_property_readonly("steps_total", &Simulation::steps_total)
      .def_property_readonly("out_dir", &Simulation::out_dir)
      .def_property("gradient", &Simulation::gradient, &Simulation::set_gradient)
      .def_property_readonly("positions",
                             [](py::object self) { return vec3_view(self.cast<Simulation&>().engine().particles.x, self); })
      .def_property_readonly("velocities",
                             [](py::object self) { return vec3_view(self.cast<Simulation&>().engine().particles.v, self); })
      .def_property_readonly("radii",
                             [](py::object self) { return scalar_view(self.cast<Simulation&>().engine().particles.r, self); })
      .def_property_readonly("ids",
                             [](py::object self) { return scalar_view(self.cast<Simulation&>().engine().particles.id, self); })
      .def_property_readonly("kinds",
                             [](py::object self) {
                               const auto& k = self.cast<Simulation&>().engine().particles.kind;
                               return view(reinterpret_cast<const std::uint8_t*>(k.data()), k.size(), 1, self);
                             })
      .def("fluid_cells",
           [](py::object self) {
             const auto& s = self.cast<Simulation&>();
             const fluid::DfmFluid& f = s.model().fluid();
             py::dict d;
             d["centroid"] = vec3_view(f.cells().centroid, self);
             d["pressure"] = scalar_view(f.pressure(), self);
             d["porosity"] = scalar_view(f.medium().porosity, self);
             d["permeability"] = scalar_view(f.medium().permeability, self);
             d["velocity"] = vec3_view(s.model().cell_velocities().interstitial, self);
             d["darcy_velocity"] = vec3_view(s.model().cell_velocities().darcy, self);
             return d;
           },
           "The fluid cells as read-only views: centroid [m], pressure [Pa] (excess over hydrostatic), porosity, "
           "permeability [m^2], velocity and darcy_velocity [m/s].")
      .def("contacts",
           [](const Simulation& s) {
             std::vector<std::int64_t> i, j;
             std::vector<double> fn, delta, n, ft;
             s.engine().for_each_contact([&](const ContactView& c) {
               i.push_back(s.engine().particles.id[c.i]);
               j.push_back(c.j >= 0 ? s.engine().particles.id[static_cast<std::size_t>(c.j)] : c.j);
               fn.push_back(c.fn);
               delta.push_back(c.delta);
               n.insert(n.end(), {c.n.x, c.n.y, c.n.z});
               ft.insert(ft.end(), {c.ft.x, c.ft.y, c.ft.z});
             });
             py::dict d;
             const auto k = static_cast<py::ssize_t>(i.size());
             d["id_i"] = py::array_t<std::int64_t>(k, i.data());
             d["id_j"] = py::array_t<std::int64_t>(k, j.data());
             d["normal_force"] = py::array_t<double>(k, fn.data());
             d["overlap"] = py::array_t<double>(k, delta.data());
             d["normal"] = py::array_t<double>({k, py::ssize_t{3}}, n.data());
             d["tangential_force"] = py::array_t<double>({k, py::ssize_t{3}}, ft.data());
             return d;
           },
           "The touching contacts (copies): particle ids (id_j < 0: wall -1 - index), normal force [N], overlap "
           "[m], unit normal from i to j, tangential force on j [N].")
      .def("eroded",
           [](const Simulation& s) {
             const auto& e = s.eroded();
             const auto n = static_cast<py::ssize_t>(e.size());
             py::array_t<std::int64_t> id(n);
             py::array_t<double> time(n), diameter(n), mass(n), x0({n, py::ssize_t{3}});
             py::array_t<std::uint8_t> kind(n);
             for (py::ssize_t k = 0; k < n; ++k) {
               const ErodedRecord& r = e[static_cast<std::size_t>(k)];
               id.mutable_at(k) = r.id;
               time.mutable_at(k) = r.time;
               diameter.mutable_at(k) = r.diameter;
               mass.mutable_at(k) = r.mass;
               x0.mutable_at(k, 0) = r.x0.x;
               x0.mutable_at(k, 1) = r.x0.y;
               x0.mutable_at(k, 2) = r.x0.z;
               kind.mutable_at(k) = static_cast<std::uint8_t>(r.kind);
             }
             py::dict d;
             d["id"] = id;
             d["time"] = time;
             d["diameter"] = diameter;
             d["mass"] = mass;
             d["x0"] = x0;
             d["kind"] = kind;
             return d;
           },
           "The particles that left so far (eroded.csv's rows, copies): id, time [s], diameter [m], mass [kg], "
           "initial position x0 [m], kind (0 coarse, 1 fine, 2 boundary).")
      .def("monitors",
           [](const Simulation& s) {
             const auto& names = s.monitor_names();
             const auto& rows = s.monitor_rows();
             py::dict d;
             for (std::size_t c = 0; c < names.size(); ++c) {
               py::array_t<double> a(static_cast<py::ssize_t>(rows.size()));
               auto w = a.mutable_unchecked<1>();
               for (std::size_t r = 0; r < rows.size(); ++r) w(static_cast<py::ssize_t>(r)) = rows[r][c];
               d[py::str(names[c])] = a;
             }
             return d;
           },
           "The monitor rows so far (timeseries.csv's columns) as a dict of arrays.");
}
