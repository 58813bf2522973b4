// SPDX-License-Identifier: Apache-2.0
#pragma once
// Counts heap allocations made on the real-time loop thread, for the run summary: velbenchd
// replaces the global operator new with one that counts when the calling thread has been marked
// (the loop thread marks itself at its first step). Zero is the expected figure; the HIL tests
// assert it.

namespace velbench::app {

void MarkLoopThread();
long long LoopAllocations();

}  // namespace velbench::app
