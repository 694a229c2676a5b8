// How a computation runs, as opposed to what it computes: nothing here may
// change a result, so these settings are never stored or compared.
#pragma once

namespace topomatch {

class CpuBudget;

struct Execution {
  /// Worker threads for the parallel parts; 0 lets the computation choose
  /// (each function that takes an Execution says how).
  unsigned threads = 0;
  /// When set (it must outlive the call), the computation checks it between
  /// its steps and fails with budget_exceeded once it is used up: a result
  /// either comes out as without a budget or not at all.
  const CpuBudget* budget = nullptr;
};

}  // namespace topomatch
