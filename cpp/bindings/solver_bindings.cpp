// Bindings of the geometry (patches, flood fill) and the flow solver as _core.Patch{2,3}{f,d},
// _core.flood_fill{2,3}{f,d} and _core.FluidSolver{2,3}{f,d} (constructed from a
// _core.SolverSettings, settings_bindings.cpp). The Python layer (python/greenwater/simulation.py,
// settings.py, geometry.py) validates the case and builds these.
#include <pybind11/stl.h>

#include "greenwater/flood_fill.hpp"
#include "greenwater/geometry.hpp"
#include "greenwater/poisson.hpp"
#include "greenwater/solver/fluid_solver.hpp"
#include "greenwater/waves/wave_field.hpp"
#include "body_bindings.hpp"
#include "numpy_views.hpp"

namespace gw::bindings {

namespace {

template <int Dim, class Real>
std::vector<Vec<Dim, Real>> points_of(const py::array& a, const char* what) {
  py::array_t<Real, py::array::c_style | py::array::forcecast> arr(a);
  if (arr.ndim() != 2 || arr.shape(1) != Dim)
    throw py::value_error(std::string(what) + " must have shape (N, " + std::to_string(Dim) + ")");
  std::vector<Vec<Dim, Real>> out(static_cast<std::size_t>(arr.shape(0)));
  std::memcpy(static_cast<void*>(out.data()), arr.data(), out.size() * sizeof(Vec<Dim, Real>));
  return out;
}

template <int Dim, class Real>
py::array_t<Real> array_of(const std::vector<Vec<Dim, Real>>& v, Index n) {
  py::array_t<Real> a({static_cast<py::ssize_t>(n), static_cast<py::ssize_t>(Dim)});
  std::memcpy(a.mutable_data(), v.data(), static_cast<std::size_t>(n) * sizeof(Vec<Dim, Real>));
  return a;
}

template <class T>
py::array_t<T> array_of(const std::vector<T>& v) {
  return py::array_t<T>(static_cast<py::ssize_t>(v.size()), v.data());
}

/// A body's reference point given from Python as d numbers.
template <int Dim>
Vec<Dim, double> centre_of(const py::object& centre) {
  const auto c = centre.cast<std::vector<double>>();
  if (static_cast<int>(c.size()) != Dim) throw py::value_error("centre must have " + std::to_string(Dim) + " components");
  Vec<Dim, double> c0;
  for (int a = 0; a < Dim; ++a) c0[a] = c[static_cast<std::size_t>(a)];
  return c0;
}

PatchType patch_type(const std::string& t) {
  if (t == "solid") return PatchType::solid;
  if (t == "free_surface") return PatchType::free_surface;
  throw py::value_error("patch type must be 'solid' or 'free_surface', got '" + t + "'");
}

template <int Dim, class Real>
void bind(py::module_& m, const std::string& suffix) {
  using P = Patch<Dim, Real>;
  using V = Vec<Dim, Real>;
  using S = FluidSolver<Dim, Real>;

  py::class_<P>(m, ("Patch" + suffix).c_str())
      .def(py::init([](const std::string& name, const std::string& type, const py::array& vertices,
                       const py::array& primitives) {
             auto v = points_of<Dim, Real>(vertices, "vertices");
             py::array_t<Index, py::array::c_style | py::array::forcecast> pr(primitives);
             if (pr.ndim() != 2 || pr.shape(1) != Dim)
               throw py::value_error("primitives must have shape (M, " + std::to_string(Dim) + ")");
             std::vector<Simplex<Dim>> s(static_cast<std::size_t>(pr.shape(0)));
             for (py::ssize_t k = 0; k < pr.shape(0); ++k)
               for (int a = 0; a < Dim; ++a) s[static_cast<std::size_t>(k)][a] = pr.at(k, a);
             return P(name, patch_type(type), std::move(v), std::move(s));
           }),
           py::arg("name"), py::arg("type"), py::arg("vertices"), py::arg("primitives"))
      .def_property_readonly("name", &P::name)
      .def_property_readonly("type", [](const P& p) { return std::string(to_string(p.type())); })
      .def_property_readonly("size", &P::size)
      .def_property_readonly("closed", &P::closed)
      .def("flip", &P::flip)
      .def("set_transform",
           [](P& p, const py::array& rotation, const py::array& translation) {
             py::array_t<Real, py::array::c_style | py::array::forcecast> r(rotation), t(translation);
             if (r.ndim() != 2 || r.shape(0) != Dim || r.shape(1) != Dim || t.ndim() != 1 || t.shape(0) != Dim)
               throw py::value_error("rotation must be (d, d) and translation (d,)");
             RigidTransform<Dim, Real> tr;
             for (int a = 0; a < Dim; ++a) {
               tr.translation[a] = t.at(a);
               for (int b = 0; b < Dim; ++b) tr.rotation(a, b) = r.at(a, b);
             }
             p.set_transform(tr);
           })
      .def(
          "closest_points",
          [](const P& p, const py::array& x, double max_distance, const std::string& engine) {
            auto q = points_of<Dim, Real>(x, "x");
            const Index n = static_cast<Index>(q.size());
            std::vector<ClosestPoint<Dim, Real>> c(q.size());
            ClosestPointEngine e = engine == "embree" ? ClosestPointEngine::embree
                                   : engine == "portable" ? ClosestPointEngine::portable
                                                          : ClosestPointEngine::automatic;
            {
              py::gil_scoped_release release;
              closest_points(p, Span<const V>{q.data(), n}, Span<ClosestPoint<Dim, Real>>{c.data(), n}, Real(max_distance), e);
            }
            std::vector<V> pt(q.size()), nr(q.size());
            std::vector<Real> dist(q.size()), sd(q.size());
            std::vector<Index> prim(q.size());
            for (std::size_t i = 0; i < q.size(); ++i) {
              pt[i] = c[i].point;
              nr[i] = c[i].normal;
              dist[i] = c[i].distance;
              sd[i] = c[i].signed_distance;
              prim[i] = c[i].primitive;
            }
            return py::make_tuple(array_of<Dim, Real>(pt, n), array_of<Dim, Real>(nr, n), array_of(dist), array_of(sd),
                                  array_of(prim));
          },
          py::arg("x"), py::arg("max_distance") = std::numeric_limits<double>::infinity(),
          py::arg("engine") = "automatic")
      .def("inside", [](const P& p, const py::array& x) {
        auto q = points_of<Dim, Real>(x, "x");
        std::vector<std::uint8_t> r(q.size());
        for (std::size_t i = 0; i < q.size(); ++i) r[i] = inside(p, q[i]);
        return array_of(r);
      });

  m.def(("flood_fill" + suffix).c_str(),
        [](const std::vector<P>& patches, double spacing, const py::array& lo, const py::array& hi,
           const py::array& flood_points) {
          FloodFillSettings<Dim, Real> s;
          s.spacing = Real(spacing);
          const auto l = points_of<Dim, Real>(lo.attr("reshape")(1, Dim), "lo");
          const auto h = points_of<Dim, Real>(hi.attr("reshape")(1, Dim), "hi");
          s.lo = l[0];
          s.hi = h[0];
          s.flood_points = points_of<Dim, Real>(flood_points, "flood_points");
          FloodFillResult<Dim, Real> r;
          {
            py::gil_scoped_release release;
            r = flood_fill<Dim, Real>(Span<const P>{patches.data(), static_cast<Index>(patches.size())}, s);
          }
          return py::make_tuple(array_of<Dim, Real>(r.points, static_cast<Index>(r.points.size())),
                                array_of(r.region_offsets), array_of(r.region_of_flood_point));
        },
        py::arg("patches"), py::arg("spacing"), py::arg("lo"), py::arg("hi"), py::arg("flood_points"));

  py::class_<S>(m, ("FluidSolver" + suffix).c_str())
      .def(py::init([](const SolverSettings& settings, const std::vector<P>& patches, const std::vector<py::tuple>& walls,
                       const py::array& points, const py::array& initial_velocity) {
             std::vector<WallCondition<Dim, Real>> w;
             for (const auto& t : walls) {
               WallCondition<Dim, Real> c;
               c.free_slip = t[0].cast<bool>();
               const auto v = t[1].cast<std::vector<double>>();
               for (int a = 0; a < Dim && a < static_cast<int>(v.size()); ++a) c.surface_velocity[a] = Real(v[a]);
               if (t.size() > 2) c.open = t[2].cast<bool>();
               if (t.size() > 3) c.inlet = t[3].cast<bool>();
               w.push_back(c);
             }
             const auto iv = points_of<Dim, Real>(initial_velocity.attr("reshape")(1, Dim), "initial_velocity");
             return std::make_unique<S>(settings, patches, std::move(w), points_of<Dim, Real>(points, "points"),
                                        iv[0]);
           }),
           py::arg("settings"), py::arg("patches"), py::arg("walls"), py::arg("points"), py::arg("initial_velocity"))
      .def("step",
           [](S& s, double max_dt) {
             StepReport r;
             {
               py::gil_scoped_release release;
               r = s.step(max_dt);
             }
             py::dict d;
             d["time"] = r.time;
             d["dt"] = r.dt;
             d["fluid_points"] = r.fluid_points;
             d["boundary_points"] = r.boundary_points;
             d["free_surface_points"] = r.free_surface_points;
             d["iterations"] = r.iterations;
             d["density_iterations"] = r.density_iterations;
             d["residual"] = r.residual;
             d["solver_status"] = r.solver_status;
             d["singular"] = r.singular;
             d["removed"] = r.removed;
             d["created"] = r.created;
             d["volume"] = r.volume;
             d["kinetic_energy"] = r.kinetic_energy;
             d["max_speed"] = r.max_speed;
             d["max_divergence"] = r.max_divergence;
             d["dt_limit"] = r.dt_limit;
             return d;
           },
           py::arg("max_dt") = std::numeric_limits<double>::infinity())
      .def_property_readonly("settings", [](const S& s) { return s.settings(); },
                             "A copy of the settings in use, the unset ones resolved")
      .def_property_readonly("time", &S::time)
      .def_property_readonly("steps", &S::steps)
      .def_property_readonly("fluid_size", &S::fluid_size)
      .def_property_readonly("total_removed", &S::total_removed)
      .def_property_readonly("total_created", &S::total_created)
      .def(
          "add_inlet",
          [](S& s, Index patch, const py::object& field, const std::vector<double>& origin) {
            if (origin.size() != Dim) throw py::value_error("inlet: origin needs " + std::to_string(Dim) + " components");
            Vec<Dim, double> o;
            for (int a = 0; a < Dim; ++a) o[a] = origin[a];
            std::shared_ptr<const waves::WaveField> f;
            if (!field.is_none()) f = field.cast<std::shared_ptr<waves::WaveField>>();
            return s.add_inlet(patch, std::move(f), o);
          },
          py::arg("patch"), py::arg("field"), py::arg("origin"),
          "Feeds an inlet patch (index; its wall tuple's fourth entry True) from a _core.waves.WaveField (None: "
          "still water) evaluated at x - origin (inlet.hpp, thesis §3.9.2)")
      .def(
          "add_momentum_source",
          [](S& s, const std::string& name, const std::vector<double>& centre, const std::vector<double>& direction,
             double width, double gravity, double ramp, const std::vector<double>& amplitude,
             const std::vector<double>& omega, const std::vector<double>& phase) {
            if (centre.size() != Dim || direction.size() != Dim)
              throw py::value_error("momentum source '" + name + "': centre and direction need " + std::to_string(Dim) +
                                    " components");
            MomentumSource<Dim> m;
            m.name = name;
            for (int a = 0; a < Dim; ++a) m.centre[a] = centre[a], m.direction[a] = direction[a];
            m.width = width;
            m.gravity = gravity;
            m.ramp = ramp;
            m.amplitude = amplitude;
            m.omega = omega;
            m.phase = phase;
            return s.add_momentum_source(std::move(m));
          },
          py::arg("name"), py::arg("centre"), py::arg("direction"), py::arg("width"), py::arg("gravity"),
          py::arg("ramp"), py::arg("amplitude"), py::arg("omega"), py::arg("phase"),
          "Choi & Yoon's internal wavemaker (momentum_source.hpp, appendix I): components D_j, omega_j, eps_j")
      .def("inlet_lanes", [](const S& s, Index k) { return s.inlets().at(static_cast<std::size_t>(k)).lanes.size(); },
           py::arg("inlet"), "The number of lanes an inlet makes points along (inlet.hpp)")
      .def(
          "inlet_ledger",
          [](const S& s, Index k) {
            const auto& in = s.inlets().at(static_cast<std::size_t>(k));
            py::dict d;
            d["created"] = in.created;
            d["removed"] = in.removed;
            d["withheld"] = in.withheld;
            d["flux_points"] = in.flux;
            return d;
          },
          py::arg("inlet"),
          "An inlet's ledger (inlet.hpp): the points it made, the points removed behind it, the lane points "
          "withheld while it was ahead, and the far field's inflow through its submerged lanes so far, in points")
      .def_property_readonly("rest_density", &S::rest_density)
      .def_property_readonly("wall_weight", &S::wall_weight)
      .def(
          "add_body",
          [](S& s, const std::string& name, const std::vector<Index>& patches, const py::object& law,
             const py::object& centre) {
            return s.add_body(name, patches, motion_law_of<Dim>(law, centre_of<Dim>(centre)));
          },
          py::arg("name"), py::arg("patches"), py::arg("law"), py::arg("centre"),
          "Makes solid patches (indices) one rigid body moved by `law` (a PrescribedMotion or a callable t -> dict); "
          "`centre`: its reference point at t = 0 (the callable's default centre)")
      .def(
          "add_free_body",
          [](S& s, const std::string& name, const std::vector<Index>& patches, double mass, const py::object& inertia,
             const py::object& centre, const py::object& velocity, const py::object& angular_velocity,
             const std::vector<bool>& free, double added_mass, bool surface_loads) {
            return s.add_free_body(name, patches, free_body_of<Dim>(mass, inertia, centre, free, added_mass, surface_loads),
                                   centre_of<Dim>(velocity), angular_value<Dim>(angular_velocity, "angular_velocity"));
          },
          py::arg("name"), py::arg("patches"), py::arg("mass"), py::arg("inertia"), py::arg("centre"),
          py::arg("velocity"), py::arg("angular_velocity"), py::arg("free"), py::arg("added_mass") = -1.0, py::arg("surface_loads") = true,
          "Makes solid patches one free rigid body (greenwater/solver/free_body.hpp): mass (kg; kg/m in 2D), inertia "
          "about the centre of gravity (2D: I_zz; 3D: 3 x 3), centre of gravity at t = 0, initial velocity and angular "
          "velocity, `free`: Dim translations then the rotations (False: held at the initial velocity), added_mass "
          "of the coupling (< 0: automatic), surface_loads: moved by the load over its geometry (else over its boundary "
          "points)")
      .def(
          "add_relaxation_zone",
          [](S& s, const std::string& name, const std::vector<double>& lo, const std::vector<double>& hi, int axis,
             int outer_side, const std::string& weighting, double beta, const std::string& target,
             const py::object& field, const std::vector<double>& origin, bool velocity, bool source, double rate,
             Index patch, double width, bool elevation) {
            RelaxationZone<Dim> z;
            z.patch = patch;
            z.width = width;
            z.name = name;
            if (lo.size() != Dim || hi.size() != Dim || origin.size() != Dim)
              throw py::value_error("relaxation zone '" + name + "': min, max and origin need " + std::to_string(Dim) +
                                    " components");
            for (int a = 0; a < Dim; ++a) {
              z.lo[a] = lo[a];
              z.hi[a] = hi[a];
              z.field_origin[a] = origin[a];
            }
            z.axis = axis;
            z.outer_side = outer_side;
            if (weighting == "exponential") z.weighting = RelaxationWeighting::exponential;
            else if (weighting == "spiky") z.weighting = RelaxationWeighting::spiky;
            else if (weighting == "bell") z.weighting = RelaxationWeighting::bell;
            else throw py::value_error("relaxation zone '" + name + "': weighting must be exponential, spiky or bell");
            z.beta = beta;
            if (target == "far_field") z.target = RelaxationTarget::far_field;
            else if (target == "outgoing") z.target = RelaxationTarget::outgoing;
            else throw py::value_error("relaxation zone '" + name + "': target must be far_field or outgoing");
            if (!field.is_none()) z.field = field.cast<std::shared_ptr<waves::WaveField>>();
            z.velocity = velocity;
            z.source = source;
            z.elevation = elevation;
            z.rate = rate;
            return s.add_relaxation_zone(std::move(z));
          },
          py::arg("name"), py::arg("min"), py::arg("max"), py::arg("axis"), py::arg("outer_side"), py::arg("weighting"),
          py::arg("beta"), py::arg("target"), py::arg("field"), py::arg("origin"), py::arg("velocity"), py::arg("source"), py::arg("rate") = 0.0,
          py::arg("patch") = -1, py::arg("width") = 0.0, py::arg("elevation") = false,
          "A relaxation zone (relaxation_zone.hpp, (3.101)): the box min-max whose outer face is at max[axis] "
          "(outer_side +1) or min[axis] (-1), or (patch >= 0, a solid patch's index) the band within width of that "
          "patch inside the box; target far_field (field: a _core.waves.WaveField, None: still water, evaluated at "
          "x - origin) or outgoing; elevation: also relax the free-surface elevation by adding and removing "
          "surface points")
      .def(
          "relaxation_ledger",
          [](const S& s, Index k) {
            const auto& z = s.relaxation_zones().at(static_cast<std::size_t>(k));
            py::dict d;
            d["created"] = z.created;
            d["removed"] = z.removed;
            return d;
          },
          py::arg("zone"), "The points a zone's elevation relaxation made and removed so far")
      .def(
          "set_gravity",
          [](S& s, const py::array& g) { s.set_gravity(points_of<Dim, Real>(g.attr("reshape")(1, Dim), "gravity")[0]); },
          py::arg("gravity"), "The body force per unit mass from the next step on (a tank's own frame: g - a_tank)")
      .def_property_readonly("body_count", &S::body_count)
      .def("body_state", [](const S& s, Index b) { return body_state_dict<Dim>(s.body_state(b)); }, py::arg("body"))
      .def(
          "set_body_law",
          [](S& s, Index b, const py::object& law, const py::object& centre) {
            s.set_body_law(b, motion_law_of<Dim>(law, centre_of<Dim>(centre)));
          },
          py::arg("body"), py::arg("law"), py::arg("centre"))
      .def(
          "settle",
          [](S& s, int steps, const py::array& u) {
            const auto v = points_of<Dim, Real>(u.attr("reshape")(1, Dim), "velocity")[0];
            py::gil_scoped_release free;  // a Python motion law takes the GIL itself
            s.settle(steps, v);
          },
          py::arg("steps"), py::arg("velocity"),
          "Before the first step: settles the initial fill under gravity for `steps` steps, the velocity taken away "
          "after each and the bodies held at rest; then the clock is put back and the fluid gets `velocity`")
      .def("set_fluid_velocity",
           [](S& s, const py::array& u) { s.set_fluid_velocity(points_of<Dim, Real>(u, "velocity")); }, py::arg("velocity"))
      .def("save_state", [](const S& s) { return py::bytes(s.save_state()); },
           "The state the next step reads, as bytes (a checkpoint's solver part)")
      .def("load_state", [](S& s, const py::bytes& b) { s.load_state(std::string(b)); }, py::arg("state"),
           "Continues from bytes of save_state (ValueError for another dimension, precision or format)")
      .def("fluid_volume", &S::fluid_volume)
      .def("kinetic_energy", &S::kinetic_energy)
      .def("state",
           [](const S& s) {
             // copies of the last step's fluid and boundary points (fluid first)
             const auto& c = s.cloud();
             const Index n = c.size();
             py::dict d;
             d["position"] = array_of<Dim, Real>(c.position, n);
             d["velocity"] = array_of<Dim, Real>(c.velocity, n);
             d["acceleration"] = array_of<Dim, Real>(c.acceleration, n);
             d["pressure"] = array_of(c.pressure);
             std::vector<std::uint8_t> k(static_cast<std::size_t>(n));
             for (Index i = 0; i < n; ++i) k[static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(c.kind[i]);
             d["kind"] = array_of(k);
             d["fluid_size"] = s.fluid_size();
             return d;
           })
      .def("sample_pressure",
           [](const S& s, const py::array& at) { return array_of(s.sample_pressure(points_of<Dim, Real>(at, "probes"))); })
      .def("wave_elevation",
           [](const S& s, const py::array& at) { return array_of(s.wave_elevation(points_of<Dim, Real>(at, "wave probes"))); })
      .def("phase_times", [](const S& s) {
        py::dict d;
        for (int p = 0; p < static_cast<int>(Phase::count); ++p) d[phase_name(static_cast<Phase>(p))] = s.phase_times()[p];
        return d;
      });
}

}  // namespace

void bind_solver(py::module_& m) {
  bind<2, float>(m, "2f");
  bind<2, double>(m, "2d");
  bind<3, float>(m, "3f");
  bind<3, double>(m, "3d");
}

}  // namespace gw::bindings
