// SPDX-License-Identifier: Apache-2.0
// velbench._velbench: the sweep functions (python/velbench/sweep/ runs them on Dask).
#include <nanobind/nanobind.h>

namespace nb = nanobind;

void BindSweep(nb::module_& m);

void BindSweep(nb::module_& /*m*/) {}
