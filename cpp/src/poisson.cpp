// The boundary-value-problem operator; see poisson.hpp for the rows and their equations.
#include "greenwater/poisson.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <Eigen/Eigenvalues>

#include "greenwater/kernels/poisson_rows.hpp"
#include "instantiation_backend.hpp"

namespace gw {

#ifdef GW_DEFINE_NON_TEMPLATES
NeumannForm parse_neumann_form(const std::string& name) {
  if (name == "finite_difference") return NeumannForm::finite_difference;
  if (name == "taylor") return NeumannForm::taylor;
  if (name == "linear_extrapolation") return NeumannForm::linear_extrapolation;
  if (name == "second_order") return NeumannForm::second_order;
  throw std::invalid_argument("unknown Neumann form '" + name +
                              "'; choose one of: finite_difference, taylor, linear_extrapolation, second_order");
}

PositiveStencil parse_positive_stencil(const std::string& name) {
  if (name == "none") return PositiveStencil::none;
  if (name == "all") return PositiveStencil::all;
  if (name == "next_to_dirichlet") return PositiveStencil::next_to_dirichlet;
  throw std::invalid_argument("unknown positive-stencil choice '" + name + "'; choose one of: none, all, next_to_dirichlet");
}

PoissonStorage parse_poisson_storage(const std::string& name) {
  if (name == "matrix_free") return PoissonStorage::matrix_free;
  if (name == "stored") return PoissonStorage::stored;
  throw std::invalid_argument("unknown storage '" + name + "'; choose 'stored' or 'matrix_free'");
}
#endif

namespace {

template <int Dim, class Real>
Mat<Dim, Real> inverse_or_zero(const Mat<Dim, Real>& m) {
  Mat<Dim, Real> inv;
  guarded_inverse<Dim, Real>(m, inv);
  return inv;
}

}  // namespace

template <int Dim, class Real, class B>
PoissonOperator<Dim, Real, B>::PoissonOperator(Operators<Dim, Real>& ops, PoissonBoundary<Dim, Real> boundary,
                                            PoissonCoefficients<Dim, Real> coefficients, PoissonOptions options)
    : ops_(ops), n_(ops.size()), bc_(std::move(boundary)), options_(options) {
  const std::size_t n = static_cast<std::size_t>(n_);
  auto need = [&](std::size_t got, const char* what, bool optional) {
    if (!(got == n || (optional && got == 0)))
      throw std::invalid_argument(std::string(what) + " must have one entry per point (" + std::to_string(n) +
                                  "), got " + std::to_string(got));
  };
  need(bc_.kind.size(), "boundary kind", false);
  need(bc_.normal.size(), "boundary normal", true);
  need(bc_.parent.size(), "boundary parent", true);
  need(bc_.alpha.size(), "Robin alpha", true);
  need(bc_.pull.size(), "surface pull", true);
  need(bc_.pull_value.size(), "surface pull value", true);
  if (bc_.pull.size() != bc_.pull_value.size())
    throw std::invalid_argument("surface pull and its values must be given together");
  need(coefficients.beta.size(), "beta", true);
  need(coefficients.beta_gradient.size(), "beta gradient", true);
  need(coefficients.reaction.size(), "reaction", true);
  if (!(options_.diagonal_shift >= 0.0)) throw std::invalid_argument("diagonal_shift must be >= 0");
  if (!(options_.lambda_laplacian >= 0.0 && options_.lambda_laplacian <= 1.0))
    throw std::invalid_argument("lambda_laplacian must lie in [0, 1] (thesis (3.19))");
  if (bc_.normal.empty()) bc_.normal.assign(n, Vec<Dim, Real>::Zero());
  if (bc_.parent.empty()) bc_.parent.assign(n, -1);
  if (bc_.alpha.empty()) bc_.alpha.assign(n, Real(0));
  if (bc_.pull.empty()) {
    bc_.pull.assign(n, Real(0));
    bc_.pull_value.assign(n, Real(0));
  }
  const auto& x = ops_.positions();
  for (Index i = 0; i < n_; ++i) {
    const auto k = bc_.kind[i];
    if (static_cast<int>(k) > 3) throw std::invalid_argument("point " + std::to_string(i) + ": unknown boundary kind");
    if (!(bc_.pull[i] >= Real(0) && bc_.pull[i] < Real(1)))
      throw std::invalid_argument("point " + std::to_string(i) + ": the surface pull must lie in [0, 1) (1 is a Dirichlet row)");
    if (k == BoundaryCondition::neumann || k == BoundaryCondition::robin) {
      const Index p = bc_.parent[i];
      if (p < 0 || p >= n_ || p == i || bc_.kind[p] != BoundaryCondition::interior)
        throw std::invalid_argument("point " + std::to_string(i) +
                                    ": a Neumann or Robin point needs an interior parent point (got parent " +
                                    std::to_string(p) + ")");
      if ((x[p] - x[i]).norm() <= Real(0))
        throw std::invalid_argument("point " + std::to_string(i) + " coincides with its parent");
      const Real nn = bc_.normal[i].norm();
      if (!(nn > Real(0)) || !std::isfinite(double(nn)))
        throw std::invalid_argument("point " + std::to_string(i) + ": a Neumann or Robin point needs a normal");
      bc_.normal[i] /= nn;
    }
  }

  beta_ = coefficients.beta.empty() ? std::vector<Real>(n, Real(1)) : coefficients.beta;
  reaction_ = coefficients.reaction.empty() ? std::vector<Real>(n, Real(0)) : coefficients.reaction;

  // Stencils: the Laplacian's weighting KL and the gradient's KG (the sum version uses KL for both).
  const LaplacianVariant v = options_.laplacian;
  const Weighting kl = options_.weighting.laplacian;
  const Weighting kg = v == LaplacianVariant::sum ? kl : options_.weighting.gradient;
  std::vector<Mat<Dim, Real>> bl(n), bg(n);
  std::vector<Vec<Dim, Real>> o(n);
  inv_omega_l_.resize(n);
  inv_omega_g_.resize(n);
  bo_.resize(n);
  ops_.renormalisation(kl, bl.data(), o.data(), bo_.data(), inv_omega_l_.data(), nullptr);
  if (kg == kl) {  // the sum version: one weighting for both
    bg = bl;
    inv_omega_g_ = inv_omega_l_;
  } else {
    ops_.renormalisation(kg, bg.data(), nullptr, nullptr, inv_omega_g_.data(), nullptr);
  }
  b_l_ = bl;
  b_g_ = bg;

  // grad(beta) . grad(u): coefficients psi_ij (B_i grad beta_i) . x_ij, eq. (3.10)
  std::vector<Vec<Dim, Real>> grad_beta = coefficients.beta_gradient;
  if (grad_beta.empty()) {
    grad_beta.resize(n);
    if (!coefficients.beta.empty()) ops_.gradient(kg, {beta_.data(), n_, 1}, grad_beta.data());
    else std::fill(grad_beta.begin(), grad_beta.end(), Vec<Dim, Real>::Zero());
  }
  grad_term_.resize(n);
  for (std::size_t i = 0; i < n; ++i) grad_term_[i] = (bg[i] * grad_beta[i]) * inv_omega_g_[i];

  const NeighbourLists& nb = ops_.neighbours();
  const double h = double(ops_.radius());
  auto wl = [&](double r) { return weight(kl, r / h); };
  auto wg = [&](double r) { return weight(kg, r / h); };

  // Per-point data of each variant (§3.3.2).
  m_.assign(n, Vec<Dim, Real>::Zero());
  p_.assign(n, Vec<Dim, Real>::Zero());
  cb_.assign(v == LaplacianVariant::full_inverse ? n : 0, Mat<Dim, Real>::Zero());
  laplacian_factor_.assign(n, Real(0));
  clip_.assign(n, options_.positive_stencil == PositiveStencil::all ? 1 : 0);
  const NeighbourView nbv = view(nb);
  if (options_.positive_stencil == PositiveStencil::next_to_dirichlet)
    for (Index i = 0; i < n_; ++i)
      for_each_neighbour_index(nbv, i, [&](Index, Index j) {
        clip_[i] = clip_[i] || bc_.kind[j] == BoundaryCondition::dirichlet;
      });
  if (v == LaplacianVariant::sph) {
    density_.assign(n, Real(0));
    for (Index i = 0; i < n_; ++i) {
      double s = weight(kl, 0.0);
      for_each_neighbour<Dim, Real>(nbv, x.data(), i, x[i], [&](Index, const Vec<Dim, Real>&, Real r) { s += wl(r); });
      density_[i] = Real(s);
    }
  }
  for (Index i = 0; i < n_; ++i) {
    if (bc_.kind[i] != BoundaryCondition::interior) continue;
    const Vec<Dim, Real> xi = x[i];
    if (v == LaplacianVariant::naive) {  // (3.30): P_i = B_G sum_k psi^L_ik x_ik / r_ik^2
      Vec<Dim, Real> t = Vec<Dim, Real>::Zero();
      for (Index k = nb.offsets[i]; k < nb.offsets[i + 1]; ++k) {
        const Vec<Dim, Real> xk = x[nb.indices[k]] - xi;
        const Real r2 = xk.squaredNorm();
        if (r2 > Real(0)) t += Real(wl(std::sqrt(double(r2))) / double(r2)) * xk;
      }
      p_[i] = bg[i] * (t * inv_omega_l_[i]);
    } else if (v == LaplacianVariant::basic_inverse || v == LaplacianVariant::full_inverse) {
      Mat<Dim, Real> cbi = Mat<Dim, Real>::Zero();
      if (v == LaplacianVariant::full_inverse) {  // (3.38): C_i B_i
        Mat<Dim, Real> c = Mat<Dim, Real>::Zero();
        for (Index k = nb.offsets[i]; k < nb.offsets[i + 1]; ++k) {
          const Vec<Dim, Real> xk = x[nb.indices[k]] - xi;
          c += Real(wg(xk.norm())) * (squares(xk) * xk.transpose());
        }
        cbi = (c * inv_omega_g_[i]) * bg[i];
        cb_[i] = cbi;
      }
      Mat<Dim, Real> mm = Mat<Dim, Real>::Zero();  // (3.43) / (3.39)
      for (Index k = nb.offsets[i]; k < nb.offsets[i + 1]; ++k) {
        const Vec<Dim, Real> xk = x[nb.indices[k]] - xi;
        const Vec<Dim, Real> q = squares(xk) - cbi * xk;
        mm += Real(wl(xk.norm())) * (q * q.transpose());
      }
      const Vec<Dim, Real> mi = inverse_or_zero<Dim, Real>(mm) * Vec<Dim, Real>::Ones();
      Vec<Dim, Real> t = Vec<Dim, Real>::Zero();
      for (Index k = nb.offsets[i]; k < nb.offsets[i + 1]; ++k) {
        const Vec<Dim, Real> xk = x[nb.indices[k]] - xi;
        const Vec<Dim, Real> q = squares(xk) - cbi * xk;
        t += Real(2 * wl(xk.norm()) * double(mi.dot(q))) * xk;
      }
      m_[i] = mi;
      p_[i] = bg[i] * t;
    }
  }

  // Row scales, shifts and boundary data.
  scale_.assign(n, Real(1));
  diag_.assign(n, Real(-1));
  parent_vector_.assign(n, Vec<Dim, Real>::Zero());
  parent_coefficient_.assign(n, Real(1));
  std::vector<Real> shift(n, Real(0));
  const double eps = options_.diagonal_shift;
  // Rows are independent: set up in parallel, degenerate rows flagged then counted. The set-up
  // (this loop, the diagonal below, assemble()) is host work, once per step, on OpenMP; the
  // products (apply) run on B.
  std::vector<std::uint8_t> degenerate(n, 0);
  // second_order Neumann rows: a_b = factor M_p^-1 g_b from the quadratic fit at the parent p,
  // M_p = sum_k w_pk m_k m_k^T with m_k = m(x_pk / h), g_b the tangential part of the Hessian,
  // sum_a H_aa (1 - n_a^2) - sum_{a<b} 2 n_a n_b H_ab. A fit without enough neighbours keeps the
  // Taylor row (a_b = 0).
  constexpr int nq = quadratic_terms<Dim>();
  if (options_.neumann == NeumannForm::second_order) curvature_.assign(n * nq, Real(0));
  auto tangential_curvature_row = [&](Index i, Index p, double factor) {
    using MatQ = Eigen::Matrix<double, nq, nq>;
    using VecQ = Eigen::Matrix<double, nq, 1>;
    MatQ mm = MatQ::Zero();
    for (Index e = nb.offsets[p]; e < nb.offsets[p + 1]; ++e) {
      const Vec<Dim, Real> xpk = x[nb.indices[e]] - x[p];
      Real m[nq];
      quadratic_basis<Dim, Real>(xpk * Real(1.0 / h), m);
      VecQ mv;
      for (int q = 0; q < nq; ++q) mv[q] = double(m[q]);
      mm += wl(double(xpk.norm())) * (mv * mv.transpose());
    }
    const Vec<Dim, Real> nrm = bc_.normal[i];
    VecQ g = VecQ::Zero();
    int q = Dim;
    for (int a = 0; a < Dim; ++a)
      for (int b = a; b < Dim; ++b, ++q)
        g[q] = a == b ? 1.0 - double(nrm[a]) * double(nrm[a]) : -2.0 * double(nrm[a]) * double(nrm[b]);
    const Eigen::SelfAdjointEigenSolver<MatQ> es(mm);
    const VecQ ev = es.eigenvalues();
    if (!(ev[0] > 1e-8 * ev[nq - 1])) return;  // too few neighbours for a quadratic fit
    const VecQ a = factor * (es.eigenvectors() * (es.eigenvectors().transpose() * g).cwiseQuotient(ev));
    for (int k = 0; k < nq; ++k) curvature_[static_cast<std::size_t>(i) * nq + k] = Real(a[k]);
  };
  const bool store = v == LaplacianVariant::sum && options_.storage == PoissonStorage::stored;
  std::vector<Real> stored(store ? static_cast<std::size_t>(nb.entries()) : 0, Real(0));
  parallel_for_dynamic(backend::OpenMP{}, n_, [&](Index i) {
    const auto k = bc_.kind[i];
    if (k == BoundaryCondition::interior) {
      double total = 0;
      if (v == LaplacianVariant::sum) {
        // S_i of (3.36), then beta_i 2d / S_i, then the row's off-diagonal sum (3.57); the
        // weighting is resolved at compile time. Each pair's weight is evaluated once, and with
        // stored storage the row's coefficients a_ij (3.57) are written here, scaled below: the
        // set-up is one pass over the neighbours, not three.
        visit_weighting(kl, [&](auto weighting) {
          using K = decltype(weighting);
          const Index begin = nb.offsets[i], end = nb.offsets[i + 1];
          thread_local std::vector<double> w;
          w.resize(static_cast<std::size_t>(end - begin));
          for (Index e = begin; e < end; ++e) {
            const double q = double((x[nb.indices[e]] - x[i]).norm()) / h;
            w[e - begin] = q < 0.0 || q >= 1.0 ? 0.0 : K::w(q);
          }
          auto s_of = [&](const Vec<Dim, Real>& bo) {
            double s = 0;
            for (Index e = begin; e < end; ++e) {
              const Vec<Dim, Real> xk = x[nb.indices[e]] - x[i];
              const double xb = double(xk.dot(bo));
              const double c = 1.0 - (clip_[i] && xb > 1.0 ? 1.0 : xb);
              s += w[e - begin] * double(xk.squaredNorm()) * c;
            }
            return s;
          };
          double s = s_of(bo_[i]);
          if (!(s > 0.0)) {  // degenerate: drop the irregularity correction on this row
            bo_[i].setZero();
            s = s_of(bo_[i]);
            degenerate[i] = 1;
          }
          laplacian_factor_[i] = s > 0.0 ? Real(double(beta_[i]) * 2.0 * Dim / s) : Real(0);
          const double lf = double(laplacian_factor_[i]);
          for (Index e = begin; e < end; ++e) {
            const Vec<Dim, Real> xij = x[nb.indices[e]] - x[i];
            const double xb = double(xij.dot(bo_[i]));
            const double c = 1.0 - (clip_[i] && xb > 1.0 ? 1.0 : xb);
            const double a = w[e - begin] * (lf * c + double(grad_term_[i].dot(xij)));
            total += a;
            if (store) stored[static_cast<std::size_t>(e)] = Real(a);
          }
        });
      } else {
        interior_coefficients(i, total);
      }
      if (total > 0.0) {
        const double keep = 1.0 - double(bc_.pull[i]);  // 1 - w of a blended row
        scale_[i] = Real(keep / total);
        shift[i] = Real(-(keep * double(reaction_[i]) / total + eps + double(bc_.pull[i])));
        diag_[i] = Real(-keep + double(shift[i]));  // the normalised off-diagonal sum is 1 - w
      } else {  // isolated or degenerate: the row pins u_i = 0 (counted in degenerate_rows)
        scale_[i] = Real(0);
        shift[i] = Real(-1);
        diag_[i] = Real(-1);
        degenerate[i] = 1;
      }
    } else if (k == BoundaryCondition::dirichlet) {
      diag_[i] = Real(-1);
    } else {
      const Index p = bc_.parent[i];
      const double d = double((x[p] - x[i]).norm());
      const double a = k == BoundaryCondition::robin ? double(bc_.alpha[i]) : 0.0;
      if (!bc_.two_point.empty() && bc_.two_point[i]) {  // (3.17): the parent's coefficient 1
        shift[i] = Real(-(1.0 + a * d + eps));
      } else if (options_.neumann == NeumannForm::linear_extrapolation) {
        shift[i] = Real(-(1.0 + a * d / 2.0 + eps));
        parent_vector_[i] = (b_l_[p] * bc_.normal[i]) * Real(0.5 * d * double(inv_omega_l_[p]));
      } else {
        shift[i] = Real(-(1.0 + a * d + eps));
        if (options_.neumann == NeumannForm::taylor || options_.neumann == NeumannForm::second_order)
          parent_coefficient_[i] =  // the kappa u_p / beta_p part of lap(u)_p in (3.59)
              Real(1.0 - options_.lambda_laplacian * 0.5 * d * d * double(reaction_[p]) / double(beta_[p]));
        if (options_.neumann == NeumannForm::second_order)
          tangential_curvature_row(i, p, 0.5 * options_.lambda_laplacian * d * d / (h * h));
      }
    }
  });
  for (auto f : degenerate) degenerate_ += f;
  shift_ = shift;
  if (v != LaplacianVariant::sum) {
    csr_ = assemble();
    assembled_ = true;
  } else if (store) {  // s_i a_ij: the row scale on the coefficients written above (boundary rows keep 0)
    parallel_for(backend::OpenMP{}, n_, [&](Index i) {
      const bool interior = bc_.kind[i] == BoundaryCondition::interior;
      for (Index e = nb.offsets[i]; e < nb.offsets[i + 1]; ++e)
        stored[static_cast<std::size_t>(e)] = interior ? scale_[i] * stored[static_cast<std::size_t>(e)] : Real(0);
    });
    coefficients_ = std::move(stored);
  }
  parallel_for_dynamic(backend::OpenMP{}, n_, [&](Index i) {
    if (v == LaplacianVariant::sum && bc_.kind[i] == BoundaryCondition::interior) return;  // set above
    const Row r = row(i);
    double dsum = 0;
    for (std::size_t e = 0; e < r.cols.size(); ++e)
      if (r.cols[e] == i) dsum += r.vals[e];
    diag_[i] = Real(dsum);
  });
}

template <int Dim, class Real, class B>
typename PoissonOperator<Dim, Real, B>::Row PoissonOperator<Dim, Real, B>::row(Index i) const {
  const auto& x = ops_.positions();
  const NeighbourLists& nb = ops_.neighbours();
  const double h = double(ops_.radius());
  const Weighting kl = options_.weighting.laplacian;
  Row out;
  const auto kind = bc_.kind[i];
  if (kind == BoundaryCondition::dirichlet) {
    out.cols = {i};
    out.vals = {-1.0};
    return out;
  }
  if (kind != BoundaryCondition::interior) {
    const Index p = bc_.parent[i];
    out.cols = {p, i};
    out.vals = {double(parent_coefficient_[i]), double(shift_[i])};
    if (options_.neumann == NeumannForm::linear_extrapolation) {
      double sum = 0;
      for (Index e = nb.offsets[p]; e < nb.offsets[p + 1]; ++e) {
        const Index k = nb.indices[e];
        const Vec<Dim, Real> xpk = x[k] - x[p];
        const double c = weight(kl, double(xpk.norm()) / h) * double(parent_vector_[i].dot(xpk));
        out.cols.push_back(k);
        out.vals.push_back(c);
        sum += c;
      }
      out.vals[0] -= sum;
    } else if (!curvature_.empty()) {
      constexpr int nq = quadratic_terms<Dim>();
      const Real* a = curvature_.data() + static_cast<std::size_t>(i) * nq;
      double sum = 0;
      for (Index e = nb.offsets[p]; e < nb.offsets[p + 1]; ++e) {
        const Index k = nb.indices[e];
        const Vec<Dim, Real> xpk = x[k] - x[p];
        Real m[nq];
        quadratic_basis<Dim, Real>(xpk * Real(1.0 / h), m);
        double c = 0;
        for (int q = 0; q < nq; ++q) c += double(a[q]) * double(m[q]);
        c *= weight(kl, double(xpk.norm()) / h);
        out.cols.push_back(k);
        out.vals.push_back(c);
        sum += c;
      }
      out.vals[0] -= sum;
    }
    return out;
  }
  double total = 0;
  Row c = interior_coefficients(i, total);
  const double scale = double(scale_[i]);
  double diag = 0;
  for (std::size_t e = 0; e < c.cols.size(); ++e) {
    out.cols.push_back(c.cols[e]);
    out.vals.push_back(scale * c.vals[e]);
    diag -= scale * c.vals[e];
  }
  out.cols.push_back(i);
  out.vals.push_back(diag + double(shift_[i]));
  return out;
}

template <int Dim, class Real, class B>
typename PoissonOperator<Dim, Real, B>::Row PoissonOperator<Dim, Real, B>::interior_coefficients(Index i,
                                                                                          double& total) const {
  const auto& x = ops_.positions();
  const NeighbourLists& nb = ops_.neighbours();
  const double h = double(ops_.radius());
  const LaplacianVariant v = options_.laplacian;
  const Weighting kl = options_.weighting.laplacian;
  const Weighting kg = v == LaplacianVariant::sum ? kl : options_.weighting.gradient;
  const Vec<Dim, Real> xi = x[i];
  Row out;
  total = 0;
  for (Index e = nb.offsets[i]; e < nb.offsets[i + 1]; ++e) {
    const Index j = nb.indices[e];
    const Vec<Dim, Real> xij = x[j] - xi;
    const double r = double(xij.norm());
    const double w_l = weight(kl, r / h), w_g = weight(kg, r / h);
    double aij = 0;
    switch (v) {
      case LaplacianVariant::sum: {  // (3.57): laplacian_factor already holds beta_i 2d / S_i
        const double xb = double(xij.dot(bo_[i]));
        const double c = 1.0 - (clip_[i] && xb > 1.0 ? 1.0 : xb);
        aij = w_l * (double(laplacian_factor_[i]) * c + double(grad_term_[i].dot(xij)));
        break;
      }
      case LaplacianVariant::naive:  // (3.30)
        aij = 2.0 * Dim *
              ((r > 0 ? w_l * double(inv_omega_l_[i]) / (r * r) : 0.0) - w_g * double(inv_omega_g_[i]) * double(p_[i].dot(xij)));
        break;
      case LaplacianVariant::basic_inverse:
      case LaplacianVariant::full_inverse: {  // (3.44), (3.40)
        Vec<Dim, Real> q = squares(xij);
        if (v == LaplacianVariant::full_inverse) q -= cb_[i] * xij;
        aij = 2.0 * w_l * double(m_[i].dot(q)) - w_g * double(inv_omega_g_[i]) * double(p_[i].dot(xij));
        break;
      }
      case LaplacianVariant::sph:
        aij = r > 0 ? -2.0 * weight_derivative(kl, r / h) / (h * r * double(density_[j])) : 0.0;
        break;
      default:
        throw std::invalid_argument("unknown Laplacian variant");
    }
    if (v != LaplacianVariant::sum) aij = double(beta_[i]) * aij + w_g * double(grad_term_[i].dot(xij));
    out.cols.push_back(j);
    out.vals.push_back(aij);
    total += aij;
  }
  return out;
}

template <int Dim, class Real, class B>
CsrMatrix<Real, B> PoissonOperator<Dim, Real, B>::assemble() const {
  // Interior rows with stored coefficients are written straight into the CSR arrays: their
  // neighbours in list order (each once, the point itself left out), then the diagonal. The
  // other rows (boundary rows, every row of a variant without stored coefficients) are gathered
  // from row(i) with duplicate columns merged (the linear-extrapolation row lists the parent
  // twice) and sorted. Rows in parallel, each independent: deterministic.
  const NeighbourLists& nbl = ops_.neighbours();
  const bool stored = !coefficients_.empty();
  const auto direct = [this, stored](Index i) { return stored && bc_.kind[i] == BoundaryCondition::interior; };
  std::vector<std::vector<std::pair<Index, double>>> other(static_cast<std::size_t>(n_));
  CsrMatrix<Real, B> m;
  m.rows = n_;
  m.offsets.assign(static_cast<std::size_t>(n_) + 1, 0);
  Index* off = m.offsets.data();
  parallel_for(backend::OpenMP{}, n_, [&](Index i) {
    if (direct(i)) {
      Index c = 1;
      for (Index k = nbl.offsets[i]; k < nbl.offsets[i + 1]; ++k) c += nbl.indices[k] != i;
      off[i + 1] = c;
      return;
    }
    const Row r = row(i);
    std::vector<std::pair<Index, double>> e;
    e.reserve(r.cols.size());
    for (std::size_t k = 0; k < r.cols.size(); ++k) e.emplace_back(r.cols[k], r.vals[k]);
    std::sort(e.begin(), e.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    std::vector<std::pair<Index, double>>& out = other[static_cast<std::size_t>(i)];
    for (const auto& v : e) {
      if (!out.empty() && out.back().first == v.first) out.back().second += v.second;
      else out.push_back(v);
    }
    off[i + 1] = static_cast<Index>(out.size());
  });
  for (Index i = 0; i < n_; ++i) off[i + 1] += off[i];
  m.columns.resize(static_cast<std::size_t>(off[n_]));
  m.values.resize(static_cast<std::size_t>(off[n_]));
  Index* col = m.columns.data();
  Real* val = m.values.data();
  parallel_for(backend::OpenMP{}, n_, [&](Index i) {
    Index k = off[i];
    if (!direct(i)) {
      for (const auto& v : other[static_cast<std::size_t>(i)]) {
        col[k] = v.first;
        val[k++] = Real(v.second);
      }
      return;
    }
    double diag = double(shift_[i]);
    for (Index e = nbl.offsets[i]; e < nbl.offsets[i + 1]; ++e) {
      const Index j = nbl.indices[e];
      if (j == i) continue;
      const Real c = coefficients_[e];
      diag -= double(c);
      col[k] = j;
      val[k++] = c;
    }
    col[k] = i;
    val[k] = Real(diag);
  });
  return m;
}

/// Launches the sum-version kernels of poisson_rows.hpp with the weighting function as a type.
template <int Dim, class Real, class B>
struct PoissonOperator<Dim, Real, B>::SumRows {
  const PoissonOperator& op;
  SumPoissonRowData<Dim, Real> data() const {
    return {reinterpret_cast<const std::uint8_t*>(op.bc_.kind.data()),
            op.bo_.data(),
            op.laplacian_factor_.data(),
            op.grad_term_.data(),
            op.scale_.data(),
            op.shift_.data(),
            op.bc_.parent.data(),
            op.parent_vector_.data(),
            op.parent_coefficient_.data(),
            op.clip_.data(),
            op.curvature_.empty() ? nullptr : op.curvature_.data(),
            op.options_.neumann == NeumannForm::linear_extrapolation};
  }
  const Vec<Dim, Real>* x() const { return op.ops_.positions().data(); }
  NeighbourView nb() const { return view(op.ops_.neighbours()); }
  Real inv_h() const { return Real(1) / op.ops_.radius(); }

  struct Apply {
    const SumRows& s;
    const Real* u;
    Real* y;
    template <class K>
    void operator()(K) const {
      if (s.op.coefficients_.empty())
        parallel_for(B{}, s.op.n_, SumPoissonApplyKernel<Dim, Real, K>{s.x(), s.nb(), s.inv_h(), s.data(), u, y});
      else
        parallel_for(B{}, s.op.n_,
                     SumPoissonStoredApplyKernel<Dim, Real, K>{s.x(), s.nb(), s.inv_h(), s.data(), s.op.coefficients_.data(), u, y});
    }
  };
};

template <int Dim, class Real, class B>
void PoissonOperator<Dim, Real, B>::apply(const Real* u, Real* y) const {
  if (assembled_) {
    csr_.apply(u, y);
    return;
  }
  const SumRows rows{*this};
  visit_weighting(options_.weighting.laplacian, typename SumRows::Apply{rows, u, y});
}

template <int Dim, class Real, class B>
void PoissonOperator<Dim, Real, B>::diagonal(Real* d) const {
  std::copy(diag_.begin(), diag_.end(), d);
}

template <int Dim, class Real, class B>
void PoissonOperator<Dim, Real, B>::right_hand_side(const Real* values, Real* b) const {
  const auto& x = ops_.positions();
  const double lambda =
      options_.neumann == NeumannForm::taylor || options_.neumann == NeumannForm::second_order ? options_.lambda_laplacian : 0.0;
  for (Index i = 0; i < n_; ++i) {
    const auto k = bc_.kind[i];
    if (k == BoundaryCondition::interior) {
      b[i] = scale_[i] * values[i];
      if (scale_[i] != Real(0)) b[i] -= bc_.pull[i] * bc_.pull_value[i];  // the blended row's w g_i
    } else if (k == BoundaryCondition::dirichlet) {
      b[i] = -values[i];
    } else {
      const Index p = bc_.parent[i];
      const double d = double((x[p] - x[i]).norm());
      if (!bc_.two_point.empty() && bc_.two_point[i]) {  // (3.17)
        b[i] = Real(-d * double(values[i]));
      } else if (options_.neumann == NeumannForm::linear_extrapolation) {
        b[i] = Real(-0.5 * d * double(values[i]));
      } else {  // (3.59): -d (q - lambda_L r_w lap_p), r_w = d / 2, lap_p = f_p / beta_p
        // a blended parent keeps its interior equation with weight 1 - w
        const double lap_p = double(values[p]) / double(beta_[p]) * (1.0 - double(bc_.pull[p]));
        b[i] = Real(-d * double(values[i]) + lambda * 0.5 * d * d * lap_p);
      }
    }
  }
}

template <int Dim, class Real, class B>
std::vector<Index> PoissonOperator<Dim, Real, B>::unconstrained_clumps() const {
  // Union-find over the matrix graph: an interior row couples i with all its neighbours (every
  // variant), a Neumann or Robin row couples the point with its parent, a Dirichlet row nothing.
  std::vector<Index> root(static_cast<std::size_t>(n_));
  for (Index i = 0; i < n_; ++i) root[i] = i;
  auto find = [&](Index i) {
    while (root[i] != i) i = root[i] = root[root[i]];
    return i;
  };
  const NeighbourLists& nb = ops_.neighbours();
  for (Index i = 0; i < n_; ++i) {
    const auto k = bc_.kind[i];
    if (k == BoundaryCondition::interior) {
      for (Index e = nb.offsets[i]; e < nb.offsets[i + 1]; ++e) root[find(i)] = find(nb.indices[e]);
    } else if (k != BoundaryCondition::dirichlet) {
      root[find(i)] = find(bc_.parent[i]);
    }
  }
  std::vector<char> constrained(static_cast<std::size_t>(n_), 0);
  for (Index i = 0; i < n_; ++i) {
    const auto k = bc_.kind[i];
    const bool pinned = k == BoundaryCondition::dirichlet || (k == BoundaryCondition::robin && bc_.alpha[i] != Real(0)) ||
                        (k == BoundaryCondition::interior && (reaction_[i] != Real(0) || bc_.pull[i] != Real(0) || scale_[i] == Real(0)));
    if (pinned) constrained[find(i)] = 1;
  }
  std::vector<Index> reps;
  std::vector<char> seen(static_cast<std::size_t>(n_), 0);
  for (Index i = 0; i < n_; ++i) {
    const Index r = find(i);
    if (!constrained[r] && !seen[r]) {
      seen[r] = 1;
      reps.push_back(i);
    }
  }
  return reps;
}

#define GW_INSTANTIATE(D, R) template class PoissonOperator<D, R, GW_INSTANTIATION_BACKEND>;
#include "greenwater/instantiations.inc"
#undef GW_INSTANTIATE

}  // namespace gw
