// The paired sweeps' layout (paired_sweeps.h), made once by Compile from the split's streams.

#include <map>
#include <utility>

#include "paired_sweeps.h"

namespace fabric::sim::internal {
namespace {

// The slot of row `row` in `stream` whose column is vertex `col`, or -1
int SlotWithColumn(const SweepStream& stream, int row, int col) {
  const SweepRow& r = stream.rows[row];
  for (int k = r.block_begin; k < r.block_end; ++k) {
    if (stream.block_col[k] == 4 * col) return k;
  }
  return -1;
}
int BendingWithColumn(const SweepStream& stream, int row, int col) {
  const SweepRow& r = stream.rows[row];
  for (int k = r.bending_begin; k < r.bending_end; ++k) {
    if (stream.bending_col[k] == 4 * col) return k;
  }
  return -1;
}

class LayoutBuilder {
 public:
  LayoutBuilder(const Model& model, PairedSweeps& out) : m_(model), nv_(model.num_vertices), out_(out) {
    out_.forward.assign(nv_, {});
    out_.backward.assign(nv_, {});
  }

  // Row `lo` and its partner as one pair row of both sweeps; false where they do not mirror
  bool AddPairRow(int lo) {
    return AddPairRow(m_.split.forward, lo, false, out_.forward[lo]) &&
           AddPairRow(m_.split.backward, lo, true, out_.backward[lo]);
  }
  void AddSingleRow(int v) {
    AddSingleRow(m_.split.forward, v, false, out_.forward[v]);
    AddSingleRow(m_.split.backward, v, true, out_.backward[v]);
  }

 private:
  int Partner(int v) const { return nv_ - 1 - v; }
  // The forward slot whose block a stream's slot k multiplies (a backward slot reads the
  // forward block of (j, i))
  int Source(const SweepStream& stream, int k, bool backward) const {
    return backward ? stream.block_mirror[k] : k;
  }

  bool AddPairRow(const SweepStream& stream, int lo, bool backward, PairedSweeps::Row& row) {
    const int hi = Partner(lo);
    const SweepRow a = stream.rows[lo], b = stream.rows[hi];
    if (a.block_end - a.block_begin != b.block_end - b.block_begin) return false;
    row.slot_begin = static_cast<int>(out_.pair_col.size());
    for (int k = a.block_begin; k < a.block_end; ++k) {
      const int j = stream.block_col[k] / 4;
      if (j == Partner(j)) return false;
      const int k2 = SlotWithColumn(stream, hi, Partner(j));
      if (k2 < 0) return false;
      const std::pair key{Source(stream, k, backward), Source(stream, k2, backward)};
      auto [it, fresh] = pair_blocks_.try_emplace(key, static_cast<int>(pair_sources_.size()));
      if (fresh) pair_sources_.push_back(key);
      out_.pair_col.push_back(8 * std::min(j, Partner(j)));
      out_.pair_swap.push_back(2 * j >= nv_);
      out_.pair_block.push_back(it->second);
    }
    row.slot_end = static_cast<int>(out_.pair_col.size());
    // The bending entries of both rows: K_b's cotangent weights vanish on a grid's right
    // angles, to round-off on one side of the half turn and exactly on the other, so an entry
    // one row has may be missing from the other's; it is 0 there.
    row.bending_begin = static_cast<int>(out_.pair_bending_col.size());
    for (int k = a.bending_begin; k < a.bending_end; ++k) {
      const int j = stream.bending_col[k] / 4;
      const int k2 = BendingWithColumn(stream, hi, Partner(j));
      if (!AddPairBending(j, stream.bending_value[k], k2 < 0 ? 0.0 : stream.bending_value[k2])) return false;
    }
    for (int k = b.bending_begin; k < b.bending_end; ++k) {
      const int j = Partner(stream.bending_col[k] / 4);
      if (BendingWithColumn(stream, lo, j) >= 0) continue;
      if (!AddPairBending(j, 0.0, stream.bending_value[k])) return false;
    }
    row.bending_end = static_cast<int>(out_.pair_bending_col.size());
    for (int k = row.slot_begin; k < row.slot_end; ++k) row.swaps = row.swaps || out_.pair_swap[k];
    for (int k = row.bending_begin; k < row.bending_end; ++k) row.swaps = row.swaps || out_.pair_bending_swap[k];
    return true;
  }
  // a pair row's bending entry: column j in the first row (its partner in the second)
  bool AddPairBending(int j, double first, double second) {
    if (j == Partner(j)) return false;
    out_.pair_bending_col.push_back(8 * std::min(j, Partner(j)));
    out_.pair_bending_swap.push_back(2 * j >= nv_);
    out_.pair_bending_value.push_back(static_cast<float>(first));
    out_.pair_bending_value.push_back(static_cast<float>(second));
    return true;
  }

  void AddSingleRow(const SweepStream& stream, int v, bool backward, PairedSweeps::Row& row) {
    const SweepRow a = stream.rows[v];
    row.slot_begin = static_cast<int>(out_.single_col.size());
    for (int k = a.block_begin; k < a.block_end; ++k) {
      const int source = Source(stream, k, backward);
      auto [it, fresh] = single_blocks_.try_emplace(source, static_cast<int>(single_sources_.size()));
      if (fresh) single_sources_.push_back(source);
      out_.single_col.push_back(PairedSweeps::VertexOffset(stream.block_col[k] / 4, nv_));
      out_.single_block.push_back(it->second);
    }
    row.slot_end = static_cast<int>(out_.single_col.size());
    row.bending_begin = static_cast<int>(out_.single_bending_col.size());
    for (int k = a.bending_begin; k < a.bending_end; ++k) {
      out_.single_bending_col.push_back(PairedSweeps::VertexOffset(stream.bending_col[k] / 4, nv_));
      out_.single_bending_value.push_back(static_cast<float>(stream.bending_value[k]));
    }
    row.bending_end = static_cast<int>(out_.single_bending_col.size());
  }

  const Model& m_;
  const int nv_;
  PairedSweeps& out_;
  std::map<std::pair<int, int>, int> pair_blocks_;
  std::map<int, int> single_blocks_;
  // the forward slots each float block is made of
  std::vector<std::pair<int, int>> pair_sources_;
  std::vector<int> single_sources_;

 public:
  // PairedSweeps::float_dest and its neighbours, from the blocks the rows asked for
  void MakeFloatDestinations() {
    out_.num_pair_blocks = static_cast<int>(pair_sources_.size());
    out_.num_single_blocks = static_cast<int>(single_sources_.size());
    std::vector<std::vector<int>> dest(m_.split.forward.block_col.size());
    for (int b = 0; b < out_.num_pair_blocks; ++b) {
      dest[pair_sources_[b].first].push_back(24 * b);
      dest[pair_sources_[b].second].push_back(24 * b + 4);
    }
    const int singles = 24 * out_.num_pair_blocks;
    for (int b = 0; b < out_.num_single_blocks; ++b) dest[single_sources_[b]].push_back(singles + 12 * b);
    out_.float_dest_start.assign(1, 0);
    for (const auto& d : dest) {
      out_.float_dest.insert(out_.float_dest.end(), d.begin(), d.end());
      out_.float_dest_start.push_back(static_cast<int>(out_.float_dest.size()));
    }
  }
};

}  // namespace

bool WantsPairedSweeps(const Model& model) noexcept {
#if defined(__AVX2__) && defined(__FMA__)
  const SolverOptions& s = model.solver;
  return s.single_precision_sweeps && s.threads == 1 && s.linear_solver == LinearSolverType::kPcg &&
         s.preconditioner == PreconditionerType::kSsor && s.tolerance >= kSinglePrecisionTolerance &&
         model.num_vertices % 2 == 0;
#else
  (void)model;
  return false;
#endif
}

bool MakePairedSweeps(const Model& model, PairedSweeps& paired) {
  paired = PairedSweeps{};
  const ThreadSplit& s = model.split;
  const int nv = model.num_vertices;
  // the split must be its own half turn: part 1's ranges the partners of part 0's
  if (s.part0_end >= nv || s.part1_begin != nv - s.part0_end) return false;
  if (s.chain_b_begin[1] != nv - s.chain_a_end[0] || s.chain_a_end[1] != nv - s.chain_b_begin[0]) return false;
  const bool cut = s.chain_a_end[0] < s.chain_b_begin[0];
  if (cut && (s.band_step[0] != 1 || s.band_step[1] != -1)) return false;
  PairedSweeps out;
  // part 0's chain A with part 1's chain B, part 0's chain B with part 1's chain A, part 0's
  // band (ascending) with part 1's (descending)
  out.pair_chains[0] = {0, 1, s.chain_a_end[0]};
  out.pair_chains[1] = {s.part0_end - 1, -1, s.part0_end - s.chain_b_begin[0]};
  out.pair_chains[2] = {s.chain_a_end[0], 1, s.chain_b_begin[0] - s.chain_a_end[0]};
  out.separator = {s.part0_end, 1, s.part1_begin - s.part0_end};
  LayoutBuilder builder(model, out);
  int covered = 0;
  for (const PairedSweeps::Chain& c : out.pair_chains) {
    for (int k = 0; k < c.n; ++k) {
      if (!builder.AddPairRow(c.first + c.step * k)) return false;
    }
    covered += 2 * c.n;
  }
  for (int k = 0; k < out.separator.n; ++k) builder.AddSingleRow(out.separator.first + k);
  covered += out.separator.n;
  if (covered != nv) return false;
  builder.MakeFloatDestinations();
  out.enabled = true;
  paired = std::move(out);
  return true;
}

}  // namespace fabric::sim::internal
