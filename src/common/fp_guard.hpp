#pragma once
// Private: masks floating-point traps around third-party code that relies on IEEE semantics
// (Embree computes with infinities and NaNs on purpose). The test main traps invalid, divide-by-
// zero and overflow; inside this guard they are masked, and flags raised inside are discarded.

#include <cfenv>

namespace balloon::detail {

class FpTrapGuard {
 public:
  FpTrapGuard() { feholdexcept(&saved_); }
  ~FpTrapGuard() {
    feclearexcept(FE_ALL_EXCEPT);
    fesetenv(&saved_);
  }
  FpTrapGuard(const FpTrapGuard&) = delete;
  FpTrapGuard& operator=(const FpTrapGuard&) = delete;

 private:
  fenv_t saved_;
};

}  // namespace balloon::detail
