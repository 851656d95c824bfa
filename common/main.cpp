// main() of every rung's executable: the build compiles this file once per executable with
// SPH_RUNG_IDENT (the registry ident) and SPH_RUNG_REAL (float or double) defined.
#include "common/driver.hpp"

#define SPH_CONCAT_(a, b, c) a##b##c
#define SPH_CONCAT(a, b, c) SPH_CONCAT_(a, b, c)
#define SPH_STRINGIFY_(a) #a
#define SPH_STRINGIFY(a) SPH_STRINGIFY_(a)
#define SPH_FACTORY SPH_CONCAT(sph_rung_, SPH_RUNG_IDENT, SPH_RUNG_SUFFIX)

std::unique_ptr<sph::Simulation<SPH_RUNG_REAL>> SPH_FACTORY(const sph::RungConfig& config);

int main(int argc, char** argv) {
  return sph::run_driver<SPH_RUNG_REAL>(argc, argv, sph::find_rung(SPH_STRINGIFY(SPH_RUNG_IDENT)), &SPH_FACTORY);
}
