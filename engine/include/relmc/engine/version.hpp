// Engine version and the commit it was built from, stamped into result files and printed by `relmc --version`.
#pragma once

#include <string_view>

namespace relmc {

[[nodiscard]] std::string_view engine_version() noexcept;
[[nodiscard]] std::string_view engine_commit() noexcept;

} // namespace relmc
