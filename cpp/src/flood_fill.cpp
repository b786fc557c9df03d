// Flood fill of the initial fluid on a cell-centred lattice (thesis §4.2.1); see flood_fill.hpp.
//
// The geometric tests, which cost the time, are made for every lattice node in parallel first
// (clearance from solid patches, and whether each lattice edge is open); the breadth-first
// search then walks these flags serially, so the result does not depend on the thread count.
// The lattice has one layer of ghost nodes around the box: a fill that enters one has left the
// box.
#include "greenwater/flood_fill.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "greenwater/parallel.hpp"

namespace gw {

namespace {

template <int Dim, class Real>
std::string format(const Vec<Dim, Real>& x) {
  std::ostringstream s;
  s << '(';
  for (int k = 0; k < Dim; ++k) s << (k ? ", " : "") << double(x[k]);
  s << ')';
  return s.str();
}

std::invalid_argument fill_error(const std::string& what) { return std::invalid_argument("flood_fill: " + what); }

// Node flags.
constexpr std::uint8_t clear_bit = 1;     // farther than the clearance from every solid patch
constexpr std::uint8_t interior_bit = 2;  // inside the box (not a ghost node)
constexpr std::uint8_t open_bit(int a) { return static_cast<std::uint8_t>(4 << a); }  // edge to node + e_a is open

}  // namespace

namespace detail {

/// The lattice with a ghost layer: k_a in [-1, n_a], stored at k_a + 1, x fastest.
template <int Dim, class Real>
struct Lattice {
  Vec<Dim, Real> lo;
  double spacing;
  std::array<Index, Dim> n;       // interior nodes per axis
  std::array<Index, Dim> stride;  // of the ghosted array
  Index total = 1;

  std::array<Index, Dim> coords(Index g) const {
    std::array<Index, Dim> k;
    for (int a = 0; a < Dim; ++a) {
      k[a] = g % (n[a] + 2) - 1;
      g /= n[a] + 2;
    }
    return k;
  }
  Index index(const std::array<Index, Dim>& k) const {
    Index g = 0;
    for (int a = 0; a < Dim; ++a) g += (k[a] + 1) * stride[a];
    return g;
  }
  bool interior(const std::array<Index, Dim>& k) const {
    for (int a = 0; a < Dim; ++a)
      if (k[a] < 0 || k[a] >= n[a]) return false;
    return true;
  }
  Vec<Dim, Real> position(const std::array<Index, Dim>& k) const {
    Vec<Dim, Real> x;
    for (int a = 0; a < Dim; ++a) x[a] = static_cast<Real>(double(lo[a]) + (double(k[a]) + 0.5) * spacing);
    return x;
  }
};

}  // namespace detail

template <int Dim, class Real>
FloodFillResult<Dim, Real> flood_fill(Span<const Patch<Dim, Real>> patches, const FloodFillSettings<Dim, Real>& s) {
  // ---- input -----------------------------------------------------------------------------------
  const double delta = double(s.spacing);
  if (!(delta > 0) || !std::isfinite(delta)) throw fill_error("spacing must be positive and finite");
  if (!s.lo.allFinite() || !s.hi.allFinite()) throw fill_error("the bounding box must be finite");
  if (s.flood_points.empty()) throw fill_error("no flood points: give at least one location inside the fluid");
  detail::Lattice<Dim, Real> lat{s.lo, delta, {}, {}, 1};
  std::int64_t total = 1;
  for (int a = 0; a < Dim; ++a) {
    const double cells = (double(s.hi[a]) - double(s.lo[a])) / delta;
    if (!(cells >= 1.0 - 1e-6))
      throw fill_error("the bounding box " + format<Dim, Real>(s.lo) + " - " + format<Dim, Real>(s.hi) +
                       " is thinner than one spacing along axis " + std::to_string(a));
    if (cells > 1e9) throw fill_error("the lattice is too large: increase the spacing or shrink the bounding box");
    lat.n[a] = static_cast<Index>(std::floor(cells + 1e-6));
    lat.stride[a] = static_cast<Index>(total);
    total *= lat.n[a] + 2;
  }
  if (total > std::numeric_limits<Index>::max())
    throw fill_error("the lattice would have " + std::to_string(total) +
                     " nodes: increase the spacing or shrink the bounding box");
  lat.total = static_cast<Index>(total);

  std::vector<PatchView<Dim, Real>> all, solid;
  for (Index p = 0; p < patches.size; ++p) {
    all.push_back(patches[p].view());
    if (patches[p].type() == PatchType::solid) solid.push_back(patches[p].view());
  }
  const Real clearance = static_cast<Real>(flood_fill_clearance * delta);
  const auto crosses = [&](const Vec<Dim, Real>& a, const Vec<Dim, Real>& b) {
    for (const PatchView<Dim, Real>& v : all)
      if (segment_crosses(v, a, b)) return true;
    return false;
  };

  // ---- flags of every node (parallel) ------------------------------------------------------------
  std::vector<std::uint8_t> flags(static_cast<std::size_t>(lat.total), 0);
  parallel_for_dynamic(backend::OpenMP{}, lat.total, [&](Index g) {
    const std::array<Index, Dim> k = lat.coords(g);
    const Vec<Dim, Real> x = lat.position(k);
    const bool in = lat.interior(k);
    std::uint8_t f = in ? interior_bit : 0;
    bool clear = true;
    for (const PatchView<Dim, Real>& v : solid)
      if (closest_point(v, x, clearance).found()) {
        clear = false;
        break;
      }
    if (clear) f |= clear_bit;
    for (int a = 0; a < Dim; ++a) {
      if (k[a] >= lat.n[a]) continue;
      std::array<Index, Dim> k1 = k;
      ++k1[a];
      if (!in && !lat.interior(k1)) continue;  // ghost-to-ghost edges are never walked
      if (!crosses(x, lat.position(k1))) f |= open_bit(a);
    }
    flags[static_cast<std::size_t>(g)] = f;
  });

  // ---- breadth-first search from each flood point (serial) --------------------------------------------
  FloodFillResult<Dim, Real> out;
  out.lattice_dims = lat.n;
  for (int a = 0; a < Dim; ++a) out.lattice_origin[a] = static_cast<Real>(double(s.lo[a]) + 0.5 * delta);
  std::vector<Index> region(static_cast<std::size_t>(lat.total), -1);
  std::vector<Index> queue;
  Index regions = 0;
  for (std::size_t fp = 0; fp < s.flood_points.size(); ++fp) {
    const Vec<Dim, Real>& xf = s.flood_points[fp];
    const std::string which = "flood point " + std::to_string(fp) + " at " + format<Dim, Real>(xf);
    for (int a = 0; a < Dim; ++a)
      if (!(xf[a] >= s.lo[a] && xf[a] <= s.hi[a]))
        throw fill_error(which + " lies outside the bounding box " + format<Dim, Real>(s.lo) + " - " +
                         format<Dim, Real>(s.hi) + ": move it inside, or enlarge the box");

    // Start at the nearest corner of the flood point's lattice cell that keeps the clearance
    // and is not behind a patch (ties: lower node index).
    std::array<Index, Dim> base;
    for (int a = 0; a < Dim; ++a)
      base[a] = static_cast<Index>(std::floor((double(xf[a]) - double(s.lo[a])) / delta - 0.5));
    Index start = -1;
    double start_d2 = std::numeric_limits<double>::infinity();
    for (int c = 0; c < (1 << Dim); ++c) {
      std::array<Index, Dim> k = base;
      for (int a = 0; a < Dim; ++a) k[a] += (c >> a) & 1;
      if (!lat.interior(k)) continue;
      const Index g = lat.index(k);
      if (!(flags[static_cast<std::size_t>(g)] & clear_bit)) continue;
      const Vec<Dim, Real> x = lat.position(k);
      const double d2 = (x - xf).template cast<double>().squaredNorm();
      if (d2 > start_d2 || (d2 == start_d2 && g > start)) continue;
      if (crosses(xf, x)) continue;
      start = g, start_d2 = d2;
    }
    if (start < 0)
      throw fill_error(which + " has no lattice node to start from: the corners of its lattice cell are within " +
                       "half a spacing of a solid patch or behind a patch; move it further into the fluid");
    if (region[static_cast<std::size_t>(start)] >= 0) {  // a region filled before
      out.region_of_flood_point.push_back(region[static_cast<std::size_t>(start)]);
      continue;
    }
    const Index r = regions++;
    out.region_of_flood_point.push_back(r);
    region[static_cast<std::size_t>(start)] = r;
    queue.assign(1, start);
    for (std::size_t head = 0; head < queue.size(); ++head) {
      const Index u = queue[head];
      for (int a = 0; a < Dim; ++a)
        for (int dir = -1; dir <= 1; dir += 2) {
          const Index v = u + dir * lat.stride[a];
          const std::uint8_t edge = flags[static_cast<std::size_t>(dir > 0 ? u : v)];
          if (!(edge & open_bit(a))) continue;                          // (a) a patch is in the way
          if (!(flags[static_cast<std::size_t>(v)] & clear_bit)) continue;  // (b) too close to a wall
          if (!(flags[static_cast<std::size_t>(v)] & interior_bit))
            throw fill_error(which + " is not in a closed region: its fill reaches the bounding box " +
                             format<Dim, Real>(s.lo) + " - " + format<Dim, Real>(s.hi) + " next to " +
                             format<Dim, Real>(lat.position(lat.coords(u))) +
                             ". Close the region with solid or free-surface patches, move the flood point into a "
                             "closed region, or enlarge the bounding box if it cuts through the region");
          if (region[static_cast<std::size_t>(v)] < 0) {
            region[static_cast<std::size_t>(v)] = r;
            queue.push_back(v);
          }
        }
    }
  }

  // ---- output: region after region, lattice order -------------------------------------------------
  out.region_offsets.assign(static_cast<std::size_t>(regions) + 1, 0);
  for (Index g = 0; g < lat.total; ++g)
    if (region[static_cast<std::size_t>(g)] >= 0) ++out.region_offsets[region[static_cast<std::size_t>(g)] + 1];
  for (Index r = 0; r < regions; ++r) out.region_offsets[r + 1] += out.region_offsets[r];
  out.points.resize(static_cast<std::size_t>(out.region_offsets[regions]));
  std::vector<Index> fill(out.region_offsets.begin(), out.region_offsets.end() - 1);
  for (Index g = 0; g < lat.total; ++g) {
    const Index r = region[static_cast<std::size_t>(g)];
    if (r >= 0) out.points[static_cast<std::size_t>(fill[r]++)] = lat.position(lat.coords(g));
  }
  return out;
}

#define GW_INSTANTIATE(D, R) \
  template FloodFillResult<D, R> flood_fill<D, R>(Span<const Patch<D, R>>, const FloodFillSettings<D, R>&);
#include "greenwater/instantiations.inc"
#undef GW_INSTANTIATE

}  // namespace gw
