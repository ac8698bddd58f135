#include "physics/multigrid.hpp"

#include <Eigen/LU>
#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace balloon::detail {
namespace {

/// Nodes of a level: node k owns the unknowns offset[k] .. offset[k+1] − 1.
struct Nodes {
  std::vector<int> offset;  // #nodes + 1
  std::vector<int> of;      // node of each unknown
  int count() const { return static_cast<int>(offset.size()) - 1; }
};

Nodes nodes_from_sizes(const std::vector<int>& sizes) {
  Nodes N;
  N.offset.assign(sizes.size() + 1, 0);
  for (size_t k = 0; k < sizes.size(); ++k) N.offset[k + 1] = N.offset[k] + sizes[k];
  N.of.resize(static_cast<size_t>(N.offset.back()));
  for (size_t k = 0; k < sizes.size(); ++k)
    for (int q = N.offset[k]; q < N.offset[k + 1]; ++q) N.of[static_cast<size_t>(q)] = static_cast<int>(k);
  return N;
}

/// Aggregates of the nodes from the strong connections of A (see multigrid.hpp); −1: none.
std::vector<int> aggregate(const SparseRows& A, const Nodes& N, double theta, int& count) {
  const int nn = N.count();
  // block norms² per node pair, rows of node pairs in the order met
  std::vector<std::vector<std::pair<int, double>>> adj(static_cast<size_t>(nn));
  std::vector<double> self(static_cast<size_t>(nn), 0.0);
  std::vector<int> slot(static_cast<size_t>(nn), -1);
  for (int I = 0; I < nn; ++I) {
    auto& row = adj[static_cast<size_t>(I)];
    for (int q = N.offset[I]; q < N.offset[I + 1]; ++q)
      for (SparseRows::InnerIterator it(A, q); it; ++it) {
        const int J = N.of[static_cast<size_t>(it.col())];
        const double v2 = it.value() * it.value();
        if (J == I) {
          self[static_cast<size_t>(I)] += v2;
          continue;
        }
        int& s = slot[static_cast<size_t>(J)];
        if (s < 0) {
          s = static_cast<int>(row.size());
          row.emplace_back(J, 0.0);
        }
        row[static_cast<size_t>(s)].second += v2;
      }
    for (const auto& [J, v] : row) slot[static_cast<size_t>(J)] = -1;
  }
  // keep the strong ones: |A_IJ|_F > θ sqrt(|A_II|_F |A_JJ|_F)
  for (int I = 0; I < nn; ++I) {
    auto& row = adj[static_cast<size_t>(I)];
    std::vector<std::pair<int, double>> strong;
    for (const auto& [J, v] : row) {
      const double s = std::sqrt(v), ref = theta * std::sqrt(std::sqrt(self[static_cast<size_t>(I)]) *
                                                             std::sqrt(self[static_cast<size_t>(J)]));
      if (s > ref) strong.emplace_back(J, s);
    }
    std::sort(strong.begin(), strong.end());
    row.swap(strong);
  }
  std::vector<int> agg(static_cast<size_t>(nn), -1);
  count = 0;
  // 1: a node whose strong neighbours are all free starts an aggregate with them
  for (int I = 0; I < nn; ++I) {
    const auto& row = adj[static_cast<size_t>(I)];
    if (agg[static_cast<size_t>(I)] >= 0 || row.empty()) continue;
    bool free = true;
    for (const auto& [J, s] : row) free = free && agg[static_cast<size_t>(J)] < 0;
    if (!free) continue;
    agg[static_cast<size_t>(I)] = count;
    for (const auto& [J, s] : row) agg[static_cast<size_t>(J)] = count;
    ++count;
  }
  // 2: the rest join the first pass's aggregate they are most strongly tied to
  const std::vector<int> first = agg;
  for (int I = 0; I < nn; ++I) {
    if (agg[static_cast<size_t>(I)] >= 0) continue;
    double best = 0;
    for (const auto& [J, s] : adj[static_cast<size_t>(I)])
      if (first[static_cast<size_t>(J)] >= 0 && s > best) {
        best = s;
        agg[static_cast<size_t>(I)] = first[static_cast<size_t>(J)];
      }
  }
  // 3: what is left with strong ties forms aggregates with its free strong neighbours
  for (int I = 0; I < nn; ++I) {
    const auto& row = adj[static_cast<size_t>(I)];
    if (agg[static_cast<size_t>(I)] >= 0 || row.empty()) continue;
    agg[static_cast<size_t>(I)] = count;
    for (const auto& [J, s] : row)
      if (agg[static_cast<size_t>(J)] < 0) agg[static_cast<size_t>(J)] = count;
    ++count;
  }
  return agg;
}

/// y = A x (or y += A x), a plain loop over the rows: Eigen's own product takes OpenMP threads
/// for large matrices, and this runs on the caller's thread only.
template <bool kAdd>
void times(const SparseRows& A, const double* x, double* y) {
  const int* outer = A.outerIndexPtr();
  const int* inner = A.innerIndexPtr();
  const double* val = A.valuePtr();
  for (Eigen::Index q = 0; q < A.rows(); ++q) {
    double s = 0;
    for (int k = outer[q]; k < outer[q + 1]; ++k) s += val[k] * x[inner[k]];
    y[q] = kAdd ? y[q] + s : s;
  }
}

/// ρ(D⁻¹ A) estimated by 20 power iterations on D^{-1/2} A D^{-1/2} from a fixed start.
double spectral_radius(const SparseRows& A, const Eigen::VectorXd& inv_diag) {
  const Eigen::VectorXd s = inv_diag.cwiseSqrt();
  Eigen::VectorXd v(A.rows());
  for (Eigen::Index q = 0; q < v.size(); ++q) v(q) = 1.0 + 0.37 * std::sin(1.3 * double(q));
  double rho = 0;
  for (int it = 0; it < 20; ++it) {
    v /= v.norm();
    const Eigen::VectorXd sv = s.cwiseProduct(v);
    Eigen::VectorXd w(v.size());
    times<false>(A, sv.data(), w.data());
    w = s.cwiseProduct(w);
    rho = v.dot(w);
    v = w;
  }
  return rho;
}

Eigen::VectorXd inverse_diagonal(const SparseRows& A) {
  Eigen::VectorXd d(A.rows());
  for (Eigen::Index q = 0; q < A.rows(); ++q) {
    const double a = A.coeff(q, q);
    d(q) = a > 0 ? 1.0 / a : 0.0;
  }
  return d;
}

}  // namespace

bool SmoothedAggregationAmg::setup(const SparseRows& A, const double* positions, const AmgOptions& o0) {
  AmgOptions o = o0;  // DEV ONLY
  if (const char* v = std::getenv("BALLOON_DEV_AMG_THETA")) o.strength = std::atof(v);
  if (const char* v = std::getenv("BALLOON_DEV_AMG_ROT")) o.rotations = std::atoi(v) != 0;
  if (const char* v = std::getenv("BALLOON_DEV_AMG_COARSE")) o.coarse_size = std::atoi(v);
  if (const char* v = std::getenv("BALLOON_DEV_AMG_SMOOTHP")) o.smooth_prolongator = std::atoi(v) != 0;
  if (const char* v = std::getenv("BALLOON_DEV_AMG_LEVELS")) o.max_levels = std::atoi(v);
  if (std::getenv("BALLOON_DEV_AMG_VERBOSE")) {
    static int once = 0;
    if (once++ < 3) std::fprintf(stderr, "amg setup n=%ld\n", long(A.rows()));
  }
  ready_ = false;
  levels_.clear();
  levels_.emplace_back();
  levels_[0].A = A;
  const int n = static_cast<int>(A.rows() / 3);
  Nodes N = nodes_from_sizes(std::vector<int>(static_cast<size_t>(n), 3));
  const int nb = o.rotations ? 6 : 3;
  Eigen::MatrixXd B;  // near-null space of the current level (its rows), beyond the finest
  while (static_cast<int>(levels_.size()) < o.max_levels && levels_.back().A.rows() > o.coarse_size) {
    Level& L = levels_.back();
    L.inv_diag = inverse_diagonal(L.A);
    int na = 0;
    const std::vector<int> agg = aggregate(L.A, N, o.strength, na);
    if (na == 0) break;
    std::vector<std::vector<int>> members(static_cast<size_t>(na));
    for (int I = 0; I < N.count(); ++I)
      if (agg[static_cast<size_t>(I)] >= 0) members[static_cast<size_t>(agg[static_cast<size_t>(I)])].push_back(I);
    // tentative prolongator, aggregate by aggregate
    std::vector<Eigen::Triplet<double, int>> tp;
    std::vector<int> sizes(static_cast<size_t>(na));
    std::vector<Eigen::MatrixXd> coarse_rows(static_cast<size_t>(na));
    int col = 0;
    for (int a = 0; a < na; ++a) {
      const auto& mem = members[static_cast<size_t>(a)];
      int m = 0;
      for (int I : mem) m += N.offset[I + 1] - N.offset[I];
      Eigen::MatrixXd Ba(m, nb);
      if (levels_.size() == 1) {
        Eigen::Vector3d c = Eigen::Vector3d::Zero();
        for (int I : mem) c += Eigen::Vector3d(positions + 3 * I);
        c /= double(mem.size());
        int row = 0;
        for (int I : mem) {
          const Eigen::Vector3d r = Eigen::Vector3d(positions + 3 * I) - c;
          Ba.block(row, 0, 3, 3).setIdentity();
          if (nb == 6) {  // ω × r for ω = e_x, e_y, e_z
            Ba.block(row, 3, 3, 3) << 0, r.z(), -r.y(), -r.z(), 0, r.x(), r.y(), -r.x(), 0;
          }
          row += 3;
        }
      } else {
        int row = 0;
        for (int I : mem) {
          const int d = N.offset[I + 1] - N.offset[I];
          Ba.middleRows(row, d) = B.middleRows(N.offset[I], d);
          row += d;
        }
      }
      Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(Ba);
      qr.setThreshold(1e-8);
      const int r = static_cast<int>(qr.rank());
      const Eigen::MatrixXd Q = qr.householderQ() * Eigen::MatrixXd::Identity(m, r);
      coarse_rows[static_cast<size_t>(a)] = Q.transpose() * Ba;
      sizes[static_cast<size_t>(a)] = r;
      int row = 0;
      for (int I : mem)
        for (int q = N.offset[I]; q < N.offset[I + 1]; ++q, ++row)
          for (int k = 0; k < r; ++k) tp.emplace_back(q, col + k, Q(row, k));
      col += r;
    }
    if (col == 0 || col >= L.A.rows()) break;
    SparseRows Pt(L.A.rows(), col);
    Pt.setFromTriplets(tp.begin(), tp.end());
    if (o.smooth_prolongator) {
      const double omega = (4.0 / 3.0) / spectral_radius(L.A, L.inv_diag);
      const SparseRows DA = L.inv_diag.asDiagonal() * L.A;
      L.P = Pt - omega * SparseRows(DA * Pt);
    } else {
      L.P = Pt;
    }
    L.R = L.P.transpose();
    B.resize(col, nb);
    int row = 0;
    for (int a = 0; a < na; ++a) {
      B.middleRows(row, sizes[static_cast<size_t>(a)]) = coarse_rows[static_cast<size_t>(a)];
      row += sizes[static_cast<size_t>(a)];
    }
    N = nodes_from_sizes(sizes);
    const SparseRows AP = L.A * L.P;
    Level next;
    next.A = L.R * AP;
    levels_.push_back(std::move(next));
  }
  const bool ok = galerkin();
  if (std::getenv("BALLOON_DEV_AMG_VERBOSE")) {
    static int once = 0;
    if (once++ < 3) {
      for (const Level& L : levels_) std::fprintf(stderr, "  level %ld nnz %ld\n", long(L.A.rows()), long(L.A.nonZeros()));
      std::fprintf(stderr, "  ok %d complexity %.2f\n", int(ok), operator_complexity());
    }
  }
  return ok;
}

bool SmoothedAggregationAmg::refresh(const SparseRows& A, bool products) {
  if (levels_.empty()) return false;
  levels_[0].A = A;
  if (products || levels_.size() == 1) return galerkin();
  const bool coarse_ok = ready_;
  fine_blocks();
  ready_ = coarse_ok && (levels_[0].inv_diag.array() > 0).all();
  return ready_;
}

bool SmoothedAggregationAmg::galerkin() {
  ready_ = false;
  for (size_t l = 0; l + 1 < levels_.size(); ++l) {
    Level& L = levels_[l];
    if (l > 0 || L.inv_diag.size() != L.A.rows() || true) L.inv_diag = inverse_diagonal(L.A);
    const SparseRows AP = L.A * L.P;
    levels_[l + 1].A = L.R * AP;
  }
  for (Level& L : levels_) {
    L.x.resize(L.A.rows());
    L.b.resize(L.A.rows());
    L.res.resize(L.A.rows());
  }
  levels_.back().inv_diag = inverse_diagonal(levels_.back().A);
  fine_blocks();

  // the coarsest level: a dense Cholesky factor L Lᵀ by plain loops (Eigen's blocked one may
  // take OpenMP threads)
  {
    coarse_ = Eigen::MatrixXd(levels_.back().A);
    const Eigen::Index nc = coarse_.rows();
    double* a = coarse_.data();  // column-major; the factor in the lower triangle
    ready_ = true;
    for (Eigen::Index j = 0; j < nc && ready_; ++j) {
      double d = a[j + nc * j];
      for (Eigen::Index k = 0; k < j; ++k) d -= a[j + nc * k] * a[j + nc * k];
      if (!(d > 0)) {
        ready_ = false;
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
  }
  for (Level& L : levels_) ready_ = ready_ && (L.inv_diag.array() > 0).all();
  return ready_;
}


void SmoothedAggregationAmg::fine_blocks() {
    // the finest level's 3x3 blocks: its off-diagonal blocks by block row, its inverted
    // diagonal blocks (each block row's three rows share one pattern)
    Level& L = levels_[0];
    if (levels_.size() < 2) return;
    L.inv_diag = inverse_diagonal(L.A);
    const int nb = static_cast<int>(L.A.rows() / 3);
    const int* outer = L.A.outerIndexPtr();
    const int* inner = L.A.innerIndexPtr();
    const double* val = L.A.valuePtr();
    L.brow.assign(static_cast<size_t>(nb + 1), 0);
    L.bcol.clear();
    L.bval.clear();
    L.dinv.resize(static_cast<size_t>(9 * nb));
    for (int i = 0; i < nb; ++i) {
      const int k0 = outer[3 * i], len = outer[3 * i + 1] - k0;
      for (int t = 0; t < len; t += 3) {
        const int j = inner[k0 + t] / 3;
        Eigen::Matrix<double, 3, 3, Eigen::RowMajor> a;
        for (int r = 0; r < 3; ++r)
          for (int c = 0; c < 3; ++c) a(r, c) = val[outer[3 * i + r] + t + c];
        if (j == i) {
          Eigen::Map<Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(L.dinv.data() + 9 * i) = a.inverse();
          continue;
        }
        L.bcol.push_back(j);
        L.bval.insert(L.bval.end(), a.data(), a.data() + 9);
      }
      L.brow[static_cast<size_t>(i + 1)] = static_cast<int>(L.bcol.size());
    }
}

double SmoothedAggregationAmg::operator_complexity() const {
  double s = 0;
  for (const Level& L : levels_) s += double(L.A.nonZeros());
  return levels_.empty() ? 0.0 : s / double(levels_[0].A.nonZeros());
}

void SmoothedAggregationAmg::cycle(size_t l) const {
  const Level& L = levels_[l];
  Eigen::VectorXd& x = L.x;
  const Eigen::VectorXd& b = L.b;
  if (l + 1 == levels_.size()) {
    const Eigen::Index nc = coarse_.rows();
    const double* a = coarse_.data();
    x = b;
    double* y = x.data();
    for (Eigen::Index i = 0; i < nc; ++i) {  // L y = b
      double s = y[i];
      for (Eigen::Index k = 0; k < i; ++k) s -= a[i + nc * k] * y[k];
      y[i] = s / a[i + nc * i];
    }
    for (Eigen::Index i = nc - 1; i >= 0; --i) {  // Lᵀ x = y
      double s = y[i];
      for (Eigen::Index k = i + 1; k < nc; ++k) s -= a[k + nc * i] * y[k];
      y[i] = s / a[i + nc * i];
    }
    return;
  }
  double* xx = x.data();
  const double* bb = b.data();
  double* rr = L.res.data();
  if (!L.brow.empty()) {
    // 3x3 blocks: block Gauss–Seidel. The forward sweep from zero sees only the blocks left of
    // the diagonal, and leaves the residual −Σ_{j>i} A_ij x_j, taken in a second pass.
    const int nb = static_cast<int>(L.brow.size()) - 1;
    const int* br = L.brow.data();
    const int* bc = L.bcol.data();
    const double* bv = L.bval.data();
    const double* di = L.dinv.data();
    for (int i = 0; i < nb; ++i) {
      double s0 = bb[3 * i], s1 = bb[3 * i + 1], s2 = bb[3 * i + 2];
      for (int k = br[i]; k < br[i + 1]; ++k) {
        const int j = bc[k];
        if (j > i) break;  // columns sorted; x_j = 0 beyond i
        const double* a = bv + 9 * k;
        const double* xj = xx + 3 * j;
        s0 -= a[0] * xj[0] + a[1] * xj[1] + a[2] * xj[2];
        s1 -= a[3] * xj[0] + a[4] * xj[1] + a[5] * xj[2];
        s2 -= a[6] * xj[0] + a[7] * xj[1] + a[8] * xj[2];
      }
      const double* d = di + 9 * i;
      xx[3 * i] = d[0] * s0 + d[1] * s1 + d[2] * s2;
      xx[3 * i + 1] = d[3] * s0 + d[4] * s1 + d[5] * s2;
      xx[3 * i + 2] = d[6] * s0 + d[7] * s1 + d[8] * s2;
    }
    for (int i = 0; i < nb; ++i) {
      double s0 = 0, s1 = 0, s2 = 0;
      for (int k = br[i]; k < br[i + 1]; ++k) {
        const int j = bc[k];
        if (j <= i) continue;
        const double* a = bv + 9 * k;
        const double* xj = xx + 3 * j;
        s0 -= a[0] * xj[0] + a[1] * xj[1] + a[2] * xj[2];
        s1 -= a[3] * xj[0] + a[4] * xj[1] + a[5] * xj[2];
        s2 -= a[6] * xj[0] + a[7] * xj[1] + a[8] * xj[2];
      }
      rr[3 * i] = s0, rr[3 * i + 1] = s1, rr[3 * i + 2] = s2;
    }
    const Level& C = levels_[l + 1];
    times<false>(L.R, rr, C.b.data());
    cycle(l + 1);
    times<true>(L.P, C.x.data(), xx);
    for (int i = nb - 1; i >= 0; --i) {  // backward block Gauss–Seidel
      double s0 = bb[3 * i], s1 = bb[3 * i + 1], s2 = bb[3 * i + 2];
      for (int k = br[i]; k < br[i + 1]; ++k) {
        const double* a = bv + 9 * k;
        const double* xj = xx + 3 * bc[k];
        s0 -= a[0] * xj[0] + a[1] * xj[1] + a[2] * xj[2];
        s1 -= a[3] * xj[0] + a[4] * xj[1] + a[5] * xj[2];
        s2 -= a[6] * xj[0] + a[7] * xj[1] + a[8] * xj[2];
      }
      const double* d = di + 9 * i;
      xx[3 * i] = d[0] * s0 + d[1] * s1 + d[2] * s2;
      xx[3 * i + 1] = d[3] * s0 + d[4] * s1 + d[5] * s2;
      xx[3 * i + 2] = d[6] * s0 + d[7] * s1 + d[8] * s2;
    }
    return;
  }
  const int nr = static_cast<int>(L.A.rows());
  const int* outer = L.A.outerIndexPtr();
  const int* inner = L.A.innerIndexPtr();
  const double* val = L.A.valuePtr();
  const double* id = L.inv_diag.data();
  // forward Gauss–Seidel from zero, the residual, the coarse correction, backward Gauss–Seidel
  x.setZero();
  for (int q = 0; q < nr; ++q) {
    double s = bb[q];
    for (int k = outer[q]; k < outer[q + 1]; ++k) s -= val[k] * xx[inner[k]];
    xx[q] += s * id[q];
  }
  for (int q = 0; q < nr; ++q) {
    double s = bb[q];
    for (int k = outer[q]; k < outer[q + 1]; ++k) s -= val[k] * xx[inner[k]];
    rr[q] = s;
  }
  const Level& C = levels_[l + 1];
  times<false>(L.R, rr, C.b.data());
  cycle(l + 1);
  times<true>(L.P, C.x.data(), xx);
  for (int q = nr - 1; q >= 0; --q) {
    double s = bb[q];
    for (int k = outer[q]; k < outer[q + 1]; ++k) s -= val[k] * xx[inner[k]];
    xx[q] += s * id[q];
  }
}

void SmoothedAggregationAmg::apply(const double* r, double* z) const {
  const Level& L = levels_[0];
  L.b = Eigen::Map<const Eigen::VectorXd>(r, L.A.rows());
  cycle(0);
  Eigen::Map<Eigen::VectorXd>(z, L.A.rows()) = L.x;
}

}  // namespace balloon::detail
