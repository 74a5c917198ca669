// stability: stiff and extreme cases on a small grid, each run for a bounded number of steps
// through the stability harness (stability.h).
#include <cmath>
#include <cstdio>
#include <map>

#include "fabric/sim/state.h"
#include "modes.h"
#include "progress.h"
#include "report.h"
#include "scenes.h"
#include "stability.h"
#include "stability_cells.h"

namespace fabric::bench {

const char* const kStabilityHelp =
    "fabric-bench stability [--quick] [--steps N] [--threads 1|2] [--tolerance T]\n"
    "                       [--max-iterations N] [--out DIR]\n"
    "  A 16² cloth (20 x 20 cm) swept over membrane stiffness 10..1e6 N/m, bending rigidity\n"
    "  1e-8..1e-3 N·m, density 0.05..0.5 kg/m², dt 0.25..5 ms, fingertip speeds up to 2 m/s, a\n"
    "  10 N pinch, and badly shaped meshes (sliver columns, near-zero areas, written as OBJ text,\n"
    "  read by sim::ParseObj and checked by sim::ValidateMesh). Each cell runs N steps (default\n"
    "  500; --quick: a reduced matrix, 60 steps) and reports stable or not (energy may grow only\n"
    "  by the fingers' work, at most 2 % of m g L), the largest energy growth, PCG iterations,\n"
    "  non-finite numbers in positions, velocities and finger forces, and whether the solver\n"
    "  flagged them (rejected steps, or steps its energy guard corrected: kEnergyGrowth).\n"
    "  Writes stability.csv, stability_k_dt.svg, stability_b_dt.svg, stability_iterations.svg,\n"
    "  stability.md. Exit code 3 when a non-finite number escaped an accepted step. --threads 2\n"
    "  runs every cell on the two-thread step. --max-iterations N: the PCG's cap a step (default\n"
    "  100), but for the bad-mesh cells run converged (2000).\n";

namespace {

struct Cell {
  std::string group, name;
  double k = 500, b = 1.5e-5, rho = 0.2, dt = 1e-3, speed = 0, grip = 0;
  std::string mesh = "grid";
  sim::SceneSpec spec;
};

// the bad-mesh cells run again converged: is it the mesh or the cap?
const char* const kConvergedVariant = "PCG cap 2000";

// every cell of the matrix; all but the converged bad meshes at the real-time cap of `cap`
// PCG iterations a step
std::vector<Cell> Matrix(bool quick, double tol, long steps, int cap) {
  std::vector<Cell> cells;
  auto add = [&](Cell c) { cells.push_back(std::move(c)); };
  const std::vector<double> ks = quick ? std::vector<double>{10, 1e3, 1e6} : std::vector<double>{10, 100, 1e3, 1e4, 1e5, 1e6};
  const std::vector<double> dts = quick ? std::vector<double>{0.25e-3, 5e-3}
                                        : std::vector<double>{0.25e-3, 0.5e-3, 1e-3, 2e-3, 5e-3};
  const std::vector<double> dts3 = quick ? std::vector<double>{1e-3} : std::vector<double>{0.25e-3, 1e-3, 5e-3};
  for (double dt : dts) {
    for (double k : ks) add({"stiffness x dt", "", k, 1.5e-5, 0.2, dt, 0, 0, "grid", BaseCell(k, 1.5e-5, 0.2, dt, tol)});
  }
  const std::vector<double> bs = quick ? std::vector<double>{1e-8, 1e-3} : std::vector<double>{1e-8, 1e-7, 1e-6, 1e-5, 1e-4, 1e-3};
  for (double dt : dts3) {
    for (double b : bs) add({"bending x dt", "", 500, b, 0.2, dt, 0, 0, "grid", BaseCell(500, b, 0.2, dt, tol)});
  }
  const std::vector<double> rhos = quick ? std::vector<double>{0.05, 0.5} : std::vector<double>{0.05, 0.1, 0.2, 0.5};
  for (double dt : dts3) {
    for (double rho : rhos) add({"density x dt", "", 500, 1.5e-5, rho, dt, 0, 0, "grid", BaseCell(500, 1.5e-5, rho, dt, tol)});
  }
  // extreme corners: stiffest, lightest, most rigid and the softest, heaviest, most flexible
  for (double dt : {0.25e-3, 5e-3}) {
    Cell hard{"corners", "", 1e6, 1e-3, 0.05, dt, 0, 0, "grid", BaseCell(1e6, 1e-3, 0.05, dt, tol)};
    Cell soft{"corners", "", 10, 1e-8, 0.5, dt, 0, 0, "grid", BaseCell(10, 1e-8, 0.5, dt, tol)};
    Cell stiff_light{"corners", "", 1e6, 1e-8, 0.05, dt, 0, 0, "grid", BaseCell(1e6, 1e-8, 0.05, dt, tol)};
    add(hard), add(soft), add(stiff_light);
    if (quick) break;
  }
  const std::vector<double> speeds = quick ? std::vector<double>{2.0} : std::vector<double>{0.1, 0.5, 1.0, 2.0};
  for (double dt : quick ? std::vector<double>{1e-3} : std::vector<double>{1e-3, 5e-3}) {
    for (double v : speeds) {
      add({"finger speed", "", 500, 1.5e-5, 0.2, dt, v, 0, "grid", SweepCell(500, v, dt, steps * dt, tol)});
    }
  }
  if (!quick) add({"finger speed", "stiff", 1e5, 1.5e-5, 0.2, 1e-3, 2.0, 0, "grid", SweepCell(1e5, 2.0, 1e-3, steps * 1e-3, tol)});
  for (double v : quick ? std::vector<double>{0.5} : std::vector<double>{0.0, 0.5, 2.0}) {
    add({"pinch 10 N", "", 500, 1.5e-5, 0.2, 1e-3, v, 10, "grid", PinchCell(10, v, 1e-3, tol)});
  }
  if (!quick) add({"pinch 10 N", "dt 5 ms", 500, 1.5e-5, 0.2, 5e-3, 0.5, 10, "grid", PinchCell(10, 0.5, 5e-3, tol)});
  struct MeshCase {
    const char* name;
    double gap;
    bool row;
  };
  // ValidateMesh refuses triangles of quality below 1e-3 (the 1e-6 m slivers, 1.3e-4): a 1e-5 m
  // column (1.3e-3) and 2e-5 m row and column (their crossing makes triangles twice as thin)
  // are about the thinnest it accepts
  const MeshCase meshes[] = {{"sliver column, gap 1e-4 m", 1e-4, false},
                             {"sliver column, gap 1e-5 m", 1e-5, false},
                             {"sliver row+column, 2e-5 m cells", 2e-5, true},
                             {"sliver column, gap 1e-6 m", 1e-6, false},
                             {"sliver row+column, 1e-6 m cells", 1e-6, true},
                             {"sliver column, gap 1e-9 m", 1e-9, false},
                             {"collapsed column (gap 0)", 0.0, false}};
  for (const MeshCase& m : meshes) {
    add({"bad mesh", "", 500, 1.5e-5, 0.2, 1e-3, 0, 0, m.name, BadMeshCell(m.gap, m.row, tol, 100)});
    if (quick && m.gap < 1e-6) break;
  }
  for (Cell& c : cells) c.spec.solver.max_iterations = cap;
  // the same accepted meshes with the PCG converged (2000 iterations)
  if (!quick) {
    for (const MeshCase& m : meshes) {
      if (m.gap < 1e-6) continue;
      add({"bad mesh", kConvergedVariant, 500, 1.5e-5, 0.2, 1e-3, 0, 0, m.name, BadMeshCell(m.gap, m.row, tol, 2000)});
    }
  }
  return cells;
}

std::string Sci(double v) { return CsvNumber(v); }

}  // namespace

int RunStability(const BenchOptions& options, const std::string& command) {
  const long steps = options.steps > 0 ? options.steps : options.quick ? 60 : 500;
  std::vector<Cell> cells = Matrix(options.quick, options.tolerance, steps, options.max_iterations);
  Report report(options, "stability", command);
  CsvWriter csv({"group", "membrane_N_per_m", "bending_N_m", "density_kg_m2", "dt_ms", "finger_speed_m_s",
                 "grip_N", "mesh", "mesh_accepted", "mesh_message", "steps", "sim_time_s", "verdict", "stable",
                 "finite", "rejected", "state_rejected_steps", "indefinite", "nonfinite", "diverged", "not_converged", "energy_corrected", "max_energy_growth",
                 "max_speed_m_s", "pcg_iterations_median", "pcg_iterations_max", "max_finger_force_N",
                 "contact_steps"});
  CellLimits limits;
  Progress bar("stability", static_cast<long>(cells.size()), options.progress);
  std::map<std::string, Series> k_dt, b_dt;
  std::map<double, Series> iters_by_dt;
  std::map<std::string, int> counts;
  int escaped = 0;
  std::string unstable;  // one line of facts per cell that is not stable
  std::map<std::string, std::string> capped_verdict;  // bad mesh -> verdict with the 2000 cap
  std::string table =
      "| group | k (N/m) | B (N·m) | ρ (kg/m²) | dt (ms) | finger (m/s) | grip (N) | mesh | verdict | energy growth | "
      "rejected | corrected | not conv. | PCG it. median/max | max speed (m/s) | steps in contact | max finger force (N) |\n"
      "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (size_t i = 0; i < cells.size(); ++i) {
    Cell& c = cells[i];
    if (Status s = ApplyThreads(c.spec.solver, options.threads); !s) {
      std::fprintf(stderr, "error: %s\n", s.error().c_str());
      return 2;
    }
    bar.SetLabel(c.group + " " + c.mesh);
    bar.Update(static_cast<long>(i));
    const Status valid = sim::ValidateMesh(c.spec.mesh);
    std::vector<std::string> row = {c.group, Sci(c.k), Sci(c.b), Sci(c.rho), Sci(1e3 * c.dt), Sci(c.speed),
                                    Sci(c.grip), c.mesh, valid ? "yes" : "no", valid ? "" : valid.error()};
    const std::string head = "| " + c.group + (c.name.empty() ? "" : " (" + c.name + ")") + " | " + Sci(c.k) + " | " +
                             Sci(c.b) + " | " + Sci(c.rho) + " | " + Sci(1e3 * c.dt) + " | " + Sci(c.speed) + " | " +
                             Sci(c.grip) + " | " + c.mesh + " | ";
    auto model = valid ? Build(c.spec) : Result<sim::Model>(Error{valid.error()});
    if (!model) {
      row.insert(row.end(), {"0", "0", "mesh rejected", "no"});
      csv.Row(row);
      ++counts["mesh rejected"];
      table += head + "rejected: " + model.error() + " | | | | | | | | |\n";
      continue;
    }
    sim::State state = sim::MakeState(*model);
    const CellResult r = RunCell(*model, state, steps, limits);
    const std::string verdict = ToString(r.verdict);
    ++counts[verdict];
    if (c.name == kConvergedVariant) capped_verdict[c.mesh] = verdict;
    if (!r.stable()) {
      unstable += "- " + c.group + (c.name.empty() ? "" : " (" + c.name + ")") + ", k " + Sci(c.k) + " N/m, B " +
                  Sci(c.b) + " N·m, ρ " + Sci(c.rho) + " kg/m², dt " + Sci(1e3 * c.dt) + " ms" +
                  (c.speed > 0 ? ", finger " + Sci(c.speed) + " m/s" : "") +
                  (c.grip > 0 ? ", grip " + Sci(c.grip) + " N" : "") + (c.mesh != "grid" ? ", " + c.mesh : "") +
                  ": " + verdict + "; energy grew " + Sci(r.max_energy_growth) + " m g L beyond the fingers' work, max speed " +
                  Fixed(r.max_speed, 2) + " m/s; PCG at its iteration cap in " + std::to_string(r.not_converged) + "/" +
                  std::to_string(r.steps) + " steps (accepted as kNotConverged); rejected " +
                  std::to_string(r.rejected) + "; energy corrected (kEnergyGrowth) " +
                  std::to_string(r.energy_growth) + "; fingertip in contact " + std::to_string(r.contact_steps) +
                  " steps, max finger force " + Fixed(r.max_finger_force, 3) + " N@@" + c.mesh + "@@\n";
    }
    if (r.verdict == Verdict::kNonFiniteEscaped) ++escaped;
    row.insert(row.end(), {std::to_string(r.steps), Sci(r.sim_time), verdict, r.stable() ? "yes" : "no",
                           r.finite ? "yes" : "no", std::to_string(r.rejected), std::to_string(state.rejected_steps),
                           std::to_string(r.indefinite),
                           std::to_string(r.nonfinite), std::to_string(r.diverged), std::to_string(r.not_converged),
                           std::to_string(r.energy_growth), Sci(r.max_energy_growth),
                           Sci(r.max_speed), Sci(r.median_iterations), Sci(r.max_iterations),
                           Sci(r.max_finger_force), std::to_string(r.contact_steps)});
    csv.Row(row);
    table += head + (r.stable() ? verdict : "**" + verdict + "**") + " | " + Sci(r.max_energy_growth) + " | " +
             std::to_string(r.rejected) + " | " + std::to_string(r.energy_growth) + " | " +
             std::to_string(r.not_converged) + " | " +
             Fixed(r.median_iterations, 0) + "/" + Fixed(r.max_iterations, 0) + " | " + Fixed(r.max_speed, 3) + " | " +
             std::to_string(r.contact_steps) + "/" + std::to_string(r.steps) + " | " + Fixed(r.max_finger_force, 3) +
             " |\n";
    if (c.group == "stiffness x dt" || c.group == "bending x dt") {
      auto& map = c.group == "stiffness x dt" ? k_dt : b_dt;
      Series& s = map[verdict];
      s.name = verdict;
      s.mark = Mark::kPoints;
      s.x.push_back(1e3 * c.dt);
      s.y.push_back(c.group == "stiffness x dt" ? c.k : c.b);
    }
    if (c.group == "stiffness x dt") {
      Series& s = iters_by_dt[c.dt];
      s.name = "dt " + Sci(1e3 * c.dt) + " ms";
      s.x.push_back(c.k);
      s.y.push_back(r.max_iterations);
    }
  }
  bar.Finish();
  report.Csv("stability.csv", csv);
  auto map_plot = [&](const std::map<std::string, Series>& m, const std::string& title, const std::string& y) {
    LinePlot p;
    p.title = title;
    p.x_label = "time step dt (ms)";
    p.y_label = y;
    p.log_x = p.log_y = true;
    for (const auto& [name, s] : m) p.series.push_back(s);
    return RenderLinePlot(p);
  };
  report.Svg("stability_k_dt.svg", map_plot(k_dt, "Stability: membrane stiffness x time step (16², " +
                                                       std::to_string(steps) + " steps per cell)",
                                            "membrane stiffness warp (N/m)"));
  report.Svg("stability_b_dt.svg", map_plot(b_dt, "Stability: bending rigidity x time step (16², " +
                                                       std::to_string(steps) + " steps per cell)",
                                            "bending rigidity warp (N·m)"));
  LinePlot it;
  it.title = "PCG iterations (max per cell) against membrane stiffness";
  it.x_label = "membrane stiffness warp (N/m)";
  it.y_label = "PCG iterations, max over the cell's steps";
  it.log_x = true;
  for (const auto& [dt, s] : iters_by_dt) it.series.push_back(s);
  report.Svg("stability_iterations.svg", RenderLinePlot(it));

  // the bad meshes: say whether the same mesh was stable with the PCG converged
  for (size_t p = unstable.find("@@"); p != std::string::npos; p = unstable.find("@@")) {
    const size_t q = unstable.find("@@", p + 2);
    const std::string mesh = unstable.substr(p + 2, q - p - 2);
    const auto capped = capped_verdict.find(mesh);
    const std::string note = (mesh != "grid" && capped != capped_verdict.end())
                                 ? "; the same mesh with a 2000-iteration cap: " + capped->second
                                 : "";
    unstable.replace(p, q + 2 - p, note);
  }
  std::string summary;
  for (const auto& [name, n] : counts) summary += "- " + name + ": " + std::to_string(n) + " cells\n";
  report.Text("16² cloth, 20 x 20 cm, " + std::to_string(steps) + " steps per cell, solver threads " +
              std::to_string(options.threads) + ", PCG tolerance " +
              Sci(options.tolerance) + ", at most " + std::to_string(options.max_iterations) +
              " iterations a step (2000 for the converged bad meshes). Membrane: warp k, weft 0.8 k, "
              "shear 0.08 k, Poisson 0.3; bending B, weft 0.8 B; viscosity 2 ms / 10 ms. Base cells: edges x-, y- "
              "pinned, a fingertip rising from below into vertex (7, 7) until its top is 5 mm above the plane "
              "(0.2 s). Finger-speed cells: four edges pinned, the fingertip pressed 5 mm from above and swept "
              "along the vertex row j = 7 between x = 6 and 14 cm. Pinch cells: vertex (7, 7) between index above "
              "and thumb below (0.5 mm overlap), grip 10 N each, friction 0.5, pulled 3 cm along x. Contact is "
              "per vertex: \"steps in contact\" shows that the fingertip did touch the cloth.\n\n"
              "A cell is *stable* when positions, velocities and finger forces stay finite, the total energy never "
              "exceeds its start plus the fingers' work by more than " + Sci(100 * limits.energy_growth) +
              " % of m g L (L the rest diagonal), no vertex exceeds " + Sci(limits.max_speed) +
              " m/s, and the solver rejected or corrected no step. *recovered*: bounded, but some steps were "
              "rejected (kIndefinite, kNonFinite or kDiverged) or had their energy corrected by the solver's "
              "energy guard (kEnergyGrowth, \"corrected\") and the solver carried on. *flagged*: the solver "
              "rejected or corrected steps of the cell.\n\n" + summary + "\n" +
              (escaped > 0 ? "**" + std::to_string(escaped) + " cell(s) let a non-finite number escape.**\n\n"
                           : "No cell let a non-finite number reach the output.\n\n") +
              (unstable.empty() ? "" : "Cells that are not stable, with the facts the run recorded about them:\n\n" +
                                           unstable + "\n") +
              table + "\n![k x dt](perf/stability_k_dt.svg)\n![B x dt](perf/stability_b_dt.svg)\n"
              "![iterations](perf/stability_iterations.svg)\n\n");
  if (!report.Finish()) return 1;
  return escaped > 0 ? 3 : 0;
}

}  // namespace fabric::bench
