#include "relmc/engine/version.hpp"

namespace relmc {

std::string_view engine_version() noexcept { return RELMC_VERSION; }
std::string_view engine_commit() noexcept { return RELMC_GIT_COMMIT; }

} // namespace relmc
