// The banded LU of the scaling study (include/walkrun/verify/scaling.h): the bordered system of (5.46) in the
// sequences' natural order is banded — every row of (I − G) is one local thesis equation coupling waypoints at
// most a few places apart (docs/math.md, "walkrun's form") — so Gaussian elimination with partial pivoting
// inside the band (LAPACK's dgbtf2/dgbtrs, written out) is one forward sweep and one backward sweep over the
// sequences, O(n·kl·(kl + ku)).
#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>

#include "walkrun/verify/scaling.h"

namespace walkrun {

BandedLu::BandedLu(const Eigen::SparseMatrix<double>& a, Eigen::Index lower, Eigen::Index upper)
    : n_(a.rows()), kl_(lower), ku_(upper), ldab_(2 * lower + upper + 1) {
  if (a.rows() != a.cols() || a.rows() == 0 || lower < 0 || upper < 0)
    throw std::invalid_argument("BandedLu: expected a non-empty square matrix and bandwidths ≥ 0, got " +
                                std::to_string(a.rows()) + "×" + std::to_string(a.cols()));
  ab_.assign(static_cast<std::size_t>(n_ * ldab_), 0.0);
  pivots_.assign(static_cast<std::size_t>(n_), 0);
  const Eigen::Index kv = kl_ + ku_;
  for (Eigen::Index j = 0; j < a.outerSize(); ++j)
    for (Eigen::SparseMatrix<double>::InnerIterator it(a, j); it; ++it) {
      const Eigen::Index i = it.row();
      if (i - j > kl_ || j - i > ku_)
        throw std::invalid_argument("BandedLu: entry (" + std::to_string(i) + ", " + std::to_string(j) +
                                    ") outside the band (" + std::to_string(kl_) + ", " + std::to_string(ku_) + ")");
      ab_[static_cast<std::size_t>(kv + i - j + j * ldab_)] += it.value();
    }
}

void BandedLu::factor() {
  const Eigen::Index kv = kl_ + ku_, n = n_, ld = ldab_;
  double* ab = ab_.data();
  auto at = [ab, kv, ld](Eigen::Index i, Eigen::Index j) -> double& { return ab[kv + i - j + j * ld]; };
  Eigen::Index ju = 0;  // the last column touched by the row interchanges so far
  for (Eigen::Index j = 0; j < n; ++j) {
    const Eigen::Index km = std::min(kl_, n - 1 - j);
    Eigen::Index jp = 0;
    double best = std::abs(at(j, j));
    for (Eigen::Index p = 1; p <= km; ++p)
      if (std::abs(at(j + p, j)) > best) {
        best = std::abs(at(j + p, j));
        jp = p;
      }
    pivots_[static_cast<std::size_t>(j)] = j + jp;
    if (!(best > 0.0))
      throw std::runtime_error("BandedLu: zero pivot in column " + std::to_string(j) + " (singular matrix)");
    ju = std::max(ju, std::min(j + ku_ + jp, n - 1));
    if (jp != 0)
      for (Eigen::Index c = j; c <= ju; ++c) std::swap(at(j, c), at(j + jp, c));
    const double inv = 1.0 / at(j, j);
    double* l = &at(j + 1, j);  // the multipliers of column j are contiguous below the diagonal
    for (Eigen::Index p = 0; p < km; ++p) l[p] *= inv;
    for (Eigen::Index c = j + 1; c <= ju; ++c) {
      const double u = at(j, c);
      if (u == 0.0) continue;
      double* col = &at(j + 1, c);
      for (Eigen::Index p = 0; p < km; ++p) col[p] -= l[p] * u;
    }
  }
  factored_ = true;
}

Eigen::MatrixXd BandedLu::solve(const Eigen::MatrixXd& b) const {
  if (!factored_) throw std::logic_error("BandedLu::solve: factor() first");
  if (b.rows() != n_)
    throw std::invalid_argument("BandedLu::solve: expected " + std::to_string(n_) + " right-hand-side rows, got " +
                                std::to_string(b.rows()));
  const Eigen::Index kv = kl_ + ku_, n = n_, ld = ldab_;
  const double* ab = ab_.data();
  auto at = [ab, kv, ld](Eigen::Index i, Eigen::Index j) { return ab[kv + i - j + j * ld]; };
  Eigen::MatrixXd x = b;
  for (Eigen::Index c = 0; c < x.cols(); ++c) {
    double* v = x.col(c).data();
    // L: the interchanges and multipliers in the order they were made.
    for (Eigen::Index j = 0; j + 1 < n; ++j) {
      const Eigen::Index lm = std::min(kl_, n - 1 - j);
      const Eigen::Index l = pivots_[static_cast<std::size_t>(j)];
      if (l != j) std::swap(v[l], v[j]);
      const double vj = v[j];
      for (Eigen::Index p = 1; p <= lm; ++p) v[j + p] -= at(j + p, j) * vj;
    }
    // U: upper bandwidth kl + ku after the interchanges.
    for (Eigen::Index j = n - 1; j >= 0; --j) {
      v[j] /= at(j, j);
      const double vj = v[j];
      for (Eigen::Index r = std::max<Eigen::Index>(0, j - kv); r < j; ++r) v[r] -= at(r, j) * vj;
    }
  }
  return x;
}

std::size_t BandedLu::bytes() const { return ab_.size() * sizeof(double) + pivots_.size() * sizeof(Eigen::Index); }

BandedOrdering banded_ordering(const Eigen::SparseMatrix<double>& a, Eigen::Index natural) {
  const Eigen::Index n = a.rows();
  if (a.rows() != a.cols() || natural < 0 || natural > n)
    throw std::invalid_argument("banded_ordering: expected a square matrix and 0 ≤ natural ≤ " + std::to_string(n));
  // Each extra index e: the natural indices it couples to, through its column (rows i < natural) and its row.
  const Eigen::Index extras = n - natural;
  std::vector<Eigen::Index> lo(static_cast<std::size_t>(extras), natural), hi(static_cast<std::size_t>(extras), -1);
  auto note = [&](Eigen::Index e, Eigen::Index i) {
    if (e < natural || i >= natural) return;
    const auto k = static_cast<std::size_t>(e - natural);
    lo[k] = std::min(lo[k], i);
    hi[k] = std::max(hi[k], i);
  };
  for (Eigen::Index j = 0; j < a.outerSize(); ++j)
    for (Eigen::SparseMatrix<double>::InnerIterator it(a, j); it; ++it) {
      note(j, it.row());  // column j extra, row natural
      note(it.row(), j);  // row extra, column natural
    }
  // Sort keys: natural i at 2i; an extra just after the natural index in the middle of its range (or at the end).
  std::vector<double> key(static_cast<std::size_t>(n));
  for (Eigen::Index i = 0; i < natural; ++i) key[static_cast<std::size_t>(i)] = 2.0 * static_cast<double>(i);
  for (Eigen::Index k = 0; k < extras; ++k) {
    const auto kk = static_cast<std::size_t>(k);
    const Eigen::Index mid = hi[kk] < 0 ? natural : (lo[kk] + hi[kk]) / 2;
    key[static_cast<std::size_t>(natural + k)] = 2.0 * static_cast<double>(mid) + 1.0;
  }
  BandedOrdering out;
  out.perm.resize(static_cast<std::size_t>(n));
  std::iota(out.perm.begin(), out.perm.end(), 0);
  std::stable_sort(out.perm.begin(), out.perm.end(),
                   [&](int p, int q) { return key[static_cast<std::size_t>(p)] < key[static_cast<std::size_t>(q)]; });
  std::vector<Eigen::Index> position(static_cast<std::size_t>(n));
  for (Eigen::Index p = 0; p < n; ++p) position[static_cast<std::size_t>(out.perm[static_cast<std::size_t>(p)])] = p;
  for (Eigen::Index j = 0; j < a.outerSize(); ++j)
    for (Eigen::SparseMatrix<double>::InnerIterator it(a, j); it; ++it) {
      const Eigen::Index d = position[static_cast<std::size_t>(it.row())] - position[static_cast<std::size_t>(j)];
      out.lower = std::max(out.lower, d);
      out.upper = std::max(out.upper, -d);
    }
  return out;
}

Eigen::SparseMatrix<double> permute_symmetric(const Eigen::SparseMatrix<double>& a, const std::vector<int>& perm) {
  const Eigen::Index n = a.rows();
  if (a.rows() != a.cols() || static_cast<Eigen::Index>(perm.size()) != n)
    throw std::invalid_argument("permute_symmetric: expected a square matrix and a permutation of its size");
  std::vector<int> position(perm.size(), -1);
  for (std::size_t p = 0; p < perm.size(); ++p) {
    const int old = perm[p];
    if (old < 0 || old >= n || position[static_cast<std::size_t>(old)] >= 0)
      throw std::invalid_argument("permute_symmetric: not a permutation");
    position[static_cast<std::size_t>(old)] = static_cast<int>(p);
  }
  std::vector<Eigen::Triplet<double>> t;
  t.reserve(static_cast<std::size_t>(a.nonZeros()));
  for (Eigen::Index j = 0; j < a.outerSize(); ++j)
    for (Eigen::SparseMatrix<double>::InnerIterator it(a, j); it; ++it)
      t.emplace_back(position[static_cast<std::size_t>(it.row())], position[static_cast<std::size_t>(j)], it.value());
  Eigen::SparseMatrix<double> out(n, n);
  out.setFromTriplets(t.begin(), t.end());
  return out;
}

}  // namespace walkrun
