// SPDX-License-Identifier: Apache-2.0
// For tests/integration/narx_numpy_reference.py: loads a model file and a data CSV and writes the
// free-run and one-step predictions of NarxEvaluator (shortest round-trip numbers).
//   narx_reference_tool MODEL DATA.csv OUT.csv
#include <cstdio>
#include <exception>

#include "velbench/io/csv_writer.hpp"
#include "velbench/narx/narx_data.hpp"
#include "velbench/narx/narx_model.hpp"
#include "velbench/narx/narx_training.hpp"

int main(int argc, char** argv) {
  if (argc != 4) {
    std::fprintf(stderr, "usage: narx_reference_tool MODEL DATA.csv OUT.csv\n");
    return 2;
  }
  try {
    using namespace velbench;
    const narx::NarxModel m = narx::LoadNarxModel(argv[1]);
    const narx::NarxData d = narx::LoadNarxCsv(argv[2]);
    const auto free_run = narx::SimulateFreeRun(m, d), one_step = narx::SimulateOneStep(m, d);
    io::CsvWriter csv(argv[3], {"free_run", "one_step"});
    for (std::size_t k = 0; k < d.size(); ++k) csv.Row({free_run[k], one_step[k]});
    csv.Commit();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "narx_reference_tool: %s\n", e.what());
    return 1;
  }
  return 0;
}
