// A parallel loop for independent work items (the cases of a prediction table): body(i) for every
// i in [0, n) on `jobs` threads (jobs <= 1: in order on the caller's thread). Items are handed out
// in index order; the results must not depend on which thread runs which item. When a body
// throws, the remaining items are not started and the exception of the lowest failed index is
// rethrown after every thread has finished.
#pragma once

#include <functional>

namespace mfgp {

void ParallelFor(int n, int jobs, const std::function<void(int)>& body);

}  // namespace mfgp
