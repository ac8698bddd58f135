// Catch2 main for every balloon test binary. Floating-point exceptions (invalid, divide by zero,
// overflow) are trapped, so a NaN or infinity produced anywhere in balloon aborts the test with
// SIGFPE instead of passing silently. Library code masks the traps around third-party calls that
// rely on IEEE semantics (Embree, CGAL's interval filters).
#define CATCH_CONFIG_RUNNER
#include <catch2/catch.hpp>
#include <cfenv>

int main(int argc, char* argv[]) {
  feenableexcept(FE_INVALID | FE_DIVBYZERO | FE_OVERFLOW);
  return Catch::Session().run(argc, argv);
}
