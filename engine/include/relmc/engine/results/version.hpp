// Engine version, the commit it was built from and the build itself, stamped into result files and printed by
// `relmc --version`.
#pragma once

#include <string_view>

namespace relmc {

[[nodiscard]] std::string_view engine_version() noexcept;
[[nodiscard]] std::string_view engine_commit() noexcept;
// What besides the source decides the bits of a result: compiler and version, build type and flags, RELMC_ARCH and
// its -march, the sanitizer build, and a hash of the truth integrators' tableaux as compiled. One binary gives
// bit-identical results; a resume or merge by a binary whose engine_build differs is refused (result_file.hpp).
[[nodiscard]] std::string_view engine_build() noexcept;

} // namespace relmc
