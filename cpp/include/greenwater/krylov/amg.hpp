// Aggregation algebraic multigrid as a preconditioner for the Krylov solvers (one
// V-cycle per application). The pressure equation's rows change every step (the points move), so
// the hierarchy is rebuilt every step from the assembled matrix; Jacobi needs O(1/Delta)
// iterations, a V-cycle a number nearly independent of the resolution.
//
// Set-up: strength of connection |a_ij| >= theta max_k |a_ik|; greedy aggregation (a root
// and its strong neighbours, then the rest joined to a neighbouring aggregate); tentative
// prolongator P0 = 1 on each aggregate, used as it is (plain aggregation, the default, with an
// over-corrected coarse correction) or smoothed, P = (I - w D^-1 A) P0 with w = 4 / (3 rho(D^-1 A))
// (Vanek, Mandel & Brezina 1996; rho bounded by Gershgorin); restriction R = P^T; Galerkin coarse
// matrix R A P; dense LU on the coarsest level. Cycle: V(1, 1) with damped Jacobi (parallel,
// deterministic).
// Backend: the cycle's vector kernels and matrix products run on B; the set-up (aggregation,
// the Galerkin products with their per-thread scratch and sorted rows, the LU) is host work,
// done once per step on the OpenMP backend.
// Written for the non-symmetric rows of §3.6 (Dirichlet identity rows, two-point Neumann rows):
// nothing here assumes symmetry, only non-zero diagonals.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include <Eigen/Dense>

#include "greenwater/parallel.hpp"
#include "greenwater/sparse_matrix.hpp"

namespace gw::krylov {

struct AmgOptions {
  double strength = 0.25;        // theta
  Index coarsest = 600;          // rows at which the hierarchy stops (dense LU there)
  int max_levels = 16;
  double smoother_weight = 2.0 / 3.0;  // damped Jacobi
  int smoothing_steps = 1;       // pre- and post-
  // Plain aggregation (P = P0) by default: on the pressure equation of the 2D dam break at 80k
  // points smoothed aggregation needs 6 iterations but 335 ms of set-up a step, plain aggregation
  // 20 iterations and 45 ms; its coarse correction is too small (a piecewise-constant P) and is
  // scaled by over_correction: 1.5 gives 16 iterations (2: 18). Measured on 2 threads.
  bool smoothed_prolongation = false;
  double over_correction = 1.5;
};

namespace amg_detail {

/// C = A B, rows in parallel (symbolic pass, then numeric), each row's columns sorted:
/// deterministic whatever the thread count.
template <class Real, class B>
CsrMatrix<Real, B> multiply(const CsrMatrix<Real, B>& a, const CsrMatrix<Real, B>& b, Index b_cols) {
  struct Scratch {  // per thread: a marker stamped with a counter that never repeats
    std::vector<std::int64_t> mark;
    std::vector<Real> acc;
    std::vector<Index> cols;
    std::int64_t stamp = 0;
    void fit(Index n) {
      if (static_cast<Index>(mark.size()) < n) {
        mark.assign(static_cast<std::size_t>(n), -1);
        acc.assign(static_cast<std::size_t>(n), Real(0));
      }
    }
  };
  auto row = [&](Index i, Scratch& s) {  // gathers row i of A B into s.cols / s.acc
    s.fit(b_cols);
    const std::int64_t st = ++s.stamp;
    s.cols.clear();
    for (Index k = a.offsets[i]; k < a.offsets[i + 1]; ++k) {
      const Index j = a.columns[k];
      const Real v = a.values[k];
      for (Index m = b.offsets[j]; m < b.offsets[j + 1]; ++m) {
        const Index col = b.columns[m];
        if (s.mark[col] != st) {
          s.mark[col] = st;
          s.acc[col] = Real(0);
          s.cols.push_back(col);
        }
        s.acc[col] += v * b.values[m];
      }
    }
  };
  // one numeric pass into rows sized by an upper bound (the sum of the B rows met), then compacted
  const Index n = a.rows;
  std::vector<Index> bound(static_cast<std::size_t>(n) + 1, 0), count(static_cast<std::size_t>(n), 0);
  Index* bp = bound.data();
  {
    const Index* ao = a.offsets.data();
    const Index* ac = a.columns.data();
    const Index* bo = b.offsets.data();
    parallel_for(backend::OpenMP{}, n, [=](Index i) {
      Index s = 0;
      for (Index k = ao[i]; k < ao[i + 1]; ++k) s += bo[ac[k] + 1] - bo[ac[k]];
      bp[i + 1] = s;
    });
  }
  for (Index i = 0; i < n; ++i) bp[i + 1] += bp[i];
  std::vector<Index> tc(static_cast<std::size_t>(bp[n]));
  std::vector<Real> tv(static_cast<std::size_t>(bp[n]));
  Index* tcp = tc.data();
  Real* tvp = tv.data();
  Index* cnt = count.data();
  parallel_for(backend::OpenMP{}, n, [&](Index i) {
    thread_local Scratch s;
    row(i, s);
    std::sort(s.cols.begin(), s.cols.end());
    Index k = bp[i];
    for (Index col : s.cols) {
      tcp[k] = col;
      tvp[k++] = s.acc[col];
    }
    cnt[i] = static_cast<Index>(s.cols.size());
  });
  CsrMatrix<Real, B> c;
  c.rows = n;
  c.offsets.assign(static_cast<std::size_t>(n) + 1, 0);
  Index* off = c.offsets.data();
  for (Index i = 0; i < n; ++i) off[i + 1] = off[i] + cnt[i];
  c.columns.resize(static_cast<std::size_t>(off[n]));
  c.values.resize(static_cast<std::size_t>(off[n]));
  Index* cc = c.columns.data();
  Real* cv = c.values.data();
  parallel_for(backend::OpenMP{}, n, [=](Index i) {
    std::copy(tcp + bp[i], tcp + bp[i] + cnt[i], cc + off[i]);
    std::copy(tvp + bp[i], tvp + bp[i] + cnt[i], cv + off[i]);
  });
  return c;
}

/// R0 A P0 for the tentative prolongator P0 (one 1 per row, in the column agg[i]; no entry for
/// rows outside every aggregate, agg[i] < 0) and R0 = P0^T (row I: the members of aggregate I in
/// increasing order): row I of the coarse matrix sums the rows of A of I's members by the
/// aggregates of their columns. The same sums in the same order as
/// multiply(r0, multiply(a, p0)) (each member row's entries by aggregate, in the row's order, then
/// the members in turn), so bitwise the same matrix, without forming A P0 and sorting its rows.
template <class Real, class B>
CsrMatrix<Real, B> galerkin_plain(const CsrMatrix<Real, B>& a, const CsrMatrix<Real, B>& r0, const std::vector<Index>& agg,
                                  Index count) {
  struct Scratch {
    std::vector<std::int64_t> mark_row, mark_total;
    std::vector<Real> row, total;
    std::vector<Index> row_cols, total_cols;
    std::int64_t stamp = 0;
    void fit(Index n) {
      if (static_cast<Index>(mark_row.size()) < n) {
        mark_row.assign(static_cast<std::size_t>(n), -1);
        mark_total.assign(static_cast<std::size_t>(n), -1);
        row.assign(static_cast<std::size_t>(n), Real(0));
        total.assign(static_cast<std::size_t>(n), Real(0));
      }
    }
  };
  std::vector<std::vector<Index>> cols(static_cast<std::size_t>(count));
  std::vector<std::vector<Real>> vals(static_cast<std::size_t>(count));
  parallel_for_dynamic(backend::OpenMP{}, count, [&](Index I) {
    thread_local Scratch s;
    s.fit(count);
    const std::int64_t coarse_stamp = ++s.stamp;
    s.total_cols.clear();
    for (Index m = r0.offsets[I]; m < r0.offsets[I + 1]; ++m) {
      const Index i = r0.columns[m];
      const std::int64_t row_stamp = ++s.stamp;
      s.row_cols.clear();
      for (Index k = a.offsets[i]; k < a.offsets[i + 1]; ++k) {  // (A P0)_i
        const Index J = agg[static_cast<std::size_t>(a.columns[k])];
        if (J < 0) continue;
        if (s.mark_row[J] != row_stamp) {
          s.mark_row[J] = row_stamp;
          s.row[J] = Real(0);
          s.row_cols.push_back(J);
        }
        s.row[J] += a.values[k];
      }
      for (Index J : s.row_cols) {  // += r0_Ii (A P0)_iJ, r0_Ii = 1
        if (s.mark_total[J] != coarse_stamp) {
          s.mark_total[J] = coarse_stamp;
          s.total[J] = Real(0);
          s.total_cols.push_back(J);
        }
        s.total[J] += s.row[J];
      }
    }
    std::sort(s.total_cols.begin(), s.total_cols.end());
    auto& c = cols[static_cast<std::size_t>(I)];
    auto& v = vals[static_cast<std::size_t>(I)];
    c.assign(s.total_cols.begin(), s.total_cols.end());
    v.resize(c.size());
    for (std::size_t e = 0; e < c.size(); ++e) v[e] = s.total[c[e]];
  });
  CsrMatrix<Real, B> out;
  out.rows = count;
  out.offsets.assign(static_cast<std::size_t>(count) + 1, 0);
  for (Index I = 0; I < count; ++I) out.offsets[I + 1] = out.offsets[I] + static_cast<Index>(cols[static_cast<std::size_t>(I)].size());
  out.columns.resize(static_cast<std::size_t>(out.offsets[count]));
  out.values.resize(static_cast<std::size_t>(out.offsets[count]));
  parallel_for(backend::OpenMP{}, count, [&](Index I) {
    std::copy(cols[static_cast<std::size_t>(I)].begin(), cols[static_cast<std::size_t>(I)].end(), out.columns.begin() + out.offsets[I]);
    std::copy(vals[static_cast<std::size_t>(I)].begin(), vals[static_cast<std::size_t>(I)].end(), out.values.begin() + out.offsets[I]);
  });
  return out;
}

template <class Real, class B>
CsrMatrix<Real, B> transpose(const CsrMatrix<Real, B>& a, Index cols) {
  CsrMatrix<Real, B> t;
  t.rows = cols;
  t.offsets.assign(static_cast<std::size_t>(cols) + 1, 0);
  for (Index c : a.columns) ++t.offsets[c + 1];
  for (Index i = 0; i < cols; ++i) t.offsets[i + 1] += t.offsets[i];
  t.columns.resize(a.columns.size());
  t.values.resize(a.values.size());
  std::vector<Index> next(t.offsets.begin(), t.offsets.end() - 1);
  for (Index i = 0; i < a.rows; ++i)
    for (Index k = a.offsets[i]; k < a.offsets[i + 1]; ++k) {
      const Index p = next[a.columns[k]]++;
      t.columns[p] = i;
      t.values[p] = a.values[k];
    }
  return t;
}

// The cycle's per-row kernels (functors: nvcc's device lambdas cannot live in private members).
/// x = w D^-1 b: the first damped-Jacobi sweep from x = 0.
template <class Real>
struct JacobiStart {
  Real w;
  const Real* inv;
  const Real* b;
  Real* x;
  GW_HOST_DEVICE void operator()(Index i) const { x[i] = w * inv[i] * b[i]; }
};
/// x += w D^-1 (b - A x), with A x in ax.
template <class Real>
struct JacobiSweep {
  Real w;
  const Real* inv;
  const Real* b;
  const Real* ax;
  Real* x;
  GW_HOST_DEVICE void operator()(Index i) const { x[i] += w * inv[i] * (b[i] - ax[i]); }
};
/// r = b - r (r holding A x).
template <class Real>
struct ResidualInPlace {
  const Real* b;
  Real* r;
  GW_HOST_DEVICE void operator()(Index i) const { r[i] = b[i] - r[i]; }
};
/// x += c y.
template <class Real>
struct AddScaled {
  Real c;
  const Real* y;
  Real* x;
  GW_HOST_DEVICE void operator()(Index i) const { x[i] += c * y[i]; }
};

}  // namespace amg_detail

template <class Real, class B = backend::OpenMP>
class AmgPreconditioner {
  using Matrix = CsrMatrix<Real, B>;

 public:
  using backend_type = B;
  explicit AmgPreconditioner(Matrix a, AmgOptions o = {}) : options_(o) {
    levels_.emplace_back();
    levels_.back().a = std::move(a);
    // stop at the coarsest size, or where the Galerkin matrices fill in (a quarter dense): there
    // aggregation stalls and the products cost more than the LU
    auto filled = [](const Matrix& m) { return double(m.values.size()) > 0.25 * double(m.rows) * double(m.rows); };
    while (static_cast<int>(levels_.size()) < o.max_levels && levels_.back().a.rows > o.coarsest && !filled(levels_.back().a)) {
      if (!coarsen()) break;
    }
    for (Level& l : levels_) prepare(l);
    const Matrix& c = levels_.back().a;
    // aggregation that stalls above the coarsest size leaves a level too big for a dense LU:
    // there the coarse solve is Jacobi sweeps
    direct_ = c.rows <= 4 * o.coarsest;
    if (!direct_) return;
    Eigen::MatrixXd dense = Eigen::MatrixXd::Zero(c.rows, c.rows);
    for (Index i = 0; i < c.rows; ++i)
      for (Index k = c.offsets[i]; k < c.offsets[i + 1]; ++k) dense(i, c.columns[k]) += double(c.values[k]);
    coarse_lu_.compute(dense);
  }

  Index size() const { return levels_.front().a.rows; }
  int levels() const { return static_cast<int>(levels_.size()); }
  Index coarsest_rows() const { return levels_.back().a.rows; }
  /// sum of the non-zeros of every level's matrix over the finest's
  double operator_complexity() const {
    double s = 0;
    for (const Level& l : levels_) s += double(l.a.values.size());
    return s / double(levels_.front().a.values.size());
  }

  /// z = M^-1 r: one V-cycle from z = 0.
  void apply(const Real* r, Real* z) const { cycle(0, r, z); }

 private:
  struct Level {
    Matrix a, p, r;  // p: this level to the next coarser one's prolongation (empty on the coarsest)
    std::vector<Real> inv_diag;
    mutable std::vector<Real> res, bc, xc;
  };

  void prepare(Level& l) {
    const Index n = l.a.rows;
    l.inv_diag.assign(static_cast<std::size_t>(n), Real(0));
    l.a.diagonal(l.inv_diag.data());
    for (Real& d : l.inv_diag) d = d != Real(0) ? Real(1) / d : Real(0);
    l.res.assign(static_cast<std::size_t>(n), Real(0));
  }

  /// Builds the next level from the last; false if aggregation no longer reduces the size.
  bool coarsen() {
    Level& f = levels_.back();
    const Matrix& a = f.a;
    const Index n = a.rows;
    // per row: the diagonal; isolated (no off-diagonal: a Dirichlet row joins no aggregate, the
    // smoother alone solves it); the largest off-diagonal |a_ik| for the strength test
    // |a_ij| >= theta max_k |a_ik| (relative to the row, not to the diagonal: a 3D stencil of ~60
    // neighbours has every |a_ij| below 0.02 |a_ii|)
    std::vector<double> diag(static_cast<std::size_t>(n), 0.0), row_max(static_cast<std::size_t>(n), 0.0);
    std::vector<std::uint8_t> isolated(static_cast<std::size_t>(n), 1);
    {
      double* dg = diag.data();
      double* rm = row_max.data();
      std::uint8_t* iso = isolated.data();
      const Index* ao = a.offsets.data();
      const Index* ac = a.columns.data();
      const Real* av = a.values.data();
      parallel_for(backend::OpenMP{}, n, [=](Index i) {
        for (Index k = ao[i]; k < ao[i + 1]; ++k) {
          if (ac[k] == i) {
            dg[i] += double(av[k]);
          } else {
            rm[i] = std::max(rm[i], std::abs(double(av[k])));
            if (av[k] != Real(0)) iso[i] = 0;
          }
        }
      });
    }
    // the strength of every entry, once (the greedy passes below read it several times)
    std::vector<std::uint8_t> is_strong(a.values.size(), 0);
    {
      std::uint8_t* st = is_strong.data();
      const std::uint8_t* iso = isolated.data();
      const double* rm = row_max.data();
      const Index* ao = a.offsets.data();
      const Index* ac = a.columns.data();
      const Real* av = a.values.data();
      const double theta = options_.strength;
      parallel_for(backend::OpenMP{}, n, [=](Index i) {
        for (Index k = ao[i]; k < ao[i + 1]; ++k) {
          const Index j = ac[k];
          st[k] = j != i && !iso[j] && std::abs(double(av[k])) >= theta * rm[i];
        }
      });
    }
    auto strong = [&](Index, Index k) { return is_strong[static_cast<std::size_t>(k)] != 0; };
    // greedy aggregation
    std::vector<Index> agg(static_cast<std::size_t>(n), -1);
    Index count = 0;
    for (Index i = 0; i < n; ++i) {  // pass 1: roots whose strong neighbours are all free
      if (agg[i] >= 0 || isolated[i]) continue;
      bool free = true, any = false;
      for (Index k = a.offsets[i]; k < a.offsets[i + 1] && free; ++k)
        if (strong(i, k)) {
          any = true;
          free = agg[a.columns[k]] < 0;
        }
      if (!free || !any) continue;
      agg[i] = count;
      for (Index k = a.offsets[i]; k < a.offsets[i + 1]; ++k)
        if (strong(i, k)) agg[a.columns[k]] = count;
      ++count;
    }
    std::vector<Index> first(agg);
    for (Index i = 0; i < n; ++i) {  // pass 2: join the aggregate of a strong neighbour
      if (first[i] >= 0 || isolated[i]) continue;
      for (Index k = a.offsets[i]; k < a.offsets[i + 1]; ++k)
        if (strong(i, k) && first[a.columns[k]] >= 0) {
          agg[i] = first[a.columns[k]];
          break;
        }
    }
    for (Index i = 0; i < n; ++i) {  // pass 3: the rest on their own
      if (agg[i] >= 0 || isolated[i]) continue;
      agg[i] = count;
      for (Index k = a.offsets[i]; k < a.offsets[i + 1]; ++k)
        if (strong(i, k) && agg[a.columns[k]] < 0) agg[a.columns[k]] = count;
      ++count;
    }
    if (count >= n || count == 0 || double(count) > 0.8 * double(n)) return false;
    Matrix p0;
    p0.rows = n;
    p0.offsets.assign(static_cast<std::size_t>(n) + 1, 0);
    for (Index i = 0; i < n; ++i) {
      if (!isolated[i]) {
        p0.columns.push_back(agg[i]);
        p0.values.push_back(Real(1));
      }
      p0.offsets[i + 1] = static_cast<Index>(p0.columns.size());
    }
    if (!options_.smoothed_prolongation) {  // P = P0: the Galerkin product only sums entries by aggregate
      Matrix r0 = amg_detail::transpose(p0, count);
      Matrix coarse0 = amg_detail::galerkin_plain(a, r0, agg, count);
      f.p = std::move(p0);
      f.r = std::move(r0);
      f.bc.assign(static_cast<std::size_t>(count), Real(0));
      f.xc.assign(static_cast<std::size_t>(count), Real(0));
      levels_.emplace_back();
      levels_.back().a = std::move(coarse0);
      return true;
    }
    // smoothed prolongator P = (I - w D^-1 A) P0, w = 4 / (3 rho(D^-1 A))
    const double rho = spectral_radius(a, diag);
    const Real w = Real(4.0 / (3.0 * std::max(rho, 1e-12)));
    Matrix s = a;  // S = I - w D^-1 A
    for (Index i = 0; i < n; ++i) {
      const Real di = diag[i] != 0 ? Real(w / diag[i]) : Real(0);
      for (Index k = s.offsets[i]; k < s.offsets[i + 1]; ++k) {
        s.values[k] = -di * s.values[k];
        if (s.columns[k] == i) s.values[k] += Real(1);
      }
    }
    Matrix p = amg_detail::multiply(s, p0, count);
    Matrix r = amg_detail::transpose(p, count);
    Matrix ap = amg_detail::multiply(a, p, count);
    Matrix coarse = amg_detail::multiply(r, ap, count);
    f.p = std::move(p);
    f.r = std::move(r);
    f.bc.assign(static_cast<std::size_t>(count), Real(0));
    f.xc.assign(static_cast<std::size_t>(count), Real(0));
    levels_.emplace_back();
    levels_.back().a = std::move(coarse);
    return true;
  }

  /// Gershgorin bound of rho(D^-1 A): max_i sum_j |a_ij| / |a_ii| (2 for a Laplacian's rows).
  static double spectral_radius(const Matrix& a, const std::vector<double>& diag) {
    double r = 0;
    for (Index i = 0; i < a.rows; ++i) {
      if (diag[i] == 0) continue;
      double s = 0;
      for (Index k = a.offsets[i]; k < a.offsets[i + 1]; ++k) s += std::abs(double(a.values[k]));
      r = std::max(r, s / std::abs(diag[i]));
    }
    return r > 0 ? r : 1;
  }

  /// x = V-cycle(b) on level l, from x = 0.
  void cycle(int l, const Real* b, Real* x) const {
    const Level& lv = levels_[static_cast<std::size_t>(l)];
    const Index n = lv.a.rows;
    if (l + 1 == static_cast<int>(levels_.size()) && !direct_) {
      const Real w = Real(options_.smoother_weight);
      const Real* inv = lv.inv_diag.data();
      parallel_for_streaming(B{}, n, amg_detail::JacobiStart<Real>{w, inv, b, x});
      for (int s = 1; s < 10; ++s) smooth(lv, b, x);
      return;
    }
    if (l + 1 == static_cast<int>(levels_.size())) {
      Eigen::VectorXd rhs(n);
      for (Index i = 0; i < n; ++i) rhs[i] = double(b[i]);
      const Eigen::VectorXd sol = coarse_lu_.solve(rhs);
      for (Index i = 0; i < n; ++i) x[i] = Real(sol[i]);
      return;
    }
    const Real w = Real(options_.smoother_weight);
    const Real* inv = lv.inv_diag.data();
    Real* res = lv.res.data();
    parallel_for_streaming(B{}, n, amg_detail::JacobiStart<Real>{w, inv, b, x});
    for (int s = 1; s < options_.smoothing_steps; ++s) smooth(lv, b, x);
    lv.a.apply(x, res);
    parallel_for_streaming(B{}, n, amg_detail::ResidualInPlace<Real>{b, res});
    lv.r.apply(res, lv.bc.data());
    cycle(l + 1, lv.bc.data(), lv.xc.data());
    lv.p.apply(lv.xc.data(), res);
    const Real over = Real(options_.smoothed_prolongation ? 1.0 : options_.over_correction);
    parallel_for_streaming(B{}, n, amg_detail::AddScaled<Real>{over, res, x});
    for (int s = 0; s < options_.smoothing_steps; ++s) smooth(lv, b, x);
  }

  /// x += w D^-1 (b - A x)
  void smooth(const Level& lv, const Real* b, Real* x) const {
    const Index n = lv.a.rows;
    Real* res = lv.res.data();
    lv.a.apply(x, res);
    const Real w = Real(options_.smoother_weight);
    const Real* inv = lv.inv_diag.data();
    parallel_for_streaming(B{}, n, amg_detail::JacobiSweep<Real>{w, inv, b, res, x});
  }

  AmgOptions options_;
  std::vector<Level> levels_;
  Eigen::PartialPivLU<Eigen::MatrixXd> coarse_lu_;
  bool direct_ = true;
};

}  // namespace gw::krylov
