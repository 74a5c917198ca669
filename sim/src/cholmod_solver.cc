#include "cholmod_solver.h"

#include <algorithm>
#include <map>
#include <vector>

#include <cholmod.h>

#include "system.h"

namespace fabric::sim {

struct CholmodSolver::Impl {
  struct Block {
    int i, j;           // block row <= block column
    int membrane_slot;  // stored block of (i, j), i <= j, or -1
    int bending_index;  // index of K_b(i, j) in model.bending, or -1
    int pos[9];         // value index of entry (3i + a, 3j + b), or -1 below the diagonal
  };
  cholmod_common common;
  cholmod_sparse* matrix = nullptr;
  cholmod_factor* factor = nullptr;
  std::vector<Block> blocks;
  bool analysed = false;
};

CholmodSolver::CholmodSolver(const Model& model) : impl_(std::make_unique<Impl>()) {
  cholmod_start(&impl_->common);
  impl_->common.print = 0;
  const int nv = model.num_vertices;
  // block pattern: union of membrane and bending neighbours, upper triangle by block
  std::vector<std::map<int, std::pair<int, int>>> columns(nv);  // column j: row i -> (slot, kb)
  for (int i = 0; i < nv; ++i) {
    for (int s = model.pattern.row_start[i]; s < model.pattern.row_start[i + 1]; ++s) {
      const int j = model.pattern.col[s];
      if (i <= j) columns[j].emplace(i, std::make_pair(model.pattern.block[s], -1)).first->second.first = model.pattern.block[s];
    }
    if (model.components.bending) {
      for (int s = model.bending.row_start[i]; s < model.bending.row_start[i + 1]; ++s) {
        const int j = model.bending.col[s];
        if (i <= j) columns[j].emplace(i, std::make_pair(-1, s)).first->second.second = s;
      }
    }
  }
  // count entries per scalar column, then lay them out row-sorted
  const int n = 3 * nv;
  std::vector<int> col_count(n, 0);
  for (int j = 0; j < nv; ++j) {
    for (const auto& [i, ids] : columns[j]) {
      (void)ids;
      for (int b = 0; b < 3; ++b) col_count[3 * j + b] += (i < j) ? 3 : b + 1;
    }
  }
  size_t nnz = 0;
  for (int c : col_count) nnz += c;
  impl_->matrix = cholmod_allocate_sparse(n, n, nnz, /*sorted=*/1, /*packed=*/1, /*stype=*/1,
                                          CHOLMOD_REAL, &impl_->common);
  auto* colp = static_cast<int*>(impl_->matrix->p);
  auto* rowi = static_cast<int*>(impl_->matrix->i);
  colp[0] = 0;
  for (int c = 0; c < n; ++c) colp[c + 1] = colp[c] + col_count[c];
  std::vector<int> fill(colp, colp + n);
  for (int j = 0; j < nv; ++j) {
    for (const auto& [i, ids] : columns[j]) {
      Impl::Block blk{i, j, ids.first, ids.second, {}};
      std::fill(std::begin(blk.pos), std::end(blk.pos), -1);
      impl_->blocks.push_back(blk);
    }
  }
  // rows of a column must ascend: blocks are visited by column j, then by row i ascending
  for (auto& blk : impl_->blocks) {
    for (int b = 0; b < 3; ++b) {
      for (int a = 0; a < 3; ++a) {
        if (blk.i == blk.j && a > b) continue;
        const int c = 3 * blk.j + b;
        blk.pos[3 * a + b] = fill[c];
        rowi[fill[c]++] = 3 * blk.i + a;
      }
    }
  }
}

CholmodSolver::~CholmodSolver() {
  if (impl_->factor) cholmod_free_factor(&impl_->factor, &impl_->common);
  if (impl_->matrix) cholmod_free_sparse(&impl_->matrix, &impl_->common);
  cholmod_finish(&impl_->common);
}

bool CholmodSolver::Solve(const Model& model, State& state) {
  Impl& im = *impl_;
  // values of S A S + (I - S)
  auto* values = static_cast<double*>(im.matrix->x);
  for (const auto& blk : im.blocks) {
    Eigen::Matrix3d a = Eigen::Matrix3d::Zero();
    if (blk.membrane_slot >= 0) a += state.membrane_coeff * state.stiffness_blocks[blk.membrane_slot].topRows<3>();
    if (blk.bending_index >= 0) {
      a.diagonal().array() += state.bending_coeff * model.bending.value[blk.bending_index];
    }
    if (blk.i == blk.j) a.diagonal().array() += model.mass[blk.i];
    const Eigen::Matrix3d si = internal::FilterMatrix(state, blk.i), sj = internal::FilterMatrix(state, blk.j);
    Eigen::Matrix3d f = si * a * sj;
    if (blk.i == blk.j) f += Eigen::Matrix3d::Identity() - si;
    for (int k = 0; k < 9; ++k) {
      if (blk.pos[k] >= 0) values[blk.pos[k]] = f(k / 3, k % 3);
    }
  }
  if (!im.analysed) {
    im.factor = cholmod_analyze(im.matrix, &im.common);
    im.analysed = im.factor != nullptr;
    if (!im.analysed) return false;
  }
  const int n = 3 * model.num_vertices;
  if (!cholmod_factorize(im.matrix, im.factor, &im.common) || im.common.status != CHOLMOD_OK ||
      im.factor->minor < static_cast<size_t>(n)) {
    return false;  // not positive definite
  }
  // rhs' = S (b - A (I - S) z)
  Eigen::VectorXd zc(n);
  internal::PrescribedChange(model, state, zc);
  Eigen::VectorXd az(n);
  internal::MultiplySystem(model, state, zc, az);
  Eigen::VectorXd rhs = state.rhs - az;
  internal::ApplyFilter(model, state, rhs);

  cholmod_dense* b = cholmod_allocate_dense(n, 1, n, CHOLMOD_REAL, &im.common);
  std::copy(rhs.data(), rhs.data() + n, static_cast<double*>(b->x));
  cholmod_dense* y = cholmod_solve(CHOLMOD_A, im.factor, b, &im.common);
  bool ok = y != nullptr;
  if (ok) {
    state.dv = Eigen::Map<const Eigen::VectorXd>(static_cast<const double*>(y->x), n);
    internal::ApplyFilter(model, state, state.dv);
    state.dv += zc;
    cholmod_free_dense(&y, &im.common);
  }
  cholmod_free_dense(&b, &im.common);
  return ok;
}

}  // namespace fabric::sim
