#include "relmc/engine/version.hpp"

#include "relmc_commit.hpp" // generated at build time: RELMC_GIT_COMMIT

namespace relmc {

std::string_view engine_version() noexcept { return RELMC_VERSION; }
std::string_view engine_commit() noexcept { return RELMC_GIT_COMMIT; }

} // namespace relmc
