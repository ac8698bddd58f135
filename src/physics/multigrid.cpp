#include "physics/multigrid.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>

namespace balloon::detail {
namespace {

/// The 3x3 blocks of a scalar row-major matrix whose pattern is made of full 3x3 blocks (each
/// block row's three rows share one pattern).
void to_blocks(const SparseRows& A, BlockRows& B) {
  const int n = static_cast<int>(A.rows() / 3);
  const int* outer = A.outerIndexPtr();
  const int* inner = A.innerIndexPtr();
  const double* val = A.valuePtr();
  B.n = n;
  B.row.assign(static_cast<size_t>(n + 1), 0);
  B.col.clear();
  B.val.clear();
  B.diag.assign(static_cast<size_t>(n), -1);
  for (int i = 0; i < n; ++i) {
    const int k0 = outer[3 * i], len = outer[3 * i + 1] - k0;
    for (int t = 0; t < len; t += 3) {
      const int j = inner[k0 + t] / 3;
      if (j == i) B.diag[static_cast<size_t>(i)] = static_cast<int>(B.col.size());
      B.col.push_back(j);
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) B.val.push_back(val[outer[3 * i + r] + t + c]);
    }
    B.row[static_cast<size_t>(i + 1)] = static_cast<int>(B.col.size());
  }
}

double frobenius(const double* a) {
  double s = 0;
  for (int q = 0; q < 9; ++q) s += a[q] * a[q];
  return std::sqrt(s);
}

/// Aggregates of the nodes from the strong connections of A (see multigrid.hpp); −1: none.
std::vector<int> aggregate(const BlockRows& A, double theta, int& count) {
  const int n = A.n;
  std::vector<double> self(static_cast<size_t>(n), 0.0);
  for (int i = 0; i < n; ++i)
    self[static_cast<size_t>(i)] = A.diag[static_cast<size_t>(i)] >= 0
                                       ? frobenius(&A.val[9 * static_cast<size_t>(A.diag[static_cast<size_t>(i)])])
                                       : 0.0;
  // strong neighbours per node, with their strength
  std::vector<int> srow(static_cast<size_t>(n + 1), 0), scol;
  std::vector<double> sval;
  for (int i = 0; i < n; ++i) {
    for (int k = A.row[static_cast<size_t>(i)]; k < A.row[static_cast<size_t>(i + 1)]; ++k) {
      const int j = A.col[static_cast<size_t>(k)];
      if (j == i) continue;
      const double s = frobenius(&A.val[9 * static_cast<size_t>(k)]);
      if (s > theta * std::sqrt(self[static_cast<size_t>(i)] * self[static_cast<size_t>(j)])) {
        scol.push_back(j);
        sval.push_back(s);
      }
    }
    srow[static_cast<size_t>(i + 1)] = static_cast<int>(scol.size());
  }
  std::vector<int> agg(static_cast<size_t>(n), -1);
  count = 0;
  auto begin = [&](int i) { return srow[static_cast<size_t>(i)]; };
  auto end = [&](int i) { return srow[static_cast<size_t>(i + 1)]; };
  // 1: a node whose strong neighbours are all free starts an aggregate with them
  for (int i = 0; i < n; ++i) {
    if (agg[static_cast<size_t>(i)] >= 0 || begin(i) == end(i)) continue;
    bool free = true;
    for (int k = begin(i); k < end(i) && free; ++k) free = agg[static_cast<size_t>(scol[static_cast<size_t>(k)])] < 0;
    if (!free) continue;
    agg[static_cast<size_t>(i)] = count;
    for (int k = begin(i); k < end(i); ++k) agg[static_cast<size_t>(scol[static_cast<size_t>(k)])] = count;
    ++count;
  }
  // 2: the rest join the first pass's aggregate they are most strongly tied to
  const std::vector<int> first = agg;
  for (int i = 0; i < n; ++i) {
    if (agg[static_cast<size_t>(i)] >= 0) continue;
    double best = 0;
    for (int k = begin(i); k < end(i); ++k) {
      const int a = first[static_cast<size_t>(scol[static_cast<size_t>(k)])];
      if (a >= 0 && sval[static_cast<size_t>(k)] > best) {
        best = sval[static_cast<size_t>(k)];
        agg[static_cast<size_t>(i)] = a;
      }
    }
  }
  // 3: what is left with strong ties forms aggregates with its free strong neighbours
  for (int i = 0; i < n; ++i) {
    if (agg[static_cast<size_t>(i)] >= 0 || begin(i) == end(i)) continue;
    agg[static_cast<size_t>(i)] = count;
    for (int k = begin(i); k < end(i); ++k)
      if (agg[static_cast<size_t>(scol[static_cast<size_t>(k)])] < 0) agg[static_cast<size_t>(scol[static_cast<size_t>(k)])] = count;
    ++count;
  }
  return agg;
}

/// ρ(D⁻¹ A_s) of the scalar matrix A_s (block traces / 3), by 20 power iterations on
/// D^{-1/2} A_s D^{-1/2} from a fixed start.
double spectral_radius(const BlockRows& A, const std::vector<double>& as, const std::vector<double>& d) {
  const int n = A.n;
  std::vector<double> s(static_cast<size_t>(n)), v(static_cast<size_t>(n)), w(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) {
    s[static_cast<size_t>(i)] = 1.0 / std::sqrt(d[static_cast<size_t>(i)]);
    v[static_cast<size_t>(i)] = 1.0 + 0.37 * std::sin(1.3 * double(i));
  }
  double rho = 0;
  for (int it = 0; it < 20; ++it) {
    double norm = 0;
    for (double t : v) norm += t * t;
    norm = std::sqrt(norm);
    for (double& t : v) t /= norm;
    rho = 0;
    for (int i = 0; i < n; ++i) {
      double acc = 0;
      for (int k = A.row[static_cast<size_t>(i)]; k < A.row[static_cast<size_t>(i + 1)]; ++k) {
        const int j = A.col[static_cast<size_t>(k)];
        acc += as[static_cast<size_t>(k)] * s[static_cast<size_t>(j)] * v[static_cast<size_t>(j)];
      }
      w[static_cast<size_t>(i)] = s[static_cast<size_t>(i)] * acc;
      rho += v[static_cast<size_t>(i)] * w[static_cast<size_t>(i)];
    }
    v.swap(w);
  }
  return rho;
}

/// y_i (+)= Σ_J W(i, J) x_J over 3-vectors, W a scalar CSR matrix.
template <bool kAdd>
void times3(const std::vector<int>& row, const std::vector<int>& col, const std::vector<double>& val,
            const double* x, double* y) {
  const int n = static_cast<int>(row.size()) - 1;
  for (int i = 0; i < n; ++i) {
    double s0 = 0, s1 = 0, s2 = 0;
    for (int k = row[static_cast<size_t>(i)]; k < row[static_cast<size_t>(i + 1)]; ++k) {
      const double w = val[static_cast<size_t>(k)];
      const double* xj = x + 3 * col[static_cast<size_t>(k)];
      s0 += w * xj[0];
      s1 += w * xj[1];
      s2 += w * xj[2];
    }
    if (kAdd) {
      y[3 * i] += s0, y[3 * i + 1] += s1, y[3 * i + 2] += s2;
    } else {
      y[3 * i] = s0, y[3 * i + 1] = s1, y[3 * i + 2] = s2;
    }
  }
}

/// s −= A x for a row-major 3×3 block A and a 3-vector x (the Gauss–Seidel sweeps' inner step).
inline void subtract_block_times(const double* a, const double* x, double& s0, double& s1, double& s2) {
  s0 -= a[0] * x[0] + a[1] * x[1] + a[2] * x[2];
  s1 -= a[3] * x[0] + a[4] * x[1] + a[5] * x[2];
  s2 -= a[6] * x[0] + a[7] * x[1] + a[8] * x[2];
}

/// out = D s for a row-major 3×3 block D.
inline void block_times(const double* d, double s0, double s1, double s2, double* out) {
  out[0] = d[0] * s0 + d[1] * s1 + d[2] * s2;
  out[1] = d[3] * s0 + d[4] * s1 + d[5] * s2;
  out[2] = d[6] * s0 + d[7] * s1 + d[8] * s2;
}

}  // namespace

bool SmoothedAggregationAmg::setup(const SparseRows& A, const AmgOptions& o) {
  ready_ = false;
  levels_.clear();
  levels_.emplace_back();
  to_blocks(A, levels_[0].A);
  while (static_cast<int>(levels_.size()) < o.max_levels && 3 * levels_.back().A.n > o.coarse_size) {
    Level& L = levels_.back();
    const BlockRows& F = L.A;
    const int n = F.n;
    int na = 0;
    const std::vector<int> agg = aggregate(F, o.strength, na);
    if (na == 0 || na >= n) break;
    std::vector<int> size(static_cast<size_t>(na), 0);
    for (int a : agg)
      if (a >= 0) ++size[static_cast<size_t>(a)];
    // the scalar filtered matrix and its diagonal
    std::vector<double> as(F.col.size()), d(static_cast<size_t>(n));
    for (size_t k = 0; k < F.col.size(); ++k) as[k] = (F.val[9 * k] + F.val[9 * k + 4] + F.val[9 * k + 8]) / 3.0;
    bool positive = true;
    for (int i = 0; i < n; ++i) {
      d[static_cast<size_t>(i)] = as[static_cast<size_t>(F.diag[static_cast<size_t>(i)])];
      positive = positive && d[static_cast<size_t>(i)] > 0;
    }
    if (!positive) return false;
    const double omega = (4.0 / 3.0) / spectral_radius(F, as, d);
    // P = (I − ω D⁻¹ A_s) P_tent, row by row (columns sorted)
    L.prow.assign(static_cast<size_t>(n + 1), 0);
    L.pcol.clear();
    L.pval.clear();
    std::vector<std::pair<int, double>> entries;
    for (int i = 0; i < n; ++i) {
      entries.clear();
      const double f = omega / d[static_cast<size_t>(i)];
      for (int k = F.row[static_cast<size_t>(i)]; k < F.row[static_cast<size_t>(i + 1)]; ++k) {
        const int j = F.col[static_cast<size_t>(k)];
        const int a = agg[static_cast<size_t>(j)];
        if (a < 0) continue;
        const double t = 1.0 / std::sqrt(double(size[static_cast<size_t>(a)]));
        entries.emplace_back(a, (j == i ? t : 0.0) - f * as[static_cast<size_t>(k)] * t);
      }
      std::sort(entries.begin(), entries.end(),
                [](const auto& x, const auto& y) { return x.first < y.first; });
      for (size_t q = 0; q < entries.size(); ++q) {
        if (q > 0 && entries[q].first == entries[q - 1].first) {
          L.pval.back() += entries[q].second;
          continue;
        }
        L.pcol.push_back(entries[q].first);
        L.pval.push_back(entries[q].second);
      }
      L.prow[static_cast<size_t>(i + 1)] = static_cast<int>(L.pcol.size());
    }
    // R = Pᵀ
    L.rrow.assign(static_cast<size_t>(na + 1), 0);
    for (int c : L.pcol) ++L.rrow[static_cast<size_t>(c + 1)];
    for (int a = 0; a < na; ++a) L.rrow[static_cast<size_t>(a + 1)] += L.rrow[static_cast<size_t>(a)];
    L.rcol.resize(L.pcol.size());
    L.rval.resize(L.pcol.size());
    std::vector<int> fill(L.rrow.begin(), L.rrow.end() - 1);
    for (int i = 0; i < n; ++i)
      for (int k = L.prow[static_cast<size_t>(i)]; k < L.prow[static_cast<size_t>(i + 1)]; ++k) {
        const int at = fill[static_cast<size_t>(L.pcol[static_cast<size_t>(k)])]++;
        L.rcol[static_cast<size_t>(at)] = i;
        L.rval[static_cast<size_t>(at)] = L.pval[static_cast<size_t>(k)];
      }
    levels_.emplace_back();
    levels_.back().A.n = na;
    galerkin(levels_.size() - 2);
  }
  return factor();
}

bool SmoothedAggregationAmg::refresh(const SparseRows& A, bool with_products) {
  if (levels_.empty()) return false;
  const bool coarse_ok = ready_;
  to_blocks(A, levels_[0].A);
  if (with_products || levels_.size() == 1) return products();
  ready_ = coarse_ok && invert_diagonal(levels_[0]);
  return ready_;
}

bool SmoothedAggregationAmg::invert_diagonal(Level& L) {
  L.dinv.resize(9 * static_cast<size_t>(L.A.n));
  bool ok = true;
  for (int i = 0; i < L.A.n; ++i) {
    const int k = L.A.diag[static_cast<size_t>(i)];
    if (k < 0) return false;
    const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> a(&L.A.val[9 * static_cast<size_t>(k)]);
    ok = ok && a(0, 0) > 0 && a(1, 1) > 0 && a(2, 2) > 0;
    Eigen::Map<Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(&L.dinv[9 * static_cast<size_t>(i)]) = a.inverse();
  }
  const size_t m = 3 * static_cast<size_t>(L.A.n);
  L.x.resize(m), L.b.resize(m), L.res.resize(m);
  return ok;
}

void SmoothedAggregationAmg::galerkin(size_t l) {
  {
    const Level& F = levels_[l];
    BlockRows& C = levels_[l + 1].A;
    // C_IJ = Σ_i R_Ii Σ_j A_ij Σ_J P_jJ: a row of C at a time into a dense accumulator
    const int nc = C.n;
    std::vector<double> acc(9 * static_cast<size_t>(nc), 0.0);
    std::vector<int> seen(static_cast<size_t>(nc), -1), cols;
    C.row.assign(static_cast<size_t>(nc + 1), 0);
    C.col.clear();
    C.val.clear();
    C.diag.assign(static_cast<size_t>(nc), -1);
    for (int I = 0; I < nc; ++I) {
      cols.clear();
      for (int kr = F.rrow[static_cast<size_t>(I)]; kr < F.rrow[static_cast<size_t>(I + 1)]; ++kr) {
        const int i = F.rcol[static_cast<size_t>(kr)];
        const double wi = F.rval[static_cast<size_t>(kr)];
        for (int ka = F.A.row[static_cast<size_t>(i)]; ka < F.A.row[static_cast<size_t>(i + 1)]; ++ka) {
          const int j = F.A.col[static_cast<size_t>(ka)];
          const double* a = &F.A.val[9 * static_cast<size_t>(ka)];
          for (int kp = F.prow[static_cast<size_t>(j)]; kp < F.prow[static_cast<size_t>(j + 1)]; ++kp) {
            const int J = F.pcol[static_cast<size_t>(kp)];
            if (seen[static_cast<size_t>(J)] != I) {
              seen[static_cast<size_t>(J)] = I;
              cols.push_back(J);
            }
            const double w = wi * F.pval[static_cast<size_t>(kp)];
            double* c = &acc[9 * static_cast<size_t>(J)];
            for (int q = 0; q < 9; ++q) c[q] += w * a[q];
          }
        }
      }
      std::sort(cols.begin(), cols.end());
      for (int J : cols) {
        if (J == I) C.diag[static_cast<size_t>(I)] = static_cast<int>(C.col.size());
        C.col.push_back(J);
        double* c = &acc[9 * static_cast<size_t>(J)];
        C.val.insert(C.val.end(), c, c + 9);
        std::fill(c, c + 9, 0.0);
      }
      C.row[static_cast<size_t>(I + 1)] = static_cast<int>(C.col.size());
    }
  }
}

bool SmoothedAggregationAmg::products() {
  ready_ = false;
  for (size_t l = 0; l + 1 < levels_.size(); ++l) galerkin(l);
  return factor();
}

bool SmoothedAggregationAmg::factor() {
  bool ok = true;
  for (size_t l = 0; l + 1 < levels_.size(); ++l) ok = ok && invert_diagonal(levels_[l]);
  // the coarsest level: a dense Cholesky factor L Lᵀ by plain loops
  Level& K = levels_.back();
  const Eigen::Index nc = 3 * static_cast<Eigen::Index>(K.A.n);
  K.x.resize(static_cast<size_t>(nc)), K.b.resize(static_cast<size_t>(nc)), K.res.resize(static_cast<size_t>(nc));
  coarse_.setZero(nc, nc);
  for (int I = 0; I < K.A.n; ++I)
    for (int k = K.A.row[static_cast<size_t>(I)]; k < K.A.row[static_cast<size_t>(I + 1)]; ++k)
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c)
          coarse_(3 * I + r, 3 * K.A.col[static_cast<size_t>(k)] + c) = K.A.val[9 * static_cast<size_t>(k) + 3 * r + c];
  double* a = coarse_.data();  // column-major; the factor in the lower triangle
  for (Eigen::Index j = 0; j < nc && ok; ++j) {
    double d = a[j + nc * j];
    for (Eigen::Index k = 0; k < j; ++k) d -= a[j + nc * k] * a[j + nc * k];
    if (!(d > 0)) {
      ok = false;
      break;
    }
    d = std::sqrt(d);
    a[j + nc * j] = d;
    for (Eigen::Index i = j + 1; i < nc; ++i) {
      double s = a[i + nc * j];
      for (Eigen::Index k = 0; k < j; ++k) s -= a[i + nc * k] * a[j + nc * k];
      a[i + nc * j] = s / d;
    }
  }
  ready_ = ok;
  return ready_;
}

double SmoothedAggregationAmg::operator_complexity() const {
  double s = 0;
  for (const Level& L : levels_) s += double(L.A.col.size());
  return levels_.empty() ? 0.0 : s / double(levels_[0].A.col.size());
}

void SmoothedAggregationAmg::cycle(size_t l) const {
  const Level& L = levels_[l];
  double* xx = L.x.data();
  const double* bb = L.b.data();
  if (l + 1 == levels_.size()) {
    const Eigen::Index nc = coarse_.rows();
    const double* a = coarse_.data();
    for (Eigen::Index i = 0; i < nc; ++i) {  // L y = b
      double s = bb[i];
      for (Eigen::Index k = 0; k < i; ++k) s -= a[i + nc * k] * xx[k];
      xx[i] = s / a[i + nc * i];
    }
    for (Eigen::Index i = nc - 1; i >= 0; --i) {  // Lᵀ x = y
      double s = xx[i];
      for (Eigen::Index k = i + 1; k < nc; ++k) s -= a[k + nc * i] * xx[k];
      xx[i] = s / a[i + nc * i];
    }
    return;
  }
  double* rr = L.res.data();
  const int nb = L.A.n;
  const int* br = L.A.row.data();
  const int* bc = L.A.col.data();
  const double* bv = L.A.val.data();
  const double* di = L.dinv.data();
  // The forward sweep from zero sees only the blocks left of the diagonal, and leaves the
  // residual −Σ_{j>i} A_ij x_j, taken in a second pass.
  for (int i = 0; i < nb; ++i) {
    double s0 = bb[3 * i], s1 = bb[3 * i + 1], s2 = bb[3 * i + 2];
    for (int k = br[i]; k < br[i + 1]; ++k) {
      const int j = bc[k];
      if (j >= i) break;  // columns sorted; x_j = 0 from i on
      subtract_block_times(bv + 9 * k, xx + 3 * j, s0, s1, s2);
    }
    block_times(di + 9 * i, s0, s1, s2, xx + 3 * i);
  }
  for (int i = 0; i < nb; ++i) {
    double s0 = 0, s1 = 0, s2 = 0;
    for (int k = br[i + 1] - 1; k >= br[i]; --k) {
      const int j = bc[k];
      if (j <= i) break;
      subtract_block_times(bv + 9 * k, xx + 3 * j, s0, s1, s2);
    }
    rr[3 * i] = s0, rr[3 * i + 1] = s1, rr[3 * i + 2] = s2;
  }
  const Level& C = levels_[l + 1];
  times3<false>(L.rrow, L.rcol, L.rval, rr, C.b.data());
  cycle(l + 1);
  times3<true>(L.prow, L.pcol, L.pval, C.x.data(), xx);
  for (int i = nb - 1; i >= 0; --i) {  // backward block Gauss–Seidel
    double s0 = bb[3 * i], s1 = bb[3 * i + 1], s2 = bb[3 * i + 2];
    for (int k = br[i]; k < br[i + 1]; ++k) {
      const int j = bc[k];
      if (j == i) continue;
      subtract_block_times(bv + 9 * k, xx + 3 * j, s0, s1, s2);
    }
    block_times(di + 9 * i, s0, s1, s2, xx + 3 * i);
  }
}

void SmoothedAggregationAmg::apply(const double* r, double* z) const {
  const Level& L = levels_[0];
  std::copy(r, r + 3 * L.A.n, L.b.begin());
  cycle(0);
  std::copy(L.x.begin(), L.x.end(), z);
}

}  // namespace balloon::detail
