// Operators on backend B: the one implementation behind both the OpenMP and the CUDA build.
// Included by cpp/src/operators.cpp (B = OpenMP) and cpp/cuda/operators_cuda.cu (B = Cuda).
#pragma once

#include <array>

#include "greenwater/backend_memory.hpp"
#include "greenwater/operators.hpp"

namespace gw {

template <class B, int Dim, class Real>
class BackendOperators final : public Operators<Dim, Real> {
  using Base = Operators<Dim, Real>;
  using typename Base::CurlT;
  using typename Base::MatT;
  using typename Base::VecT;

 public:
  BackendOperators(std::vector<VecT> positions, Real radius, Weighting weighting, const char* name)
      : Base(std::move(positions), radius, weighting),
        name_(name),
        x_(this->positions_),
        nb_offsets_(this->neighbours_.offsets),
        nb_indices_(this->neighbours_.indices) {}

  const char* backend() const override { return name_; }

  // ---- for kernels launched by the caller (the flow solver's step): no staging, every
  // pointer in B's memory ----
  const VecT* positions_view() const { return x_.data(); }
  NeighbourView neighbours_view() const { return nview(); }
  /// B_i, o_i, B_i o_i, 1/omega_i and the flags of weighting w, computed on first use and cached.
  ConstStencilView<Dim, Real> stencil_view(Weighting w) { return view_of(stencil(w)); }
  /// eq. (3.10) for a scalar field.
  void launch_gradient(Weighting w, StridedSpan<const Real> f, VecT* out) { gradient_into(w, f, out); }
  /// eq. (3.23).
  void launch_divergence(Weighting w, const VecT* u, Real* out) { with_weighting<DivergenceKernel>(w, u, out); }
  /// eq. (3.46).
  void launch_neighbourhood_volume(Weighting w, Real* out) {
    const Stencil& s = stencil(w);
    parallel_for(B{}, this->size(), NeighbourhoodVolumeKernel<Dim, Real>{x_.data(), nview(), s.bo.data(), out});
  }

  void renormalisation(Weighting w, MatT* b, VecT* o, VecT* bo, Real* inv_omega, std::uint8_t* quality) override {
    const Stencil& s = stencil(w);
    const std::size_t n = static_cast<std::size_t>(this->size());
    if (b) s.b.download(b, n);
    if (o) s.o.download(o, n);
    if (bo) s.bo.download(bo, n);
    if (inv_omega) s.inv_omega.download(inv_omega, n);
    if (quality) s.quality.download(quality, n);
  }

  void gradient(Weighting w, StridedSpan<const Real> f, VecT* out) override {
    Input<B, Real> fin(f.data, n(), f.stride);
    Output<B, VecT> g(out, n());
    gradient_into(w, fin.strided(), g.data());
    g.finish();
  }

  void jacobian(Weighting w, const VecT* u, MatT* out) override {
    Input<B, VecT> uin(u, n());
    Output<B, MatT> o(out, n());
    with_weighting<JacobianKernel>(w, uin.data(), o.data());
    o.finish();
  }

  void divergence(Weighting w, const VecT* u, Real* out) override {
    Input<B, VecT> uin(u, n());
    Output<B, Real> o(out, n());
    with_weighting<DivergenceKernel>(w, uin.data(), o.data());
    o.finish();
  }

  void curl(Weighting w, const VecT* u, CurlT* out) override {
    Input<B, VecT> uin(u, n());
    Output<B, CurlT> o(out, n());
    with_weighting<CurlKernel>(w, uin.data(), o.data());
    o.finish();
  }

  void laplacian(LaplacianVariant v, LaplacianWeighting w, StridedSpan<const Real> f, StridedSpan<Real> out,
                 std::uint8_t* quality) override {
    Input<B, Real> fin(f.data, n(), f.stride);
    Output<B, Real> lap(out.data, n(), out.stride);
    Buffer<B, std::uint8_t> flags(n());
    const StridedSpan<const Real> fv = fin.strided();
    const Index count = this->size();
    const Real inv_h = Real(1) / this->radius_;
    const NeighbourView nb = nview();
    switch (v) {
      case LaplacianVariant::naive:
      case LaplacianVariant::basic_inverse:
      case LaplacianVariant::full_inverse: {
        Buffer<B, VecT> grad(n());
        gradient_into(w.gradient, fv, grad.data());
        const ConstStencilView<Dim, Real> gs = view_of(stencil(w.gradient));
        visit_weighting(w.laplacian, [&](auto kl) {
          using KL = decltype(kl);
          if (v == LaplacianVariant::naive) {
            parallel_for(B{}, count,
                         NaiveLaplacianKernel<Dim, Real, KL>{x_.data(), nb, inv_h, fv, grad.data(), lap.strided(), flags.data()});
          } else if (v == LaplacianVariant::basic_inverse) {
            parallel_for(B{}, count,
                         BasicInverseLaplacianKernel<Dim, Real, KL>{x_.data(), nb, inv_h, fv, grad.data(), lap.strided(),
                                                                    flags.data()});
          } else {
            visit_weighting(w.gradient, [&](auto kg) {
              using KG = decltype(kg);
              parallel_for(B{}, count,
                           FullInverseLaplacianKernel<Dim, Real, KG, KL>{x_.data(), nb, inv_h, gs, fv, grad.data(),
                                                                         lap.strided(), flags.data()});
            });
          }
        });
        break;
      }
      case LaplacianVariant::sum: {
        // the weights the stencil of the same function cached, if it was built
        const Stencil& cached = stencils_.at(static_cast<std::size_t>(w.laplacian));
        const Real* weight = cached.ready ? cached.weight.data() : nullptr;
        visit_weighting(w.laplacian, [&](auto k) {
          using K = decltype(k);
          parallel_for(B{}, count, SumLaplacianKernel<Dim, Real, K>{x_.data(), nb, inv_h, fv, lap.strided(), flags.data(), weight});
        });
        break;
      }
      case LaplacianVariant::sph: {
        Buffer<B, Real> density(n());
        visit_weighting(w.laplacian, [&](auto k) {
          using K = decltype(k);
          parallel_for(B{}, count, NumberDensityKernel<Dim, Real, K>{x_.data(), nb, inv_h, density.data()});
          parallel_for(B{}, count,
                       SphLaplacianKernel<Dim, Real, K>{x_.data(), nb, inv_h, density.data(), fv, lap.strided(), flags.data()});
        });
        break;
      }
      default:
        throw std::invalid_argument("unknown Laplacian variant");
    }
    lap.finish();
    if (quality) flags.download(quality, n());
  }

  void neighbourhood_volume(Weighting w, Real* out) override {
    Output<B, Real> o(out, n());
    launch_neighbourhood_volume(w, o.data());
    o.finish();
  }

  void interpolate(Weighting w, StridedSpan<const Real> f, Span<const VecT> at, StridedSpan<Real> out,
                   std::uint8_t* quality) override {
    const NeighbourLists lists =
        find_neighbours_at<Dim, Real>(Span<const VecT>{this->positions_.data(), this->size()}, at, this->radius_);
    Buffer<B, Index> offsets, indices;
    offsets.upload(lists.offsets.data(), lists.offsets.size());
    indices.upload(lists.indices.data(), lists.indices.size());
    Buffer<B, VecT> where;
    where.upload(at.data, static_cast<std::size_t>(at.size));
    Input<B, Real> fin(f.data, n(), f.stride);
    Output<B, Real> o(out.data, static_cast<std::size_t>(at.size), out.stride);
    Buffer<B, std::uint8_t> flags(static_cast<std::size_t>(at.size));
    const NeighbourView nb{offsets.data(), indices.data(), lists.rows()};
    visit_weighting(w, [&](auto k) {
      using K = decltype(k);
      parallel_for(B{}, at.size,
                   InterpolateKernel<Dim, Real, K>{x_.data(), where.data(), nb, Real(1) / this->radius_, fin.strided(),
                                                   o.strided(), flags.data()});
    });
    o.finish();
    if (quality) flags.download(quality, static_cast<std::size_t>(at.size));
  }

  void clear_cache() override {
    for (auto& s : stencils_) s.ready = false;
  }

 private:
  struct Stencil {
    Buffer<B, MatT> b;
    Buffer<B, VecT> o, bo;
    Buffer<B, Real> inv_omega;
    Buffer<B, std::uint8_t> quality;
    Buffer<B, Real> weight;  // W(r_ij / h) per neighbour-list entry
    bool ready = false;
  };

  std::size_t n() const { return static_cast<std::size_t>(this->size()); }
  NeighbourView nview() const { return {nb_offsets_.data(), nb_indices_.data(), this->size()}; }

  static ConstStencilView<Dim, Real> view_of(const Stencil& s) {
    return {s.b.data(), s.o.data(), s.bo.data(), s.inv_omega.data(), s.quality.data(), s.weight.data()};
  }

  const Stencil& stencil(Weighting w) {
    Stencil& s = stencils_.at(static_cast<std::size_t>(w));
    if (s.ready) return s;
    s.b.resize(n());
    s.o.resize(n());
    s.bo.resize(n());
    s.inv_omega.resize(n());
    s.quality.resize(n());
    s.weight.resize(static_cast<std::size_t>(this->neighbours_.offsets.back()));
    const StencilView<Dim, Real> out{s.b.data(), s.o.data(), s.bo.data(), s.inv_omega.data(), s.quality.data(), s.weight.data()};
    const Real inv_h = Real(1) / this->radius_;
    const NeighbourView nb = nview();
    const VecT* x = x_.data();
    visit_weighting(w, [&](auto k) {
      using K = decltype(k);
      parallel_for(B{}, this->size(), RenormaliseKernel<Dim, Real, K>{x, nb, inv_h, out});
    });
    s.ready = true;
    return s;
  }

  void gradient_into(Weighting w, StridedSpan<const Real> f, VecT* out) {
    const ConstStencilView<Dim, Real> st = view_of(stencil(w));
    const Real inv_h = Real(1) / this->radius_;
    const NeighbourView nb = nview();
    const VecT* x = x_.data();
    visit_weighting(w, [&](auto k) {
      using K = decltype(k);
      parallel_for(B{}, this->size(), GradientKernel<Dim, Real, K>{x, nb, inv_h, st, f, out});
    });
  }

  /// Runs a first-derivative kernel template Kern<Dim, Real, K>{x, nb, 1/h, stencil, in, out}.
  template <template <int, class, class> class Kern, class In, class Out>
  void with_weighting(Weighting w, In in, Out out) {
    const ConstStencilView<Dim, Real> st = view_of(stencil(w));
    const Real inv_h = Real(1) / this->radius_;
    const NeighbourView nb = nview();
    const VecT* x = x_.data();
    visit_weighting(w, [&](auto k) {
      using K = decltype(k);
      parallel_for(B{}, this->size(), Kern<Dim, Real, K>{x, nb, inv_h, st, in, out});
    });
  }

  const char* name_;
  Mirror<B, VecT> x_;
  Mirror<B, Index> nb_offsets_, nb_indices_;
  std::array<Stencil, static_cast<std::size_t>(Weighting::count)> stencils_;
};

// Instantiated once, in cpp/src/operators.cpp (OpenMP) and cpp/cuda/operators_cuda.cu (CUDA).
#define GW_INSTANTIATE(D, R) extern template class BackendOperators<backend::OpenMP, D, R>;
#include "greenwater/instantiations.inc"
#undef GW_INSTANTIATE
#ifdef __CUDACC__
#define GW_INSTANTIATE(D, R) extern template class BackendOperators<backend::Cuda, D, R>;
#include "greenwater/instantiations.inc"
#undef GW_INSTANTIATE
#endif

}  // namespace gw
